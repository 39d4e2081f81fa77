//! Snapshot tests of the paper's example (rounded; see xtask/src/snapshots.rs):
//! `cargo insta test -p xtask --review` to update after an intended change.

use xtask::{claims, runs, snapshots};

#[test]
fn paper_example_snapshots() {
    let runs = runs::run_all().expect("the paper's example runs");
    let claims = claims::check(&runs);
    for (name, text) in snapshots::all(&runs, &claims) {
        insta::assert_snapshot!(name, text);
    }
    // Every implementation check holds.
    let failed: Vec<_> = claims
        .iter()
        .filter(|c| c.must_hold && !c.holds)
        .map(|c| (&c.id, &c.measured))
        .collect();
    assert!(failed.is_empty(), "{failed:?}");
}
