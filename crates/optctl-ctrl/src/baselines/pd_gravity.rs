//! PD control with gravity compensation (Takegaki & Arimoto 1981),
//!
//! ```text
//! tau = G(q) - K_p q~ - K_d qd~,                                   (PD + G)
//! tau = M(q) qdd_r + C(q, qd) qd_r + G(q) - K_p q~ - K_d qd~,      (PD+, Paden & Panja 1988)
//! ```
//!
//! with `q~ = q - q_r`, `qd~ = qd - qd_r`. PD + G regulates to a constant reference; the
//! feedforward of PD+ makes it a tracking law. For a reference at rest
//! (`qd_r = qdd_r = 0`) both are the same law. The default is PD+ (feedforward on).

use nalgebra::{DMatrix, DVector};
use optctl_core::Design;
use optctl_dyn::Dynamics;

use crate::baselines::{check_matrix, linearized_gains};
use crate::controller::{ControlInput, ControlOutput, Controller};
use crate::error::{CtrlError, check_len};

/// PD + gravity compensation (optionally PD+ with model feedforward) on a controller
/// model `D`.
#[derive(Clone, Debug)]
pub struct PdGravity<D: Dynamics> {
    model: D,
    kp: DMatrix<f64>,
    kd: DMatrix<f64>,
    feedforward: bool,
    m: DMatrix<f64>,
    c: DMatrix<f64>,
    g: Vec<f64>,
    /// x~ = (qd~, q~).
    x_tilde: DVector<f64>,
    acc: DVector<f64>,
    vel: DVector<f64>,
    out: DVector<f64>,
}

impl<D: Dynamics> PdGravity<D> {
    /// The law with gains `K_p`, `K_d` (n x n, finite) on `model`, with feedforward.
    pub fn new(model: D, kp: DMatrix<f64>, kd: DMatrix<f64>) -> Result<Self, CtrlError> {
        let n = model.dof();
        check_matrix("K_p", &kp, n, n)?;
        check_matrix("K_d", &kd, n, n)?;
        Ok(Self {
            model,
            kp,
            kd,
            feedforward: true,
            m: DMatrix::zeros(n, n),
            c: DMatrix::zeros(n, n),
            g: vec![0.0; n],
            x_tilde: DVector::zeros(2 * n),
            acc: DVector::zeros(n),
            vel: DVector::zeros(n),
            out: DVector::zeros(n),
        })
    }

    /// The law with the stiffness and damping of the paper's law (36) for `design`,
    /// linearized about rest at `q0` on `model` ([`linearized_gains`]): the two laws then
    /// have the same linearization there and differ only in their nonlinear terms.
    pub fn matched(design: &Design, mut model: D, q0: &[f64]) -> Result<Self, CtrlError> {
        let n = model.dof();
        crate::optimal::check_dof(design, n)?;
        crate::error::check_vec("q0", q0, n)?;
        let mut m0 = DMatrix::zeros(n, n);
        model.mass_matrix(q0, &mut m0);
        let gains = linearized_gains(design, &m0)?;
        Self::new(model, gains.kp, gains.kd)
    }

    /// With `false`, the plain PD + G law (no `M qdd_r + C qd_r`).
    pub fn with_feedforward(mut self, on: bool) -> Self {
        self.feedforward = on;
        self
    }

    /// K_p.
    pub fn kp(&self) -> &DMatrix<f64> {
        &self.kp
    }

    /// K_d.
    pub fn kd(&self) -> &DMatrix<f64> {
        &self.kd
    }

    /// Whether the feedforward `M qdd_r + C qd_r` is applied.
    pub fn feedforward(&self) -> bool {
        self.feedforward
    }

    /// The controller model.
    pub fn model(&self) -> &D {
        &self.model
    }

    /// `tau = G(q) - K_p q~ - K_d qd~` (plus `M(q) qdd_r + C(q, qd) qd_r` with the
    /// feedforward) at the state `x` (its thetahat is not used). Fails when a slice does
    /// not have length n.
    pub fn torque(&mut self, x: &ControlInput<'_>, tau: &mut [f64]) -> Result<(), CtrlError> {
        let (q, qd, r) = (x.q, x.qd, x.r);
        let n = self.g.len();
        x.check(n)?;
        check_len("tau", tau, n)?;
        x.error_state(self.x_tilde.as_mut_slice());
        self.model.gravity(q, &mut self.g);
        let (qd_tilde, q_tilde) = (self.x_tilde.rows(0, n), self.x_tilde.rows(n, n));
        self.out.gemv(-1.0, &self.kp, &q_tilde, 0.0);
        self.out.gemv(-1.0, &self.kd, &qd_tilde, 1.0);
        if self.feedforward {
            self.model.mass_matrix(q, &mut self.m);
            self.model.coriolis_matrix(q, qd, &mut self.c);
            for i in 0..n {
                self.acc[i] = r.qdd[i];
                self.vel[i] = r.qd[i];
            }
            self.out.gemv(1.0, &self.m, &self.acc, 1.0);
            self.out.gemv(1.0, &self.c, &self.vel, 1.0);
        }
        for i in 0..n {
            tau[i] = self.out[i] + self.g[i];
        }
        Ok(())
    }
}

impl<D: Dynamics + Clone + Send + Sync + 'static> Controller for PdGravity<D> {
    fn dof(&self) -> usize {
        self.model.dof()
    }
    fn control(&mut self, x: &ControlInput<'_>, out: ControlOutput<'_>) -> Result<(), CtrlError> {
        self.torque(x, out.tau)
    }
}
