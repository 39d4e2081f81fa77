//! `optctl regressor ROBOT (--states FILE | --symbolic) [--kind standard|slotine-li|paper]
//! [--t11 X] [--unknown NAMES] [--armature] [--json] [--latex] [--simplify]
//! [--coriolis exact|half-mdot|paper]`:
//! the regressor `Y` with `Y theta` = the rigid-body terms (standard: `M qdd + C qd + G`;
//! Slotine-Li: `M a + C(q, qd) v + G`; paper, eq 47: `M a - 1/2 Mdot z + t11 (C qd + G)`),
//! numerically at the states of a JSON file or as closed-form expressions.
//!
//! ROBOT is a URDF file or `paper-two-link`, the analytic arm of the paper's example (eqs
//! 53-58: absolute angles, theta = [m1, m2], and by default `C = 1/2 Mdot` as printed in
//! eq 55; `--coriolis exact` for the Christoffel-consistent `C`). With `--unknown` the
//! output also holds psi (the unknown columns) and psi0 (the known columns times their
//! values) of eq (47). With `--armature` (URDF, `--states`) the rotor armature columns
//! `<joint>.armature` follow the inertial ones (see `optctl_dyn::armature`).

use optctl_dyn::RneaMdotInput;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use nalgebra::DMatrix;
use optctl_dyn::regressor::{
    ParamPartition, RegressorKind, SymbolicRegressor, paper_two_link_symbolic, symbolic_regressor,
};
use optctl_dyn::symbolic::Sym;
use optctl_dyn::{
    CoriolisVariant, LinearInParameters, Model, TwoLinkArm, TwoLinkParams, UrdfDynamics,
};
use serde::Serialize;

use crate::cmd::model_args::ModelArgs;
use crate::error::CliError;
use crate::output::{json_text, rows, sci_row, write_stdout};
use crate::states;

/// The name that selects the paper's analytic two-link arm instead of a URDF file.
pub const PAPER_TWO_LINK: &str = "paper-two-link";

/// Regressor kind on the command line.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum KindArg {
    /// `M qdd + C qd + G = Y theta` (inputs q, qd, qdd).
    Standard,
    /// `M a + C(q, qd) v + G = Y theta` (inputs q, qd, v, a).
    SlotineLi,
    /// Eq (47): `M a - 1/2 Mdot z + t11 (C qd + G) = Y theta` (inputs q, qd, a, z, t11).
    Paper,
}

impl KindArg {
    /// The library's kind.
    pub fn kind(self) -> RegressorKind {
        match self {
            KindArg::Standard => RegressorKind::Standard,
            KindArg::SlotineLi => RegressorKind::SlotineLi,
            KindArg::Paper => RegressorKind::Paper,
        }
    }
}

/// Which Coriolis matrix the velocity terms use. The spellings are those of a scenario's
/// `coriolis` key too: `exact`, and `half-mdot` or its alias `paper`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum CoriolisArg {
    /// The Christoffel-consistent Coriolis matrix (Mdot = C + C').
    Exact,
    /// C = 1/2 Mdot, as in the paper's example (eq 55); also spelled `paper`.
    #[value(alias = "paper")]
    HalfMdot,
}

