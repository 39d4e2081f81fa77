//! The paper's analytic two-link arm with point masses (eqs 53-56 of Johansson 1990).
//!
//! Coordinates are the paper's: `q1`, `q2` are ABSOLUTE angles of each link from the
//! upward vertical, so `U = (m1 + m2) g l1 cos q1 + m2 g l2 cos q2` (eq 53). A URDF of the
//! same arm has relative joint angles (`q2_rel = q2 - q1`).
//!
//! Two variants of `C` are provided (DESIGN.md, errata):
//! - [`CoriolisVariant::PaperHalfMdot`]: `C = 1/2 Mdot` exactly as printed in eq (55);
//!   it is not the Coriolis matrix of this mechanism (`C qd` is wrong), but it is what the
//!   paper's figures were simulated with.
//! - [`CoriolisVariant::Exact`]: the Christoffel-consistent Coriolis matrix, giving
//!   `C qd = m2 l1 l2 sin(q1 - q2) [qd2^2, -qd1^2]`.
//!
//! The parameter vector is `theta = [m1, m2]` (names `link1.m`, `link2.m`); every term of
//! eq (1) is linear and homogeneous in it, so each regressor column is the dynamics
//! evaluated with a unit mass on one link. With `theta = m2` unknown the paper regressor
//! gives exactly eqs (57)-(58).

use crate::algorithms::{NotPositiveDefinite, RneaMdotInput};
pub use crate::coriolis_variant::CoriolisVariant;
use crate::dynamics::{Dynamics, LinearInParameters};
use crate::error::{DynError, ModelError};
use nalgebra::DMatrix;

/// Physical constants of the two-link arm of Fig. 2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoLinkParams {
    /// Point mass at the end of link 1 \[kg\].
    pub m1: f64,
    /// Point mass at the end of link 2 (the load) \[kg\].
    pub m2: f64,
    /// Length of link 1 \[m\].
    pub l1: f64,
    /// Length of link 2 \[m\].
    pub l2: f64,
    /// Gravitational acceleration [m/s^2].
    pub g: f64,
}

impl TwoLinkParams {
    /// The values of the paper's simulations (Figs. 3, 4): m1 = 1, m2 = 10, l1 = l2 = 1.
    pub fn paper() -> Self {
        Self {
            m1: 1.0,
            m2: 10.0,
            l1: 1.0,
            l2: 1.0,
            g: 9.81,
        }
    }
}

/// The analytic two-link arm of eqs (53)-(56), implementing [`Dynamics`] and
/// [`LinearInParameters`] with `theta = [m1, m2]`.
#[derive(Debug, Clone)]
pub struct TwoLinkArm {
    p: TwoLinkParams,
    variant: CoriolisVariant,
    joint_names: Vec<String>,
    body_names: Vec<String>,
    param_names: Vec<String>,
    theta: Vec<f64>,
}

/// The four terms of eq (1) for given masses, as fixed-size arrays.
struct Terms {
    m: [[f64; 2]; 2],
    c: [[f64; 2]; 2],
    g: [f64; 2],
    mdot: [[f64; 2]; 2],
}

impl TwoLinkArm {
    /// The arm with the given constants and Coriolis variant.
    pub fn new(p: TwoLinkParams, variant: CoriolisVariant) -> Self {
        Self {
            p,
            variant,
            joint_names: vec!["q1".into(), "q2".into()],
            body_names: vec!["link1".into(), "link2".into()],
            param_names: vec!["link1.m".into(), "link2.m".into()],
            theta: vec![p.m1, p.m2],
        }
    }

    /// The paper's arm (m1 = 1, m2 = 10, l1 = l2 = 1) with the chosen `C`.
    pub fn paper(variant: CoriolisVariant) -> Self {
        Self::new(TwoLinkParams::paper(), variant)
    }

    /// The constants of this arm.
    pub fn constants(&self) -> TwoLinkParams {
        self.p
    }

    /// The Coriolis variant of this arm.
    pub fn variant(&self) -> CoriolisVariant {
        self.variant
    }

    /// Potential energy `U(q) = (m1 + m2) g l1 cos q1 + m2 g l2 cos q2` (eq 53).
    pub fn potential_energy(&self, q: &[f64]) -> f64 {
        let p = &self.p;
        (p.m1 + p.m2) * p.g * p.l1 * q[0].cos() + p.m2 * p.g * p.l2 * q[1].cos()
    }

