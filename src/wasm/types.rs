//! The TypeScript that no Rust type derives (yet): written here, in the
//! `.d.ts` beside the interfaces that tsify derives from the Rust types.
//!
//! The App's view model (`Snapshot`, `StateRow`, `LogEntry`, `Link`, …) and
//! the Monte Carlo table's rows are being reshaped into typed fields; until
//! they derive `tsify::Tsify` themselves, these interfaces mirror
//! `app::controller` and `MonteCarloResult::table` by hand. Each one is to
//! be deleted here when its Rust type derives it.

use wasm_bindgen::prelude::*;

#[wasm_bindgen(typescript_custom_section)]
const HAND_WRITTEN: &'static str = r#"
/*
 * contact-ekf: every export below is typed. The interfaces are derived from
 * the Rust types (tsify); the few written by hand say so. The one `any` left
 * is in InitOutput at the end: wasm-bindgen's raw WebAssembly exports, whose
 * externref slots take whatever JS value (the module reads and checks it
 * itself). That is truly open, and not meant to be called: use the typed
 * functions and classes.
 */
/** A contact-ekf `Error`: what `path` names is wrong, of `kind`; `expected` and `actual` when it is a value out of range. */
export interface ContactEkfError extends Error {
    path: string;
    kind: Kind;
    expected: string | null;
    actual: string | null;
}

/** The text each settings input shows, by setting name (`null`: does not apply). Keys: the `name`s of `catalogue().settings`. */
export type Settings = Record<string, string | null>;

/** TODO(view model): mirrors `app::controller::Snapshot`; delete when it derives `tsify::Tsify`. */
export interface Snapshot {
    mode: string;
    scenario: string;
    auto_play: boolean;
    contact: number;
    filtering: boolean;
    sample: number;
    samples: number;
    change: ContactChange | null;
    doing: string | null;
    status: Status;
    caption: string;
    turn_sign: number;
    truth: PerState<number> | null;
    estimate: PerState<number>;
    states: StateRow[];
    candidates: string;
    moves: MoveButton[];
    combined: CombinedOption[];
    can_next: boolean;
    can_step: boolean;
    identified: boolean;
    contacts_done: number;
    r: number;
    l: number;
    strategy: string;
    consistency: ConsistencyLine | null;
    can_undo: boolean;
    can_step_back: boolean;
    moves_note: string | null;
    descriptions: Descriptions;
    first_figure: number;
    figures_numbered: number;
    race: RaceRow[];
}

/** TODO(view model): mirrors `app::controller::Status`. */
export interface Status {
    main: string;
    detail: string;
}

/** TODO(view model): mirrors `app::controller::StateRow`. */
export interface StateRow {
    key: string;
    symbol: string;
    value: string;
    standing: Standing;
    label: string;
}

/** TODO(view model): mirrors `app::controller::MoveButton`. */
export interface MoveButton {
    key: string;
    change: ContactChange | null;
    excites: boolean;
    gain: string;
    description: string;
}

/** TODO(view model): mirrors `app::controller::CombinedOption`. */
export interface CombinedOption {
    key: string;
    label: string;
    change: ContactChange | null;
}

/** TODO(view model): mirrors `app::controller::ConsistencyLine`. */
export interface ConsistencyLine {
    text: string;
    detail: string;
    consistent: boolean;
}

/** TODO(view model): mirrors `app::controller::RaceRow`. */
export interface RaceRow {
    filter: string;
    label: string;
    short: string;
    dash: [number, number] | null;
    colour: [string, string];
    nis: Check | null;
    nees: Check | null;
    alpha: string;
    stopped: string | null;
}

/** TODO(view model): mirrors `app::controller::LogEntry`. */
export interface LogEntry {
    title: string;
    reason: string;
    header: string[];
    rows: string[][];
    p_text: string;
    notes: string;
    checks: string;
    result: ContactResult;
}

/** TODO(view model): mirrors `app::controller::Link`. */
export interface Link {
    config: ScenarioConfig;
    moves: ContactChange[];
    by_hand: boolean[];
    recorded: boolean;
}

/** TODO(table): a row of `MonteCarloResult::table`, every cell as printed; the first row is the header. */
export type TableRow = string[];
"#;
