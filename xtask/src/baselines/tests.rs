//! Tests of the baseline comparison: the paper law's row against the verify run, the
//! metered integral of tau'tau, settling times and number formatting.

use super::table::sig;
use super::*;

fn fig3(exact: bool) -> Setup {
    Setup::new(
        "fig3",
        two_link(PAPER_FIG3, "fig3", exact).unwrap(),
        Path::new("."),
        TWO_LINK_DURATION,
    )
    .unwrap()
}

#[test]
fn the_paper_law_row_reproduces_the_verify_run() {
    let setup = fig3(false);
    let row = setup.run(Law::Optimal).unwrap();
    let run = crate::runs::run("fig3").unwrap();
    let j = run.result.summary.j_final;
    assert!((row.j - j).abs() < 1e-8 * j, "{} vs {j}", row.j);
    assert!((row.peak_tau - run.result.summary.max_abs_tau).abs() < 1e-8 * row.peak_tau);
}

#[test]
fn metered_integral_of_tau_squared_matches_a_fine_quadrature() {
    let mut setup = fig3(true);
    setup.options.t_end = 2.0;
    setup.options.log_rate = 4000.0;
    let (row, log) = setup.run_with_log(Law::CtLqr).unwrap();
    let f: Vec<f64> = log
        .iter()
        .map(|r| r.tau.iter().map(|t| t * t).sum())
        .collect();
    let h = 1.0 / setup.options.log_rate;
    let trapezoid: f64 = f.windows(2).map(|w| 0.5 * h * (w[0] + w[1])).sum();
    assert!(
        (row.int_tau2 - trapezoid).abs() < 1e-4 * trapezoid,
        "{} vs {trapezoid}",
        row.int_tau2
    );
}

fn row(t: f64, e: f64) -> optctl_sim::LogRow {
    optctl_sim::LogRow {
        t,
        q: vec![e, 0.0],
        qd: vec![0.0; 2],
        q_r: vec![0.0; 2],
        tau: vec![0.0; 2],
        u: vec![0.0; 2],
        v: 0.0,
        v_x: 0.0,
        j: 0.0,
        j_eq52: 0.0,
        j_star: 0.0,
        l: 0.0,
        l_star: 0.0,
        dv_dt: 0.0,
        dvx_dt: 0.0,
        thetahat: vec![],
    }
}

#[test]
fn settling_time_is_the_first_sample_of_the_final_stay_in_the_band() {
    let band = [0.1, 0.1];
    let log: Vec<_> = [1.0, 0.05, 0.2, 0.09, 0.01]
        .iter()
        .enumerate()
        .map(|(k, &e)| row(k as f64, e))
        .collect();
    let (t, last) = settling(&log, &band);
    assert_eq!(t, Some(3.0));
    assert!((last - 0.1).abs() < 1e-12);
    let (t, last) = settling(&log[..3], &band);
    assert_eq!(t, None);
    assert!((last - 2.0).abs() < 1e-12);
    assert_eq!(settling(&log[3..], &band).0, Some(3.0));
}

#[test]
fn matrices_print_compactly() {
    assert_eq!(fmt_mat(&(DMatrix::identity(3, 3) * 50.0)), "50 I");
    assert_eq!(
        fmt_mat(&DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![
            0.5, 5.0
        ]))),
        "diag(0.5, 5)"
    );
    assert_eq!(
        fmt_mat(&DMatrix::from_row_slice(2, 2, &[61.0, 10.0, 10.0, 60.0])),
        "[[61, 10], [10, 60]]"
    );
    assert_eq!(sig(347.903555, 7), "347.9036");
    assert_eq!(sig(2440.42, 4), "2440");
}
