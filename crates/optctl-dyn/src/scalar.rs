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
