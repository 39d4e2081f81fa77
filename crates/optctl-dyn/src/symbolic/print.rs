//! Infix printing with minimal parentheses, in three styles: plain text, LaTeX and
//! Rust expressions (the latter used by code generation).
//!
//! Printing walks the expression as a tree: a subexpression shared by several parents
//! is printed at every use, so the text of a deeply shared DAG can be much larger than
//! the DAG. Use [`super::Program`] (common-subexpression elimination) for large outputs.

use super::arena::{Arena, FxMap, Node, ONE};

/// Output flavour.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub(crate) enum Style {
    /// `2*x*sin(y)^2/(1 + z)`.
    Text,
    /// `\frac{2 x \sin^{2}(y)}{1 + z}`.
    Latex,
    /// `2.0 * x * y.sin().powi(2) / (1.0 + z)`.
    Rust,
}

/// Binding strength of a printed expression: how it may be embedded without
/// parentheses.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Debug)]
pub(crate) enum Prec {
    /// A sum, or anything with a leading minus sign.
    Sum,
    /// A product or quotient.
    Prod,
    /// A name, number, function call or power.
    Atom,
}

/// Prints nodes of one arena in one style. Nodes in `names` print as that name (used
/// for temporaries and for code-generation input slots).
pub(crate) struct Printer<'a> {
    pub(crate) arena: &'a Arena,
    pub(crate) style: Style,
    pub(crate) names: &'a FxMap<u32, String>,
}

impl Printer<'_> {
    /// The printed form of node `id` and its binding strength.
    pub(crate) fn render(&self, id: u32) -> (String, Prec) {
        if let Some(n) = self.names.get(&id) {
            return (n.clone(), Prec::Atom);
        }
        match self.arena.node(id) {
            Node::Const(b) => {
                let v = f64::from_bits(*b);
                let s = self.number(v.abs());
                if v < 0.0 {
                    (format!("-{s}"), Prec::Sum)
                } else {
                    (s, Prec::Atom)
                }
            }
            Node::Var(n) => (self.var_name(self.arena.name(*n)), Prec::Atom),
            Node::Sum(ts) => self.sum(ts),
            Node::Prod(fs) => self.product(1.0, fs),
            Node::Sin(a) => (self.func("sin", *a), Prec::Atom),
            Node::Cos(a) => (self.func("cos", *a), Prec::Atom),
        }
    }

    /// The printed form of node `id`, parenthesized unless it binds at least as strongly
    /// as `min`.
    pub(crate) fn operand(&self, id: u32, min: Prec) -> String {
        let (s, p) = self.render(id);
        if p < min { self.paren(&s) } else { s }
    }

    fn paren(&self, s: &str) -> String {
        match self.style {
            Style::Latex => format!("\\left({s}\\right)"),
            _ => format!("({s})"),
        }
    }

    /// A nonnegative number.
    fn number(&self, v: f64) -> String {
        match self.style {
            Style::Rust => rust_number(v),
            Style::Text => text_number(v),
            Style::Latex => {
                let s = text_number(v);
                match s.split_once('e') {
                    Some((mantissa, exp)) => format!("{mantissa} \\cdot 10^{{{exp}}}"),
                    None => s,
                }
            }
        }
    }

    fn var_name(&self, name: &str) -> String {
        match self.style {
            Style::Latex => latex_name(name),
            _ => name.to_string(),
        }
    }

    fn func(&self, f: &str, arg: u32) -> String {
        match self.style {
            Style::Text => format!("{f}({})", self.render(arg).0),
            Style::Rust => format!("{}.{f}()", self.operand(arg, Prec::Atom)),
            Style::Latex => format!("\\{f}{}", self.latex_arg(arg)),
        }
    }

    /// A LaTeX function argument: `(x)` for names, `\left(...\right)` otherwise.
    fn latex_arg(&self, arg: u32) -> String {
        let (s, p) = self.render(arg);
        if p == Prec::Atom {
            format!("({s})")
        } else {
            format!("\\left({s}\\right)")
        }
    }

    fn sum(&self, ts: &[(u32, u64)]) -> (String, Prec) {
        // Constant term last, as usually written.
        let ordered = ts
            .iter()
            .filter(|t| t.0 != ONE)
            .chain(ts.iter().filter(|t| t.0 == ONE));
        let mut out = String::new();
        let mut single_prec = Prec::Atom;
        for (i, &(m, kb)) in ordered.enumerate() {
            let k = f64::from_bits(kb);
            let (body, p) = if m == ONE {
                (self.number(k.abs()), Prec::Atom)
            } else {
                self.term(k.abs(), m)
            };
            single_prec = p;
            match (i, k < 0.0) {
                (0, false) => out.push_str(&body),
                (0, true) => {
                    out.push('-');
                    out.push_str(&body);
                    single_prec = Prec::Sum;
                }
                (_, false) => {
                    out.push_str(" + ");
                    out.push_str(&body);
                }
                (_, true) => {
                    out.push_str(" - ");
                    out.push_str(&body);
                }
            }
        }
        let prec = if ts.len() == 1 {
            single_prec
        } else {
            Prec::Sum
        };
        (out, prec)
    }

    /// `c * m` for a coefficient `c > 0` and a monomial `m`.
    fn term(&self, c: f64, m: u32) -> (String, Prec) {
        match self.arena.node(m) {
            Node::Prod(fs) if !self.names.contains_key(&m) => self.product(c, fs),
            _ => self.product(c, &[(m, 1)]),
        }
    }

    /// `c * prod b_i^e_i` for a coefficient `c > 0`.
    fn product(&self, c: f64, fs: &[(u32, i32)]) -> (String, Prec) {
        let mut num: Vec<String> = Vec::with_capacity(fs.len() + 1);
        let mut den: Vec<String> = Vec::new();
        if c != 1.0 {
            num.push(self.number(c));
        }
        let n_num = fs.iter().filter(|f| f.1 > 0).count() + usize::from(c != 1.0);
        let n_den = fs.iter().filter(|f| f.1 < 0).count();
        for &(b, e) in fs {
            // A lone factor of a LaTeX fraction's numerator or denominator needs no
            // parentheses.
            let alone = self.style == Style::Latex && n_den > 0 && e.abs() == 1;
            if e > 0 {
                if alone && n_num == 1 {
                    num.push(self.render(b).0);
                } else {
                    num.push(self.power(b, e));
                }
            } else if alone && n_den == 1 {
                den.push(self.render(b).0);
            } else {
                den.push(self.power(b, -e));
            }
        }
        let single_atom = num.len() == 1 && c == 1.0 && fs.len() == 1 && fs[0].1 != 1;
        let (sep, one) = match self.style {
            Style::Text => ("*", "1"),
            Style::Rust => (" * ", "1.0"),
            Style::Latex => (" ", "1"),
        };
        let num_s = if num.is_empty() {
            one.to_string()
        } else {
            num.join(sep)
        };
        if den.is_empty() {
            if num.len() == 1 && c == 1.0 && fs.len() == 1 && fs[0].1 == 1 {
                // A single base to the first power: its own precedence.
                return self.render(fs[0].0);
            }
            let p = if single_atom { Prec::Atom } else { Prec::Prod };
            return (num_s, p);
        }
        match self.style {
            Style::Latex => (
                format!("\\frac{{{num_s}}}{{{}}}", den.join(" ")),
                Prec::Atom,
            ),
            _ => {
                let div = if self.style == Style::Rust {
                    " / "
                } else {
                    "/"
                };
                let den_s = if den.len() == 1 {
                    den.pop().unwrap_or_default()
                } else {
                    self.paren(&den.join(sep))
                };
                (format!("{num_s}{div}{den_s}"), Prec::Prod)
            }
        }
    }

    /// `b^e` for `e >= 1`, printed as a factor.
    fn power(&self, b: u32, e: i32) -> String {
        if e == 1 {
            return self.operand(b, Prec::Prod);
        }
        match self.style {
            Style::Text => format!("{}^{e}", self.operand(b, Prec::Atom)),
            Style::Rust => format!("{}.powi({e})", self.operand(b, Prec::Atom)),
            Style::Latex => {
                let trig = match self.arena.node(b) {
                    _ if self.names.contains_key(&b) => None,
                    Node::Sin(a) => Some(("sin", *a)),
                    Node::Cos(a) => Some(("cos", *a)),
                    _ => None,
                };
                match trig {
                    Some((f, a)) => format!("\\{f}^{{{e}}}{}", self.latex_arg(a)),
                    None => format!("{}^{{{e}}}", self.operand(b, Prec::Atom)),
                }
            }
        }
    }
}

