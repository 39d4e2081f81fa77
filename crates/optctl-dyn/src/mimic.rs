//! Mimic joints: joints whose position follows another joint's, `q_m = multiplier * q_s +
//! offset` (URDF `<mimic joint multiplier offset>`), so that `qd_m = multiplier * qd_s`
//! and `qdd_m = multiplier * qdd_s`.
//!
//! In [`MimicMode::Coupled`] (the default) a model's coordinates are its independent
//! joints only: with `P` the constant `nbodies x dof` matrix of multipliers (row `i` has
//! the multiplier of body `i`'s joint in the column of the coordinate it follows), the
//! joint positions are `q_full = P q + o` and every term is reduced, `tau_r = P' tau`,
//! `M_r = P' M P`, `C_r = P' C P`, `G_r = P' G`, `Mdot_r = P' Mdot P`, `Y_r = P' Y`. The
//! algorithms do this inside their recursions: a follower's motion subspace enters with
//! its multiplier and its projections are added to its source coordinate, so no full
//! matrix is formed. `C_r` stays Christoffel-consistent (`Mdot_r - 2 C_r` is skew, since
//! `P` is constant). In [`MimicMode::Independent`] every mimic joint is a coordinate of
//! its own (Pinocchio's default).
//!
//! Chains of mimics are flattened (`q_a = m1 q_b + o1`, `q_b = m2 q_c + o2` gives
//! `q_a = m1 m2 q_c + m1 o2 + o1`); the followed joint may be anywhere in the tree. A
//! cycle, a joint that mimics itself, or a mimic of a joint that is not a moving joint of
//! the model is an error naming the joints.

use crate::error::ModelError;
use crate::model::{JointLimits, Model};
use crate::scalar::Scalar;
use nalgebra::DMatrix;

/// How a URDF's `<mimic>` elements are read.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum MimicMode {
    /// The model's coordinates are the independent joints; mimic joints follow them.
    #[default]
    Coupled,
    /// Every mimic joint is a coordinate of its own; `<mimic>` is ignored.
    Independent,
}

impl MimicMode {
    /// `"coupled"` or `"independent"`.
    pub fn as_str(self) -> &'static str {
        match self {
            MimicMode::Coupled => "coupled",
            MimicMode::Independent => "independent",
        }
    }
}

impl std::str::FromStr for MimicMode {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "coupled" => Ok(MimicMode::Coupled),
            "independent" => Ok(MimicMode::Independent),
            other => Err(format!(
                "unknown mimic mode '{other}' (expected coupled or independent)"
            )),
        }
    }
}

/// A body's `<mimic>` as written: it follows `joint` with `multiplier` and `offset`.
#[derive(Clone, Debug, PartialEq)]
pub struct MimicSpec {
    /// The joint followed (a moving joint of the model).
    pub joint: String,
    /// `q_m = multiplier * q_joint + offset` (URDF default 1).
    pub multiplier: f64,
    /// URDF default 0.
    pub offset: f64,
}

/// One mimic joint of a coupled model, flattened onto the coordinate it follows.
#[derive(Clone, Debug, PartialEq)]
pub struct MimicJoint {
    /// The mimic joint.
    pub joint: String,
    /// The independent joint (a coordinate of the model) it follows, after flattening.
    pub follows: String,
    /// Flattened multiplier: `q_joint = multiplier * q_follows + offset`.
    pub multiplier: f64,
    /// Flattened offset.
    pub offset: f64,
}

