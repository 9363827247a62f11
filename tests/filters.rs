//! The iterated EKF, the UKF and the batch MAP estimate against their
//! literal equations, written here over the full six-state model and every
//! channel, one sample (or one residual) at a time; the UKF also against
//! filterpy's `UnscentedKalmanFilter` when Python has filterpy.
#![allow(non_snake_case)]

// In WebAssembly (`wasm-pack test --node`) each `#[test]` is a wasm-bindgen test.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use contact_ekf::filter::ekf::{ContactFilter, IEKF_ITERATIONS, IEKF_TOLERANCE};

use contact_ekf::filter::estimate::{CovarianceUpdate, Estimate};
use contact_ekf::filter::estimator::FilterKind;
use contact_ekf::filter::ukf::UkfParams;
use contact_ekf::model::measurement::{measure, measure_with_jacobian, Geometry};
use contact_ekf::model::state::{Covariance, State, Wrench, M, N};
use contact_ekf::run::config::ScenarioConfig;
use contact_ekf::run::scenario::run_scenario;
use contact_ekf::run::session::{ContactReport, Session};
use nalgebra::SMatrix;

type R6 = SMatrix<f64, M, M>;

fn session(filter: FilterKind, config: ScenarioConfig) -> Session {
    let setup = ScenarioConfig { filter: Some(filter), ..config }.resolve().unwrap();
    let mut session = Session::new(setup).unwrap();
    session.run().unwrap();
    session
}

fn paper(seed: u64) -> ScenarioConfig {
    ScenarioConfig {
        preset: Some(contact_ekf::model::presets::Preset::PaperSeq1),
        seed: Some(seed),
        ..Default::default()
    }
}

/// ‖a − b‖ / ‖b‖ over the estimate and over P.
fn relative(a: (&State, &Covariance), b: (&State, &Covariance)) -> (f64, f64) {
    ((a.0 - b.0).norm() / b.0.norm(), (a.1 - b.1).norm() / b.1.norm())
}

/// The iterated EKF as its equations read, on the six states and six channels.
fn literal_iekf(prior: &Estimate, z: &Wrench, r: &Wrench, s: f64, g: &Geometry) -> (State, Covariance, usize) {
    let (x_hat, P) = (prior.x, prior.P);
    let R = R6::from_diagonal(r);
    let sd = State::from_fn(|i, _| P[(i, i)].sqrt());
    let (mut x, mut K, mut H, mut iterations) = (x_hat, SMatrix::<f64, N, M>::zeros(), R6::zeros(), 0);
    while iterations < IEKF_ITERATIONS {
        let (h, Hi) = measure_with_jacobian(&x, s, g);
        H = Hi;
        let S = H * P * H.transpose() + R;
        K = P * H.transpose() * S.try_inverse().unwrap();
        let next = x_hat + K * (z - h - H * (x_hat - x));
        let step = (0..N).map(|i| (next[i] - x[i]).abs() / sd[i]).fold(0.0, f64::max);
        x = next;
        iterations += 1;
        if step < IEKF_TOLERANCE {
            break;
        }
    }
    let A = Covariance::identity() - K * H;
    (x, A * P * A.transpose() + K * R * K.transpose(), iterations)
}

