//! Real sensor data: logs in other formats and units, a tare segment, spikes
//! gated out, and runs that are never called identified when the numbers
//! say otherwise. Checked against the truth of the simulation each log
//! was made from.

// In WebAssembly (`wasm-pack test --node`) each `#[test]` is a wasm-bindgen test.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use contact_ekf::analysis::verdict::RunStatus;
use contact_ekf::run::config::ScenarioConfig;
use contact_ekf::run::scenario::run_scenario;

fn config(v: serde_json::Value) -> ScenarioConfig {
    serde_json::from_value(v).unwrap()
}

#[test]
fn nonsense_is_never_counted_as_identified() {
    // A 1e5 N bias on Fy: P shrinks as ever, but α goes to 243,848°.
    let r = run_scenario(&config(serde_json::json!({
        "preset": "paper-seq1", "mismatch": { "sensor_bias": [0, 1e5, 0, 0, 0, 0] }, "samples_per_contact": 20
    })))
    .unwrap();
    assert_eq!((r.identified, r.status, r.identified_at), (false, RunStatus::Diverged, None));
    assert!(r.status_note.contains("α = 2.44e5° lies outside −180…180°"), "{}", r.status_note);
    // The run stops where it diverged, instead of choosing moves on nonsense.
    assert_eq!(r.contacts_used, 1);
    // A 100 N bias: F comes out negative.
    let r = run_scenario(&config(serde_json::json!({
        "preset": "paper-seq1", "mismatch": { "sensor_bias": [0, 100, 0, 0, 0, 0] }
    })))
    .unwrap();
    assert_eq!((r.identified, r.status), (false, RunStatus::Diverged));
    assert!(r.status_note.contains("F = −51.3 N lies outside 0…1.00e6 N"), "{}", r.status_note);
    // The presets, and a small bias, stay identified.
    for preset in ["paper-seq1", "paper-seq2", "experiment"] {
        let r = run_scenario(&config(serde_json::json!({ "preset": preset }))).unwrap();
        assert_eq!((r.identified, r.status), (true, RunStatus::Identified), "{preset}");
        assert_eq!(r.status_note, "P determines every state");
    }
}

#[test]
fn readings_far_from_the_model_are_inconsistent_not_identified() {
    // R ten times too small: NIS about 300 a sample, 100 times the 3 expected.
    let sim = run_scenario(&config(
        serde_json::json!({ "preset": "paper-seq1", "measurement_sigma": [0.02, 0.02, 0.02, 0.0005, 0.0005, 0.0005] }),
    ))
    .unwrap();
    let nis = sim.consistency.unwrap().nis.value;
    assert!(nis > 300.0, "{nis}");
    assert_eq!((sim.identified, sim.status, sim.identified_at), (false, RunStatus::Inconsistent, None));
    assert!(
        sim.status_note.starts_with("The readings disagree with the model: the mean NIS is"),
        "{}",
        sim.status_note
    );
}

/// Paper sequence 1 as a sensor would log it: each contact's readings, the
/// moves made, and the truth after the last contact (user units).
fn recorded_run() -> (Vec<Vec<[f64; 6]>>, serde_json::Value, [f64; 6]) {
    use contact_ekf::run::session::Session;
    let config = config(serde_json::json!({ "preset": "paper-seq1" }));
    let mut s = Session::new(config.resolve().unwrap()).unwrap();
    s.run().unwrap();
    let contacts: Vec<Vec<[f64; 6]>> =
        s.contacts().iter().map(|c| c.readings.iter().map(|z| std::array::from_fn(|i| z[i])).collect()).collect();
    let moves: Vec<_> = s.contacts().iter().filter_map(|c| c.change.clone()).collect();
    let t = s.contacts().last().unwrap().truth.unwrap();
    let to_user = contact_ekf::model::state::TO_USER;
    (contacts, serde_json::to_value(moves).unwrap(), std::array::from_fn(|i| t[i] * to_user[i]))
}

