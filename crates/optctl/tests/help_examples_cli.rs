//! Every `--help` carries an example: `optctl --help`, each subcommand it lists (found from
//! its "Commands:" section, so a new subcommand is covered without editing this test) and
//! `sweep merge`.

mod common;

use common::{optctl, stdout};

/// The subcommand names in the "Commands:" section of `optctl --help` (without `help`).
fn subcommands() -> Vec<String> {
    let o = optctl(&["--help"]);
    assert!(o.status.success(), "{o:?}");
    let text = stdout(&o);
    let start = text.find("Commands:").expect("Commands: section");
    text[start..]
        .lines()
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next())
        .filter(|name| *name != "help")
        .map(String::from)
        .collect()
}

fn assert_example(args: &[&str]) {
    let o = optctl(args);
    assert!(o.status.success(), "{args:?}: {o:?}");
    let help = stdout(&o);
    let at = help
        .find("Example")
        .unwrap_or_else(|| panic!("{args:?}: no example in\n{help}"));
    // The example names the command it documents.
    let line = format!("optctl {}", args[..args.len() - 1].join(" "));
    assert!(
        help[at..].contains(line.trim()),
        "{args:?}: {}",
        &help[at..]
    );
}

#[test]
fn every_help_has_an_example() {
    let subs = subcommands();
    for expected in ["simulate", "docs", "info", "scenario", "design", "sweep"] {
        assert!(
            subs.iter().any(|s| s == expected),
            "{expected} missing from {subs:?}"
        );
    }
    assert_example(&["--help"]);
    for sub in &subs {
        assert_example(&[sub, "--help"]);
        // -h (short help) shows it too.
        assert_example(&[sub, "-h"]);
    }
    assert_example(&["sweep", "merge", "--help"]);
}
