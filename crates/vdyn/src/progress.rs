//! The study's progress bar on stderr (hidden when stderr is not a terminal).

use std::sync::Mutex;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use vdyn_study::{
    budget::{Estimate, ANNOUNCE_S},
    engine::Progress,
    ScenarioKey,
};

/// An indicatif bar over the scenarios; failures are printed above it as they happen.
pub struct Bar {
    bar: Mutex<Option<ProgressBar>>,
    enabled: bool,
}

impl Bar {
    /// A bar, or a silent observer when `enabled` is false.
    pub fn new(enabled: bool) -> Self {
        Bar {
            bar: Mutex::new(None),
            enabled,
        }
    }

    /// Remove the bar from the terminal.
    pub fn finish(&self) {
        if let Some(b) = self.lock().take() {
            b.finish_and_clear();
        }
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Option<ProgressBar>> {
        self.bar
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
    }
}

impl Progress for Bar {
    fn estimated(&self, e: &Estimate) {
        if e.wall_s > ANNOUNCE_S {
            eprintln!("estimated: {e}");
        }
    }

    fn start(&self, total: usize, done: usize) {
        let target = if self.enabled {
            ProgressDrawTarget::stderr()
        } else {
            ProgressDrawTarget::hidden()
        };
        let b = ProgressBar::with_draw_target(Some(total as u64), target);
        let style = ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {bar:40} {pos}/{len} scenarios, eta {eta} {msg}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar());
        b.set_style(style);
        b.set_position(done as u64);
        *self.lock() = Some(b);
    }

    fn finished(&self, key: &ScenarioKey, error: Option<&str>) {
        if let Some(b) = self.lock().as_ref() {
            if let Some(e) = error {
                b.println(format!("failed: {key}: {e}"));
            }
            b.inc(1);
        }
    }
}
