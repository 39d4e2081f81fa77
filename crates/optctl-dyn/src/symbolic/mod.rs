//! Symbolic scalars: run the generic rigid-body algorithms (written over
//! [`crate::Scalar`]) on symbols to obtain closed-form expressions, print them as text
//! or LaTeX, and emit them as dependency-free straight-line Rust.
//!
//! # Design
//!
//! A [`Sym`] is a `Copy` handle into an expression arena. The arena is **thread-local**:
//! each thread has one current arena, created on first use, and all arithmetic on
//! `Sym`s (operator overloading, `nalgebra` matrix products, the `Scalar` methods)
//! builds nodes in it. This is what lets `Sym` satisfy `Copy + Zero + One + Add + ...`
//! without carrying a reference. [`reset`] empties the current arena and
//! [`with_fresh_arena`] runs a closure with a temporary empty one; handles carry their
//! arena's tag, so using a handle from another thread or from a replaced arena panics
//! instead of silently denoting another expression.
//!
//! Nodes are hash-consed: structurally equal expressions are the same node, so `==`
//! on `Sym` is structural equality and shared subexpressions are stored once. Every
//! node is built in a canonical, simplified form (constant folding, like terms,
//! merged powers, `sin(-x) = -sin x`, the Pythagorean identity in sums; see
//! `simplify.rs`). [`Sym::simplify`] additionally multiplies out products of sums.
//!
//! # Example
//!
//! ```
//! use optctl_dyn::symbolic::{RustFunction, Sym};
//!
//! let q = Sym::vars("q", 2);
//! let (s, c) = (q[0].sin(), q[0].cos());
//! assert_eq!(s * s + c * c, Sym::constant(1.0));
//!
//! let y = c * q[1] + 2.0 * s;
//! // Operands are ordered by creation (node id): sin(q0) was built before q1*cos(q0).
//! assert_eq!(y.to_text(), "2*sin(q0) + q1*cos(q0)");
//! let v = y.eval(|name| match name { "q0" => Some(0.5), "q1" => Some(2.0), _ => None });
//! assert!((v.unwrap() - (0.5f64.cos() * 2.0 + 2.0 * 0.5f64.sin())).abs() < 1e-15);
//!
//! let code = RustFunction::new("f")
//!     .input("q", &q)
//!     .output_vector("y", &[y])
//!     .generate()
//!     .unwrap();
//! assert!(code.contains("pub fn f(q: &[f64; 2], y: &mut [f64; 1])"));
//! assert!(code.contains("q[0].sin_cos()"));
//! ```

mod arena;
mod codegen;
mod cse;
mod eval;
mod print;
mod simplify;

pub use arena::{Sym, arena_len, reset, with_fresh_arena};
pub use codegen::{CodegenError, RustFunction};
pub use cse::{MAX_INLINE_OPS, OpCounts, Program};

use arena::{FxMap, Node, ONE, ZERO, with, with_mut};
use print::{Printer, Style};
use std::fmt;
use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// A variable without a value during [`Sym::eval`] / [`Sym::eval_many`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("no value for symbolic variable `{0}`")]
pub struct UnboundVariable(
    /// The variable's name.
    pub String,
);

/// The structure of one node, for walking expressions from outside this module.
#[derive(Debug, Clone, PartialEq)]
pub enum View {
    /// A constant.
    Const(f64),
    /// A named variable.
    Var(String),
    /// `sum_i k_i * m_i` (a constant term has `m_i` = the constant 1).
    Sum(Vec<(Sym, f64)>),
    /// `prod_i b_i^e_i` with integer exponents (negative for division).
    Prod(Vec<(Sym, i32)>),
    /// `sin` of the argument.
    Sin(Sym),
    /// `cos` of the argument.
    Cos(Sym),
}

impl Sym {
    /// The variable called `name` (the same name always gives the same variable).
    pub fn var(name: &str) -> Sym {
        with_mut(|a| {
            let id = a.var(name);
            a.sym(id)
        })
    }

