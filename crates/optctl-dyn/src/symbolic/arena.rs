//! The expression arena: hash-consed nodes, the per-thread "current" arena and the
//! [`Sym`] handle into it.
//!
//! Every node is stored once: building a node that is structurally equal to an existing
//! one returns the existing id, so structural equality of expressions is equality of
//! ids. A node only refers to nodes created before it, so ascending id order is a
//! topological order of the whole arena.

use std::cell::RefCell;
use std::collections::{HashMap, HashSet};
use std::hash::{BuildHasherDefault, Hasher};
use std::sync::atomic::{AtomicU32, Ordering};

/// Id of the constant 0 in every arena.
pub(crate) const ZERO: u32 = 0;
/// Id of the constant 1 in every arena; it doubles as the empty product, so the
/// constant part `c` of a sum is stored as the term `(ONE, c)`.
pub(crate) const ONE: u32 = 1;

/// A small, fast, non-cryptographic hasher (the multiplicative "Fx" hash) for the
/// arena's internal maps, whose keys are short runs of integers.
#[derive(Default, Clone, Copy)]
pub(crate) struct FxHasher {
    hash: u64,
}

const FX_SEED: u64 = 0x51_7c_c1_b7_27_22_0a_95;

impl FxHasher {
    #[inline]
    fn add(&mut self, word: u64) {
        self.hash = (self.hash.rotate_left(5) ^ word).wrapping_mul(FX_SEED);
    }
}

impl Hasher for FxHasher {
    #[inline]
    fn finish(&self) -> u64 {
        self.hash
    }
    #[inline]
    fn write(&mut self, bytes: &[u8]) {
        let mut chunks = bytes.chunks_exact(8);
        for c in &mut chunks {
            self.add(u64::from_le_bytes(c.try_into().expect("8-byte chunk")));
        }
        for &b in chunks.remainder() {
            self.add(u64::from(b));
        }
    }
    #[inline]
    fn write_u8(&mut self, i: u8) {
        self.add(u64::from(i));
    }
    #[inline]
    fn write_u32(&mut self, i: u32) {
        self.add(u64::from(i));
    }
    #[inline]
    fn write_i32(&mut self, i: i32) {
        self.add(u64::from(i as u32));
    }
    #[inline]
    fn write_u64(&mut self, i: u64) {
        self.add(i);
    }
    #[inline]
    fn write_usize(&mut self, i: usize) {
        self.add(i as u64);
    }
}

/// Hash map with the Fx hasher.
pub(crate) type FxMap<K, V> = HashMap<K, V, BuildHasherDefault<FxHasher>>;
/// Hash set with the Fx hasher.
pub(crate) type FxSet<K> = HashSet<K, BuildHasherDefault<FxHasher>>;

/// One expression node. Children are ids of earlier nodes of the same arena.
///
/// Canonical forms (maintained by the constructors in `simplify.rs`):
/// - `Sum`: a linear combination `sum_i k_i * m_i` of distinct monomials `m_i`, sorted by
///   id, all `k_i != 0`; a monomial is never a constant other than [`ONE`] (the constant
///   term) and never a `Sum`. At least two terms, or one term with `k != 1` that is not
///   the constant term.
/// - `Prod`: `prod_i b_i^e_i` of distinct bases sorted by id, all `e_i != 0`; a base is
///   never a constant, a `Prod` or a one-term sum (its coefficient is pulled out), and a
///   base that is a sum has a positive leading (first non-constant) coefficient. At least
///   two factors, or one factor with `e != 1`.
/// - `Sin`/`Cos`: the argument is never a constant and has a positive leading
///   coefficient (`sin(-x) = -sin x`, `cos(-x) = cos x`).
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub(crate) enum Node {
    /// A constant, as `f64` bits (`-0.0` is stored as `0.0`).
    Const(u64),
    /// A named variable, as an index into the arena's name table.
    Var(u32),
    /// `sum (monomial id, coefficient bits)`.
    Sum(Box<[(u32, u64)]>),
    /// `prod (base id, integer exponent)`.
    Prod(Box<[(u32, i32)]>),
    /// `sin(argument id)`.
    Sin(u32),
    /// `cos(argument id)`.
    Cos(u32),
}

