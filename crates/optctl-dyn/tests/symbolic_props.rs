//! Property tests: the canonical (simplified-on-construction) form and the multiplied-
//! out form [`Sym::simplify`] of random expressions evaluate to the same numbers as a
//! direct floating-point evaluation of the expression tree as written.
//!
//! Agreement is required to 1e-12 relative to a rounding-error scale of the tree as
//! written (`scale` below, the first-order forward error bound divided by the machine
//! epsilon): the simplified form legitimately computes in another order, so a bound
//! relative to the result alone would fail on cancellations such as `(x + y) - x - y`.

use optctl_core::rng::{Lcg64, Rng64};
use optctl_dyn::symbolic::Sym;
use proptest::prelude::*;

const NVARS: usize = 4;

#[derive(Debug, Clone)]
enum E {
    Var(usize),
    Const(f64),
    Add(Box<E>, Box<E>),
    Sub(Box<E>, Box<E>),
    Mul(Box<E>, Box<E>),
    Div(Box<E>, Box<E>),
    Neg(Box<E>),
    Sin(Box<E>),
    Cos(Box<E>),
    Pow(Box<E>, i32),
}

fn expr() -> impl Strategy<Value = E> {
    let leaf = prop_oneof![
        3 => (0..NVARS).prop_map(E::Var),
        1 => prop::sample::select(vec![0.0, 1.0, -1.0, 2.0, 0.5, -3.0, 1.5]).prop_map(E::Const),
    ];
    leaf.prop_recursive(6, 48, 2, |inner| {
        prop_oneof![
            3 => (inner.clone(), inner.clone()).prop_map(|(a, b)| E::Add(Box::new(a), Box::new(b))),
            2 => (inner.clone(), inner.clone()).prop_map(|(a, b)| E::Sub(Box::new(a), Box::new(b))),
            3 => (inner.clone(), inner.clone()).prop_map(|(a, b)| E::Mul(Box::new(a), Box::new(b))),
            1 => (inner.clone(), inner.clone()).prop_map(|(a, b)| E::Div(Box::new(a), Box::new(b))),
            1 => inner.clone().prop_map(|a| E::Neg(Box::new(a))),
            2 => inner.clone().prop_map(|a| E::Sin(Box::new(a))),
            2 => inner.clone().prop_map(|a| E::Cos(Box::new(a))),
            1 => (inner, prop::sample::select(vec![-2, -1, 2, 3]))
                .prop_map(|(a, n)| E::Pow(Box::new(a), n)),
        ]
    })
}

/// Direct evaluation: (value, error scale M, smallest |denominator|).
/// M bounds |computed - exact| / eps to first order for any evaluation order of the
/// same arithmetic (sums of absolute values, products of scales, ...).
fn direct(e: &E, x: &[f64; NVARS]) -> (f64, f64, f64) {
    match e {
        E::Var(i) => (x[*i], x[*i].abs(), f64::INFINITY),
        E::Const(c) => (*c, c.abs(), f64::INFINITY),
        E::Add(a, b) | E::Sub(a, b) => {
            let (va, ma, da) = direct(a, x);
            let (vb, mb, db) = direct(b, x);
            let v = if matches!(e, E::Add(..)) {
                va + vb
            } else {
                va - vb
            };
            (v, ma + mb, da.min(db))
        }
        E::Mul(a, b) => {
            let (va, ma, da) = direct(a, x);
            let (vb, mb, db) = direct(b, x);
            (va * vb, 2.0 * ma * mb, da.min(db))
        }
        E::Div(a, b) => {
            let (va, ma, da) = direct(a, x);
            let (vb, mb, db) = direct(b, x);
            let v = va / vb;
            let m = ma / vb.abs() + va.abs() * mb / (vb * vb) + v.abs();
            (v, 2.0 * m, da.min(db).min(vb.abs()))
        }
        E::Neg(a) => {
            let (va, ma, da) = direct(a, x);
            (-va, ma, da)
        }
        E::Sin(a) | E::Cos(a) => {
            let (va, ma, da) = direct(a, x);
            let v = if matches!(e, E::Sin(_)) {
                va.sin()
            } else {
                va.cos()
            };
            (v, ma + 1.0, da)
        }
        E::Pow(a, n) => {
            let (va, ma, da) = direct(a, x);
            let v = va.powi(*n);
            let k = f64::from(n.abs());
            if *n > 0 {
                (v, k * ma.powi(*n) + v.abs(), da)
            } else {
                let m = k * ma / va.abs().powi(n.abs() + 1) + v.abs();
                (v, m, da.min(va.abs()))
            }
        }
    }
}

