//! A reader that went away is not a crash: with stderr or stdout a pipe whose read end is
//! already closed, `optctl` still exits with its own code (2 for bad input, 0 for a good
//! run), not with 101 from a panic in `eprintln!` / `println!`.
//!
//! The input file is a named pipe (FIFO), so that the binary blocks on reading it until
//! the test has closed the read end of the output pipe: the order of events is fixed,
//! not a race.
#![cfg(unix)]

mod common;

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::Stdio;

use common::{command, repo};

/// Which output stream of the child is a pipe with a closed read end.
#[derive(Clone, Copy, Debug)]
enum Closed {
    Stdout,
    Stderr,
}

/// A fresh FIFO `name` in the scratch folder.
fn fifo(name: &str) -> PathBuf {
    let path = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_file(&path);
    let made = std::process::Command::new("mkfifo")
        .arg(&path)
        .status()
        .expect("run mkfifo");
    assert!(made.success(), "mkfifo {}", path.display());
    path
}

/// Runs `optctl ARGS` where one argument is the FIFO `input`: closes the read end of the
/// `closed` stream, then feeds `text` through the FIFO; returns the exit code.
fn run_closed(args: &[&str], input: &Path, text: &str, closed: Closed) -> Option<i32> {
    let mut cmd = command();
    cmd.args(args).stdin(Stdio::null());
    match closed {
        Closed::Stdout => cmd.stdout(Stdio::piped()).stderr(Stdio::null()),
        Closed::Stderr => cmd.stdout(Stdio::null()).stderr(Stdio::piped()),
    };
    let mut child = cmd.spawn().expect("spawn optctl");
    // Close the read end before the child can write: it is blocked opening the FIFO.
    drop(child.stdout.take());
    drop(child.stderr.take());
    // Opening the FIFO for writing waits for the child to open it for reading.
    let mut w = std::fs::OpenOptions::new()
        .write(true)
        .open(input)
        .expect("open the FIFO");
    w.write_all(text.as_bytes()).expect("write the FIFO");
    drop(w);
    child.wait().expect("wait for optctl").code()
}

#[test]
fn bad_input_with_stderr_closed_exits_2() {
    let urdf = repo("fixtures/ur5_robot.urdf");
    let states = fifo("closed_stderr_states.json");
    let args = [
        "dynamics",
        urdf.to_str().unwrap(),
        "--states",
        states.to_str().unwrap(),
    ];
    let code = run_closed(&args, &states, "{not json", Closed::Stderr);
    assert_eq!(code, Some(2));
}

#[test]
fn good_runs_with_stdout_closed_exit_0() {
    let weights = fifo("closed_stdout_weights.toml");
    let paper = std::fs::read_to_string(repo("fixtures/synth/paper.toml")).unwrap();
    for json in [false, true] {
        let mut args = vec!["synth", weights.to_str().unwrap()];
        if json {
            args.push("--json");
        }
        let code = run_closed(&args, &weights, &paper, Closed::Stdout);
        assert_eq!(code, Some(0), "synth (json {json})");
    }
    let urdf = repo("fixtures/paper_two_link.urdf");
    let states = fifo("closed_stdout_states.json");
    let args = [
        "dynamics",
        urdf.to_str().unwrap(),
        "--states",
        states.to_str().unwrap(),
    ];
    let text = r#"{"samples": [{"q": [0.1, 0.2]}]}"#;
    assert_eq!(run_closed(&args, &states, text, Closed::Stdout), Some(0));
}