#[test]
fn the_iterated_ekf_is_its_equations() {
    let mut worst = (0.0f64, 0.0f64);
    let mut iterations = Vec::new();
    for seed in 0..4 {
        let run = session(FilterKind::Iekf, paper(seed));
        let g = *run.geometry();
        for c in run.contacts() {
            let mut literal = Estimate { x: c.prior_x, P: c.prior_P, form: CovarianceUpdate::Joseph };
            let mut fast = ContactFilter::new(&literal).unwrap();
            for z in &c.readings {
                let (x, P, n) = literal_iekf(&literal, z, &c.r, c.turn_sign, &g);
                literal = Estimate { x, P, ..literal };
                iterations.push(fast.update_iterated(z, &c.r, c.turn_sign, &g).unwrap().1.max(n));
            }
            assert_eq!(fast.estimate().x, c.x, "the session runs the same iterated filter");
            let (dx, dp) = relative((&c.x, &c.P), (&literal.x, &literal.P));
            worst = (worst.0.max(dx), worst.1.max(dp));
        }
    }
    assert!(worst.0 < 1e-9 && worst.1 < 1e-9, "iterated EKF against its equations: x {:e}, P {:e}", worst.0, worst.1);
    // It iterates (the first samples of a contact far from the truth most), and converges.
    let mean = iterations.iter().sum::<usize>() as f64 / iterations.len() as f64;
    eprintln!(
        "iekf iterations: mean {mean}, max {:?}, literal vs fast x {:e} P {:e}",
        iterations.iter().max(),
        worst.0,
        worst.1
    );
    assert!(mean > 1.5 && iterations.iter().all(|&n| n < IEKF_ITERATIONS), "iterations per sample: mean {mean}");
}

/// The UKF as its equations read: 13 sigma points of the six states, six channels.
fn literal_ukf(
    x: &State,
    P: &Covariance,
    z: &Wrench,
    r: &Wrench,
    s: f64,
    g: &Geometry,
    p: UkfParams,
) -> (State, Covariance) {
    let n = N as f64;
    let lambda = p.alpha * p.alpha * (n + p.kappa) - n;
    let L = (P * (n + lambda)).cholesky().unwrap().l();
    let mut points = vec![*x];
    for sign in [1.0, -1.0] {
        for i in 0..N {
            points.push(x + L.column(i) * sign);
        }
    }
    let wm: Vec<f64> = (0..=2 * N).map(|k| if k == 0 { lambda / (n + lambda) } else { 0.5 / (n + lambda) }).collect();
    let wc: Vec<f64> =
        (0..=2 * N).map(|k| if k == 0 { wm[0] + 1.0 - p.alpha * p.alpha + p.beta } else { wm[k] }).collect();
    let zs: Vec<Wrench> = points.iter().map(|c| measure(c, s, g)).collect();
    let zp: Wrench = (0..=2 * N).map(|k| zs[k] * wm[k]).sum();
    let mut S = R6::from_diagonal(r);
    let mut Pxz = SMatrix::<f64, N, M>::zeros();
    for k in 0..=2 * N {
        S += (zs[k] - zp) * (zs[k] - zp).transpose() * wc[k];
        Pxz += (points[k] - x) * (zs[k] - zp).transpose() * wc[k];
    }
    let K = Pxz * S.try_inverse().unwrap();
    (x + K * (z - zp), P - K * S * K.transpose())
}

#[test]
fn the_ukf_is_its_equations() {
    for (seed, params) in [(0, UkfParams::default()), (3, UkfParams { alpha: 0.5, beta: 2.0, kappa: 1.0 })] {
        let run = session(FilterKind::Ukf, ScenarioConfig { ukf: Some(params), ..paper(seed) });
        let g = *run.geometry();
        for c in run.contacts() {
            let (mut x, mut P) = (c.prior_x, c.prior_P);
            for z in &c.readings {
                (x, P) = literal_ukf(&x, &P, z, &c.r, c.turn_sign, &g, params);
            }
            let (dx, dp) = relative((&c.x, &c.P), (&x, &P));
            assert!(dx < 1e-9 && dp < 1e-9, "UKF {params:?}, contact {}: x {dx:e}, P {dp:e}", c.index);
        }
    }
}

#[test]
fn the_ukf_refuses_a_covariance_without_a_cholesky_factor() {
    let mut ukf = contact_ekf::filter::ukf::Ukf {
        x: State::zeros(),
        P: Covariance::from_diagonal(&State::from([1.0, 1.0, -1.0, 1.0, 1.0, 1.0])),
        params: UkfParams::default(),
        form: CovarianceUpdate::Joseph,
    };
    let before = ukf;
    let e = ukf.update(&Wrench::zeros(), &Wrench::repeat(1e-2), 1.0, &Geometry::default()).unwrap_err();
    assert!(e.to_string().contains("sigma points"), "{e}");
    assert_eq!(ukf, before);
}

