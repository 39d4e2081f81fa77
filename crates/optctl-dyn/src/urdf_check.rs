//! A strict pass over the raw URDF XML before urdf-rs reads it.
//!
//! urdf-rs is lenient where a dynamics model must not be: a vector attribute such as
//! `xyz="0 0 1abc 2"` keeps the tokens that parse and drops the rest (here `[0, 0, 2]`),
//! NaN and infinities are accepted, a document whose root is not `<robot>` is read as an
//! empty robot, and a missing `<inertial>` silently becomes mass 0. This pass checks every
//! numeric attribute of the elements urdf-rs reads (count, syntax, finiteness), the root
//! element, joint types and the nesting depth, and records which links have an
//! `<inertial>`.

use crate::error::ModelError;
use quick_xml::Reader;
use quick_xml::encoding::Decoder;
use quick_xml::events::{BytesStart, Event};
use std::collections::HashSet;

/// What the raw pass learned.
#[derive(Debug, Default)]
pub(crate) struct RawFacts {
    /// Links (top-level `<link name>`) that contain an `<inertial>` element.
    pub links_with_inertial: HashSet<String>,
}

/// Numeric attributes per element: (element, attribute, components, must be finite).
const NUMERIC: &[(&str, &str, usize, bool)] = &[
    ("origin", "xyz", 3, true),
    ("origin", "rpy", 3, true),
    ("origin", "quat_xyzw", 4, true),
    ("axis", "xyz", 3, true),
    ("mass", "value", 1, true),
    ("inertia", "ixx", 1, true),
    ("inertia", "ixy", 1, true),
    ("inertia", "ixz", 1, true),
    ("inertia", "iyy", 1, true),
    ("inertia", "iyz", 1, true),
    ("inertia", "izz", 1, true),
    ("limit", "lower", 1, false),
    ("limit", "upper", 1, false),
    ("limit", "effort", 1, false),
    ("limit", "velocity", 1, false),
    ("limit", "acceleration", 1, false),
    ("limit", "deceleration", 1, false),
    ("limit", "jerk", 1, false),
    ("dynamics", "damping", 1, true),
    ("dynamics", "friction", 1, true),
    ("calibration", "rising", 1, false),
    ("calibration", "falling", 1, false),
    ("mimic", "multiplier", 1, false),
    ("mimic", "offset", 1, false),
    ("safety_controller", "soft_lower_limit", 1, false),
    ("safety_controller", "soft_upper_limit", 1, false),
    ("safety_controller", "k_position", 1, false),
    ("safety_controller", "k_velocity", 1, false),
    ("box", "size", 3, false),
    ("cylinder", "radius", 1, false),
    ("cylinder", "length", 1, false),
    ("capsule", "radius", 1, false),
    ("capsule", "length", 1, false),
    ("sphere", "radius", 1, false),
    ("mesh", "scale", 3, false),
    ("color", "rgba", 4, false),
];

/// Deepest element nesting accepted. URDFs nest a few levels; urdf-rs reads nested
/// elements recursively, so a document nested thousands of levels deep would overflow the
/// stack.
const MAX_DEPTH: usize = 128;

const JOINT_TYPES: &[&str] = &[
    "revolute",
    "continuous",
    "prismatic",
    "fixed",
    "floating",
    "planar",
    "spherical",
];

fn line_of(text: &str, pos: u64) -> usize {
    let pos = (pos as usize).min(text.len());
    text.as_bytes()[..pos]
        .iter()
        .filter(|b| **b == b'\n')
        .count()
        + 1
}

fn attr(
    e: &BytesStart<'_>,
    name: &str,
    file: &str,
    decoder: Decoder,
) -> Result<Option<String>, ModelError> {
    for a in e.attributes() {
        let a = a.map_err(|err| ModelError::NotUrdf {
            file: file.to_string(),
            reason: format!("malformed attribute: {err}"),
        })?;
        if a.key.as_ref() == name.as_bytes() {
            let v = a
                .decode_and_unescape_value(decoder)
                .map_err(|err| ModelError::NotUrdf {
                    file: file.to_string(),
                    reason: format!("attribute {name}: {err}"),
                })?;
            return Ok(Some(v.into_owned()));
        }
    }
    Ok(None)
}

