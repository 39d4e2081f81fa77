//! `optctl scenario --template URDF [--lambda-q RATE]`: a commented starter scenario for a
//! URDF robot on stdout. Its reference is a small sine about the middle of each joint's
//! position range, `q_r = mid + a sin(2 pi f t - pi/2)` (at rest at `mid - a` at t = 0),
//! with the amplitude `a` a tenth of the half range (0.2 rad or 0.02 m for an unbounded
//! joint) and lowered so that the peak velocity `2 pi f a` stays within half the URDF
//! velocity limit; the weights are the two-rate design `[weights] design = { lambda_q,
//! lambda_z = 5 lambda_q }` (see `optctl design`). The run starts on the reference
//! position, `q(0) = q_r(0)`, with a small velocity error `qd(0) = 0.01` per joint so that
//! `V(0) > 0` (the run's check of Theorem 2 compares V with V(0); exactly on the
//! reference V(0) = 0 and integration rounding would read as a rise). The URDF path is
//! written absolute, so the file runs wherever it is saved.

use std::fmt::Write as _;
use std::path::PathBuf;

use optctl_dyn::{JointLimits, Model};

use super::model_args::ModelArgs;
use crate::error::CliError;
use crate::output::write_stdout;

/// Frequency of the template's sine [Hz].
const FREQ_HZ: f64 = 0.25;
/// Velocity error at t = 0 [rad/s or m/s] (see the module documentation).
const START_QD: f64 = 0.01;
/// Simulated time of the template [s]: one period of the sine.
const DURATION: f64 = 4.0;

/// Arguments of `optctl scenario`.
#[derive(clap::Args, Debug)]
#[command(
    after_help = "Example:\n  optctl scenario --template fixtures/panda_arm.urdf > panda.toml\n  optctl simulate panda.toml --out out/panda"
)]
pub struct ScenarioArgs {
    /// Print a starter scenario for this robot (URDF).
    #[arg(long, value_name = "URDF")]
    pub template: PathBuf,
    /// Rate of q~ on the surface z1 = 0 of the designed weights [1/s]
    /// (lambda_z = 5 lambda_q).
    #[arg(long, default_value_t = 2.0)]
    pub lambda_q: f64,
    #[command(flatten)]
    pub model: ModelArgs,
}

/// `x` rounded to 4 decimals (toward zero when `down`), printed in shortest form.
fn round4(x: f64, down: bool) -> f64 {
    let s = x * 1e4;
    (if down { s.trunc() } else { s.round() }) / 1e4 + 0.0
}

/// Middle and amplitude of joint `c`'s sine: see the module documentation.
fn sine_of(lim: &JointLimits, prismatic: bool) -> (f64, f64) {
    let (mid, half) = if lim.lower.is_finite() && lim.upper.is_finite() {
        (0.5 * (lim.lower + lim.upper), 0.5 * (lim.upper - lim.lower))
    } else {
        (0.0, if prismatic { 0.2 } else { 2.0 })
    };
    let mut a = 0.1 * half;
    let w = 2.0 * std::f64::consts::PI * FREQ_HZ;
    if lim.velocity.is_finite() && lim.velocity > 0.0 {
        a = a.min(0.5 * lim.velocity / w);
    }
    (round4(mid, false), round4(a, true))
}

fn list(v: &[f64]) -> String {
    let s: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
    format!("[{}]", s.join(", "))
}

fn range(lo: f64, hi: f64) -> String {
    if lo.is_finite() && hi.is_finite() {
        format!("[{lo}, {hi}]")
    } else {
        "unbounded".into()
    }
}

