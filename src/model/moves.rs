//! The robot's known actions between two contacts and the map they induce
//! on the state (paper eq. 9): `x' = T x + b`, `P' = T P Tᵀ`.
//!
//! | move     | excites | action                                   | map                      |
//! | -------- | ------- | ---------------------------------------- | ------------------------ |
//! | Turn     | β       | rotate the peg 180° about the gripper axis | `s → −s, β → −β, y → −y` |
//! | Tilt(Δ)  | α       | rotate the end effector by Δ in the plane | `α → α + Δ`              |
//! | Reverse  | γ       | reverse the sliding direction            | `γ → −γ`                 |
//!
//! A [`ContactChange`] is one or more moves made in one change of contact;
//! its map is the product of theirs.
//!
//! The paper's eq. 11 turns with `β → −β` and α kept ([`TurnMap::PaperEq11`],
//! the default). A turn that keeps the force direction instead,
//! `α → α + 2β, β → −β` ([`TurnMap::FixedForceDirection`]), keeps the sum
//! α + β + γ, so the Turn teaches the filter nothing about the angles. The
//! Turn worked out from the geometry of the paper's Figs. 1–2
//! ([`TurnMap::Geometry`], `docs/turn-derivation.md`) keeps the force
//! direction too and also moves the contact point to the peg's other edge,
//! `z → z − 2rβ` to first order in β.
#![allow(non_snake_case)]

use crate::model::measurement::Geometry;
use crate::model::state::{Covariance, State, ALPHA, BETA, GAMMA, Y, Z};
use serde::de::{self, Deserializer, MapAccess, SeqAccess, Visitor};
use serde::ser::{SerializeMap, SerializeSeq, Serializer};
use serde::{Deserialize, Serialize};
use std::fmt;

/// One known robot action.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, type = "\"turn\" | \"reverse\" | { tilt_deg: number }")
)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Move {
    /// Rotate the peg 180° about the gripper axis (excites β).
    Turn,
    /// Rotate the end effector by a known angle, in degrees (excites α).
    Tilt {
        /// The tilt Δ, in degrees.
        delta_deg: f64,
    },
    /// Reverse the sliding direction (excites γ).
    Reverse,
}

impl Move {
    /// The state this move excites.
    pub fn excites(&self) -> usize {
        match self {
            Move::Turn => BETA,
            Move::Tilt { .. } => ALPHA,
            Move::Reverse => GAMMA,
        }
    }

    /// A word for tight spaces: "Turn", "Tilt", "Reverse".
    pub fn word(&self) -> &'static str {
        match self {
            Move::Turn => "Turn",
            Move::Tilt { .. } => "Tilt",
            Move::Reverse => "Reverse",
        }
    }

    /// A short label, as the app and logs print it.
    pub fn label(&self) -> String {
        match self {
            Move::Turn => "Turn 180°".to_string(),
            Move::Tilt { delta_deg } => format!("Tilt {delta_deg:+}°"),
            Move::Reverse => "Reverse sliding".to_string(),
        }
    }

    /// The label cut short: "Turn", "Tilt +26°", "Rev.".
    pub fn short(&self) -> String {
        match self {
            Move::Tilt { .. } => self.label(),
            Move::Turn => "Turn".to_string(),
            Move::Reverse => "Rev.".to_string(),
        }
    }
}

/// The moves made in one change of contact, applied together.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null, type = "Move | Move[]"))]
#[derive(Clone, Debug, PartialEq)]
pub struct ContactChange(pub Vec<Move>);

/// How a Turn carries the contact angle α.
#[cfg_attr(target_arch = "wasm32", derive(tsify::Tsify), tsify(missing_as_null))]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum TurnMap {
    /// `β → −β`, α kept: the paper's eq. 11.
    #[default]
    #[serde(rename = "paper-eq11")]
    PaperEq11,
    /// `α → α + 2β, β → −β`: the force keeps its direction, the rank and
    /// null vector of the paper's eq. 17.
    #[serde(rename = "fixed-force-direction")]
    FixedForceDirection,
    /// `α → α + 2β, β → −β, y → −y, z → z − 2rβ`: the Turn from the
    /// geometry of Figs. 1–2 (the force keeps its direction and the contact
    /// moves to the peg's other edge), to first order in β
    /// (`docs/turn-derivation.md`).
    #[serde(rename = "geometry")]
    Geometry,
}

