//! Optional per-thread counters of traversal steps and triangle tests (the paper's `Nt` and
//! `Nx`), for calibrating the cost model. Compiled in with the cargo feature `counters`;
//! without it every function here is empty and inlined away, so tracing pays nothing.

/// Counts gathered on one thread since the last [`take`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counts {
    /// Nodes visited, interior and leaf.
    pub traversal_steps: u64,
    /// Ray/triangle tests.
    pub triangle_tests: u64,
}

#[cfg(feature = "counters")]
mod enabled {
    use super::Counts;
    use std::cell::Cell;

    thread_local! {
        static COUNTS: Cell<Counts> = const { Cell::new(Counts { traversal_steps: 0, triangle_tests: 0 }) };
    }

    #[inline(always)]
    pub fn record_step() {
        COUNTS.with(|c| {
            let mut v = c.get();
            v.traversal_steps += 1;
            c.set(v);
        });
    }

    #[inline(always)]
    pub fn record_tests(n: usize) {
        COUNTS.with(|c| {
            let mut v = c.get();
            v.triangle_tests += n as u64;
            c.set(v);
        });
    }

    pub fn take() -> Counts {
        COUNTS.with(|c| c.replace(Counts::default()))
    }
}

#[cfg(not(feature = "counters"))]
mod enabled {
    use super::Counts;

    #[inline(always)]
    pub fn record_step() {}

    #[inline(always)]
    pub fn record_tests(_n: usize) {}

    pub fn take() -> Counts {
        Counts::default()
    }
}

/// True when kdrt was built with the `counters` feature (otherwise [`take`] returns zeros).
pub const ENABLED: bool = cfg!(feature = "counters");

/// Counts one node visit.
#[inline(always)]
pub fn record_step() {
    enabled::record_step()
}

/// Counts `n` ray/triangle tests.
#[inline(always)]
pub fn record_tests(n: usize) {
    enabled::record_tests(n)
}

/// Returns this thread's counts and resets them.
pub fn take() -> Counts {
    enabled::take()
}
