//! Baselines beyond the paper: the paper's optimal law (36)/(37) and adaptive law
//! (48)-(49) side by side with PD+ (PD + gravity compensation with model feedforward),
//! computed torque + LQR, and the Slotine-Li adaptive law, on the paper's two-link arm
//! (Figs. 3/4, with the printed and the exact Coriolis matrix) and on the Panda tracking a
//! sine with an unknown, doubled payload.
//!
//! Every law runs in the same closed loop (same plant, reference, integrator and monitor),
//! so J of eq (16) (evaluated with the design's T0 and the actual u of eq 11) is comparable
//! across laws. The integral of tau'tau is integrated by the ODE solver itself: each
//! controller is wrapped so that it reports tau'tau as the rate of one extra state.

use std::path::Path;

use nalgebra::DMatrix;
use optctl_core::Design;
use optctl_ctrl::baselines::{linearized_gains, slotine_li::gamma_matching};
use optctl_ctrl::{
    ComputedTorqueLqr, ControlInput, ControlOutput, Controller, CtrlError, Monitor, RefSample,
    Reference, SlotineLi, Trajectory,
};
use optctl_dyn::Dynamics;
use optctl_sim::scenario::{AdaptiveSetup, AdaptiveSpec, BoxModel, Coriolis, ModelSpec};
use optctl_sim::{
    ClosedLoop, ControllerSpec, Models, PAPER_FIG3, PAPER_FIG4, Scenario, SimOptions, simulate,
};

mod table;

use table::{fmt_mat, num};
pub use table::{json, markdown};

/// The Panda scenario, relative to the workspace root.
pub const PANDA_SCENARIO: &str = "fixtures/panda-sine-payload.toml";
/// Horizon of the two-link runs [s] (as the paper's runs: J(20 s) stands for J(inf)).
pub const TWO_LINK_DURATION: f64 = crate::runs::DURATION;
/// Length of the cross-check of each scenario's own law against `Scenario::prepare` [s].
pub const CROSS_CHECK_T: f64 = 0.2;
/// Settling band: 1 % of the scale of the task.
pub const SETTLING_FRACTION: f64 = 0.01;

/// The compared laws.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Law {
    /// The paper's optimal law (36)/(37) (eq 59 in the example).
    Optimal,
    /// The paper's adaptive law (48)-(49) (eq 60 in the example).
    Adaptive,
    /// PD + gravity compensation with feedforward M qdd_r + C qd_r (PD+).
    PdPlus,
    /// Computed torque + LQR with the design's Q, R on the double integrator.
    CtLqr,
    /// Computed torque + LQR with R_v = M0 R M0 (R moved from torque to acceleration).
    CtLqrTorqueWeight,
    /// Slotine-Li adaptive law.
    SlotineLi,
}

impl Law {
    /// Name in the table.
    pub fn label(self) -> &'static str {
        match self {
            Law::Optimal => "paper optimal (36)/(37)",
            Law::Adaptive => "paper adaptive (48)-(49)",
            Law::PdPlus => "(a) PD+ (PD + G + feedforward)",
            Law::CtLqr => "(b) computed torque + LQR, same Q, R",
            Law::CtLqrTorqueWeight => "(b') computed torque + LQR, R_v = M0 R M0",
            Law::SlotineLi => "(c) Slotine-Li adaptive",
        }
    }

    /// Key in verify.json.
    pub fn key(self) -> &'static str {
        match self {
            Law::Optimal => "paper_optimal",
            Law::Adaptive => "paper_adaptive",
            Law::PdPlus => "pd_plus",
            Law::CtLqr => "computed_torque_lqr",
            Law::CtLqrTorqueWeight => "computed_torque_lqr_torque_weight",
            Law::SlotineLi => "slotine_li",
        }
    }

    fn adaptive(self) -> bool {
        matches!(self, Law::Adaptive | Law::SlotineLi)
    }
}