/// The map from a model's coordinates to its joints (`q_i = mult_i q_{coord_i} + offset_i`
/// for body `i`), with the coordinates' names and limits.
#[derive(Clone, Debug)]
pub(crate) struct Coupling<T: Scalar = f64> {
    /// Whether any joint follows another (else the map is the identity).
    pub(crate) coupled: bool,
    /// Per body: the coordinate of its joint, the multiplier on it and the offset (one
    /// entry, so that each lookup in the recursions is one load).
    pub(crate) map: Vec<(usize, T, T)>,
    /// The revolute joints whose sine and cosine are not `(mult_i sin q_c, cos q_c)` of
    /// their coordinate's (a multiplier other than 1 or -1, an offset, or a coordinate
    /// that slides): the kinematics evaluate them from `q_i` itself.
    pub(crate) own_trig: Vec<usize>,
    /// Storage indices (column-major, `dof x dof`) of the entries of `P' X P` that the
    /// recursions write for a joint matrix `X` (`M`, `C`, `Mdot`): `(c_i, c_j)` and
    /// `(c_j, c_i)` for every body `j` in the subtree of body `i`. The others stay zero, so
    /// a coupled pass zeroes only these before accumulating; empty when they are most of
    /// the matrix (it is then zeroed whole).
    pub(crate) pattern: Vec<usize>,
    /// Per body `j`: the end (exclusive) of the run of consecutive bodies from `j` whose
    /// joints share `j`'s coordinate (`j + 1` without coupling). A pass that pairs body
    /// `i` with a range of bodies sums each run's vectors and pairs once per run.
    pub(crate) run_end: Vec<usize>,
    /// Per body: whether no other body of its coordinate is an ancestor or a descendant
    /// of it. Such a body is the only one of its coordinate on any path to the root, so a
    /// pass that writes one output per (body on the path, body) pair stores its value
    /// instead of adding it.
    pub(crate) alone: Vec<bool>,
    /// Per body `i` of a run (see `run_end`) of two or more bodies whose paths to the
    /// root all leave the run at one body `e`: `Some(e)`. The CRBA carries the run's
    /// forces up to `e` one by one, and from there as one sum.
    pub(crate) run_exit: Vec<Option<usize>>,
    /// The number of leading bodies that are coordinates `0, 1, ...` themselves (every
    /// body without coupling): body `i` below it has coordinate `i`, multiplier 1, offset 0.
    pub(crate) plain_prefix: usize,
    /// Per body: whether it is the last body (highest index) of its coordinate, the first
    /// of them that a backward pass reaches: [`Model::put`] stores its value, the others
    /// add theirs, so no zeroing before the pass.
    pub(crate) coord_last: Vec<bool>,
    /// Whether the CRBA and `Mdot` (which call [`Model::begin_run_matrix`]) write each entry
    /// of their coordinate matrices once, apart from a run's diagonal entry: each
    /// coordinate's bodies form one run (`run_end`), and the bodies of a run are siblings
    /// (children of one body), as in a gripper whose fingers follow one joint. Their
    /// writes then store and nothing is zeroed first (a run's diagonal entry: the CRBA sums
    /// it and writes once; `Mdot` stores the run's last body's term and adds the others).
    pub(crate) store_matrix: bool,
    /// Per body: whether the CRBA writes its entries as without coupling. It is a body of
    /// the plain prefix (its coordinate is its own index, multiplier 1, and so are its
    /// ancestors'), the only body of its coordinate, and `store_matrix` holds (each entry
    /// is written once), so its entries `(i, j)`, `(j, i)` and `(i, i)` are stored
    /// directly, without a lookup or a test.
    pub(crate) solo: Vec<bool>,
    /// The body whose joint is coordinate `c`.
    pub(crate) coord_body: Vec<usize>,
    /// Names of the coordinates (their joints' names).
    pub(crate) names: Vec<String>,
    /// Limits of the coordinates.
    pub(crate) limits: Vec<JointLimits>,
    /// The mimic joints, in body order.
    pub(crate) mimics: Vec<MimicJoint>,
    /// The sparsity of `M` in coordinates for the tree Cholesky factorization: the body
    /// tree without coupling; with coupling the elimination tree of `pattern`
    /// ([`elimination_tree`]).
    pub(crate) parents: Vec<Option<usize>>,
}

