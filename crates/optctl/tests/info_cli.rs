//! `optctl info URDF --json` against values read from the URDF text itself (a small
//! attribute scanner here, independent of the loader): joint limits, damping, friction,
//! mimic, and for bodies made of a single link with an unrotated `<inertial>` the mass,
//! centre of mass and inertia about it as written.

mod common;

use common::{optctl, repo, stdout};
use serde_json::Value;

/// The value of attribute `name` in the element text `elem` (`name="value"`).
fn attr(elem: &str, name: &str) -> Option<String> {
    let key = format!(" {name}=\"");
    let start = elem.find(&key)? + key.len();
    let len = elem[start..].find('"')?;
    Some(elem[start..start + len].to_string())
}

/// The opening tag `<tag .../>` inside `block`, if any.
fn element<'a>(block: &'a str, tag: &str) -> Option<&'a str> {
    let start = block.find(&format!("<{tag} "))?;
    let len = block[start..].find('>')?;
    Some(&block[start..start + len])
}

/// The text of every `<{tag} ...> ... </{tag}>` block.
fn blocks<'a>(text: &'a str, tag: &str) -> Vec<&'a str> {
    let close = format!("</{tag}>");
    let open = |r: &str| {
        [format!("<{tag} "), format!("<{tag}>")]
            .iter()
            .filter_map(|o| r.find(o.as_str()))
            .min()
    };
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(s) = open(rest) {
        let tail = &rest[s..];
        let head_end = tail.find('>').expect("tag end");
        let end = if tail[..head_end].ends_with('/') {
            head_end + 1
        } else {
            tail.find(&close).expect("closing tag") + close.len()
        };
        out.push(&tail[..end]);
        rest = &tail[end..];
    }
    out
}

fn num(s: &str) -> f64 {
    s.trim().parse().expect("number")
}

fn info(urdf: &str, extra: &[&str]) -> Value {
    let path = repo(urdf);
    let mut args = vec!["info", path.to_str().unwrap(), "--json"];
    args.extend_from_slice(extra);
    let o = optctl(&args);
    assert!(o.status.success(), "{o:?}");
    serde_json::from_str(&stdout(&o)).expect("JSON")
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * (1.0 + b.abs())
}

/// Every moving joint of the URDF is listed with its `<limit>`, `<dynamics>` and
/// `<mimic>` attributes; returns the number of joints checked.
fn check_joints(urdf: &str, json: &Value, coupled: bool) -> usize {
    let text = std::fs::read_to_string(repo(urdf)).unwrap();
    let joints = json["joints"].as_array().unwrap();
    let mut checked = 0;
    for block in blocks(&text, "joint") {
        let head = element(block, "joint").unwrap();
        let kind = attr(head, "type").unwrap();
        if kind == "fixed" {
            continue;
        }
        let name = attr(head, "name").unwrap();
        let j = joints
            .iter()
            .find(|j| j["name"] == name.as_str())
            .unwrap_or_else(|| panic!("joint {name} missing"));
        assert_eq!(j["type"], kind.as_str(), "{name}");
        let lim = element(block, "limit").unwrap();
        for key in ["lower", "upper", "effort", "velocity"] {
            let want = num(&attr(lim, key).unwrap());
            let got = j[key].as_f64().unwrap();
            assert!(close(got, want), "{name} {key}: {got} vs {want}");
        }
        let axis = element(block, "axis")
            .and_then(|a| attr(a, "xyz"))
            .unwrap_or("1 0 0".into());
        let axis: Vec<f64> = axis.split_whitespace().map(num).collect();
        for k in 0..3 {
            assert!(
                close(j["axis"][k].as_f64().unwrap(), axis[k]),
                "{name} axis"
            );
        }
        let dynamics = element(block, "dynamics");
        for key in ["damping", "friction"] {
            let want = dynamics.and_then(|d| attr(d, key)).map_or(0.0, |v| num(&v));
            assert!(close(j[key].as_f64().unwrap(), want), "{name} {key}");
        }
        match element(block, "mimic").filter(|_| coupled) {
            Some(m) => {
                let mj = &j["mimic"];
                assert_eq!(mj["follows"], attr(m, "joint").unwrap().as_str(), "{name}");
                let mult = attr(m, "multiplier").map_or(1.0, |v| num(&v));
                let off = attr(m, "offset").map_or(0.0, |v| num(&v));
                assert!(close(mj["multiplier"].as_f64().unwrap(), mult), "{name}");
                assert!(close(mj["offset"].as_f64().unwrap(), off), "{name}");
            }
            None => assert!(j["mimic"].is_null(), "{name}: {j}"),
        }
        checked += 1;
    }
    assert_eq!(checked, joints.len());
    checked
}

