//! The comfort positions of a run evaluated together: their weighting filters (Wb, Wk, B_S of
//! every position) run side by side in one [`FilterBank`], a block of samples at a time, then
//! each position's accumulator takes its block of weighted samples, and the positions' raw
//! Welch segments are transformed together, four lanes at a time
//! ([`push_slices_together`]). The same bits as pushing each position's samples into its own
//! [`ComfortAccumulator`] one by one.

use crate::comfort::ComfortAccumulator;
use crate::signal::{FilterBank, WelchAccumulator, WelchLanes, push_slices_together};

/// Filters of several [`ComfortAccumulator`]s side by side, with the scratch for one block of
/// up to `max_block` samples (sized once; `push_block` allocates nothing).
#[derive(Debug, Clone)]
pub struct ComfortGroup {
    /// Lane `3i + f`: position i, filter f = Wb, Wk, B_S.
    bank: FilterBank,
    max_block: usize,
    /// Weighted samples of the block, lane-major (`lanes × max_block`).
    weighted: Vec<f64>,
    /// The positions' raw-acceleration Welch accumulators, taken out of the accumulators
    /// while the group runs (`None` when one had none to give).
    welch: Option<(Vec<WelchAccumulator>, WelchLanes)>,
    /// Whether the accumulators may take their blocks in lockstep (the reference path, one
    /// by one, otherwise: benchmarks).
    lockstep: bool,
}

impl ComfortGroup {
    /// A group taking over the filters (and their current state) and the raw-acceleration
    /// Welch accumulators of `accs`, for blocks of up to `max_block` samples; until
    /// [`finish`](Self::finish) the accumulators are fed only through the group.
    pub fn new(accs: &mut [ComfortAccumulator], max_block: usize) -> ComfortGroup {
        let filters: Vec<_> = accs.iter().flat_map(|a| a.filters()).collect();
        let bank = FilterBank::new(&filters, max_block);
        let mut taken: Vec<Option<WelchAccumulator>> =
            accs.iter_mut().map(|a| a.take_raw_welch()).collect();
        let welch = if taken.iter().all(Option::is_some) && !taken.is_empty() {
            let welch: Vec<WelchAccumulator> = taken.drain(..).flatten().collect();
            let lanes = WelchLanes::new(&welch[0]);
            Some((welch, lanes))
        } else {
            // Not all to take: each stays with its accumulator.
            for (a, w) in accs.iter_mut().zip(taken) {
                a.restore_raw_welch(w);
            }
            None
        };
        ComfortGroup {
            weighted: vec![0.0; bank.lanes() * max_block],
            bank,
            max_block,
            welch,
            lockstep: true,
        }
    }

    /// The group with the accumulators always fed one by one (what the lockstep path is
    /// measured against; the same bits).
    #[doc(hidden)]
    pub fn one_by_one(mut self) -> ComfortGroup {
        self.lockstep = false;
        self
    }

