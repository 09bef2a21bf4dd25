//! One build of the library for the Rust tests and the Python package: `python/` must resolve
//! the library's dependencies with the features that `cargo test --workspace` resolves them
//! with (scripts/test.sh runs that, then `pip install ./python`), or its build compiles the
//! library a second time (five minutes of CI on two cores). A dev-dependency that turns on
//! features of a crate the library shares breaks this (the `zip` crate did); this test names
//! the crates whose features differ. Crates that only the tests use do not matter.

use std::collections::BTreeMap;
use std::process::Command;

/// The crates of a resolution and their features, as `cargo tree` prints them.
fn resolved(selection: &[&str], edges: &str) -> BTreeMap<String, String> {
    let out = Command::new(env!("CARGO"))
        .args(["tree", "--locked", "--offline", "--prefix", "none", "--format", "{p}|{f}", "--edges", edges])
        .args(selection)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(out.status.success(), "cargo tree: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .filter_map(|l| l.trim_end_matches(" (*)").split_once('|'))
        .map(|(package, features)| (package.to_string(), features.trim().to_string()))
        .collect()
}

#[test]
fn the_python_package_resolves_the_features_of_the_workspace_build() {
    let workspace = resolved(&["--workspace"], "normal,build,dev");
    let package = resolved(&["--package", "swingtwist-python"], "normal,build");
    assert!(package.len() > 50, "the package's resolution: {package:?}");
    let differ: Vec<String> = package
        .iter()
        .filter(|(name, features)| workspace.get(*name) != Some(features))
        .map(|(name, features)| {
            format!("{name}: [{features}] for the package, {:?} for the workspace", workspace.get(name))
        })
        .collect();
    assert!(
        differ.is_empty(),
        "features differ between `cargo test --workspace` and the Python package's build:\n{}",
        differ.join("\n")
    );
}