/// The bits a constant is stored with (normalizes `-0.0` and NaN payloads).
#[inline]
pub(crate) fn const_bits(v: f64) -> u64 {
    if v == 0.0 {
        0
    } else if v.is_nan() {
        f64::NAN.to_bits()
    } else {
        v.to_bits()
    }
}

/// An expression arena: the node table plus the hash-consing map.
pub(crate) struct Arena {
    /// Identifies this arena; every [`Sym`] carries the tag of the arena it lives in.
    pub(crate) tag: u32,
    pub(crate) nodes: Vec<Node>,
    map: FxMap<Node, u32>,
    names: Vec<Box<str>>,
    name_ids: FxMap<Box<str>, u32>,
}

static NEXT_TAG: AtomicU32 = AtomicU32::new(1);

impl Arena {
    fn new() -> Self {
        let mut a = Arena {
            tag: NEXT_TAG.fetch_add(1, Ordering::Relaxed),
            nodes: Vec::new(),
            map: FxMap::default(),
            names: Vec::new(),
            name_ids: FxMap::default(),
        };
        let z = a.intern(Node::Const(const_bits(0.0)));
        let o = a.intern(Node::Const(const_bits(1.0)));
        debug_assert_eq!((z, o), (ZERO, ONE));
        a
    }

    /// The node with id `id`.
    #[inline]
    pub(crate) fn node(&self, id: u32) -> &Node {
        &self.nodes[id as usize]
    }

    /// The id of `node`, creating it if it does not exist yet.
    pub(crate) fn intern(&mut self, node: Node) -> u32 {
        if let Some(&id) = self.map.get(&node) {
            return id;
        }
        let id = u32::try_from(self.nodes.len()).expect("symbolic arena exceeds u32 ids");
        self.nodes.push(node.clone());
        self.map.insert(node, id);
        id
    }

    /// The id of `node` if it exists, without creating it.
    pub(crate) fn lookup(&self, node: &Node) -> Option<u32> {
        self.map.get(node).copied()
    }

    /// The constant `v`.
    pub(crate) fn constant(&mut self, v: f64) -> u32 {
        let bits = const_bits(v);
        if bits == 0 {
            ZERO
        } else if bits == 1.0f64.to_bits() {
            ONE
        } else {
            self.intern(Node::Const(bits))
        }
    }

    /// The value of a constant node.
    #[inline]
    pub(crate) fn const_value(&self, id: u32) -> Option<f64> {
        match self.node(id) {
            Node::Const(b) => Some(f64::from_bits(*b)),
            _ => None,
        }
    }

    /// The variable called `name`.
    pub(crate) fn var(&mut self, name: &str) -> u32 {
        let idx = match self.name_ids.get(name) {
            Some(&i) => i,
            None => {
                let i = u32::try_from(self.names.len()).expect("too many symbolic variables");
                self.names.push(name.into());
                self.name_ids.insert(name.into(), i);
                i
            }
        };
        self.intern(Node::Var(idx))
    }

    /// The name of variable number `idx`.
    #[inline]
    pub(crate) fn name(&self, idx: u32) -> &str {
        &self.names[idx as usize]
    }

    /// The children of node `id` (bases, monomials or argument), in order.
    pub(crate) fn children(&self, id: u32) -> Vec<u32> {
        match self.node(id) {
            Node::Const(_) | Node::Var(_) => Vec::new(),
            Node::Sum(ts) => ts.iter().map(|t| t.0).collect(),
            Node::Prod(fs) => fs.iter().map(|f| f.0).collect(),
            Node::Sin(a) | Node::Cos(a) => vec![*a],
        }
    }

