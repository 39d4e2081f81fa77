//! `optctl scenario --template URDF` prints a starter scenario that runs as is: saved to a
//! scratch folder (far from the URDF) it simulates without a warning, starts on its
//! reference and keeps the reference inside the joints' position and velocity limits.

mod common;

use common::{optctl, repo, scratch_dir, stdout};

/// Template of `urdf`, saved as `<name>/scenario.toml`, run with --deny-warnings.
fn template_runs(urdf: &str, name: &str) {
    let path = repo(urdf);
    let o = optctl(&["scenario", "--template", path.to_str().unwrap()]);
    assert!(o.status.success(), "{o:?}");
    let text = stdout(&o);
    let dir = scratch_dir(name);
    let file = dir.join("scenario.toml");
    std::fs::write(&file, &text).unwrap();
    let out = dir.join("out");
    let o = optctl(&[
        "simulate",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--deny-warnings",
        "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(0), "{text}\n{o:?}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert!(
        summary["warnings"].as_array().unwrap().is_empty(),
        "{summary}"
    );
    // Started on the reference position with a 0.01 velocity error that decays at the
    // designed rates: the error stays far below the reference's amplitude.
    let rms = summary["rms_tracking_error"].as_f64().unwrap();
    assert!(rms > 0.0 && rms < 2e-3, "rms {rms}");
    check_reference(&text, &summary);
}

/// The reference's offset, amplitude and peak velocity against the URDF limits the
/// model reports in the template's comment lines.
fn check_reference(text: &str, summary: &serde_json::Value) {
    let value: toml::Value = toml::from_str(text).unwrap();
    let r = &value["reference"];
    let f = |k: &str| -> Vec<f64> {
        r[k].as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_float().unwrap())
            .collect()
    };
    let (off, amp, hz) = (f("offset"), f("amplitude"), f("freq_hz"));
    let joints = summary["joints"].as_array().unwrap();
    assert_eq!(off.len(), joints.len());
    for (c, j) in joints.iter().enumerate() {
        let j = j.as_str().unwrap();
        let line = text
            .lines()
            .find(|l| l.starts_with(&format!("#   {j} ")))
            .unwrap_or_else(|| panic!("no comment line for {j}"));
        let nums: Vec<f64> = line
            .split(|ch: char| ch == '[' || ch == ']' || ch == ',' || ch.is_whitespace())
            .filter_map(|w| w.parse().ok())
            .collect();
        assert!(amp[c] > 0.0, "{j}");
        if nums.len() == 4 {
            let (lo, hi, vel) = (nums[0], nums[1], nums[2]);
            assert!(off[c] - amp[c] > lo && off[c] + amp[c] < hi, "{j}: {line}");
            assert!(
                2.0 * std::f64::consts::PI * hz[c] * amp[c] <= 0.5 * vel + 1e-12,
                "{j}"
            );
        }
    }
    // q(0) = q_r(0) = offset + amplitude sin(phase), phase -pi/2.
    let phase = f("phase");
    let q0: Vec<f64> = value["initial"]["q"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_float().unwrap())
        .collect();
    for c in 0..off.len() {
        assert!(
            (q0[c] - (off[c] + amp[c] * phase[c].sin())).abs() < 1e-15,
            "q0[{c}]"
        );
        assert!((phase[c] + std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    }
}

#[test]
fn panda_arm_template_runs_without_warning() {
    template_runs("fixtures/panda_arm.urdf", "template-panda");
}

#[test]
fn ur5_template_runs_without_warning() {
    template_runs("fixtures/ur5_robot.urdf", "template-ur5");
}

#[test]
fn so100_template_runs_without_warning() {
    template_runs("fixtures/corpus/so100.urdf", "template-so100");
}

#[test]
fn bad_rate_is_bad_input() {
    let path = repo("fixtures/panda_arm.urdf");
    let o = optctl(&[
        "scenario",
        "--template",
        path.to_str().unwrap(),
        "--lambda-q",
        "-1",
    ]);
    assert_eq!(o.status.code(), Some(2), "{o:?}");
}
