//! [`Evaluations`]: the first-bending evaluations of a vehicle file's models, kept so that none
//! is made twice. The variants of a file that differ only in the bars' target (`bars-10hz`,
//! `bars-12hz`, `bars-14hz` of the coach) share the two model builds of their bracket, and the
//! sizing of a variant reuses the builds its load-time check made. A hit returns the value the
//! build computed, so results are the same bits as without the memo.

use std::sync::Mutex;

use crate::error::Result;
use crate::model::params::VehicleParams;
use crate::model::vehicle::build;

/// First symmetric bending frequencies already computed, keyed by the whole model (parameters
/// with the bars' stiffness set and no target). Thread-safe: the variants of a sweep are built
/// in parallel from one.
#[derive(Debug, Default)]
pub struct Evaluations {
    done: Mutex<Vec<(VehicleParams, f64)>>,
    builds: Mutex<usize>,
}

impl Evaluations {
    /// A memo with nothing computed.
    pub fn new() -> Evaluations {
        Evaluations::default()
    }

    /// First symmetric bending frequency (Hz) of `p` with an effective stiffness `k` per bar
    /// (N/m): computed once per distinct model.
    pub fn first_bending_at(&self, p: &VehicleParams, k: f64) -> Result<f64> {
        let mut q = p.clone();
        if let Some(b) = q.bars.as_mut() {
            b.effective_stiffness_n_m = k;
            b.target_bending_hz = None;
        }
        // A frequency evaluation: measured system-mode damping belongs to the file's bars and
        // may name a mode (the bars' local one) that a trial bar does not have.
        q.system_damping = None;
        if let Some(f) = self.lookup(&q) {
            return Ok(f);
        }
        let f = build(&q)?
            .first_bending_hz
            .ok_or_else(|| crate::Error::Numerical {
                what: "no mode dominated by symmetric carbody bending".into(),
            })?;
        *self.builds.lock().unwrap_or_else(|e| e.into_inner()) += 1;
        self.done
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .push((q, f));
        Ok(f)
    }

    /// Model builds made so far (evaluations not found in the memo).
    pub fn builds(&self) -> usize {
        *self.builds.lock().unwrap_or_else(|e| e.into_inner())
    }

    fn lookup(&self, q: &VehicleParams) -> Option<f64> {
        self.done
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .iter()
            .find(|(p, _)| p == q)
            .map(|&(_, f)| f)
    }
}
