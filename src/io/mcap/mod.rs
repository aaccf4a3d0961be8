//! MCAP export of simulation traces, for review in Foxglove (`--mcap FILE`).
//!
//! # File layout
//! - zstd-compressed chunks; schemas in JSON Schema (`jsonschema`, draft 2020-12), messages in
//!   JSON; `log_time = publish_time =` simulated time in integer nanoseconds (rounded).
//! - One topic per [`ChannelGroup`] present in the layout (`/track/input`,
//!   `/carbody/acceleration`, …, `/comfort/continuous`), one message per recorded (decimated)
//!   sample: `{"t_s": 12.345, "centre": 0.12, "centre_wb": 0.10, …}` with the fields
//!   [`Channel::field`]. Continuous comfort fields are left out of the message while undefined
//!   (NaN in the trace: the first 5 s) and are not `required` in their schema (Foxglove accepts
//!   only one `type` per field, so `null` with `["number", "null"]` is not an option). Any
//!   other non-finite value is an error.
//! - One message per comfort position on `/spectrum/<position>` at the end of the run
//!   (`log_time` = time of the last recorded sample):
//!   `{"position", "frequency_hz": [...], "psd": [...], "psd_wb": [...]}`.
//! - A metadata record `railride.run` per run (all [`RunInfo`] fields as strings, plus
//!   `railride_version`, `topic_prefix`, `mcap_rate_hz`), and the vehicle and track files as
//!   attachments (`application/toml`; an identical attachment is written once per file).
//! - In a sweep every run's topics carry its prefix (`/v270/bars-12hz/carbody/acceleration`).
//!
//! # Decimation
//! With [`McapOptions::rate_hz`], samples pass through [`Decimator`] (centred linear-phase FIR,
//! zero delay: a written sample carries the time of the input sample it is centred on);
//! continuous-comfort channels are subsampled without filtering.
//!
//! # Driving it
//! - **One run** (`simulate`): [`McapSink::create`] (checks the path is writable at once), run
//!   the simulation into it, then [`McapSink::close`] — without `close` the file is discarded.
//! - **Several runs in sequence into one file**: one [`McapSink`], [`McapSink::set_prefix`]
//!   before each run's `begin`, `close` after the last.
//! - **A parallel sweep**: [`McapWriter::create`] first (path check), then per run (on any
//!   thread) a spooled sink from [`McapSpooler::sink`] — it encodes and decimates as the run
//!   goes and streams the messages to a temporary file next to the output, so memory stays
//!   bounded — and finally, on one thread, [`McapWriter::append`] each finished sink in run
//!   order and [`McapWriter::close`]. The file is identical whatever the thread count.
//!
//! [`Channel::field`]: crate::sim::trace::Channel::field

mod encode;
mod sink;
mod spool;
mod writer;

use crate::error::{Invalid, Result};
use crate::io::decimate::decimation_factor;

pub use encode::{
    ATTACHMENT_MEDIA_TYPE, MESSAGE_ENCODING, METADATA_NAME, SCHEMA_DIALECT, SCHEMA_ENCODING,
};
pub use sink::McapSink;
pub use writer::{McapSpooler, McapWriter};

/// Options of an MCAP sink.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct McapOptions {
    /// Rate of the written samples, Hz (`--mcap-rate`); `None` writes every recorded sample.
    /// Must divide the sample rate to an integer and not exceed it (checked at `begin`, when
    /// the sample rate is known; use [`check_rate`] to check earlier).
    pub rate_hz: Option<f64>,
    /// Topic prefix of the run, e.g. `/v270/bars-12hz`; empty for `simulate`. Normalised to a
    /// leading slash and no trailing slash.
    pub topic_prefix: String,
}

/// Checks `--mcap-rate` against the sample rate (invalid input: exit 2) before a run starts.
pub fn check_rate(rate_hz: Option<f64>, sample_rate_hz: f64) -> Result<(), Invalid> {
    match rate_hz {
        Some(r) => decimation_factor(sample_rate_hz, r).map(|_| ()),
        None => Ok(()),
    }
}

/// The topic prefix of a sweep run: `/v<speed>/<variant>`, plus `/s<seed>` when the sweep has
/// several seeds, e.g. `/v270/bars-12hz` or `/v162_5/base/s3`. Characters outside
/// `[A-Za-z0-9_-]` become `_`, so that Foxglove message paths need no quoting.
pub fn sweep_prefix(speed_kmh: f64, variant: &str, seed: Option<u64>) -> String {
    let clean = |s: &str| -> String {
        s.chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || c == '_' || c == '-' {
                    c
                } else {
                    '_'
                }
            })
            .collect()
    };
    let mut p = format!("/v{}/{}", clean(&speed_kmh.to_string()), clean(variant));
    if let Some(seed) = seed {
        p.push_str(&format!("/s{seed}"));
    }
    p
}

/// Checks what can be checked before the sample rate is known (rate finite and > 0).
pub(super) fn check_options(options: &McapOptions) -> Result<(), Invalid> {
    match options.rate_hz {
        Some(r) if !(r.is_finite() && r > 0.0) => Err(Invalid::option(
            "mcap_rate_hz",
            r,
            "must be a finite number > 0 Hz",
        )),
        _ => Ok(()),
    }
}

/// Simulated time in integer nanoseconds (rounded; negative times clamp to 0): the messages'
/// `log_time` and `publish_time`.
pub fn log_time_ns(t_s: f64) -> u64 {
    (t_s * 1e9).round().max(0.0) as u64
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The writer and the sinks can move between threads (a sweep's rayon workers).
    #[test]
    fn sinks_are_send() {
        fn send<T: Send>() {}
        fn send_sync<T: Send + Sync>() {}
        send::<McapWriter>();
        send::<McapSink>();
        send_sync::<McapSpooler>();
    }

    /// Sweep prefixes: integer and fractional speeds, seeds, unsafe characters.
    #[test]
    fn sweep_prefixes() {
        assert_eq!(sweep_prefix(270.0, "bars-12hz", None), "/v270/bars-12hz");
        assert_eq!(sweep_prefix(162.5, "base", Some(3)), "/v162_5/base/s3");
        assert_eq!(
            sweep_prefix(100.0, "bars 8 Hz/x", None),
            "/v100/bars_8_Hz_x"
        );
    }

    /// Nanosecond times round to the nearest integer.
    #[test]
    fn nanoseconds() {
        assert_eq!(log_time_ns(0.0), 0);
        assert_eq!(log_time_ns(1e-3), 1_000_000);
        assert_eq!(log_time_ns(3600.0), 3_600_000_000_000);
        assert_eq!(log_time_ns(0.1 + 0.2), 300_000_000);
    }
}
