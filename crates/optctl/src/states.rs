//! The states file of `optctl dynamics` and `optctl regressor`:
//! `{"joints": [..], "samples": [{"q": [..], "qd": [..], ...}]}`, per sample one joint
//! vector per field, one value per joint: in the order of `"joints"` (names of the robot's
//! joints, each once, all of them) when the file gives it, mapped by name into the model's
//! order; in the model's joint order without it.
//!
//! The file is read into a derived type in which every level keeps what does not have the
//! expected shape ([`Shaped::Other`]), so that a wrong file is reported with its path, the
//! sample, the field and the entry (`sample 1: qd[2] = null is not a finite number`)
//! instead of serde's position alone. All errors are bad input (exit code 2).

use optctl_dyn::MimicJoint;
use std::collections::BTreeMap;
use std::path::Path;

use serde::Deserialize;
use serde::de::IgnoredAny;
use serde_json::error::Category;

use crate::error::CliError;

/// A value of the expected shape `T`, or whatever else the file holds in its place (kept
/// for the error message).
#[derive(Deserialize)]
#[serde(untagged)]
enum Shaped<T> {
    Expected(T),
    Other(serde_json::Value),
}

/// One sample as read: field name -> joint vector (entries not yet checked).
type RawSample = BTreeMap<String, Shaped<Vec<Shaped<f64>>>>;

/// The file as read: `joints`, `samples` and any other (unknown) top-level keys.
#[derive(Deserialize)]
#[serde(expecting = "a JSON object")]
struct StatesFile {
    joints: Option<Shaped<Vec<Shaped<String>>>>,
    samples: Option<Shaped<Vec<Shaped<RawSample>>>>,
    #[serde(flatten)]
    unknown: BTreeMap<String, IgnoredAny>,
}

/// The joint vectors a command reads from each sample: `q` first, which every sample
/// must hold, then the rates and accelerations, zeros when absent (the same default in
/// every command that reads a states file).
pub struct Fields<'a> {
    /// The field names, in the order the command reads them; the first is required.
    pub names: &'a [&'a str],
    /// What the fields are the inputs of (`--kind paper`), for the messages.
    pub of: Option<String>,
}

/// One checked sample: per name of [`Fields::names`], its values (as many as the robot
/// has joints, all finite; zeros for an absent field after the first).
pub type Sample = Vec<Vec<f64>>;

