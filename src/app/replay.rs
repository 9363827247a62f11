//! Runs made again: the page's session of a config, a run replayed from
//! its moves (Undo, Back and shared links), and a run brought level with
//! another's position (the race). The same config and moves give the same
//! session bit for bit.

use crate::error::{Error, Kind, Result};
use crate::filter::estimator::FilterKind;
use crate::model::moves::ContactChange;
use crate::run::config::{thousands, ScenarioConfig};
use crate::run::session::{Session, Setup};

/// The most work, in EKF samples ([`FilterKind::work`]), that the page
/// replays at once (a shared link, Undo, Back): 0.25–0.33 s in WebAssembly
/// on this 2-core machine for a batch run at the limit (200 samples × 44
/// contacts). A link that asks for more is refused with a message, before
/// any of it runs; `runScenario` and the command-line tool take up to
/// [`MAX_RUN_WORK`](crate::run::config::MAX_RUN_WORK).
pub const PAGE_REPLAY_WORK: u64 = 2_000_000;

/// A session of `config` with `moves` made again, one contact after the
/// other: by hand, or through the strategy when it would choose the same.
pub fn replayed(config: &ScenarioConfig, moves: impl IntoIterator<Item = (ContactChange, bool)>) -> Result<Session> {
    replayed_all(config, moves.into_iter().collect())
}

/// [`replayed`], one copy for its several callers: the .wasm budget.
#[inline(never)]
fn replayed_all(config: &ScenarioConfig, moves: Vec<(ContactChange, bool)>) -> Result<Session> {
    let setup = page_setup(config)?;
    within_page(&setup, moves.len() + 1)?;
    let mut session = Session::new(setup)?;
    for (i, (change, by_hand)) in moves.into_iter().enumerate() {
        session.step(usize::MAX)?;
        let made = if by_hand { session.apply(change) } else { session.redo(change) };
        made.map_err(|e| e.context(&format!("moves[{i}]")))?;
    }
    Ok(session)
}

/// `config` with `moves` made again and then played to its end (every state
/// determined, the script done or the contact limit reached), within the
/// page's budget for the whole of it: the run a lesson tells, or the one a
/// challenge is scored against.
#[inline(never)] // one copy for its several callers: the .wasm budget
pub fn played_out(config: &ScenarioConfig, moves: Vec<(ContactChange, bool)>) -> Result<Session> {
    let setup = page_setup(config)?;
    within_page(&setup, setup.max_contacts)?;
    let mut session = replayed_all(config, moves)?;
    session.run()?;
    Ok(session)
}

/// Refuses a replay of `contacts` contacts of `setup` past [`PAGE_REPLAY_WORK`].
fn within_page(setup: &Setup, contacts: usize) -> Result<()> {
    let work = setup.work(contacts);
    if work <= PAGE_REPLAY_WORK {
        return Ok(());
    }
    Err(Error::range(
        Kind::Budget,
        "moves",
        format!(
            "ask for at most {} EKF samples of work, what the page replays at once (run it with runScenario or \
             the command-line tool; {})",
            thousands(PAGE_REPLAY_WORK),
            FilterKind::WORK_NOTE
        ),
        format!("{contacts} contacts with the {} filter = {}", setup.filter.name(), thousands(work)),
    ))
}

/// Where a run is: contacts made (the one being filtered included) and
/// samples filtered in the last of them.
pub fn position(session: &Session) -> (usize, usize) {
    match (session.active(), session.contacts().last()) {
        (Some(a), _) => (a.index, a.next),
        (None, Some(c)) => (c.index, c.samples()),
        (None, None) => (0, 0),
    }
}

/// `session` of the race's `filter` (or a new one) brought to where the
/// app's run of `config` is, `target`, after `changes`: the samples it lacks
/// filtered and the same changes made, or replayed from the start when it
/// went another way or is ahead.
pub fn catch_up(
    session: Option<Session>,
    filter: FilterKind,
    config: &ScenarioConfig,
    target: (usize, usize),
    changes: &[(ContactChange, bool)],
) -> Result<Session> {
    let same_way = |s: &Session| {
        let made: Vec<Option<&ContactChange>> = s.changes().skip(1).map(|(c, _)| c).collect();
        position(s) <= target && made.iter().zip(changes).all(|(a, (b, _))| *a == Some(b))
    };
    let mut s = match session {
        Some(s) if same_way(&s) => s,
        _ => {
            let setup = page_setup(&ScenarioConfig { filter: Some(filter), ..config.clone() })?;
            within_page(&setup, target.0)?;
            Session::new(setup)?
        }
    };
    while position(&s).0 < target.0 {
        s.step(usize::MAX)?;
        let (change, by_hand) = changes[position(&s).0 - 1].clone();
        if by_hand { s.apply(change) } else { s.redo(change) }?;
    }
    s.step(target.1 - position(&s).1)?;
    Ok(s)
}

/// The page always keeps the per-sample traces: it draws them.
pub fn session_for(config: &ScenarioConfig) -> Result<Session> {
    Session::new(page_setup(config)?)
}

fn page_setup(config: &ScenarioConfig) -> Result<Setup> {
    ScenarioConfig { record_trace: Some(true), ..config.clone() }.resolve()
}
