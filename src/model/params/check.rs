//! Field checks: finite, positive, ratios, positions on the carbody.

use crate::error::{Invalid, Result};

/// Field checks against the file they came from.
pub(super) struct Check<'a> {
    pub source: &'a str,
}

impl Check<'_> {
    pub(super) fn err(&self, field: &str, value: impl std::fmt::Display, rule: &str) -> Invalid {
        Invalid::new(self.source, field, value, rule)
    }
    pub(super) fn finite(&self, field: &str, v: f64) -> Result<f64> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.err(field, v, "must be a finite number").into())
        }
    }
    pub(super) fn positive(&self, field: &str, v: f64) -> Result<f64> {
        self.finite(field, v)?;
        if v > 0.0 {
            Ok(v)
        } else {
            Err(self.err(field, v, "must be > 0").into())
        }
    }
    pub(super) fn non_negative(&self, field: &str, v: f64) -> Result<f64> {
        self.finite(field, v)?;
        if v >= 0.0 {
            Ok(v)
        } else {
            Err(self.err(field, v, "must be >= 0").into())
        }
    }
    pub(super) fn ratio(&self, field: &str, v: f64) -> Result<f64> {
        self.non_negative(field, v)?;
        if v < 1.0 {
            Ok(v)
        } else {
            Err(self.err(field, v, "must be < 1").into())
        }
    }
    pub(super) fn on_body(&self, field: &str, v: f64, length: f64) -> Result<f64> {
        self.finite(field, v)?;
        if (0.0..=length).contains(&v) {
            Ok(v)
        } else {
            Err(self
                .err(
                    field,
                    v,
                    &format!("must lie on the carbody, 0 <= x <= L = {length} m"),
                )
                .into())
        }
    }
    pub(super) fn opt_positive(&self, field: &str, v: Option<f64>) -> Result<Option<f64>> {
        v.map(|v| self.positive(field, v)).transpose()
    }
    pub(super) fn ratios(&self, field: &str, v: &Option<Vec<f64>>) -> Result<Vec<f64>> {
        let mut out = Vec::new();
        for (i, &z) in v.iter().flatten().enumerate() {
            out.push(self.ratio(&format!("{field}[{i}]"), z)?);
        }
        Ok(out)
    }
}