/// Arguments of `optctl regressor`.
#[derive(clap::Args, Debug)]
#[command(after_help = "Example:\n  optctl regressor paper-two-link --symbolic")]
pub struct RegressorArgs {
    /// URDF file of the robot, or `paper-two-link` for the paper's analytic arm (eqs 53-58).
    pub robot: String,
    /// Regressor kind.
    #[arg(long, value_enum, default_value = "standard")]
    pub kind: KindArg,
    /// States file (JSON): `{"joints": [..], "samples": [{...}]}` with, per sample, `q`,
    /// `qd` and `qdd` (standard), `q`, `qd`, `v`, `a` (slotine-li) or `q`, `qd`, `a`, `z`
    /// (paper), one value per joint in the order of `joints` (the robot's joint names, each
    /// once, mapped by name) or, without `joints`, in the model's joint order; a missing
    /// vector other than `q` means zeros, as in `optctl dynamics`.
    #[arg(long, conflicts_with = "symbolic")]
    pub states: Option<PathBuf>,
    /// The scalar t11 of T11 = t11 I (required by --kind paper with --states).
    #[arg(long, allow_negative_numbers = true)]
    pub t11: Option<f64>,
    /// Print the regressor entries as closed-form expressions in the variables q0.., qd0..,
    /// and qdd0.. / v0.., a0.. / a0.., z0.., t_11 (0-based joint index), after a header
    /// that maps every joint index to its joint and every parameter index to its name.
    #[arg(long)]
    pub symbolic: bool,
    /// With --symbolic: print LaTeX (one `... &= ... \\` line per entry) instead of text.
    #[arg(long, requires = "symbolic")]
    pub latex: bool,
    /// With --symbolic: multiply out products of sums and apply sin^2 + cos^2 = 1 before
    /// printing (fine for small arms, slow for long chains).
    #[arg(long, requires = "symbolic")]
    pub simplify: bool,
    /// Unknown parameters theta of eq (47), comma-separated parameter names
    /// (`panda_link7.m`) or body names (all ten of the body): adds psi (their columns) and
    /// psi0 (the other columns times the model's values).
    #[arg(long, value_delimiter = ',')]
    pub unknown: Vec<String>,
    /// With --states and a URDF robot: append the n rotor armature columns
    /// `<joint>.armature` (column of joint c: its acceleration entry, qdd_c or a_c, in row
    /// c) to Y and their names (values: the model's armature, zero for a URDF) to the
    /// parameters; --unknown may then name them.
    #[arg(long, conflicts_with = "symbolic")]
    pub armature: bool,
    /// Coriolis matrix of the velocity terms (default: exact for URDF files, half-mdot for
    /// paper-two-link, as printed in the paper).
    #[arg(long, value_enum)]
    pub coriolis: Option<CoriolisArg>,
    /// With --states: print `{"joints", "bodies", "param_names", "params", "samples":
    /// [{"Y": [[..]]}]}` as JSON (and "unknown", per sample "psi", "psi0" with --unknown).
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub model: ModelArgs,
}

/// The robot of a regressor command: a URDF model or the paper's analytic arm.
pub enum Robot {
    /// A URDF model.
    Urdf(Box<Model>),
    /// The paper's arm (eqs 53-58) with the given constants.
    PaperTwoLink(TwoLinkParams),
}

impl Robot {
    /// Loads `spec` (a URDF path or [`PAPER_TWO_LINK`]) with the URDF `options`.
    pub fn load(spec: &str, options: &ModelArgs) -> Result<Robot, CliError> {
        if spec == PAPER_TWO_LINK {
            return Ok(Robot::PaperTwoLink(TwoLinkParams::paper()));
        }
        let model = options.load(Path::new(spec))?;
        Ok(Robot::Urdf(Box::new(model)))
    }

    /// The Coriolis variant for an optional command-line choice.
    pub fn coriolis(&self, arg: Option<CoriolisArg>) -> CoriolisVariant {
        match (arg, self) {
            (Some(CoriolisArg::Exact), _) => CoriolisVariant::Exact,
            (Some(CoriolisArg::HalfMdot), _) => CoriolisVariant::PaperHalfMdot,
            (None, Robot::Urdf(_)) => CoriolisVariant::Exact,
            (None, Robot::PaperTwoLink(_)) => CoriolisVariant::PaperHalfMdot,
        }
    }

    /// A label for headers.
    pub fn label(&self) -> String {
        match self {
            Robot::Urdf(m) => format!("{} ({})", m.name(), m.source()),
            Robot::PaperTwoLink(_) => {
                "the paper's two-link arm (eqs 53-58; absolute angles, theta = [m1, m2])".into()
            }
        }
    }

    /// The symbolic regressor of `kind`.
    pub fn symbolic(
        &self,
        kind: RegressorKind,
        coriolis: CoriolisVariant,
    ) -> Result<SymbolicRegressor, CliError> {
        match self {
            Robot::Urdf(m) => Ok(symbolic_regressor(m, kind, coriolis)),
            Robot::PaperTwoLink(p) => paper_two_link_symbolic(p, kind, coriolis)
                .map_err(|e| CliError::run(format!("the paper's arm as a URDF: {e}"))),
        }
    }
}

