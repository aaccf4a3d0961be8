//! The bars' run summary: axial force and stress statistics, the compressive peak against the
//! Euler load, and fatigue from the rainflow-counted stress history.
//!
//! Every time-domain run of a vehicle with (elastic) bars keeps a [`BarMonitor`], fed the
//! `/bars/force` channels sample by sample by the run's loop (which computes those outputs
//! even without a recording sink; buffers sized once before the loop).
//! - rms and peak |F|, the peak tension and compression, the peak |σ| (`σ = F/A`);
//! - the Euler load of a bar between its anchors `P_E = π²·E·I/(K·L)²`, `L = x2 − x1`, `K` the
//!   effective length factor (`buckling_length_factor`, default 1: pinned–pinned ends); the
//!   margin `P_E/|F_c,max|`;
//! - rainflow counting of σ (ASTM E1049-85 §5.4.4, [`rainflow`]), a stress-range histogram,
//!   and Miner's damage for the EN 1993-1-9 curve of the detail category ([`fatigue`]), scaled
//!   to one hour of running: `D_h = D·3600 s/T`.
//!
//! The forces are the dynamic part about the static equilibrium on the track's first elevation
//! (the bars carry no static load from the carbody's weight in this linear model's reference).

pub mod fatigue;
pub mod rainflow;

use serde::Serialize;

use crate::model::params::BarParams;

/// Bins of the stress-range histogram.
pub const HISTOGRAM_BINS: usize = 20;

/// One bin of the stress-range histogram.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct RangeBin {
    /// Lower edge of the range, Pa.
    pub from_pa: f64,
    /// Upper edge, Pa.
    pub to_pa: f64,
    /// Cycles counted (half cycles count 0.5).
    pub cycles: f64,
}

/// The bars' results of one run (every one of the `count` identical bars).
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct BarResult {
    /// Number of bars (each carries these forces).
    pub count: u32,
    /// rms of the axial force, N.
    pub force_rms_n: f64,
    /// Peak |F|, N.
    pub force_peak_n: f64,
    /// Peak tension, N (≥ 0).
    pub tension_peak_n: f64,
    /// Peak compression, N (≥ 0).
    pub compression_peak_n: f64,
    /// Peak |σ|, Pa (when the section is known).
    pub stress_peak_pa: Option<f64>,
    /// rms of σ, Pa.
    pub stress_rms_pa: Option<f64>,
    /// Yield strength given, Pa, and its ratio to the peak stress.
    pub yield_margin: Option<f64>,
    /// Euler load between the anchors `π²EI/(K·L)²`, N.
    pub euler_load_n: Option<f64>,
    /// Effective length factor `K`.
    pub buckling_length_factor: f64,
    /// Euler load over the peak compression (∞ without compression).
    pub buckling_margin: Option<f64>,
    /// EN 1993-1-9 detail category, MPa.
    pub detail_category_mpa: f64,
    /// Rainflow stress-range histogram (`HISTOGRAM_BINS` equal bins up to the largest range).
    pub stress_ranges: Vec<RangeBin>,
    /// Cycles counted in all.
    pub cycles: f64,
    /// Miner's damage sum of the record.
    pub damage: f64,
    /// Miner's damage per hour of running.
    pub damage_per_hour: f64,
}

/// Collects the bar channels of a run.
pub struct BarMonitor {
    bars: BarParams,
    stress: bool,
    n: usize,
    sum_sq: f64,
    sum_sq_stress: f64,
    max: f64,
    min: f64,
    max_abs_stress: f64,
    rainflow: rainflow::Rainflow,
    duration_s: f64,
}

impl BarMonitor {
    /// A monitor for `bars` over a record of `samples` samples lasting `duration_s`; `stress`:
    /// whether the stress is recorded too.
    pub fn new(bars: &BarParams, samples: usize, duration_s: f64, stress: bool) -> Self {
        BarMonitor {
            bars: bars.clone(),
            stress,
            n: 0,
            sum_sq: 0.0,
            sum_sq_stress: 0.0,
            max: f64::NEG_INFINITY,
            min: f64::INFINITY,
            max_abs_stress: 0.0,
            rainflow: rainflow::Rainflow::with_capacity(samples),
            duration_s,
        }
    }

    /// One sample: the force (N) and, when recorded, the stress (Pa).
    pub fn push(&mut self, f: f64, stress: Option<f64>) {
        self.n += 1;
        self.sum_sq += f * f;
        self.max = self.max.max(f);
        self.min = self.min.min(f);
        if let Some(s) = stress {
            self.sum_sq_stress += s * s;
            self.max_abs_stress = self.max_abs_stress.max(s.abs());
            self.rainflow.push(s);
        } else {
            self.rainflow.push(f);
        }
    }

    /// The results (`None` without samples).
    pub fn result(self) -> Option<BarResult> {
        if self.n == 0 {
            return None;
        }
        let n = self.n as f64;
        let compression = (-self.min).max(0.0);
        let euler = self.bars.euler_load_n();
        let category = self.bars.section.fatigue_detail_category_mpa;
        let has_stress = self.stress;
        let counted = self.rainflow.finish();
        let (ranges, cycles, damage) = if has_stress {
            let curve = fatigue::SnCurve::en1993(category);
            let top = counted.iter().map(|c| c.range).fold(0.0, f64::max);
            let width = if top > 0.0 {
                top / HISTOGRAM_BINS as f64
            } else {
                1.0
            };
            let mut bins: Vec<RangeBin> = (0..HISTOGRAM_BINS)
                .map(|i| RangeBin {
                    from_pa: width * i as f64,
                    to_pa: width * (i + 1) as f64,
                    cycles: 0.0,
                })
                .collect();
            for c in &counted {
                let i = ((c.range / width) as usize).min(HISTOGRAM_BINS - 1);
                bins[i].cycles += c.count;
            }
            (
                bins,
                counted.iter().map(|c| c.count).sum(),
                curve.damage(&counted),
            )
        } else {
            (Vec::new(), 0.0, 0.0)
        };
        let stress_peak = has_stress.then_some(self.max_abs_stress);
        Some(BarResult {
            count: self.bars.count,
            force_rms_n: (self.sum_sq / n).sqrt(),
            force_peak_n: self.max.abs().max(self.min.abs()),
            tension_peak_n: self.max.max(0.0),
            compression_peak_n: compression,
            stress_peak_pa: stress_peak,
            stress_rms_pa: has_stress.then(|| (self.sum_sq_stress / n).sqrt()),
            yield_margin: self
                .bars
                .section
                .yield_strength_pa
                .zip(stress_peak)
                .map(|(fy, s)| fy / s),
            euler_load_n: euler,
            buckling_length_factor: self.bars.section.buckling_length_factor,
            buckling_margin: euler.map(|pe| pe / compression),
            detail_category_mpa: category,
            stress_ranges: ranges,
            cycles,
            damage,
            damage_per_hour: if self.duration_s > 0.0 {
                damage * 3600.0 / self.duration_s
            } else {
                0.0
            },
        })
    }
}
