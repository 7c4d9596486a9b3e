//! The clock that times solves: the CPU's time-stamp counter where the kernel itself keeps
//! time with it, otherwise `std::time::Instant`.
//!
//! A run reads the clock about twice per solve (between consecutive methods, and around each
//! shared sub-result), some 20 million times on the paper's grid. `Instant::now` costs about
//! 29 ns on the machines this was measured on (the kernel's ordered counter read, its sequence
//! lock and its scaling), a raw `rdtsc` about 11 ns; that difference was about 5 % of a run's
//! CPU time.
//!
//! The counter is used only when it is a wall clock: on x86-64 Linux whose current clocksource
//! is `tsc` (the kernel switches away from it when the counter is not invariant or not
//! synchronized across CPUs), and unless [`CLOCK_ENV`] says `system`. Its rate is calibrated
//! once per process against `Instant`, over at least 2 ms between two bracketed readings (each
//! the tightest of eight; both brackets together within 0.05 % of the interval, else the
//! system clock is used), so a converted duration is within 0.05 % of the system clock's. The read is not
//! serializing: it may move by a few dozen instructions against the code around it, so one
//! solve's time can shift by a few nanoseconds to its neighbour, while consecutive laps still
//! add up to the total.

use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// A reading of the clock, only meaningful against another reading of the same process.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub struct Tick(u64);

/// Where readings come from.
#[derive(Debug, Clone, Copy)]
enum Source {
    /// The time-stamp counter; nanoseconds are `ticks · ns_per_tick_q32 / 2³²`.
    Counter { ns_per_tick_q32: u64 },
    /// Nanoseconds since `origin`, from the system's monotonic clock.
    System { origin: Instant },
}

static SOURCE: OnceLock<Source> = OnceLock::new();

#[inline]
fn source() -> Source {
    *SOURCE.get_or_init(detect)
}

/// Reads the clock.
#[inline]
pub fn now() -> Tick {
    match source() {
        Source::Counter { .. } => Tick(counter()),
        Source::System { origin } => Tick(origin.elapsed().as_nanos() as u64),
    }
}

impl Tick {
    /// Nanoseconds from `earlier` to this reading (0 if `earlier` is later).
    #[inline]
    pub fn nanos_since(self, earlier: Tick) -> u64 {
        let delta = self.0.saturating_sub(earlier.0);
        match source() {
            Source::Counter { ns_per_tick_q32 } => {
                ((u128::from(delta) * u128::from(ns_per_tick_q32)) >> 32) as u64
            }
            Source::System { .. } => delta,
        }
    }

    /// Nanoseconds from this reading to now.
    #[inline]
    pub fn elapsed_ns(self) -> u64 {
        now().nanos_since(self)
    }
}

/// The environment variable that, set to `system`, makes every reading come from `Instant`
/// (for a machine whose counter one does not trust).
pub const CLOCK_ENV: &str = "CABLEBENCH_CLOCK";

/// The counter when it is a usable wall clock, calibrated; otherwise the system clock.
fn detect() -> Source {
    let system = Source::System {
        origin: Instant::now(),
    };
    let forced = std::env::var(CLOCK_ENV).is_ok_and(|v| v == "system");
    if forced || !kernel_keeps_time_with_counter() {
        return system;
    }
    match calibrate() {
        Some(ns_per_tick_q32) => Source::Counter { ns_per_tick_q32 },
        None => system,
    }
}

/// Whether the kernel's current clocksource is the time-stamp counter.
fn kernel_keeps_time_with_counter() -> bool {
    if !cfg!(all(target_arch = "x86_64", target_os = "linux")) {
        return false;
    }
    std::fs::read_to_string("/sys/devices/system/clocksource/clocksource0/current_clocksource")
        .is_ok_and(|s| s.trim() == "tsc")
}

/// A counter reading bracketed by two system-clock readings: the instant it stands for (the
/// middle) and the bracket's width.
fn bracketed() -> (Instant, u64, Duration) {
    let before = Instant::now();
    let ticks = counter();
    let after = Instant::now();
    let width = after - before;
    (before + width / 2, ticks, width)
}

/// The tightest of eight bracketed readings: always eight, so that the calibration is the same
/// instructions on every run (the performance gate counts them under valgrind).
fn tightest() -> (Instant, u64, Duration) {
    (0..8)
        .map(|_| bracketed())
        .min_by_key(|&(_, _, width)| width)
        .expect("eight readings")
}

/// Nanoseconds per tick × 2³², from two tight readings at least 2 ms apart (a sleep, not a
/// spin: the core is left to others; longer when the clock itself is slow to read, as under
/// valgrind), accepted only when the two brackets are within 0.05 % of the interval; `None`
/// otherwise or when the rate is implausible (below 100 MHz or above 100 GHz).
fn calibrate() -> Option<u64> {
    let (t0, c0, w0) = tightest();
    std::thread::sleep((w0 * 4000).clamp(Duration::from_millis(2), Duration::from_millis(100)));
    let (t1, c1, w1) = tightest();
    let interval = t1 - t0;
    if (w0 + w1) * 2000 > interval {
        return None;
    }
    let ns_per_tick = interval.as_nanos() as f64 / c1.checked_sub(c0)? as f64;
    (0.01..10.0)
        .contains(&ns_per_tick)
        .then(|| (ns_per_tick * 4_294_967_296.0).round() as u64)
}

/// The time-stamp counter.
#[cfg(target_arch = "x86_64")]
#[inline]
#[allow(unsafe_code)]
fn counter() -> u64 {
    // SAFETY: `rdtsc` reads a register; every x86-64 CPU has it, and it is used only where the
    // kernel keeps time with it.
    unsafe { core::arch::x86_64::_rdtsc() }
}

/// Never read: the counter is used on x86-64 only.
#[cfg(not(target_arch = "x86_64"))]
#[inline]
fn counter() -> u64 {
    0
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A spin of 20 ms measured by this clock and by `Instant` around it: within 1 % (the
    /// calibration's error is at most 0.05 %; the rest is the two clocks' reading costs and a
    /// preemption between them).
    #[test]
    fn a_duration_agrees_with_the_system_clock() {
        for _ in 0..3 {
            let (start, instant) = (now(), Instant::now());
            while instant.elapsed() < Duration::from_millis(20) {
                std::hint::spin_loop();
            }
            let (ours, system) = (start.elapsed_ns(), instant.elapsed().as_nanos() as f64);
            let ratio = ours as f64 / system;
            if (0.99..1.01).contains(&ratio) {
                return;
            }
        }
        panic!("three 20 ms spins disagreed with the system clock by more than 1 %");
    }

    /// A reading before an earlier one (another CPU's counter a little behind) is no time,
    /// never a wrapped-around duration.
    #[test]
    fn a_later_reading_first_is_no_time() {
        let (earlier, later) = (now(), now());
        assert_eq!(Tick(5).nanos_since(Tick(10)), 0);
        assert_eq!(earlier.nanos_since(later.max(earlier)), 0);
        assert!(later.max(earlier).nanos_since(earlier) < 1_000_000_000);
    }

    /// Where the machine allows it (and the environment does not say otherwise), the counter
    /// is what is used.
    #[test]
    fn the_counter_is_used_where_the_kernel_keeps_time_with_it() {
        let forced = std::env::var(CLOCK_ENV).is_ok_and(|v| v == "system");
        let uses_counter = matches!(source(), Source::Counter { .. });
        assert_eq!(uses_counter, !forced && kernel_keeps_time_with_counter());
    }
}
