//! The spatial algebra of `optctl_dyn::spatial`: duality, inertia transforms, rotations,
//! parameter round trips and the inertia rate with its Coriolis factor.

use nalgebra::{Matrix3, Vector3};
use optctl_dyn::spatial::*;

fn tf() -> Transform<f64> {
    Transform::new(
        rpy_to_matrix([0.3, -0.7, 1.1]),
        Vector3::new(0.2, -0.5, 0.9),
    )
}

/// 2.5 kg with the centre of mass at (0.1, -0.2, 0.3) and, about it, the inertia
/// [[0.3, 0.01, -0.02], [0.01, 0.25, 0.03], [-0.02, 0.03, 0.2]]: by parallel axes about the
/// origin [[0.625, 0.06, -0.095], [0.06, 0.5, 0.18], [-0.095, 0.18, 0.325]], given by its
/// parameters [m, m c, Ixx, Ixy, Iyy, Ixz, Iyz, Izz].
fn inertia() -> Inertia<f64> {
    Inertia::from_params(&[2.5, 0.25, -0.5, 0.75, 0.625, 0.06, 0.5, -0.095, 0.18, 0.325])
}

#[test]
fn motion_force_duality_is_preserved() {
    let x = tf();
    let m = Motion::new(Vector3::new(0.3, 0.1, -0.4), Vector3::new(1.0, 2.0, -0.5));
    let f = Force::new(Vector3::new(-0.2, 0.7, 0.1), Vector3::new(0.5, -1.0, 2.0));
    let p1 = x.act_motion(&m).dot(&x.act_force(&f));
    assert!((p1 - m.dot(&f)).abs() < 1e-14);
    let back = x.inv_act_motion(&x.act_motion(&m));
    assert!((back.ang - m.ang).norm() + (back.lin - m.lin).norm() < 1e-14);
    let fb = x.inv_act_force(&x.act_force(&f));
    assert!((fb.ang - f.ang).norm() + (fb.lin - f.lin).norm() < 1e-14);
}

#[test]
fn inertia_transform_matches_momentum_transform() {
    // (X I X^-1) v = X (I (X^-1 v))
    let x = tf();
    let i = inertia();
    let v = Motion::new(Vector3::new(0.3, 0.1, -0.4), Vector3::new(1.0, 2.0, -0.5));
    let lhs = x.act_inertia(&i).mul_motion(&v);
    let rhs = x.act_force(&i.mul_motion(&x.inv_act_motion(&v)));
    assert!((lhs.ang - rhs.ang).norm() + (lhs.lin - rhs.lin).norm() < 1e-13);
}

#[test]
fn rpy_is_extrinsic_xyz() {
    let r = rpy_to_matrix([0.4, 0.0, 0.0]);
    assert!(
        (r * Vector3::new(0.0, 1.0, 0.0) - Vector3::new(0.0, 0.4f64.cos(), 0.4f64.sin())).norm()
            < 1e-15
    );
    let r = rpy_to_matrix([0.1, 0.2, 0.3]);
    let rx = rpy_to_matrix([0.1, 0.0, 0.0]);
    let ry = rpy_to_matrix([0.0, 0.2, 0.0]);
    let rz = rpy_to_matrix([0.0, 0.0, 0.3]);
    assert!((r - rz * ry * rx).norm() < 1e-15);
}

#[test]
fn symmetric_rotation_matches_the_product() {
    let r = rpy_to_matrix([0.3, -0.7, 1.1]);
    let s = Matrix3::new(0.3, 0.01, -0.02, 0.01, 0.25, 0.03, -0.02, 0.03, 0.2);
    let direct = r * s * r.transpose();
    assert!((rotate_symmetric(&r, &s) - direct).norm() < 1e-15);
}

#[test]
fn params_round_trip() {
    let i = inertia();
    let j = Inertia::from_params(&i.to_params());
    assert_eq!(i, j);
}

/// `Ydot x = v x* (Y x) - Y (v x x)` and `B x = 1/2 [v x* (Y x) - Y (v x x) + x x* (Y v)]`
/// against their defining products.
#[test]
fn inertia_variation_and_coriolis_factor_match_their_definitions() {
    let y = tf().act_inertia(&inertia());
    let v = Motion::new(Vector3::new(0.3, 0.1, -0.4), Vector3::new(1.0, 2.0, -0.5));
    let rate = y.variation(&v);
    let b = CoriolisFactor::new(&y, &v);
    for x in [
        Motion::new(Vector3::new(-0.7, 0.2, 0.9), Vector3::new(0.4, -1.5, 0.8)),
        Motion::new(Vector3::new(0.0, 0.0, 0.0), Vector3::new(1.0, 0.0, 0.0)),
        Motion::new(Vector3::new(0.0, 1.0, 0.0), Vector3::new(0.0, 0.0, 0.0)),
    ] {
        let want = v.cross_force(&y.mul_motion(&x)) - y.mul_motion(&v.cross_motion(&x));
        let got = rate.apply(&x);
        assert!((got.ang - want.ang).norm() + (got.lin - want.lin).norm() < 1e-13);
        let want_b = (want + x.cross_force(&y.mul_motion(&v))).scale(0.5);
        let got_b = b.apply(&x);
        assert!((got_b.ang - want_b.ang).norm() + (got_b.lin - want_b.lin).norm() < 1e-13);
        let r = b.apply_transposed(&x);
        let e = Motion::new(Vector3::new(0.2, -0.3, 0.5), Vector3::new(0.1, 0.7, -0.2));
        assert!((e.dot(&r) - x.dot(&b.apply(&e))).abs() < 1e-13);
    }
}