    /// The variables `prefix0, prefix1, ..., prefix{n-1}`, e.g. `Sym::vars("qd", 3)`.
    pub fn vars(prefix: &str, n: usize) -> Vec<Sym> {
        (0..n).map(|i| Sym::var(&format!("{prefix}{i}"))).collect()
    }

    /// The constant `v`.
    pub fn constant(v: f64) -> Sym {
        with_mut(|a| {
            let id = a.constant(v);
            a.sym(id)
        })
    }

    /// The value if this expression is a constant.
    pub fn as_constant(self) -> Option<f64> {
        with(|a| a.const_value(a.id(self)))
    }

    /// The name if this expression is a variable.
    pub fn var_name(self) -> Option<String> {
        with(|a| match a.node(a.id(self)) {
            Node::Var(n) => Some(a.name(*n).to_string()),
            _ => None,
        })
    }

    /// The top node of this expression.
    pub fn view(self) -> View {
        with(|a| {
            let s = |id: u32| a.sym(id);
            match a.node(a.id(self)) {
                Node::Const(b) => View::Const(f64::from_bits(*b)),
                Node::Var(n) => View::Var(a.name(*n).to_string()),
                Node::Sum(ts) => {
                    View::Sum(ts.iter().map(|&(m, k)| (s(m), f64::from_bits(k))).collect())
                }
                Node::Prod(fs) => View::Prod(fs.iter().map(|&(b, e)| (s(b), e)).collect()),
                Node::Sin(x) => View::Sin(s(*x)),
                Node::Cos(x) => View::Cos(s(*x)),
            }
        })
    }

    /// `self^n` for an integer `n` (`x^0 = 1`, negative `n` divides).
    pub fn powi(self, n: i32) -> Sym {
        unary(self, |a, x| a.powi(x, n))
    }

    /// `sin(self)`.
    pub fn sin(self) -> Sym {
        unary(self, |a, x| a.sin(x))
    }

    /// `cos(self)`.
    pub fn cos(self) -> Sym {
        unary(self, |a, x| a.cos(x))
    }

    /// The sum of `terms`, built in one step (linear in the number of terms, unlike a
    /// chain of `+`).
    pub fn sum_of(terms: impl IntoIterator<Item = Sym>) -> Sym {
        with_mut(|a| {
            let mut acc = Vec::new();
            for t in terms {
                let id = a.id(t);
                a.push_term(&mut acc, id, 1.0);
            }
            let r = a.sum(acc);
            a.sym(r)
        })
    }

    /// The value of this expression, with `lookup(name)` giving each variable's value.
    pub fn eval(self, lookup: impl FnMut(&str) -> Option<f64>) -> Result<f64, UnboundVariable> {
        Ok(Sym::eval_many(&[self], lookup)?[0])
    }

    /// The values of several expressions at once (shared subexpressions are evaluated
    /// once), with `lookup(name)` giving each variable's value.
    pub fn eval_many(
        exprs: &[Sym],
        mut lookup: impl FnMut(&str) -> Option<f64>,
    ) -> Result<Vec<f64>, UnboundVariable> {
        let (roots, free) = with(|a| {
            let roots: Vec<u32> = exprs.iter().map(|&s| a.id(s)).collect();
            let free = eval::free_vars(a, &roots);
            (roots, free)
        });
        // The arena is not borrowed while `lookup` runs, so it may build expressions.
        let mut vars: FxMap<u32, f64> = FxMap::default();
        for (id, name) in free {
            let v = lookup(&name).ok_or(UnboundVariable(name))?;
            vars.insert(id, v);
        }
        Ok(with(|a| eval::eval_ids(a, &roots, &vars)))
    }

    /// An equivalent expression with all products of sums multiplied out (also inside
    /// `sin`/`cos` arguments and denominators), like terms collected and the
    /// Pythagorean identity applied to the resulting sums. This can enlarge an
    /// expression a lot (a product of `k` sums of `n` terms has up to `n^k` terms), but
    /// exposes cancellations such as `R(q)^T R(q) = I` for composed rotations.
    pub fn simplify(self) -> Sym {
        Sym::simplify_all(&[self])[0]
    }