/// One row of the table.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Scenario (fixture name and variant).
    pub scenario: String,
    /// The law.
    pub law: Law,
    /// J of eq (16) at t_end.
    pub j: f64,
    /// Integral of tau'tau over [0, t_end] [N^2 m^2 s].
    pub int_tau2: f64,
    /// max over joints and log samples of |tau| [N m].
    pub peak_tau: f64,
    /// Settling time to the 1 % band [s]; None when not settled at t_end.
    pub settling_time: Option<f64>,
    /// max over joints of |q - q_r| / band at t_end (below 1 when settled).
    pub final_error_in_bands: f64,
    /// |thetahat(t_end) - theta| (2-norm; adaptive laws only).
    pub param_error: Option<f64>,
    /// |thetahat(0) - theta|.
    pub param_error0: Option<f64>,
    /// Horizon [s].
    pub t_end: f64,
}

/// The finished comparison.
pub struct Baselines {
    /// All rows, grouped by scenario.
    pub rows: Vec<Row>,
    /// The tuning actually used, one markdown bullet per scenario.
    pub tuning: Vec<String>,
}

/// A controller that also reports tau'tau as the rate of one extra adapted state, so that
/// the integral of tau'tau is integrated (with error control) along with the loop.
#[derive(Clone)]
struct Metered {
    inner: Box<dyn Controller>,
    p: usize,
}

impl Controller for Metered {
    fn dof(&self) -> usize {
        self.inner.dof()
    }
    fn num_adapted(&self) -> usize {
        self.p + 1
    }
    fn control(&mut self, x: &ControlInput<'_>, out: ControlOutput<'_>) -> Result<(), CtrlError> {
        let (dth, meter) = out.dthetahat.split_at_mut(self.p);
        let inner = x.with_thetahat(&x.thetahat[..self.p]);
        self.inner
            .control(&inner, ControlOutput::new(&mut *out.tau, dth))?;
        meter[0] = out.tau.iter().map(|t| t * t).sum();
        Ok(())
    }
}

/// Everything one scenario's runs share.
struct Setup {
    label: String,
    scenario: Scenario,
    /// Plant and controller model, built once (the URDF is read once per scenario).
    models: Models,
    design: Design,
    options: SimOptions,
    reference: Trajectory,
    /// The reference at t = 0: the linearization point of the matched gains.
    q_lin: Vec<f64>,
    /// Settling band per joint [rad].
    band: Vec<f64>,
    band_text: String,
    /// The adapted parameters (adaptive scenarios).
    adaptive: Option<AdaptiveSetup>,
    /// J and q of the scenario's own law at CROSS_CHECK_T, through `Scenario::prepare`.
    check: (f64, Vec<f64>),
}

impl Setup {
    fn new(
        label: &str,
        mut scenario: Scenario,
        base: &Path,
        duration: f64,
    ) -> Result<Self, String> {
        let err = |e: String| format!("{label}: {e}");
        let models = scenario
            .build_models(base)
            .map_err(|e| err(e.to_string()))?;
        scenario.duration = CROSS_CHECK_T;
        let mut prep = scenario
            .prepare_with(&models, base, label)
            .map_err(|e| err(e.to_string()))?;
        let short = simulate(&mut prep.closed_loop, &prep.x0, &prep.options, None)
            .map_err(|e| err(e.to_string()))?;
        let last = short.log.last().ok_or_else(|| err("empty log".into()))?;
        let check = (last.j, last.q.clone());
        scenario.duration = duration;
        let mut options = prep.options;
        options.t_end = duration;
        let n = prep.design.n;
        let mut reference = scenario
            .reference
            .trajectory(n)
            .map_err(|e| err(e.to_string()))?
            .ok_or_else(|| err("the reference is not an explicit trajectory".into()))?;
        let mut r0 = RefSample::zeros(n);
        reference.sample(0.0, &[], &mut r0);
        let (band, band_text) = match &reference {
            Trajectory::Sine { amplitude, .. } => (
                amplitude
                    .iter()
                    .map(|a| SETTLING_FRACTION * a.abs())
                    .collect(),
                "1 % of each joint's sine amplitude".to_string(),
            ),
            _ => {
                let (q0, _) = scenario.initial.check(n).map_err(|e| err(e.to_string()))?;
                let e0 = q0
                    .iter()
                    .zip(&r0.q)
                    .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
                (
                    vec![SETTLING_FRACTION * e0; n],
                    format!("1 % of max_i |q~_i(0)| = {:.4} rad", SETTLING_FRACTION * e0),
                )
            }
        };
        let adaptive = match scenario.controller.adaptive_spec() {
            Some(a) => Some(
                a.setup(
                    models.controller.dynamics().as_ref(),
                    models.plant.dynamics().as_ref(),
                )
                .map_err(|e| err(e.to_string()))?,
            ),
            None => None,
        };
        Ok(Self {
            label: label.into(),
            scenario,
            models,
            design: prep.design,
            options,
            reference,
            q_lin: r0.q,
            band,
            band_text,
            adaptive,
            check,
        })
    }

