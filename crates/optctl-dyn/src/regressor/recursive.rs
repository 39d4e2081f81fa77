//! One recursive pass for every regressor kind: `Y theta = M a + C(q, qd) w + 1/2 Mdot u
//! + c G` with the Christoffel-consistent `C` (or `C = 1/2 Mdot`, the paper's example).
//!
//! # Derivation (root frame, as in `coriolis_matrix` and `mass_matrix_derivative`)
//!
//! With `J_i = 0Xi S_i`, `dJ_i = v_i x J_i`, body Jacobians `J_k = [J_i]_{i <= k}`,
//! root-frame inertias `Y_k` and twists `v_k`:
//! - `M a = sum_k J_k' Y_k J_k a`, `G = sum_k J_k' Y_k a_g` with `a_g = (0, -g)`;
//! - `C(q, qd) w = sum_k J_k' (Y_k dJ_k w + B(Y_k, v_k) J_k w)` with
//!   `B x = 1/2 [v x* (Y x) - Y (v x x) + x x* (Y v)]` (the factor of `coriolis_matrix`);
//! - `Mdot u = sum_k [dJ_k' Y_k J_k u + J_k' (Ydot_k J_k u + Y_k dJ_k u)]` with
//!   `Ydot = v x* Y - Y v x` (the formula of `mass_matrix_derivative`).
//!
//! Every term is covariant, so each body contributes, in its own frame, the force
//! `f_k = I_k b_k + v_k x* I_k g_k + W_k x* I_k (v_k / 2)` plus, for the `Mdot u` term,
//! `1/2 dJ_i' I_k U_k` on each ancestor `i`; `I_k` holds the body's ten parameters, so
//! `f_k = Y_b(k) theta_k` ([`BodyRegressor`]). Body-frame recursions (parent `p`):
//! `v_k = kXp v_p + S_k qd_k`, `W_k = kXp W_p + S_k w_k`, `U_k = kXp U_p + S_k u_k`,
//! `b'_k = kXp b'_p + S_k a_k + v_k x S_k (w_k + u_k / 2)` from `b'_0 = c a_g`, and
//! `b_k = b'_k - 1/2 v_k x (W_k + U_k)`, `g_k = (W_k + U_k) / 2` (`w = lambda qd` folds
//! into `g_k = lambda v_k + U_k / 2` and drops the third term).
//!
//! Row `i`, block `k` (`i` an ancestor of `k` or `k` itself) is then
//! `s_ik' Y_b(k) + 1/2 d_ik' I_k U_k` with `s_ik = kXi S_i` and `d_ik = kXi (v_i x S_i)
//! = (kXi v_i) x s_ik`. The axes `s_ip` of the ancestors of the parent `p` are kept from
//! the previous body and carried into body `k` by one transform each (recomputed from the
//! parent transforms only where a body is not its parent's first child), and `kXi v_i`
//! is `v_k` minus the joint velocities below `i`. One forward pass, no per-column work
//! and no allocation.

use super::body::{BodyRegressor, inertia_pairing};
use crate::algorithms::check_len;
use crate::coriolis_variant::CoriolisVariant;
use crate::data::Data;
use crate::joint::{Joint, JointKind};
use crate::model::Model;
use crate::scalar::Scalar;
use crate::spatial::{Motion, Transform, mat_tr_vec};
use nalgebra::{DMatrix, Vector3};

/// The arguments of one regressor evaluation (besides `q`, `qd`), by kind.
#[derive(Clone, Copy, Debug)]
pub enum RegressorInput<'a, T: Scalar> {
    /// Standard: `M qdd + C qd + G = Y theta`.
    Standard {
        /// Joint accelerations.
        qdd: &'a [T],
    },
    /// Slotine-Li: `M a + C(q, qd) v + G = Y theta`.
    SlotineLi {
        /// Reference velocity `v`.
        v: &'a [T],
        /// Reference acceleration `a`.
        a: &'a [T],
    },
    /// The paper's eq (47): `M a - 1/2 Mdot z + t11 (C qd + G) = Y theta`, with
    /// `a = t11 qdd_r - T12 qd~` and `z = B' T0 x~`.
    Paper {
        /// `a = t11 qdd_r - T12 qd~`.
        a: &'a [T],
        /// `z = B' T0 x~ = T11 qd~ + T12 q~`.
        z: &'a [T],
        /// The scalar `t11` of `T11 = t11 I`.
        t11: T,
    },
}

