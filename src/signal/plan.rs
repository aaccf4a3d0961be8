//! A small per-thread cache of rustfft *scalar* plans, so that the runs of a sweep on one
//! worker (and the several Welch accumulators of one run) plan an FFT of a given size once.
//!
//! A plan is a pure function of its size and direction (the scalar planner chooses the same
//! algorithm every time), so reusing one changes no bit of any result. The cache holds the
//! [`CAPACITY`] most recently used plans per thread (a synthesis size and a Welch size), so its
//! memory stays bounded whatever the number of runs.
//!
//! The track synthesis ([`crate::track::synth`]) splits its inverse FFT into D sub-transforms
//! of N/D points that run as rayon tasks, possibly on other worker threads. It fetches the one
//! N/D plan once per synthesis and hands it to those tasks, which never consult a cache; with
//! several threads that fetch is itself a rayon task (it overlaps the line spectrum), so it
//! reads the cache of the calling thread or of a worker that stole it. In a sweep every worker
//! synthesises runs of the same sizes, so each worker's cache holds the synthesis size (now N/D)
//! and the Welch size after its first run, and two entries per thread still suffice: no sweep
//! worker re-plans per run (a sweep over speeds has one grid per speed and plans per speed, as
//! before). The Welch accumulators' [`LaneFft`] plans have a cache of their own ([`lane_plan`]).

use std::cell::RefCell;
use std::sync::Arc;

use rustfft::{Fft, FftDirection, FftPlannerScalar};

use crate::signal::fft::LaneFft;

/// Plans kept per thread, of each kind.
pub const CAPACITY: usize = 2;

/// A cache of plans: key, plan.
type Cache<K, T> = RefCell<Vec<(K, T)>>;

thread_local! {
    static PLANS: Cache<(usize, FftDirection), Arc<dyn Fft<f64>>> = const { RefCell::new(Vec::new()) };
    static LANE_PLANS: Cache<usize, Option<Arc<LaneFft>>> = const { RefCell::new(Vec::new()) };
}

/// The plan for `key` from `cache` (moved to the front), or `make`'s, kept at the front; at
/// most [`CAPACITY`] kept.
fn cached<K: PartialEq, T: Clone>(cache: &Cache<K, T>, key: K, make: impl FnOnce() -> T) -> T {
    let mut plans = cache.borrow_mut();
    if let Some(i) = plans.iter().position(|(k, _)| *k == key) {
        let entry = plans.remove(i);
        let plan = entry.1.clone();
        plans.insert(0, entry);
        return plan;
    }
    let plan = make();
    plans.insert(0, (key, plan.clone()));
    plans.truncate(CAPACITY);
    plan
}

/// The scalar plan of length `n` in `direction`, from this thread's cache or newly made.
pub fn scalar_plan(n: usize, direction: FftDirection) -> Arc<dyn Fft<f64>> {
    PLANS.with(|cache| {
        cached(cache, (n, direction), || {
            FftPlannerScalar::<f64>::new().plan_fft(n, direction)
        })
    })
}

/// The [`LaneFft`] of length `n` (`None` when `n` is not 2-, 3-, 5-smooth), from this thread's
/// cache or newly made (the Welch accumulators of a run, and of a sweep worker's runs, share
/// one).
pub fn lane_plan(n: usize) -> Option<Arc<LaneFft>> {
    LANE_PLANS.with(|cache| cached(cache, n, || LaneFft::new(n).map(Arc::new)))
}
