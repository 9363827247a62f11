//! Print a preset's run as the paper prints it: per contact the move, the
//! estimate beside the truth, the classification and P.
//!
//!     cargo run --release --example paper -- paper-seq1 [seed]

use contact_ekf::filter::estimate::standard_deviations;
use contact_ekf::model::presets::Preset;
use contact_ekf::model::state::{PerState, KEYS, SYMBOLS};
use contact_ekf::report::print::paper_text;
use contact_ekf::run::config::ScenarioConfig;
use contact_ekf::run::session::Session;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let preset = match args.get(1).map(String::as_str).unwrap_or("paper-seq1") {
        "paper-seq1" => Preset::PaperSeq1,
        "paper-seq2" => Preset::PaperSeq2,
        "experiment" => Preset::Experiment,
        other => {
            eprintln!("unknown preset {other}: expected paper-seq1, paper-seq2 or experiment");
            std::process::exit(2);
        }
    };
    let seed = args.get(2).map(|s| s.parse().expect("seed: an unsigned integer")).unwrap_or(0);
    let config = ScenarioConfig { preset: Some(preset), seed: Some(seed), ..Default::default() };
    let run = config.resolve().and_then(Session::new).and_then(|mut s| s.run().map(|_| s));
    let session = match run {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    };
    for c in session.contacts() {
        let moved = c.change.as_ref().map_or("first contact".to_string(), |m| m.label());
        println!("contact {} ({moved}, s = {:+})", c.index, c.turn_sign);
        let est = PerState::from_si(&c.x).to_array();
        let sd = PerState::from_si(&standard_deviations(&c.P)).to_array();
        let truth = c.truth.map(|t| PerState::from_si(&t).to_array());
        for i in 0..6 {
            let t = truth.map_or(String::new(), |t| format!("  truth {:>10.4}", t[i]));
            let status = if c.classification.determined[i] { "determined" } else { "undetermined" };
            println!("  {:<2} {:<10} {:>10.4} ± {:<9.4}{t}  {status}", SYMBOLS[i], KEYS[i], est[i], sd[i]);
        }
        for d in &c.classification.dependencies {
            println!("  dependency {}–{}: ρ = {:+.3}", SYMBOLS[d.a], SYMBOLS[d.b], d.rho);
        }
        println!("{}", paper_text(&c.P));
    }
    println!("identified: {}", session.identified());
}
