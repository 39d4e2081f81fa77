//! The laws (37) and (48)-(49) through the direct O(n) torque algorithm of URDF models
//! (`Dynamics::inverse_dynamics_mdot`, `LinearInParameters::inverse_dynamics_mdot_adjoint`)
//! give what the matrix path (M, Mdot, bias, full paper regressor) gives: the same URDF
//! model behind a wrapper that evaluates the operator from its matrices is the reference.

use nalgebra::{DMatrix, DVector};
use optctl_core::rng::{Lcg64, Rng64};
use optctl_core::{Design, synthesize};
use optctl_ctrl::{AdaptiveLaw, ControlInput, ControlOutput, Controller, OptimalLaw, RefSample};
use optctl_dyn::{
    DynError, Dynamics, LinearInParameters, RneaMdotInput, RneaMdotPass, UrdfDynamics,
};

/// A model whose operator and adjoint come from the matrices `M`, `Mdot`, the bias and the
/// full paper regressor (the reference formulas).
#[derive(Clone)]
struct MatrixPath(UrdfDynamics);

impl Dynamics for MatrixPath {
    fn dof(&self) -> usize {
        self.0.dof()
    }
    fn joint_names(&self) -> &[String] {
        self.0.joint_names()
    }
    fn mass_matrix(&mut self, q: &[f64], m: &mut DMatrix<f64>) {
        self.0.mass_matrix(q, m)
    }
    fn coriolis_matrix(&mut self, q: &[f64], qd: &[f64], c: &mut DMatrix<f64>) {
        self.0.coriolis_matrix(q, qd, c)
    }
    fn gravity(&mut self, q: &[f64], g: &mut [f64]) {
        self.0.gravity(q, g)
    }
    fn mass_matrix_derivative(&mut self, q: &[f64], qd: &[f64], mdot: &mut DMatrix<f64>) {
        self.0.mass_matrix_derivative(q, qd, mdot)
    }
    fn bias(&mut self, q: &[f64], qd: &[f64], out: &mut [f64]) {
        self.0.bias(q, qd, out)
    }
    fn inverse_dynamics(&mut self, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]) {
        self.0.inverse_dynamics(q, qd, qdd, tau)
    }
    fn forward_dynamics(
        &mut self,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        qdd: &mut [f64],
    ) -> Result<(), DynError> {
        self.0.forward_dynamics(q, qd, tau, qdd)
    }
    /// `M a + (C qd + G) - 1/2 Mdot z` from the matrices.
    fn inverse_dynamics_mdot(&mut self, x: &RneaMdotInput<'_>, tau: &mut [f64]) {
        let n = self.dof();
        let (mut m, mut mdot, mut b) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n), vec![0.0; n]);
        self.0.mass_matrix(x.q, &mut m);
        self.0.mass_matrix_derivative(x.q, x.qd, &mut mdot);
        self.0.bias(x.q, x.qd, &mut b);
        let (a, z) = (
            DVector::from_column_slice(x.a),
            DVector::from_column_slice(x.z),
        );
        let t = m * a - mdot * z * 0.5 + DVector::from_column_slice(&b);
        tau.copy_from_slice(t.as_slice());
    }
}

impl LinearInParameters for MatrixPath {
    fn num_params(&self) -> usize {
        self.0.num_params()
    }
    fn param_names(&self) -> &[String] {
        self.0.param_names()
    }
    fn body_names(&self) -> &[String] {
        self.0.body_names()
    }
    fn params(&self) -> &[f64] {
        self.0.params()
    }
    fn regressor_standard(&mut self, q: &[f64], qd: &[f64], qdd: &[f64], y: &mut DMatrix<f64>) {
        self.0.regressor_standard(q, qd, qdd, y)
    }
    fn regressor_slotine_li(
        &mut self,
        q: &[f64],
        qd: &[f64],
        v: &[f64],
        a: &[f64],
        y: &mut DMatrix<f64>,
    ) {
        self.0.regressor_slotine_li(q, qd, v, a, y)
    }
    fn regressor_paper(&mut self, x: &RneaMdotInput<'_>, t11: f64, y: &mut DMatrix<f64>) {
        self.0.regressor_paper(x, t11, y)
    }
    fn set_param_values(&mut self, indices: &[usize], values: &[f64]) -> Result<(), DynError> {
        self.0.set_param_values(indices, values)
    }
    /// The torque from the matrices, `Y' z` from the full paper regressor with `t11 = 1`.
    fn inverse_dynamics_mdot_adjoint(
        &mut self,
        x: &RneaMdotInput<'_>,
        cols: &[usize],
        tau: &mut [f64],
        grad: &mut [f64],
    ) -> Result<(), DynError> {
        self.inverse_dynamics_mdot(x, tau);
        let mut y = DMatrix::zeros(self.dof(), self.num_params());
        self.0.regressor_paper(x, 1.0, &mut y);
        let g = y.transpose() * DVector::from_column_slice(x.z);
        for (out, &c) in grad.iter_mut().zip(cols) {
            *out = g[c];
        }
        Ok(())
    }
}

