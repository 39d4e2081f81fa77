//! The body-level regressor: the spatial force of one rigid body as a linear function of
//! its ten inertial parameters (Atkeson, An and Hollerbach 1986; Featherstone, RBDA
//! sec. 2.13 for the spatial inertia `I = [[Ibar, [h]x], [-[h]x, m 1]]`).
//!
//! With `theta_k = [m, hx, hy, hz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz]` (inertia `Ibar` about the
//! body frame origin) and motions `x = (x_ang, x_lin)`:
//! `I x = (Ibar x_ang + h x x_lin, m x_lin - h x x_ang)`. Every force the regressors need
//! is `I b + sum_j u_j x* (I x_j)`, whose 6 x 10 matrix has the fixed sparsity of
//! [`BodyRegressor`]: the mass column, two 3 x 3 blocks for `h`, and an angular-only 3 x 6
//! block for `Ibar`.

use crate::joint::{Axis, Joint, JointKind};
use crate::scalar::Scalar;
use crate::spatial::{Motion, cross, dot};
use nalgebra::Vector3;

/// The 6 x 10 body regressor `Y_b` with `f = Y_b theta_k` (Atkeson-An-Hollerbach form,
/// spatial-vector notation), stored by rows: `ang[r][p]` is the moment component `r` of
/// column `p` (`p` in `m, mcx, mcy, mcz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz`), `lin[r][p]` the
/// force component `r` of the first four columns (the rotational-inertia columns have no
/// force part). Row storage makes [`BodyRegressor::project`] six `axpy`s of length 10 or 4.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyRegressor<T: Scalar> {
    /// Moment rows.
    pub ang: [[T; 10]; 3],
    /// Force rows of the mass and first-moment columns.
    pub lin: [[T; 4]; 3],
}

impl<T: Scalar> BodyRegressor<T> {
    /// The regressor of `f = I x`: mass column `(0, x_lin)`, first-moment columns
    /// `(e_j x x_lin, x_ang x e_j)`, inertia columns `(L_j(x_ang), 0)` where `L(x)` holds
    /// the columns of `Ibar x` with respect to `[Ixx, Ixy, Iyy, Ixz, Iyz, Izz]`.
    #[inline(always)]
    pub fn inertia_times(x: &Motion<T>) -> Self {
        let z = T::zero();
        let (a, l) = (x.ang, x.lin);
        BodyRegressor {
            ang: [
                [z, z, l[2], -l[1], a[0], a[1], z, a[2], z, z],
                [z, -l[2], z, l[0], z, a[0], a[1], z, a[2], z],
                [z, l[1], -l[0], z, z, z, z, a[0], a[1], a[2]],
            ],
            lin: [
                [l[0], z, -a[2], a[1]],
                [l[1], a[2], z, -a[0]],
                [l[2], -a[1], a[0], z],
            ],
        }
    }

    /// Adds `u x L_j(x)` to the rotational-inertia columns (`L_j` has one or two
    /// nonzeros).
    #[inline(always)]
    fn add_cross_inertia(&mut self, u: &Vector3<T>, x: &Vector3<T>) {
        let (u0, u1, u2) = (u.x, u.y, u.z);
        let (x0, x1, x2) = (x.x, x.y, x.z);
        let (r0, r1, r2) = (u1 * x0, u2 * x0, u0 * x0);
        let (s0, s1, s2) = (u1 * x1, u2 * x1, u0 * x1);
        let (t0, t1, t2) = (u1 * x2, u2 * x2, u0 * x2);
        let a = &mut self.ang;
        // Columns xx, xy, yy, xz, yz, zz of u x L(x).
        a[1][4] += r1;
        a[2][4] -= r0;
        a[0][5] -= r1;
        a[1][5] += s1;
        a[2][5] += r2 - s0;
        a[0][6] -= s1;
        a[2][6] += s2;
        a[0][7] += r0;
        a[1][7] += t1 - r2;
        a[2][7] -= t0;
        a[0][8] += s0 - t1;
        a[1][8] -= s2;
        a[2][8] += t2;
        a[0][9] += t0;
        a[1][9] -= t2;
    }

