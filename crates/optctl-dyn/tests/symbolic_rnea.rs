//! The symbolic scalar on a realistic workload: a generic recursive Newton-Euler
//! inverse dynamics (written here over `T: Scalar`, for a serial chain of revolute
//! joints about their local z axes) run with `T = Sym` for a 7-joint arm gives the same
//! torques as the `f64` path, and differentiating it with respect to the inertial
//! parameters gives the regressor `Y` with `Y theta = tau`; the regressor compiles to
//! straight-line Rust that reproduces the numbers.
//!
//! Sizes and timings are printed (run with `--nocapture`), not asserted.

use nalgebra::{Matrix3, Vector3};
use optctl_core::rng::{Lcg64, Rng64};
use optctl_dyn::Scalar;
use optctl_dyn::symbolic::{Program, RustFunction, Sym};
use std::time::Instant;

/// A revolute joint: fixed rotation and translation from the parent frame to the
/// joint frame, then a rotation by `q` about the joint frame's z axis.
struct Joint {
    rot: Matrix3<f64>,
    pos: Vector3<f64>,
}

/// A 7-joint arm with alternating +-90 degree twists (like common 7-DOF arms), plus
/// one joint with a general fixed rotation.
fn arm(n: usize) -> Vec<Joint> {
    let twist_p = Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0);
    let twist_m = twist_p.transpose();
    let offsets = [0.34, 0.0, 0.4, 0.0, 0.4, 0.0, 0.126];
    (0..n)
        .map(|i| {
            let rot = match i {
                0 => Matrix3::identity(),
                3 => {
                    let (s, c) = 0.3f64.sin_cos();
                    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0) * twist_m
                }
                _ if i % 2 == 1 => twist_p,
                _ => twist_m,
            };
            Joint {
                rot,
                pos: Vector3::new(0.01 * i as f64, 0.0, offsets[i % 7]),
            }
        })
        .collect()
}

fn konst<T: Scalar>(m: &Matrix3<f64>) -> Matrix3<T> {
    m.map(T::from_f64)
}

/// Inverse dynamics tau = M(q) qdd + C(q, qd) qd + G(q) of the chain, with inertial
/// parameters per link `[m, m cx, m cy, m cz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz]` about the
/// joint frame origin, gravity -9.81 along the base z axis.
fn rnea<T: Scalar>(joints: &[Joint], q: &[T], qd: &[T], qdd: &[T], theta: &[T]) -> Vec<T> {
    let zero = T::from_f64(0.0);
    let one = T::from_f64(1.0);
    let ez = Vector3::new(zero, zero, one);
    let mut w = Vector3::new(zero, zero, zero);
    let mut wd = w;
    let mut a = Vector3::new(zero, zero, T::from_f64(9.81));
    let mut rots = Vec::new();
    let mut poss = Vec::new();
    let mut forces = Vec::new();
    let mut moments = Vec::new();
    for (i, j) in joints.iter().enumerate() {
        let (s, c) = (q[i].sin(), q[i].cos());
        let rz = Matrix3::new(c, -s, zero, s, c, zero, zero, zero, one);
        let r = konst::<T>(&j.rot) * rz;
        let p = j.pos.map(T::from_f64);
        let rt = r.transpose();
        a = rt * (a + wd.cross(&p) + w.cross(&w.cross(&p)));
        let w_in = rt * w;
        let wz = ez * qd[i];
        w = w_in + wz;
        wd = rt * wd + w_in.cross(&wz) + ez * qdd[i];
        let th = &theta[10 * i..10 * i + 10];
        let h = Vector3::new(th[1], th[2], th[3]);
        let inertia = Matrix3::new(
            th[4], th[5], th[7], th[5], th[6], th[8], th[7], th[8], th[9],
        );
        forces.push(a * th[0] + wd.cross(&h) + w.cross(&w.cross(&h)));
        moments.push(inertia * wd + w.cross(&(inertia * w)) + h.cross(&a));
        rots.push(r);
        poss.push(p);
    }
    let n = joints.len();
    let mut tau = vec![zero; n];
    for i in (0..n).rev() {
        if i + 1 < n {
            let rf = rots[i + 1] * forces[i + 1];
            let rn = rots[i + 1] * moments[i + 1];
            forces[i] += rf;
            moments[i] = moments[i] + rn + poss[i + 1].cross(&rf);
        }
        tau[i] = moments[i][2];
    }
    tau
}

struct Case {
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    theta: Vec<f64>,
}

fn case(n: usize, seed: u64) -> Case {
    let mut theta = Lcg64::new(seed + 3).symmetric_vector(10 * n, 1.0);
    for i in 0..n {
        theta[10 * i] = 1.0 + theta[10 * i].abs(); // positive masses
    }
    Case {
        q: Lcg64::new(seed).symmetric_vector(n, 3.0),
        qd: Lcg64::new(seed + 1).symmetric_vector(n, 2.0),
        qdd: Lcg64::new(seed + 2).symmetric_vector(n, 1.0),
        theta,
    }
}

