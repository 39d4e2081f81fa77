//! `UrdfDynamics::with_coriolis(PaperHalfMdot)`: every term of eq (1) with `C = 1/2 Mdot`,
//! consistent with its regressors, and the default unchanged.

use optctl_dyn::nalgebra::{DMatrix, DVector};
use optctl_dyn::{CoriolisVariant, Dynamics, LinearInParameters, RneaMdotInput, UrdfDynamics};

fn load(urdf: &str) -> UrdfDynamics {
    let path = format!("{}/../../fixtures/{urdf}", env!("CARGO_MANIFEST_DIR"));
    UrdfDynamics::from_urdf_file(path).expect("fixture loads")
}

fn close(a: &[f64], b: &[f64], what: &str) {
    let scale = b.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!((x - y).abs() <= 1e-10 * scale, "{what}[{i}]: {x} vs {y}");
    }
}

#[test]
fn half_mdot_variant_is_consistent() {
    for urdf in [
        "paper_two_link.urdf",
        "panda_arm.urdf",
        "urdf-extra/branched_mixed.urdf",
    ] {
        let exact = load(urdf);
        assert_eq!(exact.coriolis(), CoriolisVariant::Exact);
        let mut half = exact.clone().with_coriolis(CoriolisVariant::PaperHalfMdot);
        let n = half.dof();
        let v =
            |k: usize| -> Vec<f64> { (0..n).map(|i| ((3 * i + k) as f64 * 0.7).sin()).collect() };
        let (q, qd, qdd, z) = (v(1), v(2), v(3), v(4));
        let (mut m, mut c, mut mdot) = (
            DMatrix::zeros(n, n),
            DMatrix::zeros(n, n),
            DMatrix::zeros(n, n),
        );
        let mut g = vec![0.0; n];
        half.mass_matrix(&q, &mut m);
        half.coriolis_matrix(&q, &qd, &mut c);
        half.mass_matrix_derivative(&q, &qd, &mut mdot);
        half.gravity(&q, &mut g);
        assert!(
            (&c - &mdot * 0.5).amax() <= 1e-14 * mdot.amax().max(1.0),
            "{urdf} C"
        );
        let (dq, dqd, dqdd, dz) = (
            DVector::from_column_slice(&qd),
            DVector::from_column_slice(&qd),
            DVector::from_column_slice(&qdd),
            DVector::from_column_slice(&z),
        );
        let gv = DVector::from_column_slice(&g);
        let want_bias = &c * &dq + &gv;
        let mut b = vec![0.0; n];
        half.bias(&q, &qd, &mut b);
        close(&b, want_bias.as_slice(), &format!("{urdf} bias"));
        let want_tau = &m * &dqdd + &c * &dqd + &gv;
        let mut tau = vec![0.0; n];
        half.inverse_dynamics(&q, &qd, &qdd, &mut tau);
        close(
            &tau,
            want_tau.as_slice(),
            &format!("{urdf} inverse dynamics"),
        );
        let mut back = vec![0.0; n];
        half.forward_dynamics(&q, &qd, &tau, &mut back)
            .expect("M > 0");
        close(&back, &qdd, &format!("{urdf} forward dynamics"));
        let want_op = &m * &dqdd + &c * &dqd + &gv - &mdot * &dz * 0.5;
        let mut op = vec![0.0; n];
        let x = RneaMdotInput {
            q: &q,
            qd: &qd,
            a: &qdd,
            z: &z,
        };
        half.inverse_dynamics_mdot(&x, &mut op);
        close(&op, want_op.as_slice(), &format!("{urdf} operator"));
        // The regressors of the variant: Y theta is the torque, the adjoint is Y' z.
        let np = half.num_params();
        let theta = DVector::from_column_slice(half.params());
        let mut y = DMatrix::zeros(n, np);
        half.regressor_standard(&q, &qd, &qdd, &mut y);
        close(
            (&y * &theta).as_slice(),
            want_tau.as_slice(),
            &format!("{urdf} Y theta"),
        );
        half.regressor_paper(
            &RneaMdotInput {
                q: &q,
                qd: &qd,
                a: &qdd,
                z: &z,
            },
            1.0,
            &mut y,
        );
        let cols: Vec<usize> = (0..np).step_by(3).collect();
        let mut grad = vec![0.0; cols.len()];
        half.inverse_dynamics_mdot_adjoint(&x, &cols, &mut op, &mut grad)
            .expect("valid columns");
        close(&op, want_op.as_slice(), &format!("{urdf} adjoint torque"));
        let yz = y.transpose() * &dz;
        let want_grad: Vec<f64> = cols.iter().map(|&c| yz[c]).collect();
        close(&grad, &want_grad, &format!("{urdf} Y' z"));
        // The exact model's C differs (unless qd = 0).
        let mut ce = DMatrix::zeros(n, n);
        let mut exact = exact;
        exact.coriolis_matrix(&q, &qd, &mut ce);
        assert!((&ce - &c).amax() > 1e-6, "{urdf}: variants should differ");
    }
}