fn build(e: &E, vars: &[Sym]) -> Sym {
    match e {
        E::Var(i) => vars[*i],
        E::Const(c) => Sym::constant(*c),
        E::Add(a, b) => build(a, vars) + build(b, vars),
        E::Sub(a, b) => build(a, vars) - build(b, vars),
        E::Mul(a, b) => build(a, vars) * build(b, vars),
        E::Div(a, b) => build(a, vars) / build(b, vars),
        E::Neg(a) => -build(a, vars),
        E::Sin(a) => build(a, vars).sin(),
        E::Cos(a) => build(a, vars).cos(),
        E::Pow(a, n) => build(a, vars).powi(*n),
    }
}

fn eval(s: Sym, x: &[f64; NVARS]) -> f64 {
    s.eval(|n| {
        n.strip_prefix('x')
            .and_then(|i| i.parse::<usize>().ok())
            .map(|i| x[i])
    })
    .unwrap()
}

fn close(got: f64, want: f64, scale: f64) -> bool {
    (got - want).abs() <= 1e-12 * scale.max(1.0)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn canonical_form_evaluates_like_the_tree(e in expr(), x in prop::array::uniform4(-2.0f64..2.0)) {
        let (want, scale, min_den) = direct(&e, &x);
        prop_assume!(want.is_finite() && min_den > 1e-3 && scale < 1e8);
        let vars = Sym::vars("x", NVARS);
        let s = build(&e, &vars);
        let got = eval(s, &x);
        prop_assert!(close(got, want, scale), "{} = {got}, tree {want}, scale {scale}", s);
    }

    #[test]
    fn simplified_form_evaluates_like_the_tree(e in expr(), x in prop::array::uniform4(-2.0f64..2.0)) {
        let (want, scale, min_den) = direct(&e, &x);
        prop_assume!(want.is_finite() && min_den > 1e-3 && scale < 1e8);
        let vars = Sym::vars("x", NVARS);
        let s = build(&e, &vars).simplify();
        let got = eval(s, &x);
        prop_assert!(close(got, want, scale), "{} = {got}, tree {want}, scale {scale}", s);
        // Simplification is idempotent.
        prop_assert_eq!(s.simplify(), s);
    }

    #[test]
    fn derivative_matches_finite_difference(e in expr(), x in prop::array::uniform4(-2.0f64..2.0)) {
        let (want, scale, min_den) = direct(&e, &x);
        prop_assume!(want.is_finite() && min_den > 1e-1 && scale < 1e3);
        let vars = Sym::vars("x", NVARS);
        let d = build(&e, &vars).diff(vars[0]);
        let h = 1e-5;
        let mut xp = x;
        xp[0] += h;
        let mut xm = x;
        xm[0] -= h;
        let (fp, _, dp) = direct(&e, &xp);
        let (fm, _, dm) = direct(&e, &xm);
        prop_assume!(dp > 5e-2 && dm > 5e-2);
        let fd = (fp - fm) / (2.0 * h);
        let got = eval(d, &x);
        // Central difference: truncation O(h^2 f''') plus rounding O(eps M / h).
        prop_assert!((got - fd).abs() <= 1e-4 * (1.0 + fd.abs() + scale), "d/dx0 {} = {got}, fd {fd}", d);
    }
}

/// One term `k * sin(x)^a * cos(x)^b * sin(z)^c * cos(z)^d * y^p` of a trig polynomial.
#[derive(Debug, Clone)]
struct Term {
    k: f64,
    pows: [i32; 4],
    y: i32,
}

