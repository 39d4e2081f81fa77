//! Symbolic regressors: the recursive regressor of [`super::regressor`] run with
//! `T = Sym` (no second copy of the algorithm), giving every entry of `Y` as a closed-form
//! expression in the joint variables, ready to print ([`Sym::to_text`],
//! [`Sym::to_latex`]) or to emit as straight-line Rust ([`SymbolicRegressor::rust_function`]).
//!
//! Variable names (0-based joint index `i`): `q{i}`, `qd{i}` and, by kind, `qdd{i}`
//! (standard), `v{i}`, `a{i}` (Slotine-Li), `a{i}`, `z{i}`, `t_11` (paper). Expressions
//! live in the current thread's symbolic arena (see [`crate::symbolic`]).

use super::recursive::{RegressorInput, regressor};
use crate::coriolis_variant::CoriolisVariant;
use crate::data::Data;
use crate::model::Model;
use crate::symbolic::{RustFunction, Sym, UnboundVariable};
use nalgebra::DMatrix;
use std::fmt;
use std::str::FromStr;

/// Which regressor: the standard one, Slotine-Li's, or the paper's eq (47).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum RegressorKind {
    /// `M qdd + C qd + G = Y theta`.
    Standard,
    /// `M a + C(q, qd) v + G = Y theta`.
    SlotineLi,
    /// `M a - 1/2 Mdot z + t11 (C qd + G) = Y theta` (eq 47).
    Paper,
}

impl RegressorKind {
    /// All kinds.
    pub const ALL: [RegressorKind; 3] = [
        RegressorKind::Standard,
        RegressorKind::SlotineLi,
        RegressorKind::Paper,
    ];

    /// `standard`, `slotine-li` or `paper`.
    pub fn as_str(self) -> &'static str {
        match self {
            RegressorKind::Standard => "standard",
            RegressorKind::SlotineLi => "slotine-li",
            RegressorKind::Paper => "paper",
        }
    }

    /// The joint vectors the kind takes after `q` and `qd`: `["qdd"]`, `["v", "a"]` or
    /// `["a", "z"]` (the paper kind also takes the scalar `t11`).
    pub fn vector_inputs(self) -> &'static [&'static str] {
        match self {
            RegressorKind::Standard => &["qdd"],
            RegressorKind::SlotineLi => &["v", "a"],
            RegressorKind::Paper => &["a", "z"],
        }
    }

    /// The identity the regressor satisfies, as text.
    pub fn equation(self) -> &'static str {
        match self {
            RegressorKind::Standard => "M(q) qdd + C(q, qd) qd + G(q) = Y theta",
            RegressorKind::SlotineLi => "M(q) a + C(q, qd) v + G(q) = Y theta",
            RegressorKind::Paper => {
                "M(q) a - 1/2 Mdot(q, qd) z + t11 (C(q, qd) qd + G(q)) = Y theta  (eq 47)"
            }
        }
    }
}

impl fmt::Display for RegressorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// An unknown regressor kind name.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown regressor kind `{0}` (expected standard, slotine-li or paper)")]
pub struct UnknownKind(pub String);

impl FromStr for RegressorKind {
    type Err = UnknownKind;
    fn from_str(s: &str) -> Result<Self, UnknownKind> {
        match s {
            "standard" => Ok(RegressorKind::Standard),
            "slotine-li" => Ok(RegressorKind::SlotineLi),
            "paper" => Ok(RegressorKind::Paper),
            _ => Err(UnknownKind(s.to_string())),
        }
    }
}

/// A regressor `Y` (n x p) of expressions, with the input variables it depends on.
#[derive(Clone, Debug)]
pub struct SymbolicRegressor {
    /// The kind.
    pub kind: RegressorKind,
    /// The Coriolis matrix the velocity terms use.
    pub coriolis: CoriolisVariant,
    /// Input arrays in order: `("q", [q0, ..])`, `("qd", ..)`, then the kind's vectors and,
    /// for the paper kind, `("t_11", [t_11])`.
    pub inputs: Vec<(String, Vec<Sym>)>,
    /// The entries, row by row.
    pub y: Vec<Vec<Sym>>,
    /// Joint (row) names.
    pub joint_names: Vec<String>,
    /// Parameter (column) names.
    pub param_names: Vec<String>,
}

/// The input variables of `kind` for `n` joints (names as in the module documentation).
pub(crate) fn input_vars(kind: RegressorKind, n: usize) -> Vec<(String, Vec<Sym>)> {
    let mut inputs = vec![
        ("q".to_string(), Sym::vars("q", n)),
        ("qd".to_string(), Sym::vars("qd", n)),
    ];
    for name in kind.vector_inputs() {
        inputs.push((name.to_string(), Sym::vars(name, n)));
    }
    if kind == RegressorKind::Paper {
        inputs.push(("t_11".to_string(), vec![Sym::var("t_11")]));
    }
    inputs
}

