//! Base parameters by QR with column pivoting of stacked standard regressors: the rank of
//! every fixture (stable under the number of random samples, with a wide gap at the
//! tolerance), the known value for the paper's arm, and the reduced regressor reproducing
//! the torques.

use nalgebra::{DMatrix, DVector};
use optctl_core::rng::{Lcg64, Rng64};
use optctl_dyn::base_params::{BaseParamError, qr_column_pivoting, stacked_regressor};
use optctl_dyn::regressor::paper_two_link_model;
use optctl_dyn::{
    BaseParamOptions, BaseParameters, CoriolisVariant, LinearInParameters, TwoLinkArm,
    TwoLinkParams, UrdfDynamics,
};
use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Rank for several sample counts (all equal), and the reduced regressor reproducing tau
/// at fresh states. Returns the rank.
fn check(label: &str, model: &mut dyn LinearInParameters) -> usize {
    let (n, p) = (model.dof(), model.num_params());
    let mut ranks = Vec::new();
    let mut base = None;
    for samples in [2 * p / n + 5, 50, 120] {
        let opts = BaseParamOptions {
            samples,
            seed: 17 + samples as u64,
            ..Default::default()
        };
        let b = BaseParameters::identify(model, &opts).unwrap();
        let (kept, dropped) = b.gap();
        assert!(
            kept > 1e4 * opts.rel_tol && dropped < 1e-4 * opts.rel_tol,
            "{label}: rank decision too close to the tolerance (kept {kept:e}, dropped {dropped:e})"
        );
        ranks.push(b.rank);
        base = Some((b, kept, dropped));
    }
    assert!(
        ranks.iter().all(|&r| r == ranks[0]),
        "{label}: ranks {ranks:?}"
    );
    let (b, kept, dropped) = base.unwrap();
    let theta = model.params().to_vec();
    let beta = DVector::from_vec(b.beta(&theta));
    let bmap = b.beta_map();
    assert!((&bmap * DVector::from_column_slice(&theta) - &beta).amax() < 1e-12 * beta.amax());
    let mut y = DMatrix::zeros(n, p);
    let mut yb = DMatrix::zeros(n, b.rank);
    let mut tau = vec![0.0; n];
    let mut worst: f64 = 0.0;
    for seed in 0..20u64 {
        let (q, qd, qdd) = (
            Lcg64::new(seed).symmetric_vector(n, 3.0),
            Lcg64::new(seed + 99).symmetric_vector(n, 2.0),
            Lcg64::new(seed + 7).symmetric_vector(n, 2.0),
        );
        model.regressor_standard(&q, &qd, &qdd, &mut y);
        b.reduce(&y, &mut yb);
        model.inverse_dynamics(&q, &qd, &qdd, &mut tau);
        let t = DVector::from_column_slice(&tau);
        let e = (&yb * &beta - &t).amax() / t.amax();
        // Any theta': the reduced regressor reproduces Y theta' with beta(theta').
        let theta2 = Lcg64::new(seed + 1000).symmetric_vector(p, 1.0);
        let e2 = (&yb * DVector::from_vec(b.beta(&theta2))
            - &y * DVector::from_column_slice(&theta2))
        .amax()
            / (&y * DVector::from_column_slice(&theta2)).amax();
        assert!(
            e < 1e-10 && e2 < 1e-9,
            "{label}: Y_b beta vs tau {e:e}, vs Y theta' {e2:e}"
        );
        worst = worst.max(e);
    }
    println!(
        "{label:>16}: {n:2} joints, {p:3} parameters, {} base parameters (ranks {ranks:?}); \
         pivots kept >= {kept:.1e}, dropped <= {dropped:.1e} of the largest; \
         Y_b beta = tau to {worst:.1e}",
        b.rank
    );
    b.rank
}

fn urdf(file: &str) -> UrdfDynamics {
    UrdfDynamics::from_urdf_file(root().join(file)).unwrap()
}

