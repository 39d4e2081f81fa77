//! The reference model of eq (4): `qdd_r + K_d qd_r + K_p q_r = K_r r(t)`, driven by a
//! bounded signal `r(t)` (any [`Reference`]; its position is used as `r`). Its state
//! `(q_r, qd_r)` is integrated with the plant.

use nalgebra::DMatrix;

use crate::error::CtrlError;
use crate::reference::{RefSample, Reference};

/// Eq (4) with gains `K_d`, `K_p`, `K_r` (n x n) and input `r(t)`.
#[derive(Clone)]
pub struct ReferenceModel {
    kd: DMatrix<f64>,
    kp: DMatrix<f64>,
    kr: DMatrix<f64>,
    r: Box<dyn Reference>,
    q0: Vec<f64>,
    qd0: Vec<f64>,
    /// Preallocated sample of r(t), so evaluating (4) allocates nothing.
    scratch: RefSample,
}

impl ReferenceModel {
    /// Builds the model and checks that it is stable: every eigenvalue of
    /// `[[-K_d, -K_p], [I, 0]]` has a negative real part. `q0`, `qd0`: initial `q_r, qd_r`.
    pub fn new(
        kd: DMatrix<f64>,
        kp: DMatrix<f64>,
        kr: DMatrix<f64>,
        r: Box<dyn Reference>,
        q0: Vec<f64>,
        qd0: Vec<f64>,
    ) -> Result<Self, CtrlError> {
        let n = r.dof();
        for (name, m) in [("K_d", &kd), ("K_p", &kp), ("K_r", &kr)] {
            if m.shape() != (n, n) {
                return Err(CtrlError::Dimension {
                    name: name.into(),
                    expected: format!("{n} x {n}"),
                    got: format!("{} x {}", m.nrows(), m.ncols()),
                });
            }
            if let Some(index) = m.iter().position(|x| !x.is_finite()) {
                return Err(CtrlError::NonFinite {
                    name: name.into(),
                    index,
                });
            }
        }
        if r.state_dim() != 0 {
            return Err(CtrlError::Trajectory(
                "the input r(t) of the reference model (4) must be an explicit trajectory".into(),
            ));
        }
        crate::error::check_vec("reference q_r(0)", &q0, n)?;
        crate::error::check_vec("reference qd_r(0)", &qd0, n)?;
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        a.view_mut((0, 0), (n, n)).copy_from(&(-&kd));
        a.view_mut((0, n), (n, n)).copy_from(&(-&kp));
        a.view_mut((n, 0), (n, n)).fill_with_identity();
        for ev in a.complex_eigenvalues().iter() {
            if !(ev.re < 0.0) {
                let sign = if ev.im < 0.0 { '-' } else { '+' };
                return Err(CtrlError::UnstableReference {
                    re: ev.re,
                    im: ev.im.abs(),
                    sign,
                });
            }
        }
        Ok(Self {
            kd,
            kp,
            kr,
            r,
            q0,
            qd0,
            scratch: RefSample::zeros(n),
        })
    }

    fn qdd(&mut self, t: f64, state: &[f64], out: &mut [f64]) {
        let n = self.r.dof();
        let r = &mut self.scratch;
        self.r.sample(t, &[], r);
        let (q, qd) = state.split_at(n);
        for i in 0..n {
            let mut acc = 0.0;
            for j in 0..n {
                acc += self.kr[(i, j)] * r.q[j] - self.kd[(i, j)] * qd[j] - self.kp[(i, j)] * q[j];
            }
            out[i] = acc;
        }
    }
}

impl Reference for ReferenceModel {
    fn dof(&self) -> usize {
        self.r.dof()
    }
    fn state_dim(&self) -> usize {
        2 * self.r.dof()
    }
    fn initial_state(&self, state: &mut [f64]) {
        let n = self.r.dof();
        state[..n].copy_from_slice(&self.q0);
        state[n..].copy_from_slice(&self.qd0);
    }
    fn state_derivative(&mut self, t: f64, state: &[f64], dstate: &mut [f64]) {
        let n = self.r.dof();
        dstate[..n].copy_from_slice(&state[n..]);
        self.qdd(t, state, &mut dstate[n..]);
    }
    fn sample(&mut self, t: f64, state: &[f64], out: &mut RefSample) {
        let n = self.r.dof();
        out.q.copy_from_slice(&state[..n]);
        out.qd.copy_from_slice(&state[n..]);
        self.qdd(t, state, &mut out.qdd);
    }
}