    /// Adds the regressor of `u x* (I x)` (the spatial cross product on forces of
    /// Featherstone eq 2.32 applied to `I x`): mass column `(u_lin x x_lin, u_ang x
    /// x_lin)`; first-moment column `j`: `(u_ang x (e_j x x_lin) - u_lin x (e_j x x_ang),
    /// -u_ang x (e_j x x_ang))`, with `a x (e_j x b) = (a . b) e_j - a_j b`; inertia
    /// columns `(u_ang x L_j(x_ang), 0)`.
    #[inline(always)]
    pub fn add_cross(&mut self, u: &Motion<T>, x: &Motion<T>) {
        let (ua, ul, xa, xl) = (u.ang, u.lin, x.ang, x.lin);
        let ma = cross(&ul, &xl);
        let ml = cross(&ua, &xl);
        let d_ang = dot(&ua, &xl) - dot(&ul, &xa);
        let d_lin = dot(&ua, &xa);
        for r in 0..3 {
            self.ang[r][0] += ma[r];
            self.lin[r][0] += ml[r];
            for j in 0..3 {
                self.ang[r][1 + j] += xa[r] * ul[j] - xl[r] * ua[j];
                self.lin[r][1 + j] += xa[r] * ua[j];
            }
            self.ang[r][1 + r] += d_ang;
            self.lin[r][1 + r] -= d_lin;
        }
        self.add_cross_inertia(&ua, &xa);
    }

    /// Adds the regressor of `v x* (I v)` ([`BodyRegressor::add_cross`] with `u = x = v`,
    /// whose terms pair up: no angular mass part, antisymmetric and symmetric `h` blocks).
    #[inline(always)]
    pub fn add_cross_self(&mut self, v: &Motion<T>) {
        let (w, u) = (v.ang, v.lin);
        let ml = cross(&w, &u);
        let d = dot(&w, &w);
        // ang[r][1 + j] += w_r u_j - u_r w_j, lin[r][1 + j] += w_r w_j - d delta_rj.
        let a01 = w[0] * u[1] - u[0] * w[1];
        let a02 = w[0] * u[2] - u[0] * w[2];
        let a12 = w[1] * u[2] - u[1] * w[2];
        let (s01, s02, s12) = (w[0] * w[1], w[0] * w[2], w[1] * w[2]);
        let (a, l) = (&mut self.ang, &mut self.lin);
        for r in 0..3 {
            l[r][0] += ml[r];
        }
        a[0][2] += a01;
        a[1][1] -= a01;
        a[0][3] += a02;
        a[2][1] -= a02;
        a[1][3] += a12;
        a[2][2] -= a12;
        l[0][1] += w[0] * w[0] - d;
        l[1][2] += w[1] * w[1] - d;
        l[2][3] += w[2] * w[2] - d;
        l[0][2] += s01;
        l[1][1] += s01;
        l[0][3] += s02;
        l[2][1] += s02;
        l[1][3] += s12;
        l[2][2] += s12;
        self.add_cross_inertia(&w, &w);
    }

    /// The row `S' Y_b` for the body's own joint (`S` the motion subspace in the body
    /// frame): [`BodyRegressor::project`] of `S`, a row copy for the coordinate axes.
    #[inline(always)]
    pub fn project_own(&self, joint: &Joint<T>) -> [T; 10] {
        let r = match joint.axis {
            Axis::X => 0,
            Axis::Y => 1,
            Axis::Z => 2,
            Axis::Dir(_) => return self.project(&joint.motion(T::one())),
        };
        match joint.kind {
            JointKind::Revolute => self.ang[r],
            JointKind::Prismatic => {
                let z = T::zero();
                let l = &self.lin[r];
                [l[0], l[1], l[2], l[3], z, z, z, z, z, z]
            }
        }
    }

    /// The row `s' Y_b` for a motion `s` (a joint axis seen from this body): the
    /// contribution of this body's parameters to that joint's torque.
    #[inline(always)]
    pub fn project(&self, s: &Motion<T>) -> [T; 10] {
        let (sa, sl) = (s.ang, s.lin);
        let (a, l) = (&self.ang, &self.lin);
        let mut out = [T::zero(); 10];
        for p in 0..10 {
            out[p] = sa[0] * a[0][p] + sa[1] * a[1][p] + sa[2] * a[2][p];
        }
        for p in 0..4 {
            out[p] += sl[0] * l[0][p] + sl[1] * l[1][p] + sl[2] * l[2][p];
        }
        out
    }
}

