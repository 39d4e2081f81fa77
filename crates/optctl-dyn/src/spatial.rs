//! Small typed spatial algebra (Featherstone, "Rigid Body Dynamics Algorithms", ch. 2) over
//! any [`Scalar`]: motion vectors, force vectors, rigid transforms and spatial inertias.
//!
//! Conventions: a spatial vector stacks an angular part and a linear part, both expressed in
//! one frame and taken about that frame's origin. A [`Transform`] `X = (rot, trans)` is the
//! pose of a frame `b` in a frame `a`: a point with coordinates `p_b` in `b` has
//! coordinates `p_a = rot * p_b + trans` in `a`. `X.act_*` maps quantities from `b` to `a`,
//! `X.inv_act_*` from `a` to `b`.

use crate::scalar::Scalar;
use nalgebra::{Matrix3, Vector3};

/// `a x b` on fixed-size vectors, written out so it inlines to six products.
#[inline(always)]
pub fn cross<T: Scalar>(a: &Vector3<T>, b: &Vector3<T>) -> Vector3<T> {
    Vector3::new(
        a.y * b.z - a.z * b.y,
        a.z * b.x - a.x * b.z,
        a.x * b.y - a.y * b.x,
    )
}

/// `a . b`.
#[inline(always)]
pub fn dot<T: Scalar>(a: &Vector3<T>, b: &Vector3<T>) -> T {
    a.x * b.x + a.y * b.y + a.z * b.z
}

/// `R v`.
#[inline(always)]
pub fn mat_vec<T: Scalar>(r: &Matrix3<T>, v: &Vector3<T>) -> Vector3<T> {
    Vector3::new(
        r.m11 * v.x + r.m12 * v.y + r.m13 * v.z,
        r.m21 * v.x + r.m22 * v.y + r.m23 * v.z,
        r.m31 * v.x + r.m32 * v.y + r.m33 * v.z,
    )
}

/// `R' v`.
#[inline(always)]
pub fn mat_tr_vec<T: Scalar>(r: &Matrix3<T>, v: &Vector3<T>) -> Vector3<T> {
    Vector3::new(
        r.m11 * v.x + r.m21 * v.y + r.m31 * v.z,
        r.m12 * v.x + r.m22 * v.y + r.m32 * v.z,
        r.m13 * v.x + r.m23 * v.y + r.m33 * v.z,
    )
}

/// `A B` for 3 x 3 matrices, written out.
#[inline(always)]
pub fn mat_mul<T: Scalar>(a: &Matrix3<T>, b: &Matrix3<T>) -> Matrix3<T> {
    let c0 = mat_vec(a, &Vector3::new(b.m11, b.m21, b.m31));
    let c1 = mat_vec(a, &Vector3::new(b.m12, b.m22, b.m32));
    let c2 = mat_vec(a, &Vector3::new(b.m13, b.m23, b.m33));
    Matrix3::new(c0.x, c1.x, c2.x, c0.y, c1.y, c2.y, c0.z, c1.z, c2.z)
}

/// `R S R'` for a symmetric `S`; the result is exactly symmetric.
///
/// With `S = s33 1 + U + U'`, `U` upper triangular with half the diagonal of `S - s33 1`
/// and a zero last row, `R U R' = r1 w1' + r2 w2'` where `r_k` are the first two columns of
/// `R` and `w_k = R u_k` (`u_k` the rows of `U`), so
/// `R S R' = s33 1 + r1 w1' + w1 r1' + r2 w2' + w2 r2'` (33 products instead of 45).
#[inline(always)]
pub fn rotate_symmetric<T: Scalar>(r: &Matrix3<T>, s: &Matrix3<T>) -> Matrix3<T> {
    let half = T::from_f64(0.5);
    let s33 = s.m33;
    let u1 = Vector3::new((s.m11 - s33) * half, s.m12, s.m13);
    let u2 = Vector3::new(T::zero(), (s.m22 - s33) * half, s.m23);
    let w1 = mat_vec(r, &u1);
    let w2 = Vector3::new(
        r.m12 * u2.y + r.m13 * u2.z,
        r.m22 * u2.y + r.m23 * u2.z,
        r.m32 * u2.y + r.m33 * u2.z,
    );
    let (a1, a2) = (
        Vector3::new(r.m11, r.m21, r.m31),
        Vector3::new(r.m12, r.m22, r.m32),
    );
    let d = |i: usize| {
        let x = a1[i] * w1[i] + a2[i] * w2[i];
        x + x + s33
    };
    let o = |i: usize, j: usize| a1[i] * w1[j] + w1[i] * a1[j] + (a2[i] * w2[j] + w2[i] * a2[j]);
    let (xx, yy, zz) = (d(0), d(1), d(2));
    let (xy, xz, yz) = (o(0, 1), o(0, 2), o(1, 2));
    Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz)
}

