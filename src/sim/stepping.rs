//! The time loop of a run, a block of steps at a time: sample the track under every wheelset
//! for the block, advance the integrator over the block, compute the outputs the run needs,
//! feed the comfort accumulators the block, and hand the sink its samples when it keeps them.
//!
//! The run's [`Stepper`] is its scheme's: the exact integrator's block form (modal or dense,
//! products over the block), the non-linear form, or HHT-α sample by sample behind the same
//! interface. Nothing allocates in
//! the loop: every buffer is sized before the first block.

use std::ops::ControlFlow;
use std::sync::mpsc;

use crate::comfort::{ComfortAccumulator, ComfortGroup};
use crate::error::Result;
use crate::integrate::block::BLOCK_STEPS as L;
use crate::integrate::scheme::Stepper;
use crate::sim::bars::BarMonitor;
use crate::sim::trace::{TraceLayout, TraceSink};
use crate::track::stream::ProfileStream;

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
    /// Whether a run without a recording sink may hand its comfort evaluation to a second
    /// thread ([`run`](Self::run)); the same bits either way.
    pub pipeline: bool,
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
    /// `layout`'s channel order. Without a recording sink only the accelerations (and the bar
    /// channels) are computed, and with [`pipeline`](Self::pipeline) the comfort side runs on a
    /// second thread ([`run_pipelined`](Self::run_pipelined)): the same arithmetic in the same
    /// order, so the same bits.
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
        let bars = bars.map(|(monitor, outputs)| BarFeed {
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
        let mut side = ComfortSide {
            group: ComfortGroup::new(&mut *comfort, L),
            comfort,
            bars,
            wb: vec![0.0; np * L],
        };
        let ran = if self.pipeline && !records && np > 0 && self.n_record > CHUNK {
            self.run_pipelined(
                profile, stepper, &mut side, rows, &acc_slot, &mut buf, layout,
            )
        } else {
            self.blocks(
                profile,
                stepper,
                rows,
                &mut buf,
                &mut |stepper, first, count, buf| {
                    let ctx = (n_out, layout);
                    self.record(stepper, &mut side, &acc_slot, ctx, first, count, buf, sink)
                        .map(|()| ControlFlow::Continue(()))
                },
            )
        };
        side.group.finish(side.comfort);
        ran
    }

    /// The loop with the comfort side on a second thread. This thread steps and copies each
    /// recorded block's computed rows into a chunk of up to [`CHUNK`] steps; the other takes
    /// the full chunks in order and feeds `side` from them in sub-blocks of up to L steps (the
    /// filters, 5-s blocks and Welch segments give the same bits whatever the block lengths),
    /// then hands each chunk back. [`CHUNKS`] chunks circulate, allocated before the first
    /// step, so the stepping runs at most that far ahead. A failure on the comfort side (a
    /// non-finite sample) is the run's error, and the stepping stops at its next chunk.
    #[allow(clippy::too_many_arguments)]
    fn run_pipelined(
        &self,
        profile: &mut ProfileStream,
        stepper: &mut Stepper<'_>,
        side: &mut ComfortSide<'_, '_>,
        rows: &[usize],
        acc_slot: &[usize],
        buf: &mut Buffers,
        layout: &TraceLayout,
    ) -> Result<()> {
        let channels = rows.len();
        // Balance: the comfort thread runs every position's Welch (transformed together, see
        // `ComfortGroup`): with the four-lane filter bank and the lockstep Welch the two
        // threads' work is about even. Sampling the track on the comfort thread instead (the
        // inputs sent over in the chunks) was no faster: the inputs crossing cores cost what
        // the move saved (docs/performance.md).
        let (full_tx, full_rx) = mpsc::sync_channel::<Chunk>(CHUNKS);
        let (empty_tx, empty_rx) = mpsc::sync_channel::<Chunk>(CHUNKS);
        for _ in 0..CHUNKS {
            let chunk = Chunk {
                first: 0,
                count: 0,
                data: vec![0.0; channels * CHUNK],
            };
            empty_tx.send(chunk).expect("the channel holds every chunk");
        }
        let comfort_side = &mut *side;
        std::thread::scope(|scope| {
            // Moved in: when this thread ends, its ends of the channels close, and the
            // stepping thread stops at its next send or receive.
            let comfort = scope.spawn(move || -> Result<()> {
                while let Some(mut chunk) = receive(&full_rx) {
                    let mut off = 0;
                    while off < chunk.count {
                        let n = (chunk.count - off).min(L);
                        let data = &chunk.data;
                        let channel = |c: usize| &data[c * CHUNK + off..c * CHUNK + off + n];
                        let first = chunk.first + off;
                        comfort_side.push(self, layout, first, n, acc_slot, channel, None)?;
                        off += n;
                    }
                    chunk.count = 0;
                    // Once the stepping has stopped nobody takes it back: dropped.
                    let _ = empty_tx.send(chunk);
                }
                Ok(())
            });
            let mut feed = Feed {
                current: None,
                full: full_tx,
                empty: empty_rx,
                channels,
            };
            let stepped = self.blocks(
                profile,
                stepper,
                rows,
                buf,
                &mut |stepper, first, count, _| Ok(feed.push(stepper, first, count)),
            );
            feed.finish();
            let comforted = comfort
                .join()
                .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
            // The comfort side's error first: the stepping may have stopped because of it.
            comforted.and(stepped)
        })
    }

    /// The blocks of [`run`](Self::run), each recorded one handed to `record`.
    fn blocks(
        &self,
        profile: &mut ProfileStream,
        stepper: &mut Stepper<'_>,
        rows: &[usize],
        buf: &mut Buffers,
        record: &mut RecordFn<'_>,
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
            if record(stepper, 0, 1, buf)?.is_break() {
                return Ok(());
            }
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
                    return Err(crate::Error::NonFinite {
                        time_s: self.record_time(k0),
                        quantity: "state".into(),
                    });
                }
                continue;
            }
            if record(stepper, k0 + 1 - count, count, buf)?.is_break() {
                return Ok(());
            }
        }
        Ok(())
    }

    /// Comfort and sink for the `count` recorded steps from step `first` held in the stepper's
    /// output slots and `buf`'s input columns.
    #[allow(clippy::too_many_arguments)]
    fn record(
        &self,
        stepper: &Stepper<'_>,
        side: &mut ComfortSide<'_, '_>,
        acc_slot: &[usize],
        (n_out, layout): (usize, &TraceLayout),
        first: usize,
        count: usize,
        buf: &mut Buffers,
        sink: &mut dyn TraceSink,
    ) -> Result<()> {
        let nw = self.offsets.len();
        let np = side.comfort.len();
        let records = !buf.cc.is_empty() || (np == 0 && sink.records());
        let cc = if records { Some(&mut buf.cc[..]) } else { None };
        side.push(
            self,
            layout,
            first,
            count,
            acc_slot,
            |o| stepper.output(o),
            cc,
        )?;
        if !records {
            return Ok(());
        }
        for b in 0..count {
            let k = first + b;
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
                values[base + i] = side.wb[i * L + b];
                values[base + np + i] = buf.cc[i * L + b];
            }
            if let Some(i) = values[..base + np].iter().position(|x| !x.is_finite()) {
                return Err(crate::Error::NonFinite {
                    time_s: self.record_time(k),
                    quantity: layout.channels[i].name.clone(),
                });
            }
            sink.sample(self.record_time(k), values)?;
        }
        Ok(())
    }
}

