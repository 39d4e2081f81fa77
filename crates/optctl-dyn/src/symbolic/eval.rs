//! Numeric evaluation and differentiation of expressions.

use super::arena::{Arena, FxMap, Node, ONE, ZERO};

/// Evaluates the nodes reachable from `roots` in topological order, given the value of
/// every variable node in `vars` (keyed by node id). Returns the root values.
pub(crate) fn eval_ids(arena: &Arena, roots: &[u32], vars: &FxMap<u32, f64>) -> Vec<f64> {
    let order = arena.reachable(roots);
    let mut val: FxMap<u32, f64> = FxMap::default();
    val.reserve(order.len());
    for id in order {
        let v = match arena.node(id) {
            Node::Const(b) => f64::from_bits(*b),
            Node::Var(_) => vars[&id],
            Node::Sum(ts) => ts.iter().map(|&(m, k)| f64::from_bits(k) * val[&m]).sum(),
            Node::Prod(fs) => fs.iter().map(|&(b, e)| power(val[&b], e)).product(),
            Node::Sin(a) => val[a].sin(),
            Node::Cos(a) => val[a].cos(),
        };
        val.insert(id, v);
    }
    roots.iter().map(|r| val[r]).collect()
}

/// `x^e`, the way generated code computes it (`powi`, reciprocal for `e < 0`).
#[inline]
pub(crate) fn power(x: f64, e: i32) -> f64 {
    match e {
        1 => x,
        -1 => 1.0 / x,
        _ if e > 0 => x.powi(e),
        _ => 1.0 / x.powi(-e),
    }
}

/// The names of the variables reachable from `roots`, with their node ids.
pub(crate) fn free_vars(arena: &Arena, roots: &[u32]) -> Vec<(u32, String)> {
    arena
        .reachable(roots)
        .into_iter()
        .filter_map(|id| match arena.node(id) {
            Node::Var(n) => Some((id, arena.name(*n).to_string())),
            _ => None,
        })
        .collect()
}

impl Arena {
    /// The derivative of each root with respect to the variable node `var`.
    pub(crate) fn diff(&mut self, roots: &[u32], var: u32) -> Vec<u32> {
        // d[id] for nodes that depend on `var`; absent means derivative zero.
        let mut d: FxMap<u32, u32> = FxMap::default();
        for id in self.reachable(roots) {
            let dv = match self.node(id).clone() {
                Node::Const(_) => ZERO,
                Node::Var(_) => {
                    if id == var {
                        ONE
                    } else {
                        ZERO
                    }
                }
                Node::Sum(ts) => {
                    let mut acc = Vec::new();
                    for &(m, k) in ts.iter() {
                        if let Some(&dm) = d.get(&m) {
                            self.push_term(&mut acc, dm, f64::from_bits(k));
                        }
                    }
                    self.sum(acc)
                }
                Node::Prod(fs) => {
                    // d prod b_i^e_i = sum_i e_i b_i^(e_i - 1) db_i prod_{j != i} b_j^e_j
                    let mut acc = Vec::new();
                    for (i, &(b, e)) in fs.iter().enumerate() {
                        let Some(&db) = d.get(&b) else { continue };
                        let mut coeff = f64::from(e);
                        let mut f = Vec::with_capacity(fs.len() + 1);
                        for (j, &(bj, ej)) in fs.iter().enumerate() {
                            let ej = if i == j { ej - 1 } else { ej };
                            if ej != 0 {
                                self.push_factor(&mut coeff, &mut f, bj, ej);
                            }
                        }
                        self.push_factor(&mut coeff, &mut f, db, 1);
                        let t = self.prod(coeff, f);
                        self.push_term(&mut acc, t, 1.0);
                    }
                    self.sum(acc)
                }
                Node::Sin(a) => match d.get(&a) {
                    Some(&da) => {
                        let c = self.cos(a);
                        self.mul(c, da)
                    }
                    None => ZERO,
                },
                Node::Cos(a) => match d.get(&a) {
                    Some(&da) => {
                        let s = self.sin(a);
                        let t = self.mul(s, da);
                        self.neg(t)
                    }
                    None => ZERO,
                },
            };
            if dv != ZERO {
                d.insert(id, dv);
            }
        }
        roots.iter().map(|r| *d.get(r).unwrap_or(&ZERO)).collect()
    }
}
