//! `cargo xtask verify [--check]`.
//!
//! - `verify`: runs the paper's example and the baselines (`xtask::baselines`), writes
//!   docs/figures/fig3.{svg,png}, docs/figures/fig4.{svg,png}, target/verify/verify.json
//!   and docs/verify.md, prints the claims table.
//! - `verify --check`: the same computation, writes only target/verify/verify.json and
//!   compares the snapshots with the committed ones (for CI).
//!
//! Exits 1 when a check that a correct implementation must pass fails (a residual, a
//! theorem's identity, a snapshot), never because a statement of the paper is wrong.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use xtask::{baselines, claims, figures, report, runs, snapshots};

fn root() -> PathBuf {
    // xtask/ is one level below the workspace root.
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default()
}

fn verify(check: bool) -> Result<bool, String> {
    let root = root();
    let runs = runs::run_all().map_err(|e| e.to_string())?;
    let claims = claims::check(&runs);
    let out = root.join("target/verify");
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    let baselines = baselines::run(&root)?;
    let mut json = report::verify_json(&runs, &claims);
    if let Some(m) = json.as_object_mut() {
        m.insert("baselines".into(), baselines::json(&baselines));
    }
    let jpath = out.join("verify.json");
    let text = serde_json::to_string_pretty(&json).map_err(|e| e.to_string())?;
    std::fs::write(&jpath, text + "\n").map_err(|e| format!("{}: {e}", jpath.display()))?;
    let baselines = Some(baselines::markdown(&baselines));
    if !check {
        figures::write(&root.join("docs/figures"), &runs).map_err(|e| e.to_string())?;
        let md = report::verify_md(&runs, &claims, baselines.as_deref());
        let mpath = root.join("docs/verify.md");
        std::fs::write(&mpath, md).map_err(|e| format!("{}: {e}", mpath.display()))?;
    }
    println!("{:<28} {:<6} {:<7} measured", "claim", "holds", "kind");
    for c in &claims {
        println!(
            "{:<28} {:<6} {:<7} {}",
            c.id,
            if c.holds { "yes" } else { "NO" },
            if c.must_hold { "check" } else { "paper" },
            c.measured
        );
    }
    let mut ok = true;
    for c in claims.iter().filter(|c| c.must_hold && !c.holds) {
        eprintln!("FAILED check {}: {} ({})", c.id, c.statement, c.measured);
        ok = false;
    }
    if check {
        let bad = snapshots::check(
            &root.join("xtask/tests/snapshots"),
            &snapshots::all(&runs, &claims),
        );
        for b in &bad {
            eprintln!("FAILED {b}");
        }
        ok &= bad.is_empty();
    }
    let paper_no = claims.iter().filter(|c| !c.must_hold && !c.holds).count();
    println!(
        "\n{} claims: {} hold, {} statements of the paper do not hold (reported, not failed); wrote {}{}",
        claims.len(),
        claims.iter().filter(|c| c.holds).count(),
        paper_no,
        jpath.display(),
        if check {
            ""
        } else {
            ", docs/verify.md, docs/figures/fig3.{svg,png}, fig4.{svg,png}"
        }
    );
    Ok(ok)
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let words: Vec<&str> = args.iter().map(String::as_str).collect();
    let result = match words.as_slice() {
        ["verify"] => verify(false),
        ["verify", "--check"] => verify(true),
        _ => {
            eprintln!("usage: cargo xtask verify [--check]");
            return ExitCode::from(2);
        }
    };
    match result {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
    }
}
