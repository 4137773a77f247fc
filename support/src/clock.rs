//! The on-CPU clock of the benchmarks and `kdrt profile`: on a machine shared with other work,
//! wall time less the time the thread waited for a CPU.

use std::time::{Duration, Instant};

/// Runs `work`; returns its result, its wall time and its on-CPU time: the wall time less
/// the time this thread waited for a CPU while runnable (the run delay of Linux's
/// `/proc/thread-self/schedstat`; `None` elsewhere), the steadier clock on a machine shared
/// with other work. The run delay is brought up to date at every switch, where the same file's
/// running time only moves at scheduler ticks (4 ms on the 2-core test machine, too coarse for a
/// 100 ms pass).
pub fn timed_on_cpu<T>(work: impl FnOnce() -> T) -> (T, Duration, Option<Duration>) {
    let waited_before = run_delay_nanos();
    let start = Instant::now();
    let result = work();
    let wall = start.elapsed();
    let waited =
        run_delay_nanos().zip(waited_before).map(|(end, start)| Duration::from_nanos(end.saturating_sub(start)));
    (result, wall, waited.map(|w| wall.saturating_sub(w)))
}

/// Nanoseconds this thread has spent runnable but waiting for a CPU (the second field of
/// `/proc/thread-self/schedstat`), or `None` where the system does not say.
pub fn run_delay_nanos() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    text.split_whitespace().nth(1)?.parse().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_on_cpu_time_is_never_more_than_the_wall_time() {
        let (sum, wall, on_cpu) = timed_on_cpu(|| (0..100_000u64).map(std::hint::black_box).sum::<u64>());
        assert_eq!(sum, 4_999_950_000);
        assert!(wall > Duration::ZERO);
        if let Some(on_cpu) = on_cpu {
            assert!(on_cpu <= wall, "{on_cpu:?} > {wall:?}");
        }
        assert_eq!(on_cpu.is_some(), run_delay_nanos().is_some());
    }
}
