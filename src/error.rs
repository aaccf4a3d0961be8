//! The crate error and the shared "invalid input" record.
//!
//! One [`Error`] for the whole library, with a few kinds: invalid input ([`Invalid`]: where the
//! value came from, the field, the value and the rule it breaks), a numerical failure (which
//! computation failed), a non-finite result (which quantity, when), and I/O (which file, what
//! failed). The CLI maps invalid input to exit status 2 and everything else to 1.

use std::fmt;
use std::path::{Path, PathBuf};

/// The source of an invalid option (the CLI turns it into `command line` and the field into
/// its flag).
pub const OPTIONS: &str = "options";

/// A value that breaks a rule: where it came from, which field, the value, and the rule.
#[derive(Debug, Clone, PartialEq)]
pub struct Invalid {
    /// Where the value came from: a file path, or [`OPTIONS`] for run and sweep options.
    pub source: String,
    /// The field, e.g. `carbody.length_m` or `speed_kmh` (never a command-line flag).
    pub field: String,
    /// The offending value as written (or a short description of it).
    pub value: String,
    /// The rule it breaks, e.g. `must be > 0`.
    pub rule: String,
}

impl Invalid {
    /// A new invalid-input record.
    pub fn new(
        source: impl Into<String>,
        field: impl Into<String>,
        value: impl fmt::Display,
        rule: impl Into<String>,
    ) -> Self {
        Invalid {
            source: source.into(),
            field: shorten(&field.into(), MAX_FIELD_CHARS),
            value: short_value(&value.to_string()),
            rule: shorten_quoted(&rule.into()),
        }
    }

    /// An invalid run or sweep option. `field` is the option's field name (`speed_kmh`,
    /// `sample_rate_hz`); the CLI maps it to its flag.
    pub fn option(
        field: impl Into<String>,
        value: impl fmt::Display,
        rule: impl Into<String>,
    ) -> Self {
        Invalid::new(OPTIONS, field, value, rule)
    }
}

/// Longest field name echoed in a message, characters.
const MAX_FIELD_CHARS: usize = 80;
/// Longest value echoed in a message, characters.
const MAX_VALUE_CHARS: usize = 80;

/// `text` cut to at most `max` characters, keeping its head and tail around an ellipsis that
/// says how much was left out (a 1 MB key must not be echoed in full).
pub fn shorten(text: &str, max: usize) -> String {
    let n = text.chars().count();
    if n <= max {
        return text.to_string();
    }
    let keep = max.saturating_sub(24) / 2;
    let head: String = text.chars().take(keep).collect();
    let tail: String = text.chars().skip(n - keep).collect();
    format!("{head}…({} characters)…{tail}", n - 2 * keep)
}

/// A value as echoed: a number written with hundreds of digits (`1e308` printed by `{}`) is
/// given in scientific notation, anything else long is shortened.
fn short_value(text: &str) -> String {
    if text.len() > 24
        && let Ok(v) = text.parse::<f64>()
    {
        return format!("{v:e}");
    }
    shorten(text, MAX_VALUE_CHARS)
}

/// A rule with every `quoted` name in it shortened (parser messages quote the offending key).
fn shorten_quoted(rule: &str) -> String {
    if rule.len() <= 2 * MAX_FIELD_CHARS {
        return rule.to_string();
    }
    rule.split('`')
        .enumerate()
        .map(|(i, part)| {
            if i % 2 == 1 {
                shorten(part, MAX_FIELD_CHARS)
            } else {
                shorten(part, 20 * MAX_FIELD_CHARS)
            }
        })
        .collect::<Vec<_>>()
        .join("`")
}

impl fmt::Display for Invalid {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}: field `{}` = {}: {}",
            self.source, self.field, self.value, self.rule
        )
    }
}

impl std::error::Error for Invalid {}

