//! A measured frequency-response curve (`[[target]] kind = "frf_curve"`, `file = …`): a CSV of
//! frequency (Hz), magnitude (the response's unit per newton, e.g. m/(N·s²) for an accelerance)
//! and an optional phase (degrees), as `railride frf --csv` writes it
//! (`frequency_hz,magnitude,phase_deg`).
//!
//! Untrusted bytes: the file is bounded ([`MAX_CURVE_BYTES`], [`MAX_CURVE_ROWS`]) and every
//! error names the file, the row (its line) and the field: a row of 2 or 3 columns, all finite
//! numbers, frequencies strictly increasing and positive, magnitudes positive (the fit compares
//! logarithms). One optional header line (no number in it); blank lines and `#` comments are
//! skipped.

use std::path::Path;

use crate::error::{Invalid, Result};

/// Largest curve file read, bytes: 64 MiB is a million rows of three numbers in full
/// precision, a thousand times a measured FRF's usual few thousand lines.
pub const MAX_CURVE_BYTES: u64 = 64 << 20;
/// Most data rows: each is a model frequency response evaluated at every fit iteration, so a
/// curve is a few hundred to a few thousand points; 100 000 bounds the work of one evaluation.
pub const MAX_CURVE_ROWS: usize = 100_000;

/// The column names, for messages.
const NAMES: [&str; 3] = ["frequency_hz", "magnitude", "phase_deg"];

/// The row's fields as finite numbers (missing phase 0); `at` names a field of the row.
fn numbers(fields: &[&str], source: &str, at: &dyn Fn(&str) -> String) -> Result<[f64; 3]> {
    let mut values = [0.0; 3];
    for (k, f) in fields.iter().enumerate() {
        let v = f.parse::<f64>().map_err(|_| {
            Invalid::new(
                source,
                at(NAMES[k]),
                format!("`{}`", crate::error::shorten(f, 40)),
                "must be a number",
            )
        })?;
        if !v.is_finite() {
            return Err(Invalid::new(source, at(NAMES[k]), v, "must be finite").into());
        }
        values[k] = v;
    }
    Ok(values)
}

/// A row's rules: frequency positive and above the row before's (`prev`), magnitude positive.
fn check_row(
    f: f64,
    m: f64,
    prev: Option<f64>,
    source: &str,
    at: &dyn Fn(&str) -> String,
) -> Result<()> {
    if f <= 0.0 {
        return Err(Invalid::new(source, at(NAMES[0]), f, "must be > 0 Hz").into());
    }
    if let Some(prev) = prev
        && f <= prev
    {
        return Err(Invalid::new(
            source,
            at(NAMES[0]),
            f,
            format!("frequencies must increase strictly (the row before is at {prev} Hz)"),
        )
        .into());
    }
    if m <= 0.0 {
        return Err(Invalid::new(
            source,
            at(NAMES[1]),
            m,
            "must be > 0 (the fit compares the logarithms of the magnitudes)",
        )
        .into());
    }
    Ok(())
}

/// A measured frequency-response curve as read.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredCurve {
    /// Frequencies, Hz, positive and strictly increasing.
    pub frequency_hz: Vec<f64>,
    /// Magnitudes (> 0), in the unit of the response per newton.
    pub magnitude: Vec<f64>,
    /// Phases, degrees, when the file has a third column.
    pub phase_deg: Option<Vec<f64>>,
    /// The line number (1-based) of each data row, for messages.
    pub line: Vec<usize>,
}

impl MeasuredCurve {
    /// Reads the curve at `path` (see the module docs).
    pub fn read(path: &Path) -> Result<MeasuredCurve> {
        let text = crate::input::read_text(path, MAX_CURVE_BYTES, "FRF curve file")?;
        MeasuredCurve::parse(&text, &path.display().to_string())
    }