/// Resolves `--unknown` against the parameter, armature and body names.
fn unknown_indices(
    names: &[String],
    param_names: &[String],
    armature_names: &[String],
    body_names: &[String],
) -> Result<Vec<usize>, CliError> {
    optctl_ctrl::select_parameters_with_armature(names, param_names, armature_names, body_names)
        .map_err(|e| CliError::input(format!("--unknown: {e}")))
}

/// Run `optctl regressor`.
pub fn run(args: &RegressorArgs) -> Result<(), CliError> {
    let robot = Robot::load(&args.robot, &args.model)?;
    let kind = args.kind.kind();
    let coriolis = robot.coriolis(args.coriolis);
    if args.t11.is_some() && kind != RegressorKind::Paper {
        return Err(CliError::input(format!(
            "--t11 is an input of --kind paper only (this is --kind {kind})"
        )));
    }
    if let Some(t) = args.t11
        && !t.is_finite()
    {
        return Err(CliError::input(format!("--t11 {t} is not a finite number")));
    }
    let text = match (&args.states, args.symbolic) {
        (Some(states), false) => {
            if args.latex || args.simplify {
                return Err(CliError::input("--latex and --simplify go with --symbolic"));
            }
            numeric(&robot, kind, coriolis, states, args)?
        }
        (None, true) => {
            if args.json {
                return Err(CliError::input(
                    "--json goes with --states (--symbolic prints expressions)",
                ));
            }
            symbolic(&robot, kind, coriolis, args)?
        }
        _ => {
            return Err(CliError::input(
                "give either --states FILE (numeric regressor) or --symbolic (expressions)",
            ));
        }
    };
    write_stdout(&text)
}

fn variant_text(c: CoriolisVariant) -> &'static str {
    match c {
        CoriolisVariant::Exact => "C is the Christoffel-consistent Coriolis matrix",
        CoriolisVariant::PaperHalfMdot => "C = 1/2 Mdot, the paper's example model (eq 55)",
    }
}