/// Any error railride can report.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Invalid input: exit status 2.
    #[error("{0}")]
    Invalid(#[from] Invalid),
    /// A numerical step failed (an eigenproblem, a linear solve, a non-finite response).
    #[error("numerical failure: {what}")]
    Numerical {
        /// What failed, e.g. `carbody eigenproblem (mass matrix not positive definite)`.
        what: String,
    },
    /// A run produced a non-finite value.
    #[error(
        "non-finite value of `{quantity}` at t = {time_s:.6} s (the model or its input is unstable or ill-conditioned)"
    )]
    NonFinite {
        /// Simulated time since the start of the record (negative during settling), s.
        time_s: f64,
        /// The channel or state quantity.
        quantity: String,
    },
    /// A value given to an output is not finite (only continuous-comfort channels may be
    /// undefined).
    #[error("{}: channel `{channel}` = {value} at t = {t_s} s: recorded values must be finite", path.display())]
    NonFiniteRecord {
        /// The output being written.
        path: PathBuf,
        /// The channel's CSV name.
        channel: String,
        /// The value.
        value: f64,
        /// Simulated time of the sample, s.
        t_s: f64,
    },
    /// A file could not be read.
    #[error("{}: cannot read: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// Writing a file failed part-way.
    #[error("{}: write failed: {}", path.display(), describe(source))]
    Write {
        /// The requested output path.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The MCAP writer failed.
    #[error("{}: MCAP write failed: {}", path.display(), describe_mcap(source))]
    Mcap {
        /// The requested output path.
        path: PathBuf,
        /// The cause.
        source: Box<::mcap::McapError>,
    },
    /// Drawing a plot failed.
    #[error("{}: plot failed: {message}", path.display())]
    Plot {
        /// The requested output path.
        path: PathBuf,
        /// The cause, as the plotting library reports it.
        message: String,
    },
    /// An output was driven against its contract (sample before `begin`, wrong number of
    /// values, times not increasing, duplicate field names): a bug in the caller.
    #[error("{}: {message}", path.display())]
    Protocol {
        /// The output being written.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
}

/// An I/O error in words; a full disk says so first.
fn describe(e: &std::io::Error) -> String {
    match e.kind() {
        std::io::ErrorKind::StorageFull => format!("the disk is full ({e}); nothing was left"),
        std::io::ErrorKind::Interrupted => {
            "interrupted; the temporary file was removed".to_string()
        }
        _ => e.to_string(),
    }
}

/// An MCAP writer's error in words: its I/O errors as [`describe`] says them (a full disk).
fn describe_mcap(e: &::mcap::McapError) -> String {
    match e {
        ::mcap::McapError::Io(io) => describe(io),
        other => other.to_string(),
    }
}

impl Error {
    /// True when the error is bad input (the CLI exits with status 2). A file that cannot be
    /// read is bad input too.
    pub fn is_invalid_input(&self) -> bool {
        matches!(self, Error::Invalid(_) | Error::Read { .. })
    }

    /// The invalid-input record, when the error is one (the CLI rewrites option fields into
    /// flags through it).
    pub fn invalid_mut(&mut self) -> Option<&mut Invalid> {
        match self {
            Error::Invalid(i) => Some(i),
            _ => None,
        }
    }

    /// Process exit status for this error: 2 for invalid input, 1 otherwise.
    pub fn exit_code(&self) -> i32 {
        if self.is_invalid_input() { 2 } else { 1 }
    }

    /// A numerical failure: `what` says which computation failed.
    pub fn numerical(what: impl Into<String>) -> Self {
        Error::Numerical { what: what.into() }
    }

    /// A failed write to `path`.
    pub fn write(path: &Path, source: std::io::Error) -> Self {
        Error::Write {
            path: path.to_path_buf(),
            source,
        }
    }

    /// A failed MCAP write to `path`.
    pub fn mcap(path: &Path, source: ::mcap::McapError) -> Self {
        Error::Mcap {
            path: path.to_path_buf(),
            source: Box::new(source),
        }
    }

    /// An output used against its contract.
    pub fn protocol(path: &Path, message: impl Into<String>) -> Self {
        Error::Protocol {
            path: path.to_path_buf(),
            message: message.into(),
        }
    }
}

/// Result with the crate error.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Parses a TOML data file into its spec type. A broken rule names the field by its path in
/// the file (`carbody.elements`, `variant[2].name`, `psd.a_v_m_rad`), the value as written with
/// its line, and the parser's rule; `what` says which kind of file it must be.
pub fn parse_toml<T: serde::de::DeserializeOwned>(
    text: &str,
    source: &str,
    what: &str,
) -> Result<T> {
    let de = match toml::Deserializer::parse(text) {
        Ok(de) => de,
        Err(e) => return Err(toml_invalid(text, source, what, &e, None).into()),
    };
    serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        let path = (path != "." && !path.is_empty()).then_some(path);
        toml_invalid(text, source, what, e.inner(), path).into()
    })
}

