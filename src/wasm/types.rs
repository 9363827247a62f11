//! The TypeScript that no Rust type derives: the error the exports throw
//! and the settings' map, written here, in the `.d.ts` beside the
//! interfaces that tsify derives from the Rust types.

use wasm_bindgen::prelude::*;

#[wasm_bindgen(typescript_custom_section)]
const HAND_WRITTEN: &'static str = r#"
/*
 * contact-ekf: every export below is typed. The interfaces are derived from
 * the Rust types (tsify); the two written by hand are below. Every `any` in
 * this file is in InitOutput at its end: wasm-bindgen's raw WebAssembly
 * exports, whose externref slots take whatever JS value (the module reads
 * and checks it itself). That is truly open, and not meant to be called:
 * use the typed functions and classes.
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

"#;