/// The next chunk from `rx`, `None` once its sender is gone: spun for first (up to 0.2 ms),
/// so that a thread keeps its core through the short waits of a balanced pipeline: with a
/// blocking receive a woken thread often shares the waker's core for a while, and each thread
/// waited a large part of the loop (docs/performance.md has the measurement).
fn receive(rx: &mpsc::Receiver<Chunk>) -> Option<Chunk> {
    let start = std::time::Instant::now();
    loop {
        for _ in 0..64 {
            match rx.try_recv() {
                Ok(c) => return Some(c),
                Err(mpsc::TryRecvError::Disconnected) => return None,
                Err(mpsc::TryRecvError::Empty) => std::hint::spin_loop(),
            }
        }
        if start.elapsed() > std::time::Duration::from_micros(200) {
            return rx.recv().ok();
        }
    }
}

/// What [`Loop::blocks`] hands each recorded block to: the stepper, the block's first step,
/// its step count, the buffers with its inputs; it says whether to go on.
type RecordFn<'r> =
    dyn FnMut(&Stepper<'_>, usize, usize, &mut Buffers) -> Result<ControlFlow<()>> + 'r;

/// Steps a chunk of [`Loop::run_pipelined`] holds: 16 blocks, so that the two threads meet
/// once per 2048 steps rather than once per block.
const CHUNK: usize = 16 * L;
/// Chunks circulating between the two threads of [`Loop::run_pipelined`].
const CHUNKS: usize = 3;

/// Recorded steps on their way from the stepping thread to the comfort thread: `count` steps
/// from step `first`, channel c (a computed row) at `data[c·CHUNK ..]`.
struct Chunk {
    first: usize,
    count: usize,
    data: Vec<f64>,
}

/// The stepping thread's end of [`Loop::run_pipelined`]: the chunk being filled with the
/// computed rows `0 … channels`, the full chunks' way out and the empty chunks' way back.
struct Feed {
    current: Option<Chunk>,
    full: mpsc::SyncSender<Chunk>,
    empty: mpsc::Receiver<Chunk>,
    channels: usize,
}

impl Feed {
    /// The `count` steps from step `first` held in the stepper's output slots into the current
    /// chunk, sending it first when they do not fit; `Break` once the comfort side has stopped
    /// (its error is the run's), which a failed send or receive tells.
    fn push(&mut self, stepper: &Stepper<'_>, first: usize, count: usize) -> ControlFlow<()> {
        let mut chunk = match self.current.take() {
            Some(c) if c.count + count <= CHUNK => c,
            full => {
                if let Some(c) = full
                    && self.full.send(c).is_err()
                {
                    return ControlFlow::Break(());
                }
                match receive(&self.empty) {
                    Some(c) => c,
                    None => return ControlFlow::Break(()),
                }
            }
        };
        if chunk.count == 0 {
            chunk.first = first;
        }
        for c in 0..self.channels {
            let at = c * CHUNK + chunk.count;
            chunk.data[at..at + count].copy_from_slice(&stepper.output(c)[..count]);
        }
        chunk.count += count;
        self.current = Some(chunk);
        ControlFlow::Continue(())
    }

    /// Sends the last, partly filled chunk and closes the way out.
    fn finish(mut self) {
        if let Some(c) = self.current.take().filter(|c| c.count > 0) {
            let _ = self.full.send(c);
        }
    }
}

/// The comfort side of the loop: the positions' accumulators (their weighting filters side by
/// side in `group`), the bars' monitor, and position i's Wb-weighted samples of the current
/// block at `wb[i·L ..]`.
struct ComfortSide<'c, 'm> {
    comfort: &'c mut [ComfortAccumulator],
    group: ComfortGroup,
    bars: Option<BarFeed<'m>>,
    wb: Vec<f64>,
}

impl ComfortSide<'_, '_> {
    /// The `count` (≤ L) recorded steps from step `first`: `channel(c)` holds computed row c's
    /// samples, position i's acceleration in row `acc_slot[i]`, the bars' in their slots;
    /// `Cc(t)` into `cc` when given. The first non-finite sample (the earliest step, the first
    /// position at it) is an error naming the position's acceleration.
    #[allow(clippy::too_many_arguments)]
    fn push<'s>(
        &mut self,
        lp: &Loop<'_>,
        layout: &TraceLayout,
        first: usize,
        count: usize,
        acc_slot: &[usize],
        channel: impl Fn(usize) -> &'s [f64],
        cc: Option<&mut [f64]>,
    ) -> Result<()> {
        let np = self.comfort.len();
        let a = |i: usize| &channel(acc_slot[i])[..count];
        self.group.push_block(self.comfort, a, &mut self.wb, cc, L);
        // A weighted sample is NaN where its acceleration is not finite, so the weighted
        // samples alone tell.
        let wb = |i: usize| &self.wb[i * L..i * L + count];
        if !(0..np).all(|i| wb(i).iter().all(|x| x.is_finite())) {
            let (b, i) = (0..count)
                .flat_map(|b| (0..np).map(move |i| (b, i)))
                .find(|&(b, i)| !wb(i)[b].is_finite())
                .expect("a non-finite weighted sample");
            let channel = layout.acceleration_channel(i).unwrap_or(0);
            return Err(crate::Error::NonFinite {
                time_s: lp.record_time(first + b),
                quantity: layout.channels[channel].name.clone(),
            });
        }
        if let Some(f) = self.bars.as_mut() {
            let force = &channel(f.slots[0])[..count];
            match f.slots.get(1) {
                Some(&s) => {
                    for (&x, &y) in force.iter().zip(&channel(s)[..count]) {
                        f.monitor.push(x, Some(y));
                    }
                }
                None => force.iter().for_each(|&x| f.monitor.push(x, None)),
            }
        }
        Ok(())
    }
}