    fn controller_model(&self) -> Result<BoxModel, String> {
        Ok(self.models.controller.dynamics())
    }

    /// The adapted parameters, or an error naming the law that needs them.
    fn adapted(&self, law: Law) -> Result<&AdaptiveSetup, String> {
        self.adaptive
            .as_ref()
            .ok_or_else(|| format!("{}: {} needs unknown parameters", self.label, law.label()))
    }

    /// M0 = M(q_lin) of the controller model.
    fn m0(&self) -> Result<DMatrix<f64>, String> {
        let mut model = self.controller_model()?;
        let n = self.design.n;
        let mut m0 = DMatrix::zeros(n, n);
        model.mass_matrix(&self.q_lin, &mut m0);
        Ok(m0)
    }

    /// The law as a scenario law (`controller.law`), on the scenario's controller model
    /// and unknown parameters: built by `ControllerSpec::build`, the wiring every scenario
    /// uses.
    fn controller(&self, law: Law) -> Result<Box<dyn Controller>, String> {
        let model = self.scenario.controller.model().cloned();
        let adaptive = || -> Result<AdaptiveSpec, String> {
            self.scenario
                .controller
                .adaptive_spec()
                .cloned()
                .ok_or_else(|| format!("{}: {} needs unknown parameters", self.label, law.label()))
        };
        let spec = match law {
            Law::Optimal => ControllerSpec::Optimal { model },
            Law::Adaptive => ControllerSpec::Adaptive(adaptive()?),
            Law::PdPlus => ControllerSpec::PdPlus { model },
            Law::CtLqr => ControllerSpec::ComputedTorqueLqr { model },
            Law::CtLqrTorqueWeight => ControllerSpec::ComputedTorqueLqrScaled { model },
            Law::SlotineLi => ControllerSpec::SlotineLi(adaptive()?),
        };
        let plant = self.models.plant.dynamics();
        let (c, _) = spec
            .build(
                &self.design,
                &self.models.controller,
                plant.as_ref(),
                &self.q_lin,
            )
            .map_err(|e| format!("{}: {}: {e}", self.label, law.label()))?;
        Ok(c)
    }

    fn run(&self, law: Law) -> Result<Row, String> {
        self.run_with_log(law).map(|(row, _)| row)
    }

    /// The row and the run's log.
    fn run_with_log(&self, law: Law) -> Result<(Row, Vec<optctl_sim::LogRow>), String> {
        let err = |e: String| format!("{}: {}: {e}", self.label, law.label());
        let adapted = if law.adaptive() {
            Some(self.adapted(law)?)
        } else {
            None
        };
        let p = adapted.map_or(0, |a| a.theta_true.len());
        let inner = self.controller(law)?;
        let ctrl = Box::new(Metered { inner, p });
        let ktheta = adapted.map(|a| {
            // The metering state carries no weight in V_X.
            let mut k = DMatrix::zeros(p + 1, p + 1);
            k.view_mut((0, 0), (p, p)).copy_from(&a.k_theta);
            k
        });
        let (mut theta_true, mut th0) = adapted.map_or((vec![], vec![]), |a| {
            (a.theta_true.clone(), a.thetahat0.clone())
        });
        theta_true.push(0.0);
        th0.push(0.0);
        let plant: optctl_sim::Plant = self.models.plant.dynamics();
        let monitor = Monitor::new(&self.design, ktheta);
        let mut cl = ClosedLoop::new(
            plant,
            ctrl,
            Box::new(self.reference.clone()),
            monitor,
            theta_true,
            None,
        )
        .map_err(|e| err(e.to_string()))?;
        let (q0, qd0) = self
            .scenario
            .initial
            .check(self.design.n)
            .map_err(|e| err(e.to_string()))?;
        let x0 = cl
            .initial_state(&q0, &qd0, &th0)
            .map_err(|e| err(e.to_string()))?;
        let res = simulate(&mut cl, &x0, &self.options, None).map_err(|e| err(e.to_string()))?;
        let s = &res.summary;
        let th = s
            .thetahat_final
            .as_ref()
            .ok_or_else(|| err("no final state".into()))?;
        let (settling_time, final_error_in_bands) = settling(&res.log, &self.band);
        let truth = adapted.map_or(&[][..], |a| &a.theta_true);
        let dist = |v: &[f64]| -> f64 {
            v.iter()
                .zip(truth)
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>()
                .sqrt()
        };
        let is_own_law = matches!(
            (law, &self.scenario.controller),
            (Law::Optimal, ControllerSpec::Optimal { .. })
                | (Law::Adaptive, ControllerSpec::Adaptive(_))
        );
        if is_own_law {
            self.cross_check(&res.log)?;
        }
        let row = Row {
            scenario: self.label.clone(),
            law,
            j: s.j_final,
            int_tau2: th[p],
            peak_tau: s.max_abs_tau,
            settling_time,
            final_error_in_bands,
            param_error: law.adaptive().then(|| dist(&th[..p])),
            param_error0: adapted.map(|a| dist(&a.thetahat0)),
            t_end: self.options.t_end,
        };
        Ok((row, res.log))
    }

