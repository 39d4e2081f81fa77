//! The scalar abstraction the generic algorithms (RNEA and everything built on it) are
//! written over, so one copy of each algorithm serves `f64`, forward-mode dual numbers
//! (for `Mdot` and derivatives) and the symbolic expression type (symbolic regressors and
//! code generation).

use nalgebra::{ClosedAddAssign, ClosedMulAssign, ClosedSubAssign};
use std::fmt::Debug;
use std::ops::{Div, Neg};

/// A real scalar usable in nalgebra fixed-size spatial algebra (`Vector3<T>`,
/// `Matrix3<T>`, products, cross products) with the few transcendental functions the
/// joint models need.
pub trait Scalar:
    nalgebra::Scalar
    + Copy
    + Debug
    + num_traits::Zero
    + num_traits::One
    + ClosedAddAssign
    + ClosedSubAssign
    + ClosedMulAssign
    + Neg<Output = Self>
    + Div<Output = Self>
{
    /// The constant `x`.
    fn from_f64(x: f64) -> Self;
    /// sin(self).
    fn sin(self) -> Self;
    /// cos(self).
    fn cos(self) -> Self;
    /// `(sin self, cos self)` together. The default evaluates the two functions; `f64`
    /// overrides it with the branch-free kernel of [`crate::trig`].
    #[inline(always)]
    fn sin_and_cos(self) -> (Self, Self) {
        (self.sin(), self.cos())
    }
    /// Fills `sin[i]`, `cos[i]` with the sine and cosine of `q[i]` for the indices with
    /// `needed(i)` (the revolute joints), over the common length of the slices. The
    /// default evaluates only those; `f64` overrides it with one pass of the kernel of
    /// [`crate::trig`] over every index (cheaper than branching, and it vectorizes).
    #[inline(always)]
    fn sin_cos_slice(
        q: &[Self],
        sin: &mut [Self],
        cos: &mut [Self],
        needed: impl Fn(usize) -> bool,
    ) {
        let n = q.len().min(sin.len()).min(cos.len());
        for i in 0..n {
            if needed(i) {
                sin[i] = q[i].sin();
                cos[i] = q[i].cos();
            }
        }
    }
}

impl Scalar for f64 {
    #[inline(always)]
    fn from_f64(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn sin(self) -> Self {
        f64::sin(self)
    }
    #[inline(always)]
    fn cos(self) -> Self {
        f64::cos(self)
    }
    #[inline(always)]
    fn sin_and_cos(self) -> (Self, Self) {
        crate::trig::sin_cos_f64(self)
    }
    #[inline(always)]
    fn sin_cos_slice(q: &[f64], sin: &mut [f64], cos: &mut [f64], _needed: impl Fn(usize) -> bool) {
        crate::trig::sin_cos_into(q, sin, cos);
    }
}

#[cfg(test)]
mod tests {
    use super::Scalar;
    use nalgebra::{Matrix3, Vector3};

    fn rotate_z<T: Scalar>(angle: T, v: Vector3<T>) -> Vector3<T> {
        let (s, c) = (angle.sin(), angle.cos());
        let z = T::from_f64(0.0);
        let o = T::from_f64(1.0);
        let r = Matrix3::new(c, -s, z, s, c, z, z, z, o);
        r * v
    }

    #[test]
    fn f64_scalar_drives_fixed_size_algebra() {
        let v = rotate_z(std::f64::consts::FRAC_PI_2, Vector3::new(1.0, 0.0, 0.0));
        assert!((v - Vector3::new(0.0, 1.0, 0.0)).norm() < 1e-15);
        let w = v.cross(&Vector3::new(0.0, 0.0, 1.0));
        assert!((w - Vector3::new(1.0, 0.0, 0.0)).norm() < 1e-15);
    }
}
