//! The laws behind `optctl.OptimalLaw` and `optctl.AdaptiveLaw`, without Python: the
//! torque (36)/(37) or (48), the update (49), the explicit Euler step of the estimates,
//! and z1 (12) and V (28) of the last call for logging. Every call after construction
//! runs on preallocated buffers: no allocation.

use nalgebra::DMatrix;
use optctl_core::Design;
use optctl_ctrl::{AdaptiveLaw, CtrlError, OptimalLaw, RefSample};
use optctl_ctrl::{ControlInput, ControlOutput};
use optctl_dyn::algorithms::crba;
use optctl_dyn::{Data, Model, UrdfDynamics};

/// One sample: the state `(q, qd)` and the reference `(q_r, qd_r, qdd_r)`, each of length n.
#[derive(Clone, Copy, Debug)]
pub struct Sample<'a> {
    /// Joint positions q.
    pub q: &'a [f64],
    /// Joint velocities qd.
    pub qd: &'a [f64],
    /// Reference position q_r.
    pub q_r: &'a [f64],
    /// Reference velocity qd_r.
    pub qd_r: &'a [f64],
    /// Reference acceleration qdd_r.
    pub qdd_r: &'a [f64],
}

/// The last call's state: q, x~ = (qd~, q~) (5) and z1 = T1 x~ (12).
#[derive(Clone, Debug)]
struct Last {
    valid: bool,
    q: Vec<f64>,
    x_tilde: Vec<f64>,
    z1: Vec<f64>,
}

/// What both laws share: the design, T1 = [T11 T12], the reference sample, the torque
/// buffer, the last call and a workspace for V.
#[derive(Clone, Debug)]
struct Common {
    design: Design,
    t1: DMatrix<f64>,
    r: RefSample,
    tau: Vec<f64>,
    last: Last,
    data: Data<f64>,
}

impl Common {
    fn new(model: &Model<f64>, design: Design) -> Self {
        let n = model.dof();
        Common {
            t1: design.t1(),
            design,
            r: RefSample::zeros(n),
            tau: vec![0.0; n],
            last: Last {
                valid: false,
                q: vec![0.0; n],
                x_tilde: vec![0.0; 2 * n],
                z1: vec![0.0; n],
            },
            data: Data::new(model),
        }
    }

    /// Copies the reference into the sample buffer.
    fn reference(&mut self, x: &Sample<'_>) {
        self.r.q.copy_from_slice(x.q_r);
        self.r.qd.copy_from_slice(x.qd_r);
        self.r.qdd.copy_from_slice(x.qdd_r);
    }

    /// Records q, x~ and z1 = T1 x~ of this call.
    fn record(&mut self, x: &Sample<'_>) {
        let n = x.q.len();
        let l = &mut self.last;
        l.q.copy_from_slice(x.q);
        for i in 0..n {
            l.x_tilde[i] = x.qd[i] - x.qd_r[i];
            l.x_tilde[n + i] = x.q[i] - x.q_r[i];
        }
        for i in 0..n {
            let mut z = 0.0;
            for j in 0..2 * n {
                z += self.t1[(i, j)] * l.x_tilde[j];
            }
            l.z1[i] = z;
        }
        l.valid = true;
    }

    /// V (28) at the last call on `model`: `1/2 z1' M(q) z1 + 1/2 q~' K q~`.
    fn lyapunov(&mut self, model: &Model<f64>) -> Option<f64> {
        let l = &self.last;
        if !l.valid {
            return None;
        }
        let n = l.q.len();
        let m = crba(model, &mut self.data, &l.q);
        let (mut kin, mut pot) = (0.0, 0.0);
        for i in 0..n {
            let qi = l.x_tilde[n + i];
            for j in 0..n {
                kin += l.z1[i] * m[(i, j)] * l.z1[j];
                pot += qi * self.design.k[(i, j)] * l.x_tilde[n + j];
            }
        }
        Some(0.5 * (kin + pot))
    }
}

/// The optimal law (36)/(37) on a copy of a model.
#[derive(Clone, Debug)]
pub struct OptimalCore {
    law: OptimalLaw<UrdfDynamics>,
    c: Common,
}

impl OptimalCore {
    /// The law of `design` on `model`.
    pub fn new(model: &Model<f64>, design: Design) -> Result<Self, CtrlError> {
        let law = OptimalLaw::new(&design, UrdfDynamics::new(model.clone()))?;
        Ok(OptimalCore {
            law,
            c: Common::new(model, design),
        })
    }

    /// The design.
    pub fn design(&self) -> &Design {
        &self.c.design
    }

    /// tau* of (36)/(37) at `x` (slices of length n).
    pub fn torque(&mut self, x: &Sample<'_>) -> Result<&[f64], CtrlError> {
        self.c.reference(x);
        self.law
            .torque(&ControlInput::new(x.q, x.qd, &self.c.r), &mut self.c.tau)?;
        self.c.record(x);
        Ok(&self.c.tau)
    }

    /// z1 (12) of the last call.
    pub fn z1(&self) -> Option<&[f64]> {
        self.c.last.valid.then_some(self.c.last.z1.as_slice())
    }

    /// V (28) of the last call, on the law's model.
    pub fn lyapunov(&mut self) -> Option<f64> {
        let model = self.law.model().model();
        self.c.lyapunov(model)
    }
}

/// Why an adaptive law cannot be built.
#[derive(Debug)]
pub enum BuildError {
    /// From the control layer (names, K_theta, T11).
    Ctrl(CtrlError),
    /// A bad initial estimate.
    Input(String),
}

