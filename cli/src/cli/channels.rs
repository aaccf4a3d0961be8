//! `--channels`: which channels of a run's trace go to its CSV and MCAP files.
//!
//! A trace holds every channel at the sample rate (the coach: about 0.8 MB of CSV per simulated
//! second at 1 kHz). A selection is a comma list of patterns, each matching a
//! CSV column name (`centre_az_m_s2`) or a group's MCAP topic (`/carbody/acceleration`), with
//! `*` for any run of characters (`bogie-front_*`). The selected channels keep their order;
//! the run itself, its comfort results and its spectra do not change.

use railride::sim::trace::{RunInfo, RunSummary, TraceLayout, TraceSink};
use railride::{Invalid, Result};

/// A channel selection, parsed from `--channels`.
#[derive(Debug, Clone, PartialEq)]
pub struct Selection {
    patterns: Vec<String>,
}

/// Longest `--channels` value accepted, characters.
const MAX_SELECTION_CHARS: usize = 4096;

impl Selection {
    /// Parses a comma list of patterns; empty patterns are refused.
    pub fn parse(text: &str) -> Result<Self> {
        if text.chars().count() > MAX_SELECTION_CHARS {
            return Err(Invalid::option(
                "--channels",
                text,
                format!("must be at most {MAX_SELECTION_CHARS} characters"),
            )
            .into());
        }
        let patterns: Vec<String> = text.split(',').map(|p| p.trim().to_string()).collect();
        if patterns.iter().any(String::is_empty) {
            return Err(Invalid::option(
                "--channels",
                text,
                "must be a comma list of channel names or topics (`*` matches any characters), none empty",
            )
            .into());
        }
        Ok(Selection { patterns })
    }

    /// The indices of the layout's channels the selection keeps; a pattern that matches no
    /// channel is an error naming the channels there are.
    fn indices(&self, layout: &TraceLayout) -> Result<Vec<usize>> {
        for p in &self.patterns {
            let hit = layout
                .channels
                .iter()
                .any(|c| glob(p, &c.name) || glob(p, c.group.topic()));
            if !hit {
                let mut topics: Vec<&str> = Vec::new();
                for c in &layout.channels {
                    if !topics.contains(&c.group.topic()) {
                        topics.push(c.group.topic());
                    }
                }
                return Err(Invalid::option(
                    "--channels",
                    p,
                    format!(
                        "matches no channel: give CSV column names (e.g. `{}`) or topics ({})",
                        layout.channels.first().map_or("", |c| c.name.as_str()),
                        topics.join(", ")
                    ),
                )
                .into());
            }
        }
        Ok(layout
            .channels
            .iter()
            .enumerate()
            .filter(|(_, c)| {
                self.patterns
                    .iter()
                    .any(|p| glob(p, &c.name) || glob(p, c.group.topic()))
            })
            .map(|(i, _)| i)
            .collect())
    }
}

/// `text` matches `pattern`, where `*` stands for any run of characters (none included).
pub fn glob(pattern: &str, text: &str) -> bool {
    let parts: Vec<&str> = pattern.split('*').collect();
    if parts.len() == 1 {
        return pattern == text;
    }
    let (first, last) = (parts[0], parts[parts.len() - 1]);
    if !text.starts_with(first) || text.len() < first.len() + last.len() || !text.ends_with(last) {
        return false;
    }
    let mut rest = &text[first.len()..text.len() - last.len()];
    for mid in &parts[1..parts.len() - 1] {
        match rest.find(mid) {
            Some(i) => rest = &rest[i + mid.len()..],
            None => return false,
        }
    }
    true
}

/// A sink that passes the selected channels of each sample on to `inner`.
pub struct Selected<'a> {
    selection: &'a Selection,
    inner: &'a mut dyn TraceSink,
    keep: Vec<usize>,
    values: Vec<f64>,
}

impl<'a> Selected<'a> {
    /// `inner` receives only the channels `selection` keeps.
    pub fn new(selection: &'a Selection, inner: &'a mut dyn TraceSink) -> Self {
        Selected {
            selection,
            inner,
            keep: Vec::new(),
            values: Vec::new(),
        }
    }
}

impl TraceSink for Selected<'_> {
    fn begin(&mut self, info: &RunInfo, layout: &TraceLayout) -> Result<()> {
        self.keep = self.selection.indices(layout)?;
        self.values = vec![0.0; self.keep.len()];
        let selected = TraceLayout {
            channels: self
                .keep
                .iter()
                .map(|&i| layout.channels[i].clone())
                .collect(),
            positions: layout.positions.clone(),
            sample_rate_hz: layout.sample_rate_hz,
        };
        self.inner.begin(info, &selected)
    }

    fn sample(&mut self, t_s: f64, values: &[f64]) -> Result<()> {
        for (v, &i) in self.values.iter_mut().zip(&self.keep) {
            *v = values[i];
        }
        self.inner.sample(t_s, &self.values)
    }

    fn finish(&mut self, summary: &RunSummary) -> Result<()> {
        self.inner.finish(summary)
    }

    fn records(&self) -> bool {
        self.inner.records()
    }

    fn spectra(&self) -> bool {
        self.inner.spectra()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn globs() {
        assert!(glob("centre_az_m_s2", "centre_az_m_s2"));
        assert!(!glob("centre_az", "centre_az_m_s2"));
        assert!(glob("bogie-front_*", "bogie-front_bounce_m"));
        assert!(glob("*_az_m_s2", "front-bogie_az_m_s2"));
        assert!(glob("*force*", "primary-1_force_n"));
        assert!(glob("a*b*c", "abc") && glob("a*b*c", "axxbyyc") && !glob("a*b*c", "acb"));
        assert!(glob("*", ""));
        assert!(!glob("ab*ba", "aba"), "head and tail must not overlap");
    }

    #[test]
    fn empty_patterns_are_refused() {
        assert!(Selection::parse("centre_az_m_s2,").is_err());
        assert!(Selection::parse("a,b").is_ok());
    }
}
