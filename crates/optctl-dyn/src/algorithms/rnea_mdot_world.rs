//! The direct torque `M a + C qd + G - 1/2 Mdot z` of [`rnea_mdot`](super::rnea_mdot())
//! and its adjoint product `Y' z`, evaluated in world (base) coordinates on the world
//! kinematics of another model of the same kinematic tree ([`WorldKinematics`], from the
//! plant's [`all_terms_begin`](super::all_terms_begin)): the closed loop's controller
//! model then needs no placements, transforms or twists of its own.

use super::all_terms::WorldKinematics;
use super::check_len;
use super::rnea_mdot::RneaMdotInput;
use crate::data::Data;
use crate::error::{DynError, ModelError, check_length};
use crate::model::Model;
use crate::regressor::body::inertia_pairing;
use crate::spatial::{Force, Motion};

/// The arguments of the operator on another model's pass
/// ([`crate::LinearInParameters::inverse_dynamics_mdot_adjoint_shared`]): the state and
/// inputs `x` and the world kinematics and terms of a plant pass at `(x.q, x.qd)`.
#[derive(Debug, Clone, Copy)]
pub struct RneaMdotShared<'a> {
    /// `(q, qd, a, z)` of the operator.
    pub x: RneaMdotInput<'a>,
    /// The pass's kinematics ([`crate::algorithms::AllTerms::kinematics`]).
    pub kinematics: &'a WorldKinematics<'a>,
}

/// One evaluation of the direct torque in world coordinates, whose results stay readable
/// for the adjoint product. Results equal those of
/// [`RneaMdotAdjoint`](super::RneaMdotAdjoint) to rounding.
///
/// Derivation (world frame, parent `p`; the kinematics give `S_i`, `v_i` and
/// `v_i x S_i = v_p x S_i`, the rate of `S_i`): the RNEA acceleration for `qdd = a` is
/// `A_i = A_p + S_i a_i + (v_i x S_i) qd_i` (`A_0 = -g`), the twist of the rates `z` is
/// `V_i = V_p + S_i z_i` and `e_i = Jdot_i z - v_i x V_i = e_p + V_p x S_i qd_i` (see
/// [`all_terms`](super::all_terms())). With `u_i = v_i - V_i / 2` and `b_i = A_i - e_i / 2`
/// the torque's body force `I A + v x* I v - 1/2 (I e + v x* I V)` is
/// `f_i = I_i b_i + v_i x* I_i u_i` and its momentum term `1/2 I_i V_i` is
/// `h_i = I_i (v_i - u_i)`, where
///
/// - `u_i = u_p + S_i (qd_i - z_i / 2)`,
/// - `b_i = b_p + S_i a_i + u_p x S_i qd_i` (`b_0 = -g`),
///
/// and, summed over the subtree (plain additions, one frame),
/// `tau_i = S_i . F_i - (v_i x S_i) . H_i`. The world inertia `I_i` is the kinematics'
/// one where this model's body has the same inertia as the model of the kinematics, else
/// this model's body inertia moved by `oMi`.
///
/// When the kinematics' pass had the same `z`, gravity and armature, the torque is
/// linear in the inertias: it is the kinematics' model's `bias + M a - 1/2 Mdot z` from
/// its terms, plus, for each body `k` whose inertia differs by `dI_k` (world), the forces
/// `df_k = dI_k b_k + v_k x* dI_k u_k` and `dh_k = dI_k (v_k - u_k)` projected on the
/// joints from `k` to the root, `S_i . df_k - (v_i x S_i) . dh_k`. A body's `u`, `b`
/// and `D` then come from the kinematics' pass, whose `V`, `e` are those of this `z`:
/// `u = v - V / 2`, `b = a + J a - e / 2` (`a` its bias acceleration, `J a = (J a)_p +
/// S_i a_i` the only recursion left) and `D = e + v x V`.
///
/// The adjoint: for body `k`, `z' tau` depends on its parameters through
/// `V_k . f_k - D_k . h_k` with `D_k = Jdot_k z = D_p + (v_k x S_k) z_k`; in the body
/// frame (the parameters' frame, `x_b = oMk^-1 x`) that is
/// `pair(V, b) - pair(v x V, u) - pair(D, v - u)` with `pair(s, x) = s . I x` linear in
/// the ten parameters ([`inertia_pairing`]).
#[derive(Debug)]
pub struct RneaMdotWorld<'a> {
    model: &'a Model<f64>,
    data: &'a Data<f64>,
    kin: &'a WorldKinematics<'a>,
    /// The torque came from the kinematics' terms (`u`, `b`, `D` of a body from the
    /// kinematics' twists and `J a`), else from this pass's recursions.
    from_terms: bool,
}

