//! `Model::from_urdf_str` on arbitrary text: it returns a model or an error, never panics
//! or hangs; a model it returns has finite rigid-body terms and regressors at a fixed
//! moderate state, and forward dynamics either succeeds with finite accelerations or
//! reports M(q) not positive definite.

#![no_main]

use libfuzzer_sys::fuzz_target;
use nalgebra::DMatrix;
use optctl_dyn::{Dynamics, LinearInParameters, Model, UrdfDynamics};

fn finite(name: &str, xs: &[f64], xml: &str) {
    if let Some(i) = xs.iter().position(|x| !x.is_finite()) {
        panic!("{name}[{i}] = {} is not finite for\n{xml}", xs[i]);
    }
}

fuzz_target!(|data: &[u8]| {
    let Ok(xml) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(model) = Model::from_urdf_str(xml) else {
        return;
    };
    let n = model.dof();
    assert!(n > 0, "a model without joints loaded");
    let mut dynamics = UrdfDynamics::new(model);
    let q: Vec<f64> = (0..n).map(|i| 0.3 - 0.05 * i as f64).collect();
    let qd: Vec<f64> = (0..n).map(|i| 0.5 * (i as f64).cos()).collect();
    let qdd: Vec<f64> = (0..n).map(|i| -0.2 + 0.1 * i as f64).collect();
    let mut m = DMatrix::zeros(n, n);
    dynamics.mass_matrix(&q, &mut m);
    finite("M", m.as_slice(), xml);
    dynamics.coriolis_matrix(&q, &qd, &mut m);
    finite("C", m.as_slice(), xml);
    dynamics.mass_matrix_derivative(&q, &qd, &mut m);
    finite("Mdot", m.as_slice(), xml);
    let mut tau = vec![0.0; n];
    dynamics.inverse_dynamics(&q, &qd, &qdd, &mut tau);
    finite("tau", &tau, xml);
    dynamics.gravity(&q, &mut tau);
    finite("G", &tau, xml);
    let mut acc = vec![0.0; n];
    if dynamics.forward_dynamics(&q, &qd, &tau, &mut acc).is_ok() {
        finite("qdd", &acc, xml);
    }
    let p = dynamics.num_params();
    let mut y = DMatrix::zeros(n, p);
    dynamics.regressor_standard(&q, &qd, &qdd, &mut y);
    finite("Y", y.as_slice(), xml);
});