/// The bars' monitor and the slots of its channels (force, then stress) among the rows computed.
pub(crate) struct BarFeed<'m> {
    monitor: &'m mut BarMonitor,
    slots: Vec<usize>,
}

/// The loop's buffers, sized once: the block's inputs (wheelset-major), `Cc(t)` per position
/// (position-major) when the sink records, one sample's trace values, one step's inputs, one
/// wheelset's distances.
struct Buffers {
    eta: Vec<f64>,
    etad: Vec<f64>,
    cc: Vec<f64>,
    values: Vec<f64>,
    one_eta: Vec<f64>,
    one_etad: Vec<f64>,
    /// One wheelset's distances over the block.
    s: Vec<f64>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::Integrator;
    use crate::model::system::ChannelGroup;
    use crate::sim::trace::Channel;
    use crate::sim::trace::NullSink;
    use crate::track::TrackModel;

    /// Outputs that depend on the step and the track input under the first wheelset, NaN at
    /// output 1 of step `bad`; the state non-finite from step `diverge` on.
    struct Fake {
        k: usize,
        u: f64,
        bad: Option<usize>,
        diverge: Option<usize>,
    }

    impl Integrator for Fake {
        fn set_state(&mut self, _: &[f64], _: &[f64], u: &[f64]) {
            self.u = u[0];
        }
        fn step(&mut self, u: &[f64]) {
            self.k += 1;
            self.u = u[0];
        }
        fn outputs(&self, y: &mut [f64]) {
            for (o, v) in y.iter_mut().enumerate() {
                *v = (0.037 * self.k as f64 * (o + 1) as f64).sin() + 300.0 * self.u;
            }
            if self.bad == Some(self.k) {
                y[1] = f64::NAN;
            }
        }
        fn q(&self) -> Vec<f64> {
            Vec::new()
        }
        fn qd(&self) -> Vec<f64> {
            Vec::new()
        }
        fn is_finite(&self) -> bool {
            self.diverge.is_none_or(|d| self.k < d)
        }
    }