fn toml_invalid(
    text: &str,
    source: &str,
    what: &str,
    e: &toml::de::Error,
    path: Option<String>,
) -> Invalid {
    let msg = e.message().trim().to_string();
    let quoted = msg.split('`').nth(1).map(str::to_string);
    let span = e.span().filter(|r| r.start <= r.end && r.end <= text.len());
    // The key on the error's line, when it is a `key = value` line.
    let line_key = span.as_ref().and_then(|r| {
        let start = text[..r.start].rfind('\n').map_or(0, |i| i + 1);
        let end = text[start..].find('\n').map_or(text.len(), |i| start + i);
        text[start..end]
            .split_once('=')
            .map(|(k, _)| k.trim().to_string())
            .filter(|k| !k.is_empty() && !k.starts_with('['))
    });
    let missing = msg.starts_with("missing field");
    // An internally tagged table (`[psd]`, chosen by its `type`) reports a wrongly typed value
    // at the table's header: find the key whose value the message quotes.
    let (path, span) = match (&path, &span) {
        (Some(p), Some(r)) if text[r.clone()].trim_start().starts_with('[') => {
            match key_in_table(text, r.end, &msg) {
                Some((key, start, end)) => (Some(format!("{p}.{key}")), Some(start..end)),
                None => (path.clone(), span.clone()),
            }
        }
        _ => (path.clone(), span.clone()),
    };
    let line_no = span
        .as_ref()
        .map(|r| text[..r.start].matches('\n').count() + 1);
    let field = match (path, missing.then_some(quoted.clone()).flatten()) {
        (Some(p), Some(name)) => format!("{p}.{name}"),
        (None, Some(name)) => name,
        (Some(p), None) => p,
        (None, None) => line_key.unwrap_or_else(|| "(document)".to_string()),
    };
    let value = match (&span, line_no) {
        _ if text.trim().is_empty() => "(empty file)".to_string(),
        (Some(r), Some(line)) if r.end > r.start && !missing => {
            let snippet = text[r.clone()].trim();
            format!("{} (line {line})", shorten(snippet, 60))
        }
        (_, Some(line)) => format!("(line {line})"),
        _ => "(document)".to_string(),
    };
    Invalid::new(source, field, value, format!("not a valid {what}: {msg}"))
}

/// In the table whose header ends at `from`, the key whose value is the one quoted in a serde
/// "invalid type: string \"x\"" / "invalid value: integer `5`" message, with its value's span.
fn key_in_table(text: &str, from: usize, msg: &str) -> Option<(String, usize, usize)> {
    let quoted = if let Some(i) = msg.find('"') {
        let rest = &msg[i..];
        let end = rest[1..].find('"')? + 2;
        rest[..end].to_string()
    } else {
        msg.split('`').nth(1)?.to_string()
    };
    let mut offset = from;
    for line in text[from..].split_inclusive('\n') {
        let start = offset;
        offset += line.len();
        let trimmed = line.trim();
        if trimmed.starts_with('[') {
            break;
        }
        if let Some((key, value)) = trimmed.split_once('=') {
            let value = value.split('#').next().unwrap_or("").trim();
            if value == quoted || value.trim_matches('\'') == quoted.trim_matches('"') {
                let vstart = start + line.find(value).unwrap_or(0);
                return Some((key.trim().to_string(), vstart, vstart + value.len()));
            }
        }
    }
    None
}
