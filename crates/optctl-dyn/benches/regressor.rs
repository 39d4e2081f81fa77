//! Timing of the regressors (standard, Slotine-Li, the paper's eq 47) on the Panda and
//! UR5 URDFs beside the RNEA, and of the generated straight-line code for the Panda
//! (benches/generated/, written by `optctl codegen`), over 1000 random states visited in
//! turn as in benches/dynamics.rs.
//!
//!     cargo bench -p optctl-dyn --bench regressor

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::DMatrix;
use optctl_dyn::algorithms::rnea;
use optctl_dyn::regressor::{regressor_paper, regressor_slotine_li, regressor_standard};
use optctl_dyn::{Data, Model};
use std::hint::black_box;
use std::path::PathBuf;
use std::time::Duration;

mod generated {
    include!("generated/panda_standard.rs");
    include!("generated/panda_slotine_li.rs");
    include!("generated/panda_paper.rs");
}

mod common;

use common::{NSTATES, positions, rates};

/// q (within the joint limits), qd, qdd, and the second pair of vectors (v, a or a, z).
struct States {
    q: Vec<Vec<f64>>,
    qd: Vec<Vec<f64>>,
    qdd: Vec<Vec<f64>>,
    w: Vec<Vec<f64>>,
}

fn states(model: &Model) -> States {
    let mut rng = common::rng();
    let n = model.dof();
    let mut out = States {
        q: vec![],
        qd: vec![],
        qdd: vec![],
        w: vec![],
    };
    for _ in 0..NSTATES {
        out.q.push(positions(model, &mut rng));
        out.qd.push(rates(n, &mut rng));
        out.qdd.push(rates(n, &mut rng));
        out.w.push(rates(n, &mut rng));
    }
    out
}

fn bench_robot(c: &mut Criterion, label: &str, urdf: &str, with_generated: bool) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(urdf);
    let model = Model::from_urdf_file(&path).expect("fixture URDF loads");
    let st = states(&model);
    let n = model.dof();
    let mut data = Data::new(&model);
    let mut y = DMatrix::zeros(n, 10 * n);
    let t11 = std::f64::consts::SQRT_2;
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
    bench!("regressor_standard", |k| {
        regressor_standard(&model, &mut data, &st.q[k], &st.qd[k], &st.qdd[k], &mut y);
        y[(0, 0)]
    });
    bench!("regressor_slotine_li", |k| {
        regressor_slotine_li(
            &model, &mut data, &st.q[k], &st.qd[k], &st.w[k], &st.qdd[k], &mut y,
        );
        y[(0, 0)]
    });
    bench!("regressor_paper", |k| {
        regressor_paper(
            &model, &mut data, &st.q[k], &st.qd[k], &st.qdd[k], &st.w[k], t11, &mut y,
        );
        y[(0, 0)]
    });
    if with_generated {
        let arr = |v: &[f64]| -> [f64; 7] { v.try_into().expect("7 joints") };
        let mut out = Box::new([[0.0f64; 70]; 7]);
        bench!("generated_standard", |k| {
            generated::regressor_standard(
                &arr(&st.q[k]),
                &arr(&st.qd[k]),
                &arr(&st.qdd[k]),
                &mut out,
            );
            out[0][0]
        });
        bench!("generated_slotine_li", |k| {
            generated::regressor_slotine_li(
                &arr(&st.q[k]),
                &arr(&st.qd[k]),
                &arr(&st.w[k]),
                &arr(&st.qdd[k]),
                &mut out,
            );
            out[0][0]
        });
        bench!("generated_paper", |k| {
            generated::regressor_paper(
                &arr(&st.q[k]),
                &arr(&st.qd[k]),
                &arr(&st.qdd[k]),
                &arr(&st.w[k]),
                &[t11],
                &mut out,
            );
            out[0][0]
        });
    }
    g.finish();
}

fn benches(c: &mut Criterion) {
    bench_robot(c, "panda", "fixtures/panda_arm.urdf", true);
    bench_robot(c, "ur5", "fixtures/ur5_robot.urdf", false);
}

criterion_group!(regressor, benches);
criterion_main!(regressor);
