//! Outputs: atomic files, CSV traces, MCAP, SVG plots, and the decimation that thins what is
//! written.
//!
//! Every file goes through [`atomic::AtomicFile`] (temporary name, renamed when complete). The
//! trace sinks ([`csv::CsvSink`], [`mcap::McapSink`]) implement [`crate::sim::trace::TraceSink`]
//! and stream: memory does not grow with the length of a run.

pub mod atomic;
pub mod csv;
pub mod decimate;
pub(crate) mod format;
pub mod mcap;
pub mod plot;
pub mod psd_csv;
pub mod record;