    /// The scenario's own law, run here, must reproduce `Scenario::prepare`'s run: this
    /// checks that plant, controller model and reference were rebuilt the same way.
    fn cross_check(&self, log: &[optctl_sim::LogRow]) -> Result<(), String> {
        let row = log
            .iter()
            .find(|r| (r.t - CROSS_CHECK_T).abs() < 1e-9)
            .ok_or_else(|| format!("{}: no log sample at {CROSS_CHECK_T} s", self.label))?;
        let (j, q) = &self.check;
        let dq = row
            .q
            .iter()
            .zip(q)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        let dj = (row.j - j).abs() / j.abs().max(1e-12);
        if dj > 1e-6 || dq > 1e-7 {
            return Err(format!(
                "{}: the rebuilt closed loop differs from the scenario's at {CROSS_CHECK_T} s \
                 (relative J difference {dj:e}, max |q difference| {dq:e})",
                self.label
            ));
        }
        Ok(())
    }

    fn tuning(&self) -> Result<String, String> {
        let d = &self.design;
        let n = d.n;
        let m0 = self.m0()?;
        let g = linearized_gains(d, &m0).map_err(|e| e.to_string())?;
        let lqr = ComputedTorqueLqr::from_design(d, self.controller_model()?)
            .map_err(|e| e.to_string())?;
        let k = lqr.gain();
        let model = self.controller_model()?;
        let sl = SlotineLi::matched(d, model, &self.q_lin, &[], DMatrix::zeros(0, 0))
            .map_err(|e| e.to_string())?;
        let t11 = d
            .scalar_t11
            .map_or_else(|| fmt_mat(&d.t11), |t| format!("{} I", num(t)));
        let mut s = format!(
            "**{}** (T11 = {t11}, T12 = {}, R^-1 = {}; linearization at q_r(0) = [{}]): \
             PD+ K_p = {}, K_d = {} (= M0 T12/t11 + R^-1 with M0 = M(q_r(0)) of the controller's \
             model); LQR K_lqr = [K_v K_q] with K_v = {}, K_q = {}; Slotine-Li Lambda = {}, K_D = {}",
            self.label,
            fmt_mat(&d.t12),
            fmt_mat(&d.r_inv),
            self.q_lin
                .iter()
                .map(|v| num(*v))
                .collect::<Vec<_>>()
                .join(", "),
            fmt_mat(&g.kp),
            fmt_mat(&g.kd),
            fmt_mat(&k.columns(0, n).into_owned()),
            fmt_mat(&k.columns(n, n).into_owned()),
            fmt_mat(sl.lambda()),
            fmt_mat(sl.kd()),
        );
        if let Some(a) = &self.adaptive {
            let gamma = gamma_matching(d, &a.k_theta).map_err(|e| e.to_string())?;
            s.push_str(&format!(
                ", Gamma = K_theta / t11^2 = {} (K_theta = {}); unknown: {}",
                fmt_mat(&gamma),
                fmt_mat(&a.k_theta),
                a.unknown.join(", ")
            ));
        }
        s.push_str(&format!("; settling band: {}.", self.band_text));
        Ok(s)
    }
}

