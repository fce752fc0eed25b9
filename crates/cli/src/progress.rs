//! A progress bar on standard error for long phases; silent when stderr is not a terminal.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// A progress bar that only shows for work of at least [`Progress::MIN_ITEMS`] items.
pub struct Progress {
    bar: ProgressBar,
}

impl Progress {
    /// Below this many items a phase is too quick for a bar.
    pub const MIN_ITEMS: u64 = 200_000;

    /// A bar over `total` items, labelled `what`.
    #[must_use]
    pub fn new(total: u64, what: &str) -> Self {
        let bar = if total >= Self::MIN_ITEMS {
            ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr())
        } else {
            ProgressBar::hidden()
        };
        if let Ok(style) = ProgressStyle::with_template("{msg:>16} [{bar:40}] {pos}/{len} ({eta})")
        {
            bar.set_style(style.progress_chars("=> "));
        }
        bar.set_message(what.to_string());
        Progress { bar }
    }

    /// Sets the number of items done.
    pub fn set(&self, done: u64) {
        self.bar.set_position(done);
    }

    /// Removes the bar.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