/// The elimination tree of a symmetric `n x n` sparsity pattern (storage indices
/// `r + c n`) for the factorization `H = L' D L` of [`tree_cholesky_solve`]
/// (crate::algorithms::forward), which eliminates the last index first: the parent of `k`
/// is the largest `a < k` with `L_ka` structurally nonzero, and eliminating `k` adds the
/// rest of its row to its parent's (the fill-in), so that every nonzero of row `k` of `L`
/// lies on the path from `k` to the root (George and Liu, "Computer Solution of Large
/// Sparse Positive Definite Systems", sec. 5.1; for a body tree without coupling this is
/// the tree itself, RBDA sec. 6.5).
fn elimination_tree(n: usize, pattern: &[usize]) -> Vec<Option<usize>> {
    let mut rows: Vec<Vec<usize>> = vec![Vec::new(); n];
    for &k in pattern {
        let (r, c) = (k % n, k / n);
        if c < r {
            rows[r].push(c);
        }
    }
    let mut parents = vec![None; n];
    for k in (0..n).rev() {
        let mut row = std::mem::take(&mut rows[k]);
        row.sort_unstable();
        row.dedup();
        if let Some(p) = row.pop() {
            parents[k] = Some(p);
            rows[p].extend(row);
        }
    }
    parents
}