/// The first log time after which every joint stays within its band, and the final error
/// in units of the band.
fn settling(log: &[optctl_sim::LogRow], band: &[f64]) -> (Option<f64>, f64) {
    let ratio = |r: &optctl_sim::LogRow| -> f64 {
        r.q.iter()
            .zip(&r.q_r)
            .zip(band)
            .fold(0.0f64, |m, ((a, b), w)| m.max((a - b).abs() / w))
    };
    let last_out = log.iter().rposition(|r| ratio(r) > 1.0);
    let settled = match last_out {
        None => log.first().map(|r| r.t),
        Some(i) if i + 1 < log.len() => Some(log[i + 1].t),
        Some(_) => None,
    };
    (settled, log.last().map_or(f64::NAN, ratio))
}

fn two_link(text: &str, key: &str, exact: bool) -> Result<Scenario, String> {
    let mut s = Scenario::parse(text, key).map_err(|e| e.to_string())?;
    if exact && let ModelSpec::PaperTwoLink(p) = &mut s.plant {
        p.coriolis = Coriolis::Exact;
    }
    Ok(s)
}

/// Runs every scenario and law. `root` is the workspace root.
pub fn run(root: &Path) -> Result<Baselines, String> {
    let here = Path::new(".");
    let mut setups: Vec<(Setup, Vec<Law>)> = Vec::new();
    let known = vec![
        Law::Optimal,
        Law::PdPlus,
        Law::CtLqr,
        Law::CtLqrTorqueWeight,
    ];
    let adaptive = vec![Law::Adaptive, Law::SlotineLi];
    for exact in [false, true] {
        let c = if exact {
            "exact C"
        } else {
            "C = 1/2 Mdot as printed"
        };
        setups.push((
            Setup::new(
                &format!("paper-fig3, two-link, {c}"),
                two_link(PAPER_FIG3, "paper-fig3", exact)?,
                here,
                TWO_LINK_DURATION,
            )?,
            known.clone(),
        ));
        setups.push((
            Setup::new(
                &format!("paper-fig4, two-link, {c}"),
                two_link(PAPER_FIG4, "paper-fig4", exact)?,
                here,
                TWO_LINK_DURATION,
            )?,
            adaptive.clone(),
        ));
    }
    let panda_path = root.join(PANDA_SCENARIO);
    let panda = Scenario::from_file(&panda_path).map_err(|e| e.to_string())?;
    let panda_base = panda_path.parent().unwrap_or(root).to_path_buf();
    let duration = panda.duration;
    setups.push((
        Setup::new("panda-sine-payload", panda, &panda_base, duration)?,
        known.into_iter().chain(adaptive).collect(),
    ));
    // Every run is independent: spread them over the available cores (results are put
    // back in table order, so the output does not depend on the scheduling).
    let jobs: Vec<(&Setup, Law)> = setups
        .iter()
        .flat_map(|(s, laws)| laws.iter().map(move |&l| (s, l)))
        .collect();
    let workers = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .clamp(1, jobs.len().max(1));
    let next = std::sync::atomic::AtomicUsize::new(0);
    let mut results: Vec<Option<Result<Row, String>>> = vec![None; jobs.len()];
    std::thread::scope(|sc| {
        let handles: Vec<_> = (0..workers)
            .map(|_| {
                sc.spawn(|| {
                    let mut done = Vec::new();
                    loop {
                        let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        let Some((setup, law)) = jobs.get(k) else {
                            break;
                        };
                        done.push((k, setup.run(*law)));
                    }
                    done
                })
            })
            .collect();
        for h in handles {
            // A panicked worker leaves its rows empty; they are reported below.
            if let Ok(done) = h.join() {
                for (k, r) in done {
                    results[k] = Some(r);
                }
            }
        }
    });
    let rows = results
        .into_iter()
        .map(|r| r.unwrap_or_else(|| Err("a baseline run panicked".into())))
        .collect::<Result<Vec<Row>, String>>()?;
    let tuning = setups
        .iter()
        .map(|(s, _)| s.tuning())
        .collect::<Result<Vec<String>, String>>()?;
    Ok(Baselines { rows, tuning })
}

#[cfg(test)]
mod tests;
