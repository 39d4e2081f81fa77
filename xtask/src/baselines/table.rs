//! The baseline comparison as text: the markdown table with its caption, the
//! observations read off the rows, the tuning, and the rows for verify.json; number and
//! matrix formatting.

use nalgebra::DMatrix;
use serde_json::{Value, json};

use super::{Baselines, Law, Row};

pub(super) fn num(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else if (x.abs() >= 1e-3 && x.abs() < 1e4) || !x.is_finite() {
        let s = format!("{x:.4}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        if s == "-0" { "0".into() } else { s.into() }
    } else {
        format!("{x:.3e}")
    }
}

/// "c I", "diag(...)", or the rows of a small matrix; for larger full matrices the range
/// of the diagonal and the largest off-diagonal entry.
pub(super) fn fmt_mat(m: &DMatrix<f64>) -> String {
    let n = m.nrows();
    let scale = m.amax().max(f64::MIN_POSITIVE);
    let off = (0..n)
        .flat_map(|i| (0..m.ncols()).filter(move |&j| j != i).map(move |j| (i, j)))
        .fold(0.0f64, |a, (i, j)| a.max(m[(i, j)].abs()));
    let diag: Vec<f64> = (0..n.min(m.ncols())).map(|i| m[(i, i)]).collect();
    if m.nrows() == m.ncols() && off <= 1e-9 * scale {
        let d0 = diag.first().copied().unwrap_or(0.0);
        if diag.iter().all(|d| (d - d0).abs() <= 1e-9 * scale) {
            return format!("{} I", num(d0));
        }
        return format!(
            "diag({})",
            diag.iter().map(|d| num(*d)).collect::<Vec<_>>().join(", ")
        );
    }
    if n <= 2 {
        let rows: Vec<String> = (0..n)
            .map(|i| {
                let r: Vec<String> = (0..m.ncols()).map(|j| num(m[(i, j)])).collect();
                format!("[{}]", r.join(", "))
            })
            .collect();
        return format!("[{}]", rows.join(", "));
    }
    let (lo, hi) = diag
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), d| {
            (l.min(*d), h.max(*d))
        });
    format!(
        "full, diagonal {}..{}, largest off-diagonal |entry| {}",
        num(lo),
        num(hi),
        num(off)
    )
}

fn fmt_opt(v: Option<f64>, f: impl Fn(f64) -> String, none: &str) -> String {
    v.map_or(none.to_string(), f)
}

