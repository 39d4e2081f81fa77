//! Which writes of a coupled recursion store and which add.
//!
//! A recursion over body pairs puts each full entry `X_ij` into `P' X P` at `(c_i, c_j)`
//! (with the weight `mult_i mult_j`). Several pairs can meet in one coordinate entry, so
//! the simple scheme zeroes every written entry and then adds each put. The visiting order
//! of a recursion is fixed by the tree, so the first put of each entry is known when the
//! model is built: that put stores (no zeroing, no read), the later ones add; the sums are
//! formed in the same order as before (`0 + a + b ...`), so the results are the same
//! numbers. Per body `i` the plan holds a 64-bit mask whose bit `d` says whether the `d`-th
//! put of `i`'s iteration is a first write; an entry whose first put comes later than the
//! 64th of its iteration, or that one put writes twice (`(c_i, c_j)` and `(c_j, c_i)` with
//! `c_i = c_j`, a mimic joint below the joint it follows), is zeroed and only added to.

use super::Model;
use crate::scalar::Scalar;
use nalgebra::DMatrix;

/// The first-write masks of one visiting order and the entries it must zero.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub(crate) struct WritePlan {
    /// Per body: bit `d` set when the `d`-th put of the body's iteration stores.
    first: Vec<u64>,
    /// Storage indices (column-major) zeroed before the pass; their puts all add.
    zero: Vec<usize>,
}

impl WritePlan {
    /// The plan of puts visited as `puts(i)` for `i = n-1, ..., 0` (`(row body, column
    /// body)` pairs of `i`'s iteration in order), for `nc` coordinates `coord`.
    /// `symmetric`: each put also writes the transposed entry.
    fn build(
        coord: &[usize],
        nc: usize,
        symmetric: bool,
        puts: impl Fn(usize) -> Vec<(usize, usize)>,
    ) -> WritePlan {
        let n = coord.len();
        let index = |a: usize, b: usize| (coord[a] + coord[b] * nc, coord[b] + coord[a] * nc);
        // Entries that one put writes twice only add.
        let mut zeroed = vec![false; nc * nc];
        if symmetric {
            for i in 0..n {
                for (a, b) in puts(i) {
                    if a != b && coord[a] == coord[b] {
                        zeroed[index(a, b).0] = true;
                    }
                }
            }
        }
        let mut seen = vec![false; nc * nc];
        let mut first = vec![0u64; n];
        for i in (0..n).rev() {
            for (d, (a, b)) in puts(i).into_iter().enumerate() {
                let (k, l) = index(a, b);
                if zeroed[k] || std::mem::replace(&mut seen[k], true) {
                    continue;
                }
                if symmetric {
                    seen[l] = true;
                }
                if d < 64 {
                    first[i] |= 1 << d;
                } else {
                    zeroed[k] = true;
                    zeroed[l] |= symmetric;
                }
            }
        }
        let zero = (0..nc * nc).filter(|&k| zeroed[k]).collect();
        WritePlan { first, zero }
    }

    /// The order of the `Mdot` pass (symmetric; the CRBA's too): body `i`, then its
    /// ancestors from the parent to the root, `(i, i), (i, p(i)), (i, p(p(i))), ...`.
    pub(crate) fn tree(coord: &[usize], nc: usize, parents: &[Option<usize>]) -> WritePlan {
        WritePlan::build(coord, nc, true, |i| {
            let mut v = vec![(i, i)];
            let mut a = parents[i];
            while let Some(j) = a {
                v.push((i, j));
                a = parents[j];
            }
            v
        })
    }
}

/// Planned writes of a coordinate matrix (see the module text); without coupling (`C`
/// false) plain stores at `(i, j)`, as before.
impl<T: Scalar> Model<T> {
    /// Zeroes the entries of `out` that the plan only adds to.
    #[inline(always)]
    pub(crate) fn begin_planned<const C: bool>(&self, plan: &WritePlan, out: &mut DMatrix<T>) {
        if C {
            super::zero_entries(out.as_mut_slice(), &plan.zero);
        }
    }
    /// Body `i`'s first-write mask: bit `d` for its `d`-th put (0 when not coupled).
    #[inline(always)]
    pub(crate) fn first_writes<const C: bool>(&self, plan: &WritePlan, i: usize) -> u64 {
        if C { plan.first[i] } else { 0 }
    }
    /// Entry `(i, j)` of a full joint matrix into `out = P' X P`: stores
    /// `mult_i mult_j value` at `(c_i, c_j)` when `first`, else adds it.
    #[inline(always)]
    pub(crate) fn write_entry<const C: bool>(
        &self,
        out: &mut DMatrix<T>,
        i: usize,
        j: usize,
        value: T,
        first: bool,
    ) {
        if C {
            let (k, _, w) = self.coupled_pair(out.nrows(), i, j);
            let s = out.as_mut_slice();
            s[k] = if first { T::zero() } else { s[k] } + w * value;
        } else {
            out[(i, j)] = value;
        }
    }
    /// Entries `(i, j)` and `(j, i)` (`i != j`) of two symmetric full joint matrices,
    /// `u` into `a` and `v` into `b`, into `P' A P` and `P' B P` with one lookup (`M` and
    /// `Mdot` of one pass): [`Model::write_entry`] at `(c_i, c_j)` and `(c_j, c_i)`.
    #[inline(always)]
    pub(crate) fn write_symmetric2<const C: bool>(
        &self,
        (a, b): (&mut DMatrix<T>, &mut DMatrix<T>),
        i: usize,
        j: usize,
        (u, v): (T, T),
        first: bool,
    ) {
        if C {
            let (k, l, w) = self.coupled_pair(a.nrows(), i, j);
            let (sa, sb) = (a.as_mut_slice(), b.as_mut_slice());
            let (wu, wv) = (w * u, w * v);
            sa[k] = if first { T::zero() } else { sa[k] } + wu;
            sa[l] = if first { T::zero() } else { sa[l] } + wu;
            sb[k] = if first { T::zero() } else { sb[k] } + wv;
            sb[l] = if first { T::zero() } else { sb[l] } + wv;
        } else {
            a[(i, j)] = u;
            a[(j, i)] = u;
            b[(i, j)] = v;
            b[(j, i)] = v;
        }
    }
}
