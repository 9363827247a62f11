//! Write the sample wrench files under tests/data/ from the presets' simulator:
//!
//!     cargo run --release --example sample_csv
//!
//! - paper-seq1.csv: the paper's first sequence (Turn, Tilt +26°, Reverse),
//!   seed 0, every contact in one file with a `contact` column;
//! - experiment-contact-1.csv … -4.csv: the experiment preset (Reverse, Turn,
//!   Tilt −35°, with its model mismatch), seed 0, one file per contact with a
//!   `t` column and the columns in another order;
//! - logs/: paper sequence 1 as other loggers write it (the README's *Real
//!   sensor data*): `ati-netft-contact-N.csv`, ATI Net F/T's format (eight
//!   metadata lines, Status and RDT columns, Tx..Tz, 1,000,000 counts per N
//!   and per N·m, a clock time); `ros-contact-N.csv`, ROS's `rostopic echo
//!   -p` of a WrenchStamped topic (times in ns); `lbf-nmm.csv`, every
//!   contact in lbf and N·mm with `t` in ms; `biased-with-tare.csv`, with a
//!   +2 N bias on Fz and +0.05 N·m on Mx, two 40 N spikes on Fy in contact
//!   1, and 100 unloaded samples before it (the bias plus the sensor's
//!   noise, taken from contact 4's scatter).

use contact_ekf::model::presets::Preset;
use contact_ekf::run::config::ScenarioConfig;
use contact_ekf::run::csv::readings_csv;
use contact_ekf::run::session::Session;
use std::fmt::Write;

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
    logs(&run(Preset::PaperSeq1), &format!("{dir}/logs"));
}

fn logs(session: &Session, dir: &str) {
    std::fs::create_dir_all(dir).expect("logs folder");
    let period = session.sample_period_s();
    for c in session.contacts() {
        let mut ati = String::from(
            "Net F/T Data Log\nSerial Number:,FT12345\nCalibration:,FT12345 SI-65-5\nCounts per Force:,1000000\n\
             Counts per Torque:,1000000\nForce Units:,N\nTorque Units:,N-m\n\n\
             Status (hex),RDT Sequence,F/T Sequence,Fx,Fy,Fz,Tx,Ty,Tz,Time\n",
        );
        let mut ros = String::from(
            "%time,field.header.seq,field.header.stamp,field.header.frame_id,field.wrench.force.x,\
             field.wrench.force.y,field.wrench.force.z,field.wrench.torque.x,field.wrench.torque.y,\
             field.wrench.torque.z\n",
        );
        for (k, z) in c.readings.iter().enumerate() {
            let counts: Vec<String> = z.iter().map(|v| format!("{}", (v * 1e6).round())).collect();
            let ms = (k as f64 * period * 1000.0).round() as usize;
            writeln!(
                ati,
                "0x00000000,{},{},{},10:15:{:02}.{:03} AM",
                1000 + k,
                2000 + k,
                counts.join(","),
                ms / 1000,
                ms % 1000
            )
            .expect("text");
            let t = 1_700_000_000_000_000_000u64 + (k as f64 * period * 1e9).round() as u64;
            let si: Vec<String> = z.iter().map(|v| v.to_string()).collect();
            writeln!(ros, "{},{k},{t},ft_sensor,{}", t + 350_000, si.join(",")).expect("text");
        }
        std::fs::write(format!("{dir}/ati-netft-contact-{}.csv", c.index), ati).expect("write");
        std::fs::write(format!("{dir}/ros-contact-{}.csv", c.index), ros).expect("write");
    }
    let mut units = String::from("contact,t (ms),Fx (lbf),Fy (lbf),Fz (lbf),Mx (N·mm),My (N·mm),Mz (N·mm)\n");
    for c in session.contacts() {
        for (k, z) in c.readings.iter().enumerate() {
            let lbf: Vec<String> = (0..3).map(|i| (z[i] / 4.448_221_615_260_5).to_string()).collect();
            let nmm: Vec<String> = (3..6).map(|i| (z[i] * 1000.0).to_string()).collect();
            writeln!(units, "{},{},{},{}", c.index, k as f64 * period * 1000.0, lbf.join(","), nmm.join(","))
                .expect("text");
        }
    }
    std::fs::write(format!("{dir}/lbf-nmm.csv"), units).expect("write");
    let bias = [0.0, 0.0, 2.0, 0.05, 0.0, 0.0];
    let last = &session.contacts().last().expect("contacts").readings;
    let mean = last.iter().fold(contact_ekf::model::state::Wrench::zeros(), |a, z| a + z) / last.len() as f64;
    let mut biased = format!("contact,{}\n", contact_ekf::model::state::CHANNELS.join(","));
    let row = |out: &mut String, contact: usize, z: [f64; 6]| {
        let v: Vec<String> = z.iter().map(|v| v.to_string()).collect();
        writeln!(out, "{contact},{}", v.join(",")).expect("text");
    };
    for z in last.iter().take(100) {
        row(&mut biased, 1, std::array::from_fn(|i| z[i] - mean[i] + bias[i]));
    }
    for c in session.contacts() {
        for (k, z) in c.readings.iter().enumerate() {
            let mut v: [f64; 6] = std::array::from_fn(|i| z[i] + bias[i]);
            if c.index == 1 && (k == 50 || k == 120) {
                v[1] += if k == 50 { 40.0 } else { -40.0 };
            }
            row(&mut biased, c.index, v);
        }
    }
    std::fs::write(format!("{dir}/biased-with-tare.csv"), biased).expect("write");
}