    /// M (54), C (55, per variant), G (56) and Mdot for masses `(m1, m2)`.
    fn terms(&self, m1: f64, m2: f64, q: &[f64], qd: &[f64]) -> Terms {
        let TwoLinkParams { l1, l2, g, .. } = self.p;
        let (s1, c1) = q[0].sin_cos();
        let (s2, c2) = q[1].sin_cos();
        // cos(q1 - q2) = s1 s2 + c1 c2 and sin(q2 - q1) = c1 s2 - s1 c2, as in (54)-(55).
        let c12 = s1 * s2 + c1 * c2;
        let s21 = c1 * s2 - s1 * c2;
        let a = m2 * l1 * l2;
        let m12 = a * c12;
        let md12 = a * s21 * (qd[0] - qd[1]);
        let c = match self.variant {
            CoriolisVariant::PaperHalfMdot => [[0.0, 0.5 * md12], [0.5 * md12, 0.0]],
            // Christoffel symbols of M: C12 = -a sin(q1 - q2) ... with sin(q1-q2) = -s21.
            CoriolisVariant::Exact => [[0.0, -a * s21 * qd[1]], [a * s21 * qd[0], 0.0]],
        };
        Terms {
            m: [[(m1 + m2) * l1 * l1, m12], [m12, m2 * l2 * l2]],
            c,
            g: [-(m1 + m2) * l1 * g * s1, -m2 * l2 * g * s2],
            mdot: [[0.0, md12], [md12, 0.0]],
        }
    }

    fn nominal(&self, q: &[f64], qd: &[f64]) -> Terms {
        self.terms(self.p.m1, self.p.m2, q, qd)
    }

    /// Fills the two columns of a regressor from `f(terms with a unit mass on link j)`.
    fn fill_columns(
        &self,
        q: &[f64],
        qd: &[f64],
        y: &mut DMatrix<f64>,
        f: impl Fn(&Terms) -> [f64; 2],
    ) {
        for (j, (m1, m2)) in [(1.0, 0.0), (0.0, 1.0)].into_iter().enumerate() {
            let col = f(&self.terms(m1, m2, q, qd));
            y[(0, j)] = col[0];
            y[(1, j)] = col[1];
        }
    }
}

fn mat_vec(a: &[[f64; 2]; 2], x: &[f64]) -> [f64; 2] {
    [
        a[0][0] * x[0] + a[0][1] * x[1],
        a[1][0] * x[0] + a[1][1] * x[1],
    ]
}

fn copy_into(a: &[[f64; 2]; 2], out: &mut DMatrix<f64>) {
    for i in 0..2 {
        for j in 0..2 {
            out[(i, j)] = a[i][j];
        }
    }
}

impl Dynamics for TwoLinkArm {
    fn dof(&self) -> usize {
        2
    }
    fn joint_names(&self) -> &[String] {
        &self.joint_names
    }
    fn mass_matrix(&mut self, q: &[f64], m: &mut DMatrix<f64>) {
        copy_into(&self.nominal(q, &[0.0, 0.0]).m, m);
    }
    fn coriolis_matrix(&mut self, q: &[f64], qd: &[f64], c: &mut DMatrix<f64>) {
        copy_into(&self.nominal(q, qd).c, c);
    }
    fn gravity(&mut self, q: &[f64], g: &mut [f64]) {
        g.copy_from_slice(&self.nominal(q, &[0.0, 0.0]).g);
    }
    fn mass_matrix_derivative(&mut self, q: &[f64], qd: &[f64], mdot: &mut DMatrix<f64>) {
        copy_into(&self.nominal(q, qd).mdot, mdot);
    }
    fn bias(&mut self, q: &[f64], qd: &[f64], out: &mut [f64]) {
        let t = self.nominal(q, qd);
        let cqd = mat_vec(&t.c, qd);
        out[0] = cqd[0] + t.g[0];
        out[1] = cqd[1] + t.g[1];
    }
    fn inverse_dynamics(&mut self, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]) {
        let t = self.nominal(q, qd);
        let mqdd = mat_vec(&t.m, qdd);
        let cqd = mat_vec(&t.c, qd);
        for i in 0..2 {
            tau[i] = mqdd[i] + cqd[i] + t.g[i];
        }
    }
    fn forward_dynamics(
        &mut self,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        qdd: &mut [f64],
    ) -> Result<(), DynError> {
        let t = self.nominal(q, qd);
        let cqd = mat_vec(&t.c, qd);
        let rhs = [tau[0] - cqd[0] - t.g[0], tau[1] - cqd[1] - t.g[1]];
        let m = &t.m;
        let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        if !(m[0][0] > 0.0 && det > f64::EPSILON * m[0][0] * m[1][1].abs()) {
            let (joint, pivot) = if m[0][0] > 0.0 {
                (1, det / m[0][0])
            } else {
                (0, m[0][0])
            };
            return Err(NotPositiveDefinite { joint, pivot }.into());
        }
        qdd[0] = (m[1][1] * rhs[0] - m[0][1] * rhs[1]) / det;
        qdd[1] = (m[0][0] * rhs[1] - m[1][0] * rhs[0]) / det;
        Ok(())
    }
    /// From the matrices: `M a + C qd + G - 1/2 Mdot z`.
    fn inverse_dynamics_mdot(&mut self, x: &RneaMdotInput<'_>, tau: &mut [f64]) {
        let t = self.nominal(x.q, x.qd);
        tau.copy_from_slice(&mdot_operator(&t, x.qd, x.a, x.z));
    }
}

