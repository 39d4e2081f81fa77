//! Scenario files (TOML): plant, controller model, weights, law, unknown parameters,
//! reference, initial state, duration, integrator and logging. Every key is documented in
//! `docs/scenario.md`; unknown keys are rejected with a suggestion. Sections with kinds
//! are tagged enums: `[plant]` / `[controller.model]` by `model`, `[controller]` by `law`,
//! `[reference]` by `type`; `integrator.method` is an enum.
//!
//! ```
//! use optctl_sim::{PAPER_FIG3, Scenario, simulate};
//!
//! let mut s = Scenario::parse(PAPER_FIG3, "paper-fig3.toml")?;
//! s.duration = 0.1;
//! let mut p = s.prepare(std::path::Path::new("."), "paper-fig3.toml")?;
//! let r = simulate(&mut p.closed_loop, &p.x0, &p.options, None)?;
//! assert!(r.summary.j_final > 0.0);
//! # Ok::<(), optctl_sim::SimError>(())
//! ```

mod baselines;
mod controller;
mod inherit;
mod integrator;
mod model;
mod perturb;
mod prepare;
mod reference;
mod tagged;
mod weights;

use std::path::Path;

use optctl_ctrl::params::edit_distance;
use serde::Deserialize;

pub use controller::{AdaptiveSetup, AdaptiveSpec, ControllerSpec};
pub use inherit::inherit_table;
pub use integrator::{IntegratorSpec, Method};
pub use model::{
    BoxModel, BuiltModel, Coriolis, Mimic, ModelSpec, Payload, SimModel, TwoLinkSpec, UrdfSpec,
};
pub use perturb::{DisturbanceSpec, NoiseSpec, PerJoint};
pub use prepare::{Models, Prepared, reference_at_start};
pub use reference::ReferenceSpec;
pub use weights::{MatrixSpec, Weights};

use crate::error::SimError;

/// The paper's Fig. 3 example (known parameters, law 59), embedded.
pub const PAPER_FIG3: &str = include_str!("../scenarios/paper-fig3.toml");
/// The paper's Fig. 4 example (adaptive, theta = m2), embedded.
pub const PAPER_FIG4: &str = include_str!("../scenarios/paper-fig4.toml");

/// A scenario file as written.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Name used in titles.
    #[serde(default = "default_name")]
    pub name: String,
    /// Simulated time \[s\].
    pub duration: f64,
    /// Log samples per second.
    #[serde(default = "default_log_rate")]
    pub log_rate: f64,
    /// The simulated robot.
    pub plant: ModelSpec,
    /// The law (the optimal law on the plant's model when absent).
    #[serde(default, deserialize_with = "controller::deserialize")]
    pub controller: ControllerSpec,
    /// Q, R, S of eqs (16), (29).
    pub weights: Weights,
    /// q_r(t) (hold at zero when absent).
    #[serde(default, deserialize_with = "reference::deserialize")]
    pub reference: ReferenceSpec,
    /// q(0), qd(0).
    pub initial: Initial,
    /// Integration and sampling.
    #[serde(default)]
    pub integrator: IntegratorSpec,
    /// Sensor noise and encoder resolution at the control samples.
    #[serde(default)]
    pub noise: Option<NoiseSpec>,
    /// An additive torque held at the control rate.
    #[serde(default)]
    pub disturbance: Option<DisturbanceSpec>,
}

fn default_name() -> String {
    "scenario".into()
}
fn default_log_rate() -> f64 {
    100.0
}

/// Initial state.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Initial {
    /// q(0) \[rad or m\]: one number for every joint, or one per joint.
    pub q: PerJoint,
    /// qdot(0) (zeros when absent): one number for every joint, or one per joint.
    #[serde(default)]
    pub qd: Option<PerJoint>,
    /// Added to q(0) of the plant (one number for all joints or one per joint); the
    /// reference and the classical laws' linearization point stay where they were.
    #[serde(default)]
    pub q_offset: Option<PerJoint>,
}

/// " (did you mean `x`?)" for serde's "unknown field `key`, expected one of `a`, `b`"
/// (or "unknown variant"), when a candidate is within edit distance 3.
fn suggest(msg: &str) -> String {
    let Some(start) = msg
        .find("unknown field `")
        .or_else(|| msg.find("unknown variant `"))
    else {
        return String::new();
    };
    let rest = &msg[start..];
    let mut quoted = rest.split('`').skip(1).step_by(2);
    let Some(key) = quoted.next() else {
        return String::new();
    };
    let best = quoted.min_by_key(|c| edit_distance(key, c));
    match best {
        Some(b) if edit_distance(key, b) <= 3 => format!(" (did you mean `{b}`?)"),
        _ => String::new(),
    }
}

/// The table (`plant`, `controller.model`, ...) whose text holds byte `at`: the last
/// `[header]` line up to the line of `at`.
fn table_at(text: &str, at: usize) -> Option<String> {
    let end = text.get(at..)?.find('\n').map_or(text.len(), |i| at + i);
    let before = text.get(..end)?;
    before.lines().rev().find_map(|line| {
        let l = line.split('#').next()?.trim();
        let inner = l.strip_prefix('[')?.strip_suffix(']')?;
        let inner = inner.trim_start_matches('[').trim_end_matches(']').trim();
        inner
            .starts_with(|c: char| c.is_ascii_alphabetic() || c == '_' || c == '"')
            .then(|| inner.to_string())
    })
}

impl Scenario {
    /// Parses TOML text; `file` names the source in errors, which give the line, the
    /// table and, for a misspelt key or kind, the closest valid one.
    /// `[controller.model]` inherits the keys of `[plant]` it does not give
    /// ([`inherit_table`]).
    pub fn parse(text: &str, file: &str) -> Result<Self, SimError> {
        let read = || -> Result<Self, toml::de::Error> {
            let mut doc = toml::de::DeTable::parse(text)?;
            inherit::inherit_document(doc.get_mut());
            Self::deserialize(toml::de::Deserializer::from(doc)).map_err(|mut e| {
                e.set_input(Some(text));
                e
            })
        };
        read().map_err(|e| {
            let table = e
                .span()
                .and_then(|s| table_at(text, s.start))
                .map_or(String::new(), |t| format!("\nin table [{t}]"));
            SimError::Scenario {
                file: file.into(),
                reason: format!(
                    "{}{}{table}",
                    e.to_string().trim_end(),
                    suggest(e.message())
                ),
            }
        })
    }

    /// Reads and parses a scenario file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, SimError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| SimError::Io {
            path: path.display().to_string(),
            source,
        })?;
        Self::parse(&text, &path.display().to_string())
    }
}