fn lookup<'a>(c: &'a Case) -> impl FnMut(&str) -> Option<f64> + 'a {
    move |name: &str| {
        let cut = name.trim_end_matches(|ch: char| ch.is_ascii_digit()).len();
        let (stem, idx) = name.split_at(cut);
        let i: usize = idx.parse().ok()?;
        match stem {
            "q" => c.q.get(i).copied(),
            "qd" => c.qd.get(i).copied(),
            "qdd" => c.qdd.get(i).copied(),
            "th" => c.theta.get(i).copied(),
            _ => None,
        }
    }
}

struct SymArm {
    q: Vec<Sym>,
    qd: Vec<Sym>,
    qdd: Vec<Sym>,
    theta: Vec<Sym>,
    tau: Vec<Sym>,
}

fn symbolic_arm(n: usize) -> SymArm {
    let joints = arm(n);
    let (q, qd, qdd) = (Sym::vars("q", n), Sym::vars("qd", n), Sym::vars("qdd", n));
    let theta = Sym::vars("th", 10 * n);
    let tau = rnea(&joints, &q, &qd, &qdd, &theta);
    SymArm {
        q,
        qd,
        qdd,
        theta,
        tau,
    }
}

#[test]
fn symbolic_rnea_matches_f64_rnea() {
    let n = 7;
    let t0 = Instant::now();
    let arm_sym = symbolic_arm(n);
    let t_build = t0.elapsed();
    let nodes = Sym::count_nodes(&arm_sym.tau);
    let joints = arm(n);
    for seed in [1, 7, 42] {
        let c = case(n, seed);
        let want = rnea(&joints, &c.q, &c.qd, &c.qdd, &c.theta);
        let got = Sym::eval_many(&arm_sym.tau, lookup(&c)).unwrap();
        let scale = want.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        for i in 0..n {
            assert!(
                (got[i] - want[i]).abs() <= 1e-12 * scale,
                "tau{i}: {} vs {}",
                got[i],
                want[i]
            );
        }
    }
    let ops = Program::new(&arm_sym.tau).ops();
    eprintln!(
        "7-joint symbolic RNEA: {nodes} DAG nodes ({} in arena), built in {:.3} s; \
         straight-line program {ops:?}",
        optctl_dyn::symbolic::arena_len(),
        t_build.as_secs_f64()
    );
}

#[test]
fn symbolic_regressor_7_joints() {
    let n = 7;
    let t0 = Instant::now();
    let arm_sym = symbolic_arm(n);
    let t_rnea = t0.elapsed();
    // tau is linear in theta: the regressor is the Jacobian with respect to theta.
    let t1 = Instant::now();
    let cols: Vec<Vec<Sym>> = arm_sym
        .theta
        .iter()
        .map(|&th| Sym::diff_all(&arm_sym.tau, th))
        .collect();
    let y: Vec<Vec<Sym>> = (0..n)
        .map(|i| cols.iter().map(|col| col[i]).collect())
        .collect();
    let t_diff = t1.elapsed();
    let flat: Vec<Sym> = y.concat();
    let nonzero = flat.iter().filter(|e| e.as_constant() != Some(0.0)).count();
    // Upper-triangular block structure: tau_i does not depend on links before i.
    for (i, row) in y.iter().enumerate() {
        for (k, e) in row.iter().enumerate().take(10 * i) {
            assert_eq!(e.as_constant(), Some(0.0), "Y[{i}][{k}]");
        }
    }
    // The regressor no longer depends on theta.
    for e in &flat {
        for th in &arm_sym.theta {
            assert_eq!(e.diff(*th).as_constant(), Some(0.0));
        }
    }
    for seed in [3, 11] {
        let c = case(n, seed);
        let yv = Sym::eval_many(&flat, lookup(&c)).unwrap();
        let tau = Sym::eval_many(&arm_sym.tau, lookup(&c)).unwrap();
        for i in 0..n {
            let yt: f64 = (0..10 * n).map(|k| yv[i * 10 * n + k] * c.theta[k]).sum();
            let scale = (0..10 * n).fold(1.0f64, |m, k| {
                m.max((yv[i * 10 * n + k] * c.theta[k]).abs())
            });
            assert!(
                (yt - tau[i]).abs() <= 1e-12 * scale,
                "row {i}: {yt} vs {}",
                tau[i]
            );
        }
    }
    let t2 = Instant::now();
    let program = Program::new(&flat);
    let t_cse = t2.elapsed();
    let t3 = Instant::now();
    let code = RustFunction::new("regressor")
        .input("q", &arm_sym.q)
        .input("qd", &arm_sym.qd)
        .input("qdd", &arm_sym.qdd)
        .output("y", &y)
        .generate()
        .unwrap();
    let t_gen = t3.elapsed();
    assert!(code.contains("y: &mut [[f64; 70]; 7]"));
    assert!(
        !code.contains("th"),
        "the regressor must not read the parameters"
    );
    eprintln!(
        "7-joint regressor: {nonzero} nonzero of {} entries, {} DAG nodes, arena {} nodes; \
         times: rnea {:.3} s, diff {:.3} s, cse {:.3} s, codegen {:.3} s; \
         program {:?}; code {} lines, {} bytes",
        flat.len(),
        Sym::count_nodes(&flat),
        optctl_dyn::symbolic::arena_len(),
        t_rnea.as_secs_f64(),
        t_diff.as_secs_f64(),
        t_cse.as_secs_f64(),
        t_gen.as_secs_f64(),
        program.ops(),
        code.lines().count(),
        code.len()
    );
}