    /// [`Sym::simplify`] of several expressions, sharing the work on common parts.
    pub fn simplify_all(exprs: &[Sym]) -> Vec<Sym> {
        many(exprs, |a, roots| a.expand(roots))
    }

    /// The partial derivative with respect to the variable `var` (panics if `var` is not
    /// a variable).
    pub fn diff(self, var: Sym) -> Sym {
        Sym::diff_all(&[self], var)[0]
    }

    /// [`Sym::diff`] of several expressions, sharing the work on common parts.
    pub fn diff_all(exprs: &[Sym], var: Sym) -> Vec<Sym> {
        let v = with(|a| {
            let v = a.id(var);
            assert!(
                matches!(a.node(v), Node::Var(_)),
                "Sym::diff: not a variable"
            );
            v
        });
        many(exprs, |a, roots| a.diff(roots, v))
    }

    /// This expression with each variable `pairs[i].0` replaced by `pairs[i].1`,
    /// simultaneously (panics if a `pairs[i].0` is not a variable).
    pub fn subs(self, pairs: &[(Sym, Sym)]) -> Sym {
        Sym::subs_all(&[self], pairs)[0]
    }

    /// [`Sym::subs`] of several expressions, sharing the work on common parts.
    pub fn subs_all(exprs: &[Sym], pairs: &[(Sym, Sym)]) -> Vec<Sym> {
        let map = with(|a| {
            let mut map: FxMap<u32, u32> = FxMap::default();
            for &(k, v) in pairs {
                let k = a.id(k);
                assert!(
                    matches!(a.node(k), Node::Var(_)),
                    "Sym::subs: key is not a variable"
                );
                map.insert(k, a.id(v));
            }
            map
        });
        many(exprs, |a, roots| a.substitute(roots, &map))
    }

    /// Number of distinct nodes (the DAG size) reachable from `exprs`, constants and
    /// variables included.
    pub fn count_nodes(exprs: &[Sym]) -> usize {
        with(|a| {
            let roots: Vec<u32> = exprs.iter().map(|&s| a.id(s)).collect();
            a.reachable(&roots).len()
        })
    }

    /// Infix text with minimal parentheses, e.g. `2*q1*sin(q0)^2 - qd0/(1 + q1)`.
    /// Shared subexpressions are printed at every use.
    pub fn to_text(self) -> String {
        self.render(Style::Text)
    }

    /// LaTeX math-mode source, e.g. `2 q_{1} \sin^{2}(q_{0}) - \frac{\dot{q}_{0}}{1 + q_{1}}`
    /// (`qN`, `qdN`, `qddN` print as `q_{N}`, `\dot{q}_{N}`, `\ddot{q}_{N}`).
    pub fn to_latex(self) -> String {
        self.render(Style::Latex)
    }

    fn render(self, style: Style) -> String {
        with(|a| {
            let names = FxMap::default();
            Printer {
                arena: a,
                style,
                names: &names,
            }
            .render(a.id(self))
            .0
        })
    }
}

/// Applies an arena-level map of node ids to expression handles.
fn many(exprs: &[Sym], f: impl FnOnce(&mut arena::Arena, &[u32]) -> Vec<u32>) -> Vec<Sym> {
    with_mut(|a| {
        let roots: Vec<u32> = exprs.iter().map(|&s| a.id(s)).collect();
        f(a, &roots).into_iter().map(|id| a.sym(id)).collect()
    })
}

#[inline]
fn unary(x: Sym, f: impl FnOnce(&mut arena::Arena, u32) -> u32) -> Sym {
    with_mut(|a| {
        let i = a.id(x);
        let r = f(a, i);
        a.sym(r)
    })
}

