//! One-degree-of-freedom joint models: revolute (also URDF `continuous`) and prismatic about
//! a unit axis, with the axis-aligned cases specialised so that the hot paths skip the
//! products with structural zeros.
//!
//! A joint connects the frame of its parent body `p` to the frame of its own body `i`:
//! `pXi(q) = placement * XJ(q)`, where `placement` is the URDF joint `<origin>` (composed
//! with any fixed joints in between) and `XJ(q)` rotates about (or translates along) the
//! axis. The motion subspace in the body frame is `S = (axis, 0)` (revolute) or
//! `S = (0, axis)` (prismatic), so the joint twist is `vJ = S qd`.

use crate::scalar::Scalar;
use crate::spatial::{Force, Inertia, Motion, Transform, mat_vec};
use nalgebra::{Matrix3, Vector3};

/// Revolute or prismatic.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis by `q` radians (URDF `revolute` and `continuous`).
    Revolute,
    /// Translation along the axis by `q` metres (URDF `prismatic`).
    Prismatic,
}

/// A unit joint axis in the joint frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Axis<T: Scalar> {
    /// `+x`.
    X,
    /// `+y`.
    Y,
    /// `+z`.
    Z,
    /// Any other unit vector.
    Dir(Vector3<T>),
}

impl<T: Scalar> Axis<T> {
    /// The axis as a vector.
    #[inline(always)]
    pub fn vector(&self) -> Vector3<T> {
        let (z, o) = (T::zero(), T::one());
        match self {
            Axis::X => Vector3::new(o, z, z),
            Axis::Y => Vector3::new(z, o, z),
            Axis::Z => Vector3::new(z, z, o),
            Axis::Dir(a) => *a,
        }
    }
    /// `axis . v`.
    #[inline(always)]
    pub fn dot(&self, v: &Vector3<T>) -> T {
        match self {
            Axis::X => v.x,
            Axis::Y => v.y,
            Axis::Z => v.z,
            Axis::Dir(a) => a.x * v.x + a.y * v.y + a.z * v.z,
        }
    }
    /// `axis * s`.
    #[inline(always)]
    pub fn scaled(&self, s: T) -> Vector3<T> {
        let z = T::zero();
        match self {
            Axis::X => Vector3::new(s, z, z),
            Axis::Y => Vector3::new(z, s, z),
            Axis::Z => Vector3::new(z, z, s),
            Axis::Dir(a) => *a * s,
        }
    }
    /// `v x (axis * s)`.
    #[inline(always)]
    pub fn cross_from(&self, v: &Vector3<T>, s: T) -> Vector3<T> {
        let z = T::zero();
        match self {
            Axis::X => Vector3::new(z, v.z * s, -(v.y * s)),
            Axis::Y => Vector3::new(-(v.z * s), z, v.x * s),
            Axis::Z => Vector3::new(v.y * s, -(v.x * s), z),
            Axis::Dir(a) => {
                let b = *a * s;
                Vector3::new(
                    v.y * b.z - v.z * b.y,
                    v.z * b.x - v.x * b.z,
                    v.x * b.y - v.y * b.x,
                )
            }
        }
    }
    /// `R * axis` (the axis in the coordinates of the frame `R` maps to).
    #[inline(always)]
    pub fn rotated_by(&self, r: &Matrix3<T>) -> Vector3<T> {
        match self {
            Axis::X => Vector3::new(r.m11, r.m21, r.m31),
            Axis::Y => Vector3::new(r.m12, r.m22, r.m32),
            Axis::Z => Vector3::new(r.m13, r.m23, r.m33),
            Axis::Dir(a) => mat_vec(r, a),
        }
    }
    /// `R0 * Rot(axis, angle)` given `sin(angle)` and `cos(angle)`.
    #[inline(always)]
    pub fn rotate_after(&self, r0: &Matrix3<T>, s: T, c: T) -> Matrix3<T> {
        let col = |j: usize| Vector3::new(r0[(0, j)], r0[(1, j)], r0[(2, j)]);
        let (c0, c1, c2) = (col(0), col(1), col(2));
        let (n0, n1, n2) = match self {
            Axis::X => (c0, c1 * c + c2 * s, c2 * c - c1 * s),
            Axis::Y => (c0 * c - c2 * s, c1, c0 * s + c2 * c),
            Axis::Z => (c0 * c + c1 * s, c1 * c - c0 * s, c2),
            Axis::Dir(a) => {
                // Rodrigues: R = c 1 + s [a]x + (1 - c) a a'.
                let t = T::one() - c;
                let (x, y, z) = (a.x, a.y, a.z);
                let r = Matrix3::new(
                    c + t * x * x,
                    t * x * y - s * z,
                    t * x * z + s * y,
                    t * x * y + s * z,
                    c + t * y * y,
                    t * y * z - s * x,
                    t * x * z - s * y,
                    t * y * z + s * x,
                    c + t * z * z,
                );
                let m = crate::spatial::mat_mul(r0, &r);
                return m;
            }
        };
        Matrix3::new(n0.x, n1.x, n2.x, n0.y, n1.y, n2.y, n0.z, n1.z, n2.z)
    }
}