fn fixture(name: &str) -> UrdfDynamics {
    let path = format!("{}/../../fixtures/{name}", env!("CARGO_MANIFEST_DIR"));
    UrdfDynamics::from_urdf_file(path).expect("fixture loads")
}

/// `Q = diag(q11 I, q22 I)`, `R = r I`: scalar `T11 = sqrt(r q11) I`.
fn design(n: usize, q11: f64, q22: f64, r: f64) -> Design {
    let q = DMatrix::from_fn(2 * n, 2 * n, |i, j| match (i == j, i < n) {
        (true, true) => q11,
        (true, false) => q22,
        _ => 0.0,
    });
    synthesize(&q, &(DMatrix::identity(n, n) * r), None).expect("design")
}

/// The same with the cross weight `S = [s1 I, s2 I]` of eq (29) (T11 stays scalar).
fn design_with_s(n: usize, s1: f64, s2: f64) -> Design {
    let q = DMatrix::from_fn(2 * n, 2 * n, |i, j| match (i == j, i < n) {
        (true, true) => 10.0,
        (true, false) => 1000.0,
        _ => 0.0,
    });
    let s = DMatrix::from_fn(n, 2 * n, |i, j| {
        if j == i {
            s1
        } else if j == n + i {
            s2
        } else {
            0.0
        }
    });
    synthesize(&q, &(DMatrix::identity(n, n) * 0.1), Some(&s)).expect("design with S")
}

fn close(a: &[f64], b: &[f64], what: &str) {
    let scale = b.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!(
            (x - y).abs() <= 1e-10 * scale,
            "{what}[{i}]: direct {x} vs matrix path {y}"
        );
    }
}

const ROBOTS: [&str; 3] = [
    "panda_arm.urdf",
    "ur5_robot.urdf",
    "urdf-extra/branched_mixed.urdf",
];

#[test]
fn optimal_law_37_direct_equals_matrix_path() {
    let mut rng = Lcg64::new(7);
    for robot in ROBOTS {
        let model = fixture(robot);
        let n = model.dof();
        // t11 = 1, t11 = 2, and a cross weight S.
        let designs = [
            design(n, 10.0, 1000.0, 0.1),
            design(n, 10.0, 300.0, 0.4),
            design_with_s(n, 0.5, 0.3),
        ];
        for d in &designs {
            let d = d.clone();
            assert!(d.scalar_t11.is_some());
            let mut direct = OptimalLaw::new(&d, model.clone()).unwrap();
            let mut matrix = OptimalLaw::new(&d, MatrixPath(model.clone())).unwrap();
            for _ in 0..10 {
                let (q, qd) = (rng.vector(n, -2.0, 2.0), rng.vector(n, -2.0, 2.0));
                let r = RefSample {
                    q: rng.vector(n, -2.0, 2.0),
                    qd: rng.vector(n, -2.0, 2.0),
                    qdd: rng.vector(n, -2.0, 2.0),
                };
                let (mut t1, mut t2) = (vec![0.0; n], vec![0.0; n]);
                assert!(
                    direct
                        .torque(&ControlInput::new(&q, &qd, &r), &mut t1)
                        .is_ok()
                );
                assert!(
                    matrix
                        .torque(&ControlInput::new(&q, &qd, &r), &mut t2)
                        .is_ok()
                );
                close(&t1, &t2, &format!("{robot} tau"));
            }
        }
    }
}

#[test]
fn adaptive_law_direct_equals_matrix_path() {
    let mut rng = Lcg64::new(11);
    for robot in ROBOTS {
        let model = fixture(robot);
        let n = model.dof();
        let bodies = model.body_names().to_vec();
        let params = model.param_names().to_vec();
        // All of the last body; a scattered subset over several bodies, out of order.
        let subsets = [
            vec![bodies[n - 1].clone()],
            vec![
                params[10 * (n - 1) + 4].clone(),
                bodies[n / 2].clone(),
                params[3].clone(),
                params[0].clone(),
            ],
        ];
        for unknown in &subsets {
            for (q11, q22, r) in [(10.0, 1000.0, 0.1), (10.0, 300.0, 0.4)] {
                let d = design(n, q11, q22, r);
                let idx = optctl_ctrl::select_parameters(
                    unknown,
                    model.param_names(),
                    model.body_names(),
                )
                .unwrap();
                let k = idx.len();
                let kt = DMatrix::from_fn(k, k, |i, j| if i == j { 2.0 + i as f64 } else { 0.1 });
                let mut direct = AdaptiveLaw::new(&d, model.clone(), unknown, kt.clone()).unwrap();
                let mut matrix =
                    AdaptiveLaw::new(&d, MatrixPath(model.clone()), unknown, kt.clone()).unwrap();
                for _ in 0..8 {
                    let (q, qd) = (rng.vector(n, -2.0, 2.0), rng.vector(n, -2.0, 2.0));
                    let r = RefSample {
                        q: rng.vector(n, -2.0, 2.0),
                        qd: rng.vector(n, -2.0, 2.0),
                        qdd: rng.vector(n, -2.0, 2.0),
                    };
                    let th = rng.vector(k, -2.0, 2.0);
                    let (mut t1, mut t2) = (vec![0.0; n], vec![0.0; n]);
                    let (mut d1, mut d2) = (vec![0.0; k], vec![0.0; k]);
                    assert!(
                        direct
                            .control(
                                &ControlInput::new(&q, &qd, &r).with_thetahat(&th),
                                ControlOutput::new(&mut t1, &mut d1)
                            )
                            .is_ok()
                    );
                    assert!(
                        matrix
                            .control(
                                &ControlInput::new(&q, &qd, &r).with_thetahat(&th),
                                ControlOutput::new(&mut t2, &mut d2)
                            )
                            .is_ok()
                    );
                    close(&t1, &t2, &format!("{robot} {unknown:?} tau"));
                    close(&d1, &d2, &format!("{robot} {unknown:?} dthetahat"));
                }
            }
        }
    }
}

