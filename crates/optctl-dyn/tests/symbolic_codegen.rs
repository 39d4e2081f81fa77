//! Rust code generation: the generated function compiles without warnings (rustc
//! `-D warnings`, no dependencies) and computes the same numbers as the arena's
//! evaluation, to 1e-12 relative.

use optctl_dyn::symbolic::{CodegenError, RustFunction, Sym};
use std::path::PathBuf;
use std::process::Command;

/// Compiles `src` (which must define `main`) with `rustc -O` and returns its stdout.
fn compile_and_run(name: &str, src: &str) -> String {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("symbolic_codegen_{name}"));
    std::fs::create_dir_all(&dir).unwrap();
    let main_rs = dir.join("main.rs");
    let exe = dir.join(format!("main{}", std::env::consts::EXE_SUFFIX));
    std::fs::write(&main_rs, src).unwrap();
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".to_string());
    let out = Command::new(rustc)
        .args(["--edition", "2021", "-O", "-D", "warnings", "-o"])
        .arg(&exe)
        .arg(&main_rs)
        .output()
        .expect("run rustc");
    assert!(
        out.status.success(),
        "rustc failed:\n{}\n--- source ---\n{src}",
        String::from_utf8_lossy(&out.stderr)
    );
    let run = Command::new(&exe).output().expect("run generated program");
    assert!(run.status.success());
    String::from_utf8(run.stdout).unwrap()
}

fn array_literal(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
    format!("[{}]", items.join(", "))
}

#[test]
fn generated_matrix_function_matches_evaluation() {
    let q = Sym::vars("q", 2);
    let qd = Sym::vars("qd", 2);
    let qdd = Sym::vars("qdd", 2);
    let p = Sym::vars("p", 3);
    let s01 = (q[0] + q[1]).sin();
    let c01 = (q[0] + q[1]).cos();
    let rows = vec![
        vec![
            p[0] * qdd[0] + p[1] * s01 * qd[0] * qd[1],
            c01 * c01 * qdd[1] - 2.5 * q[0].sin() * qd[1].powi(2),
            Sym::constant(0.0),
        ],
        vec![
            qd[0] / (1.0 + q[1].cos().powi(2)),
            -(p[2] * c01 + 1e-7 * q[0]) * (q[0] - q[1]).sin() + s01 * qd[0],
            Sym::constant(-9.81),
        ],
    ];
    let f = RustFunction::new("regressor")
        .doc("A test regressor.")
        .input("q", &q)
        .input("qd", &qd)
        .input("qdd", &qdd)
        .input("p", &p)
        .output("y", &rows);
    let code = f.generate().unwrap();
    assert!(code.contains("#[rustfmt::skip]"));
    assert!(code.contains(
        "pub fn regressor(q: &[f64; 2], qd: &[f64; 2], qdd: &[f64; 2], p: &[f64; 3], y: &mut [[f64; 3]; 2])"
    ));
    // Each distinct trig argument is evaluated once; sin and cos of q0 + q1 share a call.
    assert_eq!(code.matches("(q[0] + q[1]).sin_cos()").count(), 1, "{code}");
    assert_eq!(code.matches("q[0].sin()").count(), 1, "{code}");
    assert_eq!(
        code.matches(".sin()").count() + code.matches(".cos()").count(),
        3,
        "{code}"
    );

    let (vq, vqd, vqdd, vp) = ([0.3, -1.1], [0.7, 2.0], [-0.4, 1.25], [2.0, 0.5, -1.5]);
    let env = |n: &str| -> Option<f64> {
        let (stem, idx) = n.split_at(n.trim_end_matches(|c: char| c.is_ascii_digit()).len());
        let i: usize = idx.parse().ok()?;
        match stem {
            "q" => Some(vq[i]),
            "qd" => Some(vqd[i]),
            "qdd" => Some(vqdd[i]),
            "p" => Some(vp[i]),
            _ => None,
        }
    };
    let flat: Vec<Sym> = rows.concat();
    let want = Sym::eval_many(&flat, env).unwrap();

    let main = format!(
        "{code}\nfn main() {{\n    let mut y = [[0.0f64; 3]; 2];\n    regressor(&{}, &{}, &{}, &{}, &mut y);\n    for r in &y {{ for v in r {{ println!(\"{{v:?}}\"); }} }}\n}}\n",
        array_literal(&vq),
        array_literal(&vqd),
        array_literal(&vqdd),
        array_literal(&vp)
    );
    let stdout = compile_and_run("matrix", &main);
    let got: Vec<f64> = stdout.lines().map(|l| l.parse().unwrap()).collect();
    assert_eq!(got.len(), want.len());
    for (i, (g, w)) in got.iter().zip(&want).enumerate() {
        assert!(
            (g - w).abs() <= 1e-12 * w.abs().max(1.0),
            "entry {i}: {g} vs {w}\n{code}"
        );
    }
}