impl<'a, T: Scalar> RegressorInput<'a, T> {
    /// The vector that multiplies `M` (`qdd` of the standard form, `a` of the others): the
    /// armature columns of [`super::regressor_with_armature`] are its entries.
    pub fn acceleration(&self) -> &'a [T] {
        match *self {
            RegressorInput::Standard { qdd } => qdd,
            RegressorInput::SlotineLi { a, .. } | RegressorInput::Paper { a, .. } => a,
        }
    }
}

/// How the velocity-dependent terms enter: `C(q, qd) qd`, `C(q, qd) (lambda qd) + 1/2
/// Mdot u` with `u_k = uq qd_k + uc uvec_k`, or `C(q, qd) w` for a free vector `w`.
#[derive(Clone, Copy)]
enum Velocity<'a, T: Scalar> {
    /// `C(q, qd) qd` (the standard regressor).
    Qd,
    Scaled {
        lambda: T,
        mdot: MdotArg<'a, T>,
    },
    Free(&'a [T]),
}

#[derive(Clone, Copy)]
struct MdotArg<'a, T: Scalar> {
    uq: T,
    uvec: Option<(&'a [T], T)>,
}

impl<T: Scalar> MdotArg<'_, T> {
    /// `u_k` from the joint values `qd_k` and `uvec_k`.
    #[inline(always)]
    fn at(&self, qdk: T, k: usize) -> T {
        match self.uvec {
            Some((u, c)) => qdk * self.uq + u[k] * c,
            None => qdk * self.uq,
        }
    }
}

/// `pose.inv_act_motion(S)` for a joint's motion subspace `S` given in the frame `pose`
/// is taken from: the joint axis seen from another body (`R' a`, and `-R' (t x a)` for a
/// revolute joint).
#[inline(always)]
fn subspace_seen_from<T: Scalar>(joint: &Joint<T>, pose: &Transform<T>) -> Motion<T> {
    let r = &pose.rot;
    let ax = &joint.axis;
    let ra = Vector3::new(
        ax.dot(&Vector3::new(r.m11, r.m21, r.m31)),
        ax.dot(&Vector3::new(r.m12, r.m22, r.m32)),
        ax.dot(&Vector3::new(r.m13, r.m23, r.m33)),
    );
    match joint.kind {
        JointKind::Revolute => {
            // -R' (t x a)
            let c = mat_tr_vec(r, &ax.cross_from(&pose.trans, T::one()));
            Motion { ang: ra, lin: -c }
        }
        JointKind::Prismatic => Motion {
            ang: Vector3::zeros(),
            lin: ra,
        },
    }
}

/// Writes one 1 x 10 block of the column-major `n x 10 n` matrix `y` (row `i`, block
/// `k`).
#[inline(always)]
fn put<T: Scalar, const C: bool>(
    model: &Model<T>,
    y: &mut [T],
    n: usize,
    i: usize,
    k: usize,
    row: &[T; 10],
) {
    if C {
        // Row i of the full regressor onto its coordinate: Y_r = P' Y. Block k is written
        // once per body on the path of k; only bodies sharing a coordinate on one path add.
        if i < model.coupling.plain_prefix && model.coupling.alone[i] {
            // Its own coordinate with multiplier 1, and the only body of it on the path.
            let block = &mut y[10 * k * n + i..];
            for (p, v) in row.iter().enumerate() {
                block[p * n] = *v;
            }
            return;
        }
        let (c, m, _) = model.joint_coordinate(i);
        let block = &mut y[10 * k * n + c..];
        if model.coupling.alone[i] {
            for (p, v) in row.iter().enumerate() {
                block[p * n] = m * *v;
            }
        } else {
            for (p, v) in row.iter().enumerate() {
                block[p * n] += m * *v;
            }
        }
        return;
    }
    let block = &mut y[10 * k * n + i..];
    for (p, v) in row.iter().enumerate() {
        block[p * n] = *v;
    }
}

#[inline(always)]
fn add_half<T: Scalar>(row: &mut [T; 10], extra: &[T; 10]) {
    let half = T::from_f64(0.5);
    for (r, e) in row.iter_mut().zip(extra) {
        *r += *e * half;
    }
}