/// Runs the recursive regressor over `Sym` with the given joint-space inputs (variables
/// or expressions, in the order of [`input_vars`]).
pub(crate) fn evaluate_symbolic(
    model: &Model<Sym>,
    kind: RegressorKind,
    coriolis: CoriolisVariant,
    args: &[&[Sym]],
) -> DMatrix<Sym> {
    let n = model.dof();
    let mut data = Data::new(model);
    let mut y = DMatrix::from_element(n, model.num_params(), Sym::constant(0.0));
    let (q, qd) = (args[0], args[1]);
    let input = match kind {
        RegressorKind::Standard => RegressorInput::Standard { qdd: args[2] },
        RegressorKind::SlotineLi => RegressorInput::SlotineLi {
            v: args[2],
            a: args[3],
        },
        RegressorKind::Paper => RegressorInput::Paper {
            a: args[2],
            z: args[3],
            t11: args[4][0],
        },
    };
    regressor(model, &mut data, q, qd, input, coriolis, &mut y);
    y
}

/// How close an entry of a joint placement's rotation must be to `-1`, `0` or `1` to be
/// snapped to it in the symbolic model. It is the residue of a right angle written in the
/// URDF with ten or more significant digits: `rpy = 1.57079632679` (the UR arms) leaves
/// `cos = 4.9e-12`, which would otherwise print as a coefficient `4.9e-12` in front of
/// terms that vanish at pi/2, and exact `pi/2` leaves `6.1e-17`. An angle off a right
/// angle by more than this (`1.5707963`, `cos = 2.7e-8`, or any deliberate tilt) is kept
/// as written. Snapping moves a rotation entry by at most this much; `Y` moves by the same
/// order times its own scale (measured on the UR5: 1.3e-11 x max |Y|).
pub const SNAP_TOLERANCE: f64 = 1e-9;

/// `x` snapped to `-1`, `0` or `1` when within [`SNAP_TOLERANCE`] of it.
fn snap(x: f64) -> f64 {
    for t in [-1.0, 0.0, 1.0] {
        if (x - t).abs() <= SNAP_TOLERANCE {
            return t;
        }
    }
    x
}

/// A copy of `model` whose joint placements have the rounding residues of URDF angles
/// such as `rpy = pi/2` (`cos(pi/2) = 6.1e-17`) or `rpy = 1.57079632679` (`4.9e-12`)
/// snapped to exact 0 and +-1 (within [`SNAP_TOLERANCE`]), so that the structural zeros
/// fold away in symbolic expressions instead of leaving coefficients of rounding size.
pub(crate) fn snap_placements(model: &Model<f64>) -> Model<f64> {
    let mut m = model.clone();
    for j in &mut m.joints {
        for x in j.placement.rot.iter_mut() {
            *x = snap(*x);
        }
        for x in j.placement.trans.iter_mut() {
            if x.abs() <= f64::EPSILON * f64::EPSILON {
                *x = 0.0;
            }
        }
    }
    m.kinematic_key = crate::kinematic_key::KinematicKey::of(&m);
    m
}

/// The symbolic regressor of `kind` for a URDF model: [`super::regressor`] evaluated with
/// symbolic joint variables (the inertial parameters do not enter `Y`), on the model with
/// placement rotations snapped by [`SNAP_TOLERANCE`] to exact 0 and +-1 where the URDF
/// angles leave a rounding residue (e.g. `cos(pi/2)`, `cos(1.57079632679)`).
pub fn symbolic_regressor(
    model: &Model<f64>,
    kind: RegressorKind,
    coriolis: CoriolisVariant,
) -> SymbolicRegressor {
    let n = model.dof();
    let ms: Model<Sym> = snap_placements(model).cast();
    let inputs = input_vars(kind, n);
    let args: Vec<&[Sym]> = inputs.iter().map(|(_, v)| v.as_slice()).collect();
    let y = evaluate_symbolic(&ms, kind, coriolis, &args);
    SymbolicRegressor {
        kind,
        coriolis,
        inputs,
        y: (0..n)
            .map(|i| (0..model.num_params()).map(|j| y[(i, j)]).collect())
            .collect(),
        joint_names: model.joint_names().to_vec(),
        param_names: model.param_names().to_vec(),
    }
}

impl SymbolicRegressor {
    /// Number of rows n.
    pub fn nrows(&self) -> usize {
        self.y.len()
    }
    /// Number of columns p.
    pub fn ncols(&self) -> usize {
        self.y.first().map_or(0, Vec::len)
    }