/// `M a + C qd + G - 1/2 Mdot z` from the terms.
fn mdot_operator(t: &Terms, qd: &[f64], a: &[f64], z: &[f64]) -> [f64; 2] {
    let (ma, mdz, cq) = (mat_vec(&t.m, a), mat_vec(&t.mdot, z), mat_vec(&t.c, qd));
    [
        ma[0] + cq[0] + t.g[0] - 0.5 * mdz[0],
        ma[1] + cq[1] + t.g[1] - 0.5 * mdz[1],
    ]
}

impl LinearInParameters for TwoLinkArm {
    fn num_params(&self) -> usize {
        2
    }
    fn param_names(&self) -> &[String] {
        &self.param_names
    }
    fn body_names(&self) -> &[String] {
        &self.body_names
    }
    fn params(&self) -> &[f64] {
        &self.theta
    }
    fn regressor_standard(&mut self, q: &[f64], qd: &[f64], qdd: &[f64], y: &mut DMatrix<f64>) {
        self.fill_columns(q, qd, y, |t| {
            let (mq, cq) = (mat_vec(&t.m, qdd), mat_vec(&t.c, qd));
            [mq[0] + cq[0] + t.g[0], mq[1] + cq[1] + t.g[1]]
        });
    }
    fn regressor_slotine_li(
        &mut self,
        q: &[f64],
        qd: &[f64],
        v: &[f64],
        a: &[f64],
        y: &mut DMatrix<f64>,
    ) {
        self.fill_columns(q, qd, y, |t| {
            let (ma, cv) = (mat_vec(&t.m, a), mat_vec(&t.c, v));
            [ma[0] + cv[0] + t.g[0], ma[1] + cv[1] + t.g[1]]
        });
    }
    fn regressor_paper(&mut self, x: &RneaMdotInput<'_>, t11: f64, y: &mut DMatrix<f64>) {
        let (qd, a, z) = (x.qd, x.a, x.z);
        self.fill_columns(x.q, qd, y, |t| {
            let (ma, mdz, cq) = (mat_vec(&t.m, a), mat_vec(&t.mdot, z), mat_vec(&t.c, qd));
            [
                ma[0] - 0.5 * mdz[0] + t11 * (cq[0] + t.g[0]),
                ma[1] - 0.5 * mdz[1] + t11 * (cq[1] + t.g[1]),
            ]
        });
    }
    fn set_param_values(&mut self, indices: &[usize], values: &[f64]) -> Result<(), DynError> {
        if indices.len() != values.len() {
            return Err(ModelError::OverrideLength {
                indices: indices.len(),
                values: values.len(),
            }
            .into());
        }
        if let Some(&index) = indices.iter().find(|&&c| c >= 2) {
            return Err(ModelError::ParamIndex { index, count: 2 }.into());
        }
        for (&c, &v) in indices.iter().zip(values) {
            self.theta[c] = v;
        }
        self.p.m1 = self.theta[0];
        self.p.m2 = self.theta[1];
        Ok(())
    }
    /// Column `j` of `Y` is the operator with a unit mass on link `j` (the terms are
    /// linear and homogeneous in the masses); `tau` uses the model's masses.
    fn inverse_dynamics_mdot_adjoint(
        &mut self,
        x: &RneaMdotInput<'_>,
        cols: &[usize],
        tau: &mut [f64],
        grad: &mut [f64],
    ) -> Result<(), DynError> {
        crate::error::check_length("grad", grad, cols.len())?;
        if let Some(&index) = cols.iter().find(|&&c| c >= 2) {
            return Err(ModelError::ParamIndex { index, count: 2 }.into());
        }
        self.inverse_dynamics_mdot(x, tau);
        let z = x.z;
        for (g, &c) in grad.iter_mut().zip(cols) {
            let (m1, m2) = if c == 0 { (1.0, 0.0) } else { (0.0, 1.0) };
            let col = mdot_operator(&self.terms(m1, m2, x.q, x.qd), x.qd, x.a, z);
            *g = col[0] * z[0] + col[1] * z[1];
        }
        Ok(())
    }
}
