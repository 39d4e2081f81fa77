//! Output shared by the commands: matrices as arrays of rows, numbers as C's `%.6e`,
//! pretty JSON, and writes to stdout and stderr that a reader who went away (a closed
//! pipe, e.g. `| head`, or a closed stderr) turns neither into a failure nor a panic.

use std::io::Write as _;

use nalgebra::DMatrix;
use optctl_dyn::ModelWarning;
use serde::Serialize;

use crate::error::CliError;

/// The matrix as an array of rows (row-major), the JSON layout of every command.
pub fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    m.row_iter().map(|r| r.iter().copied().collect()).collect()
}

/// `x` as `%.6e` does: `-1.234560e-05` (a sign and at least two exponent digits).
pub fn sci(x: f64) -> String {
    let s = format!("{x:.6e}");
    match s.split_once('e') {
        Some((mantissa, exp)) => {
            let (sign, digits) = exp.strip_prefix('-').map_or(("+", exp), |d| ("-", d));
            format!("{mantissa}e{sign}{digits:0>2}")
        }
        None => s,
    }
}

/// The values as one text row: each [`sci`], right-aligned in 14 columns.
pub fn sci_row(v: &[f64]) -> String {
    v.iter().map(|x| format!("{:>14}", sci(*x))).collect()
}

/// `value` as pretty-printed JSON with a final newline.
pub fn json_text<T: Serialize>(value: &T) -> Result<String, CliError> {
    let mut t = serde_json::to_string_pretty(value)
        .map_err(|e| CliError::run(format!("cannot write JSON: {e}")))?;
    t.push('\n');
    Ok(t)
}

/// Writes `text` to stdout and flushes. A closed pipe is the reader's choice, not a
/// failure (`Ok`); any other write error is a failed run.
pub fn write_stdout(text: &str) -> Result<(), CliError> {
    let mut stdout = std::io::stdout().lock();
    match stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
    {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(CliError::run(format!("cannot write the output: {e}")))
        }
        _ => Ok(()),
    }
}

/// Writes `text` (an error or a warning) to stderr, ignoring a failed write: where stderr
/// is closed nobody can read the message, and the exit code still tells what happened
/// (`eprintln!` would panic instead and exit with 101).
pub fn write_stderr(text: &str) {
    let mut stderr = std::io::stderr().lock();
    let _ = stderr
        .write_all(text.as_bytes())
        .and_then(|()| stderr.flush());
}

/// Writes each warning as one `warning: ...` line on stderr.
pub fn write_warnings(warnings: &[ModelWarning]) {
    for w in warnings {
        write_stderr(&format!("warning: {w}\n"));
    }
}
