//! Canonicalizing constructors and simplification.
//!
//! Every node is built through the constructors here, so every expression in an arena
//! is in canonical form (see [`Node`]). The rules applied on construction:
//!
//! - constant folding (`c1 + c2`, `c1 * c2`, `sin c`, ...), `0 * x = 0`, `1 * x = x`,
//!   `x + 0 = x`;
//! - sums are flattened and like terms collected: `2x + 3x = 5x`, `x - x = 0`,
//!   `-(-x) = x`, `k (a + b) = k a + k b` for a constant `k`;
//! - products are flattened and equal bases merged by adding exponents:
//!   `x * x = x^2`, `x / x = 1`, `(x^2 y)^3 = x^6 y^3`; constant factors become the
//!   coefficient of the monomial; a sum used as a factor is normalized to a positive
//!   leading coefficient (`(b - a) = -(a - b)`);
//! - `sin(-x) = -sin x`, `cos(-x) = cos x`;
//! - the Pythagorean identity inside a sum, for any monomial cofactor `R` (possibly 1)
//!   and coefficients `k`, `k'`, `k''`:
//!   `k sin^2(x) R + k cos^2(x) R = k R`,
//!   `k R - k sin^2(x) R = k cos^2(x) R` (and with sin and cos swapped),
//!   `k sin^2(x) R + k' cos^2(x) R + k'' R` = the same with one of the first two terms
//!   folded into the `R` term.
//!
//! Products of sums are not multiplied out on construction (that can grow expressions
//! without bound); [`Arena::expand`] does that on request.
//!
//! Division `x / y` is `x * y^-1`, and `x / x = 1`, `x^2 / x = x` hold only where the
//! divisor is nonzero, as usual in computer algebra.

use super::arena::{Arena, FxMap, Node, ONE, ZERO};

/// A linear combination under construction: `(monomial id, coefficient)`.
pub(crate) type Terms = Vec<(u32, f64)>;
/// A product under construction: `(base id, exponent)`.
pub(crate) type Factors = Vec<(u32, i32)>;

/// Sorts terms by monomial id, adds the coefficients of equal monomials and drops zero
/// coefficients.
fn merge_terms(acc: &mut Terms) {
    acc.sort_unstable_by_key(|t| t.0);
    let mut out = 0;
    for i in 0..acc.len() {
        if out > 0 && acc[out - 1].0 == acc[i].0 {
            acc[out - 1].1 += acc[i].1;
        } else {
            acc[out] = acc[i];
            out += 1;
        }
    }
    acc.truncate(out);
    acc.retain(|t| t.1 != 0.0);
}

/// Sorts factors by base id, adds the exponents of equal bases and drops zero exponents.
fn merge_factors(acc: &mut Factors) {
    acc.sort_unstable_by_key(|f| f.0);
    let mut out = 0;
    for i in 0..acc.len() {
        if out > 0 && acc[out - 1].0 == acc[i].0 {
            acc[out - 1].1 = acc[out - 1]
                .1
                .checked_add(acc[i].1)
                .expect("symbolic exponent overflow");
        } else {
            acc[out] = acc[i];
            out += 1;
        }
    }
    acc.truncate(out);
    acc.retain(|f| f.1 != 0);
}

/// `factors` with `(base, e)` multiplied in (kept sorted, zero exponents dropped).
fn with_factor(factors: &[(u32, i32)], base: u32, e: i32) -> Factors {
    let mut out: Factors = factors.to_vec();
    match out.binary_search_by_key(&base, |f| f.0) {
        Ok(i) => {
            out[i].1 += e;
            if out[i].1 == 0 {
                out.remove(i);
            }
        }
        Err(i) => out.insert(i, (base, e)),
    }
    out
}

impl Arena {
    /// Appends `k * x` to `acc`, splitting constants and sums into their terms.
    pub(crate) fn push_term(&self, acc: &mut Terms, x: u32, k: f64) {
        match self.node(x) {
            Node::Const(b) => acc.push((ONE, k * f64::from_bits(*b))),
            Node::Sum(ts) => acc.extend(ts.iter().map(|&(m, kb)| (m, k * f64::from_bits(kb)))),
            _ => acc.push((x, k)),
        }
    }

    /// The canonical sum of the terms in `acc` (which must come from [`push_term`]).
    pub(crate) fn sum(&mut self, mut acc: Terms) -> u32 {
        // Every rewrite removes a term or a squared trig factor, so this terminates;
        // the cap on passes is only a safety net (stopping early is still correct).
        let mut budget = 4 * acc.len() + 16;
        loop {
            merge_terms(&mut acc);
            if budget == 0 || !self.pythagoras(&mut acc) {
                break;
            }
            budget -= 1;
        }
        match acc.as_slice() {
            [] => ZERO,
            &[(ONE, c)] => self.constant(c),
            &[(m, 1.0)] => m,
            _ => {
                let ts: Box<[(u32, u64)]> = acc.iter().map(|&(m, k)| (m, k.to_bits())).collect();
                self.intern(Node::Sum(ts))
            }
        }
    }

