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
