//! The Rust side of the Python calls allocates nothing per call once built: the laws
//! (`OptimalLaw.torque`, `AdaptiveLaw.torque` / `thetahat_dot` / `step`, their z1 and V)
//! and the per-state kernels of every `Model` method (counted with a global allocator).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::path::PathBuf;

use _optctl::kernels::{Kernel, Workspace};
use _optctl::law_core::{AdaptiveCore, OptimalCore, Sample};
use nalgebra::DMatrix;
use optctl_dyn::Model;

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

fn panda() -> Model {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/panda_arm.urdf");
    Model::from_urdf_file(path).unwrap()
}

/// Q = diag(10 I, 1000 I), R = 0.1 I: T11 = I, T12 = 10 I, K = 100 I.
fn design(n: usize) -> optctl_core::Design {
    let mut q = DMatrix::zeros(2 * n, 2 * n);
    for i in 0..n {
        q[(i, i)] = 10.0;
        q[(n + i, n + i)] = 1000.0;
    }
    optctl_core::synthesize(&q, &(DMatrix::identity(n, n) * 0.1), None).unwrap()
}

/// A state family: sample `k` of n-vectors.
fn states(n: usize, k: usize) -> [Vec<f64>; 5] {
    let v = |a: f64| {
        (0..n)
            .map(|i| (a * (i + 1) as f64 + 0.1 * k as f64).sin())
            .collect()
    };
    [v(0.3), v(0.7), v(1.1), v(1.3), v(1.7)]
}

fn sample(x: &[Vec<f64>; 5]) -> Sample<'_> {
    Sample {
        q: &x[0],
        qd: &x[1],
        q_r: &x[2],
        qd_r: &x[3],
        qdd_r: &x[4],
    }
}

#[test]
fn laws_do_not_allocate() {
    let model = panda();
    let n = model.dof();
    let xs: Vec<[Vec<f64>; 5]> = (0..50).map(|k| states(n, k)).collect();
    let mut opt = OptimalCore::new(&model, design(n)).unwrap();
    let unknown = vec!["panda_link7".to_string()];
    let mut ada =
        AdaptiveCore::new(&model, design(n), &unknown, DMatrix::identity(10, 10), None).unwrap();
    let run = |opt: &mut OptimalCore, ada: &mut AdaptiveCore| {
        for x in &xs {
            let s = sample(x);
            opt.torque(&s).unwrap();
            assert!(opt.z1().is_some() && opt.lyapunov().unwrap() >= 0.0);
            ada.eval(&s).unwrap();
            ada.step(1e-3, &s).unwrap();
            assert!(ada.z1().is_some() && ada.lyapunov().unwrap() >= 0.0);
            assert!(ada.lyapunov_x(&[0.0; 10]).unwrap() >= 0.0);
        }
    };
    run(&mut opt, &mut ada);
    let count = allocations(|| run(&mut opt, &mut ada));
    assert_eq!(count, 0, "law calls allocated {count} times");
    assert!(ada.thetahat().iter().all(|t| t.is_finite()));
}

#[test]
fn kernels_do_not_allocate() {
    let model = panda();
    let n = model.dof();
    let mut ws = Workspace::new(&model);
    let mut out = vec![0.0; n * model.num_params()];
    let kernels = [
        Kernel::Rnea,
        Kernel::MassMatrix,
        Kernel::Coriolis,
        Kernel::Gravity,
        Kernel::Mdot,
        Kernel::ForwardDynamics,
        Kernel::Regressor,
        Kernel::RegressorSlotineLi,
        Kernel::RegressorPaper { t11: 1.5 },
    ];
    let xs: Vec<[Vec<f64>; 5]> = (0..20).map(|k| states(n, k)).collect();
    for k in kernels {
        let len = k.out_shape(n, model.num_params()).len();
        let mut call = |x: &[Vec<f64>; 5]| {
            let args: Vec<&[f64]> = x[..k.inputs().len()].iter().map(|v| v.as_slice()).collect();
            let Workspace { data, y, .. } = &mut ws;
            let a = allocations(|| k.eval(&model, data, y, &args, &mut out[..len]).unwrap());
            assert_eq!(a, 0, "{k:?} allocated {a} times");
        };
        call(&xs[0]);
        for x in &xs {
            call(x);
        }
    }
}
