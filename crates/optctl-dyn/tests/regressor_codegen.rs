//! Generated straight-line regressors: compiled with rustc (no dependencies, `-D
//! warnings`) they agree with the numeric regressors to 1e-12 relative (the UR5 to
//! `SNAP_TOLERANCE`: its rounded right angles are snapped in the symbolic model); the
//! Panda files committed under benches/generated/ are current and agree too.

use nalgebra::DMatrix;
use optctl_core::rng::{Lcg64, Rng64};
use optctl_dyn::regressor::{
    RegressorKind, SNAP_TOLERANCE, regressor_paper, regressor_slotine_li, regressor_standard,
    symbolic_regressor,
};
use optctl_dyn::symbolic::with_fresh_arena;
use optctl_dyn::{CoriolisVariant, Data, Model};
use std::path::PathBuf;
use std::process::Command;

mod generated {
    include!("../benches/generated/panda_standard.rs");
    include!("../benches/generated/panda_slotine_li.rs");
    include!("../benches/generated/panda_paper.rs");
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The numeric regressor of `kind` at inputs `x` (q, qd, two vectors, t11).
fn numeric(model: &Model, kind: RegressorKind, x: &[Vec<f64>]) -> DMatrix<f64> {
    let n = model.dof();
    let mut data = Data::new(model);
    let mut y = DMatrix::zeros(n, 10 * n);
    match kind {
        RegressorKind::Standard => {
            regressor_standard(model, &mut data, &x[0], &x[1], &x[2], &mut y)
        }
        RegressorKind::SlotineLi => {
            regressor_slotine_li(model, &mut data, &x[0], &x[1], &x[2], &x[3], &mut y)
        }
        RegressorKind::Paper => regressor_paper(
            model, &mut data, &x[0], &x[1], &x[2], &x[3], x[4][0], &mut y,
        ),
    }
    y
}

fn inputs(kind: RegressorKind, n: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut x = vec![
        Lcg64::new(seed).symmetric_vector(n, 3.0),
        Lcg64::new(seed + 1).symmetric_vector(n, 2.0),
    ];
    for (k, _) in kind.vector_inputs().iter().enumerate() {
        x.push(Lcg64::new(seed + 2 + k as u64).symmetric_vector(n, 2.0));
    }
    if kind == RegressorKind::Paper {
        x.push(vec![1.3]);
    }
    x
}

fn fn_name(kind: RegressorKind) -> String {
    format!("regressor_{}", kind.as_str().replace('-', "_"))
}

fn array_literal(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
    format!("[{}]", items.join(", "))
}

/// The relative error of `got`, asserted below `tol` x max |want|.
fn assert_close(got: &DMatrix<f64>, want: &DMatrix<f64>, tol: f64, what: &str) -> f64 {
    let err = (got - want).amax() / want.amax();
    assert!(err <= tol, "{what}: relative error {err:e}");
    err
}

#[test]
fn generated_code_compiles_and_matches_the_numeric_regressor() {
    let file = "fixtures/ur5_robot.urdf";
    let model = Model::from_urdf_file(root().join(file)).unwrap();
    let n = model.dof();
    let mut src = String::new();
    let mut main = String::from("fn main() {\n");
    let mut wanted = Vec::new();
    for kind in RegressorKind::ALL {
        let s = symbolic_regressor(&model, kind, CoriolisVariant::Exact);
        src.push_str(&s.rust_function(&fn_name(kind)).generate().unwrap());
        src.push('\n');
        for seed in [1u64, 50] {
            let x = inputs(kind, n, seed);
            let args: Vec<String> = x.iter().map(|v| format!("&{}", array_literal(v))).collect();
            main.push_str(&format!(
                "    let mut y = [[0.0f64; {}]; {n}];\n    {}({}, &mut y);\n    for r in &y {{ for v in r {{ println!(\"{{v:?}}\"); }} }}\n",
                10 * n,
                fn_name(kind),
                args.join(", ")
            ));
            wanted.push((kind, numeric(&model, kind, &x)));
        }
    }
    main.push_str("}\n");
    src.push_str(&main);

    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("regressor_codegen_ur5");
    std::fs::create_dir_all(&dir).unwrap();
    let main_rs = dir.join("main.rs");
    let exe = dir.join(format!("main{}", std::env::consts::EXE_SUFFIX));
    std::fs::write(&main_rs, &src).unwrap();
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".to_string());
    let out = Command::new(rustc)
        .args(["--edition", "2021", "-O", "-D", "warnings", "-o"])
        .arg(&exe)
        .arg(&main_rs)
        .output()
        .expect("run rustc");
    assert!(
        out.status.success(),
        "rustc failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let run = Command::new(&exe).output().expect("run generated program");
    assert!(run.status.success());
    let got: Vec<f64> = String::from_utf8(run.stdout)
        .unwrap()
        .lines()
        .map(|l| l.parse().unwrap())
        .collect();
    assert_eq!(got.len(), wanted.len() * n * 10 * n);
    for (c, (kind, want)) in wanted.iter().enumerate() {
        let off = c * n * 10 * n;
        let g = DMatrix::from_fn(n, 10 * n, |i, j| got[off + i * 10 * n + j]);
        let e = assert_close(&g, want, SNAP_TOLERANCE, &format!("{file} {kind}"));
        println!("{file} {kind}: generated vs numeric {e:.1e}");
    }
}

#[test]
fn committed_panda_code_is_current_and_matches() {
    let model = Model::from_urdf_file(root().join("fixtures/panda_arm.urdf")).unwrap();
    for kind in RegressorKind::ALL {
        // In a fresh arena, as `optctl codegen` does: the text depends on node order.
        let code = with_fresh_arena(|| {
            let s = symbolic_regressor(&model, kind, CoriolisVariant::Exact);
            s.rust_function(&fn_name(kind)).generate().unwrap()
        });
        let path = root().join(format!(
            "crates/optctl-dyn/benches/generated/panda_{}.rs",
            kind.as_str().replace('-', "_")
        ));
        if std::env::var_os("OPTCTL_BLESS").is_some() {
            std::fs::write(&path, &code).unwrap();
        }
        let file = std::fs::read_to_string(&path).unwrap();
        assert!(
            file == code,
            "{} is stale; regenerate with `optctl codegen` or OPTCTL_BLESS=1",
            path.display()
        );
    }
    let arr = |v: &[f64]| -> [f64; 7] { v.try_into().unwrap() };
    for seed in [3u64, 30, 300] {
        for kind in RegressorKind::ALL {
            let x = inputs(kind, 7, seed);
            let mut out = [[0.0f64; 70]; 7];
            match kind {
                RegressorKind::Standard => {
                    generated::regressor_standard(&arr(&x[0]), &arr(&x[1]), &arr(&x[2]), &mut out)
                }
                RegressorKind::SlotineLi => generated::regressor_slotine_li(
                    &arr(&x[0]),
                    &arr(&x[1]),
                    &arr(&x[2]),
                    &arr(&x[3]),
                    &mut out,
                ),
                RegressorKind::Paper => generated::regressor_paper(
                    &arr(&x[0]),
                    &arr(&x[1]),
                    &arr(&x[2]),
                    &arr(&x[3]),
                    &[x[4][0]],
                    &mut out,
                ),
            }
            let g = DMatrix::from_fn(7, 70, |i, j| out[i][j]);
            assert_close(
                &g,
                &numeric(&model, kind, &x),
                1e-12,
                &format!("panda {kind}"),
            );
        }
    }
}
