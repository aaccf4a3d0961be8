//! A small per-thread cache of rustfft *scalar* plans, so that the runs of a sweep on one
//! worker (and the several Welch accumulators of one run) plan an FFT of a given size once.
//!
//! A plan is a pure function of its size and direction (the scalar planner chooses the same
//! algorithm every time), so reusing one changes no bit of any result. The cache holds the
//! [`CAPACITY`] most recently used plans per thread (a synthesis size and a Welch size), so its
//! memory stays bounded whatever the number of runs.
//!
//! The track synthesis ([`crate::track::synth`]) splits its inverse FFT into D sub-transforms
//! of N/D points that run as rayon tasks, possibly on other worker threads; it takes the one
//! N/D plan from the cache of the thread that calls it and hands that plan to its tasks, so the
//! tasks never consult their own thread's cache: a sweep worker still holds one synthesis size
//! (now N/D) and one Welch size, plans each once, and two entries still suffice.

use std::cell::RefCell;
use std::sync::Arc;

use rustfft::{Fft, FftDirection, FftPlannerScalar};

/// Plans kept per thread.
pub const CAPACITY: usize = 2;

/// A cached plan: length, direction, plan.
type Entry = (usize, FftDirection, Arc<dyn Fft<f64>>);

thread_local! {
    static PLANS: RefCell<Vec<Entry>> = const { RefCell::new(Vec::new()) };
}

/// The scalar plan of length `n` in `direction`, from this thread's cache or newly made.
pub fn scalar_plan(n: usize, direction: FftDirection) -> Arc<dyn Fft<f64>> {
    PLANS.with(|cell| {
        let mut plans = cell.borrow_mut();
        if let Some(i) = plans
            .iter()
            .position(|(m, d, _)| *m == n && *d == direction)
        {
            let entry = plans.remove(i);
            let plan = entry.2.clone();
            plans.insert(0, entry);
            return plan;
        }
        let plan = FftPlannerScalar::<f64>::new().plan_fft(n, direction);
        plans.insert(0, (n, direction, plan.clone()));
        plans.truncate(CAPACITY);
        plan
    })
}