/// The `--symbolic` report.
fn symbolic(
    robot: &Robot,
    kind: RegressorKind,
    coriolis: CoriolisVariant,
    args: &RegressorArgs,
) -> Result<String, CliError> {
    let mut s = robot.symbolic(kind, coriolis)?;
    if args.simplify {
        s = s.simplified();
    }
    let theta: Vec<f64> = match robot {
        Robot::Urdf(m) => m.params(),
        Robot::PaperTwoLink(p) => vec![p.m1, p.m2],
    };
    let bodies: Vec<String> = match robot {
        Robot::Urdf(m) => m.body_names().to_vec(),
        Robot::PaperTwoLink(_) => vec!["link1".into(), "link2".into()],
    };
    let render = |e: &Sym| {
        if args.latex {
            e.to_latex()
        } else {
            e.to_text()
        }
    };
    let mut out = String::new();
    let c = if args.latex { "%" } else { "#" };
    let _ = writeln!(out, "{c} {} regressor: {}", kind, kind.equation());
    let _ = writeln!(
        out,
        "{c} {}; robot {}",
        variant_text(coriolis),
        robot.label()
    );
    let _ = writeln!(
        out,
        "{c} joints {}; variables {} (index i = joint i in that order, from 0)",
        s.joint_names.join(", "),
        s.inputs
            .iter()
            .map(|(n, v)| if v.len() == 1 {
                n.clone()
            } else {
                format!("{n}0..{n}{}", v.len() - 1)
            })
            .collect::<Vec<_>>()
            .join(", ")
    );
    for l in s.index_map(false) {
        let _ = writeln!(out, "{c} {l}");
    }
    let name = |j: usize| &s.param_names[j];
    let line = |out: &mut String, lhs_text: String, lhs_tex: String, e: &Sym| {
        if args.latex {
            let _ = writeln!(out, "{lhs_tex} &= {} \\\\", render(e));
        } else {
            let _ = writeln!(out, "{lhs_text} = {}", render(e));
        }
    };
    let tex_name = |n: &str| format!("\\mathrm{{{}}}", n.replace('_', "\\_"));
    if args.unknown.is_empty() {
        let nz = s.nonzero();
        for (i, j, e) in &nz {
            line(
                &mut out,
                format!("Y[{i}, {}]", name(*j)),
                format!("Y_{{{i},\\,{}}}", tex_name(name(*j))),
                e,
            );
        }
        let _ = writeln!(
            out,
            "{c} {} of {} entries are zero",
            s.nrows() * s.ncols() - nz.len(),
            s.nrows() * s.ncols()
        );
    } else {
        let idx = unknown_indices(&args.unknown, &s.param_names, &[], &bodies)?;
        let part = ParamPartition::new(&theta, &idx).map_err(|e| CliError::input(e.to_string()))?;
        for (c_idx, &j) in part.unknown().iter().enumerate() {
            for i in 0..s.nrows() {
                line(
                    &mut out,
                    format!("psi[{i}, {c_idx}] ({})", name(j)),
                    format!("\\psi_{{{i},{c_idx}}}"),
                    &s.y[i][j],
                );
            }
        }
        for i in 0..s.nrows() {
            let terms: Vec<Sym> = part
                .known()
                .iter()
                .zip(part.known_values())
                .filter(|(_, v)| **v != 0.0)
                .map(|(&j, &v)| s.y[i][j] * v)
                .collect();
            let mut e = Sym::sum_of(terms);
            if args.simplify {
                e = e.simplify();
            }
            line(
                &mut out,
                format!("psi0[{i}]"),
                format!("(\\psi_0)_{{{i}}}"),
                &e,
            );
        }
        let _ = writeln!(
            out,
            "{c} psi: columns of {}; psi0: the other columns times the model's values",
            part.unknown()
                .iter()
                .map(|&j| name(j).as_str())
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    Ok(out)
}

#[derive(Serialize)]
struct Output<'a> {
    joints: &'a [String],
    bodies: &'a [String],
    param_names: &'a [String],
    params: &'a [f64],
    #[serde(skip_serializing_if = "Option::is_none")]
    unknown: Option<Vec<String>>,
    samples: Vec<SampleOut>,
}

#[derive(Serialize)]
struct SampleOut {
    #[serde(rename = "Y")]
    y: Vec<Vec<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    psi: Option<Vec<Vec<f64>>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    psi0: Option<Vec<f64>>,
}

/// The joint vectors each kind reads from a sample, after `q`.
fn fields(kind: RegressorKind) -> Vec<&'static str> {
    let mut f = vec!["q", "qd"];
    f.extend_from_slice(kind.vector_inputs());
    f
}

