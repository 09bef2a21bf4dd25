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
    // scripts/test.sh builds the package with the tests' hooks (MATURIN_PEP517_ARGS).
    let package = resolved(&["--package", "swingtwist-python", "--features", "test-hooks"], "normal,build");
    assert!(package.len() > 50, "the package's resolution: {package:?}");
    let differ: Vec<String> = package
        .iter()
        // The package's own crate is compiled for the wheel either way; the library under it
        // is what must not be compiled twice.
        .filter(|(name, _)| !name.starts_with("swingtwist-python "))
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

#[test]
fn the_binary_and_a_library_users_build_have_no_test_hooks() {
    for package in ["swingtwist-cli", "swingtwist", "swingtwist-python"] {
        let resolution = resolved(&["--package", package], "normal,build");
        let hooked: Vec<&String> =
            resolution.iter().filter(|(_, features)| features.contains("test-hooks")).map(|(name, _)| name).collect();
        assert!(hooked.is_empty(), "{package}'s own build turns on test-hooks in {hooked:?}");
        assert!(resolution.keys().any(|name| name.starts_with("swingtwist-devices")), "{package}: {resolution:?}");
    }
    let tests = resolved(&["--workspace"], "normal,build,dev");
    assert!(
        tests.iter().any(|(name, features)| name.starts_with("swingtwist-devices") && features.contains("test-hooks")),
        "the tests' build lacks the hooks they use: {tests:?}"
    );
}
