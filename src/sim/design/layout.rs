//! The bar layout searched beside the diameter: the anchor pair and the bars' offset below the
//! carbody's neutral axis.
//!
//! - `--anchors A:B:STEP` places the anchor pair symmetrically about the carbody centre,
//!   `x1,2 = L/2 ∓ h`, for half-spacings `h` from `A` to `B`: on a coach the bars stiffen the
//!   span between the supports, so they stay on the carbody (`h ≤ L/2`) and, on bogies, between
//!   or over the pivots (`h ≤ a_c`). Without it the file's anchors are kept (one layout).
//! - `--offset A:B:STEP`, the offset `e > 0` below the neutral axis (at most 10 m: the carbody
//!   model carries no section depth, so only a typo is caught). Without it the file's offset.
//! - The bar length `x2 − x1` (and so `k_bar = EA/L`, the bars' mass and the Euler length)
//!   follows the anchors in [`BarParams::sized`]; the anchorage stiffness per anchor is the
//!   file's (given, or computed from `[bars.anchorage]` at the file's offset) for every layout.

use serde::Serialize;

use crate::error::{Invalid, Result};
use crate::model::params::{BarParams, Supports, VehicleParams};

/// One anchor pair and offset.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Layout {
    /// Front anchor section, m.
    pub x1_m: f64,
    /// Rear anchor section, m.
    pub x2_m: f64,
    /// Offset below the neutral axis, m.
    pub offset_m: f64,
}

impl Layout {
    /// The file's layout of `bars`.
    pub fn of(bars: &BarParams) -> Layout {
        Layout {
            x1_m: bars.x1_m,
            x2_m: bars.x2_m,
            offset_m: bars.offset_m,
        }
    }

    /// `bars` with this layout (unsized: [`BarParams::sized`] makes the length follow).
    pub fn apply(&self, bars: &BarParams) -> BarParams {
        let mut b = bars.clone();
        b.x1_m = self.x1_m;
        b.x2_m = self.x2_m;
        b.offset_m = self.offset_m;
        b
    }
}

/// Parses a grid `A:B:STEP` (or a single value `A`) of option `field`: finite, `A ≤ B`,
/// `STEP > 0`, at most 1000 points, every point in `[min, max]` (`min` excluded when
/// `min_open`).
pub fn parse_grid(
    field: &str,
    text: &str,
    unit: &str,
    (min, min_open, max): (f64, bool, f64),
) -> Result<Vec<f64>> {
    let bad = |rule: String| Invalid::option(field, text, rule);
    let nums: Vec<f64> = text
        .split(':')
        .map(|p| p.trim().parse::<f64>())
        .collect::<std::result::Result<_, _>>()
        .map_err(|_| bad(format!("must be A:B:STEP or one value ({unit})")))?;
    let (a, b, step) = match nums.as_slice() {
        [a] => (*a, *a, 1.0),
        [a, b, step] => (*a, *b, *step),
        _ => return Err(bad(format!("must be A:B:STEP or one value ({unit})")).into()),
    };
    if !(a.is_finite() && b.is_finite() && step.is_finite()) {
        return Err(bad("must be finite numbers".into()).into());
    }
    if step <= 0.0 {
        return Err(bad(format!("STEP must be > 0 {unit}")).into());
    }
    if b < a {
        return Err(bad("empty range: B must be ≥ A".into()).into());
    }
    if a < min || (min_open && a == min) || b > max {
        let lo = if min_open { ">" } else { "≥" };
        let hi = if max.is_finite() {
            format!(" and ≤ {max} {unit}")
        } else {
            String::new()
        };
        return Err(bad(format!("every value must be {lo} {min} {unit}{hi}")).into());
    }
    let count = ((b - a) / step + 1e-9).floor() + 1.0;
    if count > 1000.0 {
        return Err(bad("more than 1000 values: use a larger STEP".into()).into());
    }
    Ok((0..count as usize).map(|i| a + step * i as f64).collect())
}

/// The layouts searched: anchors (outer) × offsets (inner), from the options `anchors` (the
/// half-spacing grid, m) and `offset` (m), each defaulting to the file's value of `bars`.
pub fn layouts(
    params: &VehicleParams,
    bars: &BarParams,
    anchors: Option<&str>,
    offset: Option<&str>,
) -> Result<Vec<Layout>> {
    let length = params.carbody.length_m();
    let centre = length / 2.0;
    let pairs: Vec<(f64, f64)> = match anchors {
        None => vec![(bars.x1_m, bars.x2_m)],
        Some(text) => {
            let (limit, what) = match &params.supports {
                Supports::Bogies(b) if b.half_pivot_m < centre => (
                    b.half_pivot_m,
                    "the anchors must lie between or over the bogie pivots",
                ),
                _ => (centre, "the anchors must lie on the carbody"),
            };
            let h = parse_grid(
                "anchor_half_spacing_m",
                text,
                "m",
                (0.0, true, f64::INFINITY),
            )?;
            if let Some(&worst) = h.last()
                && worst > limit
            {
                return Err(Invalid::option(
                    "anchor_half_spacing_m",
                    text,
                    format!(
                        "{what} (half-spacing about the carbody centre ≤ {limit} m); {worst} m is not"
                    ),
                )
                .into());
            }
            h.iter().map(|&h| (centre - h, centre + h)).collect()
        }
    };
    let offsets = match offset {
        None => vec![bars.offset_m],
        Some(text) => parse_grid("bar_offset_m", text, "m", (0.0, true, 10.0))?,
    };
    Ok(pairs
        .iter()
        .flat_map(|&(x1_m, x2_m)| {
            offsets.iter().map(move |&offset_m| Layout {
                x1_m,
                x2_m,
                offset_m,
            })
        })
        .collect())
}
