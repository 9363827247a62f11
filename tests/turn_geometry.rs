//! The Turn worked out from the geometry (`docs/turn-derivation.md`), held
//! against the physics of a rigid peg on a fixed surface: the wrench the
//! turned sensor reads, computed from the peg's corners, the surface and
//! the force, equals the model's `h(x′, s = −1)` at the mapped state x′, and
//! the wrench before the turn equals `h(x, +1)`.
#![allow(non_snake_case)]

// In WebAssembly (`wasm-pack test --node`) each `#[test]` is a wasm-bindgen test.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use contact_ekf::model::measurement::{measure, Geometry, PAPER_L};
use contact_ekf::model::moves::{geometric_turn, ContactChange, Move, TurnMap};
use contact_ekf::model::rng::Rng;
use contact_ekf::model::state::{State, Wrench, ALPHA, BETA, F, GAMMA, Y, Z};

/// A peg held in the gripper and a surface, in the frame of the sensor
/// before the turn (y lateral, z down the gripper axis).
struct Contact {
    force: f64,
    /// Angle between the peg's axis and the surface.
    alpha: f64,
    /// The peg's tilt in the gripper.
    beta: f64,
    /// Friction: the force's tilt from the surface normal.
    gamma: f64,
    /// The centre of the peg's end face, in the sensor frame.
    centre: [f64; 2],
    r: f64,
}

/// The wrench `(Fy, Fz, Mx)` of a force `f` at point `p`.
fn wrench(p: [f64; 2], f: [f64; 2]) -> [f64; 3] {
    [f[0], f[1], p[0] * f[1] - p[1] * f[0]]
}

impl Contact {
    /// The peg's two end-face corners in the sensor frame: its axis is
    /// (−sin β, cos β), its end face across it.
    fn corners(&self) -> [[f64; 2]; 2] {
        let e = [self.beta.cos(), self.beta.sin()];
        let c = self.centre;
        [[c[0] + self.r * e[0], c[1] + self.r * e[1]], [c[0] - self.r * e[0], c[1] - self.r * e[1]]]
    }

    /// The surface's inward normal (from the peg into the surface) and the
    /// force on the peg, in the world, which is the sensor frame before the turn.
    fn normal_and_force(&self) -> ([f64; 2], [f64; 2]) {
        let n = self.alpha + self.beta;
        let t = n + self.gamma;
        ([n.cos(), n.sin()], [-self.force * t.cos(), -self.force * t.sin()])
    }

    /// The corner that touches: the deepest along the normal.
    fn touching(corners: [[f64; 2]; 2], n: [f64; 2]) -> [f64; 2] {
        let depth = |p: [f64; 2]| p[0] * n[0] + p[1] * n[1];
        if depth(corners[0]) >= depth(corners[1]) {
            corners[0]
        } else {
            corners[1]
        }
    }

    /// The wrench before the turn, and the state eq. 14 reads it with.
    fn before(&self) -> ([f64; 3], State) {
        let (n, f) = self.normal_and_force();
        let p = Self::touching(self.corners(), n);
        let x = State::from([self.force, self.alpha, self.beta, self.gamma, self.r - p[0], p[1] - PAPER_L]);
        (wrench(p, f), x)
    }

    /// The wrench the sensor reads after the gripper turns 180° about its
    /// axis: peg and sensor turn together, the surface and the force stay.
    /// A world vector (v_y, v_z) reads (−v_y, v_z) in the turned sensor.
    fn after(&self) -> [f64; 3] {
        let (n, f) = self.normal_and_force();
        let mirror = |p: [f64; 2]| [-p[0], p[1]];
        // The peg in the world: its sensor-frame corners, mirrored.
        let world = self.corners().map(mirror);
        let p = Self::touching(world, n);
        wrench(mirror(p), mirror(f))
    }
}

fn informative(w: &Wrench) -> [f64; 3] {
    [w[1], w[2], w[3]]
}

fn contacts() -> Vec<Contact> {
    let mut rng = Rng::new(21, 0);
    (0..200)
        .map(|_| Contact {
            force: rng.uniform_in(1.0, 10.0),
            alpha: rng.uniform_in(20.0, 55.0).to_radians(),
            beta: rng.uniform_in(-10.0, 10.0).to_radians(),
            gamma: rng.uniform_in(-12.0, 12.0).to_radians(),
            centre: [rng.uniform_in(-0.01, 0.01), PAPER_L + rng.uniform_in(-0.01, 0.01)],
            r: rng.uniform_in(0.005, 0.03),
        })
        .collect()
}

