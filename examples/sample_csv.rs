//! Write the sample wrench files under tests/data/ from the presets' simulator:
//!
//!     cargo run --release --example sample_csv
//!
//! - paper-seq1.csv: the paper's first sequence (Turn, Tilt +26°, Reverse),
//!   seed 0, every contact in one file with a `contact` column;
//! - experiment-contact-1.csv … -4.csv: the experiment preset (Reverse, Turn,
//!   Tilt −35°, with its model mismatch), seed 0, one file per contact with a
//!   `t` column and the columns in another order.

use contact_ekf::model::presets::Preset;
use contact_ekf::run::config::ScenarioConfig;
use contact_ekf::run::csv::readings_csv;
use contact_ekf::run::session::Session;

fn run(preset: Preset) -> Session {
    let config = ScenarioConfig { preset: Some(preset), seed: Some(0), ..Default::default() };
    let mut session = Session::new(config.resolve().expect("preset")).expect("session");
    session.run().expect("run");
    session
}

fn main() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data");
    std::fs::write(format!("{dir}/paper-seq1.csv"), readings_csv(&run(Preset::PaperSeq1))).expect("write");
    let experiment = run(Preset::Experiment);
    for c in experiment.contacts() {
        let mut out = String::from("t,Mz,My,Mx,Fz,Fy,Fx\n");
        for (k, z) in c.readings.iter().enumerate() {
            out.push_str(&format!(
                "{},{},{},{},{},{},{}\n",
                k as f64 * experiment.sample_period_s(),
                z[5],
                z[4],
                z[3],
                z[2],
                z[1],
                z[0]
            ));
        }
        std::fs::write(format!("{dir}/experiment-contact-{}.csv", c.index), out).expect("write");
    }
}