/// A spatial motion vector (twist or spatial acceleration): angular part `ang`, linear part
/// `lin` (velocity of the point at the frame origin).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion<T: Scalar> {
    /// Angular velocity (or acceleration).
    pub ang: Vector3<T>,
    /// Linear velocity (or acceleration) of the frame origin.
    pub lin: Vector3<T>,
}

/// A spatial force vector (wrench): moment `ang` about the frame origin, force `lin`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Force<T: Scalar> {
    /// Moment about the frame origin.
    pub ang: Vector3<T>,
    /// Force.
    pub lin: Vector3<T>,
}

/// The vector-space operations Motion and Force share: construction, zero, scaling and
/// component-wise `+`, `+=`, `-` (one definition for both spatial vector types).
macro_rules! spatial_vector_ops {
    ($ty:ident, $what:literal) => {
        impl<T: Scalar> $ty<T> {
            /// `(ang, lin)`.
            #[inline(always)]
            pub fn new(ang: Vector3<T>, lin: Vector3<T>) -> Self {
                Self { ang, lin }
            }
            #[doc = concat!("The zero ", $what, ".")]
            #[inline(always)]
            pub fn zero() -> Self {
                Self {
                    ang: Vector3::zeros(),
                    lin: Vector3::zeros(),
                }
            }
            /// `s * self`.
            #[inline(always)]
            pub fn scale(&self, s: T) -> Self {
                Self {
                    ang: self.ang * s,
                    lin: self.lin * s,
                }
            }
        }

        impl<T: Scalar> std::ops::Add for $ty<T> {
            type Output = $ty<T>;
            #[inline(always)]
            fn add(self, o: $ty<T>) -> $ty<T> {
                $ty {
                    ang: self.ang + o.ang,
                    lin: self.lin + o.lin,
                }
            }
        }

        impl<T: Scalar> std::ops::AddAssign for $ty<T> {
            #[inline(always)]
            fn add_assign(&mut self, o: $ty<T>) {
                self.ang += o.ang;
                self.lin += o.lin;
            }
        }

        impl<T: Scalar> std::ops::Sub for $ty<T> {
            type Output = $ty<T>;
            #[inline(always)]
            fn sub(self, o: $ty<T>) -> $ty<T> {
                $ty {
                    ang: self.ang - o.ang,
                    lin: self.lin - o.lin,
                }
            }
        }
    };
}

spatial_vector_ops!(Motion, "motion");
spatial_vector_ops!(Force, "force");

impl<T: Scalar> Motion<T> {
    /// Spatial cross product on motions, `self x m` (Featherstone eq 2.31).
    #[inline(always)]
    pub fn cross_motion(&self, m: &Motion<T>) -> Motion<T> {
        Motion {
            ang: cross(&self.ang, &m.ang),
            lin: cross(&self.ang, &m.lin) + cross(&self.lin, &m.ang),
        }
    }
    /// Spatial cross product on forces, `self x* f` (Featherstone eq 2.32).
    #[inline(always)]
    pub fn cross_force(&self, f: &Force<T>) -> Force<T> {
        Force {
            ang: cross(&self.ang, &f.ang) + cross(&self.lin, &f.lin),
            lin: cross(&self.ang, &f.lin),
        }
    }
    /// The pairing `m . f` (power).
    #[inline(always)]
    pub fn dot(&self, f: &Force<T>) -> T {
        dot(&self.ang, &f.ang) + dot(&self.lin, &f.lin)
    }
}

/// A rigid transform: the pose `(rot, trans)` of a frame `b` in a frame `a`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform<T: Scalar> {
    /// Rotation from `b` coordinates to `a` coordinates.
    pub rot: Matrix3<T>,
    /// Origin of `b` in `a` coordinates.
    pub trans: Vector3<T>,
}