/// The batch MAP estimate as its cost reads: the prior term and every
/// sample's residual, one by one, minimised by plain Gauss–Newton.
fn literal_batch(
    first: &Estimate,
    contacts: &[ContactReport],
    frames: &[(Covariance, State)],
    g: &Geometry,
) -> (State, Covariance) {
    let info = first.P.try_inverse().unwrap();
    let mut x = first.x;
    for _ in 0..100 {
        let mut hessian = info;
        let mut gradient = info * (first.x - x);
        for (c, (T, b)) in contacts.iter().zip(frames) {
            let (h, H) = measure_with_jacobian(&(T * x + b), c.turn_sign, g);
            let J = H * T;
            let Rinv = R6::from_diagonal(&c.r.map(|v| 1.0 / v));
            for z in &c.readings {
                hessian += J.transpose() * Rinv * J;
                gradient += J.transpose() * Rinv * (z - h);
            }
        }
        let step = hessian.try_inverse().unwrap() * gradient;
        x += step;
        if step.norm() < 1e-15 * x.norm() {
            return (x, hessian.try_inverse().unwrap());
        }
    }
    panic!("Gauss–Newton did not converge");
}

#[test]
fn the_batch_estimate_is_the_map_of_every_sample() {
    for (seed, config) in [
        (0, paper(0)),
        (
            1,
            ScenarioConfig {
                strategy: Some(contact_ekf::run::strategy::StrategyKind::Random),
                seed: Some(11),
                ..Default::default()
            },
        ),
        // The geometric Turn reaches z through β: still an affine map.
        (2, ScenarioConfig { turn_map: Some(contact_ekf::model::moves::TurnMap::Geometry), ..paper(2) }),
    ] {
        let run = session(FilterKind::Batch, config);
        let g = *run.geometry();
        let contacts = run.contacts();
        let first = Estimate { x: contacts[0].prior_x, P: contacts[0].prior_P, form: CovarianceUpdate::Joseph };
        let mut frames = vec![(Covariance::identity(), State::zeros())];
        for c in &contacts[1..] {
            let map = c.change.as_ref().unwrap().map(run.turn_map(), run.geometry());
            let (T, b) = frames.last().unwrap();
            frames.push((map.T * T, map.state(b)));
        }
        for k in 1..=contacts.len() {
            let (x1, P1) = literal_batch(&first, &contacts[..k], &frames[..k], &g);
            let (T, b) = frames[k - 1];
            let (x, P) = (T * x1 + b, T * P1 * T.transpose());
            let (dx, dp) = relative((&contacts[k - 1].x, &contacts[k - 1].P), (&x, &P));
            assert!(dx < 1e-9 && dp < 1e-9, "run {seed}, after contact {k}: x {dx:e}, P {dp:e}");
        }
    }
}

