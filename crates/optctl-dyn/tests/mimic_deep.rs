//! `Mdot` of a coupled model on a 70-joint chain with two branches: a mimic joint below
//! its own source (entries written twice by one pair), one past the 64th body of a path,
//! and one on another branch (entries two branches share) all give `P' Mdot P` of the
//! independent model, call after call on one workspace (a stale entry from the previous
//! call would show).

use nalgebra::{DMatrix, DVector};
use optctl_dyn::algorithms::{crba, mass_matrix_derivative};
use optctl_dyn::{Data, MimicMode, Model, UrdfOptions};
use std::fmt::Write;

const CHAIN: usize = 70;

/// Links `l1..l70` in a chain, then `b1`, `b2` on `l70` and `c1` on `l3`. Mimics: `j70`
/// follows `j2` (its ancestor) with 0.5; `jb2` follows `j69` with -1 (past the 64th put
/// of `b2`); `jc1` follows `jb1` with 2 (another branch).
fn urdf() -> String {
    let mut s = String::from(r#"<?xml version="1.0"?><robot name="deep"><link name="l0"/>"#);
    let link = |s: &mut String, name: &str, parent: &str, k: usize, mimic: &str| {
        let m = 0.5 + (k % 7) as f64 / 10.0;
        let axis = ["0 0 1", "0 1 0", "1 0 0"][k % 3];
        let _ = write!(
            s,
            r#"<link name="{name}"><inertial><origin xyz="0.01 0 0.05"/><mass value="{m}"/><inertia ixx="0.002" ixy="0" ixz="0" iyy="0.003" iyz="0" izz="0.001"/></inertial></link><joint name="j{name}" type="revolute"><parent link="{parent}"/><child link="{name}"/><origin xyz="0 0.01 0.1" rpy="0.2 0 0.3"/><axis xyz="{axis}"/><limit effort="100" lower="-3" upper="3" velocity="2"/>{mimic}</joint>"#
        );
    };
    for k in 1..=CHAIN {
        let mimic = if k == CHAIN {
            r#"<mimic joint="jl2" multiplier="0.5" offset="0.1"/>"#
        } else {
            ""
        };
        link(&mut s, &format!("l{k}"), &format!("l{}", k - 1), k, mimic);
    }
    link(&mut s, "b1", &format!("l{CHAIN}"), 1, "");
    let m69 = r#"<mimic joint="jl69" multiplier="-1"/>"#;
    link(&mut s, "b2", "b1", 2, m69);
    link(
        &mut s,
        "c1",
        "l3",
        4,
        r#"<mimic joint="jb1" multiplier="2"/>"#,
    );
    s.push_str("</robot>");
    s
}

#[test]
fn deep_coupled_mdot_is_the_reduced_full_mdot() {
    let xml = urdf();
    let load = |mode| Model::from_urdf_str_with(&xml, "deep", &UrdfOptions::default().mimic(mode));
    let model = load(MimicMode::Coupled).unwrap();
    let full = load(MimicMode::Independent).unwrap();
    assert_eq!(model.mimic_joints().len(), 3);
    let (n, nb) = (model.dof(), model.nbodies());
    let mut p = DMatrix::zeros(nb, n);
    let mut o = DVector::zeros(nb);
    for i in 0..nb {
        let (c, m, off) = model.joint_coordinate(i);
        p[(i, c)] = m;
        o[i] = off;
    }
    let (mut d, mut df) = (Data::new(&model), Data::new(&full));
    for call in 0..3 {
        let t = call as f64;
        let q: Vec<f64> = (0..n).map(|i| (0.37 * i as f64 + t).sin()).collect();
        let qd: Vec<f64> = (0..n).map(|i| 0.8 * (0.71 * i as f64 - t).cos()).collect();
        let qf = &p * DVector::from_column_slice(&q) + &o;
        let qdf = &p * DVector::from_column_slice(&qd);
        let mdot = mass_matrix_derivative(&model, &mut d, &q, &qd).clone();
        let m = d.m.clone();
        let reference = p.transpose()
            * mass_matrix_derivative(&full, &mut df, qf.as_slice(), qdf.as_slice())
            * &p;
        let err = (&mdot - &reference).amax() / reference.amax();
        assert!(err < 1e-12, "call {call}: Mdot relative error {err:e}");
        let mr = p.transpose() * crba(&full, &mut df, qf.as_slice()) * &p;
        let err = (&m - &mr).amax() / mr.amax();
        assert!(err < 1e-12, "call {call}: M relative error {err:e}");
    }
}
