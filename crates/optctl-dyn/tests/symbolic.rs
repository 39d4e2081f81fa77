//! Symbolic scalar: canonical forms, folding, trig identities, printing, evaluation,
//! differentiation and use through `nalgebra` with the generic `Scalar` bound.

use nalgebra::{Matrix3, Vector3};
use num_traits::{One, Zero};
use optctl_dyn::Scalar;
use optctl_dyn::symbolic::{Program, Sym, View};

fn val(e: Sym, env: &[(&str, f64)]) -> f64 {
    e.eval(|n| env.iter().find(|(k, _)| *k == n).map(|p| p.1))
        .unwrap()
}

fn c(v: f64) -> Sym {
    Sym::constant(v)
}

#[test]
fn hash_consing_gives_structural_equality() {
    let x = Sym::var("x");
    let y = Sym::var("y");
    assert_eq!(Sym::var("x"), x);
    assert_ne!(x, y);
    assert_eq!(x + y, y + x);
    assert_eq!(x * y, y * x);
    assert_eq!((x + y) * x, x * (y + x));
    assert_eq!(x.sin() * y, y * x.sin());
    assert_eq!((x + y).id(), (y + x).id());
    // Rebuilding the same expression creates no new nodes.
    let e = (x * y + x.sin()).cos() / (1.0 + y * y);
    let before = optctl_dyn::symbolic::arena_len();
    let e2 = (y * x + x.sin()).cos() / (y * y + 1.0);
    assert_eq!(e, e2);
    assert_eq!(optctl_dyn::symbolic::arena_len(), before);
}

#[test]
fn constant_folding_and_like_terms() {
    let x = Sym::var("x");
    let y = Sym::var("y");
    assert_eq!(c(0.0) * x, Sym::zero());
    assert!((x * 0.0).is_zero());
    assert_eq!(c(1.0) * x, x);
    assert_eq!(x + 0.0, x);
    assert_eq!(c(2.0) + c(3.0), c(5.0));
    assert_eq!(c(2.0) * c(3.0), c(6.0));
    assert_eq!(-(-x), x);
    assert_eq!(x - x, Sym::zero());
    assert_eq!(x + x, 2.0 * x);
    assert_eq!(2.0 * x + 3.0 * x, 5.0 * x);
    assert_eq!(x * y - y * x, Sym::zero());
    assert_eq!(x * x, x.powi(2));
    assert_eq!(x.powi(2) * x.powi(-2), Sym::one());
    assert_eq!(x / x, Sym::one());
    assert_eq!(x.powi(3) / x, x * x);
    assert_eq!((x * x * y).powi(3), x.powi(6) * y.powi(3));
    assert_eq!(2.0 * (x + y), 2.0 * x + 2.0 * y);
    assert_eq!((x + y) - (y + x), Sym::zero());
    assert_eq!((x - y) * (y - x), -((x - y).powi(2)));
    assert_eq!(c(2.0).sin(), c(2.0f64.sin()));
    assert_eq!(x / 4.0, 0.25 * x);
    assert_eq!((x + 1.0) - 1.0, x);
    assert_eq!(Sym::sum_of([x, y, -x, 2.0 * y]), 3.0 * y);
    assert_eq!([x, y, c(2.0)].into_iter().product::<Sym>(), 2.0 * x * y);
    assert_eq!(c(-0.0), Sym::zero());
}

#[test]
fn trig_parity() {
    let x = Sym::var("x");
    let y = Sym::var("y");
    assert_eq!((-x).sin(), -x.sin());
    assert_eq!((-x).cos(), x.cos());
    assert_eq!((y - x).sin(), -(x - y).sin());
    assert_eq!((y - x).cos(), (x - y).cos());
    assert_eq!((-2.0 * x).sin(), -((2.0 * x).sin()));
}