/// The pairing `s' I x` as a linear form in the ten parameters (symmetric in `s`, `x`):
/// `[s_lin . x_lin, x_lin x s_ang + s_lin x x_ang, sym(s_ang, x_ang)]` with
/// `sym(s, x) = [s0 x0, s0 x1 + s1 x0, s1 x1, s0 x2 + s2 x0, s1 x2 + s2 x1, s2 x2]`.
#[inline(always)]
pub fn inertia_pairing<T: Scalar>(s: &Motion<T>, x: &Motion<T>) -> [T; 10] {
    let (sa, sl, xa, xl) = (&s.ang, &s.lin, &x.ang, &x.lin);
    let h = cross(xl, sa) + cross(sl, xa);
    let (a, b) = (sa, xa);
    [
        dot(sl, xl),
        h.x,
        h.y,
        h.z,
        a[0] * b[0],
        a[0] * b[1] + a[1] * b[0],
        a[1] * b[1],
        a[0] * b[2] + a[2] * b[0],
        a[1] * b[2] + a[2] * b[1],
        a[2] * b[2],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::{Force, Inertia, skew};
    use nalgebra::{Matrix3, Vector3};

    fn inertia() -> Inertia<f64> {
        let c = Vector3::new(0.1, -0.2, 0.3);
        let m = 2.5;
        let ic = Matrix3::new(0.3, 0.01, -0.02, 0.01, 0.25, 0.03, -0.02, 0.03, 0.2);
        Inertia {
            mass: m,
            h: c * m,
            i: ic - skew(&c) * skew(&c) * m,
        }
    }

    fn apply(y: &BodyRegressor<f64>, theta: &[f64; 10]) -> Force<f64> {
        let mut f = Force::zero();
        for r in 0..3 {
            f.ang[r] = (0..10).map(|p| y.ang[r][p] * theta[p]).sum();
            f.lin[r] = (0..4).map(|p| y.lin[r][p] * theta[p]).sum();
        }
        f
    }

    #[test]
    fn body_regressor_reproduces_the_forces() {
        let inertia = inertia();
        let theta = inertia.to_params();
        let x = Motion::new(Vector3::new(0.3, 0.1, -0.4), Vector3::new(1.0, 2.0, -0.5));
        let u = Motion::new(Vector3::new(-0.7, 0.2, 0.9), Vector3::new(0.4, -1.5, 0.8));
        let b = Motion::new(Vector3::new(0.5, -0.6, 0.2), Vector3::new(-0.3, 0.1, 1.2));
        let mut y = BodyRegressor::inertia_times(&b);
        y.add_cross(&u, &x);
        let mut y2 = BodyRegressor::inertia_times(&b);
        y2.add_cross_self(&u);
        let mut y3 = BodyRegressor::inertia_times(&b);
        y3.add_cross(&u, &u);
        let (f2, f3) = (apply(&y2, &theta), apply(&y3, &theta));
        assert!((f2.ang - f3.ang).norm() + (f2.lin - f3.lin).norm() < 1e-13);
        let got = apply(&y, &theta);
        let want = inertia.mul_motion(&b) + u.cross_force(&inertia.mul_motion(&x));
        assert!((got.ang - want.ang).norm() + (got.lin - want.lin).norm() < 1e-13);

        let s = Motion::new(Vector3::new(0.2, 0.8, -0.1), Vector3::new(-0.6, 0.3, 0.4));
        let row = y.project(&s);
        let direct: f64 = row.iter().zip(&theta).map(|(a, b)| a * b).sum();
        assert!((direct - s.dot(&want)).abs() < 1e-13);

        for (kind, axis) in [
            (JointKind::Revolute, Axis::X),
            (JointKind::Revolute, Axis::Z),
            (JointKind::Prismatic, Axis::Y),
            (JointKind::Revolute, Axis::Dir(Vector3::new(0.6, 0.0, 0.8))),
        ] {
            let joint = Joint {
                kind,
                axis,
                placement: crate::spatial::Transform::identity(),
            };
            assert_eq!(y.project_own(&joint), y.project(&joint.motion(1.0)));
        }
        let k = inertia_pairing(&s, &x);
        let pairing: f64 = k.iter().zip(&theta).map(|(a, b)| a * b).sum();
        assert!((pairing - s.dot(&inertia.mul_motion(&x))).abs() < 1e-13);
    }
}
