//! The closed loop as an ODE: plant (eq 1) + reference + control law + adaptation + cost
//! integrals. State layout: `[q (n), qd (n), reference state (r), thetahat (p), J, J52,
//! J*]` where `J' = L(x~, u)` of eq (16) (actual u of eq 11, with the 1/2 factors),
//! `J52' = x~'Q x~ + (tau - G)'R(tau - G)` of eq (52) and `J*' = L(x~, u*)`, the integrand
//! of the bound (46).

use optctl_ctrl::{
    ControlInput, ControlOutput, Controller, CostRates, Monitor, MonitorValues, RefSample,
    Reference,
};
use optctl_dyn::Dynamics;
use optctl_dyn::algorithms::{AllTerms, AllTermsInput};

use crate::error::SimError;
use crate::ode::OdeSystem;
use crate::perturb::Perturbation;

/// A plant model the loop can own, copy and move to (or share with) other threads:
/// implemented for every [`Dynamics`] that is `Clone + Send + Sync + 'static` (not to be
/// implemented by hand). It makes [`Plant`] `Clone`.
pub trait PlantModel: Dynamics + Send + Sync {
    /// A boxed copy of the model (parameters and workspace).
    fn clone_plant(&self) -> Plant;
}

impl<T: Dynamics + Clone + Send + Sync + 'static> PlantModel for T {
    fn clone_plant(&self) -> Plant {
        Box::new(self.clone())
    }
}

impl Clone for Plant {
    fn clone(&self) -> Self {
        (**self).clone_plant()
    }
}

/// A plant model usable in the loop.
pub type Plant = Box<dyn PlantModel>;

/// The closed loop with preallocated buffers; `deriv` allocates nothing. Cloning copies
/// the plant, the law, the reference and every buffer (also the torque-limit counters), so
/// a clone continues exactly as the original would; it is `Send + Sync`, so copies can run
/// on other threads.
#[derive(Clone)]
pub struct ClosedLoop {
    plant: Plant,
    /// The law and the torque it applies.
    act: Actuation,
    reference: Box<dyn Reference>,
    monitor: Monitor,
    theta_true: Vec<f64>,
    n: usize,
    rdim: usize,
    p: usize,
    r: RefSample,
    /// The plant's qdd, M, G and Mdot z1 at the last evaluation.
    terms: AllTerms,
    theta_err: Vec<f64>,
    /// The cost rates of the last evaluation.
    rates: CostRates,
    /// All monitors of the last evaluation, completed on request ([`ClosedLoop::outputs`]).
    last: Option<MonitorValues>,
    /// Sensor imperfections and disturbance torque of sampled-data mode.
    perturbation: Option<Box<Perturbation>>,
    /// The state with q and qd replaced by their measurement (perturbed samples).
    measured: Vec<f64>,
}

/// The control law of the loop, its torque (after limits) and thetahat', and what
/// sampled-data mode holds.
#[derive(Clone)]
struct Actuation {
    controller: Box<dyn Controller>,
    torque_limit: Option<Vec<f64>>,
    held: bool,
    tau: Vec<f64>,
    dth: Vec<f64>,
    held_tau: Vec<f64>,
    held_dth: Vec<f64>,
    /// A torque was clipped since the last accepted step (or control sample).
    clipped: bool,
    limit_hits: usize,
    max_limit_excess: f64,
    /// The disturbance torque held with the controller's torque.
    held_dist: Vec<f64>,
}

impl Actuation {
    /// The torque and thetahat' at `x` (the held ones in sampled-data mode, with the held
    /// disturbance when `disturbed`), the torque clipped to its limits.
    fn apply(&mut self, t: f64, x: &ControlInput<'_>, disturbed: bool) -> Result<(), SimError> {
        if self.held {
            self.tau.copy_from_slice(&self.held_tau);
            self.dth.copy_from_slice(&self.held_dth);
        } else {
            let out = ControlOutput::new(&mut self.tau, &mut self.dth);
            self.controller
                .control(x, out)
                .map_err(|e| SimError::ControllerFailed {
                    t,
                    reason: Box::new(e),
                })?;
        }
        if let Some(lim) = &self.torque_limit {
            for (i, tau) in self.tau.iter_mut().enumerate() {
                let excess = tau.abs() - lim[i];
                if excess > 0.0 {
                    self.clipped = true;
                    self.max_limit_excess = self.max_limit_excess.max(excess);
                    *tau = tau.clamp(-lim[i], lim[i]);
                }
            }
        }
        if self.held && disturbed {
            for (t, d) in self.tau.iter_mut().zip(&self.held_dist) {
                *t += d;
            }
        }
        Ok(())
    }
}