    /// The index map of the printed and generated forms, one line per index: per joint
    /// index `i`, `joint i = NAME: q0, qd0, ..; row 0 of Y` (the joint's variables and
    /// row), per parameter index `j`, `parameter j = NAME: column j of Y`. With `subscript`
    /// the variables and rows are written as the generated code reads them (`q[0]`,
    /// `y[0]`, `y[..][j]`), else as the expressions print them (`q0`).
    pub fn index_map(&self, subscript: bool) -> Vec<String> {
        let vars: Vec<&str> = ["q", "qd"]
            .into_iter()
            .chain(self.kind.vector_inputs().iter().copied())
            .collect();
        let joints = self.joint_names.iter().enumerate().map(|(i, name)| {
            let v: Vec<String> = vars
                .iter()
                .map(|x| {
                    if subscript {
                        format!("{x}[{i}]")
                    } else {
                        format!("{x}{i}")
                    }
                })
                .collect();
            let row = if subscript {
                format!("y[{i}]")
            } else {
                format!("row {i} of Y")
            };
            format!("joint {i} = {name}: {}; {row}", v.join(", "))
        });
        let params = self.param_names.iter().enumerate().map(|(j, name)| {
            if subscript {
                format!("parameter {j} = {name}: y[..][{j}]")
            } else {
                format!("parameter {j} = {name}: column {j} of Y")
            }
        });
        joints.chain(params).collect()
    }

    /// The entries that are not the constant zero, as `(row, column, expression)`.
    pub fn nonzero(&self) -> Vec<(usize, usize, Sym)> {
        let mut out = Vec::new();
        for (i, row) in self.y.iter().enumerate() {
            for (j, e) in row.iter().enumerate() {
                if e.as_constant() != Some(0.0) {
                    out.push((i, j, *e));
                }
            }
        }
        out
    }

    /// Every entry simplified by [`Sym::simplify_all`] (products of sums multiplied out,
    /// Pythagorean identity); worthwhile for small arms, costly for long chains.
    pub fn simplified(&self) -> SymbolicRegressor {
        let flat: Vec<Sym> = self.y.concat();
        let s = Sym::simplify_all(&flat);
        let p = self.ncols();
        let mut out = self.clone();
        out.y = s.chunks(p.max(1)).map(<[Sym]>::to_vec).collect();
        out
    }

    /// The numeric regressor at `values` (one slice per entry of
    /// [`SymbolicRegressor::inputs`], in order, each of the input's length).
    pub fn eval(&self, values: &[&[f64]]) -> Result<DMatrix<f64>, UnboundVariable> {
        let flat: Vec<Sym> = self.y.concat();
        let mut bind: Vec<(String, f64)> = Vec::new();
        for ((_, vars), vals) in self.inputs.iter().zip(values) {
            for (v, x) in vars.iter().zip(vals.iter()) {
                if let Some(name) = v.var_name() {
                    bind.push((name, *x));
                }
            }
        }
        let out = Sym::eval_many(&flat, |name| {
            bind.iter().find(|(n, _)| n == name).map(|(_, x)| *x)
        })?;
        let (n, p) = (self.nrows(), self.ncols());
        Ok(DMatrix::from_fn(n, p, |i, j| out[i * p + j]))
    }

    /// A generated function `name(q, qd, <kind inputs>, y)` writing `y[i][j]` (see
    /// [`RustFunction`]), documented with the identity it computes. The operand order of
    /// the text follows node creation in the arena, so build the regressor inside
    /// [`crate::symbolic::with_fresh_arena`] for a file that depends only on the model.
    pub fn rust_function(&self, name: &str) -> RustFunction {
        let args: Vec<&str> = self.inputs.iter().map(|(n, _)| n.as_str()).collect();
        let variant = match self.coriolis {
            CoriolisVariant::Exact => "C is the Christoffel-consistent Coriolis matrix.",
            CoriolisVariant::PaperHalfMdot => "C = 1/2 Mdot, the paper's example model.",
        };
        let doc = format!(
            "{} regressor: {}.\n{variant}\nInputs {}; y[i][j]: joint i, parameter j \
             (per body [m, mcx, mcy, mcz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz]).\n\
             Generated by `optctl codegen`; do not edit.\n\n\
             Index map:\n{}",
            self.kind,
            self.kind.equation(),
            args.join(", "),
            self.index_map(true).join("\n")
        );
        let mut f = RustFunction::new(name).doc(&doc);
        for (n, vars) in &self.inputs {
            f = f.input(n, vars);
        }
        f.output("y", &self.y)
    }
}
