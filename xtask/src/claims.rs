//! Every claim of the paper's example, checked on the numbers. A claim that is a property
//! of a correct implementation (`must_hold`) fails verification when it does not hold; a
//! claim of the paper's text or captions is reported as holding or not, with the numbers.

use nalgebra::DMatrix;
use optctl_core::{synthesize, synthesize_literal};
use optctl_ctrl::{AdaptiveLaw, ControlInput, ControlOutput, RefSample};
use optctl_dyn::{CoriolisVariant, TwoLinkArm};
use optctl_sim::LogRow;
use serde::Serialize;

use crate::runs::Run;

/// One checked claim (a row of `verify.json` `claims`).
#[derive(Debug, Clone, Serialize)]
pub struct Claim {
    pub id: String,
    pub statement: String,
    pub equation: String,
    pub holds: bool,
    pub measured: String,
    /// A property of a correct implementation (verification fails when it does not hold),
    /// as opposed to a statement of the paper that is reported either way.
    #[serde(skip)]
    pub must_hold: bool,
}

fn claim(
    id: &str,
    equation: &str,
    statement: &str,
    holds: bool,
    measured: String,
    must_hold: bool,
) -> Claim {
    Claim {
        id: id.into(),
        statement: statement.into(),
        equation: equation.into(),
        holds,
        measured,
        must_hold,
    }
}

/// The fixed general weight of the Theorem 1 check: strong velocity-position coupling.
pub fn general_q() -> (DMatrix<f64>, DMatrix<f64>) {
    let q = DMatrix::from_row_slice(
        4,
        4,
        &[
            4.0, 1.0, 1.5, 0.5, 1.0, 3.0, -0.5, 1.0, 1.5, -0.5, 5.0, 1.0, 0.5, 1.0, 1.0, 2.0,
        ],
    );
    let r = DMatrix::from_row_slice(2, 2, &[0.5, 0.1, 0.1, 0.3]);
    (q, r)
}

fn find<'a>(runs: &'a [Run], key: &str) -> &'a Run {
    runs.iter().find(|r| r.key == key).unwrap_or(&runs[0])
}

fn until(log: &[LogRow], t: f64) -> impl Iterator<Item = &LogRow> {
    log.iter().filter(move |r| r.t <= t + 1e-9)
}

/// Largest increase of `f` between consecutive samples (<= 0 for a non-increasing f).
fn max_increase(log: &[LogRow], f: impl Fn(&LogRow) -> f64) -> f64 {
    log.windows(2)
        .map(|w| f(&w[1]) - f(&w[0]))
        .fold(f64::NEG_INFINITY, f64::max)
}

/// The explicit law (59) / (60) of the paper: psi, psi0 of (57)-(58) with
/// v1 = t11 qdd_r - T12 qd~ and v2 = t11 qd - B'T0 x~ for q_r = 0, T11 = T12 = sqrt2 I.
/// Returns (psi, psi0).
fn paper_psi(q: &[f64], qd: &[f64]) -> ([f64; 2], [f64; 2]) {
    let (l1, l2, g, m1, t11) = (1.0, 1.0, 9.81, 1.0, std::f64::consts::SQRT_2);
    let (s1, c1, s2, c2) = (q[0].sin(), q[0].cos(), q[1].sin(), q[1].cos());
    let v1 = [-t11 * qd[0], -t11 * qd[1]];
    let z = [t11 * (qd[0] + q[0]), t11 * (qd[1] + q[1])];
    let v2 = [t11 * qd[0] - z[0], t11 * qd[1] - z[1]];
    let d = 0.5 * l1 * l2 * (c1 * s2 - s1 * c2) * (qd[0] - qd[1]);
    let psi = [
        l1 * l1 * v1[0] + l1 * l2 * (s1 * s2 + c1 * c2) * v1[1] + d * v2[1] - t11 * g * l1 * s1,
        l1 * l2 * (s1 * s2 + c1 * c2) * v1[0] + l2 * l2 * v1[1] + d * v2[0] - t11 * g * l2 * s2,
    ];
    let psi0 = [m1 * l1 * l1 * v1[0] - m1 * t11 * l1 * g * s1, 0.0];
    (psi, psi0)
}