#[test]
fn generated_3_joint_regressor_compiles_and_matches() {
    let n = 3;
    let arm_sym = symbolic_arm(n);
    let cols: Vec<Vec<Sym>> = arm_sym
        .theta
        .iter()
        .map(|&th| Sym::diff_all(&arm_sym.tau, th))
        .collect();
    let y: Vec<Vec<Sym>> = (0..n)
        .map(|i| cols.iter().map(|col| col[i]).collect())
        .collect();
    let code = RustFunction::new("regressor")
        .input("q", &arm_sym.q)
        .input("qd", &arm_sym.qd)
        .input("qdd", &arm_sym.qdd)
        .output("y", &y)
        .generate()
        .unwrap();
    let c = case(n, 5);
    let want = Sym::eval_many(&y.concat(), lookup(&c)).unwrap();
    let arr = |v: &[f64]| {
        format!(
            "[{}]",
            v.iter()
                .map(|x| format!("{x:?}"))
                .collect::<Vec<_>>()
                .join(", ")
        )
    };
    let src = format!(
        "{code}\nfn main() {{\n    let mut y = [[0.0f64; {}]; {n}];\n    regressor(&{}, &{}, &{}, &mut y);\n    for r in &y {{ for v in r {{ println!(\"{{v:?}}\"); }} }}\n}}\n",
        10 * n,
        arr(&c.q),
        arr(&c.qd),
        arr(&c.qdd)
    );
    let dir =
        std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("symbolic_rnea_regressor3");
    std::fs::create_dir_all(&dir).unwrap();
    let main_rs = dir.join("main.rs");
    let exe = dir.join(format!("main{}", std::env::consts::EXE_SUFFIX));
    std::fs::write(&main_rs, &src).unwrap();
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".to_string());
    let t = Instant::now();
    let out = std::process::Command::new(rustc)
        .args(["--edition", "2021", "-O", "-D", "warnings", "-o"])
        .arg(&exe)
        .arg(&main_rs)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let t_compile = t.elapsed();
    let run = std::process::Command::new(&exe).output().unwrap();
    let got: Vec<f64> = String::from_utf8(run.stdout)
        .unwrap()
        .lines()
        .map(|l| l.parse().unwrap())
        .collect();
    assert_eq!(got.len(), want.len());
    for (k, (g, w)) in got.iter().zip(&want).enumerate() {
        assert!(
            (g - w).abs() <= 1e-12 * w.abs().max(1.0),
            "entry {k}: {g} vs {w}"
        );
    }
    eprintln!(
        "3-joint regressor: {} code lines, rustc -O {:.2} s, {:?}",
        code.lines().count(),
        t_compile.as_secs_f64(),
        Program::new(&y.concat()).ops()
    );
}

/// Multiplying out the (factored, shared) regressor is exact but enlarges it: this
/// checks the values and reports the sizes.
#[test]
fn simplified_4_joint_regressor_matches() {
    let n = 4;
    let arm_sym = symbolic_arm(n);
    let cols: Vec<Vec<Sym>> = arm_sym
        .theta
        .iter()
        .map(|&th| Sym::diff_all(&arm_sym.tau, th))
        .collect();
    let flat: Vec<Sym> = (0..n)
        .flat_map(|i| cols.iter().map(move |col| col[i]))
        .collect();
    let t = Instant::now();
    let simplified = Sym::simplify_all(&flat);
    let dt = t.elapsed();
    assert_eq!(Sym::simplify_all(&simplified), simplified);
    for seed in [9, 10] {
        let c = case(n, seed);
        let a = Sym::eval_many(&flat, lookup(&c)).unwrap();
        let b = Sym::eval_many(&simplified, lookup(&c)).unwrap();
        let scale = a.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).abs() <= 1e-12 * scale, "{x} vs {y}");
        }
    }
    eprintln!(
        "4-joint regressor multiplied out in {:.3} s: {} -> {} DAG nodes, {:?} -> {:?}",
        dt.as_secs_f64(),
        Sym::count_nodes(&flat),
        Sym::count_nodes(&simplified),
        Program::new(&flat).ops(),
        Program::new(&simplified).ops()
    );
}
