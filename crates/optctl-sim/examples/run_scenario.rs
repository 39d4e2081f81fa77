//! Run a closed-loop scenario from code: the paper's Fig. 3 example (embedded in the
//! crate), or a scenario file given on the command line, and print the summary.
//!
//!     cargo run -p optctl-sim --example run_scenario [-- path/to/scenario.toml]

use optctl_sim::{PAPER_FIG3, Scenario, simulate};
use std::path::{Path, PathBuf};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (scenario, base, file) = match std::env::args().nth(1) {
        Some(path) => {
            let path = PathBuf::from(path);
            let s = Scenario::from_file(&path)?;
            let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
            (s, base, path.display().to_string())
        }
        None => (
            Scenario::parse(PAPER_FIG3, "paper-fig3.toml")?,
            PathBuf::from("."),
            "paper-fig3.toml".to_string(),
        ),
    };
    let mut prep = scenario.prepare(&base, &file)?;
    let result = simulate(&mut prep.closed_loop, &prep.x0, &prep.options, None)?;
    let s = &result.summary;
    println!("scenario {}: {} log rows", prep.name, result.log.len());
    println!("V0 = {:.9e}, J(t_end) = {:.9e}", s.v0, s.j_final);
    println!("max dV/dt = {:.3e}", s.max_dv_dt);
    Ok(())
}