/// A log with a +2 N bias on Fz and +0.05 N·m on Mx, two 40 N spikes on Fy
/// in the first contact, and `tare` unloaded samples before it (the bias
/// plus the sensor's noise, taken from the last contact's scatter).
fn biased_log(tare: usize) -> (Vec<Vec<[f64; 6]>>, serde_json::Value, [f64; 6]) {
    let (mut contacts, moves, truth) = recorded_run();
    let bias = [0.0, 0.0, 2.0, 0.05, 0.0, 0.0];
    let last = contacts.last().unwrap().clone();
    let mean: [f64; 6] = std::array::from_fn(|i| last.iter().map(|z| z[i]).sum::<f64>() / last.len() as f64);
    let unloaded: Vec<[f64; 6]> = last.iter().take(tare).map(|z| std::array::from_fn(|i| z[i] - mean[i])).collect();
    for z in contacts.iter_mut().flatten() {
        for i in 0..6 {
            z[i] += bias[i];
        }
    }
    contacts[0][50][1] += 40.0;
    contacts[0][120][1] -= 40.0;
    let mut first: Vec<[f64; 6]> = unloaded.iter().map(|z| std::array::from_fn(|i| z[i] + bias[i])).collect();
    first.extend(contacts[0].iter().copied());
    contacts[0] = first;
    (contacts, moves, truth)
}

fn run_log(
    contacts: &[Vec<[f64; 6]>],
    moves: &serde_json::Value,
    extra: serde_json::Value,
) -> contact_ekf::run::scenario::ScenarioResult {
    let mut v = serde_json::json!({ "preset": "paper-seq1", "measurements": contacts, "moves": moves });
    for (k, x) in extra.as_object().unwrap() {
        v[k] = x.clone();
    }
    run_scenario(&config(v)).unwrap()
}

#[test]
fn a_tare_segment_and_a_gate_recover_the_truth_from_a_biased_log_with_spikes() {
    let (contacts, moves, truth) = biased_log(100);
    let err = |r: &contact_ekf::run::scenario::ScenarioResult| {
        let e = r.contacts.last().unwrap().estimate.to_array();
        std::array::from_fn::<f64, 6, _>(|i| e[i] - truth[i])
    };
    // As the log is, the tare segment filtered as if in contact: F and the
    // angles are far off, and nothing says identified.
    let plain = run_log(&contacts, &moves, serde_json::json!({}));
    let e = err(&plain);
    assert!(e[0].abs() > 0.3, "F error {}", e[0]);
    assert!(!plain.identified, "{:?}", plain.status);
    // The first 100 samples as the tare: the bias is subtracted and R comes
    // from the unloaded readings; the gate keeps the two spikes out.
    let fixed = run_log(&contacts, &moves, serde_json::json!({ "tare": { "samples": 100 }, "gate": 0.999 }));
    assert_eq!(fixed.status, RunStatus::Identified, "{}", fixed.status_note);
    let e = err(&fixed);
    let sd = fixed.contacts.last().unwrap().std.to_array();
    for i in 0..6 {
        assert!(e[i].abs() < 4.0 * sd[i], "state {i}: error {} against σ {}", e[i], sd[i]);
    }
    assert!(fixed.contacts[0].gated >= 2, "gated {}", fixed.contacts[0].gated);
    assert!(fixed.contacts.iter().map(|c| c.gated).sum::<usize>() <= 10);
    assert_eq!(fixed.contacts[0].samples, contacts[0].len() - 100);
    assert!(fixed.consistency.unwrap().nis.value < 4.0);
    // Without the gate the spikes pull the estimate; the tare alone is not enough.
    let tare_only = run_log(&contacts, &moves, serde_json::json!({ "tare": { "samples": 100 } }));
    assert!(tare_only.consistency.unwrap().nis.value > fixed.consistency.unwrap().nis.value);
    // The same tare as a separate recording gives the same run.
    let readings: Vec<[f64; 6]> = contacts[0][..100].to_vec();
    let mut rest = contacts.clone();
    rest[0].drain(..100);
    let separate = run_log(&rest, &moves, serde_json::json!({ "tare": { "readings": readings }, "gate": 0.999 }));
    assert_eq!(separate.fingerprint, fixed.fingerprint);
}

