//! A sweep row's warnings are those of the same scenario run alone: the load warnings of
//! its models, the linear analysis before the run and the checks of its full log (the
//! single run's path: `analyze`, `simulate`, `after_run` on the kept log), while the row
//! keeps no log and checks its samples as they come. A clean row has none.

use std::path::Path;

use optctl_sim::diagnosis::{RunContext, after_run, analyze, model_warning_kind};
use optctl_sim::sweep::{Engine, Sweep, table};
use optctl_sim::{Scenario, simulate};

fn fixtures() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures"))
}

/// The kinds of the warnings of scenario `text` run alone (one entry per warning).
fn single_run_kinds(text: &str) -> Vec<String> {
    let s = Scenario::parse(text, "single.toml").unwrap();
    let models = s.build_models(fixtures()).unwrap();
    let mut p = s.prepare_with(&models, fixtures(), "single.toml").unwrap();
    let ctx = RunContext::new(&s, &models, &p);
    let st = analyze(&p.closed_loop, &p.x0, p.options.t_end, &ctx).unwrap();
    let result = simulate(&mut p.closed_loop, &p.x0, &p.options, None).unwrap();
    let mut kinds: Vec<String> = p
        .warnings
        .iter()
        .map(|w| model_warning_kind(w).to_string())
        .collect();
    kinds.extend(st.warnings.into_iter().map(|w| w.kind));
    kinds.extend(after_run(&ctx, &result.log).into_iter().map(|w| w.kind));
    kinds
}

fn distinct(mut kinds: Vec<String>) -> Vec<String> {
    kinds.sort();
    kinds.dedup();
    kinds
}

/// The paper's two-link arm under the optimal law; its sampled-data loop is stable up to a
/// control period of 1.94e-2 s (51.6 Hz): 200 Hz is clean, 45 Hz warns before the run.
const TWO_LINK: &str = "duration = 3.0\nlog_rate = 50.0\n[plant]\nmodel = \"paper-two-link\"\n\
    [controller]\nlaw = \"optimal\"\n[weights]\nQ = 100.0\nR = 0.02\n[initial]\nq = [1.0, 1.0]\n\
    [integrator]\ncontrol_rate = RATE\nrtol = 1e-8\natol = 1e-10\n";

/// The engine of a one-law grid sweep over `key` with an inline `base`.
fn grid(base: &str, key: &str, values: &str) -> Engine {
    let mut text = format!(
        "sampling = \"grid\"\nlaws = [\"optimal\"]\n[[vary]]\nkey = \"{key}\"\n\
         values = {values}\n[base]\n"
    );
    // The base inline: its sections are tables under `base`.
    text.push_str(&base.replace("\n[", "\n[base."));
    Engine::new(Sweep::parse(&text, "sweep.toml", fixtures()).unwrap())
}

#[test]
fn a_rows_warnings_are_the_single_runs_and_a_clean_row_has_none() {
    // Sampled-data: 200 Hz is clean, 45 Hz warns before the run.
    let sampled = grid(
        &TWO_LINK.replace("RATE", "200.0"),
        "integrator.control_rate",
        "[200.0, 45.0]",
    );
    // Continuous, from q(0) = (0.5, 1): the exact model is clean (Theorem 2; the loop is
    // linearized at zero tracking error), a plant with m2 = 50 under the controller's
    // m2 = 10 (`plant.` keys leave the controller's model as written) diverges and its
    // linearization has an eigenvalue in the right half plane.
    let continuous_base = TWO_LINK
        .replace("control_rate = RATE\n", "")
        .replace("q = [1.0, 1.0]", "q = [0.5, 1.0]");
    let continuous = grid(&continuous_base, "plant.m2", "[10.0, 50.0]");
    let heavy = continuous_base.replace(
        "model = \"paper-two-link\"\n",
        "model = \"paper-two-link\"\nm2 = 50.0\n[controller.model]\nm2 = 10.0\n",
    );
    assert!(heavy.contains("m2 = 50.0"), "{heavy}");
    let cases = [
        (&sampled, 0, TWO_LINK.replace("RATE", "200.0")),
        (&sampled, 1, TWO_LINK.replace("RATE", "45.0")),
        (&continuous, 0, continuous_base.clone()),
        (&continuous, 1, heavy),
    ];
    let mut rows = Vec::new();
    for (engine, run, single) in cases {
        let row = engine.row(run, 0);
        assert!(row.reason.is_empty(), "{}", row.reason);
        let want = single_run_kinds(&single);
        eprintln!(
            "run {run}: row {:?}, single run {want:?}",
            row.warning_kinds
        );
        assert_eq!(row.warnings, want.len(), "run {run}: {single}");
        assert_eq!(row.warning_kinds, distinct(want), "run {run}: {single}");
        rows.push(row);
    }
    // runs.csv and its summary: the count and the kinds per row, the fractions per law.
    let text = table::header(&["integrator.control_rate".to_string()]) + &table::lines(&rows[..2]);
    let t = table::Table::parse(&text);
    assert_eq!(t.numbers("warnings"), [0.0, 1.0]);
    let c = t.col("warning_kinds").unwrap();
    assert_eq!(
        (t.rows[0][c].as_str(), t.rows[1][c].as_str()),
        ("", "sampled_data_unstable")
    );
    let summary = table::SweepSummary::of(&t);
    let (_, law) = &summary.laws[0];
    assert_eq!(law.fraction_warned, 0.5);
    assert_eq!(
        law.warning_kinds.iter().collect::<Vec<_>>(),
        [(&"sampled_data_unstable".to_string(), &0.5)]
    );
    let kinds: Vec<&[String]> = rows.iter().map(|r| r.warning_kinds.as_slice()).collect();
    assert_eq!(rows[0].warnings, 0);
    assert_eq!(kinds[1], ["sampled_data_unstable".to_string()]);
    assert_eq!(rows[2].warnings, 0);
    assert!(
        kinds[3].iter().any(|k| k == "unstable_linearization"),
        "{:?}",
        kinds[3]
    );
}

#[test]
fn the_unstable_z1_row_counts_the_checks_of_its_samples_as_the_single_run() {
    // Clipping, limits and a growing error are found in the samples, during the run.
    let file = fixtures().join("z1-waypoints-1khz.toml");
    let text = "sampling = \"grid\"\nlaws = [\"optimal\"]\nbase = \"z1-waypoints-1khz.toml\"\n\
        [[vary]]\nkey = \"integrator.control_rate\"\nvalues = [1000.0]\n";
    let engine = Engine::new(Sweep::parse(text, "sweep.toml", fixtures()).unwrap());
    let row = engine.row(0, 0);
    assert!(row.reason.is_empty(), "{}", row.reason);
    let want = single_run_kinds(&std::fs::read_to_string(file).unwrap());
    eprintln!(
        "z1: {} warnings, kinds {:?}",
        row.warnings, row.warning_kinds
    );
    for k in [
        "sampled_data_unstable",
        "torque_clipping",
        "position_limit",
        "tracking_error_growing",
    ] {
        assert!(want.iter().any(|w| w == k), "{k} in {want:?}");
    }
    assert_eq!(row.warnings, want.len());
    assert_eq!(row.warning_kinds, distinct(want));
}
