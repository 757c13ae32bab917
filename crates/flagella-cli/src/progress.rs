//! Progress bars (indicatif): drawn on stderr when it is a terminal, silent otherwise (so
//! cluster logs stay clean).

use indicatif::{ProgressBar, ProgressStyle};

/// A bar for `total` steps with a message.
pub fn bar(total: u64, message: &str) -> ProgressBar {
    let bar = ProgressBar::new(total);
    bar.set_style(
        ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} ({eta})")
            .expect("valid template")
            .progress_chars("=> "),
    );
    bar.set_message(message.to_string());
    bar
}
