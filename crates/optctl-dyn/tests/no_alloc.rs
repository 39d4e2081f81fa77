//! The algorithms and the `Dynamics` implementation allocate nothing once the workspace is
//! built (counted with a global allocator), on a serial arm and on a branched tree, for
//! `f64` and for dual numbers.

use nalgebra::DMatrix;
use optctl_dyn::algorithms::{
    bias, coriolis_matrix, crba, forward_dynamics, forward_kinematics, gravity, kinetic_energy,
    mass_matrix_derivative, potential_energy, rnea,
};
use optctl_dyn::{Data, Dual, Dynamics, Model, UrdfDynamics};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::path::PathBuf;

struct Counting;

thread_local! {
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCS.with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCS.with(|c| c.set(c.get() + 1));
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations(f: impl FnOnce()) -> usize {
    let before = ALLOCS.with(|c| c.get());
    f();
    ALLOCS.with(|c| c.get()) - before
}

fn fixture(path: &str) -> Model {
    Model::from_urdf_file(
        PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../..")
            .join(path),
    )
    .unwrap()
}

#[test]
fn algorithms_do_not_allocate() {
    for path in [
        "fixtures/panda_arm.urdf",
        "fixtures/urdf-extra/branched_mixed.urdf",
    ] {
        let model = fixture(path);
        let n = model.dof();
        let mut data = Data::new(&model);
        let q: Vec<f64> = (0..n).map(|i| 0.3 * i as f64 - 0.5).collect();
        let qd: Vec<f64> = (0..n).map(|i| 0.7 - 0.2 * i as f64).collect();
        let qdd: Vec<f64> = (0..n).map(|i| 0.1 * i as f64).collect();
        let tau = rnea(&model, &mut data, &q, &qd, &qdd).to_vec();
        let count = allocations(|| {
            forward_kinematics(&model, &mut data, &q);
            rnea(&model, &mut data, &q, &qd, &qdd);
            bias(&model, &mut data, &q, &qd);
            gravity(&model, &mut data, &q);
            crba(&model, &mut data, &q);
            coriolis_matrix(&model, &mut data, &q, &qd);
            mass_matrix_derivative(&model, &mut data, &q, &qd);
            forward_dynamics(&model, &mut data, &q, &qd, &tau).unwrap();
            potential_energy(&model, &mut data, &q);
            kinetic_energy(&model, &mut data, &q, &qd);
        });
        assert_eq!(count, 0, "{path}: f64 algorithms allocated");

        let dmodel: Model<Dual> = model.cast();
        let mut ddata = Data::new(&dmodel);
        let dq: Vec<Dual> = q.iter().zip(&qd).map(|(a, b)| Dual::new(*a, *b)).collect();
        let dqd: Vec<Dual> = qd.iter().map(|x| Dual::constant(*x)).collect();
        let count = allocations(|| {
            rnea(&dmodel, &mut ddata, &dq, &dqd, &dqd);
            crba(&dmodel, &mut ddata, &dq);
            coriolis_matrix(&dmodel, &mut ddata, &dq, &dqd);
            gravity(&dmodel, &mut ddata, &dq);
        });
        assert_eq!(count, 0, "{path}: dual algorithms allocated");

        let mut dynamics = UrdfDynamics::new(model);
        let mut m = DMatrix::zeros(n, n);
        let mut v = vec![0.0; n];
        let count = allocations(|| {
            dynamics.mass_matrix(&q, &mut m);
            dynamics.coriolis_matrix(&q, &qd, &mut m);
            dynamics.mass_matrix_derivative(&q, &qd, &mut m);
            dynamics.gravity(&q, &mut v);
            dynamics.bias(&q, &qd, &mut v);
            dynamics.inverse_dynamics(&q, &qd, &qdd, &mut v);
            assert!(dynamics.forward_dynamics(&q, &qd, &tau, &mut v).is_ok());
        });
        assert_eq!(count, 0, "{path}: UrdfDynamics allocated");
    }
}

#[test]
fn urdf_dynamics_agrees_with_the_algorithms() {
    let model = fixture("fixtures/ur5_robot.urdf");
    let n = model.dof();
    let mut data = Data::new(&model);
    let q = [0.1, -0.4, 1.2, 0.3, -0.7, 0.5];
    let qd = [0.5, -1.0, 0.2, 0.0, 1.0, 0.3];
    let qdd = [1.0, 0.0, -0.5, 0.2, 0.0, 0.1];
    let mut dynamics = UrdfDynamics::new(model.clone());
    assert_eq!(dynamics.dof(), 6);
    assert_eq!(dynamics.joint_names(), model.joint_names());
    let mut m = DMatrix::zeros(n, n);
    dynamics.mass_matrix(&q, &mut m);
    assert_eq!(&m, crba(&model, &mut data, &q));
    dynamics.coriolis_matrix(&q, &qd, &mut m);
    assert_eq!(&m, coriolis_matrix(&model, &mut data, &q, &qd));
    dynamics.mass_matrix_derivative(&q, &qd, &mut m);
    assert_eq!(&m, mass_matrix_derivative(&model, &mut data, &q, &qd));
    let mut v = vec![0.0; n];
    dynamics.gravity(&q, &mut v);
    assert_eq!(v, gravity(&model, &mut data, &q));
    dynamics.bias(&q, &qd, &mut v);
    assert_eq!(v, bias(&model, &mut data, &q, &qd));
    dynamics.inverse_dynamics(&q, &qd, &qdd, &mut v);
    assert_eq!(v, rnea(&model, &mut data, &q, &qd, &qdd));
    let tau = v.clone();
    assert!(dynamics.forward_dynamics(&q, &qd, &tau, &mut v).is_ok());
    for (a, b) in v.iter().zip(&qdd) {
        assert!((a - b).abs() < 1e-10);
    }
    let u = dynamics.potential_energy(&q);
    assert_eq!(u, potential_energy(&model, &mut data, &q));
    assert!(dynamics.kinetic_energy(&q, &qd) > 0.0);
}

#[test]
fn forward_dynamics_reports_a_singular_inertia_matrix() {
    // Parameters with zero rotational inertia about a revolute axis are accepted by
    // `set_params` (unchecked), and make M singular.
    let mut model = fixture("fixtures/panda_arm.urdf");
    let n = model.dof();
    let theta = vec![0.0; model.num_params()];
    model.set_params(&theta).unwrap();
    let mut dynamics = UrdfDynamics::new(model);
    let mut qdd = vec![0.0; n];
    assert!(
        dynamics
            .forward_dynamics(&vec![0.0; n], &vec![0.0; n], &vec![1.0; n], &mut qdd)
            .is_err()
    );
}

#[test]
fn the_armature_terms_do_not_allocate() {
    use optctl_dyn::algorithms::{AllTerms, AllTermsInput, RneaMdotInput};
    use optctl_dyn::{CoriolisVariant, LinearInParameters};
    let base = fixture("fixtures/panda_arm.urdf");
    let n = base.dof();
    let model = base.with_armature(vec![0.1; n]).unwrap();
    let q: Vec<f64> = (0..n).map(|i| 0.3 * i as f64 - 0.5).collect();
    let qd: Vec<f64> = (0..n).map(|i| 0.7 - 0.2 * i as f64).collect();
    let a: Vec<f64> = (0..n).map(|i| 0.1 * i as f64).collect();
    for variant in [CoriolisVariant::Exact, CoriolisVariant::PaperHalfMdot] {
        let mut d = UrdfDynamics::new(model.clone()).with_coriolis(variant);
        let (mut m, mut v, mut terms) = (DMatrix::zeros(n, n), vec![0.0; n], AllTerms::new(n));
        let cols: Vec<usize> = (0..10).collect();
        let mut grad = vec![0.0; cols.len()];
        // Armature parameters mixed with inertial ones (indices p + c).
        let p = d.num_params();
        let mixed = [p + 2, 61, 60, p, 5];
        let mixed_values = [0.2, 0.1, 0.9, 0.05, 0.0];
        let mut mixed_grad = [0.0; 5];
        let mut y = DMatrix::zeros(n, p + n);
        let x = RneaMdotInput {
            q: &q,
            qd: &qd,
            a: &a,
            z: &qd,
        };
        let input = AllTermsInput {
            q: &q,
            qd: &qd,
            tau: &a,
            z: &qd,
        };
        let count = allocations(|| {
            d.mass_matrix(&q, &mut m);
            d.inverse_dynamics(&q, &qd, &a, &mut v);
            assert!(d.forward_dynamics(&q, &qd, &a, &mut v).is_ok());
            assert!(d.all_terms(&input, &mut terms).is_ok());
            d.inverse_dynamics_mdot(&x, &mut v);
            assert!(
                d.inverse_dynamics_mdot_adjoint(&x, &cols, &mut v, &mut grad)
                    .is_ok()
            );
            assert!(d.kinetic_energy(&q, &qd) > 0.0);
            assert!(d.set_param_values(&mixed, &mixed_values).is_ok());
            assert!(
                d.inverse_dynamics_mdot_adjoint(&x, &mixed, &mut v, &mut mixed_grad)
                    .is_ok()
            );
            d.regressor_standard(&q, &qd, &a, &mut y);
            d.regressor_slotine_li(&q, &qd, &qd, &a, &mut y);
            d.regressor_paper(&x, 0.5, &mut y);
        });
        assert_eq!(count, 0, "{variant:?}: the armature terms allocated");
        assert_eq!(mixed_grad[0], a[2] * qd[2]);
    }
}