#[test]
fn generated_vector_function_without_rustfmt_skip() {
    let x = Sym::vars("x", 3);
    // cos created before sin of the same argument: still one sin_cos call.
    let c2 = x[2].cos();
    let e =
        x[0] * x[1] / (x[2] * x[2] + 1.0) - (x[0] - x[2]).cos() * x[1].powi(-3) + c2 * x[2].sin();
    let e2 = (x[0] * x[1] / (x[2] * x[2] + 1.0)).sin();
    let code = RustFunction::new("g")
        .input("x", &x)
        .output_vector("out", &[e, e2, x[1]])
        .rustfmt_skip(false)
        .generate()
        .unwrap();
    assert!(!code.contains("rustfmt"));
    assert!(code.contains("pub fn g(x: &[f64; 3], out: &mut [f64; 3])"));
    assert_eq!(code.matches("x[2].sin_cos()").count(), 1, "{code}");
    assert_eq!(
        code.matches("x[2].cos()").count() + code.matches("x[2].sin()").count(),
        0
    );
    let vals = [0.9, -1.3, 0.45];
    let want = Sym::eval_many(&[e, e2, x[1]], |n| {
        n.strip_prefix('x')
            .and_then(|i| i.parse::<usize>().ok())
            .map(|i| vals[i])
    })
    .unwrap();
    let main = format!(
        "{code}\nfn main() {{\n    let mut o = [0.0f64; 3];\n    g(&{}, &mut o);\n    for v in &o {{ println!(\"{{v:?}}\"); }}\n}}\n",
        array_literal(&vals)
    );
    let got: Vec<f64> = compile_and_run("vector", &main)
        .lines()
        .map(|l| l.parse().unwrap())
        .collect();
    for (g, w) in got.iter().zip(&want) {
        assert!(
            (g - w).abs() <= 1e-12 * w.abs().max(1.0),
            "{g} vs {w}\n{code}"
        );
    }
}

#[test]
fn output_from_nalgebra_matrix() {
    let q = Sym::vars("q", 1);
    let (s, c) = (q[0].sin(), q[0].cos());
    let z = Sym::constant(0.0);
    let m = nalgebra::Matrix2x3::new(c, -s, z, s, c, Sym::constant(1.0));
    let code = RustFunction::new("rot")
        .input("q", &q)
        .output_matrix("r", &m)
        .generate()
        .unwrap();
    assert!(
        code.contains("pub fn rot(q: &[f64; 1], r: &mut [[f64; 3]; 2])"),
        "{code}"
    );
    assert!(code.contains("r[0][1] = -t0;"), "{code}");
    assert!(code.contains("r[1][2] = 1.0;"), "{code}");
}

#[test]
fn codegen_errors() {
    let x = Sym::var("x");
    let y = Sym::var("y");
    let e = x * y;
    let err = RustFunction::new("f")
        .input("a", &[x])
        .output_vector("o", &[e])
        .generate();
    assert_eq!(err.unwrap_err(), CodegenError::UnboundVariable("y".into()));
    let err = RustFunction::new("f")
        .input("a", &[x, x * 2.0])
        .output_vector("o", &[e])
        .generate();
    assert!(matches!(
        err,
        Err(CodegenError::NotAVariable { index: 1, .. })
    ));
    let err = RustFunction::new("f")
        .input("a", &[x, y, x])
        .output_vector("o", &[e])
        .generate();
    assert_eq!(
        err.unwrap_err(),
        CodegenError::DuplicateVariable("x".into())
    );
    for bad in ["t0", "fn", "1a", "a-b", ""] {
        let err = RustFunction::new(bad)
            .input("a", &[x, y])
            .output_vector("o", &[e])
            .generate();
        assert_eq!(err.unwrap_err(), CodegenError::InvalidName(bad.into()));
    }
    let err = RustFunction::new("f")
        .input("a", &[x, y])
        .output_vector("a", &[e])
        .generate();
    assert_eq!(err.unwrap_err(), CodegenError::InvalidName("a".into()));
    let err = RustFunction::new("f")
        .input("a", &[x, y])
        .output("o", &[vec![e], vec![]])
        .generate();
    assert_eq!(err.unwrap_err(), CodegenError::BadOutput);
    assert_eq!(
        RustFunction::new("f").generate().unwrap_err(),
        CodegenError::BadOutput
    );
}
