//! Common-subexpression elimination: turning a set of output expressions into a
//! straight-line program.
//!
//! Hash-consing already shares equal subexpressions in the DAG. This pass orders the
//! nodes reachable from the outputs topologically and decides which ones get a
//! temporary: every node used more than once, every `sin`/`cos` (expensive), and any
//! node whose inlined form would exceed [`MAX_INLINE_OPS`] operations. All other nodes
//! are inlined into their single user, so each node is computed exactly once. When
//! both `sin x` and `cos x` occur they are computed by one `sin_cos` call, and `x` then
//! counts as used once.

use super::arena::{self, Arena, FxMap, Node, ONE, Sym};
use super::print::{Printer, Style};

/// Largest number of arithmetic operations inlined into one expression before a
/// temporary is introduced (keeps generated lines readable and shallow).
pub const MAX_INLINE_OPS: usize = 24;

/// A straight-line program computing a list of output expressions: the temporaries in
/// evaluation order, then the outputs in terms of temporaries and inputs.
#[derive(Clone, Debug)]
pub struct Program {
    pub(crate) tag: u32,
    pub(crate) outputs: Vec<u32>,
    /// Nodes that get a temporary, in evaluation (ascending id) order.
    pub(crate) temps: Vec<u32>,
    /// For a `sin x` or `cos x` node whose partner of the same argument also occurs:
    /// `(sin x id, cos x id)`; both are temporaries, computed by one `sin_cos`.
    pub(crate) sin_cos: FxMap<u32, (u32, u32)>,
    ops: OpCounts,
}

/// Operation counts of a straight-line program, as emitted by the code generators.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OpCounts {
    /// Additions and subtractions.
    pub add: usize,
    /// Multiplications (including by coefficients).
    pub mul: usize,
    /// Divisions.
    pub div: usize,
    /// Integer powers `powi` (exponent magnitude at least 2).
    pub powi: usize,
    /// Calls of `sin`, `cos` or `sin_cos` (a `sin_cos` pair counts once).
    pub trig: usize,
    /// Temporaries (`let` bindings; a `sin_cos` pair counts as two).
    pub temporaries: usize,
}

impl Program {
    /// Common-subexpression elimination of `outputs` (see the module documentation).
    pub fn new(outputs: &[Sym]) -> Program {
        arena::with(|a| {
            let outs: Vec<u32> = outputs.iter().map(|&s| a.id(s)).collect();
            Self::build(a, outs)
        })
    }

    fn build(a: &Arena, outputs: Vec<u32>) -> Program {
        let order = a.reachable(&outputs);
        let interior = |id: u32| !matches!(a.node(id), Node::Const(_) | Node::Var(_));
        // sin/cos pairs of the same argument.
        let mut sin_of: FxMap<u32, u32> = FxMap::default();
        let mut cos_of: FxMap<u32, u32> = FxMap::default();
        for &id in &order {
            match a.node(id) {
                Node::Sin(x) => {
                    sin_of.insert(*x, id);
                }
                Node::Cos(x) => {
                    cos_of.insert(*x, id);
                }
                _ => {}
            }
        }
        let mut sin_cos: FxMap<u32, (u32, u32)> = FxMap::default();
        for (x, &s) in &sin_of {
            if let Some(&c) = cos_of.get(x) {
                sin_cos.insert(s, (s, c));
                sin_cos.insert(c, (s, c));
            }
        }
        // Use counts.
        let mut uses: FxMap<u32, usize> = FxMap::default();
        for &o in &outputs {
            *uses.entry(o).or_default() += 1;
        }
        for &id in &order {
            match a.node(id) {
                Node::Cos(x) if sin_of.contains_key(x) => {} // counted with its sin
                _ => {
                    for c in a.children(id) {
                        *uses.entry(c).or_default() += 1;
                    }
                }
            }
        }
        // Temporaries and inline weights.
        let mut weight: FxMap<u32, usize> = FxMap::default();
        let mut temps = Vec::new();
        let mut ops = OpCounts::default();
        for &id in &order {
            if !interior(id) {
                continue;
            }
            let own = own_ops(a, id, &sin_of, &mut ops);
            let inl: usize = own
                + a.children(id)
                    .iter()
                    .map(|c| weight.get(c).copied().unwrap_or(0))
                    .sum::<usize>();
            let is_trig = matches!(a.node(id), Node::Sin(_) | Node::Cos(_));
            if uses.get(&id).copied().unwrap_or(0) > 1 || is_trig || inl > MAX_INLINE_OPS {
                temps.push(id);
            } else {
                weight.insert(id, inl);
            }
        }
        ops.temporaries = temps.len();
        Program {
            tag: a.tag,
            outputs,
            temps,
            sin_cos,
            ops,
        }
    }

    /// The output expressions, in order.
    pub fn outputs(&self) -> Vec<Sym> {
        self.outputs
            .iter()
            .map(|&id| Sym { id, tag: self.tag })
            .collect()
    }

    /// The subexpressions that get a temporary, in evaluation order.
    pub fn temporaries(&self) -> Vec<Sym> {
        self.temps
            .iter()
            .map(|&id| Sym { id, tag: self.tag })
            .collect()
    }

    /// Operation counts of the program as emitted.
    pub fn ops(&self) -> OpCounts {
        self.ops
    }

    /// The program as text, one assignment per line: `t0 = sin(q0)`, ...,
    /// `out[0] = ...`. Temporaries are named `t0, t1, ...` in evaluation order.
    pub fn to_text(&self) -> String {
        arena::with(|a| {
            assert_eq!(
                a.tag, self.tag,
                "program used outside the arena that created it"
            );
            let mut names: FxMap<u32, String> = FxMap::default();
            let mut out = String::new();
            for (i, &id) in self.temps.iter().enumerate() {
                let rhs = Printer {
                    arena: a,
                    style: Style::Text,
                    names: &names,
                }
                .render(id)
                .0;
                out.push_str(&format!("t{i} = {rhs}\n"));
                names.insert(id, format!("t{i}"));
            }
            let p = Printer {
                arena: a,
                style: Style::Text,
                names: &names,
            };
            for (i, &o) in self.outputs.iter().enumerate() {
                out.push_str(&format!("out[{i}] = {}\n", p.render(o).0));
            }
            out
        })
    }
}

/// Operations node `id` itself contributes when emitted (children excluded); adds them
/// to `ops` and returns their number.
fn own_ops(a: &Arena, id: u32, sin_of: &FxMap<u32, u32>, ops: &mut OpCounts) -> usize {
    let before = *ops;
    match a.node(id) {
        Node::Sum(ts) => {
            ops.add += ts.len() - 1;
            ops.mul += ts
                .iter()
                .filter(|&&(m, k)| m != ONE && f64::from_bits(k).abs() != 1.0)
                .count();
            if ts.len() == 1 && f64::from_bits(ts[0].1) == -1.0 {
                ops.add += 1; // negation
            }
        }
        Node::Prod(fs) => {
            let num = fs.iter().filter(|f| f.1 > 0).count();
            let den = fs.len() - num;
            ops.mul += num.saturating_sub(1) + den.saturating_sub(1);
            ops.div += usize::from(den > 0);
            ops.powi += fs.iter().filter(|f| f.1.abs() >= 2).count();
        }
        Node::Sin(_) => ops.trig += 1,
        Node::Cos(x) => ops.trig += usize::from(!sin_of.contains_key(x)),
        Node::Const(_) | Node::Var(_) => {}
    }
    (ops.add - before.add)
        + (ops.mul - before.mul)
        + (ops.div - before.div)
        + (ops.powi - before.powi)
        + (ops.trig - before.trig)
}