/// What the loop computed at its last evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outputs<'a> {
    /// Applied torque (after limits).
    pub tau: &'a [f64],
    /// The actual control variable u of eq (11).
    pub u: &'a [f64],
    /// Reference sample.
    pub r: &'a RefSample,
    /// Monitor scalars (V, V_X, L, ...).
    pub values: MonitorValues,
}

impl ClosedLoop {
    /// Assembles the loop. `theta_true` are the plant's true values of the adapted
    /// parameters (length p, for V_X), `torque_limit` optional per-joint |tau| bounds.
    pub fn new(
        plant: Plant,
        controller: Box<dyn Controller>,
        reference: Box<dyn Reference>,
        monitor: Monitor,
        theta_true: Vec<f64>,
        torque_limit: Option<Vec<f64>>,
    ) -> Result<Self, SimError> {
        let n = plant.dof();
        let p = controller.num_adapted();
        if controller.dof() != n || reference.dof() != n {
            return Err(SimError::Config(format!(
                "plant has {n} joints, controller {}, reference {}",
                controller.dof(),
                reference.dof()
            )));
        }
        if theta_true.len() != p {
            return Err(SimError::Config(format!(
                "{p} adapted parameters but {} true values",
                theta_true.len()
            )));
        }
        if let Some(l) = &torque_limit
            && (l.len() != n || l.iter().any(|x| !(*x > 0.0)))
        {
            return Err(SimError::Config(format!(
                "torque limits need {n} positive values"
            )));
        }
        let rdim = reference.state_dim();
        Ok(Self {
            plant,
            act: Actuation {
                controller,
                torque_limit,
                held: false,
                tau: vec![0.0; n],
                dth: vec![0.0; p],
                held_tau: vec![0.0; n],
                held_dth: vec![0.0; p],
                clipped: false,
                limit_hits: 0,
                max_limit_excess: 0.0,
                held_dist: vec![0.0; n],
            },
            reference,
            monitor,
            theta_true,
            n,
            rdim,
            p,
            r: RefSample::zeros(n),
            terms: AllTerms::new(n),
            theta_err: vec![0.0; p],
            rates: CostRates::default(),
            last: None,
            perturbation: None,
            measured: Vec::new(),
        })
    }

    /// The plant's true values of the adapted parameters (for V_X of eq 50).
    pub fn theta_true(&self) -> &[f64] {
        &self.theta_true
    }

    /// Number of joints n.
    pub fn dof(&self) -> usize {
        self.n
    }
    /// Number of adapted parameters p.
    pub fn num_adapted(&self) -> usize {
        self.p
    }
    /// Offset of thetahat in the state.
    pub fn theta_offset(&self) -> usize {
        2 * self.n + self.rdim
    }
    /// Offset of J (J52 and J* follow).
    pub fn cost_offset(&self) -> usize {
        2 * self.n + self.rdim + self.p
    }

    /// The initial state from q0, qd0, thetahat0 (costs start at zero).
    pub fn initial_state(
        &self,
        q0: &[f64],
        qd0: &[f64],
        thetahat0: &[f64],
    ) -> Result<Vec<f64>, SimError> {
        let n = self.n;
        if q0.len() != n || qd0.len() != n || thetahat0.len() != self.p {
            return Err(SimError::Config(format!(
                "initial state needs q ({n}), qd ({n}) and thetahat ({}) values; got {}, {}, {}",
                self.p,
                q0.len(),
                qd0.len(),
                thetahat0.len()
            )));
        }
        let mut x = vec![0.0; self.dim()];
        x[..n].copy_from_slice(q0);
        x[n..2 * n].copy_from_slice(qd0);
        self.reference
            .initial_state(&mut x[2 * n..2 * n + self.rdim]);
        let o = self.theta_offset();
        x[o..o + self.p].copy_from_slice(thetahat0);
        Ok(x)
    }

