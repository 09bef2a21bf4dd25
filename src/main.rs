//! The `swingtwist` command line (src/cli/).

mod cli;

use clap::Parser;

/// Exit status of a run stopped by SIGINT, SIGTERM or SIGHUP (128 + SIGINT's number, as shells
/// report an interrupt).
const INTERRUPTED: i32 = 130;

fn main() {
    // A closed pipe on standard output (`swingtwist twist-map | head`) ends the run quietly, as
    // it does other command-line tools, instead of a panic in println!.
    #[cfg(unix)]
    // SAFETY: restoring a signal's default disposition at start-up, before any thread exists.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    #[cfg(unix)]
    private_runtime_dir();
    // On a signal, remove the outputs begun (an existing file at an output path is untouched
    // until the rename that completes it) and say so.
    let handler = ctrlc::set_handler(|| {
        let unwritten: Vec<String> =
            swingtwist::io::remove_partial_outputs().iter().map(|p| p.display().to_string()).collect();
        match unwritten.len() {
            0 => eprintln!("error: interrupted by a signal"),
            _ => eprintln!(
                "error: interrupted by a signal; {} not written (partial output removed; a file already there is unchanged)",
                unwritten.join(", ")
            ),
        }
        std::process::exit(INTERRUPTED);
    });
    if let Err(e) = handler {
        eprintln!("warning: interrupts will not clean up partial outputs: {e}");
    }
    // Every user error exits with status 1, a bad argument too (clap's own would be 2);
    // --help and --version exit 0.
    let cli = match cli::args::Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => e.exit(),
        Err(e) => {
            let _ = e.print();
            std::process::exit(1);
        }
    };
    if let Err(e) = cli::run(cli) {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}

/// Without `XDG_RUNTIME_DIR` (containers, CI, ssh sessions), the Vulkan drivers' Wayland
/// support prints "error: XDG_RUNTIME_DIR is invalid or not set in the environment." on every
/// run, which reads like a failure: point it at a private directory of our own first. Called
/// before any thread exists, as setting the environment requires.
#[cfg(unix)]
fn private_runtime_dir() {
    use std::os::unix::fs::{DirBuilderExt, MetadataExt, PermissionsExt};
    if std::env::var_os("XDG_RUNTIME_DIR").is_some_and(|d| std::path::Path::new(&d).is_dir()) {
        return;
    }
    // SAFETY: getuid has no preconditions.
    let uid = unsafe { libc::getuid() };
    let dir = std::env::temp_dir().join(format!("swingtwist-runtime-{uid}"));
    let _ = std::fs::DirBuilder::new().mode(0o700).create(&dir);
    // Only a directory that is ours and private (not one another user planted).
    let private = std::fs::symlink_metadata(&dir)
        .is_ok_and(|m| m.is_dir() && m.uid() == uid && m.permissions().mode() & 0o077 == 0);
    if private {
        // SAFETY: no other thread exists yet (see the caller).
        unsafe { std::env::set_var("XDG_RUNTIME_DIR", &dir) };
    }
}
