//! Progress of a run on stderr: a progress bar (indicatif) when stderr is a terminal, and a
//! plain line every [`PLAIN_INTERVAL`] otherwise (Slurm logs, CI), so a long run is never
//! silent. Workers only bump an atomic counter; one thread draws, so the cost per pose is one
//! relaxed atomic add.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// How often a plain progress line is printed off a terminal: often enough to show a job is
/// alive, rarely enough that a long log stays readable.
pub const PLAIN_INTERVAL: Duration = Duration::from_secs(10);

/// How often the terminal bar is redrawn.
const BAR_INTERVAL: Duration = Duration::from_millis(100);

pub(crate) struct Progress {
    done: Arc<AtomicUsize>,
    stop: Arc<AtomicBool>,
    handle: Option<JoinHandle<()>>,
}

/// `1,234,567`: an integer with thousands separators.
pub fn grouped(n: usize) -> String {
    let digits = n.to_string();
    let mut out = String::with_capacity(digits.len() + digits.len() / 3);
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// One plain progress line: share done, counts, rate and the time left at that rate.
pub(crate) fn plain_line(done: usize, total: usize, elapsed: Duration) -> String {
    let secs = elapsed.as_secs_f64().max(1e-9);
    let rate = done as f64 / secs;
    let percent = if total == 0 {
        100.0
    } else {
        100.0 * done as f64 / total as f64
    };
    let left = if rate > 0.0 {
        format!(
            ", about {:.0} s left",
            (total.saturating_sub(done)) as f64 / rate
        )
    } else {
        String::new()
    };
    format!(
        "run: {percent:.0} % ({} of {} poses) after {:.0} s, {:.0} poses/s{left}",
        grouped(done),
        grouped(total),
        secs,
        rate
    )
}

impl Progress {
    /// Starts reporting progress over `total` poses, unless `wanted` is false.
    pub(crate) fn start(total: usize, wanted: bool) -> Progress {
        let done = Arc::new(AtomicUsize::new(0));
        let stop = Arc::new(AtomicBool::new(false));
        let handle = wanted.then(|| {
            let (done, stop) = (done.clone(), stop.clone());
            let terminal = std::io::stderr().is_terminal();
            std::thread::spawn(move || {
                if terminal {
                    draw_bar(total, &done, &stop)
                } else {
                    print_lines(total, &done, &stop)
                }
            })
        });
        Progress { done, stop, handle }
    }

    /// One more pose done.
    pub(crate) fn tick(&self) {
        self.done.fetch_add(1, Ordering::Relaxed);
    }

    /// Stops reporting (the bar is cleared); dropping does the same.
    pub(crate) fn finish(self) {
        drop(self);
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        // Also when a run stops early (an error, an interrupt): the drawing thread stops.
        self.stop.store(true, Ordering::Relaxed);
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
    }
}

fn draw_bar(total: usize, done: &AtomicUsize, stop: &AtomicBool) {
    let bar = ProgressBar::with_draw_target(Some(total as u64), ProgressDrawTarget::stderr());
    let style = ProgressStyle::with_template(
        "{bar:40.cyan/blue} {percent:>3}% {human_pos}/{human_len} poses · {per_sec} · ETA {eta}",
    )
    .unwrap_or_else(|_| ProgressStyle::default_bar());
    bar.set_style(style);
    while !stop.load(Ordering::Relaxed) {
        bar.set_position(done.load(Ordering::Relaxed) as u64);
        std::thread::sleep(BAR_INTERVAL);
    }
    bar.finish_and_clear();
}

fn print_lines(total: usize, done: &AtomicUsize, stop: &AtomicBool) {
    let t0 = Instant::now();
    let mut next = PLAIN_INTERVAL;
    while !stop.load(Ordering::Relaxed) {
        std::thread::sleep(Duration::from_millis(100));
        let elapsed = t0.elapsed();
        if elapsed >= next {
            eprintln!(
                "{}",
                plain_line(done.load(Ordering::Relaxed), total, elapsed)
            );
            next += PLAIN_INTERVAL;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_lines_state_share_counts_rate_and_time_left() {
        assert_eq!(grouped(0), "0");
        assert_eq!(grouped(999), "999");
        assert_eq!(grouped(1000), "1,000");
        assert_eq!(grouped(9_221_310), "9,221,310");
        let line = plain_line(2_500_000, 10_000_000, Duration::from_secs(10));
        assert_eq!(
            line,
            "run: 25 % (2,500,000 of 10,000,000 poses) after 10 s, 250000 poses/s, about 30 s left"
        );
        assert!(plain_line(0, 10, Duration::from_secs(10)).ends_with("0 poses/s"));
    }
}
