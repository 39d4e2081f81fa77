//! Scaffolding shared by the tests that run the built `optctl` binary: the command,
//! repository paths, scratch files and readers of its output. Each test binary uses a
//! part of it, hence the `dead_code` allowance.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Output};

use serde_json::Value;

/// `path` (relative to the repository root) as an absolute path.
pub fn repo(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
}

/// The built `optctl` binary, ready for arguments.
pub fn command() -> Command {
    Command::new(env!("CARGO_BIN_EXE_optctl"))
}

/// Runs `optctl ARGS` to completion.
pub fn optctl(args: &[&str]) -> Output {
    command().args(args).output().expect("run optctl")
}

/// Writes `text` to the scratch file `name` (in Cargo's per-target temporary folder).
pub fn scratch(name: &str, text: &str) -> PathBuf {
    let path = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::write(&path, text).expect("write scratch file");
    path
}

/// An empty scratch folder `name` (removed first if a previous run left it).
pub fn scratch_dir(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("create scratch folder");
    dir
}

/// The process's stdout as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// The process's stderr as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Asserts exit code 0, showing stderr otherwise.
pub fn assert_success(what: &str, o: &Output) {
    assert!(o.status.success(), "{what}: {:?}\n{}", o.status, stderr(o));
}

/// Runs `optctl ARGS`, asserts success and parses stdout as JSON.
pub fn json_out(args: &[&str]) -> Value {
    let o = optctl(args);
    assert_success(&format!("{args:?}"), &o);
    serde_json::from_str(&stdout(&o)).expect("JSON output")
}

/// A JSON array of numbers.
pub fn vector(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

/// A JSON array of rows of numbers.
pub fn matrix(v: &Value) -> Vec<Vec<f64>> {
    v.as_array().expect("rows").iter().map(vector).collect()
}
