//! The time loop of a run, a block of steps at a time: sample the track under every wheelset
//! for the block, advance the integrator over the block, compute the outputs the run needs,
//! feed the comfort accumulators the block, and hand the sink its samples when it keeps them.
//!
//! The exact integrator steps through [`BlockForm`] (modal or dense, products over the block);
//! the HHT-α integrator steps sample by sample behind the same interface. Nothing allocates in
//! the loop: every buffer is sized before the first block.

use crate::comfort::ComfortAccumulator;
use crate::error::Result;
use crate::integrate::Integrator;
use crate::integrate::block::{BLOCK_STEPS as L, BlockForm, BlockWorkspace};
use crate::sim::SimError;
use crate::sim::trace::{TraceLayout, TraceSink};
use crate::track::stream::ProfileStream;

/// What advances the state over a block.
pub(crate) enum Stepper<'f> {
    /// Exact discretisation, block products.
    Block {
        form: &'f BlockForm,
        ws: Box<BlockWorkspace>,
    },
    /// Any [`Integrator`], one sample at a time.
    Sample {
        integ: Box<dyn Integrator>,
        /// Outputs of the block, output-major (n_y × L).
        y: Vec<f64>,
        u: Vec<f64>,
        out: Vec<f64>,
        count: usize,
    },
}

impl Stepper<'_> {
    /// A sample-by-sample stepper around `integ` with `n_out` outputs and `nw` wheelsets.
    pub(crate) fn sample(integ: Box<dyn Integrator>, n_out: usize, nw: usize) -> Self {
        Stepper::Sample {
            integ,
            y: vec![0.0; n_out * L],
            u: vec![0.0; 2 * nw],
            out: vec![0.0; n_out],
            count: 0,
        }
    }

    fn advance(&mut self, eta: &[f64], etad: &[f64], count: usize, outputs: usize) {
        match self {
            Stepper::Block { form, ws } => form.advance(ws, eta, etad, count, outputs, None),
            Stepper::Sample {
                integ,
                y,
                u,
                out,
                count: c,
            } => {
                let nw = u.len() / 2;
                for b in 0..count {
                    for j in 0..nw {
                        u[j] = eta[j * L + b];
                        u[nw + j] = etad[j * L + b];
                    }
                    integ.step(u);
                    if outputs > 0 {
                        integ.outputs(out);
                        for o in 0..outputs {
                            y[o * L + b] = out[o];
                        }
                    }
                }
                *c = count;
            }
        }
    }

    fn output(&self, o: usize) -> &[f64] {
        match self {
            Stepper::Block { ws, .. } => ws.output(o),
            Stepper::Sample { y, count, .. } => &y[o * L..o * L + count],
        }
    }

    fn is_finite(&self) -> bool {
        match self {
            Stepper::Block { ws, .. } => ws.is_finite(),
            Stepper::Sample { integ, .. } => integ.is_finite(),
        }
    }
}

/// The geometry of a run's time loop.
pub(crate) struct Loop<'a> {
    /// Step, s.
    pub dt: f64,
    /// Speed, m/s.
    pub v: f64,
    /// Wheelset distances behind the leading one, m.
    pub offsets: &'a [f64],
    /// Steps simulated and discarded.
    pub n_settle: usize,
    /// Steps recorded.
    pub n_record: usize,
}

