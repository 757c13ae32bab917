//! Progress on stderr. On a terminal: a bar (indicatif). Off a terminal (a log file, a SLURM
//! job's output): plain lines, one each time the work passes another tenth of its length or
//! [`LINE_INTERVAL`] has gone by since the last line, so that a log shows how far a run is
//! without the bar's control characters; stdout is never touched (it may carry `--json`).

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// The longest time between two plain progress lines while the work advances.
pub const LINE_INTERVAL: Duration = Duration::from_secs(30);

/// A progress indicator: a bar on a terminal, plain lines otherwise.
pub struct Progress {
    bar: ProgressBar,
    lines: Option<Mutex<Lines>>,
}

/// The state of the plain-line printer.
#[derive(Debug)]
struct Lines {
    message: String,
    total: u64,
    position: u64,
    /// The tenths (0..=10) already reported.
    tenth: u64,
    start: Instant,
    last: Instant,
}

impl Lines {
    /// Moves to `position`; the line to print, if this step passes another tenth or the last
    /// line is older than `interval`.
    fn advance(&mut self, position: u64, now: Instant, interval: Duration) -> Option<String> {
        if position == self.position {
            return None;
        }
        self.position = position;
        let tenth = (10 * self.position).checked_div(self.total).unwrap_or(10).min(10);
        let due = now.duration_since(self.last) >= interval;
        if tenth <= self.tenth && !due {
            return None;
        }
        self.tenth = self.tenth.max(tenth);
        self.last = now;
        Some(self.line(now))
    }

    fn line(&self, now: Instant) -> String {
        let percent = if self.total == 0 {
            100.0
        } else {
            100.0 * self.position as f64 / self.total as f64
        };
        format!(
            "{}: {}/{} ({percent:.0} %), {:.1} s elapsed",
            self.message,
            self.position,
            self.total,
            now.duration_since(self.start).as_secs_f64()
        )
    }
}

/// A progress indicator for `total` steps named by `message`.
pub fn bar(total: u64, message: &str) -> Progress {
    Progress::new(total, message, std::io::stderr().is_terminal())
}

impl Progress {
    fn new(total: u64, message: &str, terminal: bool) -> Self {
        let bar = if terminal {
            ProgressBar::new(total)
        } else {
            ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::hidden())
        };
        bar.set_style(
            ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} ({eta})")
                .expect("valid template")
                .progress_chars("=> "),
        );
        bar.set_message(message.to_string());
        let now = Instant::now();
        let lines = (!terminal).then(|| {
            Mutex::new(Lines {
                message: message.to_string(),
                total,
                position: 0,
                tenth: 0,
                start: now,
                last: now,
            })
        });
        Progress { bar, lines }
    }

    fn with_lines(&self, f: impl FnOnce(&mut Lines) -> Option<String>) {
        if let Some(lines) = &self.lines {
            let mut lines = lines.lock().unwrap_or_else(|e| e.into_inner());
            if let Some(line) = f(&mut lines) {
                eprintln!("{line}");
            }
        }
    }

    /// Sets the number of finished steps.
    pub fn set_position(&self, position: u64) {
        self.bar.set_position(position);
        self.with_lines(|l| l.advance(position, Instant::now(), LINE_INTERVAL));
    }

    /// Starts a new stage of `total` steps named `message`, none done yet (a plain line says
    /// so); nothing changes if that stage is already the current one (callers on several
    /// threads may announce it more than once).
    pub fn restart(&self, total: u64, message: &str) {
        if self.bar.length() == Some(total) && self.bar.message() == message {
            return;
        }
        self.bar.set_length(total);
        self.bar.set_position(0);
        self.bar.set_message(message.to_string());
        self.with_lines(|l| {
            l.message = message.to_string();
            l.total = total;
            l.position = 0;
            l.tenth = 0;
            Some(format!("{message}: {total} to do"))
        });
    }

    /// Removes the bar (a terminal) when the work is done.
    pub fn finish_and_clear(&self) {
        self.bar.finish_and_clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lines(total: u64) -> Lines {
        let now = Instant::now();
        Lines {
            message: "run".into(),
            total,
            position: 0,
            tenth: 0,
            start: now,
            last: now,
        }
    }

    #[test]
    fn plain_lines_come_at_every_tenth_and_after_the_interval() {
        let mut l = lines(1000);
        let t0 = l.start;
        let hour = Duration::from_secs(3600);
        let printed: Vec<u64> = (1..=1000).filter(|n| l.advance(*n, t0, hour).is_some()).collect();
        assert_eq!(printed, (1..=10).map(|k| 100 * k).collect::<Vec<_>>());
        // A slow stretch inside one tenth still reports once the interval has passed.
        let mut l = lines(1000);
        let t0 = l.start;
        assert!(l.advance(1, t0, hour).is_none());
        let later = t0 + LINE_INTERVAL;
        let line = l.advance(2, later, LINE_INTERVAL).unwrap();
        assert_eq!(line, "run: 2/1000 (0 %), 30.0 s elapsed");
        assert!(l.advance(3, later, LINE_INTERVAL).is_none());
    }
}