    /// `x + y`.
    pub(crate) fn add(&mut self, x: u32, y: u32) -> u32 {
        if x == ZERO {
            return y;
        }
        if y == ZERO {
            return x;
        }
        let mut acc = Vec::with_capacity(4);
        self.push_term(&mut acc, x, 1.0);
        self.push_term(&mut acc, y, 1.0);
        self.sum(acc)
    }

    /// `x - y`.
    pub(crate) fn sub(&mut self, x: u32, y: u32) -> u32 {
        if y == ZERO {
            return x;
        }
        let mut acc = Vec::with_capacity(4);
        self.push_term(&mut acc, x, 1.0);
        self.push_term(&mut acc, y, -1.0);
        self.sum(acc)
    }

    /// `k * x` for a constant `k`.
    pub(crate) fn scale(&mut self, x: u32, k: f64) -> u32 {
        if k == 1.0 {
            return x;
        }
        let mut acc = Vec::with_capacity(2);
        self.push_term(&mut acc, x, k);
        self.sum(acc)
    }

    /// `-x`.
    pub(crate) fn neg(&mut self, x: u32) -> u32 {
        self.scale(x, -1.0)
    }

    /// If `x` is a sum with a negative leading coefficient, `(true, -x)`, else
    /// `(false, x)`.
    fn sign_split(&mut self, x: u32) -> (bool, u32) {
        let negative = match self.node(x) {
            Node::Sum(ts) => {
                let lead = if ts[0].0 == ONE { ts[1] } else { ts[0] };
                f64::from_bits(lead.1) < 0.0
            }
            _ => false,
        };
        if negative {
            (true, self.neg(x))
        } else {
            (false, x)
        }
    }

    /// Multiplies `x^e` into the product `coeff * prod(acc)`, splitting constants,
    /// coefficients and products into their parts.
    pub(crate) fn push_factor(&mut self, coeff: &mut f64, acc: &mut Factors, x: u32, e: i32) {
        match self.node(x) {
            Node::Const(b) => *coeff *= f64::from_bits(*b).powi(e),
            Node::Sum(ts) if ts.len() == 1 => {
                let (m, kb) = ts[0];
                *coeff *= f64::from_bits(kb).powi(e);
                self.push_factor(coeff, acc, m, e);
            }
            Node::Sum(_) => {
                let (negative, base) = self.sign_split(x);
                if negative && e % 2 != 0 {
                    *coeff = -*coeff;
                }
                acc.push((base, e));
            }
            Node::Prod(fs) => acc.extend(
                fs.iter()
                    .map(|&(b, ee)| (b, ee.checked_mul(e).expect("symbolic exponent overflow"))),
            ),
            _ => acc.push((x, e)),
        }
    }

    /// The monomial with the given canonical factors (sorted, nonzero exponents).
    fn monomial(&mut self, fs: Factors) -> u32 {
        match fs.as_slice() {
            [] => ONE,
            &[(b, 1)] => b,
            _ => self.intern(Node::Prod(fs.into_boxed_slice())),
        }
    }

    /// The monomial with the given canonical factors, if it exists already.
    fn lookup_monomial(&self, fs: &[(u32, i32)]) -> Option<u32> {
        match fs {
            [] => Some(ONE),
            &[(b, 1)] => Some(b),
            _ => self.lookup(&Node::Prod(fs.into())),
        }
    }

    /// The canonical `coeff * prod(acc)` (factors from [`push_factor`]).
    pub(crate) fn prod(&mut self, coeff: f64, mut acc: Factors) -> u32 {
        if coeff == 0.0 {
            return ZERO;
        }
        merge_factors(&mut acc);
        let m = self.monomial(acc);
        if m == ONE {
            self.constant(coeff)
        } else {
            self.scale(m, coeff)
        }
    }

    /// `x * y`.
    pub(crate) fn mul(&mut self, x: u32, y: u32) -> u32 {
        if x == ZERO || y == ZERO {
            return ZERO;
        }
        if x == ONE {
            return y;
        }
        if y == ONE {
            return x;
        }
        let mut coeff = 1.0;
        let mut acc = Vec::with_capacity(4);
        self.push_factor(&mut coeff, &mut acc, x, 1);
        self.push_factor(&mut coeff, &mut acc, y, 1);
        self.prod(coeff, acc)
    }

