//! The figure and files of a run: q_r dashed in every joint panel, effort-limit lines at the
//! URDF efforts, thetahat split by unit with the plant's true values (payload included),
//! trajectory.csv named by joint and read back, and no NaN or inf in any written text of a
//! run that starts on its reference (V0 = 0).

use std::path::{Path, PathBuf};

use optctl_sim::output::{RunInfo, csv, write_run};
use optctl_sim::plot::{Ink, Panel, YScale};
use optctl_sim::run_dir::read_run;
use optctl_sim::run_plots::{PlotOptions, standard_panels};
use optctl_sim::{PAPER_FIG4, Prepared, Scenario, SimResult, simulate};

fn fixtures() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures"))
}

fn run(s: &Scenario, base: &Path) -> (Prepared, SimResult) {
    let mut p = s.prepare(base, &s.name).unwrap();
    let r = simulate(&mut p.closed_loop, &p.x0, &p.options, None).unwrap();
    (p, r)
}

fn fig4(duration: f64) -> (Prepared, SimResult) {
    let mut s = Scenario::parse(PAPER_FIG4, "paper-fig4.toml").unwrap();
    s.duration = duration;
    run(&s, Path::new("."))
}

fn panda(duration: f64, payload: bool) -> (Prepared, SimResult) {
    let path = fixtures().join("panda-sine-payload.toml");
    let mut text = std::fs::read_to_string(&path).unwrap();
    if !payload {
        text = text.replacen("payload = [{ body = \"panda_link7\", mass = 2.0", "# ", 1);
    }
    let mut s = Scenario::parse(&text, "panda-sine-payload.toml").unwrap();
    s.duration = duration;
    run(&s, &fixtures())
}

fn all(rows: &[Vec<Panel>]) -> Vec<&Panel> {
    rows.iter().flatten().collect()
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "optctl-sim-run-plots-{name}-{}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn every_joint_panel_draws_q_r_dashed() {
    let (p, r) = fig4(1.0);
    let rows = standard_panels(&r.log, &p.run_info(), PlotOptions::default());
    let q: Vec<&Panel> = all(&rows)
        .into_iter()
        .filter(|x| x.y_label == "q [rad]")
        .collect();
    assert_eq!(q.len(), 2, "one q panel per joint");
    for (i, panel) in q.iter().enumerate() {
        assert!(
            panel.title.starts_with(&p.joint_names[i]),
            "{}",
            panel.title
        );
        let qr = panel
            .series
            .iter()
            .find(|s| s.name == "q_r")
            .expect("q_r drawn");
        assert!(qr.dashed && qr.listed);
        let q = panel
            .series
            .iter()
            .find(|s| s.name == "q")
            .expect("q drawn");
        assert!(!q.dashed);
        assert_eq!(qr.points.len(), r.log.len());
        assert_eq!(qr.points[5].1, r.log[5].q_r[i]);
    }
}

#[test]
fn tau_panels_carry_the_urdf_effort_limits_and_thetahat_is_split_by_unit() {
    let (p, r) = panda(0.05, true);
    let info = p.run_info();
    let rows = standard_panels(&r.log, &info, PlotOptions::default());
    let panels = all(&rows);
    let efforts = [87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0];
    for (i, e) in efforts.iter().enumerate() {
        assert_eq!(info.effort_limits[i], Some(*e));
        let t = panels
            .iter()
            .find(|x| x.title.starts_with(&format!("{}: tau", p.joint_names[i])))
            .unwrap();
        let lines: Vec<f64> = t
            .series
            .iter()
            .filter(|s| s.ink == Ink::Black && s.dashed)
            .map(|s| s.points[0].1)
            .collect();
        assert_eq!(lines, vec![*e, -*e], "joint {i}");
        assert_eq!(t.y_label, "tau [N m]");
    }
    let th: Vec<&&Panel> = panels
        .iter()
        .filter(|x| x.y_label.starts_with("thetahat"))
        .collect();
    let labels: Vec<&str> = th.iter().map(|x| x.y_label.as_str()).collect();
    assert_eq!(
        labels,
        ["thetahat [kg]", "thetahat [kg m]", "thetahat [kg m^2]"]
    );
    for (panel, count) in th.iter().zip([1, 3, 6]) {
        let est = panel.series.iter().filter(|s| !s.dashed).count();
        let truth = panel
            .series
            .iter()
            .filter(|s| s.dashed && !s.points.is_empty())
            .count();
        assert_eq!((est, truth), (count, count), "{}", panel.title);
    }
    // True values are the plant's, payload included: 2 kg more than without it.
    let (p0, _) = panda(0.01, false);
    let dm = p.theta_true[0] - p0.theta_true[0];
    assert!((dm - 2.0).abs() < 1e-12, "payload mass in the true m: {dm}");
    let kg = &th[0].series;
    assert_eq!(kg[1].points[0].1, p.theta_true[0]);
    assert_eq!(kg[0].ink, kg[1].ink, "true value in its estimate's color");
}