/// The body regressors `Yd` of the direct pass (`RneaMdotPass::body_regressor`) and its
/// adjoint product `Yd' z` (`LinearInParameters::inverse_dynamics_mdot_adjoint`) match the
/// paper regressor (47): `t11 Yd(q, qd, a / t11, z / t11) = Y(q, qd, a, z; t11)`, and
/// `Yd theta` is its torque.
#[test]
fn direct_regressor_and_adjoint_are_the_paper_regressor() {
    let mut rng = Lcg64::new(23);
    for robot in ROBOTS {
        let mut model = fixture(robot);
        let n = model.dof();
        let np = model.num_params();
        let theta = model.params().to_vec();
        let last: Vec<usize> = (np - 10..np).collect();
        let scattered = vec![np - 6, 2, 10 * (n / 2) + 9, 10 * (n / 2), 0];
        for cols in [last, scattered] {
            for t11 in [1.0, 2.5] {
                let (q, qd, a, z) = (
                    rng.vector(n, -2.0, 2.0),
                    rng.vector(n, -2.0, 2.0),
                    rng.vector(n, -2.0, 2.0),
                    rng.vector(n, -2.0, 2.0),
                );
                let mut y = DMatrix::zeros(n, np);
                model.regressor_paper(
                    &RneaMdotInput {
                        q: &q,
                        qd: &qd,
                        a: &a,
                        z: &z,
                    },
                    t11,
                    &mut y,
                );
                let (a1, z1): (Vec<f64>, Vec<f64>) =
                    a.iter().zip(&z).map(|(a, z)| (a / t11, z / t11)).unzip();
                let mut yd = DMatrix::zeros(n, np);
                let op = RneaMdotInput {
                    q: &q,
                    qd: &qd,
                    a: &a1,
                    z: &z1,
                };
                let tau = {
                    let (m, data) = model.parts_mut();
                    let pass = RneaMdotPass::new(m, data, &op);
                    for k in 0..n {
                        pass.body_regressor(k, |i, row| {
                            for (c, v) in row.iter().enumerate() {
                                yd[(i, 10 * k + c)] = *v;
                            }
                        });
                    }
                    pass.torque().to_vec()
                };
                let scale = y.amax().max(1.0);
                for c in 0..np {
                    for i in 0..n {
                        let (got, want) = (t11 * yd[(i, c)], y[(i, c)]);
                        assert!(
                            (got - want).abs() <= 1e-10 * scale,
                            "{robot} column {c} row {i}: {got} vs {want}"
                        );
                    }
                }
                let yt = &y * DVector::from_column_slice(&theta);
                let t: Vec<f64> = tau.iter().map(|x| t11 * x).collect();
                close(&t, yt.as_slice(), &format!("{robot} Y theta"));
                // Adjoint: Yd[:, cols]' z1, and the same torque.
                let (mut tau2, mut grad) = (vec![0.0; n], vec![0.0; cols.len()]);
                model
                    .inverse_dynamics_mdot_adjoint(&op, &cols, &mut tau2, &mut grad)
                    .unwrap();
                close(&tau2, &tau, &format!("{robot} adjoint torque"));
                let want: Vec<f64> = cols
                    .iter()
                    .map(|&c| (0..n).map(|i| yd[(i, c)] * z1[i]).sum())
                    .collect();
                close(&grad, &want, &format!("{robot} Y' z"));
                // Bad column sets are errors, not panics (indices np.. name the armature).
                let beyond = np + model.armature_param_names().len();
                assert!(
                    model
                        .inverse_dynamics_mdot_adjoint(&op, &[beyond], &mut tau2, &mut grad[..1])
                        .is_err()
                );
                assert!(
                    model
                        .inverse_dynamics_mdot_adjoint(&op, &cols, &mut tau2, &mut [])
                        .is_err()
                );
            }
        }
    }
}