impl<T: Scalar> Transform<T> {
    /// The identity.
    #[inline(always)]
    pub fn identity() -> Self {
        Self {
            rot: Matrix3::identity(),
            trans: Vector3::zeros(),
        }
    }
    /// `(rot, trans)`.
    #[inline(always)]
    pub fn new(rot: Matrix3<T>, trans: Vector3<T>) -> Self {
        Self { rot, trans }
    }
    /// Composition `aXc = aXb * bXc`.
    #[inline(always)]
    pub fn compose(&self, other: &Transform<T>) -> Transform<T> {
        Transform {
            rot: mat_mul(&self.rot, &other.rot),
            trans: mat_vec(&self.rot, &other.trans) + self.trans,
        }
    }
    /// A point of `b` in `a` coordinates.
    #[inline(always)]
    pub fn act_point(&self, p: &Vector3<T>) -> Vector3<T> {
        mat_vec(&self.rot, p) + self.trans
    }
    /// A motion from `b` to `a` coordinates.
    #[inline(always)]
    pub fn act_motion(&self, m: &Motion<T>) -> Motion<T> {
        let ang = mat_vec(&self.rot, &m.ang);
        let lin = mat_vec(&self.rot, &m.lin) + cross(&self.trans, &ang);
        Motion { ang, lin }
    }
    /// A motion from `a` to `b` coordinates.
    #[inline(always)]
    pub fn inv_act_motion(&self, m: &Motion<T>) -> Motion<T> {
        Motion {
            ang: mat_tr_vec(&self.rot, &m.ang),
            lin: mat_tr_vec(&self.rot, &(m.lin - cross(&self.trans, &m.ang))),
        }
    }
    /// A force from `b` to `a` coordinates.
    #[inline(always)]
    pub fn act_force(&self, f: &Force<T>) -> Force<T> {
        let lin = mat_vec(&self.rot, &f.lin);
        let ang = mat_vec(&self.rot, &f.ang) + cross(&self.trans, &lin);
        Force { ang, lin }
    }
    /// A force from `a` to `b` coordinates.
    #[inline(always)]
    pub fn inv_act_force(&self, f: &Force<T>) -> Force<T> {
        Force {
            ang: mat_tr_vec(&self.rot, &(f.ang - cross(&self.trans, &f.lin))),
            lin: mat_tr_vec(&self.rot, &f.lin),
        }
    }
    /// A spatial inertia from `b` to `a` coordinates (parallel-axis theorem):
    /// `m' = m`, `h' = R h + m t`, `I' = R I R' + 2 (u.t) 1 - (t u' + u t')` with
    /// `u = R h + m t / 2`.
    #[inline(always)]
    pub fn act_inertia(&self, inertia: &Inertia<T>) -> Inertia<T> {
        let t = &self.trans;
        let r = mat_vec(&self.rot, &inertia.h);
        let mt = *t * inertia.mass;
        let h = r + mt;
        let u = r + mt * T::from_f64(0.5);
        let rir = rotate_symmetric(&self.rot, &inertia.i);
        let d = dot(&u, t);
        let d2 = d + d;
        let xx = rir.m11 + d2 - (t.x * u.x + t.x * u.x);
        let yy = rir.m22 + d2 - (t.y * u.y + t.y * u.y);
        let zz = rir.m33 + d2 - (t.z * u.z + t.z * u.z);
        let xy = rir.m12 - (t.x * u.y + u.x * t.y);
        let xz = rir.m13 - (t.x * u.z + u.x * t.z);
        let yz = rir.m23 - (t.y * u.z + u.y * t.z);
        Inertia {
            mass: inertia.mass,
            h,
            i: Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz),
        }
    }
}

/// A spatial inertia in the ten-parameter form that is linear in the inertial parameters:
/// mass `m`, first moment `h = m c` (c: centre of mass) and rotational inertia `i` about the
/// frame origin (`i = I_c - m [c]x^2`), all in the frame's coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertia<T: Scalar> {
    /// Mass m.
    pub mass: T,
    /// First moment of mass `m c`.
    pub h: Vector3<T>,
    /// Rotational inertia about the frame origin (symmetric).
    pub i: Matrix3<T>,
}

