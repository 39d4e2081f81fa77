//! Symbolic regressors (the recursive regressor run over `Sym`) against the numeric ones,
//! and the paper's arm: psi of eq (57) and psi0 of eq (58) from the URDF of Fig. 2.

use nalgebra::DMatrix;
use optctl_core::rng::{Lcg64, Rng64};
use optctl_dyn::RneaMdotInput;
use optctl_dyn::regressor::{
    RegressorInput, RegressorKind, SNAP_TOLERANCE, paper_two_link_symbolic, paper_two_link_urdf,
    regressor, symbolic_regressor,
};
use optctl_dyn::{CoriolisVariant, Data, LinearInParameters, Model, TwoLinkArm, TwoLinkParams};
use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Random values for every input of `kind` (q, qd, the kind's vectors, t11).
fn inputs(rng: &mut Lcg64, kind: RegressorKind, n: usize) -> Vec<Vec<f64>> {
    let mut v = vec![rng.vector(n, -3.0, 3.0), rng.vector(n, -2.0, 2.0)];
    for _ in kind.vector_inputs() {
        v.push(rng.vector(n, -2.0, 2.0));
    }
    if kind == RegressorKind::Paper {
        v.push(vec![rng.uniform(0.5, 2.0)]);
    }
    v
}

fn numeric(
    model: &Model,
    kind: RegressorKind,
    coriolis: CoriolisVariant,
    x: &[Vec<f64>],
) -> DMatrix<f64> {
    let n = model.dof();
    let mut data = Data::new(model);
    let mut y = DMatrix::zeros(n, model.num_params());
    let input = match kind {
        RegressorKind::Standard => RegressorInput::Standard { qdd: &x[2] },
        RegressorKind::SlotineLi => RegressorInput::SlotineLi { v: &x[2], a: &x[3] },
        RegressorKind::Paper => RegressorInput::Paper {
            a: &x[2],
            z: &x[3],
            t11: x[4][0],
        },
    };
    regressor(model, &mut data, &x[0], &x[1], input, coriolis, &mut y);
    y
}

/// How far the symbolic regressor of `file` may be from the numeric one, relative to
/// max |Y|: rounding (1e-12) where the URDF's angles are exact to the last digit, and
/// [`SNAP_TOLERANCE`] for the UR5, whose `rpy = 1.57079632679` leaves a cosine of
/// 4.9e-12 that the symbolic model snaps to 0 (so that no coefficient of that size is
/// printed).
fn tolerance(file: &str) -> f64 {
    if file.contains("ur5") {
        SNAP_TOLERANCE
    } else {
        1e-12
    }
}

fn check_urdf(file: &str) {
    let model = Model::from_urdf_file(root().join(file)).unwrap();
    let n = model.dof();
    let mut rng = Lcg64::new(5);
    for kind in RegressorKind::ALL {
        for coriolis in [CoriolisVariant::Exact, CoriolisVariant::PaperHalfMdot] {
            let s = symbolic_regressor(&model, kind, coriolis);
            assert_eq!((s.nrows(), s.ncols()), (n, model.num_params()));
            let mut worst = 0.0f64;
            for _ in 0..3 {
                let x = inputs(&mut rng, kind, n);
                let refs: Vec<&[f64]> = x.iter().map(Vec::as_slice).collect();
                let got = s.eval(&refs).unwrap();
                let want = numeric(&model, kind, coriolis, &x);
                let err = (&got - &want).amax() / want.amax();
                assert!(err < tolerance(file), "{file} {kind} {coriolis:?}: {err:e}");
                worst = worst.max(err);
            }
            println!(
                "{file} {kind} {coriolis:?}: {} of {} entries nonzero, symbolic vs numeric \
                 {worst:.1e} x max |Y|, {:?}",
                s.nonzero().len(),
                n * model.num_params(),
                s.rust_function("y").program().unwrap().ops()
            );
        }
    }
}

#[test]
fn symbolic_equals_numeric_on_urdf_fixtures() {
    for f in [
        "fixtures/ur5_robot.urdf",
        "fixtures/panda_arm.urdf",
        "fixtures/urdf-extra/branched_mixed.urdf",
        "fixtures/urdf-extra/mimic_tree.urdf",
        "fixtures/paper_two_link.urdf",
    ] {
        check_urdf(f);
    }
}

/// psi (eq 57) and psi0 (eq 58) of the paper at one state, theta = m2.
fn eqs_57_58(p: &TwoLinkParams, q: &[f64], qd: &[f64], a: &[f64], z: &[f64], t11: f64) -> [f64; 4] {
    let TwoLinkParams { m1, l1, l2, g, .. } = *p;
    let (s1, c1, s2, c2) = (q[0].sin(), q[0].cos(), q[1].sin(), q[1].cos());
    // v1 = a = t11 qdd_r - T12 qd~, v2 = t11 qd - B'T0 x~ = t11 qd - z.
    let v2 = [t11 * qd[0] - z[0], t11 * qd[1] - z[1]];
    let d = 0.5 * l1 * l2 * (c1 * s2 - s1 * c2) * (qd[0] - qd[1]);
    [
        l1 * l1 * a[0] + l1 * l2 * (s1 * s2 + c1 * c2) * a[1] + d * v2[1] - t11 * g * l1 * s1,
        l1 * l2 * (s1 * s2 + c1 * c2) * a[0] + l2 * l2 * a[1] + d * v2[0] - t11 * g * l2 * s2,
        m1 * l1 * l1 * a[0] - m1 * t11 * l1 * g * s1,
        0.0,
    ]
}

#[test]
fn symbolic_psi_of_the_paper_arm_is_eqs_57_58() {
    let p = TwoLinkParams::paper();
    let s =
        paper_two_link_symbolic(&p, RegressorKind::Paper, CoriolisVariant::PaperHalfMdot).unwrap();
    assert_eq!(s.param_names, ["link1.m", "link2.m"]);
    println!("psi = Y[:, link2.m] (eq 57), psi0 = m1 Y[:, link1.m] (eq 58), q0 = q1, q1 = q2:");
    for i in 0..2 {
        println!("  psi_{} = {}", i + 1, s.y[i][1].to_text());
        println!("  psi0_{} = {} * ({})", i + 1, p.m1, s.y[i][0].to_text());
    }
    println!("  LaTeX psi_1: {}", s.y[0][1].to_latex());
    let mut rng = Lcg64::new(57);
    for _ in 0..50 {
        let x = inputs(&mut rng, RegressorKind::Paper, 2);
        let refs: Vec<&[f64]> = x.iter().map(Vec::as_slice).collect();
        let y = s.eval(&refs).unwrap();
        let want = eqs_57_58(&p, &x[0], &x[1], &x[2], &x[3], x[4][0]);
        let got = [y[(0, 1)], y[(1, 1)], p.m1 * y[(0, 0)], p.m1 * y[(1, 0)]];
        for k in 0..4 {
            // The URDF's point masses carry POINT_INERTIA = 1e-12 only in theta, not here.
            assert!(
                (got[k] - want[k]).abs() <= 1e-12 * (1.0 + want[k].abs()),
                "entry {k}: {} vs {}",
                got[k],
                want[k]
            );
        }
    }
}

#[test]
fn symbolic_paper_arm_equals_the_analytic_arm_for_every_kind_and_variant() {
    let p = TwoLinkParams::paper();
    let mut rng = Lcg64::new(58);
    for coriolis in [CoriolisVariant::PaperHalfMdot, CoriolisVariant::Exact] {
        let mut arm = TwoLinkArm::paper(coriolis);
        for kind in RegressorKind::ALL {
            let s = paper_two_link_symbolic(&p, kind, coriolis).unwrap();
            for _ in 0..20 {
                let x = inputs(&mut rng, kind, 2);
                let refs: Vec<&[f64]> = x.iter().map(Vec::as_slice).collect();
                let got = s.eval(&refs).unwrap();
                let mut want = DMatrix::zeros(2, 2);
                match kind {
                    RegressorKind::Standard => {
                        arm.regressor_standard(&x[0], &x[1], &x[2], &mut want)
                    }
                    RegressorKind::SlotineLi => {
                        arm.regressor_slotine_li(&x[0], &x[1], &x[2], &x[3], &mut want)
                    }
                    RegressorKind::Paper => arm.regressor_paper(
                        &RneaMdotInput {
                            q: &x[0],
                            qd: &x[1],
                            a: &x[2],
                            z: &x[3],
                        },
                        x[4][0],
                        &mut want,
                    ),
                }
                let err = (&got - &want).amax() / want.amax().max(1.0);
                assert!(err < 1e-12, "{kind} {coriolis:?}: {err:e}\n{got}\n{want}");
            }
        }
    }
}

#[test]
fn paper_two_link_fixture_is_current() {
    let text = paper_two_link_urdf(&TwoLinkParams::paper());
    let path = root().join("fixtures/paper_two_link.urdf");
    if std::env::var_os("OPTCTL_BLESS").is_some() {
        std::fs::write(&path, &text).unwrap();
    }
    let file = std::fs::read_to_string(&path).unwrap();
    assert_eq!(file, text, "regenerate with OPTCTL_BLESS=1");
}