/// Checks one numeric attribute value.
fn check_number(
    file: &str,
    element: &str,
    attribute: &str,
    value: &str,
    count: usize,
    finite: bool,
) -> Result<(), ModelError> {
    let bad = || ModelError::BadNumber {
        file: file.to_string(),
        element: element.to_string(),
        attribute: attribute.to_string(),
        value: value.to_string(),
        expected: if count == 1 {
            "a number".to_string()
        } else {
            format!("{count} numbers")
        },
    };
    let mut k = 0;
    for tok in value.split_whitespace() {
        let x: f64 = tok.parse().map_err(|_| bad())?;
        if x.is_nan() || (finite && !x.is_finite()) {
            return Err(ModelError::NonFinite {
                file: file.to_string(),
                element: element.to_string(),
                attribute: attribute.to_string(),
                value: value.to_string(),
            });
        }
        k += 1;
    }
    if k != count {
        return Err(bad());
    }
    Ok(())
}

/// Runs the raw pass over `text` (`file` names the source in errors).
pub(crate) fn check_raw(text: &str, file: &str) -> Result<RawFacts, ModelError> {
    let mut reader = Reader::from_str(text);
    let decoder = reader.decoder();
    let mut facts = RawFacts::default();
    // Element names from the root down, and the owning top-level link/joint.
    let mut stack: Vec<String> = Vec::new();
    let mut owner: Option<(String, String)> = None; // (kind, name)
    let mut seen_root = false;
    loop {
        let pos = reader.buffer_position();
        let ev = reader.read_event().map_err(|err| ModelError::NotUrdf {
            file: file.to_string(),
            reason: format!(
                "XML error near line {}: {err}",
                line_of(text, reader.error_position())
            ),
        })?;
        let (e, empty) = match &ev {
            Event::Start(e) => (e, false),
            Event::Empty(e) => (e, true),
            Event::End(_) => {
                stack.pop();
                if stack.len() == 1 {
                    owner = None;
                }
                continue;
            }
            Event::Eof => break,
            _ => continue,
        };
        let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
        if stack.is_empty() {
            if seen_root {
                return Err(ModelError::NotUrdf {
                    file: file.to_string(),
                    reason: format!(
                        "a second root element <{name}> at line {}",
                        line_of(text, pos)
                    ),
                });
            }
            seen_root = true;
            if name != "robot" {
                return Err(ModelError::NotUrdf {
                    file: file.to_string(),
                    reason: format!("the root element is <{name}>, expected <robot>"),
                });
            }
        } else if stack.len() == 1 && (name == "link" || name == "joint") {
            let n = attr(e, "name", file, decoder)?.unwrap_or_default();
            if name == "joint" {
                let ty = attr(e, "type", file, decoder)?.unwrap_or_default();
                if !JOINT_TYPES.contains(&ty.as_str()) {
                    return Err(ModelError::UnsupportedJoint {
                        file: file.to_string(),
                        joint: n,
                        kind: ty,
                    });
                }
            }
            owner = Some((name.clone(), n));
        } else if let Some((kind, owner_name)) = &owner {
            if kind == "link" && stack.len() == 2 && name == "inertial" {
                facts.links_with_inertial.insert(owner_name.clone());
            }
            for (el, at, count, finite) in NUMERIC {
                if *el != name {
                    continue;
                }
                if let Some(v) = attr(e, at, file, decoder)? {
                    let line = line_of(text, pos);
                    let element = format!("{kind} '{owner_name}' <{name}> (line {line})");
                    check_number(file, &element, at, &v, *count, *finite)?;
                }
            }
        }
        if !empty {
            if stack.len() >= MAX_DEPTH {
                return Err(ModelError::NotUrdf {
                    file: file.to_string(),
                    reason: format!(
                        "elements nested more than {MAX_DEPTH} levels deep (<{name}> at line {})",
                        line_of(text, pos)
                    ),
                });
            }
            stack.push(name);
        } else if stack.len() == 1 {
            owner = None;
        }
    }
    if !seen_root {
        return Err(ModelError::NotUrdf {
            file: file.to_string(),
            reason: "no XML element found".to_string(),
        });
    }
    Ok(facts)
}
