//! Rainflow counting, ASTM E1049-85 (2017) §5.4.4, streaming.
//!
//! Turning points (peaks and valleys) are taken from the samples as they come (plateaus
//! collapse to one point). Each new turning point runs the standard's rules on the stack of
//! points not yet discarded, `X` the most recent range and `Y` the one before it:
//! 1. fewer than three points: read the next point;
//! 2. `X < Y`: read the next point;
//! 3. `X ≥ Y` and `Y` holds the starting point `S`: count `Y` as one half cycle, discard the
//!    first point of `Y` (the new starting point is its second), go to 2;
//! 4. `X ≥ Y` otherwise: count `Y` as one cycle, discard both its points, go to 2.
//!
//! At the end of the record every range left (the residue) counts as one half cycle.

/// A counted range: its size and its count (0.5 or 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Counted {
    /// Range (peak − valley), in the signal's unit.
    pub range: f64,
    /// 0.5 (half cycle) or 1 (full cycle).
    pub count: f64,
}

/// A streaming rainflow counter. Its buffers are sized once ([`Rainflow::with_capacity`]), so
/// pushing samples does not allocate while their number stays within the capacity.
#[derive(Debug, Clone)]
pub struct Rainflow {
    /// Turning points not discarded; `stack[0]` is the starting point `S`.
    stack: Vec<f64>,
    /// Counted ranges.
    counted: Vec<Counted>,
    /// The last sample and the direction of travel since the last turning point.
    last: Option<f64>,
    rising: Option<bool>,
}

impl Rainflow {
    /// A counter for up to `samples` samples without reallocating.
    pub fn with_capacity(samples: usize) -> Self {
        Rainflow {
            stack: Vec::with_capacity(samples + 2),
            counted: Vec::with_capacity(samples + 2),
            last: None,
            rising: None,
        }
    }

    /// One sample.
    pub fn push(&mut self, v: f64) {
        let Some(last) = self.last else {
            self.last = Some(v);
            self.stack.push(v);
            return;
        };
        if v == last {
            return;
        }
        let up = v > last;
        match self.rising {
            Some(r) if r != up => self.turning_point(last),
            None => {}
            _ => {}
        }
        self.rising = Some(up);
        self.last = Some(v);
    }

    fn turning_point(&mut self, p: f64) {
        self.stack.push(p);
        while self.stack.len() >= 3 {
            let n = self.stack.len();
            let x = (self.stack[n - 1] - self.stack[n - 2]).abs();
            let y = (self.stack[n - 2] - self.stack[n - 3]).abs();
            if x < y {
                break;
            }
            if n == 3 {
                // Y holds the starting point.
                self.counted.push(Counted {
                    range: y,
                    count: 0.5,
                });
                self.stack.remove(0);
            } else {
                self.counted.push(Counted {
                    range: y,
                    count: 1.0,
                });
                let top = self.stack[n - 1];
                self.stack.truncate(n - 3);
                self.stack.push(top);
            }
        }
    }

    /// Ends the record: the last sample is a turning point, and the residue counts as half
    /// cycles. Returns every counted range in the order counted.
    pub fn finish(mut self) -> Vec<Counted> {
        if let (Some(last), Some(_)) = (self.last, self.rising) {
            self.turning_point(last);
        }
        for w in self.stack.windows(2) {
            self.counted.push(Counted {
                range: (w[1] - w[0]).abs(),
                count: 0.5,
            });
        }
        self.counted
    }
}

/// Rainflow counts of a whole sequence.
pub fn count(samples: &[f64]) -> Vec<Counted> {
    let mut r = Rainflow::with_capacity(samples.len());
    for &v in samples {
        r.push(v);
    }
    r.finish()
}