/// A nonnegative number as plain text: integers without a fractional part, exponent
/// notation outside `[1e-4, 1e15)`, otherwise the shortest round-trip decimal.
pub(crate) fn text_number(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    if v == 0.0 || (1e-4..1e15).contains(&v) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// A nonnegative number as a Rust `f64` expression that round-trips exactly.
pub(crate) fn rust_number(v: f64) -> String {
    if v.is_nan() {
        "f64::NAN".to_string()
    } else if v.is_infinite() {
        "f64::INFINITY".to_string()
    } else {
        format!("{v:?}")
    }
}

/// LaTeX for a variable name: `q3` -> `q_{3}`, `qd3` -> `\dot{q}_{3}`,
/// `qdd3` -> `\ddot{q}_{3}`, `m_2` -> `m_{2}`, Greek letter names -> `\theta_{1}`,
/// other multi-letter stems -> `\mathrm{stem}`.
pub(crate) fn latex_name(name: &str) -> String {
    let (stem, sub) = match name.split_once('_') {
        Some((s, rest)) if !s.is_empty() => (s, rest),
        _ => {
            let cut = name.trim_end_matches(|c: char| c.is_ascii_digit()).len();
            name.split_at(cut)
        }
    };
    const GREEK: [&str; 24] = [
        "alpha", "beta", "gamma", "delta", "epsilon", "zeta", "eta", "theta", "iota", "kappa",
        "lambda", "mu", "nu", "xi", "pi", "rho", "sigma", "tau", "upsilon", "phi", "chi", "psi",
        "omega", "Omega",
    ];
    let stem_tex = match stem {
        "qdd" => "\\ddot{q}".to_string(),
        "qd" => "\\dot{q}".to_string(),
        s if GREEK.contains(&s) => format!("\\{s}"),
        s if s.chars().count() <= 1 => s.to_string(),
        s => format!("\\mathrm{{{}}}", s.replace('_', "\\_")),
    };
    if sub.is_empty() {
        stem_tex
    } else {
        format!("{stem_tex}_{{{}}}", sub.replace('_', "\\_"))
    }
}