impl<'a> RneaMdotWorld<'a> {
    /// Runs the pass for `model` at `x` on `kin` (with the `D` recursion of the adjoint).
    /// Fails when `kin` are not the kinematics of `model` at `(x.q, x.qd)`
    /// ([`WorldKinematics::matches`]); panics on a slice length other than `model.dof()`.
    pub fn new(
        model: &'a Model<f64>,
        data: &'a mut Data<f64>,
        kin: &'a WorldKinematics<'a>,
        x: &RneaMdotInput<'_>,
    ) -> Result<Self, DynError> {
        if !kin.matches(model, x.q, x.qd) {
            return Err(DynError::Kinematics);
        }
        Ok(Self::matched(model, data, kin, x))
    }

    /// [`RneaMdotWorld::new`] for kinematics the caller has matched to `model` and `x`.
    pub(crate) fn matched(
        model: &'a Model<f64>,
        data: &'a mut Data<f64>,
        kin: &'a WorldKinematics<'a>,
        x: &RneaMdotInput<'_>,
    ) -> Self {
        let from_terms = dispatch_coupled!(model, pass(model, data, kin, x.qd, x.a, x.z));
        RneaMdotWorld {
            model,
            data,
            kin,
            from_terms,
        }
    }

    /// The torque `M a + C qd + G - 1/2 Mdot z`.
    pub fn torque(&self) -> &'a [f64] {
        &self.data.tau
    }

    /// The adjoint product `grad[j] = (Y' z)[cols[j]]` as
    /// [`RneaMdotAdjoint::adjoint`](super::RneaMdotAdjoint::adjoint). Fails (leaving `grad` unchanged) if `cols` and `grad` differ in
    /// length or an index is not below `10 nbodies`.
    pub fn adjoint(&self, cols: &[usize], grad: &mut [f64]) -> Result<(), DynError> {
        let np = self.model.num_params();
        check_length("grad", grad, cols.len())?;
        if let Some(&index) = cols.iter().find(|&&c| c >= np) {
            return Err(ModelError::ParamIndex { index, count: np }.into());
        }
        // Each run of columns of one body from one evaluation of its ten.
        let (mut body, mut row) = (usize::MAX, [0.0; 10]);
        for (g, &c) in grad.iter_mut().zip(cols) {
            let k = c / 10;
            if k != body {
                row = self.body_gradient(k);
                body = k;
            }
            *g = row[c % 10];
        }
        Ok(())
    }

    /// `d (z' tau) / d theta_k` for the ten parameters of body `k`.
    fn body_gradient(&self, k: usize) -> [f64; 10] {
        let om = &self.kin.om[k];
        let to_body = |m: &Motion<f64>| om.inv_act_motion(m);
        let (u, b, d) = self.motions(k);
        let (v, u) = (to_body(&self.kin.v[k]), to_body(&u));
        let (b, d) = (to_body(&b), to_body(&d));
        let w = v - u;
        let big_v = w + w;
        let g0 = inertia_pairing(&big_v, &b);
        let g1 = inertia_pairing(&v.cross_motion(&big_v), &u);
        let g2 = inertia_pairing(&d, &w);
        std::array::from_fn(|e| g0[e] - g1[e] - g2[e])
    }

    /// `u_k`, `b_k` and `D_k = Jdot_k z` of body `k` (world).
    fn motions(&self, k: usize) -> (Motion<f64>, Motion<f64>, Motion<f64>) {
        let ws = &self.data.rnea_mdot_world;
        if self.from_terms {
            let kin = self.kin;
            from_terms(kin.v[k], kin.a[k], kin.vz[k], kin.ez[k], ws.oja[k])
        } else {
            (ws.ou[k], ws.ob[k], ws.od[k])
        }
    }
}

/// `u = v - V / 2`, `b = a + J a - e / 2` and `D = e + v x V` of a body from the
/// kinematics' pass (its twist `v`, bias acceleration `a` (`qdd = 0`), the twist `V` of its
/// rates `z` and `e = Jdot z - v x V`) and the twist `J a` of the law's acceleration.
#[inline(always)]
fn from_terms(
    v: Motion<f64>,
    a: Motion<f64>,
    vz: Motion<f64>,
    ez: Motion<f64>,
    ja: Motion<f64>,
) -> (Motion<f64>, Motion<f64>, Motion<f64>) {
    let half = 0.5;
    (
        v - vz.scale(half),
        a + ja - ez.scale(half),
        ez + v.cross_motion(&vz),
    )
}