impl Coupling<f64> {
    /// Resolves the bodies' `<mimic>` specs (flattening chains) against the joint names.
    pub(crate) fn resolve(
        file: &str,
        joint_names: &[String],
        limits: &[JointLimits],
        body_parents: &[Option<usize>],
        revolute: &[bool],
        specs: &[Option<MimicSpec>],
    ) -> Result<Self, ModelError> {
        let n = joint_names.len();
        let err = |joint: &str, reason: String| ModelError::MimicJoint {
            file: file.to_string(),
            joint: joint.to_string(),
            reason,
        };
        // Direct source of each body.
        let mut direct: Vec<Option<(usize, f64, f64)>> = vec![None; n];
        for (i, spec) in specs.iter().enumerate() {
            let Some(s) = spec else { continue };
            if s.joint == joint_names[i] {
                return Err(err(&joint_names[i], "it mimics itself".into()));
            }
            let Some(src) = joint_names.iter().position(|j| *j == s.joint) else {
                return Err(err(
                    &joint_names[i],
                    format!(
                        "it mimics '{}', which is not a moving joint of the model",
                        s.joint
                    ),
                ));
            };
            if !(s.multiplier.is_finite() && s.offset.is_finite()) {
                return Err(err(
                    &joint_names[i],
                    "the multiplier and offset must be finite".into(),
                ));
            }
            direct[i] = Some((src, s.multiplier, s.offset));
        }
        // Flatten: follow each chain to its independent joint.
        let mut root = vec![(0usize, 1.0f64, 0.0f64); n];
        for i in 0..n {
            let (mut k, mut m, mut o) = (i, 1.0, 0.0);
            let mut path = vec![i];
            while let Some((src, mk, ok)) = direct[k] {
                // q_k = mk q_src + ok, q_i = m q_k + o.
                o += m * ok;
                m *= mk;
                k = src;
                if path.contains(&k) {
                    let names: Vec<&str> = path
                        .iter()
                        .chain(std::iter::once(&k))
                        .map(|&b| joint_names[b].as_str())
                        .collect();
                    return Err(err(
                        &joint_names[i],
                        format!("the mimic joints form a cycle: {}", names.join(" -> ")),
                    ));
                }
                path.push(k);
            }
            root[i] = (k, m, o);
        }
        let coord_body: Vec<usize> = (0..n).filter(|&i| direct[i].is_none()).collect();
        let mut index_of = vec![usize::MAX; n];
        for (c, &b) in coord_body.iter().enumerate() {
            index_of[b] = c;
        }
        let coord: Vec<usize> = root.iter().map(|r| index_of[r.0]).collect();
        let mult: Vec<f64> = root.iter().map(|r| r.1).collect();
        let offset: Vec<f64> = root.iter().map(|r| r.2).collect();
        let mut coord_limits: Vec<JointLimits> = coord_body.iter().map(|&b| limits[b]).collect();
        for i in 0..n {
            if direct[i].is_none() || mult[i] == 0.0 {
                continue;
            }
            // q_i = m q_c + o in [lo_i, hi_i]  <=>  q_c in [(lo_i - o) / m, (hi_i - o) / m].
            let (m, o, l) = (mult[i], offset[i], limits[i]);
            let (mut lo, mut hi) = ((l.lower - o) / m, (l.upper - o) / m);
            if m < 0.0 {
                std::mem::swap(&mut lo, &mut hi);
            }
            let cl = &mut coord_limits[coord[i]];
            cl.lower = cl.lower.max(lo);
            cl.upper = cl.upper.min(hi);
            cl.velocity = cl.velocity.min(l.velocity / m.abs());
        }
        let mimics = (0..n)
            .filter(|&i| direct[i].is_some())
            .map(|i| MimicJoint {
                joint: joint_names[i].clone(),
                follows: joint_names[root[i].0].clone(),
                multiplier: mult[i],
                offset: offset[i],
            })
            .collect::<Vec<_>>();
        let coupled = !mimics.is_empty();
        let nc = coord_body.len();
        let mut pattern = Vec::new();
        if coupled {
            let mut seen = vec![false; nc * nc];
            for j in 0..n {
                let mut a = Some(j);
                while let Some(i) = a {
                    for (r, c) in [(coord[i], coord[j]), (coord[j], coord[i])] {
                        if !std::mem::replace(&mut seen[r + c * nc], true) {
                            pattern.push(r + c * nc);
                        }
                    }
                    a = body_parents[i];
                }
            }
            pattern.sort_unstable();
        }
        let parents = if coupled {
            elimination_tree(nc, &pattern)
        } else {
            body_parents.to_vec()
        };
        if 2 * pattern.len() > nc * nc {
            pattern.clear();
        }
        let mut alone = vec![true; n];
        for i in 0..n {
            let mut a = body_parents[i];
            while let Some(k) = a {
                if coord[k] == coord[i] {
                    alone[i] = false;
                    alone[k] = false;
                }
                a = body_parents[k];
            }
        }
        let mut run_end: Vec<usize> = (1..=n).collect();
        for j in (0..n.saturating_sub(1)).rev() {
            if coupled && coord[j + 1] == coord[j] {
                run_end[j] = run_end[j + 1];
            }
        }
        let plain_prefix = (0..n)
            .position(|i| !(coord[i] == i && mult[i] == 1.0 && offset[i] == 0.0))
            .unwrap_or(n);
        let mut run_exit = vec![None; n];
        let mut start = 0;
        while start < n {
            let end = run_end[start];
            let exit = |i: usize| {
                let mut a = body_parents[i];
                while let Some(k) = a.filter(|&k| (start..end).contains(&k)) {
                    a = body_parents[k];
                }
                a
            };
            let e = exit(start);
            if end - start > 1 && e.is_some() && (start..end).all(|i| exit(i) == e) {
                run_exit[start..end].fill(e);
            }
            start = end;
        }
        let mut last = vec![0; nc];
        for i in 0..n {
            last[coord[i]] = i;
        }
        let coord_last = (0..n).map(|i| last[coord[i]] == i).collect();
        // One run per coordinate (from each body, its run reaches the coordinate's last
        // body), and a run's bodies children of one body.
        let store_matrix = coupled
            && (0..n).all(|i| last[coord[i]] < run_end[i])
            && (1..n).all(|i| {
                coord[i - 1] != coord[i]
                    || (body_parents[i].is_some() && body_parents[i] == body_parents[i - 1])
            });
        let mut bodies_of = vec![0usize; nc];
        for i in 0..n {
            bodies_of[coord[i]] += 1;
        }
        let solo = (0..n)
            .map(|i| store_matrix && i < plain_prefix && bodies_of[coord[i]] == 1)
            .collect();
        let own_trig = (0..n)
            .filter(|&i| {
                coupled
                    && revolute[i]
                    && !(offset[i] == 0.0 && mult[i].abs() == 1.0 && revolute[coord_body[coord[i]]])
            })
            .collect();
        Ok(Coupling {
            coupled,
            parents,
            names: coord_body.iter().map(|&b| joint_names[b].clone()).collect(),
            map: (0..n).map(|i| (coord[i], mult[i], offset[i])).collect(),
            own_trig,
            pattern,
            run_end,
            alone,
            run_exit,
            plain_prefix,
            coord_last,
            store_matrix,
            solo,
            coord_body,
            limits: coord_limits,
            mimics,
        })
    }