/// The markdown section (caption, table, tuning).
pub fn markdown(b: &Baselines) -> String {
    let mut md = String::new();
    md.push_str(
        "Classical laws run in the same closed loop as the paper's laws (same plant, reference, \
         initial state, Dormand-Prince tolerances and monitor). Scenarios: the paper's two-link \
         arm from q(0) = (pi/2, pi/2) to q_r = 0 (paper-fig3: known parameters; paper-fig4: the \
         load m2 unknown with thetahat(0) = 1), each with C = 1/2 Mdot as printed and with the \
         exact Coriolis matrix, over 20 s; and panda-sine-payload (Franka Panda tracking a sine \
         per joint, the plant carries 2 kg at 0.2 m on panda_link7, every controller model \
         believes 1 kg; the adaptive laws adapt all 10 parameters of panda_link7) over 10 s.\n\n",
    );
    md.push_str(
        "Columns: **J** = the cost of eq (16), 1/2 integral of x~'Q x~ + u'R u with the actual \
         u = M z1' + 1/2 Mdot z1 of eq (11) and the design's T0, whatever the law (so it is \
         comparable across laws); **int tau'tau** = integral of tau'tau dt [N^2 m^2 s] \
         (integrated by the ODE solver); **peak abs(tau)** = max over joints and 100 Hz log \
         samples [N m]; **t_s** = settling time to 1 %: the first log time after which every \
         joint stays within its band (regulation: 1 % of the largest initial error \
         max_i abs(q_i(0) - q_r,i); tracking: 1 % of each joint's sine amplitude); \"> T\" = \
         still outside at the end (the final error in band units follows); **param. error** = \
         2-norm of thetahat(t_end) - theta with its initial value in brackets (mixed units for \
         the Panda's 10 parameters: kg, kg m, kg m^2), adaptive laws only.\n\n",
    );
    md.push_str("| scenario | law | J, eq (16) | int tau'tau dt | peak abs(tau) | t_s (1 %) [s] | param. error |\n|---|---|---|---|---|---|---|\n");
    for r in &b.rows {
        md.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} |\n",
            r.scenario,
            r.law.label(),
            sig(r.j, 7),
            sig(r.int_tau2, 6),
            sig(r.peak_tau, 4),
            fmt_opt(
                r.settling_time,
                |t| format!("{t:.2}"),
                &format!("> {} ({:.1} bands)", r.t_end, r.final_error_in_bands)
            ),
            match (r.param_error, r.param_error0) {
                (Some(e), Some(e0)) => format!("{} (from {})", sig(e, 4), sig(e0, 4)),
                _ => "-".into(),
            },
        ));
    }
    let obs = observations(&b.rows);
    if !obs.is_empty() {
        md.push_str("\nMeasured in this table:\n\n");
        for o in &obs {
            md.push_str(&format!("- {o}\n"));
        }
    }
    md.push_str(
        "\n### Tuning\n\n\
         The classical laws get the paper design's numbers wherever they have a counterpart:\n\n\
         - **(a) PD+**: tau = M qdd_r + C qd_r + G - K_p q~ - K_d qd~ (PD + gravity compensation \
         with the model feedforward of Paden & Panja's PD+; for the set-point task \
         qd_r = qdd_r = 0 and it is exactly PD + G). K_p, K_d are the paper law (36) linearized \
         about rest at q_r(0): K_p = M0 T11^-1 M0^-1 R^-1 T12, K_d = M0 T11^-1 (T12 + M0^-1 \
         R^-1 T11), i.e. K_p = R^-1 T12 / t11 and K_d = M0 T12 / t11 + R^-1 for T11 = t11 I. \
         Both laws then have the same linearization at the operating point and differ only in \
         their nonlinear terms (the PD gains are constant, the paper law's damping follows \
         M(q)); since the paper's law minimizes J, such a law can differ from it in J only \
         through those higher-order terms.\n\
         - **(b) computed torque + LQR**: tau = M v + C qd + G, v = qdd_r - K_lqr x~, with \
         K_lqr = R^-1 B'P from the Riccati equation of the double integrator \
         x~' = [[0, 0], [I, 0]] x~ + [I; 0] (v - qdd_r) with the same Q and R. The numbers are \
         the same but R now weights acceleration instead of the torque-like u of eq (11), so \
         this LQR is far more aggressive; **(b')** moves R to the acceleration as \
         R_v = M0 R M0 (so that w'R_v w = (M0 w)'R (M0 w) with M0 = M(q_r(0))), which is the \
         like-for-like torque weighting.\n\
         - **(c) Slotine-Li** (ref [27]): tau = Y(q, qd, qd_s, qdd_s) thetahat - K_D s, \
         thetahat' = -Gamma^-1 Y_u' s, with the paper's sliding surface (Lambda = T11^-1 T12, \
         so z1 = T11 s), K_D = M0 T11^-1 M0^-1 R^-1 T11 (= R^-1 for T11 = t11 I: the same \
         linearization as (36)) and Gamma = K_theta / t11^2 (the same adaptation rate as (49)), \
         the same unknown parameters and thetahat(0). With these gains Slotine-Li differs from \
         (48) only in -C s where (48) has -1/2 Mdot s: with C = 1/2 Mdot (the paper's printed \
         model) the two laws are identical, so its rows must coincide with the paper's; with \
         the exact C they differ.\n\
         - Non-adaptive laws use the controller's model (for the Panda the 1 kg payload).\n\n\
         Gains used:\n\n",
    );
    for t in &b.tuning {
        md.push_str(&format!("- {t}\n"));
    }
    md
}

