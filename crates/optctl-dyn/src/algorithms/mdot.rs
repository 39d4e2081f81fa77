//! Time derivative of the joint-space inertia matrix.

use super::check_len;
use super::kinematics::forward_kinematics;
use crate::data::Data;
use crate::model::Model;
use crate::scalar::Scalar;
use crate::spatial::{Force, Inertia, Motion, cross, dot, mat_vec};
use nalgebra::{DMatrix, Matrix3, Vector3};

/// The rate `Ydot = v x* Y - Y v x` of a root-frame spatial inertia `Y = (m, h, I)` moving
/// with twist `v = (w, u)`: `Ydot (x_ang, x_lin) = (s x_ang + p x x_lin, x_ang x p)` with
/// `s = [w]x I - I [w]x - [u]x [h]x - [h]x [u]x` (symmetric) and `p = m u + w x h` the
/// linear momentum.
#[derive(Clone, Copy, Debug)]
pub struct InertiaRate<T: Scalar> {
    /// The (angular, angular) block (symmetric).
    pub s: Matrix3<T>,
    /// The linear momentum.
    pub p: Vector3<T>,
}

impl<T: Scalar> InertiaRate<T> {
    /// Zero.
    #[inline(always)]
    pub fn zero() -> Self {
        InertiaRate {
            s: Matrix3::zeros(),
            p: Vector3::zeros(),
        }
    }

    /// `Ydot` of inertia `y` moving with twist `v`.
    #[inline(always)]
    pub fn new(y: &Inertia<T>, v: &Motion<T>) -> Self {
        let (w, u, h, i) = (&v.ang, &v.lin, &y.h, &y.i);
        let c0 = cross(w, &Vector3::new(i.m11, i.m21, i.m31));
        let c1 = cross(w, &Vector3::new(i.m12, i.m22, i.m32));
        let c2 = cross(w, &Vector3::new(i.m13, i.m23, i.m33));
        let uh = dot(u, h);
        let d = uh + uh;
        let xx = c0.x + c0.x - (h.x * u.x + u.x * h.x) + d;
        let yy = c1.y + c1.y - (h.y * u.y + u.y * h.y) + d;
        let zz = c2.z + c2.z - (h.z * u.z + u.z * h.z) + d;
        let xy = c1.x + c0.y - (h.x * u.y + u.x * h.y);
        let xz = c2.x + c0.z - (h.x * u.z + u.x * h.z);
        let yz = c2.y + c1.z - (h.y * u.z + u.y * h.z);
        let p = *u * y.mass + cross(w, h);
        InertiaRate {
            s: Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz),
            p,
        }
    }

    /// `Ydot x`.
    #[inline(always)]
    pub fn apply(&self, x: &Motion<T>) -> Force<T> {
        Force {
            ang: mat_vec(&self.s, &x.ang) + cross(&self.p, &x.lin),
            lin: cross(&x.ang, &self.p),
        }
    }
}

/// `Mdot(q, qd) = sum_k dM/dq_k qd_k`, the time derivative of the CRBA expression
/// `M_ji = J_j' Ic_i J_i` (root frame): with `dJ_i = v_i x J_i` and the subtree inertia rate
/// `dIc_i = sum_k (v_k x* Y_k - Y_k v_k x)`,
/// `Mdot_ji = dJ_j' (Ic_i J_i) + J_j' (dIc_i J_i + Ic_i dJ_i)`.
/// Results: `Mdot` in `data.mdot` and, as a by-product, `M(q)` in `data.m`.
pub fn mass_matrix_derivative<'a, T: Scalar>(
    model: &Model<T>,
    data: &'a mut Data<T>,
    q: &[T],
    qd: &[T],
) -> &'a DMatrix<T> {
    let n = model.dof();
    check_len("qd", qd, n);
    forward_kinematics(model, data, q);
    for i in 0..n {
        let x = data.o_x[i];
        let ji = model.joints[i].subspace_in(&x);
        let vi = match model.parents[i] {
            Some(p) => data.v[p] + ji.scale(qd[i]),
            None => ji.scale(qd[i]),
        };
        let y = x.act_inertia(&model.inertias[i]);
        data.v[i] = vi;
        data.j[i] = ji;
        data.dj[i] = vi.cross_motion(&ji);
        data.ycrb[i] = y;
        data.ydot[i] = InertiaRate::new(&y, &vi);
    }
    for i in (0..n).rev() {
        let yc = data.ycrb[i];
        let yd = data.ydot[i];
        let (ji, dji) = (data.j[i], data.dj[i]);
        let f = yc.mul_motion(&ji);
        let df = yd.apply(&ji) + yc.mul_motion(&dji);
        data.m[(i, i)] = ji.dot(&f);
        data.mdot[(i, i)] = dji.dot(&f) + ji.dot(&df);
        let mut k = model.parents[i];
        while let Some(j) = k {
            let mji = data.j[j].dot(&f);
            let dji = data.dj[j].dot(&f) + data.j[j].dot(&df);
            data.m[(j, i)] = mji;
            data.m[(i, j)] = mji;
            data.mdot[(j, i)] = dji;
            data.mdot[(i, j)] = dji;
            k = model.parents[j];
        }
        if let Some(p) = model.parents[i] {
            data.ycrb[p] += yc;
            let r = &mut data.ydot[p];
            r.s += yd.s;
            r.p += yd.p;
        }
    }
    &data.mdot
}