/// The torque into `data.tau`; whether it came from the kinematics' terms.
#[inline(always)]
fn pass<const C: bool>(
    model: &Model<f64>,
    data: &mut Data<f64>,
    kin: &WorldKinematics<'_>,
    qd: &[f64],
    a: &[f64],
    z: &[f64],
) -> bool {
    let n = model.nbodies();
    check_len("a", a, model.dof());
    check_len("z", z, model.dof());
    let half = 0.5;
    let (parents, inertias) = (&model.parents[..n], &model.inertias[..n]);
    let (ks, kvs, kv, kom) = (&kin.s[..n], &kin.vs[..n], &kin.v[..n], &kin.om[..n]);
    let (koi, kbody) = (&kin.oi[..n], &kin.body_inertias[..n]);
    let ws = &mut data.rnea_mdot_world;
    let nc = model.dof();
    let tau = &mut data.tau[..nc];
    if *kin.z == *z && *kin.gravity == model.gravity && *kin.armature == *model.armature() {
        // The operator of the kinematics' model from its terms, plus the bodies whose
        // inertias differ (the torque is linear in them).
        let oja = &mut ws.oja[..n];
        for i in 0..n {
            let sa = ks[i].scale(model.joint_rate::<C>(a, i));
            oja[i] = match parents[i] {
                Some(p) => oja[p] + sa,
                None => sa,
            };
        }
        let (bias, mdot_z) = (&kin.bias[..nc], &kin.mdot_z[..nc]);
        for c in 0..nc {
            tau[c] = bias[c] - half * mdot_z[c];
        }
        // M a by columns (column-major storage).
        let m = &kin.m.as_slice()[..nc * nc];
        for (j, col) in m.chunks_exact(nc).enumerate() {
            let aj = a[j];
            for c in 0..nc {
                tau[c] += col[c] * aj;
            }
        }
        for k in 0..n {
            if inertias[k] == kbody[k] {
                continue;
            }
            let di = kom[k].act_inertia(&inertias[k]) - koi[k];
            let v = kv[k];
            let (u, b, _) = from_terms(v, kin.a[k], kin.vz[k], kin.ez[k], oja[k]);
            let df = di.mul_motion(&b) + v.cross_force(&di.mul_motion(&u));
            let dh = di.mul_motion(&(v - u));
            let mut next = Some(k);
            while let Some(i) = next {
                let (c, m, _) = model.joint_coordinate(i);
                tau[c] += m * (ks[i].dot(&df) - kvs[i].dot(&dh));
                next = parents[i];
            }
        }
        return true;
    }
    let b0 = Motion {
        ang: nalgebra::Vector3::zeros(),
        lin: -model.gravity,
    };
    let (ou, ob, od) = (&mut ws.ou[..n], &mut ws.ob[..n], &mut ws.od[..n]);
    let (of, oh) = (&mut ws.of[..n], &mut ws.oh[..n]);
    for i in 0..n {
        let (qdi, zi) = (model.joint_rate::<C>(qd, i), model.joint_rate::<C>(z, i));
        let ai = model.joint_rate::<C>(a, i);
        let s = ks[i];
        let us = s.scale(qdi - zi * half);
        let d = kvs[i].scale(zi);
        (ou[i], ob[i], od[i]) = match parents[i] {
            Some(p) => {
                let up = ou[p];
                let b = ob[p] + s.scale(ai) + up.cross_motion(&s.scale(qdi));
                (up + us, b, od[p] + d)
            }
            None => (us, b0 + s.scale(ai), d),
        };
        let (u, b, v) = (ou[i], ob[i], kv[i]);
        let inertia = if inertias[i] == kbody[i] {
            koi[i]
        } else {
            kom[i].act_inertia(&inertias[i])
        };
        let iu = inertia.mul_motion(&u);
        oh[i] = inertia.mul_motion(&(v - u));
        of[i] = inertia.mul_motion(&b) + v.cross_force(&iu);
    }
    for i in (0..n).rev() {
        let (f, h): (Force<f64>, Force<f64>) = (of[i], oh[i]);
        model.put::<C>(tau, i, ks[i].dot(&f) - kvs[i].dot(&h));
        if let Some(p) = parents[i] {
            of[p] += f;
            oh[p] += h;
        }
    }
    false
}