/// Bodies that are one link with `<inertial>` at rpy 0: mass, com and inertia about the
/// com exactly as written; returns how many were checked.
fn check_bodies(urdf: &str, json: &Value) -> usize {
    let text = std::fs::read_to_string(repo(urdf)).unwrap();
    let mut checked = 0;
    for b in json["bodies"].as_array().unwrap() {
        if b["merged_links"].as_array().unwrap().len() != 1 {
            continue;
        }
        let name = b["name"].as_str().unwrap();
        let link = blocks(&text, "link")
            .into_iter()
            .find(|l| attr(element(l, "link").unwrap(), "name").as_deref() == Some(name))
            .unwrap();
        let Some(inertial) = blocks(link, "inertial").first().copied() else {
            continue;
        };
        let origin = element(inertial, "origin").unwrap();
        let rpy: Vec<f64> = attr(origin, "rpy")
            .unwrap()
            .split_whitespace()
            .map(num)
            .collect();
        if rpy.iter().any(|&a| a != 0.0) {
            continue;
        }
        let xyz: Vec<f64> = attr(origin, "xyz")
            .unwrap()
            .split_whitespace()
            .map(num)
            .collect();
        let mass = num(&attr(element(inertial, "mass").unwrap(), "value").unwrap());
        assert!(close(b["mass"].as_f64().unwrap(), mass), "{name} mass");
        for k in 0..3 {
            let got = b["com"][k].as_f64().unwrap();
            assert!(
                (got - xyz[k]).abs() < 1e-12,
                "{name} com {k}: {got} vs {}",
                xyz[k]
            );
        }
        let ie = element(inertial, "inertia").unwrap();
        let i = |k: &str| num(&attr(ie, k).unwrap());
        let want = [
            [i("ixx"), i("ixy"), i("ixz")],
            [i("ixy"), i("iyy"), i("iyz")],
            [i("ixz"), i("iyz"), i("izz")],
        ];
        for r in 0..3 {
            for c in 0..3 {
                let got = b["inertia"][r][c].as_f64().unwrap();
                // Up to the rounding of the parallel-axis round trip m c c'.
                let tol = 1e-12 * (1.0 + mass * xyz.iter().map(|x| x * x).sum::<f64>());
                assert!(
                    (got - want[r][c]).abs() < tol,
                    "{name} I[{r}][{c}]: {got} vs {}",
                    want[r][c]
                );
            }
        }
        checked += 1;
    }
    checked
}

#[test]
fn panda_arm_joints_bodies_and_parameters() {
    let json = info("fixtures/panda_arm.urdf", &[]);
    assert_eq!(check_joints("fixtures/panda_arm.urdf", &json, true), 7);
    assert!(check_bodies("fixtures/panda_arm.urdf", &json) >= 5);
    let params = json["parameters"].as_array().unwrap();
    assert_eq!(params.len(), 70);
    assert_eq!(json["dof"], 7);
    assert!(json["warnings"].as_array().unwrap().is_empty());
}

#[test]
fn panda_with_mimic_fingers() {
    let urdf = "fixtures/corpus/panda.urdf";
    let json = info(urdf, &[]);
    assert_eq!(check_joints(urdf, &json, true), 9);
    assert!(check_bodies(urdf, &json) >= 5);
    // Nine moving bodies, eight coordinates: the right finger follows the left one.
    assert_eq!(json["dof"], 8);
    assert_eq!(json["parameters"].as_array().unwrap().len(), 90);
    let independent = info(urdf, &["--mimic", "independent"]);
    assert_eq!(independent["dof"], 9);
    assert_eq!(check_joints(urdf, &independent, false), 9);
}

#[test]
fn load_warnings_are_listed_and_strict_refuses() {
    let json = info("fixtures/bad/inertia_triangle.urdf", &[]);
    let w = json["warnings"].as_array().unwrap();
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(w[0].as_str().unwrap().contains("link 'tip'"), "{w:?}");
    let path = repo("fixtures/bad/inertia_triangle.urdf");
    let o = optctl(&["info", path.to_str().unwrap(), "--strict"]);
    assert_eq!(o.status.code(), Some(2), "{o:?}");
}

#[test]
fn text_output_names_joints_and_mimic() {
    let path = repo("fixtures/corpus/panda.urdf");
    let o = optctl(&["info", path.to_str().unwrap()]);
    assert!(o.status.success(), "{o:?}");
    let t = stdout(&o);
    assert!(t.contains("panda_joint4  revolute"), "{t}");
    assert!(t.contains("lower -3.0718  upper -0.0698  effort 87"), "{t}");
    assert!(
        t.contains("mimic: follows panda_finger_joint1 (multiplier 1, offset 0)"),
        "{t}"
    );
}

#[test]
fn missing_file_is_bad_input() {
    let o = optctl(&["info", "no/such/robot.urdf"]);
    assert_eq!(o.status.code(), Some(2), "{o:?}");
}