    /// `x / y`.
    pub(crate) fn div(&mut self, x: u32, y: u32) -> u32 {
        if y == ONE {
            return x;
        }
        let mut coeff = 1.0;
        let mut acc = Vec::with_capacity(4);
        self.push_factor(&mut coeff, &mut acc, x, 1);
        self.push_factor(&mut coeff, &mut acc, y, -1);
        self.prod(coeff, acc)
    }

    /// `x^n`.
    pub(crate) fn powi(&mut self, x: u32, n: i32) -> u32 {
        match n {
            0 => ONE,
            1 => x,
            _ => {
                let mut coeff = 1.0;
                let mut acc = Vec::with_capacity(2);
                self.push_factor(&mut coeff, &mut acc, x, n);
                self.prod(coeff, acc)
            }
        }
    }

    /// `sin x`.
    pub(crate) fn sin(&mut self, x: u32) -> u32 {
        if let Some(v) = self.const_value(x) {
            return self.constant(v.sin());
        }
        let (negative, arg) = self.sign_split(x);
        let s = self.intern(Node::Sin(arg));
        if negative { self.neg(s) } else { s }
    }

    /// `cos x`.
    pub(crate) fn cos(&mut self, x: u32) -> u32 {
        if let Some(v) = self.const_value(x) {
            return self.constant(v.cos());
        }
        let (_, arg) = self.sign_split(x);
        self.intern(Node::Cos(arg))
    }

    /// Applies Pythagorean rewrites to the merged terms `acc`: one pass, each term
    /// taking part in at most one rewrite (the caller repeats until nothing changes).
    /// Returns whether `acc` changed (it then needs merging again).
    fn pythagoras(&mut self, acc: &mut Terms) -> bool {
        let qualifies = |a: &Arena, m: u32| match a.node(m) {
            Node::Prod(fs) => fs
                .iter()
                .any(|&(b, e)| e >= 2 && matches!(a.node(b), Node::Sin(_) | Node::Cos(_))),
            _ => false,
        };
        if !acc.iter().any(|t| qualifies(self, t.0)) {
            return false;
        }
        let n = acc.len();
        let index: FxMap<u32, usize> = acc.iter().enumerate().map(|(i, t)| (t.0, i)).collect();
        // Terms whose coefficient changed in this pass take no part in another rewrite.
        let mut touched = vec![false; n];
        let mut changed = false;
        for i in 0..n {
            let (m, k) = acc[i];
            if touched[i] || !qualifies(self, m) {
                continue;
            }
            let fs: Vec<(u32, i32)> = match self.node(m) {
                Node::Prod(fs) => fs.to_vec(),
                _ => unreachable!("qualifying monomials are products"),
            };
            for &(b, e) in &fs {
                if e < 2 {
                    continue;
                }
                let (is_sin, x) = match *self.node(b) {
                    Node::Sin(x) => (true, x),
                    Node::Cos(x) => (false, x),
                    _ => continue,
                };
                // m = t^2 * r with t = sin x (or cos x); p = u^2 * r with u the other one.
                let r_fs = with_factor(&fs, b, -2);
                let r = self.lookup_monomial(&r_fs);
                let other = if is_sin { Node::Cos(x) } else { Node::Sin(x) };
                let p = self
                    .lookup(&other)
                    .and_then(|u| self.lookup_monomial(&with_factor(&r_fs, u, 2)));
                let jp = p.and_then(|p| index.get(&p).copied());
                let jr = r.and_then(|r| index.get(&r).copied());
                if jp.is_some_and(|j| touched[j]) || jr.is_some_and(|j| touched[j]) {
                    continue;
                }
                match (jp.map(|j| (j, acc[j].1)), jr.map(|j| (j, acc[j].1))) {
                    (Some((j, kp)), _) if kp == k => {
                        // k t^2 r + k u^2 r = k r
                        acc[i].1 = 0.0;
                        acc[j].1 = 0.0;
                        touched[j] = true;
                        let r = self.monomial(r_fs);
                        self.push_term(acc, r, k);
                    }
                    (Some((j, kp)), Some((jr, kr))) => {
                        // k t^2 r + kp u^2 r + kr r: fold one square term into r.
                        // Prefer the choice that cancels r; otherwise eliminate the
                        // sin^2 term, so the result does not depend on node ids.
                        let (cancel_a, cancel_b) = (kr + k == 0.0, kr + kp == 0.0);
                        let use_a = if cancel_a != cancel_b {
                            cancel_a
                        } else {
                            is_sin
                        };
                        if use_a {
                            // = (kr + k) r + (kp - k) u^2 r
                            acc[jr].1 = kr + k;
                            acc[j].1 = kp - k;
                            acc[i].1 = 0.0;
                        } else {
                            // = (kr + kp) r + (k - kp) t^2 r
                            acc[jr].1 = kr + kp;
                            acc[i].1 = k - kp;
                            acc[j].1 = 0.0;
                        }
                        touched[j] = true;
                        touched[jr] = true;
                    }
                    (None, Some((jr, kr))) if kr == -k => {
                        // kr r - kr t^2 r = kr u^2 r
                        acc[i].1 = 0.0;
                        acc[jr].1 = 0.0;
                        touched[jr] = true;
                        let u = self.intern(other);
                        let p = self.monomial(with_factor(&r_fs, u, 2));
                        self.push_term(acc, p, kr);
                    }
                    _ => continue,
                }
                touched[i] = true;
                changed = true;
                break;
            }
        }
        changed
    }

