//! One XML start tag of a URDF as the reader sees it: its attributes decoded once, the
//! link or joint that owns it, and the checked reading of its numbers (`f64::from_str` on
//! whitespace-separated tokens), `<origin>` and `<limit>` for a URDF version.

use super::types::{Limit, Pose};
use crate::error::ModelError;
use crate::warning::ModelWarning;
use quick_xml::events::BytesStart;

/// URDF `version` as (major, minor); missing or malformed reads as 1.0 (as urdfdom).
pub(super) fn parse_version(v: Option<&str>) -> (u32, u32) {
    v.and_then(|v| {
        let (major, minor) = v.trim().split_once('.')?;
        Some((major.parse().ok()?, minor.parse().ok()?))
    })
    .unwrap_or((1, 0))
}

/// Converts a quaternion (x, y, z, w) to roll, pitch, yaw as urdfdom_headers'
/// `Rotation::getRPY` (and urdf-rs) do.
fn quaternion_to_rpy([x, y, z, w]: [f64; 4]) -> [f64; 3] {
    let norm = (x * x + y * y + z * z + w * w).sqrt();
    let [x, y, z, w] = if norm > 0.0 {
        [x / norm, y / norm, z / norm, w / norm]
    } else {
        [0.0, 0.0, 0.0, 1.0]
    };
    let sin_pitch = -2.0 * (x * z - w * y);
    if sin_pitch <= -0.99999 {
        [0.0, -std::f64::consts::FRAC_PI_2, 2.0 * x.atan2(-y)]
    } else if sin_pitch >= 0.99999 {
        [0.0, std::f64::consts::FRAC_PI_2, 2.0 * (-x).atan2(y)]
    } else {
        let (sqx, sqy, sqz, sqw) = (x * x, y * y, z * z, w * w);
        [
            (2.0 * (y * z + w * x)).atan2(sqw - sqx - sqy + sqz),
            sin_pitch.asin(),
            (2.0 * (x * y + w * z)).atan2(sqw + sqx - sqy - sqz),
        ]
    }
}

/// The next XML event of `reader` over `text`; a read error is `NotUrdf` naming `file` and
/// the line.
pub(super) fn next_event<'a>(
    reader: &mut quick_xml::Reader<&'a [u8]>,
    text: &str,
    file: &str,
) -> Result<quick_xml::events::Event<'a>, ModelError> {
    reader.read_event().map_err(|err| ModelError::NotUrdf {
        file: file.to_string(),
        reason: format!(
            "XML error near line {}: {err}",
            line_of(text, reader.error_position())
        ),
    })
}

pub(super) fn line_of(text: &str, pos: u64) -> usize {
    let pos = (pos as usize).min(text.len());
    text.as_bytes()[..pos]
        .iter()
        .filter(|b| **b == b'\n')
        .count()
        + 1
}

/// One element's attributes, decoded and unescaped, with what names it in errors.
pub(super) struct Element<'a> {
    text: &'a str,
    file: &'a str,
    /// `link 'arm'` or `joint 'j'` (the owner).
    pub owner: String,
    /// Element name.
    pub name: String,
    /// Byte offset of the element.
    pos: u64,
    attrs: Vec<(String, String)>,
}