/// The adaptive law (48)-(49) on a copy of a model, holding the estimates thetahat.
#[derive(Clone, Debug)]
pub struct AdaptiveCore {
    law: AdaptiveLaw<UrdfDynamics>,
    c: Common,
    thetahat: Vec<f64>,
    dthetahat: Vec<f64>,
    /// thetahat at the last call (for V_X).
    last_thetahat: Vec<f64>,
}

impl AdaptiveCore {
    /// The law of `design` (T11 = t11 I) on `model` with the unknown parameters `unknown`
    /// (parameter or body names), the gain `ktheta` (p x p) and `thetahat0` (the model's
    /// values when `None`).
    pub fn new(
        model: &Model<f64>,
        design: Design,
        unknown: &[String],
        ktheta: DMatrix<f64>,
        thetahat0: Option<&[f64]>,
    ) -> Result<Self, BuildError> {
        let dynamics = UrdfDynamics::new(model.clone());
        // The parameter vector extended by the armature: `unknown` may name `<joint>.armature`.
        let theta: Vec<f64> = dynamics
            .params()
            .iter()
            .chain(dynamics.armature_params())
            .copied()
            .collect();
        let law = AdaptiveLaw::new(&design, dynamics, unknown, ktheta).map_err(BuildError::Ctrl)?;
        let idx = law.unknown_indices();
        let p = idx.len();
        let thetahat = match thetahat0 {
            None => idx.iter().map(|&i| theta[i]).collect(),
            Some(v) => {
                check_estimates("thetahat0", v, p).map_err(BuildError::Input)?;
                v.to_vec()
            }
        };
        Ok(AdaptiveCore {
            law,
            c: Common::new(model, design),
            last_thetahat: thetahat.clone(),
            thetahat,
            dthetahat: vec![0.0; p],
        })
    }

    /// The design.
    pub fn design(&self) -> &Design {
        &self.c.design
    }
    /// The law (unknown names, indices, K_theta, its model).
    pub fn law(&self) -> &AdaptiveLaw<UrdfDynamics> {
        &self.law
    }
    /// The estimates thetahat (in the order of the unknown parameters).
    pub fn thetahat(&self) -> &[f64] {
        &self.thetahat
    }
    /// Replaces the estimates (length p, finite).
    pub fn set_thetahat(&mut self, v: &[f64]) -> Result<(), String> {
        check_estimates("thetahat", v, self.thetahat.len())?;
        self.thetahat.copy_from_slice(v);
        Ok(())
    }
    /// thetahat' of the last call.
    pub fn thetahat_dot(&self) -> &[f64] {
        &self.dthetahat
    }
    /// The torque of the last call.
    pub fn tau(&self) -> &[f64] {
        &self.c.tau
    }

    /// tau of (48) and thetahat' = -K_theta^-1 psi' z1 of (49) at `x`, with the current
    /// thetahat (not changed); read them with [`AdaptiveCore::tau`] and
    /// [`AdaptiveCore::thetahat_dot`].
    pub fn eval(&mut self, x: &Sample<'_>) -> Result<(), CtrlError> {
        self.c.reference(x);
        let input = ControlInput {
            q: x.q,
            qd: x.qd,
            r: &self.c.r,
            thetahat: &self.thetahat,
            kinematics: None,
        };
        self.law.step(
            &input,
            ControlOutput::new(&mut self.c.tau, &mut self.dthetahat),
        )?;
        self.last_thetahat.copy_from_slice(&self.thetahat);
        self.c.record(x);
        Ok(())
    }

    /// One sample of period `dt` as the sampled-data mode of `optctl simulate` holds it:
    /// the torque of (48) at `x` (held over the period), and thetahat advanced by explicit
    /// Euler, `thetahat += dt * thetahat'` of (49) (the estimate at the next sample).
    pub fn step(&mut self, dt: f64, x: &Sample<'_>) -> Result<(), CtrlError> {
        self.eval(x)?;
        for (t, d) in self.thetahat.iter_mut().zip(&self.dthetahat) {
            *t += dt * d;
        }
        Ok(())
    }

    /// z1 (12) of the last call.
    pub fn z1(&self) -> Option<&[f64]> {
        self.c.last.valid.then_some(self.c.last.z1.as_slice())
    }

    /// V (28) of the last call, on the law's model with the estimates of that call.
    pub fn lyapunov(&mut self) -> Option<f64> {
        let model = self.law.model().model();
        self.c.lyapunov(model)
    }

    /// V_X (50) of the last call for the true values `theta` of the unknown parameters:
    /// `V + 1/2 (thetahat - theta)' K_theta (thetahat - theta)`.
    pub fn lyapunov_x(&mut self, theta: &[f64]) -> Option<f64> {
        let v = self.lyapunov()?;
        let k = self.law.ktheta();
        let e = |i: usize| self.last_thetahat[i] - theta[i];
        let mut s = 0.0;
        for i in 0..theta.len() {
            for j in 0..theta.len() {
                s += e(i) * k[(i, j)] * e(j);
            }
        }
        Some(v + 0.5 * s)
    }
}

fn check_estimates(name: &str, v: &[f64], p: usize) -> Result<(), String> {
    if v.len() != p {
        return Err(format!(
            "{name} has {} values, the law has {p} unknown parameters",
            v.len()
        ));
    }
    crate::arrays::check_finite(name, v, None)
}