#[test]
fn pythagorean_identity() {
    let x = Sym::var("x");
    let y = Sym::var("y");
    let z = Sym::var("z");
    let (s, co) = (x.sin(), x.cos());
    assert_eq!(s * s + co * co, Sym::one());
    assert_eq!(3.0 * s * s + 3.0 * co * co, c(3.0));
    assert_eq!(y * s * s + y * co * co, y);
    assert_eq!(
        2.0 * y * z * s.powi(2) + 2.0 * co.powi(2) * z * y,
        2.0 * y * z
    );
    assert_eq!(1.0 - s * s, co * co);
    assert_eq!(1.0 - co * co, s * s);
    assert_eq!(y - y * co.powi(2), y * s.powi(2));
    // Unequal coefficients with the cofactor present: 2 s^2 + 3 c^2 - 2 = c^2.
    assert_eq!(2.0 * s * s + 3.0 * co * co - 2.0, co * co);
    // Higher powers: s^4 + s^2 c^2 = s^2.
    assert_eq!(s.powi(4) + s * s * co * co, s * s);
    // tan^2 + 1 = 1/cos^2.
    assert_eq!(s * s / (co * co) + 1.0, co.powi(-2));
    // Different arguments do not combine.
    let other = y.sin().powi(2) + co * co;
    assert!(matches!(other.view(), View::Sum(ref t) if t.len() == 2));
}

#[test]
fn pythagorean_fold_in_either_creation_order() {
    // Which rewrite applies depends on which of sin^2 / cos^2 has the smaller id, so
    // check both creation orders.
    for cos_first in [false, true] {
        optctl_dyn::symbolic::with_fresh_arena(|| {
            let x = Sym::var("x");
            let y = Sym::var("y");
            let (s2, c2) = if cos_first {
                let c2 = x.cos().powi(2) * y;
                (x.sin().powi(2) * y, c2)
            } else {
                (x.sin().powi(2) * y, x.cos().powi(2) * y)
            };
            assert_eq!(2.0 * s2 + 3.0 * c2 - 3.0 * y, -s2);
            assert_eq!(2.0 * s2 + 3.0 * c2 - 2.0 * y, c2);
            assert_eq!(2.0 * s2 + 3.0 * c2 + y, 3.0 * y + c2);
            // No cancellation either way: the sin^2 term is the one eliminated.
            assert_eq!(2.0 * s2 + 3.0 * c2 - 4.0 * y, c2 - 2.0 * y);
            assert_eq!(3.0 * s2 + 2.0 * c2 - 4.0 * y, -c2 - y);
            assert_eq!(y - s2, c2);
            assert_eq!(y - c2, s2);
            assert_eq!(0.5 * s2 + 0.5 * c2, 0.5 * y);
        });
    }
}

#[test]
fn simplify_multiplies_out_and_cancels() {
    let x = Sym::var("x");
    let y = Sym::var("y");
    let e = (x + y) * (x - y) - x * x + y * y;
    assert_ne!(e, Sym::zero());
    assert_eq!(e.simplify(), Sym::zero());
    let e = (x + 1.0).powi(2);
    assert_eq!(e.simplify(), x * x + 2.0 * x + 1.0);
    // cos(a+b)-style expansion cancelling through the Pythagorean identity.
    let (s, co) = (x.sin(), x.cos());
    let e = (co * y + s) * co + (s * y - co) * s;
    assert_eq!(e.simplify(), y);
}

fn rot_z<T: Scalar>(q: T) -> Matrix3<T> {
    let (s, c) = (q.sin(), q.cos());
    let (z, o) = (T::from_f64(0.0), T::from_f64(1.0));
    Matrix3::new(c, -s, z, s, c, z, z, z, o)
}

fn rot_x<T: Scalar>(q: T) -> Matrix3<T> {
    let (s, c) = (q.sin(), q.cos());
    let (z, o) = (T::from_f64(0.0), T::from_f64(1.0));
    Matrix3::new(o, z, z, z, c, -s, z, s, c)
}

/// A small generic kinematics computation: rotate, cross, add.
fn kinematics<T: Scalar>(q: [T; 2], v: Vector3<T>, w: Vector3<T>) -> Vector3<T> {
    let r = rot_z(q[0]) * rot_x(q[1]);
    let rv = r * v;
    rv.cross(&w) + r.transpose() * w
}

