//! The torque of the optimal law (37) without forming `M` or `Mdot`.

use super::check_len;
use super::kinematics::{joint_sin_cos, joint_transform};
use crate::data::Data;
use crate::model::Model;
use crate::scalar::Scalar;
use crate::spatial::{Force, Inertia, Motion, cross, dot};

/// `tau = M(q) a + C(q, qd) qd + G(q) - 1/2 Mdot(q, qd) z` in one forward and one backward
/// pass (O(n), no matrix): with `a = t11 qdd_r - T12 qd~` and `z = z1` scaled by `1/t11`,
/// the torque of the optimal law (37) of Johansson (1990) is this plus `u* / t11`.
///
/// Derivation (body frames, parent `p`, `S_k` the joint subspace): the RNEA gives
/// `M a + C qd + G` from `v_k = kXp v_p + S_k qd_k`, `a_k = kXp a_p + S_k a_k + v_k x S_k
/// qd_k` (`a_0 = -g`) and `f_k = I_k a_k + v_k x* I_k v_k`. Differentiating the CRBA
/// expression `(M z)_i = S_i . sum_k iXk* I_k V_k` with `V_k = kXp V_p + S_k z_k` gives
/// `(Mdot z)_i = S_i . sum_k iXk* g_k + (v_i x S_i) . sum_k iXk* I_k V_k` with
/// `g_k = v_k x* I_k V_k + I_k (dV_k - v_k x V_k)`, `dV_k = kXp dV_p + v_k x S_k z_k`.
/// With `u_k = v_k - V_k / 2` and `b_k = a_k - dV_k / 2` the two combine into
/// `u_k = kXp u_p + S_k (qd_k - z_k / 2)`, `b_k = kXp b_p + S_k a_k + v_k x S_k (qd_k -
/// z_k / 2)`, the body force `f_k = I_k (b_k - v_k x u_k) + v_k x* I_k u_k` and the
/// momentum `h_k = I_k (v_k - u_k)`, and
/// `tau_i = S_i . sum_k iXk* f_k - (v_i x S_i) . sum_k iXk* h_k`.
/// `beta_k = b_k - v_k x u_k` has the cheaper recursion `beta_k = kXp beta_p + S_k a_k +
/// (kXp u_p) x S_k qd_k` (`v_k - kXp v_p = S_k qd_k`), so `f_k = I_k beta_k + v_k x* I_k u_k`.
///
/// Result in `data.tau`; overwrites `sin`, `cos`, `li_x`, `v`, `a` (with `beta`), `j` (with
/// `u`), `f` and `df` (with the momenta `h`).
pub fn rnea_mdot<'a, T: Scalar>(
    model: &Model<T>,
    data: &'a mut Data<T>,
    q: &[T],
    qd: &[T],
    a: &[T],
    z: &[T],
) -> &'a [T] {
    rnea_mdot_impl(model, data, q, qd, a, z, &[], &[], &mut []);
    &data.tau
}

/// [`rnea_mdot`] for the model's parameters with the entries `cols` (indices into
/// [`Model::params`], ten per body) replaced by `theta`, and the gradient
/// `grad[j] = d (z' tau) / d theta[j]`, i.e. `Y[:, cols]' z` for the regressor `Y` of that
/// torque (`tau = Y theta`). This is what the adaptive law (48)-(49) needs: with
/// `a`, `z` scaled by `1/t11`, `t11 tau` is `psi thetahat + psi0` of eq (47) and
/// `t11^2 grad` is `psi' z1`, without forming `psi`.
///
/// For a body `k` whose parameters are adapted, `z' tau` depends on them through
/// `sum_i z_i (s_ik . f_k - d_ik . h_k) = V_k . f_k - dV_k . h_k` (see
/// [`rnea_mdot_body_regressor`]): `V_k = sum_i z_i s_ik = 2 (v_k - u_k)` is the twist of the
/// joint rates `z` and `dV_k = kXp dV_p + v_k x S_k z_k` its derivative, one more forward
/// recursion. Besides the fields of [`rnea_mdot`] overwrites `dj` (with `dV`).
///
/// Panics if `cols`, `theta` and `grad` differ in length or an index is out of range.
#[allow(clippy::too_many_arguments)]
pub fn rnea_mdot_adapted<'a, T: Scalar>(
    model: &Model<T>,
    data: &'a mut Data<T>,
    q: &[T],
    qd: &[T],
    a: &[T],
    z: &[T],
    cols: &[usize],
    theta: &[T],
    grad: &mut [T],
) -> &'a [T] {
    let np = 10 * model.dof();
    assert!(
        theta.len() == cols.len() && grad.len() == cols.len(),
        "{} parameter indices, {} values and {} gradient entries",
        cols.len(),
        theta.len(),
        grad.len()
    );
    assert!(
        cols.iter().all(|&c| c < np),
        "parameter index out of range (the model has {np} parameters)"
    );
    rnea_mdot_impl(model, data, q, qd, a, z, cols, theta, grad);
    &data.tau
}

