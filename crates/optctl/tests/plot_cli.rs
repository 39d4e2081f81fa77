//! `optctl plot RUN_DIR [--log-error]` and the console text of a run that starts on its
//! reference (V0 = 0): `J/V0 = n/a (V0 = 0)`, no NaN or inf anywhere.

mod common;

use common::{assert_success, command, repo, scratch, scratch_dir, stderr, stdout};

fn on_reference() -> std::path::PathBuf {
    let text = std::fs::read_to_string(repo("crates/optctl-sim/scenarios/paper-fig4.toml"))
        .unwrap()
        .replace(
            "q = [1.5707963267948966, 1.5707963267948966]",
            "q = [0.0, 0.0]",
        )
        .replace("duration = 10.0", "duration = 0.5");
    scratch("plot_cli_on_reference.toml", &text)
}

#[test]
fn a_run_with_v0_zero_prints_no_nan_or_inf() {
    let dir = scratch_dir("plot_cli_v0");
    let out = command()
        .arg("simulate")
        .arg(on_reference())
        .args(["--quiet", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert_success("simulate", &out);
    let (o, e) = (stdout(&out), stderr(&out));
    assert!(o.contains("J/V0 = n/a (V0 = 0)"), "{o}");
    assert!(o.contains("link2.m = "), "{o}");
    for text in [&o, &e] {
        assert!(!text.contains("NaN") && !text.contains("inf"), "{text}");
    }
    for f in ["plots.svg", "summary.json", "trajectory.csv"] {
        let t = std::fs::read_to_string(dir.join(f)).unwrap();
        assert!(!t.contains("NaN") && !t.contains("inf"), "{f}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn plot_redraws_from_the_run_folder() {
    let dir = scratch_dir("plot_cli_redraw");
    let out = command()
        .arg("simulate")
        .arg(repo("crates/optctl-sim/scenarios/paper-fig4.toml"))
        .args(["--quiet", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert_success("simulate", &out);
    let first = std::fs::read_to_string(dir.join("plots.svg")).unwrap();
    std::fs::remove_file(dir.join("plots.svg")).unwrap();
    std::fs::remove_file(dir.join("plots.png")).unwrap();
    let out = command().arg("plot").arg(&dir).output().unwrap();
    assert_success("plot", &out);
    let again = std::fs::read_to_string(dir.join("plots.svg")).unwrap();
    // Same panels, same curves (the title is the folder's name).
    assert_eq!(
        first.matches("<polyline").count(),
        again.matches("<polyline").count()
    );
    assert!(again.contains("thetahat [kg]") && again.contains("q_r"));
    assert!(
        std::fs::read(dir.join("plots.png"))
            .unwrap()
            .starts_with(b"\x89PNG")
    );
    let out = command()
        .arg("plot")
        .arg(&dir)
        .arg("--log-error")
        .output()
        .unwrap();
    assert_success("plot --log-error", &out);
    let log = std::fs::read_to_string(dir.join("plots.svg")).unwrap();
    assert!(log.contains("clipped)") && !first.contains("clipped)"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn plot_of_a_folder_without_a_run_exits_2() {
    let dir = scratch_dir("plot_cli_empty");
    std::fs::create_dir_all(&dir).unwrap();
    let out = command().arg("plot").arg(&dir).output().unwrap();
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("summary.json"), "{}", stderr(&out));
    let _ = std::fs::remove_dir_all(&dir);
}