    /// The comfort results (or the error) of a loop over `n_settle` + `n_record` steps.
    fn run(
        n_settle: usize,
        n_record: usize,
        (bad, diverge): (Option<usize>, Option<usize>),
        pipeline: bool,
    ) -> String {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tracks/fra-class-4.toml");
        let track = TrackModel::load(&path).unwrap();
        let offsets = [0.0, 2.5];
        let lp = Loop {
            dt: 1e-3,
            v: 50.0,
            offsets: &offsets,
            n_settle,
            n_record,
            pipeline,
        };
        let length = lp.distance(n_settle + n_record) + 5.0;
        let mut profile = track.stream(-3.0, length, 7, None, 2.5).unwrap();
        let names = ["p0", "p1", "p2"];
        let layout = TraceLayout {
            channels: names
                .iter()
                .map(|n| Channel {
                    name: format!("{n}_az_m_s2"),
                    group: ChannelGroup::CarbodyAcceleration,
                    field: n.to_string(),
                    unit: "m/s^2",
                })
                .collect(),
            positions: names.iter().map(|n| (n.to_string(), 0.0)).collect(),
            sample_rate_hz: 1000.0,
        };
        let fake = Fake {
            k: 0,
            u: 0.0,
            bad,
            diverge,
        };
        let mut stepper = Stepper::sample(Box::new(fake), 3, offsets.len());
        let mut comfort: Vec<_> = (0..3)
            .map(|_| ComfortAccumulator::new(1000.0).unwrap())
            .collect();
        let ran = lp.run(
            &mut profile,
            &mut stepper,
            &mut comfort,
            (3, &[0, 1, 2]),
            &layout,
            &mut NullSink,
            None,
        );
        match ran {
            Err(e) => format!("error: {e}"),
            Ok(()) => format!(
                "{:?}",
                comfort.iter().map(|c| c.finish()).collect::<Vec<_>>()
            ),
        }
    }