    /// The same map over another scalar type.
    pub(crate) fn cast<U: Scalar>(&self) -> Coupling<U> {
        Coupling {
            coupled: self.coupled,
            map: self
                .map
                .iter()
                .map(|&(c, m, o)| (c, U::from_f64(m), U::from_f64(o)))
                .collect(),
            own_trig: self.own_trig.clone(),
            pattern: self.pattern.clone(),
            run_end: self.run_end.clone(),
            alone: self.alone.clone(),
            run_exit: self.run_exit.clone(),
            plain_prefix: self.plain_prefix,
            coord_last: self.coord_last.clone(),
            store_matrix: self.store_matrix,
            solo: self.solo.clone(),
            coord_body: self.coord_body.clone(),
            names: self.names.clone(),
            limits: self.limits.clone(),
            mimics: self.mimics.clone(),
            parents: self.parents.clone(),
        }
    }
}

impl<T: Scalar> Coupling<T> {
    /// Whether body `i` is the first of its run (`run_end`): the last one a backward pass
    /// reaches.
    #[inline(always)]
    pub(crate) fn run_starts_at(&self, i: usize) -> bool {
        i == 0 || self.run_end[i - 1] == i
    }
}

/// Sets `s[k] = 0` for every `k` of `entries`, four per step (a quarter of the loop
/// overhead of one per step; the pattern is typically a few hundred scattered entries).
#[inline(always)]
pub(crate) fn zero_entries<T: Scalar>(s: &mut [T], entries: &[usize]) {
    let mut quads = entries.chunks_exact(4);
    for k in &mut quads {
        s[k[0]] = T::zero();
        s[k[1]] = T::zero();
        s[k[2]] = T::zero();
        s[k[3]] = T::zero();
    }
    for &k in quads.remainder() {
        s[k] = T::zero();
    }
}

/// Body `i`'s side of the entries `(c_i, c_j)` of its iteration: its coordinate `c_i`, the
/// storage offset `c_i * rows` of that column and `mult_i` (without coupling: `i`, 1).
#[derive(Clone, Copy, Debug)]
pub(crate) struct PutRow<T> {
    body: usize,
    coord: usize,
    col: usize,
    mult: T,
}

impl<T: Scalar> PutRow<T> {
    /// `mult_i^2 x`: a diagonal term of body `i` weighted onto `(c_i, c_i)`.
    #[inline(always)]
    pub(crate) fn weight(&self, x: T) -> T {
        self.mult * self.mult * x
    }
    /// The storage index of `(c_i, c_i)` in the column-major matrix of `col`.
    #[inline(always)]
    pub(crate) fn diagonal(&self) -> usize {
        self.coord + self.col
    }
    /// The same entries with weight 1 on this side (for a value that carries it).
    #[inline(always)]
    pub(crate) fn unit(self) -> PutRow<T> {
        PutRow {
            mult: T::one(),
            ..self
        }
    }
}