    /// All node ids reachable from `roots` (roots included), ascending, which is a
    /// topological order (children before parents).
    pub(crate) fn reachable(&self, roots: &[u32]) -> Vec<u32> {
        let mut seen: FxSet<u32> = FxSet::default();
        let mut stack: Vec<u32> = roots.to_vec();
        while let Some(id) = stack.pop() {
            if !seen.insert(id) {
                continue;
            }
            match self.node(id) {
                Node::Const(_) | Node::Var(_) => {}
                Node::Sum(ts) => stack.extend(ts.iter().map(|t| t.0)),
                Node::Prod(fs) => stack.extend(fs.iter().map(|f| f.0)),
                Node::Sin(a) | Node::Cos(a) => stack.push(*a),
            }
        }
        let mut ids: Vec<u32> = seen.into_iter().collect();
        ids.sort_unstable();
        ids
    }

    /// The handle of node `id` in this arena.
    #[inline]
    pub(crate) fn sym(&self, id: u32) -> Sym {
        Sym { id, tag: self.tag }
    }

    /// The node id of `s`, panicking if `s` belongs to another arena.
    #[inline]
    pub(crate) fn id(&self, s: Sym) -> u32 {
        assert!(
            s.tag == self.tag,
            "symbolic expression used outside the arena that created it \
             (another thread, or before `reset`/`with_fresh_arena`)"
        );
        s.id
    }
}

thread_local! {
    static CURRENT: RefCell<Arena> = RefCell::new(Arena::new());
}

/// Runs `f` with mutable access to this thread's current arena.
#[inline]
pub(crate) fn with_mut<R>(f: impl FnOnce(&mut Arena) -> R) -> R {
    CURRENT.with(|a| f(&mut a.borrow_mut()))
}

/// Runs `f` with shared access to this thread's current arena.
#[inline]
pub(crate) fn with<R>(f: impl FnOnce(&Arena) -> R) -> R {
    CURRENT.with(|a| f(&a.borrow()))
}

/// A symbolic scalar expression: a `Copy` handle (node id plus arena tag) into the
/// current thread's expression arena.
///
/// Equality (`==`) is structural equality, which hash-consing makes an id comparison:
/// two handles are equal iff they denote the same canonical expression. Numerically
/// equal but structurally different expressions compare unequal. A handle is only valid
/// on the thread that created it and until that thread's arena is replaced by
/// [`reset`] or [`with_fresh_arena`]; using it elsewhere panics.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Sym {
    pub(crate) id: u32,
    pub(crate) tag: u32,
}

impl Sym {
    /// The node id of this expression in its arena (ids ascend in creation order; a
    /// node's operands always have smaller ids).
    pub fn id(self) -> u32 {
        self.id
    }
}

/// Number of nodes in the current thread's arena (including the constants 0 and 1
/// that every arena starts with).
pub fn arena_len() -> usize {
    with(|a| a.nodes.len())
}

/// Replaces the current thread's arena by an empty one, freeing all nodes. Every
/// existing [`Sym`] of this thread becomes invalid (using one panics).
pub fn reset() {
    CURRENT.with(|a| *a.borrow_mut() = Arena::new());
}

/// Runs `f` with an empty arena as this thread's current arena and restores the
/// previous arena afterwards (also when `f` panics). Handles created inside are
/// invalid after the call; handles from outside are invalid inside. Return plain data
/// (numbers, strings, generated code) from `f`, not [`Sym`]s.
pub fn with_fresh_arena<R>(f: impl FnOnce() -> R) -> R {
    struct Restore(Option<Arena>);
    impl Drop for Restore {
        fn drop(&mut self) {
            if let Some(old) = self.0.take() {
                CURRENT.with(|a| *a.borrow_mut() = old);
            }
        }
    }
    let old = CURRENT.with(|a| std::mem::replace(&mut *a.borrow_mut(), Arena::new()));
    let _restore = Restore(Some(old));
    f()
}