#[test]
fn paper_arm_has_the_known_number_of_base_parameters() {
    // theta = [m1, m2]: both masses are identifiable.
    for variant in [CoriolisVariant::PaperHalfMdot, CoriolisVariant::Exact] {
        let mut arm = TwoLinkArm::paper(variant);
        assert_eq!(check("paper (m1, m2)", &mut arm), 2);
    }
    // The same arm as a URDF with 20 parameters: a planar 2R arm with gravity in its plane
    // has 3 per link, [Iyy1 + m2 l1^2, mcz1 + m2 l1, mcx1] and [Iyy2, mcx2, mcz2].
    let mut d = UrdfDynamics::new(paper_two_link_model(&TwoLinkParams::paper()).unwrap());
    assert_eq!(check("paper URDF", &mut d), 6);
    let b = BaseParameters::identify(&mut d, &BaseParamOptions::default()).unwrap();
    let names = d.param_names().to_vec();
    let text = b.describe(&names, 1e-9);
    println!("paper URDF base parameters:\n  {}", text.join("\n  "));
    let kept: Vec<&str> = b.independent.iter().map(|&i| names[i].as_str()).collect();
    // The singleton groups are kept as they are; of the group {link1.Iyy, link1.mcz,
    // link2.m} (Y_m2 = l1^2 Y_Iyy1 + l1 Y_mcz1) two are kept, whichever the pivoting picks.
    for name in ["link1.mcx", "link2.Iyy", "link2.mcx", "link2.mcz"] {
        assert!(kept.contains(&name), "{name} not among {kept:?}");
    }
    let group = ["link1.Iyy", "link1.mcz", "link2.m"];
    assert_eq!(kept.iter().filter(|k| group.contains(k)).count(), 2);
    // Parameters that do not move the planar arm have zero columns: dependent with
    // coefficient zero everywhere.
    for (d, &c) in b.dependent.iter().enumerate() {
        if !group.contains(&names[c].as_str()) {
            assert!(b.combination.column(d).amax() < 1e-12, "{}", names[c]);
        }
    }
}

#[test]
fn fixture_ranks_are_stable() {
    // Panda: 43, the count of the Panda identification literature (7 revolute joints, the
    // first axis vertical); UR5: 36 (parallel axes 2, 3, 4).
    for (file, rank) in [
        ("fixtures/panda_arm.urdf", 43),
        ("fixtures/ur5_robot.urdf", 36),
        ("fixtures/urdf-extra/branched_mixed.urdf", 34),
        ("fixtures/urdf-extra/serial_prismatic.urdf", 24),
        ("fixtures/urdf-extra/chain12.urdf", 74),
    ] {
        let mut d = urdf(file);
        let name = file.rsplit('/').next().unwrap().trim_end_matches(".urdf");
        assert_eq!(check(name, &mut d), rank, "{file}");
    }
}

#[test]
fn pivoted_qr_reveals_rank() {
    // A 6 x 4 matrix of rank 2: columns 2 = 2 c0 - c1, 3 = c1.
    let c0 = [1.0, 2.0, 0.0, -1.0, 3.0, 0.5];
    let c1 = [0.0, 1.0, 4.0, 2.0, -1.0, 1.0];
    let w = DMatrix::from_fn(6, 4, |r, c| match c {
        0 => c0[r],
        1 => c1[r],
        2 => 2.0 * c0[r] - c1[r],
        _ => c1[r],
    });
    let (perm, r) = qr_column_pivoting(&w);
    assert!(r[(0, 0)].abs() >= r[(1, 1)].abs());
    assert!(r[(2, 2)].abs() < 1e-14 && r[(3, 3)].abs() < 1e-14);
    let b = BaseParameters::from_stacked(&w, 1e-8).unwrap();
    assert_eq!(b.rank, 2);
    let mut all = perm.clone();
    all.sort();
    assert_eq!(all, [0, 1, 2, 3]);
    let theta = [1.0, -2.0, 0.5, 3.0];
    let yb = DMatrix::from_fn(6, 2, |r, j| w[(r, b.independent[j])]);
    let lhs = &yb * DVector::from_vec(b.beta(&theta));
    let rhs = &w * DVector::from_column_slice(&theta);
    assert!((lhs - rhs).amax() < 1e-12);
}

#[test]
fn bad_stacks_are_errors() {
    assert_eq!(
        BaseParameters::from_stacked(&DMatrix::zeros(0, 3), 1e-8),
        Err(BaseParamError::Empty { rows: 0, cols: 3 })
    );
    let mut w = DMatrix::from_element(3, 2, 1.0);
    w[(2, 1)] = f64::NAN;
    assert_eq!(
        BaseParameters::from_stacked(&w, 1e-8),
        Err(BaseParamError::NonFinite { row: 2, col: 1 })
    );
    assert_eq!(
        BaseParameters::from_stacked(&w, 0.0),
        Err(BaseParamError::BadTolerance(0.0))
    );
    let mut d = urdf("fixtures/ur5_robot.urdf");
    let w = stacked_regressor(
        &mut d,
        &BaseParamOptions {
            samples: 3,
            ..Default::default()
        },
    );
    assert_eq!(w.shape(), (18, 60));
}