    /// Rebuilds node `id` through the canonical constructors with its children
    /// replaced by `new[child]`.
    pub(crate) fn rebuild(&mut self, id: u32, new: &FxMap<u32, u32>) -> u32 {
        let get = |c: u32| *new.get(&c).unwrap_or(&c);
        match self.node(id).clone() {
            Node::Const(_) | Node::Var(_) => get(id),
            Node::Sum(ts) => {
                let mut acc = Vec::with_capacity(ts.len());
                for &(m, kb) in ts.iter() {
                    self.push_term(&mut acc, get(m), f64::from_bits(kb));
                }
                self.sum(acc)
            }
            Node::Prod(fs) => {
                let mut coeff = 1.0;
                let mut acc = Vec::with_capacity(fs.len());
                for &(b, e) in fs.iter() {
                    self.push_factor(&mut coeff, &mut acc, get(b), e);
                }
                self.prod(coeff, acc)
            }
            Node::Sin(a) => self.sin(get(a)),
            Node::Cos(a) => self.cos(get(a)),
        }
    }

    /// Replaces the variables `map` keys by the values, simultaneously, in each root.
    pub(crate) fn substitute(&mut self, roots: &[u32], map: &FxMap<u32, u32>) -> Vec<u32> {
        let mut new: FxMap<u32, u32> = FxMap::default();
        for id in self.reachable(roots) {
            let r = match self.node(id) {
                Node::Var(_) => *map.get(&id).unwrap_or(&id),
                Node::Const(_) => id,
                _ => self.rebuild(id, &new),
            };
            if r != id {
                new.insert(id, r);
            }
        }
        roots.iter().map(|r| *new.get(r).unwrap_or(r)).collect()
    }

    /// Each root with products of sums multiplied out (also inside sin/cos arguments
    /// and denominators, which stay denominators), like terms collected and the
    /// Pythagorean rules applied to the resulting sums.
    pub(crate) fn expand(&mut self, roots: &[u32]) -> Vec<u32> {
        let mut new: FxMap<u32, u32> = FxMap::default();
        for id in self.reachable(roots) {
            let r = match self.node(id).clone() {
                Node::Prod(fs) => self.expand_prod(&fs, &new),
                Node::Const(_) | Node::Var(_) => id,
                _ => self.rebuild(id, &new),
            };
            if r != id {
                new.insert(id, r);
            }
        }
        roots.iter().map(|r| *new.get(r).unwrap_or(r)).collect()
    }

    /// A product with already expanded bases `new[b]`, multiplied out.
    fn expand_prod(&mut self, fs: &[(u32, i32)], new: &FxMap<u32, u32>) -> u32 {
        let mut terms: Terms = vec![(ONE, 1.0)];
        for &(b, e) in fs {
            let eb = *new.get(&b).unwrap_or(&b);
            let sum_terms: Option<Terms> = match self.node(eb) {
                Node::Sum(ts) if e > 0 => {
                    Some(ts.iter().map(|&(m, kb)| (m, f64::from_bits(kb))).collect())
                }
                _ => None,
            };
            match sum_terms {
                Some(st) => {
                    for _ in 0..e {
                        let mut acc = Vec::with_capacity(terms.len() * st.len());
                        for &(m1, k1) in &terms {
                            for &(m2, k2) in &st {
                                let p = self.mul(m1, m2);
                                self.push_term(&mut acc, p, k1 * k2);
                            }
                        }
                        merge_terms(&mut acc);
                        terms = acc;
                    }
                }
                None => {
                    let f = self.powi(eb, e);
                    let mut acc = Vec::with_capacity(terms.len());
                    for &(m, k) in &terms {
                        let p = self.mul(m, f);
                        self.push_term(&mut acc, p, k);
                    }
                    merge_terms(&mut acc);
                    terms = acc;
                }
            }
        }
        self.sum(terms)
    }
}