#[test]
fn nalgebra_products_match_f64() {
    let qs = Sym::vars("q", 2);
    let vs = Sym::vars("v", 3);
    let ws = Sym::vars("w", 3);
    let out = kinematics(
        [qs[0], qs[1]],
        Vector3::new(vs[0], vs[1], vs[2]),
        Vector3::new(ws[0], ws[1], ws[2]),
    );
    let env = [
        ("q0", 0.3),
        ("q1", -1.2),
        ("v0", 0.5),
        ("v1", 2.0),
        ("v2", -0.7),
        ("w0", 1.5),
        ("w1", -0.25),
        ("w2", 0.9),
    ];
    let want = kinematics(
        [0.3, -1.2],
        Vector3::new(0.5, 2.0, -0.7),
        Vector3::new(1.5, -0.25, 0.9),
    );
    for i in 0..3 {
        let got = val(out[i], &env);
        assert!(
            (got - want[i]).abs() <= 1e-12 * want[i].abs().max(1.0),
            "{i}: {got} vs {}",
            want[i]
        );
    }
}

#[test]
fn rotation_orthogonality_is_exact() {
    let q = Sym::vars("q", 2);
    let r = rot_z(q[0]);
    // Single rotation: R^T R = I by construction-time simplification alone.
    assert_eq!(r.transpose() * r, Matrix3::identity());
    // Composed rotation needs products of sums multiplied out.
    let r = rot_z(q[0]) * rot_x(q[1]) * rot_z(q[1]);
    let rtr = r.transpose() * r;
    let simplified = Matrix3::from_iterator(rtr.iter().map(|e| e.simplify()));
    assert_eq!(simplified, Matrix3::identity());
}

#[test]
fn text_printing() {
    let x = Sym::var("x");
    let y = Sym::var("y");
    let z = Sym::var("z");
    assert_eq!(x.to_text(), "x");
    assert_eq!((x + y).to_text(), "x + y");
    assert_eq!((x - y).to_text(), "x - y");
    assert_eq!((-x).to_text(), "-x");
    assert_eq!((2.0 * x).to_text(), "2*x");
    assert_eq!((x * y).to_text(), "x*y");
    assert_eq!(((x + y) * z).to_text(), "z*(x + y)");
    assert_eq!((x / y).to_text(), "x/y");
    assert_eq!((x / (y * z)).to_text(), "x/(y*z)");
    assert_eq!((1.0 / (y + z)).to_text(), "1/(y + z)");
    assert_eq!((2.0 / y).to_text(), "2/y");
    assert_eq!(x.powi(2).to_text(), "x^2");
    assert_eq!((x + y).powi(2).to_text(), "(x + y)^2");
    assert_eq!(x.sin().powi(2).to_text(), "sin(x)^2");
    assert_eq!((x + 1.0).to_text(), "x + 1");
    assert_eq!((1.0 - x).to_text(), "-x + 1");
    assert_eq!((0.5 * x - 1e-7).to_text(), "0.5*x - 1e-7");
    assert_eq!((x - y).cos().to_text(), "cos(x - y)");
    assert_eq!(c(-3.0).to_text(), "-3");
    assert_eq!(format!("{}", x * y), "x*y");
    assert_eq!(
        format!("{:?}", x + 1.0),
        format!("Sym(#{}: x + 1)", (x + 1.0).id())
    );
}

#[test]
fn latex_printing() {
    let q = Sym::vars("q", 2);
    let qd = Sym::vars("qd", 2);
    let qdd = Sym::var("qdd1");
    let m = Sym::var("m_2");
    let th = Sym::var("theta1");
    assert_eq!(q[1].to_latex(), "q_{1}");
    assert_eq!(qd[0].to_latex(), "\\dot{q}_{0}");
    assert_eq!(qdd.to_latex(), "\\ddot{q}_{1}");
    assert_eq!(m.to_latex(), "m_{2}");
    assert_eq!(th.to_latex(), "\\theta_{1}");
    assert_eq!(Sym::var("Ixx1").to_latex(), "\\mathrm{Ixx}_{1}");
    assert_eq!(q[0].sin().to_latex(), "\\sin(q_{0})");
    assert_eq!(q[0].cos().powi(2).to_latex(), "\\cos^{2}(q_{0})");
    assert_eq!(
        (q[0] + q[1]).sin().to_latex(),
        "\\sin\\left(q_{0} + q_{1}\\right)"
    );
    assert_eq!((2.0 * q[0] * qd[1]).to_latex(), "2 q_{0} \\dot{q}_{1}");
    assert_eq!((q[0] / (q[1] + 1.0)).to_latex(), "\\frac{q_{0}}{q_{1} + 1}");
    assert_eq!(
        (-2.0 * q[0] / qd[0]).to_latex(),
        "-\\frac{2 q_{0}}{\\dot{q}_{0}}"
    );
    assert_eq!(
        ((q[0] + q[1]) * qd[0]).to_latex(),
        "\\dot{q}_{0} \\left(q_{0} + q_{1}\\right)"
    );
    assert_eq!((q[0] * 1e-7).to_latex(), "1 \\cdot 10^{-7} q_{0}");
}