/// The joint-torque regressor of every kind (see [`RegressorInput`]) in one forward pass,
/// for `C` the Christoffel-consistent Coriolis matrix ([`CoriolisVariant::Exact`]) or, to
/// reproduce the paper's example model as printed, `C = 1/2 Mdot`
/// ([`CoriolisVariant::PaperHalfMdot`]). Writes the `n x 10 n` matrix `y` (entries of
/// bodies outside the subtree of a joint are zero). The derivation is in the module
/// documentation.
///
/// Overwrites `data.li_x`, `data.v` and the workspace `data.regressor`. Panics if a slice
/// length differs from `model.dof()` or `y` is not `n x 10 n` (programming errors).
pub fn regressor<T: Scalar>(
    model: &Model<T>,
    data: &mut Data<T>,
    q: &[T],
    qd: &[T],
    input: RegressorInput<'_, T>,
    coriolis: CoriolisVariant,
    y: &mut DMatrix<T>,
) {
    let n = model.dof();
    let nb = model.nbodies();
    assert!(
        y.nrows() == n && y.ncols() == 10 * nb,
        "regressor output is {} x {}, the model needs {n} x {}",
        y.nrows(),
        y.ncols(),
        10 * nb
    );
    rigid_columns(model, data, q, qd, input, coriolis, y.as_mut_slice());
}

/// The `n x 10 nb` regressor of [`regressor`] into the column-major slice `out` (length
/// `10 n nb`, checked by the callers).
pub(crate) fn rigid_columns<T: Scalar>(
    model: &Model<T>,
    data: &mut Data<T>,
    q: &[T],
    qd: &[T],
    input: RegressorInput<'_, T>,
    coriolis: CoriolisVariant,
    out: &mut [T],
) {
    let n = model.dof();
    check_len("q", q, n);
    check_len("qd", qd, n);
    let (one, zero) = (T::one(), T::zero());
    let exact = coriolis == CoriolisVariant::Exact;
    let (acc, vel, c) = match input {
        RegressorInput::Standard { qdd } => {
            check_len("qdd", qdd, n);
            let vel = if exact {
                Velocity::Qd
            } else {
                Velocity::Scaled {
                    lambda: zero,
                    mdot: MdotArg {
                        uq: one,
                        uvec: None,
                    },
                }
            };
            (qdd, vel, one)
        }
        RegressorInput::SlotineLi { v, a } => {
            check_len("v", v, n);
            check_len("a", a, n);
            let vel = if exact {
                Velocity::Free(v)
            } else {
                Velocity::Scaled {
                    lambda: zero,
                    mdot: MdotArg {
                        uq: zero,
                        uvec: Some((v, one)),
                    },
                }
            };
            (a, vel, one)
        }
        RegressorInput::Paper { a, z, t11 } => {
            check_len("a", a, n);
            check_len("z", z, n);
            // Exact: t11 C qd - 1/2 Mdot z. Paper's model: 1/2 Mdot (t11 qd - z).
            let (lambda, uq) = if exact { (t11, zero) } else { (zero, t11) };
            let vel = Velocity::Scaled {
                lambda,
                mdot: MdotArg {
                    uq,
                    uvec: Some((z, -one)),
                },
            };
            (a, vel, t11)
        }
    };
    if !model.is_coupled() {
        return run::<T, false>(model, data, q, qd, acc, vel, c, out);
    }
    // Coupled: the inputs at the joints, once; the recursion then reads them by body.
    let mut at = std::mem::take(&mut data.regressor.joints);
    for k in 0..model.nbodies() {
        at.q[k] = model.joint_position::<true>(q, k);
        at.qd[k] = model.joint_rate::<true>(qd, k);
        at.acc[k] = model.joint_rate::<true>(acc, k);
    }
    let second = match vel {
        Velocity::Free(w)
        | Velocity::Scaled {
            mdot: MdotArg {
                uvec: Some((w, _)), ..
            },
            ..
        } => Some(w),
        _ => None,
    };
    if let Some(w) = second {
        for k in 0..model.nbodies() {
            at.w[k] = model.joint_rate::<true>(w, k);
        }
    }
    let vel = match vel {
        Velocity::Qd => Velocity::Qd,
        Velocity::Free(_) => Velocity::Free(&at.w),
        Velocity::Scaled { lambda, mdot } => Velocity::Scaled {
            lambda,
            mdot: MdotArg {
                uq: mdot.uq,
                uvec: mdot.uvec.map(|(_, s)| (&at.w[..], s)),
            },
        },
    };
    run::<T, true>(model, data, &at.q, &at.qd, &at.acc, vel, c, out);
    data.regressor.joints = at;
}

