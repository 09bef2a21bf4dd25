//! Progress on long runs: an indicatif bar with the rate and the time left, on stderr when it
//! is a terminal and once the run has taken a second; silent otherwise (pipes, logs, tests).

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Runs shorter than this show no bar.
const QUIET_FOR: Duration = Duration::from_secs(1);

/// A run's progress, advanced from any thread.
pub struct Progress {
    bar: ProgressBar,
    started: Instant,
    terminal: bool,
    shown: AtomicBool,
}

impl Progress {
    /// Progress over `total` items of `what` (a command's name).
    pub fn new(what: &'static str, total: u64) -> Progress {
        let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::hidden());
        let style =
            ProgressStyle::with_template("{prefix}: {wide_bar} {human_pos}/{human_len} ({per_sec}, {eta} left)")
                .expect("a valid template");
        bar.set_style(style);
        bar.set_prefix(what);
        Progress {
            bar,
            started: Instant::now(),
            terminal: std::io::stderr().is_terminal(),
            shown: AtomicBool::new(false),
        }
    }

    /// `items` more done.
    pub fn advance(&self, items: u64) {
        self.bar.inc(items);
        if self.terminal && !self.shown.load(Ordering::Relaxed) && self.started.elapsed() >= QUIET_FOR {
            self.shown.store(true, Ordering::Relaxed);
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
        }
    }
}

impl Drop for Progress {
    /// The bar leaves no line behind: the run's report follows on stdout.
    fn drop(&mut self) {
        self.bar.finish_and_clear();
    }
}
