//! Forward-mode dual numbers `re + eps * du` (`eps^2 = 0`): running an algorithm on
//! `q + eps * qd` yields its directional derivative along `qd` in the `du` parts, e.g.
//! `crba(q + eps qd) = M(q) + eps Mdot(q, qd)`. Generic over the inner scalar, so duals of
//! duals give second derivatives.

use crate::scalar::Scalar;
use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

/// A dual number `re + eps * du`.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Dual<T: Scalar = f64> {
    /// Real part.
    pub re: T,
    /// Infinitesimal (derivative) part.
    pub du: T,
}

impl<T: Scalar> Dual<T> {
    /// `re + eps * du`.
    #[inline(always)]
    pub fn new(re: T, du: T) -> Self {
        Dual { re, du }
    }
    /// The constant `re` (zero derivative).
    #[inline(always)]
    pub fn constant(re: T) -> Self {
        Dual { re, du: T::zero() }
    }
}

impl<T: Scalar> Add for Dual<T> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Dual {
            re: self.re + o.re,
            du: self.du + o.du,
        }
    }
}

impl<T: Scalar> Sub for Dual<T> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Dual {
            re: self.re - o.re,
            du: self.du - o.du,
        }
    }
}

impl<T: Scalar> Mul for Dual<T> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        Dual {
            re: self.re * o.re,
            du: self.re * o.du + self.du * o.re,
        }
    }
}

impl<T: Scalar> Div for Dual<T> {
    type Output = Self;
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        let re = self.re / o.re;
        Dual {
            re,
            du: (self.du - re * o.du) / o.re,
        }
    }
}

impl<T: Scalar> Neg for Dual<T> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Dual {
            re: -self.re,
            du: -self.du,
        }
    }
}

impl<T: Scalar> AddAssign for Dual<T> {
    #[inline(always)]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}

impl<T: Scalar> SubAssign for Dual<T> {
    #[inline(always)]
    fn sub_assign(&mut self, o: Self) {
        *self = *self - o;
    }
}

impl<T: Scalar> MulAssign for Dual<T> {
    #[inline(always)]
    fn mul_assign(&mut self, o: Self) {
        *self = *self * o;
    }
}

impl<T: Scalar> num_traits::Zero for Dual<T> {
    #[inline(always)]
    fn zero() -> Self {
        Dual {
            re: T::zero(),
            du: T::zero(),
        }
    }
    fn is_zero(&self) -> bool {
        self.re.is_zero() && self.du.is_zero()
    }
}

impl<T: Scalar> num_traits::One for Dual<T> {
    #[inline(always)]
    fn one() -> Self {
        Dual {
            re: T::one(),
            du: T::zero(),
        }
    }
}

impl<T: Scalar> Scalar for Dual<T> {
    #[inline(always)]
    fn from_f64(x: f64) -> Self {
        Dual::constant(T::from_f64(x))
    }
    #[inline(always)]
    fn sin(self) -> Self {
        Dual {
            re: self.re.sin(),
            du: self.du * self.re.cos(),
        }
    }
    #[inline(always)]
    fn cos(self) -> Self {
        Dual {
            re: self.re.cos(),
            du: -(self.du * self.re.sin()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivatives_of_elementary_functions() {
        let x = Dual::new(0.7, 1.0);
        let y = x.sin() * x.cos() / (x * x + Dual::from_f64(1.0));
        let f = |x: f64| x.sin() * x.cos() / (x * x + 1.0);
        let h = 1e-6;
        let fd = (f(0.7 + h) - f(0.7 - h)) / (2.0 * h);
        assert!((y.re - f(0.7)).abs() < 1e-15);
        assert!((y.du - fd).abs() < 1e-9);
    }

    #[test]
    fn nested_duals_give_second_derivatives() {
        // d2/dx2 sin(x) = -sin(x)
        let x = Dual::new(Dual::new(0.3, 1.0), Dual::new(1.0, 0.0));
        let y = x.sin();
        assert!((y.du.du + 0.3f64.sin()).abs() < 1e-15);
    }
}