    /// The comfort side on a second thread gives the bits (and the errors) of the one-thread
    /// loop: records that start with the initial state or after settling (a few steps, or
    /// over several chunks' worth), end inside a chunk or on its end, a non-finite sample in
    /// the first sample, inside a chunk, in the last one; a state that diverges while settling.
    #[test]
    fn pipelined_loop_gives_the_one_thread_bits_and_errors() {
        let cases = [
            (0, 3 * CHUNK, None),
            (1, 3 * CHUNK + 1, None),
            (100, 5 * CHUNK + 17, None),
            (0, 3 * CHUNK, Some(0)),
            (100, 5 * CHUNK + 17, Some(100 + 2 * CHUNK + 5)),
            (100, 5 * CHUNK + 17, Some(100 + 5 * CHUNK + 16)),
        ];
        for (n_settle, n_record, bad) in cases {
            let one = run(n_settle, n_record, (bad, None), false);
            let two = run(n_settle, n_record, (bad, None), true);
            assert_eq!(
                one, two,
                "settle {n_settle}, record {n_record}, bad {bad:?}"
            );
            assert_eq!(one.starts_with("error"), bad.is_some(), "{one}");
            if let Some(k) = bad {
                let t = (k as f64 - n_settle as f64) * 1e-3;
                assert!(
                    one.contains(&format!("t = {t:.6} s")) && one.contains("p1_az"),
                    "{one}"
                );
            }
        }
        // Settling for more than three chunks' worth of steps: then the record, or the state
        // diverging while settling (the error at the end of that block, on either path).
        let n_settle = 3 * CHUNK + 50;
        let fine = run(n_settle, 2 * CHUNK + 3, (None, None), false);
        assert!(!fine.starts_with("error"), "{fine}");
        assert_eq!(fine, run(n_settle, 2 * CHUNK + 3, (None, None), true));
        let diverge = Some(2 * CHUNK + 7);
        let one = run(n_settle, 2 * CHUNK + 3, (None, diverge), false);
        assert!(one.starts_with("error") && one.contains("state"), "{one}");
        assert_eq!(one, run(n_settle, 2 * CHUNK + 3, (None, diverge), true));
    }
}
