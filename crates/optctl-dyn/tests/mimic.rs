//! Mimic joints in coupled coordinates against the same robot with every joint a
//! coordinate (`MimicMode::Independent`, the full-coordinate algorithms that equal
//! Pinocchio): with `q_full = P q + o`, every reduced term must be `P' X P` / `P' x`
//! (tau, M, C, G, Mdot, the three regressors, the law's torque and its adjoint, the
//! all-terms pass and forward dynamics), `Mdot_r - 2 C_r` skew, and the kinetic energy
//! the same; plus the resolution rules (chains, branches, later in the document, errors).

use nalgebra::{DMatrix, DVector};
use optctl_core::rng::{Lcg64, Rng64};
use optctl_dyn::algorithms::{
    AllTerms, RneaMdotAdjoint, RneaMdotInput, RneaMdotPass, all_terms, coriolis_matrix, crba,
    forward_dynamics, gravity, kinetic_energy, mass_matrix_derivative, rnea, rnea_mdot,
};
use optctl_dyn::regressor::{regressor_paper, regressor_slotine_li, regressor_standard};
use optctl_dyn::{Data, MimicMode, Model, ModelError, ModelWarning, UrdfOptions};

/// A link with an inertial of mass `m` whose centre of mass is at `c`.
fn link(name: &str, m: f64, c: [f64; 3]) -> String {
    format!(
        r#"<link name="{name}"><inertial><origin xyz="{} {} {}" rpy="0.1 0.2 0.3"/><mass value="{m}"/>
        <inertia ixx="{}" ixy="0.001" ixz="0.002" iyy="{}" iyz="0.0005" izz="{}"/></inertial></link>"#,
        c[0],
        c[1],
        c[2],
        0.02 * m,
        0.03 * m,
        0.025 * m
    )
}

/// A joint with limits and an optional `<mimic>` element.
fn joint(
    name: &str,
    kind: &str,
    parent: &str,
    child: &str,
    xyz: &str,
    axis: &str,
    mimic: &str,
) -> String {
    format!(
        r#"<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>
        <origin xyz="{xyz}" rpy="0.2 -0.1 0.4"/><axis xyz="{axis}"/>
        <limit lower="-2" upper="2" effort="50" velocity="3"/>{mimic}</joint>"#
    )
}

