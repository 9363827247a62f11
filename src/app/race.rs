//! The race: other filters run on the same contacts and samples as the
//! app's own run, each brought level with it by an explicit step, and the
//! legend that compares them.

use crate::analysis::consistency::Check;
use crate::app::replay::catch_up;
use crate::draw::Palette;
use crate::filter::estimate::standard_deviations;
use crate::filter::estimator::FilterKind;
use crate::model::moves::ContactChange;
use crate::report::print::shown;
use crate::run::config::ScenarioConfig;
use crate::run::session::Session;
use serde::Serialize;

/// One filter of the race: its run, level with the app's, or why it stopped.
#[derive(Clone, Debug)]
pub struct Racer {
    /// The filter it runs.
    pub filter: FilterKind,
    /// The app's config its run comes from (with this filter in its place).
    config: ScenarioConfig,
    session: Option<Session>,
    /// Why it stopped, and where the app's run stood then.
    stopped: Option<(String, (usize, usize))>,
}

impl Racer {
    /// Its session, or `None` once it stopped on an error.
    pub fn session(&self) -> Option<&Session> {
        self.session.as_ref()
    }
}

/// A line of the race's legend: the filter, its dash, its NIS (and NEES,
/// with a truth) against their 95% bands, or why it stopped.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RaceRow {
    /// The filter's name in configs ("ukf").
    pub filter: &'static str,
    /// Its label in the legend ("unscented").
    pub label: &'static str,
    /// Its short label on the traces.
    pub short: &'static str,
    /// The dash and gap in CSS px; none: solid (the run's own filter, drawn
    /// with its band).
    pub dash: Option<(f64, f64)>,
    /// Its colour in the standard and the projector look, as `#rrggbb`.
    pub colour: [String; 2],
    /// Its NIS so far against the 95% band.
    pub nis: Option<Check>,
    /// Its NEES against the truth; `None` without one.
    pub nees: Option<Check>,
    /// The estimate of α now and its σ, in degrees, as the states panel
    /// prints them; `None` for a filter that stopped.
    pub alpha: Option<String>,
    /// α's σ as printed, in degrees.
    pub alpha_sigma: Option<String>,
    /// Why the filter stopped, if it did.
    pub stopped: Option<String>,
}

/// The filters raced against the app's run, in their catalogue order.
#[derive(Clone, Debug, Default)]
pub struct Race(Vec<Racer>);

impl Race {
    /// Race `filters` (none: no race).
    pub fn of(filters: &[FilterKind]) -> Race {
        Race(
            FilterKind::ALL
                .into_iter()
                .filter(|f| filters.contains(f))
                .map(|filter| Racer { filter, config: ScenarioConfig::default(), session: None, stopped: None })
                .collect(),
        )
    }

    /// The runs of the filters raced other than `own`, each level with the
    /// app's run; `None` for one that stopped.
    pub fn sessions(&self, own: FilterKind) -> Vec<Option<&Session>> {
        self.0.iter().filter(|r| r.filter != own).map(Racer::session).collect()
    }

    /// Bring every racer but `own` level with the app's run of `config`,
    /// which stands at `target` after `changes`: the race's one step.
    pub fn advance(
        &mut self,
        own: FilterKind,
        config: &ScenarioConfig,
        target: (usize, usize),
        changes: &[(ContactChange, bool)],
    ) {
        for racer in self.0.iter_mut().filter(|r| r.filter != own) {
            if racer.config != *config {
                (racer.config, racer.session, racer.stopped) = (config.clone(), None, None);
            }
            if racer.stopped.as_ref().is_some_and(|(_, at)| *at <= target) {
                continue;
            }
            match catch_up(racer.session.take(), racer.filter, &racer.config, target, changes) {
                Ok(session) => (racer.session, racer.stopped) = (Some(session), None),
                Err(e) => racer.stopped = Some((e.to_string(), target)),
            }
        }
    }

    /// Whether any filter but `own` is raced.
    pub fn racing(&self, own: FilterKind) -> bool {
        self.0.iter().any(|r| r.filter != own)
    }

    /// The legend: the app's own run (`session`, of filter `own`) first,
    /// then the others; empty when nothing is raced.
    pub fn rows(&self, own: FilterKind, session: &Session) -> Vec<RaceRow> {
        if self.0.is_empty() {
            return Vec::new();
        }
        let row = |filter: FilterKind, k: Option<usize>, session: Option<&Session>, stopped: Option<String>| {
            let consistency = session.and_then(Session::consistency);
            let style = |p: &Palette| match k {
                Some(k) => crate::draw::traces::race_style(k, p),
                None => ((0.0, 0.0), p.estimate),
            };
            let hex = |p| {
                let c = style(p).1;
                format!("#{:02x}{:02x}{:02x}", c.0, c.1, c.2)
            };
            RaceRow {
                filter: filter.name(),
                label: filter.label(),
                short: filter.short(),
                dash: k.map(|_| style(&Palette::STANDARD).0),
                colour: [hex(&Palette::STANDARD), hex(&Palette::PROJECTOR)],
                nis: consistency.map(|c| c.nis),
                nees: consistency.and_then(|c| c.nees),
                alpha: session.map(|s| shown(1, s.filter().x[1])),
                alpha_sigma: session.map(|s| shown(1, standard_deviations(&s.filter().P)[1])),
                stopped,
            }
        };
        let others = self.0.iter().filter(|r| r.filter != own);
        std::iter::once(row(own, None, Some(session), None))
            .chain(others.enumerate().map(|(k, r)| row(r.filter, Some(k), r.session(), r.stopped.clone().map(|s| s.0))))
            .collect()
    }
}