/// Comparisons read off the rows (numbers, not expectations).
fn observations(rows: &[Row]) -> Vec<String> {
    let find = |sc: &str, law: Law| rows.iter().find(|r| r.scenario == sc && r.law == law);
    let mut scenarios: Vec<&str> = Vec::new();
    for r in rows {
        if !scenarios.contains(&r.scenario.as_str()) {
            scenarios.push(&r.scenario);
        }
    }
    let mut out = Vec::new();
    for sc in &scenarios {
        if let Some(opt) = find(sc, Law::Optimal) {
            let others: Vec<&Row> = rows
                .iter()
                .filter(|r| r.scenario == *sc && !r.law.adaptive() && r.law != Law::Optimal)
                .collect();
            let excess: Vec<String> = others
                .iter()
                .map(|r| {
                    format!(
                        "{} {:+.2e}",
                        r.law.label().split(' ').next().unwrap_or(""),
                        (r.j - opt.j) / opt.j
                    )
                })
                .collect();
            let smallest = others.iter().all(|r| r.j >= opt.j);
            out.push(format!(
                "{sc}: the paper's optimal law {} the smallest J of the non-adaptive laws \
                 (relative J excess of the others: {}).",
                if smallest { "has" } else { "does not have" },
                excess.join(", ")
            ));
        }
        if let (Some(a), Some(sl)) = (find(sc, Law::Adaptive), find(sc, Law::SlotineLi)) {
            out.push(format!(
                "{sc}: Slotine-Li vs the paper's adaptive law: relative difference of J {:.1e}, \
                 of the final parameter error {:.1e}.",
                (sl.j - a.j).abs() / a.j,
                match (sl.param_error, a.param_error) {
                    (Some(x), Some(y)) => (x - y).abs() / y.abs().max(f64::MIN_POSITIVE),
                    _ => f64::NAN,
                }
            ));
        }
        let (fixed, adapt): (Vec<&Row>, Vec<&Row>) = rows
            .iter()
            .filter(|r| r.scenario == *sc)
            .partition(|r| !r.law.adaptive());
        if !fixed.is_empty() && !adapt.is_empty() {
            let unsettled = fixed.iter().filter(|r| r.settling_time.is_none()).count();
            let settle: Vec<String> = adapt
                .iter()
                .map(|r| {
                    r.settling_time
                        .map_or(format!("> {} s", r.t_end), |t| format!("{t:.2} s"))
                })
                .collect();
            out.push(format!(
                "{sc}: {unsettled} of the {} non-adaptive laws (all using the wrong payload) \
                 end outside the 1 % band; the adaptive laws settle in {}.",
                fixed.len(),
                settle.join(" and ")
            ));
        }
    }
    out
}

/// `x` with `digits` significant digits (fixed notation between 1e-3 and 1e6).
pub(super) fn sig(x: f64, digits: usize) -> String {
    if x == 0.0 || !x.is_finite() {
        format!("{x}")
    } else if x.abs() >= 1e-3 && x.abs() < 1e6 {
        let d = (digits as i32 - 1 - x.abs().log10().floor() as i32).max(0) as usize;
        format!("{x:.d$}")
    } else {
        format!("{x:.*e}", digits - 1)
    }
}

/// The rows for verify.json's "baselines" key.
pub fn json(b: &Baselines) -> Value {
    Value::Array(
        b.rows
            .iter()
            .map(|r| {
                json!({
                    "scenario": r.scenario,
                    "law": r.law.key(),
                    "J": r.j,
                    "int_tau2": r.int_tau2,
                    "peak_tau": r.peak_tau,
                    "settling_time": r.settling_time,
                    "param_error": r.param_error,
                    "t_end": r.t_end,
                })
            })
            .collect(),
    )
}
