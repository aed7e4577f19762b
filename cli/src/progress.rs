//! Progress bars and spinners on stderr for the steps that can take more than a second
//! (derivation, model bounds and LMIs, simulation). Hidden when stderr is not a terminal, so
//! tests, pipes and CI logs stay clean.

use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::time::Duration;

/// A bar or spinner, or nothing when stderr is not a terminal.
pub struct Progress(Option<ProgressBar>);

fn visible() -> bool {
    std::io::stderr().is_terminal()
}

impl Progress {
    /// A spinner with a message, ticking on its own.
    pub fn spinner(message: impl Into<String>) -> Progress {
        if !visible() {
            return Progress(None);
        }
        let pb = ProgressBar::new_spinner();
        pb.set_style(
            ProgressStyle::with_template("{spinner} {msg} ({elapsed})")
                .unwrap_or_else(|_| ProgressStyle::default_spinner()),
        );
        pb.set_message(message.into());
        pb.enable_steady_tick(Duration::from_millis(100));
        Progress(Some(pb))
    }

    /// A bar over `len` steps.
    pub fn bar(len: u64, message: impl Into<String>) -> Progress {
        if !visible() {
            return Progress(None);
        }
        let pb = ProgressBar::new(len);
        pb.set_style(
            ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} ({elapsed}, eta {eta})")
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
        );
        pb.set_message(message.into());
        pb.enable_steady_tick(Duration::from_millis(200));
        Progress(Some(pb))
    }

    /// Replaces the message.
    pub fn message(&self, message: impl Into<String>) {
        if let Some(pb) = &self.0 {
            pb.set_message(message.into());
        }
    }

    /// Sets the position.
    pub fn set(&self, pos: u64) {
        if let Some(pb) = &self.0 {
            pb.set_position(pos);
        }
    }

    /// Runs `f` (e.g. printing a table row on stdout) with the bar hidden.
    pub fn suspend<R>(&self, f: impl FnOnce() -> R) -> R {
        match &self.0 {
            Some(pb) => pb.suspend(f),
            None => f(),
        }
    }

    /// Removes the bar.
    pub fn finish(&self) {
        if let Some(pb) = &self.0 {
            pb.finish_and_clear();
        }
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        self.finish();
    }
}