#[test]
fn summary_json_names_the_estimates_with_their_true_values() {
    let (p, r) = fig4(2.0);
    let v = p.run_info().summary_json(&r.summary);
    let th = &v["thetahat"][0];
    assert_eq!(th["name"], "link2.m");
    assert_eq!(th["unit"], "kg");
    assert_eq!(th["true"].as_f64(), Some(10.0));
    let fin = r.summary.thetahat_final.as_ref().unwrap()[0];
    assert_eq!(th["final"].as_f64(), Some(fin));
    assert_eq!(th["error"].as_f64(), Some(fin - 10.0));
    assert_eq!(v["thetahat_final"][0].as_f64(), Some(fin));
    assert_eq!(v["joints"], serde_json::json!(["q1", "q2"]));
    assert_eq!(v["effort_limits"], serde_json::json!([null, null]));
}

#[test]
fn csv_columns_are_named_by_joint_and_read_back() {
    let (p, r) = fig4(0.5);
    let text = csv(&r.log, &p.joint_names, &p.theta_names);
    let head = text.lines().next().unwrap();
    assert!(head.starts_with(
        "t,q[q1],q[q2],qd[q1],qd[q2],q_r[q1],q_r[q2],tau[q1],tau[q2],u[q1],u[q2],V,V_X,"
    ));
    assert!(head.ends_with(",thetahat_link2.m"));
    let dir = scratch("readback");
    write_run(&dir, "fig4", &r, &p.run_info()).unwrap();
    let (log, info) = read_run(&dir).unwrap();
    assert_eq!(info, RunInfo { ..p.run_info() });
    assert_eq!(log.len(), r.log.len());
    for (a, b) in log.iter().zip(&r.log) {
        assert_eq!(a.t, b.t);
        for (x, y) in
            a.q.iter()
                .chain(&a.tau)
                .chain(&a.thetahat)
                .zip(b.q.iter().chain(&b.tau).chain(&b.thetahat))
        {
            assert!((x - y).abs() <= 1e-12 * y.abs(), "{x} vs {y}");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_run_on_its_reference_writes_no_nan_or_inf() {
    // q(0) = q_r: V0 = 0, the tracking error is zero (or rounding noise) throughout.
    let text = PAPER_FIG4.replace(
        "q = [1.5707963267948966, 1.5707963267948966]",
        "q = [0.0, 0.0]",
    );
    let mut s = Scenario::parse(&text, "on-reference.toml").unwrap();
    s.duration = 0.5;
    let (p, r) = run(&s, Path::new("."));
    assert_eq!(r.summary.v0, 0.0);
    let dir = scratch("v0");
    write_run(&dir, "on reference", &r, &p.run_info()).unwrap();
    // The same with the error on a log axis and parameters without true values.
    let mut info = p.run_info();
    info.theta_true = vec![None];
    let d2 = dir.join("log");
    std::fs::create_dir_all(&d2).unwrap();
    let opts = PlotOptions { log_error: true };
    optctl_sim::output::write_plots(&d2, "on reference", &r.log, &info, opts).unwrap();
    let svg = std::fs::read_to_string(d2.join("plots.svg")).unwrap();
    assert!(svg.contains("clipped)"), "the log axis states its floor");
    assert!(
        !svg.contains("NaN") && !svg.contains("inf"),
        "log-error SVG"
    );
    for f in ["plots.svg", "summary.json", "trajectory.csv"] {
        let t = std::fs::read_to_string(dir.join(f)).unwrap();
        assert!(
            !t.contains("NaN") && !t.contains("inf"),
            "{f} holds NaN or inf"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_error_panel_has_a_log_option_with_a_stated_floor() {
    let (p, r) = fig4(1.0);
    let rows = standard_panels(&r.log, &p.run_info(), PlotOptions { log_error: true });
    let e = all(&rows)
        .into_iter()
        .find(|x| x.title.starts_with("tracking error"))
        .unwrap();
    let peak = r
        .log
        .iter()
        .map(|x| (x.q[0] - x.q_r[0]).abs().max((x.q[1] - x.q_r[1]).abs()))
        .fold(0.0, f64::max);
    assert_eq!(e.scale, YScale::Log { floor: 1e-9 * peak });
    assert!(e.axis_label().contains("clipped"), "{}", e.axis_label());
    assert_eq!(e.series.len(), 2);
}