#[test]
fn a_bad_tare_or_gate_is_refused_by_name() {
    let (contacts, moves, _) = biased_log(10);
    let refused = |extra: serde_json::Value| {
        let mut v = serde_json::json!({ "preset": "paper-seq1", "measurements": contacts, "moves": moves });
        for (k, x) in extra.as_object().unwrap() {
            v[k] = x.clone();
        }
        run_scenario(&config(v)).unwrap_err().to_string()
    };
    assert!(refused(serde_json::json!({ "gate": 1.0 }))
        .starts_with("gate must be a probability from 0.5 up to, not including, 1"));
    assert!(refused(serde_json::json!({ "gate": 0.2 })).starts_with("gate must be"));
    assert!(refused(serde_json::json!({ "tare": { "samples": 1 } })).starts_with("tare.samples must lie in 2..="));
    assert!(refused(serde_json::json!({ "tare": { "samples": 100000 } })).starts_with("tare.samples must lie in 2..="));
    assert!(refused(serde_json::json!({ "tare": {} })).starts_with("tare: give exactly one of samples"));
    assert!(refused(serde_json::json!({ "tare": { "readings": [[0, 0, 0, 0, 0, 0]] } }))
        .starts_with("tare.readings must hold from 2"));
    let stuck = vec![[0.0, 0.1, 0.2, 0.3, 0.0, 0.0]; 5];
    let e = refused(serde_json::json!({ "tare": { "readings": stuck } }));
    assert!(e.starts_with("tare: the unloaded readings of Fy never vary, so R cannot come from them"), "{e}");
    let sim = run_scenario(&config(serde_json::json!({ "tare": { "samples": 10 } }))).unwrap_err().to_string();
    assert!(sim.starts_with("tare: only recorded measurements take it"), "{sim}");
}

use contact_ekf::run::csv::{import_wrench_csv, ImportOptions, WrenchImport};

fn options(v: serde_json::Value) -> ImportOptions {
    serde_json::from_value(v).unwrap()
}

/// One contact's readings written as a log: `header`, then per sample
/// `row(k, z)`, after `preamble` lines.
fn log(preamble: &str, header: &str, rows: &[[f64; 6]], row: impl Fn(usize, &[f64; 6]) -> String) -> String {
    let mut out = String::from(preamble);
    out.push_str(header);
    out.push('\n');
    for (k, z) in rows.iter().enumerate() {
        out.push_str(&row(k, z));
        out.push('\n');
    }
    out
}

/// The import's first contact equals `rows` to `tolerance` (N and N·m).
fn same_readings(import: &WrenchImport, rows: &[[f64; 6]], tolerance: f64) {
    assert_eq!(import.measurements.len(), 1);
    assert_eq!(import.measurements[0].len(), rows.len());
    for (a, b) in import.measurements[0].iter().zip(rows) {
        for c in 0..6 {
            assert!((a[c] - b[c]).abs() <= tolerance, "channel {c}: {} against {}", a[c], b[c]);
        }
    }
}

