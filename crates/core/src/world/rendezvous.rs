//! A spinning end for the jobs of one parallel region, so that the threads of a
//! small pool leave it together instead of one of them going to sleep.
//!
//! Each step has two parallel regions (kick–drift, forces), each cut into one
//! job per thread. When a job ends before its siblings, rayon lets its thread
//! look for work and then sleep; the sibling that ends last wakes it through the
//! kernel, and on a virtual machine an idle vCPU halts, so that wake costs tens
//! of microseconds — measured on the 2-vCPU Intel Xeon VM as 15–35 µs per step
//! between the end of the slower range and the end of the region, beside a step
//! of ~500 µs (see docs/performance.md). A job that ends early therefore waits here,
//! spinning, for its siblings — but only while every job of the region has
//! started (each is then running on a thread of its own and will end, so the
//! spin cannot wait on a job queued behind it) and for at most [`SPIN_LIMIT`]
//! (a pool with more threads than free cores must not burn its time slices).
//! Waiting changes no result: it only decides when a thread returns to rayon.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// Rounds of pure spinning (`spin_loop`) before each further round yields.
const PURE_SPINS: u32 = 512;

/// Longest a job waits for its siblings.
pub(super) const SPIN_LIMIT: Duration = Duration::from_micros(200);

/// Counts of the started and ended jobs of one parallel region.
#[derive(Debug)]
pub(super) struct Rendezvous {
    jobs: usize,
    started: AtomicUsize,
    ended: AtomicUsize,
}

impl Rendezvous {
    /// For a region of `jobs` jobs.
    pub(super) fn new(jobs: usize) -> Self {
        Self {
            jobs,
            started: AtomicUsize::new(0),
            ended: AtomicUsize::new(0),
        }
    }

    /// Marks a job as started; call first thing in the job.
    #[inline]
    pub(super) fn start(&self) {
        self.started.fetch_add(1, Ordering::AcqRel);
    }

    /// Marks a job as ended and waits, spinning, until every job has ended,
    /// unless some job has not started yet or [`SPIN_LIMIT`] has passed.
    /// Returns whether every job had ended when it returned.
    pub(super) fn end(&self) -> bool {
        if self.ended.fetch_add(1, Ordering::AcqRel) + 1 == self.jobs {
            return true;
        }
        let t0 = Instant::now();
        let mut spins = 0u32;
        loop {
            if self.ended.load(Ordering::Acquire) == self.jobs {
                return true;
            }
            if self.started.load(Ordering::Acquire) < self.jobs {
                return false;
            }
            // a short pure spin, then a yield per round: on a free core the yield
            // returns at once, on a shared one it hands the core to the sibling
            spins = spins.wrapping_add(1);
            if spins < PURE_SPINS {
                std::hint::spin_loop();
                continue;
            }
            std::thread::yield_now();
            if t0.elapsed() > SPIN_LIMIT {
                return false;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_last_job_to_end_does_not_wait() {
        let r = Rendezvous::new(1);
        r.start();
        assert!(r.end());
    }

    #[test]
    fn a_job_whose_sibling_has_not_started_returns_at_once() {
        let r = Rendezvous::new(2);
        r.start();
        let t0 = Instant::now();
        assert!(!r.end());
        // it returned without spinning to the limit
        assert!(t0.elapsed() < SPIN_LIMIT, "{:?}", t0.elapsed());
    }

    #[test]
    fn a_job_whose_sibling_runs_on_waits_no_longer_than_the_limit() {
        let r = Rendezvous::new(2);
        r.start();
        r.start(); // the sibling started and never ends
        let t0 = Instant::now();
        assert!(!r.end());
        assert!(t0.elapsed() >= SPIN_LIMIT);
    }
}