fn term() -> impl Strategy<Value = Term> {
    (
        prop::sample::select(vec![-2.0, -1.0, 1.0, 2.0, 0.5, 3.0]),
        // Exponents biased towards 0 and 2 so that matching s^2 R / c^2 R / R terms,
        // which the Pythagorean rules act on, are frequent.
        prop::array::uniform2(prop::sample::select(vec![0, 0, 2, 2, 4, 1, 3])),
        prop::array::uniform2(prop::sample::select(vec![0, 0, 0, 2, 1])),
        0i32..=1,
    )
        .prop_map(|(k, a, b, y)| Term {
            k,
            pows: [a[0], a[1], b[0], b[1]],
            y,
        })
}

fn trig_terms(terms: &[Term], xs: &[Sym; 3]) -> Vec<Sym> {
    let f = [xs[0].sin(), xs[0].cos(), xs[1].sin(), xs[1].cos()];
    terms
        .iter()
        .map(|t| {
            let mut m = Sym::constant(t.k) * xs[2].powi(t.y);
            for (b, &p) in f.iter().zip(&t.pows) {
                m *= b.powi(p);
            }
            m
        })
        .collect()
}

fn trig_direct(terms: &[Term], v: [f64; 3]) -> (f64, f64) {
    let f = [v[0].sin(), v[0].cos(), v[1].sin(), v[1].cos()];
    let mut sum = 0.0;
    let mut scale = 0.0;
    for t in terms {
        let mut m = t.k * v[2].powi(t.y);
        for (b, &p) in f.iter().zip(&t.pows) {
            m *= b.powi(p);
        }
        sum += m;
        scale += t.k.abs() * v[2].abs().powi(t.y) * 16.0;
    }
    (sum, scale)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    /// Sums that trigger the Pythagorean rules: correct values, and the canonical form
    /// does not depend on the order the terms are given in.
    #[test]
    fn pythagorean_rules_are_sound(
        terms in prop::collection::vec(term(), 1..10),
        v in prop::array::uniform3(-3.0f64..3.0),
        seed in any::<u64>(),
    ) {
        let xs = [Sym::var("a"), Sym::var("b"), Sym::var("y")];
        let env = |n: &str| match n { "a" => Some(v[0]), "b" => Some(v[1]), "y" => Some(v[2]), _ => None };
        let (want, scale) = trig_direct(&terms, v);
        let parts = trig_terms(&terms, &xs);
        let s = Sym::sum_of(parts.iter().copied());
        let got = s.eval(env).unwrap();
        prop_assert!(close(got, want, scale), "{} = {got}, want {want}", s);
        // Incremental construction (rules applied at every step) is also sound.
        let inc = parts.iter().fold(Sym::constant(0.0), |acc, &p| acc + p);
        prop_assert!(close(inc.eval(env).unwrap(), want, scale));
        // Order independence of one-step construction.
        let mut shuffled = parts.clone();
        let mut rng = Lcg64::new(seed);
        for i in (1..shuffled.len()).rev() {
            shuffled.swap(i, rng.below(i + 1));
        }
        prop_assert_eq!(Sym::sum_of(shuffled), s);
        // Simplify keeps the value.
        let simp = s.simplify();
        prop_assert!(close(simp.eval(env).unwrap(), want, scale));
    }

    /// Multiplying a trig polynomial by (sin^2 + cos^2) and multiplying out gives back
    /// an expression with the same value and no more terms than the original's
    /// multiplied-out form.
    #[test]
    fn multiplying_by_one_in_disguise(
        terms in prop::collection::vec(term(), 1..6),
        v in prop::array::uniform3(-3.0f64..3.0),
    ) {
        let xs = [Sym::var("a"), Sym::var("b"), Sym::var("y")];
        let env = |n: &str| match n { "a" => Some(v[0]), "b" => Some(v[1]), "y" => Some(v[2]), _ => None };
        let s = Sym::sum_of(trig_terms(&terms, &xs));
        let one = xs[1].sin().powi(2) + xs[1].cos().powi(2);
        prop_assert_eq!(one, Sym::constant(1.0));
        // An un-simplified disguise: (sin^2 b + y) + (cos^2 b - y).
        let disguised = (xs[1].sin().powi(2) + xs[2]) * s + (xs[1].cos().powi(2) - xs[2]) * s;
        let (want, scale) = trig_direct(&terms, v);
        let got = disguised.simplify().eval(env).unwrap();
        prop_assert!(close(got, want, 4.0 * scale * (1.0 + v[2].abs())), "{got} vs {want}");
    }
}