/// A tree with a gripper (`f2` mimics `f1` with -1 on another branch), a joint that
/// mimics one later in the document and in another branch (`b1` follows `e2`), and a
/// chain of mimics (`b2` follows `b1`, which follows `e2`). The massless `f2` finger is
/// only possible coupled.
fn urdf(finger2_mass: f64) -> String {
    let mut s = String::from(r#"<robot name="mimic_tree"><link name="base"/>"#);
    s += &link("l1", 2.0, [0.1, 0.0, 0.2]);
    s += &link("l2", 1.5, [0.0, 0.1, 0.15]);
    s += &link("f1", 0.2, [0.01, 0.02, 0.03]);
    if finger2_mass > 0.0 {
        s += &link("f2", finger2_mass, [0.02, -0.01, 0.03]);
    } else {
        s += r#"<link name="f2"/>"#;
    }
    s += &link("b1", 0.7, [0.05, 0.05, 0.1]);
    s += &link("b2", 0.4, [0.0, 0.03, 0.08]);
    s += &link("e2", 0.9, [0.02, 0.0, 0.1]);
    s += &joint("j1", "revolute", "base", "l1", "0 0 0.3", "0 0 1", "");
    s += &joint("j2", "revolute", "l1", "l2", "0.1 0 0.4", "0 1 0", "");
    s += &joint("g1", "prismatic", "l2", "f1", "0 0.05 0.2", "0 1 0", "");
    s += &joint(
        "g2",
        "prismatic",
        "l2",
        "f2",
        "0 -0.05 0.2",
        "0 1 0",
        r#"<mimic joint="g1" multiplier="-1"/>"#,
    );
    s += &joint(
        "k1",
        "revolute",
        "base",
        "b1",
        "0.3 0 0.1",
        "1 0 0",
        r#"<mimic joint="e2" multiplier="0.5" offset="0.1"/>"#,
    );
    s += &joint(
        "k2",
        "revolute",
        "b1",
        "b2",
        "0 0 0.2",
        "0 1 0",
        r#"<mimic joint="k1" multiplier="-2" offset="0.3"/>"#,
    );
    s += &joint("e2", "revolute", "l2", "e2", "0 0 0.3", "1 0 0", "");
    s += "</robot>";
    s
}

/// A gripper as published ones are built: on the wrist `w` of a two-joint arm, the
/// source `g` and five followers (`ga` below `g`, `gb` and `gd` beside it, `gc` below
/// `gb`, `ge` a slider below `gd`; multipliers -1, 1, -1, 0.7 with an offset, 0.02), one
/// run of consecutive bodies on one coordinate whose paths all leave it at `w`; then a
/// plain joint `h1` in another branch. With `siblings`, `ga`, `gc` and `ge` sit on `w`
/// too: six fingers side by side, so that each entry of `M` and `Mdot` is written once
/// (stored, nothing zeroed first) except the run's diagonal entry.
fn gripper_urdf(siblings: bool) -> String {
    let on = |parent| if siblings { "w" } else { parent };
    let mut s = String::from(r#"<robot name="gripper_tree"><link name="base"/>"#);
    // (joint = child link, kind, parent, origin, axis, multiplier and offset on `g`)
    let joints = [
        ("a1", "revolute", "base", "0 0 0.3", "0 0 1", None),
        ("a2", "revolute", "a1", "0.1 0 0.3", "0 1 0", None),
        ("w", "revolute", "a2", "0 0.1 0.3", "1 0 0", None),
        ("g", "revolute", "w", "0.02 0 0.1", "0 0 1", None),
        (
            "ga",
            "revolute",
            on("g"),
            "0 0.03 0.05",
            "0 1 0",
            Some((-1.0, 0.0)),
        ),
        (
            "gb",
            "revolute",
            "w",
            "-0.02 0 0.1",
            "0 0 1",
            Some((1.0, 0.0)),
        ),
        (
            "gc",
            "revolute",
            on("gb"),
            "0 -0.03 0.05",
            "0 1 0",
            Some((-1.0, 0.0)),
        ),
        (
            "gd",
            "revolute",
            "w",
            "0 0.02 0.1",
            "1 0 0",
            Some((0.7, 0.1)),
        ),
        (
            "ge",
            "prismatic",
            on("gd"),
            "0 0 0.04",
            "0 1 0",
            Some((0.02, 0.0)),
        ),
        ("h1", "revolute", "a1", "-0.1 0 0.2", "0 1 0", None),
    ];
    for (k, (name, ..)) in joints.iter().enumerate() {
        let f = k as f64;
        s += &link(name, 1.5 - 0.12 * f, [0.01 * f, 0.02, 0.05 - 0.003 * f]);
    }
    for (name, kind, parent, xyz, axis, mimic) in joints {
        let mimic = mimic.map_or(String::new(), |(m, o)| {
            format!(r#"<mimic joint="g" multiplier="{m}" offset="{o}"/>"#)
        });
        s += &joint(name, kind, parent, name, xyz, axis, &mimic);
    }
    s += "</robot>";
    s
}

fn load(xml: &str, mode: MimicMode) -> Result<Model, ModelError> {
    Model::from_urdf_str_with(xml, "mimic_tree", &UrdfOptions::default().mimic(mode))
}

/// The coupled model, the independent one, and `P` (`nbodies x dof`) and `o` with the
/// independent model's joints (body order, which is the same in both).
fn models(finger2_mass: f64) -> (Model, Model, DMatrix<f64>, DVector<f64>) {
    models_of(&urdf(finger2_mass))
}

/// [`models`] of a URDF text.
fn models_of(xml: &str) -> (Model, Model, DMatrix<f64>, DVector<f64>) {
    let coupled = load(xml, MimicMode::Coupled).unwrap();
    let full = load(xml, MimicMode::Independent).unwrap();
    assert_eq!(coupled.all_joint_names(), full.joint_names());
    let (nb, n) = (coupled.nbodies(), coupled.dof());
    let mut p = DMatrix::zeros(nb, n);
    let mut o = DVector::zeros(nb);
    for i in 0..nb {
        let (c, m, off) = coupled.joint_coordinate(i);
        p[(i, c)] = m;
        o[i] = off;
    }
    (coupled, full, p, o)
}

fn close(a: &DMatrix<f64>, b: &DMatrix<f64>, what: &str) {
    assert_eq!(a.shape(), b.shape(), "{what}");
    let scale = b.amax().max(1e-300);
    let err = (a - b).amax() / scale;
    assert!(err < 1e-13, "{what}: relative error {err:e}");
}

fn col(x: &[f64]) -> DMatrix<f64> {
    DMatrix::from_column_slice(x.len(), 1, x)
}

#[test]
fn resolution_flattens_chains_across_branches() {
    let (coupled, full, _, _) = models(0.3);
    assert_eq!(full.dof(), 7);
    assert_eq!(coupled.dof(), 4);
    assert_eq!(coupled.nbodies(), 7);
    assert_eq!(coupled.joint_names(), ["j1", "j2", "g1", "e2"]);
    let m: Vec<_> = coupled
        .mimic_joints()
        .iter()
        .map(|m| (m.joint.as_str(), m.follows.as_str(), m.multiplier, m.offset))
        .collect();
    // k2 = -2 k1 + 0.3 = -2 (0.5 e2 + 0.1) + 0.3 = -e2 + 0.1.
    let want = [
        ("g2", "g1", -1.0, 0.0),
        ("k1", "e2", 0.5, 0.1),
        ("k2", "e2", -1.0, 0.1),
    ];
    assert_eq!(m.len(), want.len());
    for (got, want) in m.iter().zip(want) {
        assert_eq!((got.0, got.1, got.2), (want.0, want.1, want.2));
        assert!((got.3 - want.3).abs() < 1e-15, "{got:?}");
    }
    assert!(full.mimic_joints().is_empty());
    // Limits: e2's own [-2, 2], k1 = 0.5 e2 + 0.1 in [-2, 2] gives e2 in [-4.2, 3.8],
    // k2 = -e2 + 0.1 in [-2, 2] gives e2 in [-1.9, 2.1]; velocity 3 / |m|.
    let l = coupled.limits(3);
    assert!(
        (l.lower + 1.9).abs() < 1e-15 && l.upper == 2.0 && l.velocity == 3.0,
        "{l:?}"
    );
    let g = coupled.limits(2);
    assert_eq!((g.lower, g.upper), (-2.0, 2.0));
    assert_eq!(coupled.num_params(), 70);
}

#[test]
fn every_term_is_the_reduced_full_term() {
    every_term_reduced(models(0.3));
}

/// The gripper fixture's models, its structure asserted: bodies 3..9 (g .. ge,
/// consecutive) share g's coordinate, h1 comes after; with `siblings`, bodies 3..9 are
/// children of the wrist (body 2), else not all of them.
fn gripper_models(siblings: bool) -> (Model, Model, DMatrix<f64>, DVector<f64>) {
    let models = models_of(&gripper_urdf(siblings));
    let names = models.0.all_joint_names();
    assert_eq!((names[3].as_str(), names[9].as_str()), ("g", "h1"));
    let coord = |i| models.0.joint_coordinate(i).0;
    assert!((3..9).all(|i| coord(i) == coord(3)));
    assert_eq!((3..9).all(|i| models.0.parent(i) == Some(2)), siblings);
    assert_eq!(models.0.dof(), 5);
    models
}

#[test]
fn every_term_of_a_gripper_run_is_the_reduced_full_term() {
    every_term_reduced(gripper_models(false));
}

#[test]
fn every_term_of_a_sibling_gripper_is_the_reduced_full_term() {
    every_term_reduced(gripper_models(true));
}

/// A chain of three joints whose last one follows the first (`c3 = 0.5 c1 + 0.1`): the
/// entry `(c1, c2)` of `M_r` gets the middle body's term and the tip's, so a pass that
/// wrote the middle body's entries as if nothing else shared them would lose one.
#[test]
fn every_term_of_a_chain_whose_tip_follows_its_base_is_the_reduced_full_term() {
    let mut s = String::from(r#"<robot name="tip_follows_base"><link name="base"/>"#);
    s += &link("c1", 1.2, [0.1, 0.0, 0.2]);
    s += &link("c2", 0.8, [0.0, 0.1, 0.15]);
    s += &link("c3", 0.5, [0.05, 0.02, 0.1]);
    s += &joint("c1", "revolute", "base", "c1", "0 0 0.3", "0 0 1", "");
    s += &joint("c2", "revolute", "c1", "c2", "0.1 0 0.3", "0 1 0", "");
    s += &joint(
        "c3",
        "revolute",
        "c2",
        "c3",
        "0 0.1 0.3",
        "1 0 0",
        r#"<mimic joint="c1" multiplier="0.5" offset="0.1"/>"#,
    );
    s += "</robot>";
    let models = models_of(&s);
    assert_eq!((models.0.dof(), models.0.nbodies()), (2, 3));
    assert_eq!(models.0.joint_coordinate(2).0, 0);
    every_term_reduced(models);
}

fn every_term_reduced((model, full, p, o): (Model, Model, DMatrix<f64>, DVector<f64>)) {
    let (n, nb) = (model.dof(), model.nbodies());
    let mut d = Data::new(&model);
    let mut df = Data::new(&full);
    let mut rng = Lcg64::new(11);
    let pt = p.transpose();
    for _ in 0..8 {
        let r = |s: &mut Lcg64, k: usize, a: f64| s.symmetric_vector(k, a);
        let (q, qd, qdd, z, v) = (
            r(&mut rng, n, 1.5),
            r(&mut rng, n, 2.0),
            r(&mut rng, n, 3.0),
            r(&mut rng, n, 1.0),
            r(&mut rng, n, 1.0),
        );
        let full_of = |x: &[f64]| (&p * DVector::from_column_slice(x)).as_slice().to_vec();
        let qf = (&p * DVector::from_column_slice(&q) + &o)
            .as_slice()
            .to_vec();
        let (qdf, qddf, zf, vf) = (full_of(&qd), full_of(&qdd), full_of(&z), full_of(&v));

        let tau = col(rnea(&model, &mut d, &q, &qd, &qdd));
        close(
            &tau,
            &(&pt * col(rnea(&full, &mut df, &qf, &qdf, &qddf))),
            "tau",
        );
        let m = crba(&model, &mut d, &q).clone();
        let mf = crba(&full, &mut df, &qf).clone();
        close(&m, &(&pt * &mf * &p), "M");
        let c = coriolis_matrix(&model, &mut d, &q, &qd).clone();
        close(
            &c,
            &(&pt * coriolis_matrix(&full, &mut df, &qf, &qdf) * &p),
            "C",
        );
        let g = col(gravity(&model, &mut d, &q));
        close(&g, &(&pt * col(gravity(&full, &mut df, &qf))), "G");
        let mdot = mass_matrix_derivative(&model, &mut d, &q, &qd).clone();
        close(
            &mdot,
            &(&pt * mass_matrix_derivative(&full, &mut df, &qf, &qdf) * &p),
            "Mdot",
        );
        close(&d.m, &m, "M from the Mdot pass");
        // Christoffel consistency in coordinates: Mdot_r - 2 C_r is skew, C_r qd = bias.
        let s = &mdot - &c * 2.0;
        assert!((&s + s.transpose()).amax() < 1e-12 * mdot.amax().max(1.0));
        assert!(m.clone().cholesky().is_some(), "M_r positive definite");
        // Kinetic energy 1/2 qd' M_r qd equals the full one.
        let e = kinetic_energy(&model, &mut d, &q, &qd);
        let ef = kinetic_energy(&full, &mut df, &qf, &qdf);
        assert!((e - ef).abs() <= 1e-13 * ef.abs());
        let qdv = col(&qd);
        assert!((e - 0.5 * (qdv.transpose() * &m * &qdv)[(0, 0)]).abs() <= 1e-12 * e.abs());

        // Forward dynamics: M_r qdd_r = tau_r - bias_r.
        let qdd_back = col(forward_dynamics(&model, &mut d, &q, &qd, tau.as_slice()).unwrap());
        close(&qdd_back, &col(&qdd), "forward dynamics");

        // Regressors: Y_r = P' Y, and Y_r theta = the reduced torque.
        let (np, theta) = (model.num_params(), DVector::from_vec(model.params()));
        let mut y = DMatrix::zeros(n, np);
        let mut yf = DMatrix::zeros(nb, np);
        regressor_standard(&model, &mut d, &q, &qd, &qdd, &mut y);
        regressor_standard(&full, &mut df, &qf, &qdf, &qddf, &mut yf);
        close(&y, &(&pt * &yf), "standard regressor");
        close(&(&y * col(theta.as_slice())), &tau, "Y theta = tau");
        regressor_slotine_li(&model, &mut d, &q, &qd, &v, &qdd, &mut y);
        regressor_slotine_li(&full, &mut df, &qf, &qdf, &vf, &qddf, &mut yf);
        close(&y, &(&pt * &yf), "Slotine-Li regressor");
        regressor_paper(&model, &mut d, &q, &qd, &qdd, &z, 0.7, &mut y);
        regressor_paper(&full, &mut df, &qf, &qdf, &qddf, &zf, 0.7, &mut yf);
        close(&y, &(&pt * &yf), "paper regressor (47)");

        // The law's torque M a + C qd + G - 1/2 Mdot z, its body regressors and Y' z.
        let t = col(rnea_mdot(&model, &mut d, &q, &qd, &qdd, &z));
        let want = &m * col(&qdd) + &c * col(&qd) + &g - &mdot * col(&z) * 0.5;
        close(&t, &want, "rnea_mdot");
        let mut yb = DMatrix::<f64>::zeros(n, np);
        let input = RneaMdotInput {
            q: &q,
            qd: &qd,
            a: &qdd,
            z: &z,
        };
        {
            let pass = RneaMdotPass::new(&model, &mut d, &input);
            for k in 0..nb {
                pass.body_regressor(k, |i, row| {
                    for c in 0..10 {
                        yb[(i, 10 * k + c)] += row[c];
                    }
                });
            }
        }
        close(
            &(&yb * col(theta.as_slice())),
            &t,
            "body regressors sum to the torque",
        );
        let cols: Vec<usize> = (0..np).collect();
        let mut grad = vec![0.0; np];
        RneaMdotAdjoint::new(&model, &mut d, &input)
            .adjoint(&cols, &mut grad)
            .unwrap();
        close(&col(&grad), &(yb.transpose() * col(&z)), "adjoint Y' z");

        // The all-terms pass.
        let mut terms = AllTerms::new(n);
        let tau_in: Vec<f64> = r(&mut rng, n, 5.0);
        all_terms(&model, &mut terms, &q, &qd, &tau_in, &z).unwrap();
        close(&terms.m, &m, "all_terms M");
        close(&col(&terms.g), &g, "all_terms G");
        close(&col(&terms.mdot_z), &(&mdot * col(&z)), "all_terms Mdot z");
        let qdd_fd = col(forward_dynamics(&model, &mut d, &q, &qd, &tau_in).unwrap());
        close(&col(&terms.qdd), &qdd_fd, "all_terms qdd");
    }
}

#[test]
fn a_massless_follower_loads_only_coupled() {
    let xml = urdf(0.0);
    let coupled = load(&xml, MimicMode::Coupled).unwrap();
    let mut d = Data::new(&coupled);
    let m = crba(&coupled, &mut d, &[0.1, 0.2, 0.01, -0.3]).clone();
    assert!(m.cholesky().is_some());
    // Independent: g2 is its own coordinate and moves no mass, so M(q) is singular: loaded
    // with that warning (as Pinocchio loads it), refused in strict mode.
    let independent = load(&xml, MimicMode::Independent).unwrap();
    match independent.warnings() {
        [w @ ModelWarning::SingularMassMatrix { .. }] => {
            assert!(w.to_string().contains("'g2'"), "{w}")
        }
        w => panic!("{w:?}"),
    }
    let strict = UrdfOptions::default()
        .mimic(MimicMode::Independent)
        .strict(true);
    let e = Model::from_urdf_str_with(&xml, "mimic_tree", &strict)
        .unwrap_err()
        .to_string();
    assert!(e.contains("'g2'"), "{e}");
    // A massless leaf whose joint moves bodies in another branch (k1, k2 follow e2).
    let xml = urdf(0.3);
    let start = xml.find(r#"<link name="e2">"#).unwrap();
    let end = start + xml[start..].find("</link>").unwrap() + "</link>".len();
    let xml = format!("{}<link name=\"e2\"/>{}", &xml[..start], &xml[end..]);
    let coupled = load(&xml, MimicMode::Coupled).unwrap();
    let mut d = Data::new(&coupled);
    let m = crba(&coupled, &mut d, &[0.1, 0.2, 0.01, -0.3]).clone();
    assert!(m[(3, 3)] > 0.0 && m.cholesky().is_some());
    let independent = load(&xml, MimicMode::Independent).unwrap();
    assert!(
        matches!(independent.warnings(), [w @ ModelWarning::SingularMassMatrix { .. }] if w.to_string().contains("'e2'")),
        "{:?}",
        independent.warnings()
    );
    let e = Model::from_urdf_str_with(&xml, "mimic_tree", &strict)
        .unwrap_err()
        .to_string();
    assert!(e.contains("'e2'"), "{e}");
}

#[test]
fn unresolvable_mimics_are_errors_naming_the_joints() {
    let xml = urdf(0.3);
    let cases = [
        (
            r#"<mimic joint="g1" multiplier="-1"/>"#,
            r#"<mimic joint="g2"/>"#,
            "mimic joint 'g2': it mimics itself",
        ),
        (
            r#"<mimic joint="g1" multiplier="-1"/>"#,
            r#"<mimic joint="nowhere"/>"#,
            "mimic joint 'g2': it mimics 'nowhere', which is not a moving joint of the model",
        ),
        (
            r#"<mimic joint="e2" multiplier="0.5" offset="0.1"/>"#,
            r#"<mimic joint="k2"/>"#,
            "the mimic joints form a cycle: k1 -> k2 -> k1",
        ),
    ];
    for (from, to, want) in cases {
        assert!(xml.contains(from));
        let bad = xml.replacen(from, to, 1);
        let e = load(&bad, MimicMode::Coupled).unwrap_err().to_string();
        assert!(e.contains(want), "{e}");
        assert!(e.starts_with("mimic_tree: "), "{e}");
        // Independent mode ignores <mimic>.
        assert_eq!(load(&bad, MimicMode::Independent).unwrap().dof(), 7);
    }
}
#[test]
fn the_fixture_is_this_tree() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/urdf-extra/mimic_tree.urdf"
    );
    let (a, _, _, _) = models(0.3);
    let b = Model::from_urdf_file(path).unwrap();
    assert_eq!(a.params(), b.params());
    assert_eq!(a.mimic_joints(), b.mimic_joints());
    let (mut da, mut db) = (Data::new(&a), Data::new(&b));
    let q = [0.3, -0.2, 0.01, 0.7];
    assert_eq!(crba(&a, &mut da, &q), crba(&b, &mut db, &q));
}