impl<T: Scalar> Inertia<T> {
    /// The zero inertia (massless body).
    #[inline(always)]
    pub fn zero() -> Self {
        Self {
            mass: T::zero(),
            h: Vector3::zeros(),
            i: Matrix3::zeros(),
        }
    }
    /// From the ten parameters `[m, m cx, m cy, m cz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz]`
    /// (inertia about the frame origin).
    pub fn from_params(p: &[T; 10]) -> Self {
        Self {
            mass: p[0],
            h: Vector3::new(p[1], p[2], p[3]),
            i: Matrix3::new(p[4], p[5], p[7], p[5], p[6], p[8], p[7], p[8], p[9]),
        }
    }
    /// The ten parameters `[m, m cx, m cy, m cz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz]`.
    pub fn to_params(&self) -> [T; 10] {
        let i = &self.i;
        [
            self.mass, self.h.x, self.h.y, self.h.z, i.m11, i.m12, i.m22, i.m13, i.m23, i.m33,
        ]
    }
    /// `I v`: the momentum of a body with this inertia moving with twist `v`:
    /// `(i w + h x v, m v - h x w)`.
    #[inline(always)]
    pub fn mul_motion(&self, v: &Motion<T>) -> Force<T> {
        Force {
            ang: mat_vec(&self.i, &v.ang) + cross(&self.h, &v.lin),
            lin: v.lin * self.mass - cross(&self.h, &v.ang),
        }
    }
}

impl<T: Scalar> Inertia<T> {
    /// The rate `Ydot = v x* Y - Y v x` of this (root-frame) inertia moving with twist `v`
    /// (Pinocchio's `Inertia::variation`; Featherstone RBDA eq 2.68 for a moving body).
    /// With `Y = (m, h, I)` and `v = (w, u)`:
    /// `Ydot (x_ang, x_lin) = (s x_ang + p x x_lin, x_ang x p)`, where
    /// `s = [w]x I - I [w]x - [u]x [h]x - [h]x [u]x` (symmetric) and `p = m u + w x h` is
    /// the linear momentum. `[w]x I - I [w]x = A + A'` for `A = [w]x I` (columns
    /// `w x I_col`), and `[u]x [h]x + [h]x [u]x = h u' + u h' - 2 (u.h) 1`.
    #[inline(always)]
    pub fn variation(&self, v: &Motion<T>) -> InertiaRate<T> {
        let (w, u, h, i) = (&v.ang, &v.lin, &self.h, &self.i);
        let c0 = cross(w, &Vector3::new(i.m11, i.m21, i.m31));
        let c1 = cross(w, &Vector3::new(i.m12, i.m22, i.m32));
        let c2 = cross(w, &Vector3::new(i.m13, i.m23, i.m33));
        let uh = dot(u, h);
        let d = uh + uh;
        let xx = (c0.x + c0.x) + (d - (h.x * u.x + u.x * h.x));
        let yy = (c1.y + c1.y) + (d - (h.y * u.y + u.y * h.y));
        let zz = (c2.z + c2.z) + (d - (h.z * u.z + u.z * h.z));
        let xy = c1.x + c0.y - (h.x * u.y + u.x * h.y);
        let xz = c2.x + c0.z - (h.x * u.z + u.x * h.z);
        let yz = c2.y + c1.z - (h.y * u.z + u.y * h.z);
        InertiaRate {
            s: Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz),
            p: *u * self.mass + cross(w, h),
        }
    }
}

/// The rate `Ydot = v x* Y - Y v x` of a spatial inertia (see [`Inertia::variation`]),
/// stored as its symmetric angular block `s` and the linear momentum `p`:
/// `Ydot (x_ang, x_lin) = (s x_ang + p x x_lin, x_ang x p)`. Rates of the bodies of a
/// subtree add up to the rate of its composite inertia.
#[derive(Clone, Copy, Debug, PartialEq)]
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

    /// `Ydot x`.
    #[inline(always)]
    pub fn apply(&self, x: &Motion<T>) -> Force<T> {
        Force {
            ang: mat_vec(&self.s, &x.ang) + cross(&self.p, &x.lin),
            lin: cross(&x.ang, &self.p),
        }
    }

    /// The Coriolis factor `B = 1/2 (Ydot + [. x* (Y v)])` of the body, given its angular
    /// momentum `l` (the angular part of `Y v`); see [`CoriolisFactor`].
    #[inline(always)]
    pub fn coriolis_factor(&self, l: &Vector3<T>) -> CoriolisFactor<T> {
        let half = T::from_f64(0.5);
        let s = &self.s;
        let (lx, ly, lz) = (l.x * half, l.y * half, l.z * half);
        let (xx, yy, zz) = (s.m11 * half, s.m22 * half, s.m33 * half);
        let (xy, xz, yz) = (s.m12 * half, s.m13 * half, s.m23 * half);
        // 1/2 s - 1/2 [l]x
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
        CoriolisFactor { aa, p: self.p }
    }
}

