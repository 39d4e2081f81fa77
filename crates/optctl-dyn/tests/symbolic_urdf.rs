//! The crate's generic RNEA run with `T = Sym` on real URDF arms: symbolic inverse
//! dynamics agree with the `f64` model, and the symbolic parameter regressor
//! `Y = d tau / d theta` satisfies `Y theta = tau` and becomes straight-line Rust.
//!
//! Sizes and timings are printed (run with `--nocapture`), not asserted.

use optctl_core::rng::{Lcg64, Rng64};
use optctl_dyn::algorithms::rnea;
use optctl_dyn::symbolic::{Program, RustFunction, Sym};
use optctl_dyn::{Data, Model};
use std::path::PathBuf;
use std::time::Instant;

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures")
        .join(name)
}

struct Symbolic {
    q: Vec<Sym>,
    qd: Vec<Sym>,
    qdd: Vec<Sym>,
    theta: Vec<Sym>,
    tau: Vec<Sym>,
}

/// Symbolic RNEA of `model` in the variables q, qd, qdd and th (inertial parameters).
fn symbolic_rnea(model: &Model) -> Symbolic {
    let n = model.dof();
    let mut ms: Model<Sym> = model.cast();
    let theta = Sym::vars("th", model.num_params());
    ms.set_params(&theta).unwrap();
    let mut data = Data::new(&ms);
    let (q, qd, qdd) = (Sym::vars("q", n), Sym::vars("qd", n), Sym::vars("qdd", n));
    let tau = rnea(&ms, &mut data, &q, &qd, &qdd).to_vec();
    Symbolic {
        q,
        qd,
        qdd,
        theta,
        tau,
    }
}

fn env<'a>(
    q: &'a [f64],
    qd: &'a [f64],
    qdd: &'a [f64],
    th: &'a [f64],
) -> impl FnMut(&str) -> Option<f64> + 'a {
    move |name: &str| {
        let cut = name.trim_end_matches(|c: char| c.is_ascii_digit()).len();
        let (stem, idx) = name.split_at(cut);
        let i: usize = idx.parse().ok()?;
        match stem {
            "q" => q.get(i).copied(),
            "qd" => qd.get(i).copied(),
            "qdd" => qdd.get(i).copied(),
            "th" => th.get(i).copied(),
            _ => None,
        }
    }
}

fn check_arm(file: &str) {
    let model = Model::from_urdf_file(fixture(file)).unwrap();
    let n = model.dof();
    let t0 = Instant::now();
    let s = symbolic_rnea(&model);
    let t_rnea = t0.elapsed();
    let theta = model.params();
    let mut data = Data::new(&model);
    for seed in [1, 2, 3] {
        let q = Lcg64::new(seed).symmetric_vector(n, 2.5);
        let qd = Lcg64::new(seed + 10).symmetric_vector(n, 1.5);
        let qdd = Lcg64::new(seed + 20).symmetric_vector(n, 1.0);
        let want = rnea(&model, &mut data, &q, &qd, &qdd).to_vec();
        let got = Sym::eval_many(&s.tau, env(&q, &qd, &qdd, &theta)).unwrap();
        let scale = want.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        for i in 0..n {
            assert!(
                (got[i] - want[i]).abs() <= 1e-12 * scale,
                "{file} tau{i}: {} vs {}",
                got[i],
                want[i]
            );
        }
    }

    let t1 = Instant::now();
    let cols: Vec<Vec<Sym>> = s
        .theta
        .iter()
        .map(|&th| Sym::diff_all(&s.tau, th))
        .collect();
    let y: Vec<Vec<Sym>> = (0..n)
        .map(|i| cols.iter().map(|col| col[i]).collect())
        .collect();
    let t_diff = t1.elapsed();
    let flat = y.concat();
    let q = Lcg64::new(7).symmetric_vector(n, 2.5);
    let qd = Lcg64::new(8).symmetric_vector(n, 1.5);
    let qdd = Lcg64::new(9).symmetric_vector(n, 1.0);
    let yv = Sym::eval_many(&flat, env(&q, &qd, &qdd, &[])).unwrap();
    let tau = rnea(&model, &mut data, &q, &qd, &qdd).to_vec();
    let p = 10 * n;
    for i in 0..n {
        let yt: f64 = (0..p).map(|k| yv[i * p + k] * theta[k]).sum();
        let scale = (0..p).fold(1.0f64, |m, k| m.max((yv[i * p + k] * theta[k]).abs()));
        assert!(
            (yt - tau[i]).abs() <= 1e-12 * scale,
            "{file} row {i}: {yt} vs {}",
            tau[i]
        );
    }
    let t2 = Instant::now();
    let code = RustFunction::new("regressor")
        .input("q", &s.q)
        .input("qd", &s.qd)
        .input("qdd", &s.qdd)
        .output("y", &y)
        .generate()
        .unwrap();
    let t_gen = t2.elapsed();
    eprintln!(
        "{file}: {n} joints; symbolic RNEA {} DAG nodes in {:.3} s ({:?}); \
         regressor {} DAG nodes in {:.3} s, {} of {} entries nonzero, {:?}; \
         codegen {:.3} s, {} lines; arena {} nodes",
        Sym::count_nodes(&s.tau),
        t_rnea.as_secs_f64(),
        Program::new(&s.tau).ops(),
        Sym::count_nodes(&flat),
        t_diff.as_secs_f64(),
        flat.iter().filter(|e| e.as_constant() != Some(0.0)).count(),
        flat.len(),
        Program::new(&flat).ops(),
        t_gen.as_secs_f64(),
        code.lines().count(),
        optctl_dyn::symbolic::arena_len()
    );
}

#[test]
fn panda_symbolic_rnea_and_regressor() {
    check_arm("panda_arm.urdf");
}

#[test]
fn ur5_symbolic_rnea_and_regressor() {
    check_arm("ur5_robot.urdf");
}