impl TurnMap {
    /// Every map, in the settings' order.
    pub const ALL: [TurnMap; 3] = [TurnMap::PaperEq11, TurnMap::FixedForceDirection, TurnMap::Geometry];

    /// The name a config gives it: "paper-eq11", "fixed-force-direction", "geometry".
    pub fn name(self) -> &'static str {
        match self {
            TurnMap::PaperEq11 => "paper-eq11",
            TurnMap::FixedForceDirection => "fixed-force-direction",
            TurnMap::Geometry => "geometry",
        }
    }
}

/// The exact Turn of the geometry (`docs/turn-derivation.md`): the state
/// after turning the peg 180° about the gripper axis, as eq. 16 reads it,
/// for a peg of radius `r`. [`TurnMap::Geometry`] is its linearisation at
/// β = 0; the two differ by `2r(1 − cos β)` in y and `2r(β − sin β)` in z.
pub fn geometric_turn(x: &State, r: f64) -> State {
    let (sin, cos) = libm::sincos(x[BETA]);
    let mut t = *x;
    t[ALPHA] = x[ALPHA] + 2.0 * x[BETA];
    t[BETA] = -x[BETA];
    t[Y] = 2.0 * r * (1.0 - cos) - x[Y];
    t[Z] = x[Z] - 2.0 * r * sin;
    t
}

/// The affine map `x' = T x + b` of a contact change; the turn sign is
/// multiplied by `sign_factor`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChangeMap {
    /// `T`, the linear part of the map.
    pub T: Covariance,
    /// `b`, the offset (SI units).
    pub b: State,
    /// The factor (+1 or −1) the turn sign is multiplied by.
    pub sign_factor: f64,
}

// Not inlined: the session, the strategies and the ellipse views share one
// copy of each (the .wasm budget).
impl ChangeMap {
    #[inline(never)]
    /// `T x + b`.
    pub fn state(&self, x: &State) -> State {
        self.T * x + self.b
    }

    /// `T P Tᵀ`.
    #[inline(never)]
    pub fn covariance(&self, P: &Covariance) -> Covariance {
        self.T * P * self.T.transpose()
    }
}

impl ContactChange {
    /// A change of one move.
    pub fn single(m: Move) -> Self {
        ContactChange(vec![m])
    }

    /// The product of the moves' maps, a Turn carrying the state as `turn`
    /// says (the geometric Turn moves z by the peg radius `geometry.r`).
    #[inline(never)]
    pub fn map(&self, turn: TurnMap, geometry: &Geometry) -> ChangeMap {
        let mut T = Covariance::identity();
        let mut b = State::zeros();
        let mut sign_factor = 1.0;
        for m in &self.0 {
            // This move's own map x → M x + c, applied after the ones before.
            let mut M = Covariance::identity();
            let mut c = State::zeros();
            match *m {
                Move::Turn => {
                    sign_factor = -sign_factor;
                    M[(BETA, BETA)] = -1.0;
                    M[(Y, Y)] = -1.0;
                    if turn != TurnMap::PaperEq11 {
                        M[(ALPHA, BETA)] = 2.0;
                    }
                    if turn == TurnMap::Geometry {
                        M[(Z, BETA)] = -2.0 * geometry.r;
                    }
                }
                Move::Tilt { delta_deg } => c[ALPHA] = delta_deg.to_radians(),
                Move::Reverse => M[(GAMMA, GAMMA)] = -1.0,
            }
            T = M * T;
            b = M * b + c;
        }
        ChangeMap { T, b, sign_factor }
    }

    /// The change as the page labels it ("Turn + Reverse").
    pub fn label(&self) -> String {
        self.0.iter().map(Move::label).collect::<Vec<_>>().join(" + ")
    }

