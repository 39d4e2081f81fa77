//! The direct torque `M a + C qd + G - 1/2 Mdot z` (the operator of the optimal law (37)
//! and the adaptive law (48) of Johansson 1990) without forming `M` or `Mdot`, its body
//! regressors and its adjoint product `Y' z`.

use super::check_len;
use super::kinematics::joint_sin_cos;
use crate::data::Data;
use crate::error::{DynError, ModelError, check_length};
use crate::model::Model;
use crate::regressor::body::inertia_pairing;
use crate::scalar::Scalar;
use crate::spatial::{Force, Motion};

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
/// Result in `data.tau`; overwrites the kinematics, `v`, `f` and the workspace
/// `data.rnea_mdot` (`u`, `beta`, `h`). For the body regressors or the adjoint product of
/// the same evaluation use [`RneaMdotPass`].
pub fn rnea_mdot<'a, T: Scalar>(
    model: &Model<T>,
    data: &'a mut Data<T>,
    q: &[T],
    qd: &[T],
    a: &[T],
    z: &[T],
) -> &'a [T] {
    run::<T, false>(model, data, q, qd, a, z);
    &data.tau
}

/// The arguments of the operator `M(q) a + C(q, qd) qd + G(q) - 1/2 Mdot(q, qd) z`
/// ([`rnea_mdot`], the pass types, [`crate::Dynamics::inverse_dynamics_mdot`]): the state
/// `(q, qd)`, the acceleration `a` and the joint rates `z`, each of length n.
#[derive(Debug, Clone, Copy)]
pub struct RneaMdotInput<'a, T = f64> {
    /// Joint positions q.
    pub q: &'a [T],
    /// Joint velocities qd.
    pub qd: &'a [T],
    /// The acceleration a.
    pub a: &'a [T],
    /// The joint rates z.
    pub z: &'a [T],
}

/// One evaluation of [`rnea_mdot`] whose results stay readable: the torque, the body
/// regressors `Y_k` of that torque ([`RneaMdotAdjoint`] adds the adjoint product `Y' z`). The pass borrows the model and the workspace, so no other
/// algorithm can overwrite the forward-pass results it reads.
#[derive(Debug)]
pub struct RneaMdotPass<'a, T: Scalar> {
    model: &'a Model<T>,
    data: &'a Data<T>,
}

impl<'a, T: Scalar> RneaMdotPass<'a, T> {
    /// Runs [`rnea_mdot`] (panics on a slice length other than `model.dof()`).
    pub fn new(model: &'a Model<T>, data: &'a mut Data<T>, x: &RneaMdotInput<'_, T>) -> Self {
        run::<T, false>(model, data, x.q, x.qd, x.a, x.z);
        RneaMdotPass { model, data }
    }