/// A moving joint: kind, unit axis (joint frame) and constant placement in the parent body
/// frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Joint<T: Scalar> {
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Unit axis in the joint (= body) frame.
    pub axis: Axis<T>,
    /// Pose of the joint frame at `q = 0` in the parent body frame.
    pub placement: Transform<T>,
}

impl<T: Scalar> Joint<T> {
    /// `pXi(q) = placement * XJ(q)`: the pose of the body frame in the parent body frame.
    #[inline(always)]
    pub fn transform(&self, q: T) -> Transform<T> {
        let (s, c) = match self.kind {
            JointKind::Revolute => crate::trig::sin_cos(q),
            JointKind::Prismatic => (T::zero(), T::one()),
        };
        self.transform_sc(q, s, c)
    }

    /// [`Joint::transform`] given `sin q` and `cos q` (used by revolute joints only).
    #[inline(always)]
    pub fn transform_sc(&self, q: T, s: T, c: T) -> Transform<T> {
        let p = &self.placement;
        match self.kind {
            JointKind::Revolute => Transform {
                rot: self.axis.rotate_after(&p.rot, s, c),
                trans: p.trans,
            },
            JointKind::Prismatic => {
                let d = self.axis.rotated_by(&p.rot) * q;
                Transform {
                    rot: p.rot,
                    trans: p.trans + d,
                }
            }
        }
    }
    /// `S s`: the joint motion subspace times a scalar, in the body frame.
    #[inline(always)]
    pub fn motion(&self, s: T) -> Motion<T> {
        match self.kind {
            JointKind::Revolute => Motion {
                ang: self.axis.scaled(s),
                lin: Vector3::zeros(),
            },
            JointKind::Prismatic => Motion {
                ang: Vector3::zeros(),
                lin: self.axis.scaled(s),
            },
        }
    }
    /// `v x (S s)` for a body twist `v`.
    #[inline(always)]
    pub fn cross_motion(&self, v: &Motion<T>, s: T) -> Motion<T> {
        match self.kind {
            JointKind::Revolute => Motion {
                ang: self.axis.cross_from(&v.ang, s),
                lin: self.axis.cross_from(&v.lin, s),
            },
            JointKind::Prismatic => Motion {
                ang: Vector3::zeros(),
                lin: self.axis.cross_from(&v.ang, s),
            },
        }
    }
    /// `I S`: a body-frame inertia times the motion subspace, `(I a, a x h)` (revolute) or
    /// `(h x a, m a)` (prismatic).
    #[inline(always)]
    pub fn inertia_times_subspace(&self, inertia: &Inertia<T>) -> Force<T> {
        match self.kind {
            JointKind::Revolute => Force {
                ang: self.axis.rotated_by(&inertia.i),
                lin: -self.axis.cross_from(&inertia.h, T::one()),
            },
            JointKind::Prismatic => Force {
                ang: self.axis.cross_from(&inertia.h, T::one()),
                lin: self.axis.scaled(inertia.mass),
            },
        }
    }
    /// `S' f`: the joint's component of a body-frame force.
    #[inline(always)]
    pub fn project(&self, f: &Force<T>) -> T {
        match self.kind {
            JointKind::Revolute => self.axis.dot(&f.ang),
            JointKind::Prismatic => self.axis.dot(&f.lin),
        }
    }
    /// `X S`: the motion subspace expressed in the frame of a pose `x` of the body frame.
    #[inline(always)]
    pub fn subspace_in(&self, x: &Transform<T>) -> Motion<T> {
        let a = self.axis.rotated_by(&x.rot);
        match self.kind {
            JointKind::Revolute => Motion {
                lin: crate::spatial::cross(&x.trans, &a),
                ang: a,
            },
            JointKind::Prismatic => Motion {
                ang: Vector3::zeros(),
                lin: a,
            },
        }
    }
}

impl Joint<f64> {
    /// The same joint over another scalar type.
    pub fn cast<U: Scalar>(&self) -> Joint<U> {
        let c = U::from_f64;
        let v = |a: &Vector3<f64>| Vector3::new(c(a.x), c(a.y), c(a.z));
        Joint {
            kind: self.kind,
            axis: match &self.axis {
                Axis::X => Axis::X,
                Axis::Y => Axis::Y,
                Axis::Z => Axis::Z,
                Axis::Dir(a) => Axis::Dir(v(a)),
            },
            placement: Transform {
                rot: self.placement.rot.map(c),
                trans: v(&self.placement.trans),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::rpy_to_matrix;

    #[test]
    fn specialised_axes_match_rodrigues() {
        let r0 = rpy_to_matrix([0.3, -0.2, 0.9]);
        let (s, c) = 0.7f64.sin_cos();
        for (ax, v) in [
            (Axis::X, Vector3::new(1.0, 0.0, 0.0)),
            (Axis::Y, Vector3::new(0.0, 1.0, 0.0)),
            (Axis::Z, Vector3::new(0.0, 0.0, 1.0)),
        ] {
            let a = ax.rotate_after(&r0, s, c);
            let b = Axis::Dir(v).rotate_after(&r0, s, c);
            assert!((a - b).norm() < 1e-15);
            let w = Vector3::new(0.3, -1.2, 0.5);
            assert!((ax.cross_from(&w, 0.8) - w.cross(&(v * 0.8))).norm() < 1e-15);
        }
    }
}