fn close(a: [f64; 3], b: [f64; 3], tolerance: f64) -> bool {
    a.iter().zip(b).all(|(a, b)| (a - b).abs() <= tolerance)
}

#[test]
fn eq_14_reads_the_peg_before_the_turn() {
    for c in contacts() {
        let (w, x) = c.before();
        let g = Geometry { r: c.r, l: PAPER_L };
        assert!(close(informative(&measure(&x, 1.0, &g)), w, 1e-12), "{:?} vs {w:?}", measure(&x, 1.0, &g));
    }
}

#[test]
fn the_exact_geometric_turn_reads_the_turned_peg_through_eq_16() {
    for c in contacts() {
        let (_, x) = c.before();
        let g = Geometry { r: c.r, l: PAPER_L };
        let turned = geometric_turn(&x, c.r);
        let model = informative(&measure(&turned, -1.0, &g));
        assert!(close(model, c.after(), 1e-12), "{model:?} vs {:?}", c.after());
        // It keeps θ and F: eq. 16's forces are eq. 14's with Fy flipped.
        let sum = |x: &State| x[ALPHA] + x[BETA] + x[GAMMA];
        assert!((sum(&turned) - sum(&x)).abs() < 1e-15);
        assert_eq!(turned[F], x[F]);
        assert_eq!(turned[GAMMA], x[GAMMA]);
    }
}

#[test]
fn the_geometry_map_is_the_turn_to_first_order_and_the_other_two_maps_are_not() {
    let mut worst = [0.0f64; 3];
    for c in contacts() {
        let (_, x) = c.before();
        let g = Geometry { r: c.r, l: PAPER_L };
        let truth = c.after();
        let read = |turn: TurnMap| {
            let map = ContactChange::single(Move::Turn).map(turn, &g);
            informative(&measure(&map.state(&x), map.sign_factor, &g))
        };
        // The linear map misses the exact one by 2r(1 − cos β) in y and
        // 2r(β − sin β) in z: the moment by at most F times their sum.
        let b = x[BETA];
        let bound = c.force * 2.0 * c.r * ((1.0 - b.cos()) + (b - b.sin()).abs()) + 1e-12;
        let geometry = read(TurnMap::Geometry);
        assert!(close(geometry, truth, bound), "{geometry:?} vs {truth:?} (bound {bound})");
        // Eq. 11 turns the force by −2β; the fixed-force-direction map gets
        // the force right and the moment wrong by F·2r·sin β·cos θ.
        let forces = |w: [f64; 3]| [w[0], w[1], 0.0];
        let eq11 = read(TurnMap::PaperEq11);
        let fixed = read(TurnMap::FixedForceDirection);
        assert!(close(forces(fixed), forces(truth), 1e-12));
        let theta = x[ALPHA] + x[BETA] + x[GAMMA];
        let moment_miss = c.force * 2.0 * c.r * b.sin() * theta.cos();
        assert!(((fixed[2] - truth[2]).abs() - moment_miss.abs()).abs() <= bound, "{fixed:?} vs {truth:?}");
        for (k, w) in [eq11, fixed, geometry].iter().enumerate() {
            worst[k] = worst[k].max(w.iter().zip(truth).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max));
        }
    }
    // Over the 200 contacts: eq. 11 misses by newtons, the fixed direction by
    // the moment's 2rβ, the geometry map by second-order terms only.
    assert!(worst[0] > 0.5, "{worst:?}");
    assert!(worst[1] > 5.0 * worst[2] && worst[1] > 0.005, "{worst:?}");
    assert!(worst[2] < 0.01, "{worst:?}");
}

#[test]
fn the_paper_s_experiment_moves_y_and_z_as_the_exact_turn_does() {
    // Section 8: first contact y 7.7 mm, z 9.48 mm, β 5°; at the last
    // contact (after the Turn) y −7.5 mm, z 5.5 mm "from geometry".
    let x = State::from([5.0, 78f64.to_radians(), 5f64.to_radians(), 12f64.to_radians(), 0.0077, 0.00948]);
    let r = (0.00948 - 0.0055) / (2.0 * 5f64.to_radians().sin());
    let turned = geometric_turn(&x, r);
    assert!((r - 0.02283).abs() < 1e-5, "{r}");
    assert_eq!(format!("{:.1}", turned[Y] * 1e3), "-7.5");
    assert_eq!(format!("{:.1}", turned[Z] * 1e3), "5.5");
}
