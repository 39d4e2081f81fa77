//! The laws (37) and (48)-(49) through the direct O(n) torque algorithm of URDF models
//! (`Dynamics::inverse_dynamics_mdot`, `inverse_dynamics_mdot_columns`) give what the
//! matrix path (M, Mdot, bias, full paper regressor) gives: the same URDF model behind a
//! wrapper that does not provide the direct algorithm is the reference.

use nalgebra::DMatrix;
use optctl_core::{Design, synthesize};
use optctl_ctrl::{AdaptiveLaw, Controller, OptimalLaw, RefSample};
use optctl_dyn::{Dynamics, LinearInParameters, UrdfDynamics};

/// A model with only the required methods: the laws take their matrix path on it.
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
    fn forward_dynamics(&mut self, q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64]) -> bool {
        self.0.forward_dynamics(q, qd, tau, qdd)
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
    fn regressor_paper(
        &mut self,
        q: &[f64],
        qd: &[f64],
        a: &[f64],
        z: &[f64],
        t11: f64,
        y: &mut DMatrix<f64>,
    ) {
        self.0.regressor_paper(q, qd, a, z, t11, y)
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

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 4.0 - 2.0
    }
    fn vec(&mut self, n: usize) -> Vec<f64> {
        (0..n).map(|_| self.next()).collect()
    }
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
    let mut rng = Rng(7);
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
                let (q, qd) = (rng.vec(n), rng.vec(n));
                let r = RefSample {
                    q: rng.vec(n),
                    qd: rng.vec(n),
                    qdd: rng.vec(n),
                };
                let (mut t1, mut t2) = (vec![0.0; n], vec![0.0; n]);
                assert!(direct.torque(&q, &qd, &r, &mut t1));
                assert!(matrix.torque(&q, &qd, &r, &mut t2));
                close(&t1, &t2, &format!("{robot} tau"));
            }
        }
    }
}

#[test]
fn adaptive_law_direct_equals_matrix_path() {
    let mut rng = Rng(11);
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
                    let (q, qd) = (rng.vec(n), rng.vec(n));
                    let r = RefSample {
                        q: rng.vec(n),
                        qd: rng.vec(n),
                        qdd: rng.vec(n),
                    };
                    let th = rng.vec(k);
                    let (mut t1, mut t2) = (vec![0.0; n], vec![0.0; n]);
                    let (mut d1, mut d2) = (vec![0.0; k], vec![0.0; k]);
                    assert!(direct.control(&q, &qd, &r, &th, &mut t1, &mut d1));
                    assert!(matrix.control(&q, &qd, &r, &th, &mut t2, &mut d2));
                    close(&t1, &t2, &format!("{robot} {unknown:?} tau"));
                    close(&d1, &d2, &format!("{robot} {unknown:?} dthetahat"));
                }
            }
        }
    }
}

/// `t11 Yd(q, qd, a / t11, z / t11)[:, cols]` of `inverse_dynamics_mdot_columns` are the
/// columns of the paper regressor (47) `Y(q, qd, a, z; t11)`, and `Yd theta` its torque.
#[test]
fn direct_columns_are_the_paper_regressor() {
    let mut rng = Rng(23);
    for robot in ROBOTS {
        let mut model = fixture(robot);
        let n = model.dof();
        let np = model.num_params();
        let theta = model.params().to_vec();
        let last: Vec<usize> = (np - 10..np).collect();
        let scattered = vec![np - 6, 2, 10 * (n / 2) + 9, 10 * (n / 2), 0];
        for cols in [last, scattered] {
            for t11 in [1.0, 2.5] {
                let (q, qd, a, z) = (rng.vec(n), rng.vec(n), rng.vec(n), rng.vec(n));
                let mut y = DMatrix::zeros(n, np);
                model.regressor_paper(&q, &qd, &a, &z, t11, &mut y);
                let (a1, z1): (Vec<f64>, Vec<f64>) =
                    a.iter().zip(&z).map(|(a, z)| (a / t11, z / t11)).unzip();
                let mut tau = vec![0.0; n];
                let mut yd = DMatrix::zeros(n, cols.len());
                assert!(
                    model
                        .inverse_dynamics_mdot_columns(&q, &qd, &a1, &z1, &cols, &mut tau, &mut yd)
                );
                let scale = y.amax().max(1.0);
                for (j, &c) in cols.iter().enumerate() {
                    for i in 0..n {
                        let (got, want) = (t11 * yd[(i, j)], y[(i, c)]);
                        assert!(
                            (got - want).abs() <= 1e-10 * scale,
                            "{robot} column {c} row {i}: {got} vs {want}"
                        );
                    }
                }
                let yt = &y * nalgebra::DVector::from_column_slice(&theta);
                let t: Vec<f64> = tau.iter().map(|x| t11 * x).collect();
                close(&t, yt.as_slice(), &format!("{robot} Y theta"));
            }
        }
    }
}
