//! Models built in code (no URDF XML) equal the URDF models they describe, and bad trees
//! are errors naming the body.

use optctl_dyn::algorithms::{crba, rnea};
use optctl_dyn::builder::{BodySpec, ModelBuilder};
use optctl_dyn::{Data, Model, ModelError};

/// Rebuilds a URDF model body by body through the public builder.
fn rebuild(model: &Model) -> Result<Model, ModelError> {
    let mut b = ModelBuilder::new(model.name())
        .base_name(model.base_name())
        .gravity(model.gravity().into());
    for i in 0..model.dof() {
        let mut spec = BodySpec::new(
            model.joint_names()[i].clone(),
            model.body_names()[i].clone(),
            model.parent(i),
            *model.joint(i),
            *model.inertia(i),
        );
        spec.limits = *model.limits(i);
        b.add_body(spec)?;
    }
    b.build()
}

#[test]
fn built_models_match_their_urdf() {
    for urdf in [
        "panda_arm.urdf",
        "urdf-extra/branched_mixed.urdf",
        "urdf-extra/serial_prismatic.urdf",
    ] {
        let path = format!("{}/../../fixtures/{urdf}", env!("CARGO_MANIFEST_DIR"));
        let model = Model::from_urdf_file(&path).expect("fixture loads");
        let built = rebuild(&model).expect("builds");
        assert_eq!(built.dof(), model.dof());
        assert_eq!(built.params(), model.params());
        assert_eq!(built.parents(), model.parents());
        let n = model.dof();
        let q: Vec<f64> = (0..n).map(|i| 0.3 * i as f64 - 0.8).collect();
        let qd: Vec<f64> = (0..n).map(|i| 0.2 + 0.1 * i as f64).collect();
        let (mut d1, mut d2) = (Data::new(&model), Data::new(&built));
        assert_eq!(crba(&model, &mut d1, &q), crba(&built, &mut d2, &q));
        let t1 = rnea(&model, &mut d1, &q, &qd, &qd).to_vec();
        let t2 = rnea(&built, &mut d2, &q, &qd, &qd).to_vec();
        assert_eq!(t1, t2, "{urdf}");
    }
}

#[test]
fn builder_orders_bodies_depth_first_and_refuses_bad_trees() {
    let path = format!(
        "{}/../../fixtures/panda_arm.urdf",
        env!("CARGO_MANIFEST_DIR")
    );
    let panda = Model::from_urdf_file(&path).expect("fixture loads");
    let spec =
        |j: &str, b: &str, parent| BodySpec::new(j, b, parent, *panda.joint(1), *panda.inertia(1));
    // 0 <- 1, 0 <- 2, 1 <- 3 added breadth-first: the model is 0, 1, 3, 2.
    let mut b = ModelBuilder::new("tree");
    let r = b.add_body(spec("j0", "b0", None)).unwrap();
    let c1 = b.add_body(spec("j1", "b1", Some(r))).unwrap();
    b.add_body(spec("j2", "b2", Some(r))).unwrap();
    b.add_body(spec("j3", "b3", Some(c1))).unwrap();
    assert_eq!(b.order(), vec![0, 1, 3, 2]);
    let m = b.build().unwrap();
    assert_eq!(m.body_names(), ["b0", "b1", "b3", "b2"]);
    assert_eq!(m.parents(), [None, Some(0), Some(1), Some(0)]);
    assert_eq!(m.subtree_end(1), 3);

    let mut b = ModelBuilder::new("bad");
    assert!(matches!(
        b.add_body(spec("j0", "b0", Some(0))),
        Err(ModelError::Builder { .. })
    ));
    b.add_body(spec("j0", "b0", None)).unwrap();
    let e = b.add_body(spec("j0", "other", Some(0))).unwrap_err();
    assert!(e.to_string().contains("'j0'"), "{e}");
    assert!(matches!(
        ModelBuilder::new("empty").build(),
        Err(ModelError::NoMovingJoint { .. })
    ));
    // A massless leaf makes M singular: refused like a URDF.
    let mut b = ModelBuilder::new("massless");
    b.add_body(BodySpec::new(
        "j",
        "b",
        None,
        *panda.joint(0),
        optctl_dyn::spatial::Inertia::zero(),
    ))
    .unwrap();
    assert!(b.build().is_err());
}