#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn rnea_mdot_impl<T: Scalar>(
    model: &Model<T>,
    data: &mut Data<T>,
    q: &[T],
    qd: &[T],
    a: &[T],
    z: &[T],
    cols: &[usize],
    theta: &[T],
    grad: &mut [T],
) {
    let n = model.dof();
    check_len("qd", qd, n);
    check_len("a", a, n);
    check_len("z", z, n);
    joint_sin_cos(model, data, q);
    let adapted = !cols.is_empty();
    let half = T::from_f64(0.5);
    let a0 = Motion {
        ang: nalgebra::Vector3::zeros(),
        lin: -model.gravity,
    };
    for i in 0..n {
        let joint = &model.joints[i];
        let x = joint_transform(model, data, q, i);
        let s = qd[i] - z[i] * half;
        let vj = joint.motion(qd[i]);
        let uj = joint.motion(s);
        // beta = b - v x u by its own recursion (see the docs of `rnea_mdot`).
        let (v, u, mut b) = match model.parents[i] {
            Some(p) => {
                let v = x.inv_act_motion(&data.v[p]) + vj;
                let up = x.inv_act_motion(&data.j[p]);
                let b = x.inv_act_motion(&data.a[p]) + joint.cross_motion(&up, qd[i]);
                (v, up + uj, b)
            }
            // v = S qd is parallel to u = S s: beta = b.
            None => (vj, uj, x.inv_act_motion(&a0)),
        };
        b += joint.motion(a[i]);
        let own;
        let inertia = if adapted && cols.iter().any(|&c| c / 10 == i) {
            let mut p = model.inertias[i].to_params();
            for (&c, &th) in cols.iter().zip(theta) {
                if c / 10 == i {
                    p[c % 10] = th;
                }
            }
            own = Inertia::from_params(&p);
            &own
        } else {
            &model.inertias[i]
        };
        if adapted {
            let dv = joint.cross_motion(&v, z[i]);
            data.dj[i] = match model.parents[i] {
                Some(p) => x.inv_act_motion(&data.dj[p]) + dv,
                None => dv,
            };
        }
        let iu = inertia.mul_motion(&u);
        data.df[i] = inertia.mul_motion(&(v - u));
        data.f[i] = inertia.mul_motion(&b) + v.cross_force(&iu);
        data.li_x[i] = x;
        data.v[i] = v;
        data.j[i] = u;
        data.a[i] = b;
    }
    for i in (0..n).rev() {
        let joint = &model.joints[i];
        let f: Force<T> = data.f[i];
        let h: Force<T> = data.df[i];
        data.tau[i] = joint.project(&f) - joint.cross_motion(&data.v[i], T::one()).dot(&h);
        if let Some(p) = model.parents[i] {
            let x = &data.li_x[i];
            let fp = x.act_force(&f);
            let hp = x.act_force(&h);
            data.f[p] += fp;
            data.df[p] += hp;
        }
    }
    // Gradients, each adapted body once (at its first column).
    for j in 0..cols.len() {
        let k = cols[j] / 10;
        if cols[..j].iter().any(|&c| c / 10 == k) {
            continue;
        }
        let (v, u, beta, dv) = (data.v[k], data.j[k], data.a[k], data.dj[k]);
        let w = v - u;
        let big_v = w + w;
        let g0 = pairing(&big_v, &beta);
        let g1 = pairing(&v.cross_motion(&big_v), &u);
        let g2 = pairing(&dv, &w);
        for (jj, &c) in cols.iter().enumerate().skip(j) {
            if c / 10 == k {
                let e = c % 10;
                grad[jj] = g0[e] - g1[e] - g2[e];
            }
        }
    }
}

/// `m . (I_c x)` for the ten unit-parameter inertias `I_c` (layout of
/// [`Model::params`]): the pairing of a motion `m` with the body force `I x` as a linear
/// function of the body's parameters. With `I x = (Ibar x_ang + h x x_lin, m x_lin - h x
/// x_ang)`: mass `m_lin . x_lin`; first moments `x_lin x m_ang + m_lin x x_ang`; inertia
/// entries `m_ang . L_c(x_ang)`.
#[inline(always)]
fn pairing<T: Scalar>(m: &Motion<T>, x: &Motion<T>) -> [T; 10] {
    let (ma, ml, xa, xl) = (&m.ang, &m.lin, &x.ang, &x.lin);
    let h = cross(xl, ma) + cross(ml, xa);
    [
        dot(ml, xl),
        h.x,
        h.y,
        h.z,
        ma.x * xa.x,
        ma.x * xa.y + ma.y * xa.x,
        ma.y * xa.y,
        ma.x * xa.z + ma.z * xa.x,
        ma.y * xa.z + ma.z * xa.y,
        ma.z * xa.z,
    ]
}