/// All claims, from the four runs.
pub fn check(runs: &[Run]) -> Vec<Claim> {
    let mut out = Vec::new();
    let d = &runs[0].design;
    let qn = d.q.norm();

    // Theorem 1 on the paper's weights.
    out.push(claim(
        "eq22_residual",
        "(22)",
        "The synthesized T0, K solve the algebraic matrix equation (22) for Q = 100 I4, R = 0.02 I2",
        d.residual <= 1e-9 * qn,
        format!("||residual of (22)||_F = {:.3e} (tolerance 1e-9 ||Q|| = {:.1e})", d.residual, 1e-9 * qn),
        true,
    ));
    let s2 = std::f64::consts::SQRT_2;
    let i2 = DMatrix::<f64>::identity(2, 2);
    let dev = (&d.t11 - &i2 * s2)
        .amax()
        .max((&d.t12 - &i2 * s2).amax())
        .max((&d.k - &i2 * 100.0).amax());
    out.push(claim(
        "example_design",
        "(25), text after (56)",
        "The example's design is T11 = T12 = sqrt(2) I (printed 'T11 = T22'), K = 100 I, t11 = sqrt(2)",
        dev <= 1e-12 && d.scalar_t11.is_some_and(|t| (t - s2).abs() <= 1e-12),
        format!("max deviation {dev:.2e}; scalar t11 = {:?}", d.scalar_t11),
        true,
    ));
    let kmin = d.k.clone().symmetric_eigen().eigenvalues.min();
    out.push(claim(
        "thm1_k_positive",
        "(24)-(25)",
        "K = K' > 0",
        kmin > 0.0 && (&d.k - d.k.transpose()).amax() == 0.0,
        format!("smallest eigenvalue of K = {kmin:.6}"),
        true,
    ));
    let (gq, gr) = general_q();
    let lit = synthesize_literal(&gq, &gr);
    let ours = synthesize(&gq, &gr, None);
    let gqn = gq.norm();
    match (&lit, &ours) {
        (Ok(l), Ok(o)) => {
            out.push(claim(
                "thm1_literal_general_q",
                "(24)-(25)",
                "Theorem 1 as printed (plain Cholesky factors Q1, Q2, R1 and K of eq 25) solves (22) for every Q > 0, R > 0",
                l.residual <= 1e-9 * gqn,
                format!(
                    "on a general Q (strong Q12, see xtask/src/claims.rs): residual of (22) = {:.3e} with eq (25) as printed, {:.3e} with the general construction",
                    l.residual, o.residual
                ),
                false,
            ));
            out.push(claim(
                "thm1_general_construction",
                "(22), docs/math.md",
                "The general construction (K from the Riccati equation, Q2 = Q1^-T (K + Q12)) solves (22) with K > 0 on the same Q",
                o.residual <= 1e-9 * gqn && o.k.clone().symmetric_eigen().eigenvalues.min() > 0.0,
                format!("residual {:.3e}; smallest eigenvalue of K {:.4}", o.residual, o.k.clone().symmetric_eigen().eigenvalues.min()),
                true,
            ));
        }
        _ => out.push(claim(
            "thm1_general_construction",
            "(22)",
            "Both constructions run on a general Q",
            false,
            format!("literal: {:?}, general: {:?}", lit.err(), ours.err()),
            true,
        )),
    }

    // Theorem 1/2 on the closed loop (Fig. 3).
    for key in ["fig3", "fig3_exact"] {
        let r = find(runs, key);
        let s = &r.result.summary;
        let rel = (s.j_final - s.v0).abs() / s.v0;
        out.push(claim(
            &format!("eq27_{key}"),
            "(27)",
            &format!("{key}: the optimal cost J(u*) = integral of L (eq 16) equals V(x~(0), 0)"),
            rel <= 1e-6,
            format!(
                "J(20 s) = {:.9}, V0 = {:.9}, relative difference {rel:.2e}",
                s.j_final, s.v0
            ),
            true,
        ));
        let log = &r.result.log;
        let inc = max_increase(log, |row| row.v);
        let max_dv = log
            .iter()
            .filter(|row| row.v > 1e-12 * s.v0)
            .map(|row| row.dv_dt)
            .fold(f64::NEG_INFINITY, f64::max);
        out.push(claim(
            &format!("thm2_{key}"),
            "Theorem 2, (33)",
            &format!("{key}: V of (28) is a Lyapunov function: dV/dt < 0 for x~ != 0"),
            inc <= 0.0 && max_dv < 0.0,
            format!("max dV/dt = {max_dv:.3e} (samples with V > 1e-12 V0); largest increase of V between samples {inc:.3e}"),
            true,
        ));
        let eq33 = log
            .iter()
            .map(|row| (row.dv_dt + row.l_star).abs())
            .fold(0.0, f64::max);
        out.push(claim(
            &format!("eq33_{key}"),
            "(33)",
            &format!(
                "{key}: dV/dt = -L(x~, u*) = -1/2 x~'(T0'B R^-1 B'T0 + Q) x~ along the motion"
            ),
            eq33 <= 1e-6 * s.v0,
            format!("max |dV/dt + L| = {eq33:.3e} (V0 = {:.3})", s.v0),
            true,
        ));
    }
    let f3 = find(runs, "fig3");
    let j_inc = -max_increase(&f3.result.log, |row| -row.j);
    out.push(claim(
        "caption_fig3_v",
        "Fig. 3 caption",
        "Fig. 3: the Lyapunov function (28) decreases everywhere",
        max_increase(&f3.result.log, |row| row.v) <= 0.0,
        format!(
            "largest increase of V between 10 ms samples: {:.3e}",
            max_increase(&f3.result.log, |row| row.v)
        ),
        false,
    ));
    out.push(claim(
        "caption_fig3_j",
        "Fig. 3 caption, (15)",
        "Fig. 3: the performance index J(u) grows monotonically to its limit",
        j_inc >= 0.0,
        format!(
            "smallest change of J between samples {j_inc:.3e}; J(10 s) = {:.6}",
            f3.result
                .log
                .iter()
                .find(|r| (r.t - 10.0).abs() < 1e-9)
                .map_or(f64::NAN, |r| r.j)
        ),
        false,
    ));
    let last = f3.result.log.last();
    let xe = last.map_or(f64::NAN, |r| {
        r.q.iter().chain(&r.qd).fold(0.0f64, |m, v| m.max(v.abs()))
    });
    out.push(claim(
        "thm2_asymptotic",
        "Theorem 2",
        "Global asymptotic stability: x~(t) -> 0 (Fig. 3)",
        xe < 1e-6,
        format!("max |x~(20 s)| = {xe:.2e}"),
        false,
    ));

    // DESIGN point 3: the known-parameter motion does not depend on C.
    let f3e = find(runs, "fig3_exact");
    let (mut dq, mut dtau) = (0.0f64, 0.0f64);
    for (a, b) in until(&f3.result.log, 10.0).zip(until(&f3e.result.log, 10.0)) {
        for i in 0..2 {
            dq = dq.max((a.q[i] - b.q[i]).abs());
            dtau = dtau.max((a.tau[i] - b.tau[i]).abs());
        }
    }
    out.push(claim(
        "c_independence",
        "(36)-(37), DESIGN.md point 3",
        "With the law applied exactly, q(t) is the same for the paper's C = 1/2 Mdot and the exact C (only tau differs)",
        dq <= 1e-8,
        format!("max |q_paper - q_exact| = {dq:.2e} rad over 0-10 s; max |tau difference| = {dtau:.4} N m"),
        true,
    ));

    // The explicit laws (59), (60) against the implementation.
    let mut d59 = 0.0f64;
    for row in until(&f3.result.log, 10.0) {
        let (psi, psi0) = paper_psi(&row.q, &row.qd);
        for i in 0..2 {
            let tau59 = (psi[i] * 10.0 + psi0[i]) / s2 - 50.0 * row.qd[i] - 50.0 * row.q[i];
            d59 = d59.max((tau59 - row.tau[i]).abs());
        }
    }
    out.push(claim(
        "eq59_explicit",
        "(57)-(59)",
        "The printed law (59) with psi, psi0 of (57)-(58) equals the general law (37) on the Fig. 3 states",
        d59 <= 1e-9,
        format!("max |tau_(59) - tau_(37)| = {d59:.2e} N m over 1001 samples"),
        true,
    ));
    let f4 = find(runs, "fig4");
    let mut law = AdaptiveLaw::new(
        &f4.design,
        TwoLinkArm::paper(CoriolisVariant::PaperHalfMdot),
        &["link2.m"],
        DMatrix::from_element(1, 1, 3.0),
    );
    let mut d60 = f64::NAN;
    if let Ok(law) = law.as_mut() {
        d60 = 0.0;
        let r0 = RefSample::zeros(2);
        for row in until(&f4.result.log, 10.0) {
            let (mut tau, mut dth) = ([0.0; 2], [0.0; 1]);
            let x = ControlInput::new(&row.q, &row.qd, &r0).with_thetahat(&row.thetahat);
            if law
                .step(&x, ControlOutput::new(&mut tau, &mut dth))
                .is_err()
            {
                d60 = f64::INFINITY;
                break;
            }
            let (psi, psi0) = paper_psi(&row.q, &row.qd);
            let th = row.thetahat[0];
            let dth60 = -(s2 / 3.0) * (psi[0] * row.qd[0] + psi[1] * row.qd[1])
                - (s2 / 3.0) * (psi[0] * row.q[0] + psi[1] * row.q[1]);
            d60 = d60.max((dth60 - dth[0]).abs());
            for i in 0..2 {
                let tau60 = (psi[i] * th + psi0[i]) / s2 - 50.0 * row.qd[i] - 50.0 * row.q[i];
                d60 = d60
                    .max((tau60 - tau[i]).abs())
                    .max((tau[i] - row.tau[i]).abs());
            }
        }
    }
    out.push(claim(
        "eq60_explicit",
        "(48)-(49), (60)",
        "The printed adaptive law (60) equals (48)-(49) with theta = m2, K_theta = 3 on the Fig. 4 states",
        d60 <= 1e-9,
        format!("max difference in tau and thetahat' = {d60:.2e}"),
        true,
    ));

    // Theorem 3 (Fig. 4).
    for key in ["fig4", "fig4_exact"] {
        let r = find(runs, key);
        let s = &r.result.summary;
        let log = &r.result.log;
        let vx0 = log[0].v_x;
        let inc = max_increase(log, |row| row.v_x);
        out.push(claim(
            &format!("thm3_{key}"),
            "Theorem 3, (50)-(51)",
            &format!("{key}: V_X of (50) never increases"),
            s.max_dvx_dt <= 1e-9 * vx0 && inc <= 1e-12 * vx0,
            format!("max dV_X/dt = {:.3e}; largest increase of V_X between samples {inc:.3e} (V_X(0) = {vx0:.3})", s.max_dvx_dt),
            true,
        ));
        let e51 = log
            .iter()
            .map(|row| (row.dvx_dt + row.l_star).abs())
            .fold(0.0, f64::max);
        out.push(claim(
            &format!("eq51_{key}"),
            "(45), (51)",
            &format!("{key}: dV_X/dt = -1/2 x~'(Q + T0'B R^-1 B'T0) x~ for any thetahat"),
            e51 <= 1e-6 * vx0,
            format!("max |dV_X/dt + L(x~, u*)| = {e51:.3e}"),
            true,
        ));
        out.push(claim(
            &format!("eq46_{key}"),
            "(46)",
            &format!(
                "{key}: 1/2 integral x~'(Q + T0'B R^-1 B'T0) x~ dt <= V_X(0) = J(u*) + V_theta(0)"
            ),
            s.j_star_final <= vx0,
            format!(
                "integral = {:.6} (to 20 s), V_X(0) = {vx0:.6} = V0 {:.6} + V_theta(0) {:.6}",
                s.j_star_final,
                s.v0,
                vx0 - s.v0
            ),
            true,
        ));
    }
    let v4 = max_increase(&f4.result.log, |row| row.v);
    let t_v4 = f4
        .result
        .log
        .windows(2)
        .find(|w| w[1].v > w[0].v)
        .map_or(f64::NAN, |w| w[0].t);
    out.push(claim(
        "caption_fig4_v",
        "Fig. 4 caption",
        "Fig. 4: the Lyapunov function (28) decreases everywhere (adaptive run)",
        v4 <= 0.0,
        if v4 <= 0.0 {
            "V (28) never increases between 10 ms samples".into()
        } else {
            format!("V (28) increases between samples by up to {v4:.3e} (first at t = {t_v4:.2} s); V_X (50) is what never increases")
        },
        false,
    ));
    let (mut early, mut late) = (0.0f64, 0.0f64);
    for (a, b) in until(&f3.result.log, 10.0).zip(until(&f4.result.log, 10.0)) {
        let dqa = (a.q[0] - b.q[0]).abs().max((a.q[1] - b.q[1]).abs());
        if a.t < 2.0 {
            early = early.max(dqa)
        } else {
            late = late.max(dqa)
        }
    }
    out.push(claim(
        "caption_fig4_similar",
        "text after (60)",
        "Apart from the initial adaptation transients Fig. 4 is very similar to Fig. 3 (criterion: max |q_fig4 - q_fig3| <= 5% of the initial error pi/2 for t >= 2 s)",
        late <= 0.05 * std::f64::consts::FRAC_PI_2,
        format!("max |q difference| = {early:.4} rad for t < 2 s, {late:.4} rad for 2 s <= t <= 10 s"),
        false,
    ));
    let th_end = f4
        .result
        .summary
        .thetahat_final
        .as_ref()
        .map_or(f64::NAN, |v| v[0]);
    let th10 = f4
        .result
        .log
        .iter()
        .find(|r| (r.t - 10.0).abs() < 1e-9)
        .map_or(f64::NAN, |r| r.thetahat[0]);
    out.push(claim(
        "thetahat_convergence",
        "Theorem 3, text after (45)",
        "The adaptation eventually makes the control optimal: thetahat -> m2 = 10 kg (criterion: within 1% at the end of the run)",
        (th_end - 10.0).abs() <= 0.1,
        format!("thetahat(10 s) = {th10:.4} kg, thetahat(20 s) = {th_end:.4} kg (true 10 kg); Theorem 3 itself guarantees only boundedness"),
        false,
    ));
    let j52 = f3.result.summary.j_eq52_final;
    out.push(claim(
        "eq52_convention",
        "(52) vs (16), (27)",
        "Under the example's cost (52) (no 1/2 factors, u = tau - G) the optimal cost equals 2 V0, the (16) value doubled",
        (j52 - 2.0 * f3.result.summary.v0).abs() <= 1e-6 * j52,
        format!("J_(52)(20 s) = {j52:.6}, 2 V0 = {:.6}: (52) weighs tau - G, not u of (11)", 2.0 * f3.result.summary.v0),
        false,
    ));
    out
}