#[test]
fn logs_in_each_format_and_unit_read_as_the_same_readings_in_si() {
    let (contacts, _, _) = recorded_run();
    let rows = &contacts[0];
    // ATI Net F/T: metadata lines, Status and RDT columns, Tx..Tz, raw
    // counts (1,000,000 per N and per N·m), a clock-time column.
    let ati = log(
        "Net F/T Data Log\nSerial Number:,FT12345\nCalibration:,FT12345 SI-65-5\nCounts per Force:,1000000\n\
         Counts per Torque:,1000000\nForce Units:,N\nTorque Units:,N-m\n\n",
        "Status (hex),RDT Sequence,F/T Sequence,Fx,Fy,Fz,Tx,Ty,Tz,Time",
        rows,
        |k, z| {
            let c: Vec<String> = z.iter().map(|v| format!("{}", (v * 1e6).round())).collect();
            format!("0x00000000,{},{},{},10:15:{:02}.{:03} AM", 1000 + k, 2000 + k, c.join(","), k / 1000, k % 1000)
        },
    );
    let counts = options(
        serde_json::json!({ "force_unit": "counts", "torque_unit": "counts", "counts_per_force": 1e6, "counts_per_torque": 1e6 }),
    );
    let read = import_wrench_csv(&ati, &counts).unwrap();
    same_readings(&read, rows, 5e-7);
    assert_eq!(read.header_line, 9);
    assert_eq!(read.sample_period_s, None);
    let roles: Vec<&str> = read.columns.iter().map(|c| c.role.as_str()).collect();
    assert_eq!(roles, ["ignored", "ignored", "ignored", "Fx", "Fy", "Fz", "Mx", "My", "Mz", "ignored"]);
    // Without the counts, the file is refused by name, never read as SI.
    let e = import_wrench_csv(&ati, &options(serde_json::json!({ "force_unit": "counts" }))).unwrap_err();
    assert_eq!(
        e.to_string(),
        "line 9, column 4 (Fx): the column is in counts: give counts_per_force, the sensor's counts per newton"
    );

    // ROS's `rostopic echo -p` of a WrenchStamped topic at 1 kHz: times in ns.
    let ros = log(
        "",
        "%time,field.header.seq,field.header.stamp,field.header.frame_id,field.wrench.force.x,field.wrench.force.y,\
         field.wrench.force.z,field.wrench.torque.x,field.wrench.torque.y,field.wrench.torque.z",
        rows,
        |k, z| {
            let t = 1_700_000_000_000_000_000u64 + k as u64 * 1_000_000;
            let v: Vec<String> = z.iter().map(|v| v.to_string()).collect();
            format!("{},{k},{t},ft_sensor,{}", t + 350_000, v.join(","))
        },
    );
    let read = import_wrench_csv(&ros, &ImportOptions::default()).unwrap();
    same_readings(&read, rows, 0.0);
    assert!((read.sample_period_s.unwrap() - 0.001).abs() < 1e-9, "{:?}", read.sample_period_s);

    // Units in the header, each converted to SI.
    for (force, f, torque, t) in [
        ("N", 1.0, "N·mm", 1e-3),
        ("lbf", 4.4482216152605, "lbf·in", 0.1129848290276167),
        ("kN", 1000.0, "N-cm", 0.01),
        ("N", 1.0, "ft-lbf", 1.3558179483314004),
    ] {
        let header = format!("t (ms),Fx ({force}),Fy ({force}),Fz ({force}),Mx [{torque}],My [{torque}],Mz [{torque}]");
        let text = log("# a lab's own logger\n", &header, rows, |k, z| {
            let scaled: Vec<String> = (0..6).map(|c| (z[c] / if c < 3 { f } else { t }).to_string()).collect();
            format!("{},{}", k as f64 * 5.0, scaled.join(","))
        });
        let read = import_wrench_csv(&text, &ImportOptions::default()).unwrap();
        same_readings(&read, rows, 1e-12);
        assert!((read.sample_period_s.unwrap() - 0.005).abs() < 1e-12);
        assert_eq!(read.columns[4].unit, torque.replace('-', "·").replace("ft·lbf", "lbf·ft"));
        assert!(!read.columns[4].assumed);
    }

    // An unknown unit, or a force unit on a torque, is refused.
    let bad = |header: &str| {
        import_wrench_csv(&format!("{header}\n1,2,3,4,5,6\n"), &ImportOptions::default()).unwrap_err().to_string()
    };
    assert_eq!(
        bad("Fx,Fy,Fz,Mx (N·dm),My,Mz"),
        "line 1, column 4 (Mx (N·dm)): unknown torque unit \"N·dm\"; expected N·m, N·mm, N·cm, lbf·in, lbf·ft or counts"
    );
    assert_eq!(
        bad("Fx,Fy,Fz,Mx (N),My,Mz"),
        "line 1, column 4 (Mx (N)): \"N\" is not a torque unit; expected N·m, N·mm, N·cm, lbf·in, lbf·ft or counts"
    );
    assert_eq!(
        bad("Fx (g),Fy,Fz,Mx,My,Mz"),
        "line 1, column 1 (Fx (g)): unknown force unit \"g\"; expected N, kN, lbf or counts"
    );
}

#[test]
fn columns_a_log_names_its_own_way_are_mapped_by_hand() {
    let (contacts, _, _) = recorded_run();
    let rows = &contacts[0][..20];
    let text = log("", "time_s;force_1;force_2;force_3;moment_1;moment_2;moment_3", rows, |k, z| {
        let v: Vec<String> = z.iter().map(|v| v.to_string()).collect();
        format!("{};{}", k as f64 * 0.002, v.join(";"))
    });
    let header = contact_ekf::run::csv::wrench_csv_header(&text, &ImportOptions::default()).unwrap();
    assert_eq!((header.line, header.names.len()), (1, 7));
    assert_eq!(header.unmatched, ["Fx", "Fy", "Fz", "Mx", "My", "Mz"]);
    let e = import_wrench_csv(&text, &ImportOptions::default()).unwrap_err();
    assert!(e.to_string().starts_with("line 1: the header has no Fx column"), "{e}");
    assert!(e.to_string().ends_with("its columns are \"time_s\", \"force_1\", \"force_2\", \"force_3\", \"moment_1\", \"moment_2\", \"moment_3\""), "{e}");
    let map = options(serde_json::json!({ "columns": {
        "t": "time_s", "Fx": "force_1", "Fy": "force_2", "Fz": "force_3", "Mx": "moment_1", "My": "moment_2", "Mz": "moment_3"
    } }));
    assert!(contact_ekf::run::csv::wrench_csv_header(&text, &map).unwrap().unmatched.is_empty());
    let read = import_wrench_csv(&text, &map).unwrap();
    same_readings(&read, rows, 0.0);
    assert!((read.sample_period_s.unwrap() - 0.002).abs() < 1e-12);
    let e = import_wrench_csv(&text, &options(serde_json::json!({ "columns": { "Fx": "force_9" } }))).unwrap_err();
    assert!(e.to_string().starts_with("columns.Fx: the header (line 1) has no column \"force_9\""), "{e}");
    // One column mapped twice is refused by name.
    let twice = options(serde_json::json!({ "columns": { "Fx": "force_1", "Fy": "force_1" } }));
    let e = import_wrench_csv(&text, &twice).unwrap_err();
    assert_eq!(e.to_string(), "columns.Fy: \"force_1\" is mapped to Fx already; each column holds one quantity");
    // A key that is no column is refused as the API reads options.
    let plain: contact_ekf::run::plain::Plain =
        serde_json::from_value(serde_json::json!({ "columns": { "Fw": "force_1" } })).unwrap();
    let e = plain.read::<ImportOptions>().unwrap_err();
    assert!(
        e.to_string()
            .contains("unknown field `Fw`, expected one of `Fx`, `Fy`, `Fz`, `Mx`, `My`, `Mz`, `t`, `contact`"),
        "{e}"
    );
}