/// The template text for `model` read from `urdf` (absolute path).
fn template(model: &Model, urdf: &str, args: &ScenarioArgs) -> String {
    let n = model.dof();
    let names = model.joint_names();
    let (mut mid, mut amp) = (Vec::new(), Vec::new());
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# Starter scenario for the robot '{}' ({n} coordinates), from `optctl scenario --template`.\n\
         # Run: optctl simulate THIS_FILE.toml --out out/   Every key: optctl docs scenario\n#\n\
         # Coordinates (the order of q, the reference and the torques):\n\
         #   joint  type  position range  velocity limit  effort limit",
        model.name()
    );
    for c in 0..n {
        let lim = model.limits(c);
        let prismatic = model.is_prismatic(c);
        let (unit, kind) = if prismatic {
            ("m", "prismatic")
        } else {
            ("rad", "revolute")
        };
        let _ = writeln!(
            out,
            "#   {}  {kind}  {} {unit}  {} {unit}/s  {} {}",
            names[c],
            range(lim.lower, lim.upper),
            lim.velocity,
            lim.effort,
            if prismatic { "N" } else { "N m" }
        );
        let (m, a) = sine_of(lim, prismatic);
        mid.push(m);
        amp.push(a);
    }
    for m in model.mimic_joints() {
        let _ = writeln!(
            out,
            "#   ({} follows {}: q = {} q_{} + {})",
            m.joint, m.follows, m.multiplier, m.follows, m.offset
        );
    }
    let urdf_toml = toml::Value::String(urdf.to_string()).to_string();
    let lz = 5.0 * args.lambda_q;
    let _ = write!(
        out,
        "\nname = {name}\nduration = {DURATION:?}   # [s], one period of the sine\nlog_rate = 100\n\n\
         [plant]\nmodel = \"urdf\"\nurdf = {urdf_toml}\n",
        name = toml::Value::String(format!("{}-sine", model.name()))
    );
    if !model.mimic_joints().is_empty() {
        out.push_str("mimic = \"coupled\"   # mimic joints follow their joint\n");
    }
    let _ = write!(
        out,
        "\n# Two-rate design (optctl design): q~ decays at lambda_q on z1 = 0, z1 at lambda_z\n\
         # near q(0); Q = lambda_z diag(M0, lambda_q^2 M0), R = (lambda_z M0)^-1, M0 = M(q(0)).\n\
         [weights]\ndesign = {{ lambda_q = {lq:?}, lambda_z = {lz:?} }}\n\n\
         # q_r = offset + amplitude sin(2 pi freq_hz t + phase): about the middle of each\n\
         # joint's range, a tenth of its half range, peak velocity at most half the velocity\n\
         # limit, at rest at offset - amplitude at t = 0.\n\
         [reference]\ntype = \"sine\"\noffset = {off}\namplitude = {amp}\nfreq_hz = {f}\nphase = {ph}\n\n\
         # Start on the reference position, q(0) = q_r(0), with a small velocity error so\n\
         # that V(0) > 0 (the run checks that V never rises above V(0)).\n\
         [initial]\nq = {q0}\nqd = {qd}\n\n\
         [integrator]\nmethod = \"auto\"\n",
        lq = args.lambda_q,
        off = list(&mid),
        ph = list(&vec![-std::f64::consts::FRAC_PI_2; n]),
        q0 = list(&mid.iter().zip(&amp).map(|(m, a)| m - a).collect::<Vec<_>>()),
        amp = list(&amp),
        f = list(&vec![FREQ_HZ; n]),
        qd = list(&vec![START_QD; n]),
    );
    out
}

/// Runs `optctl scenario --template`. The rate must be positive and finite (bad input
/// otherwise, exit 2).
pub fn run(args: &ScenarioArgs) -> Result<(), CliError> {
    if !(args.lambda_q.is_finite() && args.lambda_q > 0.0) {
        return Err(CliError::input(format!(
            "--lambda-q {}: the rate must be positive and finite",
            args.lambda_q
        )));
    }
    let model = args.model.load(&args.template)?;
    let abs = std::path::absolute(&args.template)
        .map_err(|e| CliError::input(format!("{}: {e}", args.template.display())))?;
    write_stdout(&template(&model, &abs.display().to_string(), args))
}
