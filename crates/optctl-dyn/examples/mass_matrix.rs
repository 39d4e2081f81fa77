//! Load a URDF and evaluate the rigid-body terms of eq (1) of Johansson (1990),
//! `M(q) qdd + C(q, qd) qd + G(q) = tau`, at one state.
//!
//!     cargo run -p optctl-dyn --example mass_matrix [-- path/to/robot.urdf]
//!
//! Without an argument it loads `examples/three_link.urdf` (embedded in the example).

use nalgebra::DMatrix;
use optctl_dyn::{Dynamics, UrdfDynamics};

const THREE_LINK: &str = include_str!("three_link.urdf");

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut robot = match std::env::args().nth(1) {
        Some(path) => UrdfDynamics::from_urdf_file(path)?,
        None => UrdfDynamics::from_urdf_str(THREE_LINK)?,
    };
    let n = robot.dof();
    println!("joints: {:?}", robot.joint_names());
    let q: Vec<f64> = (0..n).map(|i| 0.3 + 0.1 * i as f64).collect();
    let qd: Vec<f64> = (0..n).map(|i| 0.5 - 0.2 * i as f64).collect();
    let mut m = DMatrix::zeros(n, n);
    let mut c = DMatrix::zeros(n, n);
    let mut g = vec![0.0; n];
    robot.mass_matrix(&q, &mut m);
    robot.coriolis_matrix(&q, &qd, &mut c);
    robot.gravity(&q, &mut g);
    println!("M(q) = {m}");
    println!("C(q, qd) = {c}");
    println!("G(q) = {g:?}");
    // Inverse dynamics agrees with the matrices: tau = M qdd + C qd + G.
    let qdd = vec![1.0; n];
    let mut tau = vec![0.0; n];
    robot.inverse_dynamics(&q, &qd, &qdd, &mut tau);
    let qdd_v = nalgebra::DVector::from_column_slice(&qdd);
    let qd_v = nalgebra::DVector::from_column_slice(&qd);
    let from_matrices = &m * qdd_v + &c * qd_v + nalgebra::DVector::from_column_slice(&g);
    let err = (nalgebra::DVector::from_column_slice(&tau) - from_matrices)
        .abs()
        .max();
    println!("tau = {tau:?}  (|RNEA - matrices|_max = {err:.2e})");
    Ok(())
}