/// The `--states` report.
fn numeric(
    robot: &Robot,
    kind: RegressorKind,
    coriolis: CoriolisVariant,
    states: &Path,
    args: &RegressorArgs,
) -> Result<String, CliError> {
    let t11 = match (kind, args.t11) {
        (RegressorKind::Paper, None) => {
            return Err(CliError::input(format!(
                "{}: --kind paper needs --t11 (the scalar of T11 = t11 I)",
                states.display()
            )));
        }
        (_, t) => t.unwrap_or(0.0),
    };
    let mimic = match robot {
        Robot::Urdf(m) => m.mimic_joints().to_vec(),
        Robot::PaperTwoLink(_) => Vec::new(),
    };
    let mut nm: Box<dyn LinearInParameters> = match robot {
        Robot::Urdf(m) => Box::new(UrdfDynamics::new((**m).clone()).with_coriolis(coriolis)),
        Robot::PaperTwoLink(p) => Box::new(TwoLinkArm::new(*p, coriolis)),
    };
    if args.armature && matches!(robot, Robot::PaperTwoLink(_)) {
        return Err(CliError::input(
            "--armature needs a URDF robot (the paper's analytic arm has no armature term)",
        ));
    }
    let armature_names = nm.armature_param_names().to_vec();
    let (joints, bodies, mut param_names, mut theta) = (
        nm.joint_names().to_vec(),
        nm.body_names().to_vec(),
        nm.param_names().to_vec(),
        nm.params().to_vec(),
    );
    let rigid = param_names.len();
    if args.armature {
        param_names.extend(armature_names.iter().cloned());
        theta.extend_from_slice(nm.armature_params());
    }
    let n = joints.len();
    let p = param_names.len();
    let names = fields(kind);
    let fields = states::Fields {
        names: &names,
        of: Some(format!("--kind {kind}")),
    };
    let samples = states::read(states, &fields, &joints, &mimic)?;
    let part = if args.unknown.is_empty() {
        None
    } else {
        let shown = if args.armature {
            &armature_names[..]
        } else {
            &[]
        };
        let idx = unknown_indices(&args.unknown, &param_names[..rigid], shown, &bodies)?;
        Some(ParamPartition::new(&theta, &idx).map_err(|e| CliError::input(e.to_string()))?)
    };
    let mut y = DMatrix::zeros(n, p);
    let mut out = Vec::with_capacity(samples.len());
    for (k, x) in samples.iter().enumerate() {
        match kind {
            RegressorKind::Standard => nm.regressor_standard(&x[0], &x[1], &x[2], &mut y),
            RegressorKind::SlotineLi => nm.regressor_slotine_li(&x[0], &x[1], &x[2], &x[3], &mut y),
            RegressorKind::Paper => nm.regressor_paper(
                &RneaMdotInput {
                    q: &x[0],
                    qd: &x[1],
                    a: &x[2],
                    z: &x[3],
                },
                t11,
                &mut y,
            ),
        }
        if y.iter().any(|v| !v.is_finite()) {
            return Err(CliError::run(format!(
                "{}: sample {k}: the regressor is not finite at this state",
                states.display()
            )));
        }
        let (psi, psi0) = match &part {
            Some(part) => {
                let mut psi = DMatrix::zeros(n, part.unknown().len());
                let mut psi0 = vec![0.0; n];
                part.split(&y, &mut psi, &mut psi0);
                (Some(rows(&psi)), Some(psi0))
            }
            None => (None, None),
        };
        out.push(SampleOut {
            y: rows(&y),
            psi,
            psi0,
        });
    }
    let output = Output {
        joints: &joints,
        bodies: &bodies,
        param_names: &param_names,
        params: &theta,
        unknown: part.as_ref().map(|p| {
            p.unknown()
                .iter()
                .map(|&j| param_names[j].clone())
                .collect()
        }),
        samples: out,
    };
    if args.json {
        return json_text(&output);
    }
    Ok(text_report(
        &output,
        kind,
        coriolis,
        robot,
        t11,
        args.armature,
    ))
}

fn text_report(
    out: &Output<'_>,
    kind: RegressorKind,
    coriolis: CoriolisVariant,
    robot: &Robot,
    t11: f64,
    armature: bool,
) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "{kind} regressor: {}", kind.equation());
    if kind == RegressorKind::Paper {
        let _ = writeln!(s, "t11 = {t11}");
    }
    let _ = writeln!(s, "{}; robot {}", variant_text(coriolis), robot.label());
    let _ = writeln!(s, "joints: {}", out.joints.join(", "));
    let rigid = 10 * out.bodies.len();
    if armature {
        let _ = writeln!(
            s,
            "{} parameters, per body [m, mcx, mcy, mcz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz]: {}; \
             then the rotor armature: {}",
            out.param_names.len(),
            out.bodies.join(", "),
            out.param_names[rigid..].join(", ")
        );
    } else if out.param_names.len() == rigid {
        let _ = writeln!(
            s,
            "{} parameters, per body [m, mcx, mcy, mcz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz]: {}",
            out.param_names.len(),
            out.bodies.join(", ")
        );
    } else {
        let _ = writeln!(s, "parameters: {}", out.param_names.join(", "));
    }
    for (k, t) in out.samples.iter().enumerate() {
        let _ = writeln!(s, "\nsample {k}");
        let ytheta: Vec<f64> =
            t.y.iter()
                .map(|r| r.iter().zip(out.params).map(|(a, b)| a * b).sum())
                .collect();
        let _ = writeln!(s, "  Y theta {}", sci_row(&ytheta));
        for (i, row) in t.y.iter().enumerate() {
            let _ = writeln!(s, "  Y[{i}]    {}", sci_row(row));
        }
        if let (Some(psi), Some(psi0)) = (&t.psi, &t.psi0) {
            for (i, row) in psi.iter().enumerate() {
                let _ = writeln!(s, "  psi[{i}]  {}", sci_row(row));
            }
            let _ = writeln!(s, "  psi0    {}", sci_row(psi0));
        }
    }
    s
}