    /// Zero-order hold: evaluates the controller at (t, x) and holds tau and thetahat'
    /// until the next call; `deriv` then uses the held values. A sample whose torque is
    /// clipped counts once in [`ClosedLoop::torque_limit_report`].
    /// With a [`Perturbation`] the controller sees the measured q, qd and the disturbance
    /// torque is added to the held torque (after its limits).
    pub fn sample_controller(&mut self, t: f64, x: &[f64]) -> Result<(), SimError> {
        self.act.held = false;
        self.act.clipped = false;
        if let Some(p) = self.perturbation.as_mut() {
            let n = self.n;
            let mut m = std::mem::take(&mut self.measured);
            m.copy_from_slice(x);
            let (q, qd) = m.split_at_mut(n);
            p.measure(&x[..n], &x[n..2 * n], q, &mut qd[..n]);
            self.act.held_dist.copy_from_slice(p.disturbance(t));
            let r = self.control(t, &m);
            self.measured = m;
            r?;
        } else {
            self.control(t, x)?;
        }
        if std::mem::take(&mut self.act.clipped) {
            self.act.limit_hits += 1;
        }
        self.act.held_tau.copy_from_slice(&self.act.tau);
        self.act.held_dth.copy_from_slice(&self.act.dth);
        self.act.held = true;
        Ok(())
    }

    /// Sets (or removes) the perturbations of sampled-data mode; the loop must then be run
    /// with a control period (checked by the scenario).
    pub fn set_perturbation(&mut self, p: Option<Perturbation>) {
        self.measured = if p.is_some() {
            vec![0.0; self.dim()]
        } else {
            Vec::new()
        };
        self.act.held_dist.fill(0.0);
        self.perturbation = p.map(Box::new);
    }

    /// Replaces the reference by `reference` (same joint count and internal state size, so
    /// the state layout stays) and returns the one it replaces. The linear analysis
    /// ([`crate::diagnosis`]) uses it to linearize at zero tracking error.
    pub fn replace_reference(
        &mut self,
        reference: Box<dyn Reference>,
    ) -> Result<Box<dyn Reference>, SimError> {
        if reference.dof() != self.n || reference.state_dim() != self.rdim {
            return Err(SimError::Config(format!(
                "a replacement reference needs {} joints and {} states; got {} and {}",
                self.n,
                self.rdim,
                reference.dof(),
                reference.state_dim()
            )));
        }
        Ok(std::mem::replace(&mut self.reference, reference))
    }

    /// Back to continuous-time control.
    pub fn release_hold(&mut self) {
        self.act.held = false;
    }

    /// Starts a new run: continuous-time control and the torque-limit counters of
    /// [`ClosedLoop::torque_limit_report`] at zero ([`crate::simulate()`] calls it first,
    /// so running a loop again reports that run alone).
    pub fn reset_run(&mut self) {
        self.act.held = false;
        self.act.clipped = false;
        self.act.limit_hits = 0;
        self.act.max_limit_excess = 0.0;
        self.act.held_dist.fill(0.0);
        if let Some(p) = self.perturbation.as_mut() {
            p.reset();
        }
    }

    /// Marks the end of an accepted integrator step (continuous-time control): the step
    /// counts once in [`ClosedLoop::torque_limit_report`] when a torque was clipped at any
    /// right-hand-side evaluation since the previous accepted step (its stages, those of
    /// rejected attempts from the same start, and log samples inside it). With a held
    /// controller the samples count instead (see [`ClosedLoop::sample_controller`]).
    pub fn step_accepted(&mut self) {
        if std::mem::take(&mut self.act.clipped) && !self.act.held {
            self.act.limit_hits += 1;
        }
    }

    /// Samples the reference at `(t, x)` and applies the law there ([`Actuation::apply`]).
    fn control(&mut self, t: f64, x: &[f64]) -> Result<(), SimError> {
        let n = self.n;
        let rs = &x[2 * n..2 * n + self.rdim];
        self.reference.sample(t, rs, &mut self.r);
        let o = self.theta_offset();
        let input =
            ControlInput::new(&x[..n], &x[n..2 * n], &self.r).with_thetahat(&x[o..o + self.p]);
        self.act.apply(t, &input, self.perturbation.is_some())
    }

