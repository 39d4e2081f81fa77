//! `--out` naming an existing regular file is misuse: exit 2 before any work, with a
//! message naming the path, for `simulate` and `sweep`; the file is left as it was.

mod common;

use common::{optctl, repo, scratch, stderr};

fn assert_refused(args: &[&str], file: &std::path::Path) {
    let o = optctl(args);
    assert_eq!(o.status.code(), Some(2), "{o:?}");
    let err = stderr(&o);
    assert!(err.contains(&file.display().to_string()), "{err}");
    assert!(err.contains("existing file"), "{err}");
    assert_eq!(std::fs::read_to_string(file).unwrap(), "keep me\n");
}

#[test]
fn simulate_out_naming_a_file_exits_2() {
    let file = scratch("out-is-a-file.txt", "keep me\n");
    assert_refused(
        &["simulate", "--out", file.to_str().unwrap(), "--quiet"],
        &file,
    );
}

#[test]
fn sweep_out_naming_a_file_exits_2() {
    let file = scratch("sweep-out-is-a-file.txt", "keep me\n");
    let sweep = repo("fixtures/sweeps/two-link-lhs.toml");
    assert_refused(
        &[
            "sweep",
            sweep.to_str().unwrap(),
            "--out",
            file.to_str().unwrap(),
            "--quiet",
        ],
        &file,
    );
}