#[test]
fn torques_in_newton_millimetres_are_no_longer_taken_as_newton_metres() {
    let (contacts, moves, truth) = recorded_run();
    let text = |c: &[[f64; 6]]| {
        log("", "Fx (N),Fy (N),Fz (N),Mx (N·mm),My (N·mm),Mz (N·mm)", c, |_, z| {
            (0..6).map(|i| (z[i] * if i < 3 { 1.0 } else { 1000.0 }).to_string()).collect::<Vec<_>>().join(",")
        })
    };
    let imported: Vec<Vec<[f64; 6]>> = contacts
        .iter()
        .map(|c| import_wrench_csv(&text(c), &ImportOptions::default()).unwrap().measurements.remove(0))
        .collect();
    let right = run_log(&imported, &moves, serde_json::json!({}));
    assert_eq!(right.status, RunStatus::Identified);
    let y = right.contacts.last().unwrap().estimate.y;
    assert!((y - truth[4]).abs() < 0.0005, "y {y} against {}", truth[4]);
    // The same numbers taken as N·m, as the importer once did: y and z come
    // out hundreds of millimetres off, and the run is not called identified.
    let misread: Vec<Vec<[f64; 6]>> = contacts
        .iter()
        .map(|c| c.iter().map(|z| std::array::from_fn(|i| z[i] * if i < 3 { 1.0 } else { 1000.0 })).collect())
        .collect();
    let wrong = run_log(&misread, &moves, serde_json::json!({}));
    assert!(!wrong.identified, "{:?}", wrong.status);
}

#[test]
fn a_covariance_indefinite_by_its_own_scale_stops_the_run_and_nees_is_never_infinite() {
    // R on Fz 1e-7, two million times smaller than the noise: the prior's
    // scale showed P as a covariance, its own diagonal shows it is not
    // (the fuzzer's seed 22, case 34482).
    let e = run_scenario(&config(serde_json::json!({
        "truth": { "alpha_deg": 29.82393122274132, "beta_deg": 7.898776085612983, "gamma_deg": -6.781682191177307, "y": 0.0021613911545550393 },
        "initial": { "force": 6.494010069834155 }, "seed": 378, "strategy": "random",
        "measurement_sigma": [0.2, 0.2, 1e-7, 0.01, 0.01, 0.01]
    })))
    .unwrap_err();
    assert!(
        e.to_string().contains("P is no longer a covariance (smallest eigenvalue of P scaled by its own diagonal: "),
        "{e}"
    );
    // A prior σ of 1e-154: its NEES overflowed to NaN; now it is absent
    // (cases 7010 and 16489).
    for cfg in [
        serde_json::json!({ "samples_per_contact": 298, "prior_sigma": { "beta_deg": 1e-154 } }),
        serde_json::json!({ "seed": 580, "covariance_update": "standard", "prior_sigma": { "alpha_deg": 1e-154 } }),
    ] {
        if let Ok(r) = run_scenario(&config(cfg)) {
            for c in &r.contacts {
                assert!(c.nees.is_none_or(|n| n.value.is_finite()), "{:?}", c.nees);
            }
        }
    }
}