/// The recursion on the inputs at the joints (`q`, `qd`, `acc` and `vel`'s vector one value
/// per body); `C`: the rows go onto coordinates ([`put`]).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn run<T: Scalar, const C: bool>(
    model: &Model<T>,
    data: &mut Data<T>,
    q: &[T],
    qd: &[T],
    acc: &[T],
    vel: Velocity<'_, T>,
    c: T,
    out: &mut [T],
) {
    let n = model.dof();
    let (zero, one, half) = (T::zero(), T::one(), T::from_f64(0.5));
    out.fill(zero);
    let g = &model.gravity;
    let a0 = Motion {
        ang: Vector3::zeros(),
        lin: Vector3::new(-(g.x * c), -(g.y * c), -(g.z * c)),
    };
    let has_u = matches!(vel, Velocity::Scaled { .. });
    let has_second = has_u || matches!(vel, Velocity::Free(_));
    for k in 0..model.nbodies() {
        let joint = &model.joints[k];
        let x = joint.transform(q[k]);
        let parent = model.parents[k];
        let qdk = qd[k];
        let vk = match parent {
            Some(p) => x.inv_act_motion(&data.v[p]) + joint.motion(qdk),
            None => joint.motion(qdk),
        };
        // Second velocity-like twist (W or U) and the joint rate multiplying dJ_k.
        let (second_rate, rate) = match vel {
            Velocity::Qd => (zero, qdk),
            Velocity::Free(w) => (w[k], w[k]),
            Velocity::Scaled { lambda, mdot } => {
                let uk = mdot.at(qdk, k);
                (uk, qdk * lambda + uk * half)
            }
        };
        let second = if has_second {
            match parent {
                Some(p) => x.inv_act_motion(&data.regressor.second[p]) + joint.motion(second_rate),
                None => joint.motion(second_rate),
            }
        } else {
            Motion::zero()
        };
        let bp = (match parent {
            Some(p) => x.inv_act_motion(&data.regressor.bp[p]),
            None => x.inv_act_motion(&a0),
        } + joint.motion(acc[k]))
            + joint.cross_motion(&vk, rate);
        let yb = match vel {
            Velocity::Qd => {
                // I b' + v x* I v
                let mut yb = BodyRegressor::inertia_times(&bp);
                yb.add_cross_self(&vk);
                yb
            }
            Velocity::Free(_) => {
                // I (b' - 1/2 v x W) + v x* I (W/2) + W x* I (v/2)
                let b = bp - vk.cross_motion(&second).scale(half);
                let mut yb = BodyRegressor::inertia_times(&b);
                yb.add_cross(&vk, &second.scale(half));
                yb.add_cross(&second, &vk.scale(half));
                yb
            }
            Velocity::Scaled { lambda, .. } => {
                // I (b' - 1/2 v x U) + v x* I (lambda v + U/2)
                let b = bp - vk.cross_motion(&second).scale(half);
                let mut yb = BodyRegressor::inertia_times(&b);
                yb.add_cross(&vk, &(vk.scale(lambda) + second.scale(half)));
                yb
            }
        };
        data.li_x[k] = x;
        data.v[k] = vk;
        data.regressor.bp[k] = bp;
        data.regressor.second[k] = second;
        // Diagonal block: s_kk = S_k, d_kk = v_k x S_k.
        let mut row = yb.project_own(joint);
        if has_u {
            let dk = joint.cross_motion(&vk, one);
            add_half(&mut row, &inertia_pairing(&dk, &second));
        }
        put::<T, C>(model, out, n, k, k, &row);
        let Some(p) = parent else { continue };
        // data.regressor.axes[i] holds s_ip = pXi S_i for the strict ancestors i of the body processed
        // last; after the first child of p that body is no longer p: recompute them by
        // composing the parent transforms from p to the root.
        if p + 1 != k {
            let mut pose = data.li_x[p];
            let mut a = model.parents[p];
            while let Some(i) = a {
                data.regressor.axes[i] = subspace_seen_from(&model.joints[i], &pose);
                a = model.parents[i];
                if a.is_some() {
                    pose = data.li_x[i].compose(&pose);
                }
            }
        }
        // Ancestors i of k, from p to the root: s_ik = kXp s_ip, and d_ik = w_i x s_ik with
        // w_i = kXi v_i = v_k - sum of s_jk qd_j over the joints j below i.
        let mut w = vk - joint.motion(qdk);
        let mut i = p;
        let mut s = subspace_seen_from(&model.joints[p], &x);
        loop {
            data.regressor.axes[i] = s;
            let mut row = yb.project(&s);
            if has_u {
                add_half(&mut row, &inertia_pairing(&w.cross_motion(&s), &second));
                w = w - s.scale(qd[i]);
            }
            put::<T, C>(model, out, n, i, k, &row);
            match model.parents[i] {
                Some(a) => {
                    i = a;
                    s = x.inv_act_motion(&data.regressor.axes[i]);
                }
                None => break,
            }
        }
    }
}