/// Reads the states file at `path` and checks every sample against `fields` for a robot
/// whose joints (coordinates), in model order, are `joints`; `mimic` are its coupled mimic
/// joints, which have no value of their own. The samples come back in model order.
pub fn read(
    path: &Path,
    fields: &Fields<'_>,
    joints: &[String],
    mimic: &[MimicJoint],
) -> Result<Vec<Sample>, CliError> {
    let n = joints.len();
    let file = path.display();
    let shape = format!(
        "{{\"samples\": [{{{}}}]}}",
        fields
            .names
            .iter()
            .map(|f| format!("\"{f}\": [..]"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::input(format!("{file}: cannot read the states file: {e}")))?;
    let not_states =
        |why: String| CliError::input(format!("{file}: not a states file {shape}: {why}"));
    let doc: StatesFile = serde_json::from_str(&text).map_err(|e| match e.classify() {
        Category::Data => not_states(e.to_string()),
        _ => {
            let of = fields
                .of
                .as_ref()
                .map(|o| format!(" for {o}"))
                .unwrap_or_default();
            CliError::input(format!(
                "{file}: not valid JSON ({e}); states{of} are finite JSON numbers in {shape}"
            ))
        }
    })?;
    if let Some(key) = doc.unknown.keys().next() {
        return Err(not_states(format!("unknown key \"{key}\"")));
    }
    let order = match doc.joints {
        None => None,
        Some(Shaped::Expected(names)) => {
            let names = names
                .into_iter()
                .map(|x| match x {
                    Shaped::Expected(name) => Ok(name),
                    Shaped::Other(v) => Err(not_states(format!(
                        "\"joints\" holds {v}, not a joint name"
                    ))),
                })
                .collect::<Result<Vec<String>, CliError>>()?;
            Some(
                model_index(&names, joints, mimic)
                    .map_err(|why| CliError::input(format!("{file}: \"joints\": {why}")))?,
            )
        }
        Some(Shaped::Other(_)) => {
            return Err(not_states(
                "\"joints\" is not an array of joint names".into(),
            ));
        }
    };
    let Some(Shaped::Expected(samples)) = doc.samples else {
        return Err(not_states("no \"samples\" array".into()));
    };
    samples
        .into_iter()
        .enumerate()
        .map(|(k, s)| match s {
            Shaped::Expected(s) => {
                let bad = |why: String| CliError::input(format!("{file}: sample {k}: {why}"));
                let mut sample = check_sample(s, fields, n).map_err(bad)?;
                if let Some(order) = &order {
                    for v in &mut sample {
                        let mut x = vec![0.0; n];
                        for (f, &i) in order.iter().enumerate() {
                            x[i] = v[f];
                        }
                        *v = x;
                    }
                }
                Ok(sample)
            }
            Shaped::Other(_) => Err(not_states(format!("sample {k} is not an object"))),
        })
        .collect()
}

/// For the joint names of a states file, each one's index in the model's order `joints`.
/// Every model joint must be listed exactly once; the error names the first unknown,
/// repeated or missing joint.
fn model_index(
    names: &[String],
    joints: &[String],
    mimic: &[MimicJoint],
) -> Result<Vec<usize>, String> {
    let mut seen = vec![false; joints.len()];
    let mut out = Vec::with_capacity(names.len());
    for name in names {
        if let Some(m) = mimic.iter().find(|m| &m.joint == name) {
            return Err(format!(
                "joint '{name}' is a mimic joint (it follows '{}'), not a coordinate of the \
                 coupled model: list only {}, or use --mimic independent",
                m.follows,
                joints.join(", ")
            ));
        }
        let Some(i) = joints.iter().position(|j| j == name) else {
            return Err(format!(
                "unknown joint '{name}' (the robot's joints: {})",
                joints.join(", ")
            ));
        };
        if seen[i] {
            return Err(format!("joint '{name}' is listed twice"));
        }
        seen[i] = true;
        out.push(i);
    }
    if let Some(i) = seen.iter().position(|s| !s) {
        return Err(format!(
            "joint '{}' is missing (list every joint of the robot: {})",
            joints[i],
            joints.join(", ")
        ));
    }
    Ok(out)
}

/// The checks of one sample, in order: unknown fields, then per field (in the order of
/// `fields.names`) presence, an array, its length and finite entries. The error is the
/// reason, for the caller to prefix with the file and the sample.
fn check_sample(mut s: RawSample, fields: &Fields<'_>, n: usize) -> Result<Sample, String> {
    if let Some(key) = s.keys().find(|k| !fields.names.contains(&k.as_str())) {
        let of = fields
            .of
            .as_ref()
            .map(|o| format!(" of {o}"))
            .unwrap_or_default();
        return Err(format!(
            "unknown key \"{key}\" (the inputs{of} are {})",
            fields.names.join(", ")
        ));
    }
    let mut out = Vec::with_capacity(fields.names.len());
    for (i, f) in fields.names.iter().enumerate() {
        let v = match s.remove(*f) {
            None if i == 0 => {
                let who = fields.of.as_deref().unwrap_or("each sample");
                return Err(format!(
                    "{f} is missing ({who} needs {f}; {} default to zeros)",
                    fields.names[1..].join(", ")
                ));
            }
            None => {
                out.push(vec![0.0; n]);
                continue;
            }
            Some(Shaped::Other(_)) => return Err(format!("{f} is not an array")),
            Some(Shaped::Expected(v)) => v,
        };
        if v.len() != n {
            return Err(format!(
                "{f} has {} values, the robot has {n} joints",
                v.len()
            ));
        }
        let x = v
            .into_iter()
            .enumerate()
            .map(|(j, e)| match e {
                Shaped::Expected(x) if x.is_finite() => Ok(x),
                Shaped::Expected(x) => Err(format!("{f}[{j}] = {x} is not a finite number")),
                Shaped::Other(e) => Err(format!("{f}[{j}] = {e} is not a finite number")),
            })
            .collect::<Result<Vec<f64>, String>>()?;
        out.push(x);
    }
    Ok(out)
}
