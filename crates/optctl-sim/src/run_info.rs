//! What the plots and `summary.json` say about a run beyond its log: joint names and
//! units, URDF effort limits, and per adapted parameter its unit and the plant's true
//! value. Written into `summary.json` (`joints`, `joint_units`, `effort_limits`,
//! `thetahat: [{name, final, true, error, unit}]`) and read back from it.

use serde_json::{Value, json};

use crate::simulate::Summary;

/// Joints and adapted parameters of a run.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RunInfo {
    /// Joint names, in the order of q.
    pub joint_names: Vec<String>,
    /// Per joint: prismatic (m, N) rather than revolute (rad, N m).
    pub prismatic: Vec<bool>,
    /// Per joint: the model's effort limit \[N m or N\], None where it has none.
    pub effort_limits: Vec<Option<f64>>,
    /// Names of the adapted parameters thetahat of (49).
    pub theta_names: Vec<String>,
    /// The plant's value of each adapted parameter (payload included), None if unknown.
    pub theta_true: Vec<Option<f64>>,
}

/// Unit of an inertial parameter `<body>.<m|mcx|mcy|mcz|Ixx|Ixy|Iyy|Ixz|Iyz|Izz>` (the
/// 10 standard parameters per body: mass, first moments m c, inertia about the joint frame
/// origin): `kg`, `kg m` or `kg m^2`; None for a name of another form. The baseline laws
/// (Slotine-Li) adapt the same parameters.
pub fn param_unit(name: &str) -> Option<&'static str> {
    let suffix = name.rsplit_once('.').map_or(name, |(_, s)| s);
    match suffix {
        "m" => Some("kg"),
        "mcx" | "mcy" | "mcz" => Some("kg m"),
        "Ixx" | "Ixy" | "Iyy" | "Ixz" | "Iyz" | "Izz" => Some("kg m^2"),
        _ => None,
    }
}

/// A number as JSON, null when not finite.
fn num(v: f64) -> Value {
    if v.is_finite() { json!(v) } else { Value::Null }
}

impl RunInfo {
    /// Joint position unit of joint `i`: `rad` or `m`.
    pub fn q_unit(&self, i: usize) -> &'static str {
        if self.prismatic.get(i).copied().unwrap_or(false) {
            "m"
        } else {
            "rad"
        }
    }
    /// Effort unit of joint `i`: `N m` or `N`.
    pub fn tau_unit(&self, i: usize) -> &'static str {
        if self.prismatic.get(i).copied().unwrap_or(false) {
            "N"
        } else {
            "N m"
        }
    }

    /// `summary` as JSON with the keys of this run added: `joints`, `joint_units`,
    /// `effort_limits` (number or null per joint) and, next to `thetahat_final`,
    /// `thetahat`: per parameter `name`, `final`, `true` (null when the plant has none),
    /// `error` = final - true (null without a true value) and `unit` (null when unknown).
    pub fn summary_json(&self, summary: &Summary) -> Value {
        let mut v = serde_json::to_value(summary).unwrap_or(Value::Null);
        let Some(m) = v.as_object_mut() else { return v };
        m.insert("joints".into(), json!(self.joint_names));
        let units: Vec<&str> = (0..self.joint_names.len())
            .map(|i| self.q_unit(i))
            .collect();
        m.insert("joint_units".into(), json!(units));
        let eff: Vec<Value> = self
            .effort_limits
            .iter()
            .map(|e| e.map_or(Value::Null, num))
            .collect();
        m.insert("effort_limits".into(), Value::Array(eff));
        let fin = summary.thetahat_final.clone().unwrap_or_default();
        let th: Vec<Value> = self
            .theta_names
            .iter()
            .enumerate()
            .map(|(k, name)| {
                let f = fin.get(k).copied().unwrap_or(f64::NAN);
                let t = self.theta_true.get(k).copied().flatten();
                json!({
                    "name": name,
                    "final": num(f),
                    "true": t.map_or(Value::Null, num),
                    "error": t.map_or(Value::Null, |t| num(f - t)),
                    "unit": param_unit(name),
                })
            })
            .collect();
        m.insert("thetahat".into(), Value::Array(th));
        v
    }

    /// Reads the keys [`RunInfo::summary_json`] writes (missing keys: no joints, revolute,
    /// no limits, no parameters).
    pub fn from_summary(v: &Value) -> RunInfo {
        let strings = |key: &str| -> Vec<String> {
            v[key].as_array().map_or(vec![], |a| {
                a.iter()
                    .map(|x| x.as_str().unwrap_or("").to_string())
                    .collect()
            })
        };
        let joint_names = strings("joints");
        let prismatic = strings("joint_units").iter().map(|u| u == "m").collect();
        let effort_limits = v["effort_limits"]
            .as_array()
            .map_or(vec![], |a| a.iter().map(Value::as_f64).collect());
        let th = v["thetahat"].as_array().cloned().unwrap_or_default();
        RunInfo {
            joint_names,
            prismatic,
            effort_limits,
            theta_names: th
                .iter()
                .map(|x| x["name"].as_str().unwrap_or("").to_string())
                .collect(),
            theta_true: th.iter().map(|x| x["true"].as_f64()).collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_of_the_standard_parameters() {
        assert_eq!(param_unit("link2.m"), Some("kg"));
        assert_eq!(param_unit("panda_link7.mcy"), Some("kg m"));
        assert_eq!(param_unit("panda_link7.Ixz"), Some("kg m^2"));
        assert_eq!(param_unit("friction"), None);
    }
}
