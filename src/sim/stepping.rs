//! The time loop of a run, a block of steps at a time: sample the track under every wheelset
//! for the block, advance the integrator over the block, compute the outputs the run needs,
//! feed the comfort accumulators the block, and hand the sink its samples when it keeps them.
//!
//! The exact integrator steps through [`BlockForm`] (modal or dense, products over the block);
//! the HHT-α integrator steps sample by sample behind the same interface. Nothing allocates in
//! the loop: every buffer is sized before the first block.

use crate::comfort::{ComfortAccumulator, ComfortGroup};
use crate::error::Result;
use crate::integrate::Integrator;
use crate::integrate::block::{BLOCK_STEPS as L, BlockForm, BlockWorkspace};
use crate::integrate::nonlinear::{NonlinearForm, NonlinearWorkspace};
use crate::sim::SimError;
use crate::sim::bars::BarMonitor;
use crate::sim::trace::{TraceLayout, TraceSink};
use crate::track::stream::ProfileStream;

/// What advances the state over a block.
pub(crate) enum Stepper<'f> {
    /// Exact discretisation, block products.
    Block {
        form: &'f BlockForm,
        ws: Box<BlockWorkspace>,
    },
    /// Exact linear part with non-linear force inputs (Newton per step).
    Nonlinear {
        form: &'f NonlinearForm,
        ws: Box<NonlinearWorkspace>,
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

    fn advance(&mut self, eta: &[f64], etad: &[f64], count: usize, rows: &[usize]) {
        match self {
            Stepper::Block { form, ws } => form.advance(ws, eta, etad, count, rows),
            Stepper::Nonlinear { form, ws } => form.advance(ws, eta, etad, count, rows),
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
                    if !rows.is_empty() {
                        integ.outputs(out);
                        for (slot, &o) in rows.iter().enumerate() {
                            y[slot * L + b] = out[o];
                        }
                    }
                }
                *c = count;
            }
        }
    }

    /// The outputs `rows` at the current state (no step), into column 0.
    fn observe(&mut self, eta: &[f64], etad: &[f64], rows: &[usize]) {
        match self {
            Stepper::Block { form, ws } => form.observe(ws, eta, etad, rows),
            Stepper::Nonlinear { form, ws } => form.observe(ws, rows),
            Stepper::Sample {
                integ,
                y,
                out,
                count,
                ..
            } => {
                integ.outputs(out);
                for (slot, &o) in rows.iter().enumerate() {
                    y[slot * L] = out[o];
                }
                *count = 1;
            }
        }
    }

    fn output(&self, o: usize) -> &[f64] {
        match self {
            Stepper::Block { ws, .. } => ws.output(o),
            Stepper::Nonlinear { ws, .. } => ws.output(o),
            Stepper::Sample { y, count, .. } => &y[o * L..o * L + count],
        }
    }

    /// The record starts: statistics count from here.
    fn start_record(&mut self) {
        if let Stepper::Nonlinear { ws, .. } = self {
            ws.reset_stats();
        }
    }

    fn is_finite(&self) -> bool {
        match self {
            Stepper::Block { ws, .. } => ws.is_finite(),
            Stepper::Nonlinear { ws, .. } => ws.is_finite(),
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

    /// Time of step k from the start of the record, s: step k is at `t = k·Δt − T_settle`,
    /// where the leading wheelset is at `s = v·k·Δt`, so row `t` reads the profile at
    /// `s = v·(t + T_settle)`.
    pub fn record_time(&self, k: usize) -> f64 {
        (k as f64 - self.n_settle as f64) * self.dt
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

    /// [`input_at`](Self::input_at) for the `count` steps from step `k`, into the block's
    /// input rows (the same numbers), the track sampled a wheelset's block at a time.
    fn inputs_block(&self, profile: &mut ProfileStream, k: usize, count: usize, buf: &mut Buffers) {
        for (j, d) in self.offsets.iter().enumerate() {
            let s = &mut buf.s[..count];
            for (b, s) in s.iter_mut().enumerate() {
                *s = self.distance(k + b) - d;
            }
            let (eta, etad) = (&mut buf.eta[j * L..], &mut buf.etad[j * L..]);
            profile.elevation_and_slope_block(s, eta, etad);
            for e in &mut etad[..count] {
                *e *= self.v;
            }
        }
    }

    /// Runs the loop: steps `1 … n_settle + n_record − 1`; the record keeps steps
    /// `n_settle … n_settle + n_record − 1` (the initial state too when there is no settling),
    /// sent to `comfort` (one accumulator per comfort position; `outputs.1[i]` is position i's
    /// acceleration among the `outputs.0` outputs) and, when it records, to `sink` in
    /// `layout`'s channel order. Without a recording sink only the accelerations are computed.
    #[allow(clippy::too_many_arguments)]
    pub fn run(
        &self,
        profile: &mut ProfileStream,
        stepper: &mut Stepper<'_>,
        comfort: &mut [ComfortAccumulator],
        (n_out, accelerations): (usize, &[usize]),
        layout: &TraceLayout,
        sink: &mut dyn TraceSink,
        bars: Option<(&mut BarMonitor, &[usize])>,
    ) -> Result<()> {
        let nw = self.offsets.len();
        let np = comfort.len();
        let records = sink.records();
        let all: Vec<usize> = (0..n_out).collect();
        // Without a recording sink: the accelerations, then the bar channels if any.
        let mut needed = accelerations.to_vec();
        needed.extend(bars.as_ref().map_or(&[][..], |b| b.1));
        let rows: &[usize] = if records { &all } else { &needed };
        // Slot of position i's acceleration among the rows computed.
        let acc_slot: Vec<usize> = if records {
            accelerations.to_vec()
        } else {
            (0..np).collect()
        };
        let mut bars = bars.map(|(monitor, outputs)| BarFeed {
            monitor,
            slots: if records {
                outputs.to_vec()
            } else {
                (np..np + outputs.len()).collect()
            },
        });
        let mut buf = Buffers {
            eta: vec![0.0; nw * L],
            etad: vec![0.0; nw * L],
            wb: vec![0.0; np * L],
            cc: vec![0.0; if records { np * L } else { 0 }],
            values: vec![0.0; layout.channels.len()],
            one_eta: vec![0.0; nw],
            one_etad: vec![0.0; nw],
            s: vec![0.0; L],
        };
        if self.n_record == 0 {
            return Ok(());
        }
        // The positions' weighting filters run side by side; their state goes back to the
        // accumulators at the end.
        let mut group = ComfortGroup::new(comfort, L);
        let ran = self.blocks(
            profile,
            stepper,
            (comfort, &mut group),
            (n_out, rows, &acc_slot),
            &mut buf,
            layout,
            sink,
            &mut bars,
        );
        group.finish(comfort);
        ran
    }

    /// The blocks of [`run`](Self::run).
    #[allow(clippy::too_many_arguments)]
    fn blocks(
        &self,
        profile: &mut ProfileStream,
        stepper: &mut Stepper<'_>,
        (comfort, group): (&mut [ComfortAccumulator], &mut ComfortGroup),
        (n_out, rows, acc_slot): (usize, &[usize], &[usize]),
        buf: &mut Buffers,
        layout: &TraceLayout,
        sink: &mut dyn TraceSink,
        bars: &mut Option<BarFeed<'_>>,
    ) -> Result<()> {
        let nw = self.offsets.len();
        let last = self.n_settle + self.n_record - 1;
        if self.n_settle <= 1 {
            stepper.start_record();
        }
        if self.n_settle == 0 {
            // The initial state is the record's first sample.
            self.input_at(profile, 0, &mut buf.one_eta, &mut buf.one_etad);
            for j in 0..nw {
                buf.eta[j * L] = buf.one_eta[j];
                buf.etad[j * L] = buf.one_etad[j];
            }
            stepper.observe(&buf.eta, &buf.etad, rows);
            self.record(
                stepper, comfort, group, acc_slot, n_out, 0, 1, buf, layout, sink, bars,
            )?;
        }
        let mut k0 = 0; // the current state is step k0
        while k0 < last {
            // A block is all settling (steps 1 … n_settle − 1) or all recorded.
            let recorded = k0 + 1 >= self.n_settle;
            let end = if recorded { last } else { self.n_settle - 1 };
            let count = (end - k0).min(L);
            if recorded && k0 + 1 == self.n_settle && self.n_settle > 1 {
                stepper.start_record();
            }
            self.inputs_block(profile, k0 + 1, count, buf);
            stepper.advance(
                &buf.eta,
                &buf.etad,
                count,
                if recorded { rows } else { &[] },
            );
            k0 += count;
            if !recorded {
                if !stepper.is_finite() {
                    return Err(SimError::NonFinite {
                        time_s: self.record_time(k0),
                        quantity: "state".into(),
                    }
                    .into());
                }
                continue;
            }
            self.record(
                stepper,
                comfort,
                group,
                acc_slot,
                n_out,
                k0 + 1 - count,
                count,
                buf,
                layout,
                sink,
                bars,
            )?;
        }
        Ok(())
    }

    /// Comfort and sink for the `count` recorded steps from step `first` held in the stepper's
    /// output slots and `buf`'s input columns.
    #[allow(clippy::too_many_arguments)]
    fn record(
        &self,
        stepper: &Stepper<'_>,
        comfort: &mut [ComfortAccumulator],
        group: &mut ComfortGroup,
        acc_slot: &[usize],
        n_out: usize,
        first: usize,
        count: usize,
        buf: &mut Buffers,
        layout: &TraceLayout,
        sink: &mut dyn TraceSink,
        bars: &mut Option<BarFeed<'_>>,
    ) -> Result<()> {
        let nw = self.offsets.len();
        let np = comfort.len();
        let records = !buf.cc.is_empty() || (np == 0 && sink.records());
        let cc = if records { Some(&mut buf.cc[..]) } else { None };
        group.push_block(
            comfort,
            |i| &stepper.output(acc_slot[i])[..count],
            &mut buf.wb,
            cc,
            L,
        );
        for b in 0..count {
            let k = first + b;
            let bad = (0..np).find(|&i| {
                !(stepper.output(acc_slot[i])[b].is_finite() && buf.wb[i * L + b].is_finite())
            });
            if let Some(i) = bad {
                let channel = layout.acceleration_channel(i).unwrap_or(0);
                return Err(SimError::NonFinite {
                    time_s: self.record_time(k),
                    quantity: layout.channels[channel].name.clone(),
                }
                .into());
            }
            if let Some(f) = bars.as_mut() {
                let force = stepper.output(f.slots[0])[b];
                let stress = f.slots.get(1).map(|&o| stepper.output(o)[b]);
                f.monitor.push(force, stress);
            }
            if !records {
                continue;
            }
            let values = &mut buf.values;
            for (o, v) in values[..n_out].iter_mut().enumerate() {
                *v = stepper.output(o)[b];
            }
            for j in 0..nw {
                values[n_out + j] = buf.eta[j * L + b];
                values[n_out + nw + j] = buf.etad[j * L + b] / self.v;
            }
            let base = n_out + 2 * nw;
            for i in 0..np {
                values[base + i] = buf.wb[i * L + b];
                values[base + np + i] = buf.cc[i * L + b];
            }
            if let Some(i) = values[..base + np].iter().position(|x| !x.is_finite()) {
                return Err(SimError::NonFinite {
                    time_s: self.record_time(k),
                    quantity: layout.channels[i].name.clone(),
                }
                .into());
            }
            sink.sample(self.record_time(k), values)?;
        }
        Ok(())
    }
}

/// The bars' monitor and the slots of its channels (force, then stress) among the rows computed.
pub(crate) struct BarFeed<'m> {
    monitor: &'m mut BarMonitor,
    slots: Vec<usize>,
}

/// The loop's buffers, sized once: the block's inputs (wheelset-major), Wb-weighted samples and
/// `Cc(t)` per position (position-major), one sample's trace values, one step's inputs, one
/// wheelset's distances.
struct Buffers {
    eta: Vec<f64>,
    etad: Vec<f64>,
    wb: Vec<f64>,
    cc: Vec<f64>,
    values: Vec<f64>,
    one_eta: Vec<f64>,
    one_etad: Vec<f64>,
    /// One wheelset's distances over the block.
    s: Vec<f64>,
}