/// The coordinate map applied inside the recursions: joint values from coordinates on the
/// way in, projections added onto coordinates on the way out. `C` is
/// [`Model::is_coupled`], a compile-time parameter of each algorithm (which dispatches once
/// per call), so that without mimic joints every helper is the identity at no cost.
impl<T: Scalar> Model<T> {
    /// Position of body `i`'s joint: `q_i = mult_i q_c + offset_i`.
    #[inline(always)]
    pub(crate) fn joint_position<const C: bool>(&self, q: &[T], i: usize) -> T {
        if C {
            let (c, m, o) = self.coupling.map[i];
            m * q[c] + o
        } else {
            q[i]
        }
    }
    /// Position of body `i`'s joint after the kinematics gathered `jq`
    /// ([`joint_sin_cos`](crate::algorithms::kinematics)): `q_i` itself in the plain prefix
    /// (and without coupling), else `jq_i`.
    #[inline(always)]
    pub(crate) fn joint_q<const C: bool>(&self, jq: &[T], q: &[T], i: usize) -> T {
        if C && i >= self.coupling.plain_prefix {
            jq[i]
        } else {
            q[i]
        }
    }
    /// A rate (velocity, acceleration, any `qd`-like vector) of body `i`'s joint:
    /// `mult_i x_c`.
    #[inline(always)]
    pub(crate) fn joint_rate<const C: bool>(&self, x: &[T], i: usize) -> T {
        if C && i >= self.coupling.plain_prefix {
            let (c, m, _) = self.coupling.map[i];
            m * x[c]
        } else {
            x[i]
        }
    }
    /// Body `i`'s joint projection `value` into the coordinate vector `out`
    /// (`out = P' x` over all bodies): `out_c = mult_i value` for the last body of
    /// coordinate `c` (`Coupling::coord_last`), `out_c += mult_i value` for the others.
    /// Called once per body in decreasing body order (a backward pass), it writes every
    /// coordinate without zeroing `out` first (a `memset` call before a pass of 200 ns
    /// cost the coupled panda's `gravity` about 5 %).
    #[inline(always)]
    pub(crate) fn put<const C: bool>(&self, out: &mut [T], i: usize, value: T) {
        if C {
            let (k, m, _) = self.coupling.map[i];
            if self.coupling.coord_last[i] {
                out[k] = m * value;
            } else {
                out[k] += m * value;
            }
        } else {
            out[i] = value;
        }
    }
    /// Prepares a coordinate matrix to receive [`Model::put_entry`]: zeroes the entries the
    /// recursions write (`Coupling::pattern`; the others are never written, hence zero).
    #[inline(always)]
    pub(crate) fn begin_matrix<const C: bool>(&self, out: &mut DMatrix<T>) {
        if C {
            let s = out.as_mut_slice();
            if self.coupling.pattern.is_empty() {
                s.fill(T::zero());
            }
            zero_entries(s, &self.coupling.pattern);
        }
    }
    /// [`Model::begin_matrix`] for the CRBA and `Mdot`: nothing to zero when they store
    /// their entries (`Coupling::store_matrix`).
    #[inline(always)]
    pub(crate) fn begin_run_matrix<const C: bool>(&self, out: &mut DMatrix<T>) {
        if C && !self.coupling.store_matrix {
            self.begin_matrix::<C>(out);
        }
    }
    /// A write of `x` to storage index `k` of a coupled matrix begun by
    /// [`Model::begin_run_matrix`]: stored where each entry is written once
    /// (`Coupling::store_matrix`), else added.
    #[inline(always)]
    pub(crate) fn write_run(&self, s: &mut [T], k: usize, x: T) {
        if self.coupling.store_matrix {
            s[k] = x;
        } else {
            s[k] += x;
        }
    }
    /// Entry `(i, j)` of a full joint matrix `X` into `out = P' X P`:
    /// `out_{c_i c_j} += mult_i mult_j value`. Each full entry must be put once.
    #[inline(always)]
    pub(crate) fn put_entry<const C: bool>(
        &self,
        out: &mut DMatrix<T>,
        i: usize,
        j: usize,
        value: T,
    ) {
        if C {
            let ((a, ma, _), (b, mb, _)) = (self.coupling.map[i], self.coupling.map[j]);
            let rows = out.nrows();
            out.as_mut_slice()[a + b * rows] += ma * mb * value;
        } else {
            out[(i, j)] = value;
        }
    }
    /// Body `i`'s diagonal entry `X_ii` of a full joint matrix into `out = P' X P` (begun
    /// by [`Model::begin_run_matrix`]): `mult_i^2 X_ii` onto `(c_i, c_i)` by
    /// [`Model::add_diagonal`].
    #[inline(always)]
    pub(crate) fn put_diagonal<const C: bool>(&self, out: &mut DMatrix<T>, i: usize, value: T) {
        if C {
            let m = self.coupling.map[i].1;
            let rows = out.nrows();
            self.add_diagonal(out.as_mut_slice(), rows, i, m * m * value);
        } else {
            out[(i, i)] = value;
        }
    }
    /// Body `i`'s weighted diagonal term `x` onto `(c_i, c_i)` of the column-major storage
    /// `s` (`rows` rows) of a coupled matrix begun by [`Model::begin_run_matrix`], bodies
    /// in decreasing order: written by [`Model::write_run`] for the last body of the
    /// coordinate (`Coupling::coord_last`), added for the others.
    #[inline(always)]
    pub(crate) fn add_diagonal(&self, s: &mut [T], rows: usize, i: usize, x: T) {
        let c = self.coupling.map[i].0;
        let k = c + c * rows;
        if self.coupling.coord_last[i] {
            self.write_run(s, k, x);
        } else {
            s[k] += x;
        }
    }
    /// The storage indices of entries `(c_i, c_j)` and `(c_j, c_i)` of a column-major
    /// coordinate matrix with `rows` rows, and the weight `mult_i mult_j`.
    #[inline(always)]
    fn coupled_pair(&self, rows: usize, i: usize, j: usize) -> (usize, usize, T) {
        let ((ci, mi, _), (cj, mj, _)) = (self.coupling.map[i], self.coupling.map[j]);
        (ci + cj * rows, cj + ci * rows, mi * mj)
    }
    /// Entries `(i, j)` and `(j, i)` (`i != j`) of a symmetric full joint matrix, both
    /// `value`, into `out = P' X P` ([`Model::put_entry`] twice, one lookup).
    #[inline(always)]
    pub(crate) fn put_symmetric<const C: bool>(
        &self,
        out: &mut DMatrix<T>,
        i: usize,
        j: usize,
        value: T,
    ) {
        if C {
            let (k, l, w) = self.coupled_pair(out.nrows(), i, j);
            let s = out.as_mut_slice();
            s[k] += w * value;
            s[l] += w * value;
        } else {
            out[(i, j)] = value;
            out[(j, i)] = value;
        }
    }
    /// Body `i`'s side of the puts of its iteration into a coordinate matrix with `rows`
    /// rows, looked up once ([`Model::put_symmetric_from`]).
    #[inline(always)]
    pub(crate) fn put_row<const C: bool>(&self, rows: usize, i: usize) -> PutRow<T> {
        if C {
            let (c, m, _) = self.coupling.map[i];
            PutRow {
                body: i,
                coord: c,
                col: c * rows,
                mult: m,
            }
        } else {
            PutRow {
                body: i,
                coord: i,
                col: i * rows,
                mult: T::one(),
            }
        }
    }
    /// [`Model::put_symmetric`] `(i, j)` with `i`'s side from [`Model::put_row`].
    #[inline(always)]
    pub(crate) fn put_symmetric_from<const C: bool>(
        &self,
        out: &mut DMatrix<T>,
        row: &PutRow<T>,
        j: usize,
        value: T,
    ) {
        if C {
            // A body of the plain prefix is its own coordinate with multiplier 1.
            let (k, l, w) = if j < self.coupling.plain_prefix {
                (row.coord + j * out.nrows(), j + row.col, row.mult)
            } else {
                let (cj, mj, _) = self.coupling.map[j];
                (row.coord + cj * out.nrows(), cj + row.col, row.mult * mj)
            };
            let s = out.as_mut_slice();
            self.write_run(s, k, w * value);
            self.write_run(s, l, w * value);
        } else {
            out[(row.body, j)] = value;
            out[(j, row.body)] = value;
        }
    }
    /// The parent structure of `M(q)` in coordinates for the tree-sparse Cholesky
    /// factorization (the body tree; a chain, i.e. dense, with coupled mimic joints).
    pub fn coordinate_parents(&self) -> &[Option<usize>] {
        &self.coupling.parents
    }
    /// Whether any joint follows another.
    #[inline(always)]
    pub fn is_coupled(&self) -> bool {
        self.coupling.coupled
    }
}
