//! The command-line tool (`--features cli`): every pinned fingerprint of
//! `tests/data/fingerprints.json` (which the Node tests hold equal to the
//! WebAssembly package's) comes out of `contact-ekf` too, on one thread and
//! on several; recorded CSV files are read; bad input is an error message
//! and a failing exit, not a panic.
#![cfg(feature = "cli")]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn data(file: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(file)
}

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_contact-ekf")).args(args).output().unwrap()
}

fn fingerprint(out: &Output) -> String {
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let value: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    value["fingerprint"].as_str().unwrap().to_string()
}

#[test]
fn the_cli_gives_the_pinned_fingerprints_whatever_the_thread_count() {
    let pinned: Vec<serde_json::Value> =
        serde_json::from_str(&std::fs::read_to_string(data("fingerprints.json")).unwrap()).unwrap();
    let dir = std::env::temp_dir().join(format!("contact-ekf-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (n, entry) in pinned.iter().enumerate() {
        let want = entry["fingerprint"].as_str().unwrap();
        let config = dir.join(format!("config-{n}.json"));
        if let Some(mc) = entry.get("monte_carlo") {
            std::fs::write(&config, mc.to_string()).unwrap();
            let path = config.to_str().unwrap();
            for threads in ["1", "2", "3"] {
                let out = run(&["montecarlo", path, "--threads", threads]);
                assert_eq!(fingerprint(&out), want, "{mc} on {threads} threads");
                assert!(String::from_utf8_lossy(&out.stderr).contains("runs (100%)"));
            }
        } else {
            std::fs::write(&config, entry["config"].to_string()).unwrap();
            let path = config.to_str().unwrap();
            let out = match entry.get("csv").and_then(|c| c.as_str()) {
                Some(csv) => run(&["scenario", path, "--csv", data(csv).to_str().unwrap()]),
                None => run(&["scenario", path]),
            };
            assert_eq!(fingerprint(&out), want, "{entry}");
        }
    }
    // --out writes the same result to a file.
    let config = dir.join("config-0.json");
    let file = dir.join("result.json");
    let out = run(&["scenario", config.to_str().unwrap(), "--out", file.to_str().unwrap()]);
    assert!(out.status.success() && out.stdout.is_empty());
    let written: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    assert_eq!(written["fingerprint"], pinned[0]["fingerprint"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_input_is_a_message_and_a_failing_exit() {
    let dir = std::env::temp_dir().join(format!("contact-ekf-cli-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.json");
    std::fs::write(&bad, r#"{ "truth": { "alpha_deg": 95 } }"#).unwrap();
    let out = run(&["scenario", bad.to_str().unwrap()]);
    assert!(!out.status.success());
    assert_eq!(String::from_utf8_lossy(&out.stderr), "contact-ekf: truth.alpha_deg must lie in (0°, 90°), got 95\n");
    let out = run(&["montecarlo", bad.to_str().unwrap(), "--threads", "0"]);
    assert!(!out.status.success());
    // Threads beyond four a core are refused, with the bound.
    let good = dir.join("good.json");
    std::fs::write(&good, r#"{ "runs": 1 }"#).unwrap();
    let out = run(&["montecarlo", good.to_str().unwrap(), "--threads", "10000"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("--threads must be from 1 to "), "{err}");
    // An endless input is refused after its first 50 MB, not read whole.
    for args in [&["scenario", "/dev/zero"][..], &["scenario", bad.to_str().unwrap(), "--csv", "/dev/zero"]] {
        let out = run(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && err.contains("/dev/zero: more than 50 MB"), "{err}");
    }
    let out = run(&["scenario", dir.join("missing.json").to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&out.stderr).starts_with("contact-ekf: "), "{out:?}");
    std::fs::write(&bad, "{ not json").unwrap();
    let out = run(&["scenario", bad.to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("not JSON"), "{out:?}");
    // --help documents every flag.
    let help = String::from_utf8(run(&["montecarlo", "--help"]).stdout).unwrap();
    for flag in ["--threads", "--out", "CONFIG"] {
        assert!(help.contains(flag), "{help}");
    }
    let help = String::from_utf8(run(&["scenario", "--help"]).stdout).unwrap();
    assert!(help.contains("--csv") && help.contains("--out"), "{help}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The `runScenario` result of `config` on `files` of `tests/data/logs`.
fn logged(config: &str, files: &[&str], import: Option<&str>) -> serde_json::Value {
    let dir = std::env::temp_dir().join(format!("contact-ekf-logs-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("config.json");
    std::fs::write(&path, config).unwrap();
    let paths: Vec<PathBuf> = files.iter().map(|f| data(&format!("logs/{f}"))).collect();
    let mut args = vec!["scenario", path.to_str().unwrap(), "--csv"];
    args.extend(paths.iter().map(|p| p.to_str().unwrap()));
    if let Some(import) = import {
        args.extend(["--import", import]);
    }
    let out = run(&args);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn sensor_logs_in_other_formats_and_units_give_the_same_run() {
    let moves = r#""moves": ["turn", {"tilt_deg": 26}, "reverse"]"#;
    let config = format!("{{{moves}}}");
    let n = |k: usize, name: &str| (1..=k).map(|i| format!("{name}-contact-{i}.csv")).collect::<Vec<_>>();
    let ati: Vec<String> = n(4, "ati-netft");
    let ros: Vec<String> = n(4, "ros");
    let counts =
        r#"{"force_unit": "counts", "torque_unit": "counts", "counts_per_force": 1e6, "counts_per_torque": 1e6}"#;
    let runs = [
        logged(&config, &ati.iter().map(String::as_str).collect::<Vec<_>>(), Some(counts)),
        logged(&config, &ros.iter().map(String::as_str).collect::<Vec<_>>(), None),
        logged(&config, &["lbf-nmm.csv"], None),
    ];
    for r in &runs {
        assert_eq!(r["status"], "identified", "{}", r["status_note"]);
        let e = &r["contacts"][3]["estimate"];
        // Paper sequence 1's last contact: F 5 N, α 64°, β −7°, γ −3°.
        assert!((e["force"].as_f64().unwrap() - 5.0).abs() < 0.01, "{e}");
        assert!((e["alpha_deg"].as_f64().unwrap() - 64.0).abs() < 0.5, "{e}");
    }
    // Counts rounded to whole numbers, lbf and N·mm: the same run to rounding.
    let alpha = |r: &serde_json::Value| r["contacts"][3]["estimate"]["alpha_deg"].as_f64().unwrap();
    assert!((alpha(&runs[0]) - alpha(&runs[1])).abs() < 1e-3);
    assert!((alpha(&runs[2]) - alpha(&runs[1])).abs() < 1e-9);
    // The ATI log says it holds counts: without the options it is refused, never read as newtons.
    let config_path = std::env::temp_dir().join(format!("contact-ekf-ati-{}.json", std::process::id()));
    std::fs::write(&config_path, "{}").unwrap();
    let path = data("logs/ati-netft-contact-1.csv");
    let out = run(&["scenario", config_path.to_str().unwrap(), "--csv", path.to_str().unwrap()]);
    assert!(!out.status.success());
    let said = String::from_utf8_lossy(&out.stderr);
    assert!(
        said.contains("line 4: the file says \"Counts per Force:,1000000\", but its header gives no units"),
        "{said}"
    );
    // A biased log with spikes: its tare segment and the gate recover the truth.
    let biased = logged(&config, &["biased-with-tare.csv"], None);
    assert_ne!(biased["status"], "identified");
    let f = biased["contacts"][3]["estimate"]["force"].as_f64().unwrap();
    assert!((f - 5.0).abs() > 0.5, "F {f}");
    let fixed =
        logged(&format!(r#"{{{moves}, "tare": {{"samples": 100}}, "gate": 0.999}}"#), &["biased-with-tare.csv"], None);
    assert_eq!(fixed["status"], "identified", "{}", fixed["status_note"]);
    assert_eq!(fixed["contacts"][0]["gated"], 2);
    let f = fixed["contacts"][3]["estimate"]["force"].as_f64().unwrap();
    assert!((f - 5.0).abs() < 0.01, "F {f}");
}