impl<T: Scalar> std::ops::AddAssign for InertiaRate<T> {
    #[inline(always)]
    fn add_assign(&mut self, o: InertiaRate<T>) {
        self.s += o.s;
        self.p += o.p;
    }
}

/// The body-level Coriolis factor `B(Y, v)` with
/// `B x = 1/2 [v x* (Y x) - Y (v x x) + x x* (Y v)] = 1/2 (Ydot x + x x* (Y v))` for a
/// rigid body of inertia `Y` moving with twist `v` (root frame; Pinocchio's
/// `computeCoriolisMatrix`). Its linear-input columns vanish and its (linear out, angular
/// in) block is `-[p]x` with `p` the linear momentum, so it is stored as the angular block
/// `aa = 1/2 (s - [l]x)` (`s` of [`InertiaRate`], `l` the angular momentum) and `p`:
/// `B (x_ang, x_lin) = (aa x_ang, x_ang x p)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CoriolisFactor<T: Scalar> {
    /// The (angular out, angular in) block.
    pub aa: Matrix3<T>,
    /// The linear momentum `p`.
    pub p: Vector3<T>,
}

impl<T: Scalar> CoriolisFactor<T> {
    /// The zero factor.
    #[inline(always)]
    pub fn zero() -> Self {
        CoriolisFactor {
            aa: Matrix3::zeros(),
            p: Vector3::zeros(),
        }
    }

    /// `B(Y, v)` from the rate [`Inertia::variation`] and the angular momentum of `Y v`.
    #[inline(always)]
    pub fn new(y: &Inertia<T>, v: &Motion<T>) -> Self {
        let l = mat_vec(&y.i, &v.ang) + cross(&y.h, &v.lin);
        y.variation(v).coriolis_factor(&l)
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

impl<T: Scalar> std::ops::AddAssign for CoriolisFactor<T> {
    #[inline(always)]
    fn add_assign(&mut self, o: CoriolisFactor<T>) {
        self.aa += o.aa;
        self.p += o.p;
    }
}

impl<T: Scalar> std::ops::Add for Inertia<T> {
    type Output = Inertia<T>;
    #[inline(always)]
    fn add(self, o: Inertia<T>) -> Inertia<T> {
        Inertia {
            mass: self.mass + o.mass,
            h: self.h + o.h,
            i: self.i + o.i,
        }
    }
}

/// The difference of two inertias in one frame: the inertia whose products with a motion
/// are the differences of theirs (the operations are linear in the ten parameters).
impl<T: Scalar> std::ops::Sub for Inertia<T> {
    type Output = Inertia<T>;
    #[inline(always)]
    fn sub(self, o: Inertia<T>) -> Inertia<T> {
        Inertia {
            mass: self.mass - o.mass,
            h: self.h - o.h,
            i: self.i - o.i,
        }
    }
}

impl<T: Scalar> std::ops::AddAssign for Inertia<T> {
    #[inline(always)]
    fn add_assign(&mut self, o: Inertia<T>) {
        self.mass += o.mass;
        self.h += o.h;
        self.i += o.i;
    }
}

/// Rotation matrix of URDF roll-pitch-yaw angles: `Rz(yaw) Ry(pitch) Rx(roll)`.
pub fn rpy_to_matrix(rpy: [f64; 3]) -> Matrix3<f64> {
    let (sr, cr) = rpy[0].sin_cos();
    let (sp, cp) = rpy[1].sin_cos();
    let (sy, cy) = rpy[2].sin_cos();
    Matrix3::new(
        cy * cp,
        cy * sp * sr - sy * cr,
        cy * sp * cr + sy * sr,
        sy * cp,
        sy * sp * sr + cy * cr,
        sy * sp * cr - cy * sr,
        -sp,
        cp * sr,
        cp * cr,
    )
}

/// The skew matrix `[a]x` with `[a]x b = a x b`.
pub fn skew<T: Scalar>(a: &Vector3<T>) -> Matrix3<T> {
    let z = T::zero();
    Matrix3::new(z, -a.z, a.y, a.z, z, -a.x, -a.y, a.x, z)
}
