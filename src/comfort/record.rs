//! Comfort of a recorded (measured or simulated) acceleration record with up to three axes:
//! one [`ComfortAccumulator`] per vertical channel, one [`HorizontalAccumulator`] per lateral
//! or longitudinal channel, and the EN 12299 mean comfort `N_MV` when the record has exactly
//! one channel of each axis.

use serde::Serialize;

use crate::comfort::{
    ComfortAccumulator, HorizontalAccumulator, HorizontalComfort, MeanComfort, PositionComfort,
};
use crate::error::{Invalid, Result};
use crate::signal::Weighting;

/// An axis of the vehicle frame (EN 12299: X longitudinal, Y lateral, Z vertical).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Axis {
    /// Longitudinal (Wd).
    X,
    /// Lateral (Wd).
    Y,
    /// Vertical (Wb, Wk, B_S).
    Z,
}

impl Axis {
    /// Parses `x`, `y` or `z` (`field` names the option or argument in the error).
    pub fn parse(text: &str, field: &str) -> Result<Axis> {
        match text {
            "x" => Ok(Axis::X),
            "y" => Ok(Axis::Y),
            "z" => Ok(Axis::Z),
            other => Err(Invalid::option(field, other, "must be one of: x, y, z").into()),
        }
    }

    /// The weightings this axis is filtered with.
    pub fn weightings(self) -> &'static [Weighting] {
        match self {
            Axis::Z => &[Weighting::EnWb, Weighting::IsoWk, Weighting::SperlingBs],
            Axis::X | Axis::Y => &[Weighting::EnWd],
        }
    }
}

/// The lowest sample rate (exclusive) the weightings of `axes` accept, Hz (200 Hz for the
/// EN/ISO weightings, whose 100 Hz band limit must lie below Nyquist).
pub fn min_sample_rate_hz(axes: impl IntoIterator<Item = Axis>) -> f64 {
    axes.into_iter()
        .flat_map(|a| a.weightings().iter())
        .map(|w| w.min_sample_rate_hz())
        .fold(0.0, f64::max)
}

enum Acc {
    Z(Box<ComfortAccumulator>),
    H(Box<HorizontalAccumulator>),
}

/// Streaming evaluation of a record's channels.
pub struct RecordEvaluator {
    channels: Vec<(String, Axis)>,
    accs: Vec<Acc>,
}

/// Comfort indices of a vertical channel.
#[derive(Debug, Clone, Serialize)]
pub struct VerticalResult {
    /// Channel (position) name.
    pub name: String,
    /// Position along the carbody, m, when known (railride's own traces), else `None`.
    pub x_m: Option<f64>,
    /// The indices.
    #[serde(flatten)]
    pub comfort: PositionComfort,
}

/// Comfort statistics of a horizontal channel.
#[derive(Debug, Clone, Serialize)]
pub struct HorizontalResult {
    /// Channel name.
    pub name: String,
    /// `x` or `y`.
    pub axis: Axis,
    /// The statistics.
    #[serde(flatten)]
    pub comfort: HorizontalComfort,
}

/// The comfort of a record.
#[derive(Debug, Clone, Serialize)]
pub struct RecordComfort {
    /// Vertical channels (the same fields as `railride simulate`'s positions).
    pub positions: Vec<VerticalResult>,
    /// Horizontal channels.
    pub horizontal: Vec<HorizontalResult>,
    /// EN 12299 mean comfort, standard method (with exactly one x, one y and one z channel).
    pub mean_comfort: Option<MeanComfort>,
}

impl RecordEvaluator {
    /// An evaluation of `channels` (name, axis) sampled at `fs_hz`; `source` names the record
    /// in error messages.
    pub fn new(channels: &[(String, Axis)], fs_hz: f64, source: &str) -> Result<Self> {
        let accs = channels
            .iter()
            .map(|(name, axis)| {
                let src = format!("{source}: {name}");
                Ok(match axis {
                    Axis::Z => Acc::Z(Box::new(ComfortAccumulator::new(fs_hz)?.with_source(src))),
                    Axis::X | Axis::Y => Acc::H(Box::new(
                        HorizontalAccumulator::new(fs_hz)?.with_source(src),
                    )),
                })
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(RecordEvaluator {
            channels: channels.to_vec(),
            accs,
        })
    }

    /// The channels, in push order.
    pub fn channels(&self) -> &[(String, Axis)] {
        &self.channels
    }

    /// One sample of every channel (m/s², channel order); writes each channel's current
    /// continuous comfort `Cc(t)` (m/s², NaN before the first 5 s) to `cc`.
    pub fn push(&mut self, values: &[f64], cc: &mut [f64]) {
        for ((acc, &v), c) in self.accs.iter_mut().zip(values).zip(cc.iter_mut()) {
            *c = match acc {
                Acc::Z(a) => {
                    a.push(v);
                    a.continuous_comfort().unwrap_or(f64::NAN)
                }
                Acc::H(a) => {
                    a.push(v);
                    a.continuous_comfort().unwrap_or(f64::NAN)
                }
            };
        }
    }

    /// The indices of the samples pushed so far.
    pub fn finish(&self) -> Result<RecordComfort> {
        let mut positions = Vec::new();
        let mut horizontal = Vec::new();
        for ((name, axis), acc) in self.channels.iter().zip(&self.accs) {
            match acc {
                Acc::Z(a) => positions.push(VerticalResult {
                    name: name.clone(),
                    x_m: None,
                    comfort: a.finish()?,
                }),
                Acc::H(a) => horizontal.push(HorizontalResult {
                    name: name.clone(),
                    axis: *axis,
                    comfort: a.finish()?,
                }),
            }
        }
        let one = |axis: Axis| {
            let mut it = horizontal.iter().filter(|h| h.axis == axis);
            match (it.next(), it.next()) {
                (Some(h), None) => Some(h.comfort.a_p95_wd_m_s2),
                _ => None,
            }
        };
        let mean_comfort = match (one(Axis::X), one(Axis::Y), positions.as_slice()) {
            (Some(x), Some(y), [z]) => Some(MeanComfort::from_p95(x, y, z.comfort.a_zp95_wb_m_s2)),
            _ => None,
        };
        Ok(RecordComfort {
            positions,
            horizontal,
            mean_comfort,
        })
    }
}
