//! One 200-sample contact through the filter, natively: the running form
//! against the literal 6×6 equations of the model. Writes the contact's data
//! and results to `target/bench/contact.json` for the WebAssembly and
//! filterpy runs of `make bench`, which time the same data.
#![allow(non_snake_case)]

use contact_ekf::filter::estimator::filter_contact;

use contact_ekf::filter::estimate::{variance_from_samples, Estimate};
use contact_ekf::run::config::ScenarioConfig;
use contact_ekf::run::session::{Data, Session};
use std::hint::black_box;
use std::time::Instant;

/// Median over `batches` of the mean time of one call, in microseconds.
fn time_us(batches: usize, per_batch: usize, mut f: impl FnMut()) -> f64 {
    let mut times: Vec<f64> = (0..batches)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..per_batch {
                f();
            }
            t.elapsed().as_secs_f64() * 1e6 / per_batch as f64
        })
        .collect();
    times.sort_by(f64::total_cmp);
    times[batches / 2]
}

fn main() {
    let setup = ScenarioConfig::default().resolve().expect("default config");
    let Data::Simulated { mut sim, truth } = setup.data.clone() else { unreachable!() };
    let samples = sim.contact(&truth, 1.0);
    let r = variance_from_samples(&samples).expect("200 samples");
    let g = setup.geometry;
    let prior = Session::new(setup).expect("session").filter();

    let fast =
        filter_contact(&prior, &samples, Some(r), 1.0, &g, Default::default(), Default::default()).expect("filter");
    let mut literal = prior;
    for z in &samples {
        literal.update_literal(z, &r, 1.0, &g).expect("literal filter");
    }
    let dx = (fast.x - literal.x).norm() / literal.x.norm();
    let dP = (fast.P - literal.P).norm() / literal.P.norm();

    let running = time_us(31, 2000, || {
        black_box(
            filter_contact(
                black_box(&prior),
                black_box(&samples),
                Some(r),
                1.0,
                &g,
                Default::default(),
                Default::default(),
            )
            .unwrap(),
        );
    });
    let equations = time_us(15, 200, || {
        let mut e: Estimate = black_box(prior);
        for z in black_box(&samples) {
            e.update_literal(z, &r, 1.0, &g).unwrap();
        }
        black_box(e);
    });
    println!("native, one contact of {} samples:", samples.len());
    println!("  running filter        {running:8.2} µs");
    println!("  literal 6×6 equations {equations:8.2} µs");
    println!("  relative difference   x {dx:.1e}, P {dP:.1e}");

    let flat = |e: &Estimate| -> Vec<f64> { e.x.iter().copied().chain(e.P.transpose().iter().copied()).collect() };
    let json = format!(
        "{{\n\"geometry\": [{}, {}],\n\"turn_sign\": 1,\n\"prior\": {:?},\n\"variances\": {:?},\n\"samples\": {:?},\n\"literal\": {:?},\n\"native\": {:?},\n\"native_us\": {running}\n}}\n",
        g.r,
        g.l,
        flat(&prior),
        r.as_slice(),
        samples.iter().flat_map(|z| z.iter().copied()).collect::<Vec<f64>>(),
        flat(&literal),
        flat(&fast),
    );
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/target/bench");
    std::fs::create_dir_all(dir).expect("target/bench");
    std::fs::write(format!("{dir}/contact.json"), json).expect("write contact.json");
}