impl Loop<'_> {
    /// Distance of the leading wheelset at step k (0 at the start of settling), m.
    pub fn distance(&self, k: usize) -> f64 {
        self.v * k as f64 * self.dt
    }

    /// Time of recorded step k (from the start of the record), s.
    pub fn record_time(&self, k: usize) -> f64 {
        (k - self.n_settle - 1) as f64 * self.dt
    }

    /// Track elevation (m) and its time derivative (m/s) under every wheelset at step k.
    pub fn input_at(
        &self,
        profile: &mut ProfileStream,
        k: usize,
        eta: &mut [f64],
        etad: &mut [f64],
    ) {
        let s = self.distance(k);
        for (j, d) in self.offsets.iter().enumerate() {
            let (z, slope) = profile.elevation_and_slope(s - d);
            eta[j] = z;
            etad[j] = self.v * slope;
        }
    }

    /// Runs the loop: steps `1 ..= n_settle + n_record`, the recorded ones to `comfort` (one
    /// accumulator per comfort position, whose accelerations are the stepper's first outputs)
    /// and, when it records, to `sink` in `layout`'s channel order.
    pub fn run(
        &self,
        profile: &mut ProfileStream,
        stepper: &mut Stepper<'_>,
        comfort: &mut [ComfortAccumulator],
        n_out: usize,
        layout: &TraceLayout,
        sink: &mut dyn TraceSink,
    ) -> Result<()> {
        let nw = self.offsets.len();
        let np = comfort.len();
        let records = sink.records();
        let outputs = if records { n_out } else { np };
        let mut eta = vec![0.0; nw * L];
        let mut etad = vec![0.0; nw * L];
        let mut wb = vec![0.0; np * L];
        let mut cc = vec![0.0; if records { np * L } else { 0 }];
        let mut values = vec![0.0; layout.channels.len()];
        let mut one_eta = vec![0.0; nw];
        let mut one_etad = vec![0.0; nw];
        let total = self.n_settle + self.n_record;
        let mut k0 = 0; // steps taken
        while k0 < total {
            // A block never straddles the start of the record, so it is all settling or all
            // recorded.
            let end = if k0 < self.n_settle {
                self.n_settle
            } else {
                total
            };
            let count = (end - k0).min(L);
            for b in 0..count {
                self.input_at(profile, k0 + 1 + b, &mut one_eta, &mut one_etad);
                for j in 0..nw {
                    eta[j * L + b] = one_eta[j];
                    etad[j * L + b] = one_etad[j];
                }
            }
            let recorded = k0 >= self.n_settle;
            stepper.advance(&eta, &etad, count, if recorded { outputs } else { 0 });
            k0 += count;
            if !recorded {
                if !stepper.is_finite() {
                    return Err(SimError::NonFinite {
                        time_s: (k0 as f64 - self.n_settle as f64) * self.dt,
                        quantity: "state".into(),
                    }
                    .into());
                }
                continue;
            }
            for (i, acc) in comfort.iter_mut().enumerate() {
                let cc_i = if records {
                    Some(&mut cc[i * L..i * L + count])
                } else {
                    None
                };
                acc.push_block(stepper.output(i), &mut wb[i * L..i * L + count], cc_i);
            }
            let first = k0 - count + 1;
            for b in 0..count {
                let k = first + b;
                // Only the comfort positions are computed without a recording sink.
                let bad = (0..np)
                    .find(|&i| !(stepper.output(i)[b].is_finite() && wb[i * L + b].is_finite()));
                if let Some(i) = bad {
                    return Err(SimError::NonFinite {
                        time_s: self.record_time(k),
                        quantity: layout.channels[i].name.clone(),
                    }
                    .into());
                }
                if !records {
                    continue;
                }
                for (o, v) in values[..n_out].iter_mut().enumerate() {
                    *v = stepper.output(o)[b];
                }
                for j in 0..nw {
                    values[n_out + j] = eta[j * L + b];
                    values[n_out + nw + j] = etad[j * L + b] / self.v;
                }
                let base = n_out + 2 * nw;
                for i in 0..np {
                    values[base + i] = wb[i * L + b];
                    values[base + np + i] = cc[i * L + b];
                }
                if let Some(i) = values[..base + np].iter().position(|x| !x.is_finite()) {
                    return Err(SimError::NonFinite {
                        time_s: self.record_time(k),
                        quantity: layout.channels[i].name.clone(),
                    }
                    .into());
                }
                sink.sample(self.record_time(k), &values)?;
            }
        }
        Ok(())
    }
}
