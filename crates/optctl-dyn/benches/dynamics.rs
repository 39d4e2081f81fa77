//! Timing of the `f64` algorithms on the Panda and UR5 URDFs, over 1000 random states
//! (q uniform within the joint limits, qd and qdd uniform in [-2, 2]) visited in turn, as
//! the Pinocchio baseline in ../shared/bench/pinocchio does.
//!
//!     cargo bench -p optctl-dyn --bench dynamics
//!     RUSTFLAGS="-C target-cpu=native" cargo bench -p optctl-dyn --bench dynamics

use criterion::{Criterion, criterion_group, criterion_main};
use optctl_dyn::algorithms::{
    bias, coriolis_matrix, crba, forward_dynamics, gravity, mass_matrix_derivative, rnea,
};
use optctl_dyn::{Data, Model};
use std::hint::black_box;
use std::path::PathBuf;
use std::time::Duration;

mod common;

use common::{NSTATES, positions, rates};

struct States {
    q: Vec<Vec<f64>>,
    qd: Vec<Vec<f64>>,
    qdd: Vec<Vec<f64>>,
    tau: Vec<Vec<f64>>,
}

fn states(model: &Model) -> States {
    let mut rng = common::rng();
    let n = model.dof();
    let mut out = States {
        q: vec![],
        qd: vec![],
        qdd: vec![],
        tau: vec![],
    };
    let mut data = Data::new(model);
    for _ in 0..NSTATES {
        let q = positions(model, &mut rng);
        let qd = rates(n, &mut rng);
        let qdd = rates(n, &mut rng);
        out.tau.push(rnea(model, &mut data, &q, &qd, &qdd).to_vec());
        out.q.push(q);
        out.qd.push(qd);
        out.qdd.push(qdd);
    }
    out
}

fn bench_robot(c: &mut Criterion, label: &str, urdf: &str) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(urdf);
    let model = Model::from_urdf_file(&path).expect("fixture URDF loads");
    let st = states(&model);
    let mut data = Data::new(&model);
    let mut g = c.benchmark_group(label);
    g.warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .sample_size(50);
    macro_rules! bench {
        ($name:literal, |$k:ident| $body:expr) => {
            let mut $k = 0usize;
            g.bench_function($name, |b| {
                b.iter(|| {
                    $k = if $k + 1 == NSTATES { 0 } else { $k + 1 };
                    black_box($body);
                })
            });
        };
    }
    bench!("rnea", |k| rnea(
        &model, &mut data, &st.q[k], &st.qd[k], &st.qdd[k]
    )[0]);
    bench!("crba", |k| crba(&model, &mut data, &st.q[k])[(0, 0)]);
    bench!("coriolis", |k| coriolis_matrix(
        &model, &mut data, &st.q[k], &st.qd[k]
    )[(0, 0)]);
    bench!("gravity", |k| gravity(&model, &mut data, &st.q[k])[0]);
    bench!("mdot", |k| mass_matrix_derivative(
        &model, &mut data, &st.q[k], &st.qd[k]
    )[(0, 0)]);
    bench!("bias", |k| bias(&model, &mut data, &st.q[k], &st.qd[k])[0]);
    bench!("forward_dynamics", |k| forward_dynamics(
        &model, &mut data, &st.q[k], &st.qd[k], &st.tau[k]
    )
    .map(|x| x[0])
    .unwrap_or(f64::NAN));
    g.finish();
}

fn benches(c: &mut Criterion) {
    bench_robot(c, "panda", "fixtures/panda_arm.urdf");
    bench_robot(c, "ur5", "fixtures/ur5_robot.urdf");
}

criterion_group!(dynamics, benches);
criterion_main!(dynamics);