#[test]
fn eval_reports_unbound_variables() {
    let x = Sym::var("x");
    let e = x * Sym::var("nobody");
    let err = e.eval(|n| (n == "x").then_some(1.0)).unwrap_err();
    assert_eq!(err.0, "nobody");
    // The lookup may itself build expressions (the arena is not borrowed meanwhile).
    let v = (x + 1.0)
        .eval(|_| {
            let _ = Sym::var("inside") * 2.0;
            Some(3.0)
        })
        .unwrap();
    assert_eq!(v, 4.0);
}

#[test]
fn derivative_matches_finite_differences() {
    let x = Sym::var("x");
    let y = Sym::var("y");
    let e = (x * y).sin() * x.powi(3) / (1.0 + y * y) + (x - y).cos().powi(2) * y;
    let dx = e.diff(x);
    let dy = e.diff(y);
    for &(xv, yv) in &[(0.3, -0.8), (1.7, 0.4), (-2.1, 2.5)] {
        let f = |a: f64, b: f64| val(e, &[("x", a), ("y", b)]);
        let h = 1e-6;
        let fdx = (f(xv + h, yv) - f(xv - h, yv)) / (2.0 * h);
        let fdy = (f(xv, yv + h) - f(xv, yv - h)) / (2.0 * h);
        let env = [("x", xv), ("y", yv)];
        assert!((val(dx, &env) - fdx).abs() < 1e-6 * fdx.abs().max(1.0));
        assert!((val(dy, &env) - fdy).abs() < 1e-6 * fdy.abs().max(1.0));
    }
    assert_eq!(x.sin().diff(x), x.cos());
    assert_eq!(x.cos().diff(x), -x.sin());
    assert_eq!((x * x).diff(x), 2.0 * x);
    assert_eq!(y.diff(x), Sym::zero());
}

#[test]
fn substitution() {
    let x = Sym::var("x");
    let y = Sym::var("y");
    let e = x * y + x.sin();
    assert_eq!(e.subs(&[(x, y), (y, x)]), x * y + y.sin());
    assert_eq!(e.subs(&[(x, c(0.0))]), Sym::zero());
    assert_eq!(
        (x.sin().powi(2) + y).subs(&[(y, x.cos().powi(2))]),
        Sym::one()
    );
}

#[test]
fn program_shares_subexpressions() {
    let q = Sym::vars("q", 2);
    let s = (q[0] + q[1]).sin();
    let k = (q[0] + q[1]).cos();
    let a = s * q[0];
    let outs = [a + k, a.cos(), s];
    let p = Program::new(&outs);
    let ops = p.ops();
    // one sin_cos for the shared argument, which is inlined into it, and cos(a).
    assert_eq!(ops.trig, 2);
    let text = p.to_text();
    assert_eq!(text.matches("sin(").count(), 1, "{text}");
    assert_eq!(text.matches("q0 + q1").count(), 2, "{text}"); // inside sin( ) and cos( ) lines
    assert_eq!(p.outputs(), outs.to_vec());
    assert!(p.temporaries().contains(&a));
}

#[test]
fn stale_handles_panic() {
    let x = Sym::var("x");
    let inner = optctl_dyn::symbolic::with_fresh_arena(|| {
        let y = Sym::var("y");
        (y * 2.0).to_text()
    });
    assert_eq!(inner, "2*y");
    // The outer arena is restored.
    assert_eq!((x + x).to_text(), "2*x");
    let r = std::panic::catch_unwind(|| {
        optctl_dyn::symbolic::with_fresh_arena(|| {
            let _ = x + 1.0;
        })
    });
    assert!(r.is_err());
    assert_eq!((x * x).to_text(), "x^2");
}