#[test]
fn every_filter_runs_recorded_data_and_reports_itself() {
    let text = include_str!("data/paper-seq1.csv");
    let contacts: Vec<contact_ekf::run::config::RecordedContact> = contact_ekf::run::csv::parse_wrench_csv(text)
        .unwrap()
        .into_iter()
        .map(|rows| {
            contact_ekf::run::config::RecordedContact(
                rows.into_iter().map(contact_ekf::run::config::WrenchRow).collect(),
            )
        })
        .collect();
    let moves: Vec<contact_ekf::model::moves::ContactChange> =
        serde_json::from_str(r#"["turn", {"tilt_deg": 26}, "reverse"]"#).unwrap();
    let mut finals = Vec::new();
    for filter in FilterKind::ALL {
        let config = ScenarioConfig {
            filter: Some(filter),
            moves: Some(moves.clone()),
            measurements: Some(contacts.clone()),
            ..Default::default()
        };
        let result = run_scenario(&config).unwrap();
        assert_eq!(result.filter, filter);
        assert!(result.identified, "{filter:?} on the recorded paper sequence");
        assert!(result.consistency.unwrap().nees.is_none(), "recorded data has no truth");
        finals.push(result.contacts.last().unwrap().estimate.alpha_deg);
    }
    // The same data: the four agree on the last contact's α to a fraction of a degree.
    let spread = finals.iter().fold(f64::MIN, |a, &b| a.max(b)) - finals.iter().fold(f64::MAX, |a, &b| a.min(b));
    assert!(spread < 0.2, "final α of ekf, iekf, ukf, batch: {finals:?}");
}

#[test]
fn a_bad_ukf_scaling_is_refused_by_name() {
    for (params, field) in [
        (UkfParams { alpha: 0.0, ..Default::default() }, "ukf.alpha"),
        (UkfParams { alpha: f64::NAN, ..Default::default() }, "ukf.alpha"),
        (UkfParams { kappa: -6.0, ..Default::default() }, "ukf.kappa"),
        (UkfParams { beta: f64::INFINITY, ..Default::default() }, "ukf.beta"),
    ] {
        let e = ScenarioConfig { ukf: Some(params), ..Default::default() }.resolve().unwrap_err();
        assert!(e.to_string().starts_with(field), "{e}");
    }
}

/// The same contact through filterpy's `UnscentedKalmanFilter`
/// (`bench/filterpy_ukf.py`), when Python has filterpy: equal to 1e-8.
/// Native only: it runs Python in a process.
#[cfg(not(target_arch = "wasm32"))]
#[test]
fn the_ukf_matches_filterpy() {
    let have = std::process::Command::new("python3").args(["-c", "import filterpy"]).output();
    if !have.is_ok_and(|o| o.status.success()) {
        eprintln!("filterpy is not installed: the UKF is checked against filterpy in `make bench` instead");
        return;
    }
    let run = session(FilterKind::Ukf, paper(0));
    let data = ukf_reference_data(&run);
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"));
    let input = dir.join("ukf-contact.json");
    std::fs::write(&input, data.to_string()).unwrap();
    let out = std::process::Command::new("python3")
        .arg(concat!(env!("CARGO_MANIFEST_DIR"), "/bench/filterpy_ukf.py"))
        .arg(&input)
        .arg("--check")
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}{}", String::from_utf8_lossy(&out.stderr));
    let result: serde_json::Value = serde_json::from_str(text.lines().last().unwrap()).unwrap();
    for (c, theirs) in run.contacts().iter().zip(result["contacts"].as_array().unwrap()) {
        let x: Vec<f64> = serde_json::from_value(theirs["x"].clone()).unwrap();
        let P: Vec<f64> = serde_json::from_value(theirs["P"].clone()).unwrap();
        let (x, P) = (State::from_column_slice(&x), Covariance::from_row_slice(&P));
        let (dx, dp) = relative((&c.x, &c.P), (&x, &P));
        eprintln!("filterpy contact {}: x {dx:e}, P {dp:e}", c.index);
        assert!(dx < 1e-8 && dp < 1e-8, "contact {} against filterpy: x {dx:e}, P {dp:e}", c.index);
    }
}

/// Every contact of `run` as the filterpy script reads it.
#[cfg(not(target_arch = "wasm32"))]
fn ukf_reference_data(run: &Session) -> serde_json::Value {
    let g = run.geometry();
    let contacts: Vec<serde_json::Value> = run
        .contacts()
        .iter()
        .map(|c| {
            serde_json::json!({
                "prior_x": c.prior_x.as_slice(),
                "prior_P": c.prior_P.transpose().as_slice(),
                "s": c.turn_sign,
                "r": c.r.as_slice(),
                "samples": c.readings.iter().flat_map(|z| z.iter().copied()).collect::<Vec<f64>>(),
            })
        })
        .collect();
    serde_json::json!({ "geometry": [g.r, g.l], "ukf": [1.0, 2.0, 0.0], "contacts": contacts })
}