    /// Parses CSV text; `source` names it in errors.
    pub fn parse(text: &str, source: &str) -> Result<MeasuredCurve> {
        let mut curve = MeasuredCurve {
            frequency_hz: Vec::new(),
            magnitude: Vec::new(),
            phase_deg: None,
            line: Vec::new(),
        };
        let mut phases: Vec<f64> = Vec::new();
        let mut columns: Option<usize> = None;
        let mut seen_line = false;
        for (number, raw) in text.lines().enumerate() {
            let line = raw.trim();
            if line.is_empty() || line.starts_with('#') {
                continue;
            }
            let first = !seen_line;
            seen_line = true;
            let fields: Vec<&str> = line.split(',').map(str::trim).collect();
            if first && fields.iter().all(|f| f.parse::<f64>().is_err()) {
                continue; // header
            }
            let row = curve.frequency_hz.len() + 1;
            let at = |name: &str| format!("row {row} (line {}).{name}", number + 1);
            let shown = || format!("`{}`", crate::error::shorten(line, 60));
            if fields.len() != 2 && fields.len() != 3 {
                return Err(Invalid::new(
                    source,
                    format!("row {row} (line {})", number + 1),
                    shown(),
                    "must have 2 or 3 columns: frequency_hz,magnitude[,phase_deg]",
                )
                .into());
            }
            match columns {
                None => columns = Some(fields.len()),
                Some(c) if c != fields.len() => {
                    return Err(Invalid::new(
                        source,
                        format!("row {row} (line {})", number + 1),
                        shown(),
                        format!("has {} columns, the rows before it {c}", fields.len()),
                    )
                    .into());
                }
                Some(_) => {}
            }
            if curve.frequency_hz.len() >= MAX_CURVE_ROWS {
                return Err(Invalid::new(
                    source,
                    "rows",
                    format!("more than {MAX_CURVE_ROWS}"),
                    format!("a measured FRF curve has at most {MAX_CURVE_ROWS} rows"),
                )
                .into());
            }
            let values = numbers(&fields, source, &at)?;
            let [f, m, p] = values;
            check_row(f, m, curve.frequency_hz.last().copied(), source, &at)?;
            curve.frequency_hz.push(f);
            curve.magnitude.push(m);
            curve.line.push(number + 1);
            if fields.len() == 3 {
                phases.push(p);
            }
        }
        if curve.frequency_hz.len() < 2 {
            return Err(Invalid::new(
                source,
                "rows",
                curve.frequency_hz.len(),
                "a measured FRF curve needs at least 2 data rows",
            )
            .into());
        }
        if columns == Some(3) {
            curve.phase_deg = Some(phases);
        }
        Ok(curve)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A curve as `railride frf --csv` writes it reads back with its header skipped.
    #[test]
    fn reads_frf_csv() {
        let c = MeasuredCurve::parse(
            "frequency_hz,magnitude,phase_deg\n1.0,2.0,-10\n# note\n\n2.0,3.0,20\n",
            "c.csv",
        )
        .unwrap();
        assert_eq!(c.frequency_hz, vec![1.0, 2.0]);
        assert_eq!(c.magnitude, vec![2.0, 3.0]);
        assert_eq!(c.phase_deg, Some(vec![-10.0, 20.0]));
        assert_eq!(c.line, vec![2, 5]);
        let c = MeasuredCurve::parse("1,2\n3,4\n", "c.csv").unwrap();
        assert_eq!(c.phase_deg, None);
    }

    /// Each broken rule is named with the file, the row and the field.
    #[test]
    fn errors_name_file_row_field() {
        let cases = [
            (
                "f,m\n1,2\n1,3\n",
                "row 2 (line 3).frequency_hz",
                "increase strictly",
            ),
            ("1,2\n2,x\n", "row 2 (line 2).magnitude", "must be a number"),
            ("1,2\n2,0\n", "row 2 (line 2).magnitude", "> 0"),
            ("1,2,3\n2,3\n", "row 2 (line 2)", "columns"),
            ("1\n", "row 1 (line 1)", "2 or 3 columns"),
            ("1,2\n", "rows", "at least 2"),
            ("0,2\n1,2\n", "row 1 (line 1).frequency_hz", "> 0 Hz"),
            ("1,2,inf\n2,2,0\n", "row 1 (line 1).phase_deg", "finite"),
        ];
        for (text, field, rule) in cases {
            let e = MeasuredCurve::parse(text, "m.csv").unwrap_err();
            let crate::Error::Invalid(inv) = e else {
                panic!("{text:?}: not invalid input");
            };
            assert_eq!(inv.source, "m.csv", "{text:?}");
            assert_eq!(inv.field, field, "{text:?}");
            assert!(inv.rule.contains(rule), "{text:?}: {}", inv.rule);
        }
    }

    proptest::proptest! {
        /// Hostile text never panics the reader: it is read or refused as invalid input.
        #[test]
        fn hostile_text_never_panics(bytes in proptest::collection::vec(proptest::prelude::any::<u8>(), 0..400)) {
            let text = String::from_utf8_lossy(&bytes);
            if let Err(e) = MeasuredCurve::parse(&text, "h.csv") {
                proptest::prop_assert!(matches!(e, crate::Error::Invalid(_)));
            }
        }

        /// Text made of CSV-like pieces (digits, commas, signs, newlines) never panics either,
        /// and what it accepts obeys the rules.
        #[test]
        fn csv_like_text_never_panics(text in "[0-9.,eE+\\-# \nnaif]{0,300}") {
            if let Ok(c) = MeasuredCurve::parse(&text, "h.csv") {
                proptest::prop_assert!(c.frequency_hz.windows(2).all(|w| w[0] < w[1]));
                proptest::prop_assert!(c.magnitude.iter().all(|m| *m > 0.0 && m.is_finite()));
            }
        }
    }
}
