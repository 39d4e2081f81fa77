//! Rounded text snapshots of the design, the trajectory samples and the claims table.
//! The insta tests (xtask/tests/snapshots.rs) write and review them (`cargo insta review`);
//! `cargo xtask verify --check` compares freshly computed text with the committed
//! snapshot files without writing anything.

use std::path::Path;

use crate::claims::Claim;
use crate::report::SAMPLE_TIMES;
use crate::runs::Run;

/// Significant digits of design entries.
pub const DESIGN_DIGITS: usize = 12;
/// Significant digits of trajectory samples.
pub const SAMPLE_DIGITS: usize = 8;

fn sig(x: f64, digits: usize) -> String {
    if x == 0.0 || x.abs() < 1e-300 {
        return "0".into();
    }
    let s = format!("{:.*e}", digits - 1, x);
    if s == format!("-{:.*e}", digits - 1, 0.0) {
        "0".into()
    } else {
        s
    }
}

fn mat(m: &nalgebra::DMatrix<f64>, digits: usize) -> String {
    (0..m.nrows())
        .map(|i| {
            (0..m.ncols())
                .map(|j| sig(m[(i, j)], digits))
                .collect::<Vec<_>>()
                .join(" ")
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// The synthesized design of the example, 12 significant digits.
pub fn design_text(run: &Run) -> String {
    let d = &run.design;
    format!(
        "method {}\nscalar_t11 {}\nT11\n{}\nT12\n{}\nK\n{}\ngain\n{}\n",
        d.method,
        d.scalar_t11
            .map_or("none".into(), |t| sig(t, DESIGN_DIGITS)),
        mat(&d.t11, DESIGN_DIGITS),
        mat(&d.t12, DESIGN_DIGITS),
        mat(&d.k, DESIGN_DIGITS),
        mat(&d.gain, DESIGN_DIGITS)
    )
}

/// Trajectory samples of all runs at the verify.json times, 8 significant digits.
pub fn samples_text(runs: &[Run]) -> String {
    let mut out = String::new();
    for r in runs {
        out.push_str(&format!("[{}]\n", r.key));
        for &t in &SAMPLE_TIMES {
            if let Some(row) = r.result.log.iter().find(|x| (x.t - t).abs() < 1e-9) {
                let v: Vec<String> = row
                    .q
                    .iter()
                    .chain(&row.tau)
                    .chain(&row.thetahat)
                    .map(|x| sig(*x, SAMPLE_DIGITS))
                    .collect();
                out.push_str(&format!(
                    "t={t} q,tau,thetahat={} V={} J={}\n",
                    v.join(" "),
                    sig(row.v, SAMPLE_DIGITS),
                    sig(row.j, SAMPLE_DIGITS)
                ));
            }
        }
    }
    out
}

/// The claims table: id and verdict.
pub fn claims_text(claims: &[Claim]) -> String {
    claims
        .iter()
        .map(|c| {
            format!(
                "{} {}\n",
                c.id,
                if c.holds { "holds" } else { "does not hold" }
            )
        })
        .collect()
}

/// The three snapshots by name.
pub fn all(runs: &[Run], claims: &[Claim]) -> Vec<(&'static str, String)> {
    vec![
        ("design", design_text(&runs[0])),
        ("samples", samples_text(runs)),
        ("claims", claims_text(claims)),
    ]
}

/// The body of an insta snapshot file (after its `---` header).
fn snapshot_body(text: &str) -> Option<String> {
    let rest = text.strip_prefix("---\n")?;
    let end = rest.find("\n---\n")?;
    Some(rest[end + 5..].to_string())
}

/// Compares the snapshots with `dir/snapshots__<name>.snap`; returns the mismatches.
pub fn check(dir: &Path, snaps: &[(&'static str, String)]) -> Vec<String> {
    let mut bad = Vec::new();
    for (name, text) in snaps {
        let path = dir.join(format!("snapshots__{name}.snap"));
        match std::fs::read_to_string(&path)
            .ok()
            .and_then(|t| snapshot_body(&t))
        {
            Some(body) if body.trim_end() == text.trim_end() => {}
            Some(body) => {
                let line = body
                    .lines()
                    .zip(text.lines())
                    .position(|(a, b)| a != b)
                    .map_or("length differs".to_string(), |i| {
                        format!("first difference at line {}", i + 1)
                    });
                bad.push(format!("{}: snapshot '{name}' differs ({line}); run `cargo insta test -p xtask --review`", path.display()));
            }
            None => bad.push(format!(
                "{}: snapshot '{name}' missing or unreadable",
                path.display()
            )),
        }
    }
    bad
}