    /// The moves' words joined by "+", for tight spaces.
    pub fn words(&self) -> String {
        self.0.iter().map(Move::word).collect::<Vec<_>>().join("+")
    }

    /// The moves' short labels joined by "+": "Turn+Rev.".
    pub fn short(&self) -> String {
        self.0.iter().map(Move::short).collect::<Vec<_>>().join("+")
    }
}

// Moves cross the API as `"turn"`, `"reverse"`, `{ "tilt_deg": 26 }`, and a
// combined change as an array of those.

const EXPECTED_MOVE: &str = r#""turn", "reverse" or { "tilt_deg": <number> }"#;

impl Serialize for Move {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Move::Turn => s.serialize_str("turn"),
            Move::Reverse => s.serialize_str("reverse"),
            Move::Tilt { delta_deg } => {
                let mut map = s.serialize_map(Some(1))?;
                map.serialize_entry("tilt_deg", delta_deg)?;
                map.end()
            }
        }
    }
}

impl Serialize for ContactChange {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        if let [one] = self.0.as_slice() {
            return one.serialize(s);
        }
        let mut seq = s.serialize_seq(Some(self.0.len()))?;
        for m in &self.0 {
            seq.serialize_element(m)?;
        }
        seq.end()
    }
}

fn move_from_str<E: de::Error>(v: &str) -> Result<Move, E> {
    match v {
        "turn" => Ok(Move::Turn),
        "reverse" => Ok(Move::Reverse),
        "tilt" => Err(E::custom(r#"a tilt needs its angle: write { "tilt_deg": <number> }"#)),
        other => Err(E::custom(format!("unknown move \"{other}\", expected {EXPECTED_MOVE}"))),
    }
}

fn tilt_from_map<'de, A: MapAccess<'de>>(mut map: A) -> Result<Move, A::Error> {
    let mut delta = None;
    while let Some(key) = map.next_key::<String>()? {
        match key.as_str() {
            "tilt_deg" => delta = Some(map.next_value::<f64>()?),
            other => {
                return Err(de::Error::custom(format!("unknown key \"{other}\" in a move, expected {EXPECTED_MOVE}")))
            }
        }
    }
    let delta_deg = delta
        .ok_or_else(|| de::Error::custom(format!("a move object needs \"tilt_deg\", expected {EXPECTED_MOVE}")))?;
    Ok(Move::Tilt { delta_deg })
}

struct MoveVisitor;

impl<'de> Visitor<'de> for MoveVisitor {
    type Value = Move;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(EXPECTED_MOVE)
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<Move, E> {
        move_from_str(v)
    }
    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Move, A::Error> {
        tilt_from_map(map)
    }
}

impl<'de> Deserialize<'de> for Move {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(MoveVisitor)
    }
}

struct ChangeVisitor;

impl<'de> Visitor<'de> for ChangeVisitor {
    type Value = ContactChange;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "{EXPECTED_MOVE}, or an array of those for a combined move")
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<ContactChange, E> {
        move_from_str(v).map(ContactChange::single)
    }
    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<ContactChange, A::Error> {
        tilt_from_map(map).map(ContactChange::single)
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<ContactChange, A::Error> {
        let mut moves = Vec::new();
        while let Some(m) = seq.next_element::<Move>()? {
            moves.push(m);
        }
        if moves.is_empty() {
            return Err(de::Error::custom("a combined move needs at least one move"));
        }
        Ok(ContactChange(moves))
    }
}

impl<'de> Deserialize<'de> for ContactChange {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(ChangeVisitor)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::state::F;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    const G: Geometry = Geometry { r: 0.0125, l: crate::model::measurement::PAPER_L };

    #[test]
    fn maps_follow_the_table() {
        let x = State::from([5.0, 0.6, 0.1, 0.05, 0.009, 0.007]);
        let turn = ContactChange::single(Move::Turn).map(TurnMap::PaperEq11, &G);
        assert_eq!(turn.state(&x), State::from([5.0, 0.6, -0.1, 0.05, -0.009, 0.007]));
        assert_eq!(turn.sign_factor, -1.0);
        let tilt = ContactChange::single(Move::Tilt { delta_deg: 26.0 }).map(TurnMap::PaperEq11, &G);
        assert!((tilt.state(&x)[ALPHA] - (0.6 + 26f64.to_radians())).abs() < 1e-15);
        assert_eq!(tilt.sign_factor, 1.0);
        let reverse = ContactChange::single(Move::Reverse).map(TurnMap::PaperEq11, &G);
        assert_eq!(reverse.state(&x), State::from([5.0, 0.6, 0.1, -0.05, 0.009, 0.007]));
    }

    #[test]
    fn covariance_map_is_t_p_t_transpose() {
        let mut P = Covariance::from_fn(|i, j| 1.0 / (1.0 + i as f64 + j as f64));
        P[(F, Z)] = 0.3;
        P[(Z, F)] = 0.3;
        let change = ContactChange(vec![Move::Turn, Move::Reverse]);
        let m = change.map(TurnMap::PaperEq11, &G);
        let mapped = m.covariance(&P);
        let sign = |i: usize| {
            if i == BETA || i == Y || i == GAMMA {
                -1.0
            } else {
                1.0
            }
        };
        for i in 0..6 {
            for j in 0..6 {
                assert_eq!(mapped[(i, j)], sign(i) * sign(j) * P[(i, j)], "entry {i},{j}");
            }
        }
        // Two turns undo each other.
        let twice = ContactChange(vec![Move::Turn, Move::Turn]).map(TurnMap::PaperEq11, &G);
        assert_eq!(twice.covariance(&P), P);
        assert_eq!(twice.sign_factor, 1.0);
    }

    #[test]
    fn combined_map_is_the_product_of_single_maps() {
        let x = State::from([5.0, 0.6, 0.1, 0.05, 0.009, 0.007]);
        let moves = [Move::Turn, Move::Tilt { delta_deg: -35.0 }, Move::Reverse];
        let mut stepwise = x;
        for m in moves {
            stepwise = ContactChange::single(m).map(TurnMap::PaperEq11, &G).state(&stepwise);
        }
        let combined = ContactChange(moves.to_vec()).map(TurnMap::PaperEq11, &G);
        assert!((combined.state(&x) - stepwise).norm() < 1e-15);
        assert_eq!(combined.sign_factor, -1.0);
    }

    #[test]
    fn a_turn_that_keeps_the_force_direction_keeps_the_angle_sum() {
        let x = State::from([5.0, 0.6, 0.1, 0.05, 0.009, 0.007]);
        let turn = ContactChange::single(Move::Turn).map(TurnMap::FixedForceDirection, &G);
        let turned = turn.state(&x);
        assert!((turned - State::from([5.0, 0.8, -0.1, 0.05, -0.009, 0.007])).norm() < 1e-15);
        let sum = |x: &State| x[ALPHA] + x[BETA] + x[GAMMA];
        assert!((sum(&turned) - sum(&x)).abs() < 1e-15);
        let twice = ContactChange(vec![Move::Turn, Move::Turn]).map(TurnMap::FixedForceDirection, &G);
        assert_eq!(twice.T, Covariance::identity());
        // After a tilt, the turn's α gains twice the β the tilt left alone.
        let after =
            ContactChange(vec![Move::Tilt { delta_deg: 26.0 }, Move::Turn]).map(TurnMap::FixedForceDirection, &G);
        assert!((after.state(&x)[ALPHA] - (0.6 + 26f64.to_radians() + 0.2)).abs() < 1e-15);
    }

    #[test]
    fn the_geometric_turn_is_the_linearisation_of_the_exact_one_at_zero_beta() {
        let turn = ContactChange::single(Move::Turn).map(TurnMap::Geometry, &G);
        // T against central differences of the exact map at β = 0.
        let x0 = State::from([5.0, 0.6, 0.0, 0.05, 0.009, 0.007]);
        let h = 1e-6;
        for j in 0..6 {
            let mut up = x0;
            let mut down = x0;
            up[j] += h;
            down[j] -= h;
            let column = (geometric_turn(&up, G.r) - geometric_turn(&down, G.r)) / (2.0 * h);
            for i in 0..6 {
                assert!((turn.T[(i, j)] - column[i]).abs() < 1e-8, "T[{i},{j}] {} vs {}", turn.T[(i, j)], column[i]);
            }
        }
        assert_eq!(turn.T[(Z, BETA)], -2.0 * G.r);
        assert_eq!(turn.T[(ALPHA, BETA)], 2.0);
        assert_eq!(turn.sign_factor, -1.0);
        // Away from β = 0 they differ by the second-order remainder only.
        let x = State::from([5.0, 0.6, 0.12, 0.05, 0.009, 0.007]);
        let (exact, linear) = (geometric_turn(&x, G.r), turn.state(&x));
        let beta = x[BETA];
        assert!((exact[Y] - linear[Y] - 2.0 * G.r * (1.0 - beta.cos())).abs() < 1e-15);
        assert!((exact[Z] - linear[Z] - 2.0 * G.r * (beta - beta.sin())).abs() < 1e-15);
        for i in [F, ALPHA, BETA, GAMMA] {
            assert_eq!(exact[i], linear[i]);
        }
        // It keeps the angle sum, and two turns undo each other, exactly
        // and linearised.
        let sum = |x: &State| x[ALPHA] + x[BETA] + x[GAMMA];
        assert!((sum(&linear) - sum(&x)).abs() < 1e-15);
        assert!((geometric_turn(&exact, G.r) - x).norm() < 1e-15);
        let twice = ContactChange(vec![Move::Turn, Move::Turn]).map(TurnMap::Geometry, &G);
        assert_eq!(twice.T, Covariance::identity());
        // The z shift scales with the radius; the other maps have none.
        let wide = ContactChange::single(Move::Turn).map(TurnMap::Geometry, &Geometry { r: 0.025, ..G });
        assert_eq!(wide.T[(Z, BETA)], -0.05);
        for other in [TurnMap::PaperEq11, TurnMap::FixedForceDirection] {
            assert_eq!(ContactChange::single(Move::Turn).map(other, &G).T[(Z, BETA)], 0.0);
        }
    }

    #[test]
    fn the_geometric_turn_carries_p_into_the_angle_offset_blocks() {
        // After one contact the angles are linked and uncorrelated with z;
        // the geometric Turn correlates them through z' = z − 2rβ.
        let s2 = 0.1f64.powi(2);
        let mut P = Covariance::identity() * 1e-4;
        for i in ALPHA..=GAMMA {
            for j in ALPHA..=GAMMA {
                P[(i, j)] = s2 * (if i == j { 1.0 } else { 0.0 } - 1.0 / 3.0);
            }
        }
        let mapped = ContactChange::single(Move::Turn).map(TurnMap::Geometry, &G).covariance(&P);
        let r = G.r;
        assert!((mapped[(ALPHA, Z)] - -2.0 * r * s2).abs() < 1e-15);
        assert!((mapped[(BETA, Z)] - 2.0 * r * s2 * 2.0 / 3.0).abs() < 1e-15);
        assert!((mapped[(GAMMA, Z)] - 2.0 * r * s2 / 3.0).abs() < 1e-15);
        assert!((mapped[(Z, Z)] - (1e-4 + 4.0 * r * r * s2 * 2.0 / 3.0)).abs() < 1e-15);
        assert_eq!(mapped[(Y, ALPHA)], 0.0);
    }

    #[test]
    fn short_labels() {
        let change = ContactChange(vec![Move::Turn, Move::Tilt { delta_deg: 26.0 }, Move::Reverse]);
        assert_eq!(change.label(), "Turn 180° + Tilt +26° + Reverse sliding");
        assert_eq!(change.short(), "Turn+Tilt +26°+Rev.");
        assert_eq!(ContactChange::single(Move::Tilt { delta_deg: -35.0 }).short(), "Tilt -35°");
    }
}