#[inline]
fn binary(x: Sym, y: Sym, f: impl FnOnce(&mut arena::Arena, u32, u32) -> u32) -> Sym {
    with_mut(|a| {
        let (i, j) = (a.id(x), a.id(y));
        let r = f(a, i, j);
        a.sym(r)
    })
}

impl fmt::Display for Sym {
    /// The text form ([`Sym::to_text`]).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.to_text())
    }
}

impl fmt::Debug for Sym {
    /// `Sym(#id: text)` for small expressions, `Sym(#id: N nodes)` for large ones.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let here = with(|a| a.tag == self.tag);
        if !here {
            return write!(f, "Sym(#{}: other arena)", self.id);
        }
        let n = Sym::count_nodes(&[*self]);
        if n <= 64 {
            write!(f, "Sym(#{}: {})", self.id, self.to_text())
        } else {
            write!(f, "Sym(#{}: {n} nodes)", self.id)
        }
    }
}

impl From<f64> for Sym {
    /// The constant `v`.
    fn from(v: f64) -> Sym {
        Sym::constant(v)
    }
}

macro_rules! binop {
    ($Tr:ident, $m:ident, $TrA:ident, $ma:ident, $op:ident) => {
        impl $Tr for Sym {
            type Output = Sym;
            #[inline]
            fn $m(self, rhs: Sym) -> Sym {
                binary(self, rhs, |a, x, y| a.$op(x, y))
            }
        }
        impl $Tr<f64> for Sym {
            type Output = Sym;
            #[inline]
            fn $m(self, rhs: f64) -> Sym {
                self.$m(Sym::constant(rhs))
            }
        }
        impl $Tr<Sym> for f64 {
            type Output = Sym;
            #[inline]
            fn $m(self, rhs: Sym) -> Sym {
                Sym::constant(self).$m(rhs)
            }
        }
        impl $TrA for Sym {
            #[inline]
            fn $ma(&mut self, rhs: Sym) {
                *self = (*self).$m(rhs);
            }
        }
        impl $TrA<f64> for Sym {
            #[inline]
            fn $ma(&mut self, rhs: f64) {
                *self = (*self).$m(rhs);
            }
        }
    };
}

binop!(Add, add, AddAssign, add_assign, add);
binop!(Sub, sub, SubAssign, sub_assign, sub);
binop!(Mul, mul, MulAssign, mul_assign, mul);
binop!(Div, div, DivAssign, div_assign, div);

impl Neg for Sym {
    type Output = Sym;
    #[inline]
    fn neg(self) -> Sym {
        unary(self, |a, x| a.neg(x))
    }
}

impl std::iter::Sum for Sym {
    /// The sum, built in one step ([`Sym::sum_of`]).
    fn sum<I: Iterator<Item = Sym>>(iter: I) -> Sym {
        Sym::sum_of(iter)
    }
}

impl std::iter::Product for Sym {
    /// The product, built in one step.
    fn product<I: Iterator<Item = Sym>>(iter: I) -> Sym {
        with_mut(|a| {
            let mut coeff = 1.0;
            let mut acc = Vec::new();
            for t in iter {
                let id = a.id(t);
                a.push_factor(&mut coeff, &mut acc, id, 1);
            }
            let r = a.prod(coeff, acc);
            a.sym(r)
        })
    }
}

impl num_traits::Zero for Sym {
    /// The constant 0.
    fn zero() -> Sym {
        with(|a| a.sym(ZERO))
    }
    /// Whether this is the constant 0 (structurally; every arena stores 0 once).
    fn is_zero(&self) -> bool {
        self.id == ZERO
    }
}

impl num_traits::One for Sym {
    /// The constant 1.
    fn one() -> Sym {
        with(|a| a.sym(ONE))
    }
    /// Whether this is the constant 1.
    fn is_one(&self) -> bool {
        self.id == ONE
    }
}

impl crate::Scalar for Sym {
    fn from_f64(x: f64) -> Self {
        Sym::constant(x)
    }
    fn sin(self) -> Self {
        Sym::sin(self)
    }
    fn cos(self) -> Self {
        Sym::cos(self)
    }
}