/// The regressor of the torque of [`rnea_mdot`] with respect to the ten parameters of body
/// `k` (layout of [`Model::params`]): `tau = sum_k Y_k theta_k`, `Y_k` nonzero only in the
/// rows of `k` and its ancestors. Calls `row(i, &Y_k[i, ..])` for those rows `i` (`k` first,
/// then up to the root); the other rows are zero.
///
/// Reads the forward-pass results of [`rnea_mdot`] from `data`, so it must follow a call of
/// [`rnea_mdot`] on the same `model` and `data` (with no other algorithm in between).
///
/// With `beta_k` and `w = v_k - u_k` (see [`rnea_mdot`]), body `k`
/// contributes `s . f_k - d . h_k` to row `i`, where `s = kXi S_i` and `d = kXi (v_i x S_i)`;
/// by `s . (v x* f) = -(v x s) . f` that is
/// `s . I beta - (v_k x s) . I u_k - d . I w`, three pairings linear in the parameters.
pub fn rnea_mdot_body_regressor<T: Scalar>(
    model: &Model<T>,
    data: &Data<T>,
    k: usize,
    mut row: impl FnMut(usize, &[T; 10]),
) {
    let one = T::one();
    let (v, u, beta) = (data.v[k], data.j[k], data.a[k]);
    let w = v - u;
    let mut emit = |i: usize, s: &Motion<T>, d: &Motion<T>| {
        let mut r = pairing(s, &beta);
        let r1 = pairing(&v.cross_motion(s), &u);
        let r2 = pairing(d, &w);
        for c in 0..10 {
            r[c] = r[c] - r1[c] - r2[c];
        }
        row(i, &r);
    };
    let joint = &model.joints[k];
    emit(k, &joint.motion(one), &joint.cross_motion(&v, one));
    // Pose of body k in the frame of ancestor i, composed on the way to the root.
    let mut pose = data.li_x[k];
    let mut next = model.parents[k];
    while let Some(i) = next {
        let ji = &model.joints[i];
        let s = pose.inv_act_motion(&ji.motion(one));
        let d = pose.inv_act_motion(&ji.cross_motion(&data.v[i], one));
        emit(i, &s, &d);
        next = model.parents[i];
        if next.is_some() {
            pose = data.li_x[i].compose(&pose);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algorithms::{crba, mass_matrix_derivative, rnea};
    use nalgebra::DVector;

    fn check(urdf: &str) {
        let path = format!("{}/../../fixtures/{urdf}", env!("CARGO_MANIFEST_DIR"));
        let model = Model::from_urdf_file(&path).expect("fixture loads");
        let mut data = Data::new(&model);
        let n = model.dof();
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut rnd = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
        };
        for _ in 0..20 {
            let v: Vec<Vec<f64>> = (0..4).map(|_| (0..n).map(|_| rnd()).collect()).collect();
            let (q, qd, a, z) = (&v[0], &v[1], &v[2], &v[3]);
            let fused = rnea_mdot(&model, &mut data, q, qd, a, z).to_vec();
            let tau = DVector::from_column_slice(rnea(&model, &mut data, q, qd, a));
            let mdot = mass_matrix_derivative(&model, &mut data, q, qd).clone();
            let want = tau - mdot * DVector::from_column_slice(z) * 0.5;
            let scale = want.amax().max(1.0);
            for i in 0..n {
                assert!(
                    (fused[i] - want[i]).abs() <= 1e-12 * scale,
                    "{urdf} joint {i}: {} vs {}",
                    fused[i],
                    want[i]
                );
            }
            // z = 0 is the RNEA; qd = 0, gravity aside, is M a - 1/2 * 0.
            let m = crba(&model, &mut data, q).clone();
            let zero = vec![0.0; n];
            let g = rnea(&model, &mut data, q, &zero, &zero).to_vec();
            let ma = rnea_mdot(&model, &mut data, q, &zero, a, &zero).to_vec();
            let want = m * DVector::from_column_slice(a);
            for i in 0..n {
                assert!((ma[i] - g[i] - want[i]).abs() <= 1e-12 * scale);
            }
        }
    }

    /// `sum_k Y_k theta_k` is the torque, and each block is the derivative of the torque
    /// with respect to that body's parameters (the torque is linear in them).
    #[test]
    fn body_regressors_sum_to_the_torque() {
        for urdf in [
            "panda_arm.urdf",
            "urdf-extra/branched_mixed.urdf",
            "urdf-extra/serial_prismatic.urdf",
        ] {
            let path = format!("{}/../../fixtures/{urdf}", env!("CARGO_MANIFEST_DIR"));
            let model = Model::from_urdf_file(&path).expect("fixture loads");
            let mut data = Data::new(&model);
            let n = model.dof();
            let theta = model.params();
            let x: Vec<Vec<f64>> = (0..4)
                .map(|r| {
                    (0..n)
                        .map(|i| ((3 * i + 7 * r) as f64 * 0.37).sin() * 1.5)
                        .collect()
                })
                .collect();
            let (q, qd, a, z) = (&x[0], &x[1], &x[2], &x[3]);
            let tau = rnea_mdot(&model, &mut data, q, qd, a, z).to_vec();
            let mut y = vec![vec![0.0; 10 * n]; n];
            for k in 0..n {
                rnea_mdot_body_regressor(&model, &data, k, |i, r| {
                    y[i][10 * k..10 * k + 10].copy_from_slice(r);
                });
            }
            for i in 0..n {
                let yt: f64 = (0..10 * n).map(|c| y[i][c] * theta[c]).sum();
                assert!(
                    (yt - tau[i]).abs() <= 1e-11 * tau[i].abs().max(1.0),
                    "{urdf} row {i}"
                );
            }
            // Column c of body k: the change of the torque when that parameter grows by one.
            for k in [0, n - 1] {
                for c in 0..10 {
                    let mut th = theta.clone();
                    th[10 * k + c] += 1.0;
                    let mut m2 = model.clone();
                    m2.set_params(&th).unwrap();
                    let mut d2 = Data::new(&m2);
                    let t2 = rnea_mdot(&m2, &mut d2, q, qd, a, z).to_vec();
                    for i in 0..n {
                        let col = t2[i] - tau[i];
                        assert!(
                            (col - y[i][10 * k + c]).abs() <= 1e-9 * tau[i].abs().max(1.0),
                            "{urdf} body {k} param {c} row {i}: {col} vs {}",
                            y[i][10 * k + c]
                        );
                    }
                }
            }
        }
    }

    /// The adapted torque is that of the model with the replaced parameters, and the
    /// gradient is `Y[:, cols]' z` from the body regressors.
    #[test]
    fn adapted_torque_and_gradient() {
        for urdf in [
            "panda_arm.urdf",
            "urdf-extra/branched_mixed.urdf",
            "urdf-extra/serial_prismatic.urdf",
        ] {
            let path = format!("{}/../../fixtures/{urdf}", env!("CARGO_MANIFEST_DIR"));
            let model = Model::from_urdf_file(&path).expect("fixture loads");
            let mut data = Data::new(&model);
            let n = model.dof();
            let x: Vec<Vec<f64>> = (0..4)
                .map(|r| {
                    (0..n)
                        .map(|i| ((5 * i + 3 * r) as f64 * 0.41).cos() * 1.7)
                        .collect()
                })
                .collect();
            let (q, qd, a, z) = (&x[0], &x[1], &x[2], &x[3]);
            let last: Vec<usize> = (10 * (n - 1)..10 * n).collect();
            let scattered = vec![10 * (n - 1) + 4, 3, 10 * (n / 2) + 7, 0, 10 * (n / 2)];
            for cols in [last, scattered] {
                let theta: Vec<f64> = (0..cols.len()).map(|j| 0.3 + 0.1 * j as f64).collect();
                let mut grad = vec![0.0; cols.len()];
                let tau =
                    rnea_mdot_adapted(&model, &mut data, q, qd, a, z, &cols, &theta, &mut grad)
                        .to_vec();
                let mut th = model.params();
                for (&c, &t) in cols.iter().zip(&theta) {
                    th[c] = t;
                }
                let mut m2 = model.clone();
                m2.set_params(&th).unwrap();
                let mut d2 = Data::new(&m2);
                let want = rnea_mdot(&m2, &mut d2, q, qd, a, z).to_vec();
                for i in 0..n {
                    assert!((tau[i] - want[i]).abs() <= 1e-12 * want[i].abs().max(1.0));
                }
                let mut y = vec![vec![0.0; 10 * n]; n];
                for k in 0..n {
                    rnea_mdot_body_regressor(&m2, &d2, k, |i, r| {
                        y[i][10 * k..10 * k + 10].copy_from_slice(r);
                    });
                }
                for (j, &c) in cols.iter().enumerate() {
                    let want: f64 = (0..n).map(|i| y[i][c] * z[i]).sum();
                    assert!(
                        (grad[j] - want).abs() <= 1e-11 * want.abs().max(1.0),
                        "{urdf} column {c}: {} vs {want}",
                        grad[j]
                    );
                }
            }
        }
    }

    #[test]
    fn matches_rnea_minus_half_mdot_z() {
        for urdf in [
            "panda_arm.urdf",
            "ur5_robot.urdf",
            "paper_two_link.urdf",
            "urdf-extra/branched_mixed.urdf",
            "urdf-extra/serial_prismatic.urdf",
        ] {
            check(urdf);
        }
    }
}
