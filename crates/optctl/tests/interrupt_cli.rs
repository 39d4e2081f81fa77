//! Ctrl-C during `optctl simulate`: SIGINT after about a second stops the run cleanly;
//! --out holds trajectory.csv up to the time reached and summary.json with
//! `"interrupted": true`, and the exit code is 130 (128 + SIGINT). A run that is not
//! interrupted says `"interrupted": false`.

mod common;

use std::time::{Duration, Instant};

use common::{command, optctl, scratch, scratch_dir};
use serde_json::Value;

/// The paper's Fig. 3 loop with fixed-step RK4 at h = 1e-5 s over 1000 s: 10^8 steps,
/// minutes of work, so an interrupt after a second lands mid-run.
const LONG: &str = r#"
name = "long"
duration = 1000.0
log_rate = 100.0

[plant]
model = "paper-two-link"

[weights]
Q = 100.0
R = 0.02

[initial]
q = [1.5707963267948966, 1.5707963267948966]

[integrator]
method = "rk4"
h = 1e-5
max_steps = 200000000
"#;

fn summary(dir: &std::path::Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn sigint_writes_the_partial_run_and_exits_130() {
    let file = scratch("interrupt-long.toml", LONG);
    let out = scratch_dir("interrupt-out");
    let child = command()
        .args([
            "simulate",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("spawn optctl");
    std::thread::sleep(Duration::from_millis(1000));
    let sent = Instant::now();
    let kill = std::process::Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .expect("kill -INT");
    assert!(kill.success());
    let o = child.wait_with_output().expect("wait");
    let stopped_within = sent.elapsed();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{err}");
    assert!(err.contains("interrupted at t ="), "{err}");
    // Stopped at the next step, not after the remaining minutes of work.
    assert!(
        stopped_within < Duration::from_secs(20),
        "{stopped_within:?}"
    );
    let s = summary(&out);
    assert_eq!(s["interrupted"], true, "{s}");
    let t_end = s["t_end"].as_f64().unwrap();
    assert!(t_end > 0.0 && t_end < 1000.0, "t_end {t_end}");
    // trajectory.csv: rows every 0.01 s from 0 up to the time reached.
    let csv = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    let times: Vec<f64> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(times[0], 0.0);
    let last = *times.last().unwrap();
    assert!(
        last <= t_end && t_end - last < 0.01 + 1e-9,
        "last row {last}, t_end {t_end}"
    );
    assert_eq!(times.len(), (last * 100.0).round() as usize + 1);
}

#[test]
fn a_finished_run_is_not_interrupted() {
    let out = scratch_dir("interrupt-none");
    let o = optctl(&["simulate", "--out", out.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{o:?}");
    let s = summary(&out);
    assert_eq!(s["interrupted"], false, "{s}");
    assert_eq!(s["t_end"].as_f64(), Some(10.0));
}
