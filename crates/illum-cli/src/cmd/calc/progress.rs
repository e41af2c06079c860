//! The progress bar on stderr: an [`illum::calc::Progress`] drawn by indicatif.

use illum::calc::Progress;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// A run that takes longer than this shows the bar (a shorter one shows none).
const SHOW_AFTER: Duration = Duration::from_secs(1);

/// A bar shown on stderr once the run has taken [`SHOW_AFTER`], when stderr is a terminal
/// and `--quiet` is not given; it then redraws (spinner, elapsed time) even while a stage
/// reports no ticks. Warnings are printed above it as they come.
pub struct Bar {
    bar: ProgressBar,
    shown: Arc<AtomicBool>,
    done: Arc<AtomicBool>,
}

impl Bar {
    /// A bar, drawn only if not `quiet` and stderr is a terminal.
    pub fn new(quiet: bool) -> Bar {
        Bar::after(!quiet && std::io::stderr().is_terminal(), SHOW_AFTER)
    }

    /// A bar that appears `delay` after it is made, if `enabled`, unless finished before.
    fn after(enabled: bool, delay: Duration) -> Bar {
        let bar = ProgressBar::with_draw_target(Some(0), ProgressDrawTarget::hidden());
        bar.set_style(
            ProgressStyle::with_template(
                "{spinner} {msg} [{bar:40}] {percent:>3} %, {elapsed} elapsed, {eta} left",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
        );
        let b = Bar {
            bar,
            shown: Arc::new(AtomicBool::new(false)),
            done: Arc::new(AtomicBool::new(false)),
        };
        if enabled {
            let (bar, shown, done) = (b.bar.clone(), b.shown.clone(), b.done.clone());
            let start = Instant::now();
            // A timer: the calculation itself never waits for it.
            let _ = std::thread::Builder::new()
                .name("illum-progress".into())
                .spawn(move || {
                    while start.elapsed() < delay {
                        if done.load(Ordering::Relaxed) {
                            return;
                        }
                        std::thread::sleep(Duration::from_millis(20).min(delay));
                    }
                    if !done.load(Ordering::Relaxed) && !shown.swap(true, Ordering::Relaxed) {
                        bar.set_draw_target(ProgressDrawTarget::stderr());
                        bar.enable_steady_tick(Duration::from_millis(200));
                    }
                });
        }
        b
    }

    /// Removes the bar (and keeps a bar not yet shown from appearing).
    pub fn finish(&self) {
        self.done.store(true, Ordering::Relaxed);
        self.bar.finish_and_clear();
    }
}

impl Progress for Bar {
    fn add_work(&self, units: u64) {
        self.bar.inc_length(units);
    }

    fn stage(&self, name: &str) {
        self.bar
            .set_message(illum::io::printable(name).into_owned());
    }

    fn tick(&self, units: u64) {
        self.bar.inc(units);
    }

    fn warning(&self, message: &str) {
        self.bar
            .suspend(|| stderr_line!("illum: warning: {}", illum::io::printable(message)));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bar appears for a run longer than its delay, whatever its amount of work (it
    /// waited for 10 000 units before, so a slow interreflection of a few patches showed
    /// none), and never for a run finished sooner.
    #[test]
    fn the_bar_appears_for_long_runs_only() {
        let long = Bar::after(true, Duration::from_millis(50));
        long.add_work(3);
        let t = Instant::now();
        while !long.shown.load(Ordering::Relaxed) && t.elapsed() < Duration::from_secs(30) {
            std::thread::sleep(Duration::from_millis(10));
        }
        assert!(long.shown.load(Ordering::Relaxed));
        long.finish();
        let short = Bar::after(true, Duration::from_millis(200));
        short.finish();
        std::thread::sleep(Duration::from_millis(400));
        assert!(!short.shown.load(Ordering::Relaxed));
        let quiet = Bar::after(false, Duration::ZERO);
        std::thread::sleep(Duration::from_millis(50));
        assert!(!quiet.shown.load(Ordering::Relaxed));
    }
}
