//! `optctl simulate` writes run.json, scenario.resolved.toml and animation.html; `optctl
//! animate RUN_DIR` rebuilds the same page from the folder; unresolved meshes are warnings;
//! a folder without run.json is bad input (exit 2).

mod common;

use common::{assert_success, command, repo, scratch, scratch_dir, stderr};

#[test]
fn simulate_writes_the_run_files_and_animate_rebuilds_the_page() {
    let urdf = repo("fixtures/panda_arm.urdf");
    let text = std::fs::read_to_string(repo("fixtures/panda-sine-payload.toml"))
        .unwrap()
        .replace("duration = 10.0", "duration = 0.5")
        .replace(
            "\"panda_arm.urdf\"",
            &format!("{:?}", urdf.display().to_string()),
        );
    let scenario = scratch("animate_panda.toml", &text);
    let dir = scratch_dir("animate_panda");
    let out = command()
        .args(["simulate", "--quiet", "--out"])
        .arg(&dir)
        .arg(&scenario)
        .output()
        .unwrap();
    assert_success("simulate", &out);
    // No mesh path: every Panda mesh is a package:// URI that does not resolve.
    let err = stderr(&out);
    assert!(
        err.contains("warning: link 'panda_link0': mesh package://"),
        "{err}"
    );
    let run: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("run.json")).unwrap()).unwrap();
    assert_eq!(
        run["urdf"].as_str().unwrap(),
        urdf.canonicalize().unwrap().to_str().unwrap()
    );
    assert_eq!(run["scenario"], "scenario.resolved.toml");
    assert_eq!(run["mesh_path"], serde_json::json!([]));
    let resolved = std::fs::read_to_string(dir.join("scenario.resolved.toml")).unwrap();
    assert!(resolved.contains("duration = 0.5"), "{resolved}");
    let page = std::fs::read_to_string(dir.join("animation.html")).unwrap();
    // 0.5 s at 60 frames/s: 31 frames.
    assert!(page.contains("\"frames\":31"));
    assert!(page.contains("\"joints\":[\"panda_joint1\""));

    let rebuilt = dir.join("again.html");
    let out = command()
        .args(["animate"])
        .arg(&dir)
        .arg("--out")
        .arg(&rebuilt)
        .output()
        .unwrap();
    assert_success("animate", &out);
    assert_eq!(std::fs::read_to_string(&rebuilt).unwrap(), page);

    let empty = scratch_dir("animate_empty");
    let out = command().arg("animate").arg(&empty).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("run.json"), "{}", stderr(&out));
}

/// The paper's arm (the default Fig. 3 run) has no URDF: simulate writes one for the page
/// (link lengths of the scenario) and animates the paper's absolute angles.
#[test]
fn the_paper_arm_is_animated_from_a_generated_urdf() {
    let dir = scratch_dir("animate_paper");
    let out = command()
        .args(["simulate", "--quiet", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert_success("simulate", &out);
    let run: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("run.json")).unwrap()).unwrap();
    assert_eq!(run["paper_arm"], true);
    let urdf = dir.join("paper_two_link.urdf").canonicalize().unwrap();
    assert_eq!(run["urdf"].as_str().unwrap(), urdf.to_str().unwrap());
    let text = std::fs::read_to_string(&urdf).unwrap();
    // The paper's l1 = 1 m: joint 2 sits 1 m up link 1.
    assert!(
        text.contains("<origin xyz=\"0 0 1.0\"/><axis xyz=\"0 1 0\"/>"),
        "{text}"
    );
    let page = std::fs::read_to_string(dir.join("animation.html")).unwrap();
    assert!(page.contains("\"joints\":[\"q1\",\"q2\"]"));
    assert!(!stderr(&out).contains("warning"), "{}", stderr(&out));
}