impl Element<'_> {
    fn label(&self) -> String {
        format!(
            "{} <{}> (line {})",
            self.owner,
            self.name,
            line_of(self.text, self.pos)
        )
    }

    /// The warning for this element repeating one already read in `owner`.
    pub(super) fn repeated(&self, owner: &str) -> ModelWarning {
        ModelWarning::RepeatedElement {
            file: self.file.to_string(),
            owner: owner.to_string(),
            element: self.name.clone(),
            line: line_of(self.text, self.pos),
        }
    }

    pub(super) fn not_urdf(&self, what: &str) -> ModelError {
        ModelError::NotUrdf {
            file: self.file.to_string(),
            reason: format!("{}: {what}", self.label()),
        }
    }

    pub(super) fn get(&self, name: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.as_str())
    }

    pub(super) fn required(&self, name: &str) -> Result<&str, ModelError> {
        self.get(name)
            .ok_or_else(|| self.not_urdf(&format!("the attribute {name} is missing")))
    }

    /// Parses `N` whitespace-separated numbers of attribute `name`, if present.
    pub(super) fn numbers<const N: usize>(
        &self,
        name: &str,
        finite: bool,
    ) -> Result<Option<[f64; N]>, ModelError> {
        let Some(value) = self.get(name) else {
            return Ok(None);
        };
        let bad = || ModelError::BadNumber {
            file: self.file.to_string(),
            element: self.label(),
            attribute: name.to_string(),
            value: value.to_string(),
            expected: if N == 1 {
                "a number".to_string()
            } else {
                format!("{N} numbers")
            },
        };
        let mut out = [0.0; N];
        let mut k = 0;
        for tok in value.split_whitespace() {
            let x: f64 = tok.parse().map_err(|_| bad())?;
            if x.is_nan() || (finite && !x.is_finite()) {
                return Err(ModelError::NonFinite {
                    file: self.file.to_string(),
                    element: self.label(),
                    attribute: name.to_string(),
                    value: value.to_string(),
                });
            }
            if k < N {
                out[k] = x;
            }
            k += 1;
        }
        if k != N {
            return Err(bad());
        }
        Ok(Some(out))
    }

    pub(super) fn number(&self, name: &str, finite: bool) -> Result<Option<f64>, ModelError> {
        Ok(self.numbers::<1>(name, finite)?.map(|[x]| x))
    }

    pub(super) fn required_number(&self, name: &str) -> Result<f64, ModelError> {
        self.required(name)?;
        Ok(self.number(name, true)?.unwrap_or_default())
    }

    /// Reads `<origin xyz rpy quat_xyzw>` for URDF version `version`.
    pub(super) fn pose(&self, version: (u32, u32)) -> Result<Pose, ModelError> {
        let xyz = self.numbers::<3>("xyz", true)?.unwrap_or_default();
        let rpy = self.numbers::<3>("rpy", true)?;
        let quat = self.numbers::<4>("quat_xyzw", true)?;
        let rpy = match (quat, version >= (1, 1)) {
            (Some(_), true) if rpy.is_some() => {
                return Err(self.not_urdf("both rpy and quat_xyzw are given; use one"));
            }
            (Some(q), true) => quaternion_to_rpy(q),
            _ => rpy.unwrap_or_default(),
        };
        Ok(Pose { xyz, rpy })
    }

    /// Reads `<limit>` for URDF version `version`.
    pub(super) fn limit(&self, version: (u32, u32)) -> Result<Limit, ModelError> {
        let lower = self.number("lower", false)?;
        let upper = self.number("upper", false)?;
        let effort = self.number("effort", false)?;
        let velocity = self.number("velocity", false)?;
        let mut later = [0.0; 3];
        for (k, name) in ["acceleration", "deceleration", "jerk"].iter().enumerate() {
            later[k] = self.number(name, false)?.unwrap_or_default();
        }
        if version < (1, 2) {
            return Ok(Limit {
                lower: lower.unwrap_or_default(),
                upper: upper.unwrap_or_default(),
                effort: effort.unwrap_or_default(),
                velocity: velocity
                    .ok_or_else(|| self.not_urdf("the attribute velocity is missing"))?,
            });
        }
        if let (Some(lower), Some(upper)) = (lower, upper)
            && upper < lower
        {
            return Err(self.not_urdf(&format!(
                "upper position limit {upper} is below the lower position limit {lower}"
            )));
        }
        let named = [
            ("effort", effort.unwrap_or_default()),
            ("velocity", velocity.unwrap_or_default()),
        ];
        let later_named = ["acceleration", "deceleration", "jerk"]
            .into_iter()
            .zip(later);
        for (name, value) in named.into_iter().chain(later_named) {
            if value < 0.0 {
                return Err(self.not_urdf(&format!("{name} {value} is negative")));
            }
        }
        Ok(Limit {
            lower: lower.unwrap_or(f64::NEG_INFINITY),
            upper: upper.unwrap_or(f64::INFINITY),
            effort: effort.unwrap_or(f64::INFINITY),
            velocity: velocity.unwrap_or(f64::INFINITY),
        })
    }
}

/// Stores what `read` gives in `slot` unless an earlier element filled it. A repeated
/// element is not read at all (urdfdom reads the first and never looks at the others); a
/// [`ModelWarning::RepeatedElement`] naming `owner` records it.
pub(super) fn first<T>(
    slot: &mut Option<T>,
    e: &Element<'_>,
    owner: &str,
    warnings: &mut Vec<ModelWarning>,
    read: impl FnOnce() -> Result<T, ModelError>,
) -> Result<(), ModelError> {
    if slot.is_some() {
        warnings.push(e.repeated(owner));
        return Ok(());
    }
    *slot = Some(read()?);
    Ok(())
}

/// Decodes one start tag (all its attributes, so malformed ones are errors anywhere).
pub(super) fn element<'a>(
    e: &BytesStart<'_>,
    text: &'a str,
    file: &'a str,
    pos: u64,
    decoder: quick_xml::encoding::Decoder,
) -> Result<Element<'a>, ModelError> {
    let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
    let mut attrs = Vec::new();
    for a in e.attributes() {
        let a = a.map_err(|err| ModelError::NotUrdf {
            file: file.to_string(),
            reason: format!("malformed attribute: {err}"),
        })?;
        let key = String::from_utf8_lossy(a.key.as_ref()).into_owned();
        let v = a
            .decode_and_unescape_value(decoder)
            .map_err(|err| ModelError::NotUrdf {
                file: file.to_string(),
                reason: format!("attribute {key}: {err}"),
            })?;
        attrs.push((key, v.into_owned()));
    }
    Ok(Element {
        text,
        file,
        owner: String::new(),
        name,
        pos,
        attrs,
    })
}
