//! The Christoffel-consistent Coriolis matrix.

use super::check_len;
use super::kinematics::forward_kinematics;
use crate::data::Data;
use crate::model::Model;
use crate::scalar::Scalar;
use crate::spatial::{Force, Inertia, Motion, cross, dot, mat_tr_vec, mat_vec};
use nalgebra::{DMatrix, Matrix3, Vector3};

/// The body-level factor `B(Y, v)` with `B x = 1/2 [v x* (Y x) - Y (v x x) + x x* (Y v)]`
/// for a rigid body of inertia `Y` moving with twist `v` (root frame). Its linear-input
/// columns vanish and its (linear out, angular in) block is `-[p]x` with `p` the linear
/// momentum, so it is stored as the angular block `aa` and `p`:
/// `B (x_ang, x_lin) = (aa x_ang, x_ang x p)`.
#[derive(Clone, Copy, Debug)]
pub struct BodyCoriolis<T: Scalar> {
    /// The (angular out, angular in) block.
    pub aa: Matrix3<T>,
    /// The linear momentum `p`.
    pub p: Vector3<T>,
}

impl<T: Scalar> BodyCoriolis<T> {
    /// The zero factor.
    #[inline(always)]
    pub fn zero() -> Self {
        BodyCoriolis {
            aa: Matrix3::zeros(),
            p: Vector3::zeros(),
        }
    }

    /// `B(Y, v)`. With `Y = (m, h, I)`, `v = (w, u)` and the
    /// momentum `(l, p) = Y v`:
    /// `aa = 1/2 ([w]x I - I [w]x - [u]x [h]x - [h]x [u]x - [l]x)`.
    #[inline(always)]
    pub fn new(y: &Inertia<T>, v: &Motion<T>) -> Self {
        let half = T::from_f64(0.5);
        let (w, u, h, i) = (&v.ang, &v.lin, &y.h, &y.i);
        let mom = y.mul_motion(v);
        // A = [w]x I (columns w x I_col); [w]x I - I [w]x = A + A'.
        let c0 = cross(w, &Vector3::new(i.m11, i.m21, i.m31));
        let c1 = cross(w, &Vector3::new(i.m12, i.m22, i.m32));
        let c2 = cross(w, &Vector3::new(i.m13, i.m23, i.m33));
        // [u]x [h]x + [h]x [u]x = h u' + u h' - 2 (u.h) 1.
        let uh = dot(u, h);
        let d = uh + uh;
        let l = mom.ang;
        let s = |a: T, b: T| (a + b) * half;
        let xx = s(c0.x + c0.x, -(h.x * u.x + u.x * h.x) + d);
        let yy = s(c1.y + c1.y, -(h.y * u.y + u.y * h.y) + d);
        let zz = s(c2.z + c2.z, -(h.z * u.z + u.z * h.z) + d);
        let xy = s(c1.x + c0.y, -(h.x * u.y + u.x * h.y));
        let xz = s(c2.x + c0.z, -(h.x * u.z + u.x * h.z));
        let yz = s(c2.y + c1.z, -(h.y * u.z + u.y * h.z));
        let (lx, ly, lz) = (l.x * half, l.y * half, l.z * half);
        // - 1/2 [l]x
        let aa = Matrix3::new(
            xx,
            xy + lz,
            xz - ly,
            xy - lz,
            yy,
            yz + lx,
            xz + ly,
            yz - lx,
            zz,
        );
        BodyCoriolis { aa, p: mom.lin }
    }

    /// `B x`.
    #[inline(always)]
    pub fn apply(&self, x: &Motion<T>) -> Force<T> {
        Force {
            ang: mat_vec(&self.aa, &x.ang),
            lin: cross(&x.ang, &self.p),
        }
    }

    /// The row `x' B` as a motion-pairing force `r` with `r . y = x . (B y)`.
    #[inline(always)]
    pub fn apply_transposed(&self, x: &Motion<T>) -> Force<T> {
        Force {
            ang: mat_tr_vec(&self.aa, &x.ang) + cross(&self.p, &x.lin),
            lin: Vector3::zeros(),
        }
    }
}

/// Coriolis matrix `C(q, qd)` of eq (1) by the spatial algorithm of Pinocchio's
/// `computeCoriolisMatrix` (root frame). With `J_i = 0Xi S_i`, `dJ_i = v_i x J_i`, and for
/// each subtree the composite inertia `Ic_i` and `Bc_i = sum B(Y_k, v_k)`:
/// `C_ij = J_i' (Ic_j dJ_j + Bc_j J_j)` for `j` in the subtree of `i`, and
/// `C_ij = (Ic_i J_i)' dJ_j + J_i' Bc_i J_j` for `j` an ancestor of `i`.
/// It is Christoffel-consistent: `C_ij = sum_k Gamma_ijk qd_k` (first-kind symbols of
/// `M`), hence `Mdot = C + C'` and `Mdot - 2C` is skew-symmetric. Result in `data.c`.
pub fn coriolis_matrix<'a, T: Scalar>(
    model: &Model<T>,
    data: &'a mut Data<T>,
    q: &[T],
    qd: &[T],
) -> &'a DMatrix<T> {
    let n = model.dof();
    check_len("qd", qd, n);
    forward_kinematics(model, data, q);
    // Forward: root-frame twists, inertias, subspaces and body Coriolis factors.
    for i in 0..n {
        let x = data.o_x[i];
        let joint = &model.joints[i];
        let ji = joint.subspace_in(&x);
        let vi = match model.parents[i] {
            Some(p) => data.v[p] + ji.scale(qd[i]),
            None => ji.scale(qd[i]),
        };
        let y = x.act_inertia(&model.inertias[i]);
        data.v[i] = vi;
        data.j[i] = ji;
        data.dj[i] = vi.cross_motion(&ji);
        data.ycrb[i] = y;
        let b = BodyCoriolis::new(&y, &vi);
        data.bc[i] = b;
    }
    // Backward.
    for i in (0..n).rev() {
        let yc = data.ycrb[i];
        let bc = data.bc[i];
        let ji = data.j[i];
        let dfdv = yc.mul_motion(&data.dj[i]) + bc.apply(&ji);
        data.df[i] = dfdv;
        for j in i..model.subtree_end[i] {
            data.c[(i, j)] = ji.dot(&data.df[j]);
        }
        let ag = yc.mul_motion(&ji);
        let r = bc.apply_transposed(&ji);
        let mut k = model.parents[i];
        while let Some(j) = k {
            data.c[(i, j)] = data.dj[j].dot(&ag) + data.j[j].dot(&r);
            k = model.parents[j];
        }
        if let Some(p) = model.parents[i] {
            data.ycrb[p] += yc;
            let bp = &mut data.bc[p];
            bp.aa += bc.aa;
            bp.p += bc.p;
        }
    }
    &data.c
}