    /// The last evaluation's outputs (after `deriv` at the state of interest). The
    /// right-hand side evaluates only the cost rates of the monitors; V, V_X and their
    /// rates are completed here, once per evaluation, from the same plant terms.
    pub fn outputs(&mut self) -> Outputs<'_> {
        let values = match self.last {
            Some(v) => v,
            None => {
                let v =
                    self.monitor
                        .finish(self.rates, &self.terms.m, &self.theta_err, &self.act.dth);
                self.last = Some(v);
                v
            }
        };
        Outputs {
            tau: &self.act.tau,
            u: self.monitor.u.as_slice(),
            r: &self.r,
            values,
        }
    }

    /// How often a torque was clipped to its limit, and the largest excess \[N m\]. The count
    /// is of accepted integrator steps (continuous-time control, see
    /// [`ClosedLoop::step_accepted`]) or of control samples (sampled-data mode) in which at
    /// least one joint was clipped, not of right-hand-side evaluations or joints; the
    /// excess is the largest over all evaluations.
    pub fn torque_limit_report(&self) -> (usize, f64) {
        (self.act.limit_hits, self.act.max_limit_excess)
    }

    /// Names a state component for error messages (joints by name: `qd[joint4]`).
    pub fn state_name(&self, i: usize, derivative: bool) -> String {
        let n = self.n;
        let o = self.theta_offset();
        let c = self.cost_offset();
        let (base, k) = if i < n {
            (if derivative { "qd" } else { "q" }, i)
        } else if i < 2 * n {
            (if derivative { "qdd" } else { "qd" }, i - n)
        } else if i < o {
            ("reference state", i - 2 * n)
        } else if i < c {
            (
                if derivative {
                    "thetahat rate"
                } else {
                    "thetahat"
                },
                i - o,
            )
        } else if i == c {
            return if derivative {
                "L (cost rate)".into()
            } else {
                "J".into()
            };
        } else {
            return if derivative {
                "eq (52) integrand".into()
            } else {
                "J_eq52".into()
            };
        };
        match self.plant.joint_names().get(k).filter(|_| i < 2 * n) {
            Some(name) => format!("{base}[{name}]"),
            None => format!("{base}[{k}]"),
        }
    }
}

impl OdeSystem for ClosedLoop {
    fn dim(&self) -> usize {
        2 * self.n + self.rdim + self.p + 3
    }

    fn deriv(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), SimError> {
        let n = self.n;
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(SimError::NonFinite {
                t,
                quantity: self.state_name(i, false),
                value: x[i],
            });
        }
        let (q, rest) = x.split_at(n);
        let qd = &rest[..n];
        let o = self.theta_offset();
        self.reference.sample(t, &x[2 * n..o], &mut self.r);
        // One plant pass for the dynamics and the monitors: qdd, M, G and Mdot z1. Its
        // torque-free part runs first, so that the law reuses its world kinematics (when
        // it evaluates at the true state, and its model has the plant's tree).
        let pass = self.monitor.errors(q, qd, &self.r);
        let z1 = pass.z1();
        if self
            .plant
            .all_terms_begin(q, qd, z1, &mut self.terms)
            .is_err()
        {
            return Err(SimError::SingularInertia { t });
        }
        let kinematics = self.terms.kinematics();
        let input = ControlInput::new(q, qd, &self.r)
            .with_thetahat(&x[o..o + self.p])
            .with_kinematics(kinematics.as_ref());
        self.act.apply(t, &input, self.perturbation.is_some())?;
        let input = AllTermsInput {
            q,
            qd,
            tau: &self.act.tau,
            z: z1,
        };
        if self.plant.all_terms(&input, &mut self.terms).is_err() {
            return Err(SimError::SingularInertia { t });
        }
        for k in 0..self.p {
            self.theta_err[k] = x[o + k] - self.theta_true[k];
        }
        self.rates = pass.cost_rates(&self.terms, &self.act.tau);
        self.last = None;
        dx[..n].copy_from_slice(qd);
        dx[n..2 * n].copy_from_slice(&self.terms.qdd);
        let rs = &x[2 * n..o];
        self.reference.state_derivative(t, rs, &mut dx[2 * n..o]);
        dx[o..o + self.p].copy_from_slice(&self.act.dth);
        let c = self.cost_offset();
        dx[c] = self.rates.lagrangian;
        dx[c + 1] = self.rates.integrand_eq52;
        dx[c + 2] = self.rates.lagrangian_star;
        if let Some(i) = dx.iter().position(|v| !v.is_finite()) {
            return Err(SimError::NonFinite {
                t,
                quantity: self.state_name(i, true),
                value: dx[i],
            });
        }
        Ok(())
    }
}
