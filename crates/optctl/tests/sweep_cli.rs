//! `optctl sweep`: --jobs 1, --jobs 2 and three merged shards write byte-identical runs.csv
//! (and merge recomputes the other files to those of the unsharded run); bad input exits 2.

mod common;

use std::path::Path;

use common::{assert_success, command, scratch, scratch_dir};

/// A small sweep of the paper's Fig. 4 arm: plant mass x initial angle x noise, three laws.
const SWEEP: &str = r#"
sampling = "grid"
seed = 11
laws = ["optimal", "adaptive", "pd-plus"]
keep = "worst:2"

[[vary]]
key = "plant.m2"
values = [8.0, 10.0, 14.0]

[[vary]]
key = "initial.q[0]"
values = [0.5, 1.5]

[[vary]]
key = "noise.q_std"
values = [0.0, 0.002]

[base]
duration = 1.0
log_rate = 50.0
[base.plant]
model = "paper-two-link"
[base.controller]
law = "adaptive"
unknown = ["link2.m"]
k_theta = 3.0
thetahat0 = [1.0]
[base.weights]
Q = 100.0
R = 0.02
[base.initial]
q = [1.0, 1.0]
[base.integrator]
control_rate = 200.0
rtol = 1e-8
atol = 1e-10
"#;

fn sweep(file: &Path, out: &Path, extra: &[&str]) {
    let o = command()
        .arg("sweep")
        .arg(file)
        .arg("--out")
        .arg(out)
        .args(extra)
        .output()
        .unwrap();
    assert_success("sweep", &o);
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap()
}

#[test]
fn jobs_and_merged_shards_give_byte_identical_runs() {
    let file = scratch("sweep_cli.toml", SWEEP);
    let one = scratch_dir("sweep_jobs1");
    let two = scratch_dir("sweep_jobs2");
    sweep(&file, &one, &["--jobs", "1"]);
    sweep(&file, &two, &["--jobs", "2"]);
    let runs = read(&one.join("runs.csv"));
    assert_eq!(runs, read(&two.join("runs.csv")));
    // 12 runs x 3 laws, a header, no failures (`diverged` false, `reason` empty).
    assert_eq!(runs.lines().count(), 37);
    assert!(
        runs.lines().skip(1).all(|l| l.ends_with(",false,")),
        "{runs}"
    );
    let mut shards = Vec::new();
    for i in 0..3 {
        let d = scratch_dir(&format!("sweep_shard{i}"));
        sweep(&file, &d, &["--jobs", "2", "--shard", &format!("{i}/3")]);
        shards.push(d);
    }
    let merged = scratch_dir("sweep_merged");
    let o = command()
        .args(["sweep", "merge"])
        .args(shards.iter().rev())
        .arg("--out")
        .arg(&merged)
        .output()
        .unwrap();
    assert_success("sweep merge", &o);
    for f in [
        "runs.csv",
        "traces.csv",
        "summary.json",
        "sweep.json",
        "laws_box.svg",
    ] {
        assert_eq!(read(&one.join(f)), read(&merged.join(f)), "{f}");
    }
    let kept: Vec<_> = std::fs::read_dir(merged.join("kept")).unwrap().collect();
    assert_eq!(kept.len(), 2);
    let s: serde_json::Value = serde_json::from_str(&read(&one.join("summary.json"))).unwrap();
    let p = &s["laws"]["adaptive"]["metrics"]["rms_tracking_error"];
    let (p5, p50, p95) = (
        p["p5"].as_f64().unwrap(),
        p["p50"].as_f64().unwrap(),
        p["p95"].as_f64().unwrap(),
    );
    assert!(0.0 < p5 && p5 <= p50 && p50 <= p95, "{p}");
    assert_eq!(s["laws"]["pd-plus"]["fraction_stable"].as_f64(), Some(1.0));
}

#[test]
fn a_bad_sweep_exits_2() {
    let file = scratch(
        "sweep_bad.toml",
        &SWEEP.replace("\"pd-plus\"", "\"pd-pluss\""),
    );
    let d = scratch_dir("sweep_bad");
    let o = command()
        .arg("sweep")
        .arg(&file)
        .arg("--out")
        .arg(&d)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("pd-pluss"));
    let o = command()
        .arg("sweep")
        .arg(&file)
        .args(["--out", "x", "--shard", "3/3"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
}