    /// The torque `M a + C qd + G - 1/2 Mdot z`.
    pub fn torque(&self) -> &'a [T] {
        &self.data.tau
    }

    /// The regressor of the torque with respect to the ten parameters of body `k`
    /// (layout of [`Model::params`]): `tau = sum_k Y_k theta_k`, `Y_k` nonzero only in the
    /// rows of `k` and its ancestors. Calls `row(i, &Y_k[i, ..])` for those rows `i` (`k`
    /// first, then up to the root); the other rows are zero. Panics if `k >= nbodies`.
    /// With coupled mimic joints `i` is the coordinate of each joint on the path and the
    /// row is scaled by the joint's multiplier (`Y_r = P' Y`): a coordinate can be called
    /// more than once, and the caller adds the rows.
    ///
    /// With `beta_k` and `w = v_k - u_k` (see [`rnea_mdot`]), body `k` contributes
    /// `s . f_k - d . h_k` to row `i`, where `s = kXi S_i` and `d = kXi (v_i x S_i)`; by
    /// `s . (v x* f) = -(v x s) . f` that is `s . I beta - (v_k x s) . I u_k - d . I w`,
    /// three pairings linear in the parameters ([`inertia_pairing`]).
    pub fn body_regressor(&self, k: usize, mut row: impl FnMut(usize, &[T; 10])) {
        let (model, data) = (self.model, self.data);
        let one = T::one();
        let ws = &data.rnea_mdot;
        let (v, u, beta) = (data.v[k], ws.u[k], ws.beta[k]);
        let w = v - u;
        let mut emit = |i: usize, s: &Motion<T>, d: &Motion<T>| {
            let mut r = inertia_pairing(s, &beta);
            let r1 = inertia_pairing(&v.cross_motion(s), &u);
            let r2 = inertia_pairing(d, &w);
            for c in 0..10 {
                r[c] = r[c] - r1[c] - r2[c];
            }
            if model.is_coupled() {
                let (c, m, _) = model.joint_coordinate(i);
                row(c, &r.map(|x| m * x));
            } else {
                row(i, &r);
            }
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
}

/// [`RneaMdotPass`] with one more forward recursion, so that it also gives the adjoint
/// product `Y' z` ([`RneaMdotAdjoint::adjoint`]); the torque and the body regressors are
/// those of the pass it dereferences to.
#[derive(Debug)]
pub struct RneaMdotAdjoint<'a, T: Scalar>(RneaMdotPass<'a, T>);

impl<'a, T: Scalar> std::ops::Deref for RneaMdotAdjoint<'a, T> {
    type Target = RneaMdotPass<'a, T>;
    fn deref(&self) -> &RneaMdotPass<'a, T> {
        &self.0
    }
}

impl<'a, T: Scalar> RneaMdotAdjoint<'a, T> {
    /// Runs [`rnea_mdot`] and the recursion `dV_k = kXp dV_p + v_k x S_k z_k` (the
    /// derivative of the twist `V_k` of the joint rates `z`, into `data.rnea_mdot.dv`).
    pub fn new(model: &'a Model<T>, data: &'a mut Data<T>, x: &RneaMdotInput<'_, T>) -> Self {
        run::<T, true>(model, data, x.q, x.qd, x.a, x.z);
        RneaMdotAdjoint(RneaMdotPass { model, data })
    }

    /// The adjoint product `grad[j] = (Y' z)[cols[j]] = d (z' tau) / d theta[cols[j]]`
    /// for the regressor `Y` of the torque (`tau = Y theta`, `theta` in the layout of
    /// [`Model::params`]) and the `z` of this pass. With `a`, `z` scaled by `1/t11`,
    /// `t11^2 grad` is `psi' z1` of the adaptive law (49), without forming `psi`.
    ///
    /// For body `k`, `z' tau` depends on its parameters through
    /// `sum_i z_i (s_ik . f_k - d_ik . h_k) = V_k . f_k - dV_k . h_k` (see
    /// [`RneaMdotPass::body_regressor`]): `V_k = sum_i z_i s_ik = 2 (v_k - u_k)`, and
    /// `dV_k` comes from the extra recursion of [`RneaMdotAdjoint::new`].
    ///
    /// Fails (leaving `grad` unchanged) if `cols` and `grad` differ in length or an index
    /// is not below `10 dof`.
    pub fn adjoint(&self, cols: &[usize], grad: &mut [T]) -> Result<(), DynError> {
        let np = self.model.num_params();
        check_length("grad", grad, cols.len())?;
        if let Some(&index) = cols.iter().find(|&&c| c >= np) {
            return Err(ModelError::ParamIndex { index, count: np }.into());
        }
        let (data, ws) = (self.data, &self.data.rnea_mdot);
        let body = |k: usize| {
            let (v, u, beta, dv) = (data.v[k], ws.u[k], ws.beta[k], ws.dv[k]);
            let w = v - u;
            let big_v = w + w;
            let g0 = inertia_pairing(&big_v, &beta);
            let g1 = inertia_pairing(&v.cross_motion(&big_v), &u);
            let g2 = inertia_pairing(&dv, &w);
            (g0, g1, g2)
        };
        // Whole bodies (runs `10 k, ..., 10 k + 9`, the common case) by their ten columns.
        let whole =
            |c: &[usize]| c[0] % 10 == 0 && c.iter().enumerate().all(|(e, &i)| i == c[0] + e);
        if cols.len() % 10 == 0 && cols.chunks_exact(10).all(whole) {
            for (c, g) in cols.chunks_exact(10).zip(grad.chunks_exact_mut(10)) {
                let (g0, g1, g2) = body(c[0] / 10);
                for e in 0..10 {
                    g[e] = g0[e] - g1[e] - g2[e];
                }
            }
            return Ok(());
        }
        // Each body once (at its first column).
        for j in 0..cols.len() {
            let k = cols[j] / 10;
            if cols[..j].iter().any(|&c| c / 10 == k) {
                continue;
            }
            let (g0, g1, g2) = body(k);
            for (jj, &c) in cols.iter().enumerate().skip(j) {
                if c / 10 == k {
                    let e = c % 10;
                    grad[jj] = g0[e] - g1[e] - g2[e];
                }
            }
        }
        Ok(())
    }
}

