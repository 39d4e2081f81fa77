//! A payload on a link attached by fixed joints is lumped into the moving body it hangs
//! from, at the fixed joints' composed offset: UR5's `tool0` is fixed to `wrist_3_link` by
//! `<origin rpy="-1.57079632679 0 0" xyz="0 0.0823 0"/>`, so a point mass at c in tool0's
//! frame is the same point mass at Rx(-1.57079632679) c + (0, 0.0823, 0) on wrist_3_link.

use nalgebra::DMatrix;
use optctl_dyn::payload::PayloadError;
use optctl_dyn::{Dynamics, Model, UrdfDynamics};

const UR5: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/ur5_robot.urdf");

/// M(q) and G(q) of `model`.
fn m_and_g(model: &Model, q: &[f64]) -> (DMatrix<f64>, Vec<f64>) {
    let mut d = UrdfDynamics::new(model.clone());
    let n = q.len();
    let (mut m, mut g) = (DMatrix::zeros(n, n), vec![0.0; n]);
    d.mass_matrix(q, &mut m);
    d.gravity(q, &mut g);
    (m, g)
}

#[test]
fn a_payload_on_tool0_is_the_payload_on_wrist_3_at_the_composed_offset() {
    let model = Model::from_urdf_file(UR5).unwrap();
    let (mass, c) = (1.5, [0.01, -0.02, 0.1]);
    let on_tool0 = model.with_payload("tool0", mass, c).unwrap();
    // The composed offset by hand: Rx(a) c + t.
    // The URDF's literal (rounded pi/2), not FRAC_PI_2.
    #[allow(clippy::approx_constant)]
    let a: f64 = -1.57079632679;
    let (s, co) = a.sin_cos();
    let cb = [c[0], 0.0823 + co * c[1] - s * c[2], s * c[1] + co * c[2]];
    let on_wrist = model.with_payload("wrist_3_link", mass, cb).unwrap();
    assert!(
        (on_tool0.inertia(5).mass - model.inertia(5).mass - mass).abs() < 1e-12,
        "the mass goes to wrist_3_link (body 5)"
    );
    let mut worst = 0.0f64;
    for q in [
        [0.0; 6],
        [0.3, -1.1, 0.7, -0.4, 1.2, 2.0],
        [-2.0, 0.5, -1.5, 0.9, -0.3, -1.0],
    ] {
        let ((m1, g1), (m2, g2)) = (m_and_g(&on_tool0, &q), m_and_g(&on_wrist, &q));
        let (m0, g0) = m_and_g(&model, &q);
        worst = worst.max((&m1 - &m2).amax()).max(
            g1.iter()
                .zip(&g2)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max),
        );
        // The payload matters: it changes M and G by much more than the tolerance.
        assert!(
            (&m1 - &m0).amax() > 1e-3 && (g1[1] - g0[1]).abs() > 1e-1,
            "q = {q:?}"
        );
    }
    assert!(worst < 1e-12, "M, G differ by {worst:e}");
}

#[test]
fn a_payload_on_a_link_fixed_to_the_base_or_on_no_link_is_refused_naming_it() {
    let model = Model::from_urdf_file(UR5).unwrap();
    let e = model.with_payload("base_link", 1.0, [0.0; 3]).unwrap_err();
    assert!(
        matches!(&e, PayloadError::FixedToBase { link, .. } if link == "base_link"),
        "{e}"
    );
    let e = model.with_payload("tool9", 1.0, [0.0; 3]).unwrap_err();
    let text = e.to_string();
    assert!(matches!(e, PayloadError::UnknownLink { .. }), "{text}");
    assert!(
        text.contains("'tool9'") && text.contains("tool0") && text.contains("ee_link"),
        "{text}"
    );
}
