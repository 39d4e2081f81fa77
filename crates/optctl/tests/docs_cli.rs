//! `optctl docs scenario` prints the scenario reference that travels with the binary, and
//! `simulate --help` points to it rather than to a repository file.

mod common;

use common::{optctl, repo, stdout};

/// The copy embedded in the crate (`crates/optctl/docs/scenario.md`) is byte for byte
/// `docs/scenario.md`: edit the latter, then copy it over.
#[test]
fn embedded_scenario_reference_matches_docs() {
    let docs = std::fs::read_to_string(repo("docs/scenario.md")).expect("docs/scenario.md");
    let embedded = std::fs::read_to_string(repo("crates/optctl/docs/scenario.md"))
        .expect("crates/optctl/docs/scenario.md");
    assert!(
        docs == embedded,
        "crates/optctl/docs/scenario.md differs from docs/scenario.md: \
         cp docs/scenario.md crates/optctl/docs/scenario.md"
    );
}

#[test]
fn docs_scenario_prints_the_reference() {
    let o = optctl(&["docs", "scenario"]);
    assert!(o.status.success(), "{o:?}");
    let docs = std::fs::read_to_string(repo("docs/scenario.md")).expect("docs/scenario.md");
    assert_eq!(stdout(&o), docs);
}

#[test]
fn simulate_help_points_to_docs_scenario() {
    let o = optctl(&["simulate", "--help"]);
    assert!(o.status.success(), "{o:?}");
    let help = stdout(&o);
    assert!(help.contains("optctl docs scenario"), "{help}");
    assert!(!help.contains("docs/scenario.md"), "{help}");
}