/// The passes of [`rnea_mdot`]; `ADJOINT` adds the `dV` recursion.
#[inline(always)]
fn run<T: Scalar, const ADJOINT: bool>(
    model: &Model<T>,
    data: &mut Data<T>,
    q: &[T],
    qd: &[T],
    a: &[T],
    z: &[T],
) {
    dispatch_coupled!(model, pass::<T, ADJOINT>(model, data, q, qd, a, z))
}

#[inline(always)]
fn pass<T: Scalar, const ADJOINT: bool, const C: bool>(
    model: &Model<T>,
    data: &mut Data<T>,
    q: &[T],
    qd: &[T],
    a: &[T],
    z: &[T],
) {
    let n = model.nbodies();
    check_len("qd", qd, model.dof());
    check_len("a", a, model.dof());
    check_len("z", z, model.dof());
    joint_sin_cos::<_, C>(model, data, q);
    let half = T::from_f64(0.5);
    let a0 = Motion {
        ang: nalgebra::Vector3::zeros(),
        lin: -model.gravity,
    };
    for i in 0..n {
        with_static_joint!(&model.joints[i], |joint| {
            let qi = model.joint_q::<C>(&data.jq, q, i);
            let x = joint.transform_sc(qi, data.sin[i], data.cos[i]);
            let (qdi, zi) = (model.joint_rate::<C>(qd, i), model.joint_rate::<C>(z, i));
            let s = qdi - zi * half;
            let vj = joint.motion(qdi);
            let uj = joint.motion(s);
            let ws = &mut data.rnea_mdot;
            // beta = b - v x u by its own recursion (see the docs of `rnea_mdot`).
            let (v, u, mut b) = match model.parents[i] {
                Some(p) => {
                    let v = x.inv_act_motion(&data.v[p]) + vj;
                    let up = x.inv_act_motion(&ws.u[p]);
                    let b = x.inv_act_motion(&ws.beta[p]) + joint.cross_motion(&up, qdi);
                    (v, up + uj, b)
                }
                // v = S qd is parallel to u = S s: beta = b.
                None => (vj, uj, x.inv_act_motion(&a0)),
            };
            b += joint.motion(model.joint_rate::<C>(a, i));
            let inertia = &model.inertias[i];
            if ADJOINT {
                let dv = joint.cross_motion(&v, zi);
                ws.dv[i] = match model.parents[i] {
                    Some(p) => x.inv_act_motion(&ws.dv[p]) + dv,
                    None => dv,
                };
            }
            let iu = inertia.mul_motion(&u);
            ws.h[i] = inertia.mul_motion(&(v - u));
            data.f[i] = inertia.mul_motion(&b) + v.cross_force(&iu);
            data.li_x[i] = x;
            data.v[i] = v;
            ws.u[i] = u;
            ws.beta[i] = b;
        });
    }
    for i in (0..n).rev() {
        with_static_joint!(&model.joints[i], |joint| {
            let f: Force<T> = data.f[i];
            let h: Force<T> = data.rnea_mdot.h[i];
            let tau = joint.project(&f) - joint.cross_motion(&data.v[i], T::one()).dot(&h);
            model.put::<C>(&mut data.tau, i, tau);
            if let Some(p) = model.parents[i] {
                let x = &data.li_x[i];
                let fp = x.act_force(&f);
                let hp = x.act_force(&h);
                data.f[p] += fp;
                data.rnea_mdot.h[p] += hp;
            }
        });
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

    /// Trees with revolute, prismatic and branching joints.
    const TREES: [&str; 3] = [
        "panda_arm.urdf",
        "urdf-extra/branched_mixed.urdf",
        "urdf-extra/serial_prismatic.urdf",
    ];

    fn load(urdf: &str) -> Model {
        let path = format!("{}/../../fixtures/{urdf}", env!("CARGO_MANIFEST_DIR"));
        Model::from_urdf_file(&path).expect("fixture loads")
    }

    /// Four input vectors `x[r][i] = f(i, r)` (q, qd, a, z).
    fn inputs(n: usize, f: impl Fn(usize, usize) -> f64) -> Vec<Vec<f64>> {
        (0..4).map(|r| (0..n).map(|i| f(i, r)).collect()).collect()
    }

    /// `sum_k Y_k theta_k` is the torque, and each block is the derivative of the torque
    /// with respect to that body's parameters (the torque is linear in them).
    #[test]
    fn body_regressors_sum_to_the_torque() {
        for urdf in TREES {
            let model = load(urdf);
            let mut data = Data::new(&model);
            let n = model.dof();
            let theta = model.params();
            let x = inputs(n, |i, r| ((3 * i + 7 * r) as f64 * 0.37).sin() * 1.5);
            let (q, qd, a, z) = (&x[0], &x[1], &x[2], &x[3]);
            let pass = RneaMdotPass::new(&model, &mut data, &RneaMdotInput { q, qd, a, z });
            let tau = pass.torque().to_vec();
            let mut y = vec![vec![0.0; 10 * n]; n];
            for k in 0..n {
                pass.body_regressor(k, |i, r| {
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
        for urdf in TREES {
            let model = load(urdf);
            let mut data = Data::new(&model);
            let n = model.dof();
            let x = inputs(n, |i, r| ((5 * i + 3 * r) as f64 * 0.41).cos() * 1.7);
            let (q, qd, a, z) = (&x[0], &x[1], &x[2], &x[3]);
            let last: Vec<usize> = (10 * (n - 1)..10 * n).collect();
            let scattered = vec![10 * (n - 1) + 4, 3, 10 * (n / 2) + 7, 0, 10 * (n / 2)];
            for cols in [last, scattered] {
                let theta: Vec<f64> = (0..cols.len()).map(|j| 0.3 + 0.1 * j as f64).collect();
                let mut grad = vec![0.0; cols.len()];
                let mut adapted = model.clone();
                adapted.set_param_values(&cols, &theta).unwrap();
                let input = RneaMdotInput { q, qd, a, z };
                let pass = RneaMdotAdjoint::new(&adapted, &mut data, &input);
                let tau = pass.torque().to_vec();
                pass.adjoint(&cols, &mut grad).unwrap();
                assert!(pass.adjoint(&cols, &mut grad[1..]).is_err());
                assert!(pass.adjoint(&[10 * n], &mut grad[..1]).is_err());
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
                let pass = RneaMdotPass::new(&m2, &mut d2, &RneaMdotInput { q, qd, a, z });
                for k in 0..n {
                    pass.body_regressor(k, |i, r| {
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