    /// Adds one block: `a(i)` is position i's acceleration samples (m/s², all of one length
    /// ≤ `max_block`), as [`ComfortAccumulator::push_block`] on each accumulator would: writes
    /// position i's Wb-weighted samples into `wb[i·stride ..]` and, when given, `Cc(t)` into
    /// `cc[i·stride ..]`.
    ///
    /// A non-finite sample is noted by its accumulator (its [`finish`](ComfortAccumulator::finish)
    /// fails) as with `push`; the filters of that position are not defined after it (the
    /// time loop stops at the first non-finite sample).
    pub fn push_block<'s>(
        &mut self,
        accs: &mut [ComfortAccumulator],
        a: impl Fn(usize) -> &'s [f64],
        wb: &mut [f64],
        mut cc: Option<&mut [f64]>,
        stride: usize,
    ) {
        let np = accs.len();
        let count = if np == 0 { 0 } else { a(0).len() };
        assert!(count <= self.max_block && count <= stride);
        self.bank.set_inputs(|l| a(l / 3));
        self.bank.process_block(count);
        // Every sample finite and the positions' 5-s windows in step (as they are unless a
        // sample was not finite): the accumulators in lockstep, reading the bank's lanes
        // directly; the same bits.
        let together = self.lockstep
            && cc.is_none()
            && (1..=4).contains(&np)
            && accs.iter().all(|acc| acc.in_step(&accs[0]))
            && (0..np).all(|i| a(i).iter().all(|x| x.is_finite()));
        if together {
            for i in 0..np {
                self.bank
                    .output(3 * i, &mut wb[i * stride..i * stride + count]);
            }
            let (bank, wb) = (&self.bank, &*wb);
            fn go<'a, const N: usize>(
                accs: &mut [ComfortAccumulator],
                a: &impl Fn(usize) -> &'a [f64],
                wb: &[f64],
                stride: usize,
                bank: &FilterBank,
            ) {
                let count = a(0).len();
                let wb = std::array::from_fn(|i| &wb[i * stride..i * stride + count]);
                ComfortAccumulator::push_filtered_together::<N>(
                    accs,
                    std::array::from_fn(a),
                    wb,
                    |sums| bank.add_squares(count, sums.as_flattened_mut()),
                );
            }
            match np {
                1 => go::<1>(accs, &a, wb, stride, bank),
                2 => go::<2>(accs, &a, wb, stride, bank),
                3 => go::<3>(accs, &a, wb, stride, bank),
                _ => go::<4>(accs, &a, wb, stride, bank),
            }
        } else {
            let m = self.max_block;
            for l in 0..3 * np {
                self.bank
                    .output(l, &mut self.weighted[l * m..l * m + count]);
            }
            let w = |l: usize| &self.weighted[l * m..l * m + count];
            for (i, acc) in accs.iter_mut().enumerate() {
                let w = |f: usize| w(3 * i + f);
                let cc_i = cc
                    .as_deref_mut()
                    .map(|c| &mut c[i * stride..i * stride + count]);
                let ai = a(i);
                acc.push_filtered(ai, [w(0), w(1), w(2)], cc_i);
                for ((v, &x), &y) in wb[i * stride..i * stride + count]
                    .iter_mut()
                    .zip(ai)
                    .zip(w(0))
                {
                    *v = if x.is_finite() { y } else { f64::NAN };
                }
            }
        }
        if let Some((welch, lanes)) = self.welch.as_mut() {
            push_slices_together(welch, &a, lanes);
        }
    }

    /// Hands the filters' state back to `accs` (the accumulators that built the group), so
    /// that they continue where the group stopped.
    pub fn finish(&mut self, accs: &mut [ComfortAccumulator]) {
        let mut filters: Vec<_> = accs.iter_mut().flat_map(|a| a.filters_mut()).collect();
        self.bank.store_state(&mut filters);
        if let Some((welch, _)) = self.welch.take() {
            for (a, w) in accs.iter_mut().zip(welch) {
                a.restore_raw_welch(Some(w));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The group against each accumulator alone, bit for bit: with `Cc(t)` asked for (the
    /// accumulators one by one), without (in lockstep), for one to four positions, over uneven
    /// blocks that cross the 5-s blocks and the window's wrap; and with a non-finite sample at
    /// one position (that block, and every later one with the windows out of step, one by one).
    #[test]
    fn group_gives_the_bits_of_each_accumulator_alone() {
        for (np, with_cc, bad) in [
            (3, true, None),
            (3, false, None),
            (1, false, None),
            (4, false, None),
            (3, false, Some((1, 7_000))),
            (2, true, Some((0, 300))),
        ] {
            check_group(np, with_cc, bad);
        }
    }

    /// One case of the test above; `bad`: (position, sample) made NaN.
    fn check_group(np: usize, with_cc: bool, bad: Option<(usize, usize)>) {
        let fs = 1000.0;
        let what = format!("{np} positions, Cc {with_cc}, bad {bad:?}");
        let mut alone: Vec<ComfortAccumulator> = (0..np)
            .map(|_| ComfortAccumulator::new(fs).unwrap())
            .collect();
        let mut grouped = alone.clone();
        let l = 128;
        let mut group = ComfortGroup::new(&mut grouped, l);
        let signal = |i: usize, k: usize| {
            if bad == Some((i, k)) {
                return f64::NAN;
            }
            let t = k as f64 / fs;
            (2.0 * std::f64::consts::PI * (1.0 + i as f64) * t).sin()
                + 0.2 * ((k * 7919 + i * 104_729) % 1000) as f64 / 1000.0
        };
        // The weighted samples of a position with a non-finite sample differ after it (the
        // bank's lane carries the NaN, the filter alone skips it): compared before it only.
        let compared = |i: usize, k: usize| bad.is_none_or(|(j, kb)| i != j || k < kb);
        let total = 12_345;
        let (mut wb, mut cc) = (vec![0.0; np * l], vec![0.0; np * l]);
        let (mut wb1, mut cc1) = (vec![0.0; l], vec![0.0; l]);
        let mut k0 = 0;
        while k0 < total {
            let count = (total - k0).min(l - (k0 / l) % 3); // uneven blocks
            let block: Vec<Vec<f64>> = (0..np)
                .map(|i| (k0..k0 + count).map(|k| signal(i, k)).collect())
                .collect();
            let cc_g = with_cc.then_some(&mut cc[..]);
            group.push_block(&mut grouped, |i| &block[i], &mut wb, cc_g, l);
            for (i, acc) in alone.iter_mut().enumerate() {
                let cc_a = with_cc.then_some(&mut cc1[..count]);
                acc.push_block(&block[i], &mut wb1[..count], cc_a);
                for b in (0..count).filter(|&b| compared(i, k0 + b)) {
                    assert_eq!(wb[i * l + b].to_bits(), wb1[b].to_bits(), "{what}");
                    if with_cc {
                        assert_eq!(cc[i * l + b].to_bits(), cc1[b].to_bits(), "{what}");
                    }
                }
            }
            k0 += count;
        }
        group.finish(&mut grouped);
        for (i, (g, a)) in grouped.iter_mut().zip(&mut alone).enumerate() {
            if bad.is_some_and(|(j, _)| j == i) {
                assert!(g.finish().is_err() && a.finish().is_err(), "{what}");
                continue;
            }
            assert_eq!(g.push(0.5).to_bits(), a.push(0.5).to_bits(), "{what}");
            let (rg, ra) = (g.finish().unwrap(), a.finish().unwrap());
            assert_eq!(rg.rms_m_s2.to_bits(), ra.rms_m_s2.to_bits(), "{what}");
            assert_eq!(rg.n_mvz.to_bits(), ra.n_mvz.to_bits(), "{what}");
            assert_eq!(rg.a_w_iso.to_bits(), ra.a_w_iso.to_bits(), "{what}");
            assert_eq!(rg.wz.to_bits(), ra.wz.to_bits(), "{what}");
            assert_eq!(rg.psd, ra.psd, "{what}");
            assert_eq!(rg.psd_wb, ra.psd_wb, "{what}");
            assert_eq!(rg.block_rms_wb_m_s2, ra.block_rms_wb_m_s2, "{what}");
            assert_eq!(rg.cc_max_m_s2, ra.cc_max_m_s2, "{what}");
            assert_eq!(rg.rms_wb_m_s2.to_bits(), ra.rms_wb_m_s2.to_bits(), "{what}");
            assert_eq!(g.continuous_comfort(), a.continuous_comfort(), "{what}");
        }
    }
}
