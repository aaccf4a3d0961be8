//! Rows of an MCAP file: the JSON messages of one topic (railride's own traces, or any file
//! whose messages on that topic are JSON objects of numbers), streamed message by message.
//!
//! Memory is bounded by the largest chunk of the file, not its length (`mcap::io::MessageReader`).

use std::fs::File;
use std::io::BufReader;
use std::path::Path;

use super::{Rows, cell_error};
use crate::error::{Error, Invalid, Result};

/// The topic read by default: railride's carbody accelerations.
pub const DEFAULT_TOPIC: &str = "/carbody/acceleration";

/// Streams fields of the messages on one topic.
pub struct McapRows {
    source: String,
    path: std::path::PathBuf,
    topic: String,
    messages: mcap::io::MessageReader<BufReader<File>>,
    time: Option<String>,
    fields: Vec<String>,
    index: u64,
    /// The first message, read by [`open`](Self::open) to list the fields, not yet returned.
    pending: Option<serde_json::Map<String, serde_json::Value>>,
    names: Vec<String>,
}

fn open_reader(path: &Path) -> Result<mcap::io::MessageReader<BufReader<File>>> {
    let file = File::open(path).map_err(|e| Error::Read {
        path: path.to_path_buf(),
        source: e,
    })?;
    Ok(mcap::io::MessageReader::new(BufReader::new(file)))
}

impl McapRows {
    /// Opens `path` and reads up to the first message on `topic`, whose fields (except `t_s`)
    /// become [`names`](Self::names). Errors name the topics present when `topic` has none.
    pub fn open(
        path: &Path,
        topic: &str,
        time: Option<&str>,
        fields: &[String],
    ) -> Result<McapRows> {
        let source = path.display().to_string();
        let mut rows = McapRows {
            source: source.clone(),
            path: path.to_path_buf(),
            topic: topic.to_string(),
            messages: open_reader(path)?,
            time: time.map(str::to_string),
            fields: fields.to_vec(),
            index: 0,
            pending: None,
            names: Vec::new(),
        };
        let mut topics: Vec<String> = Vec::new();
        let first = {
            match rows.next_message()? {
                Some(m) => m,
                None => {
                    // Collect the topics for the message.
                    for m in open_reader(path)? {
                        let m = m.map_err(|e| rows.mcap_error(e))?;
                        if !topics.contains(&m.channel.topic) {
                            topics.push(m.channel.topic.clone());
                        }
                    }
                    return Err(Invalid::new(
                        source,
                        "topic",
                        topic,
                        format!(
                            "no message on this topic; topics in the file: {}",
                            if topics.is_empty() {
                                "none".into()
                            } else {
                                topics.join(", ")
                            }
                        ),
                    )
                    .into());
                }
            }
        };
        rows.names = first.keys().filter(|k| *k != "t_s").cloned().collect();
        for (option, name) in time
            .iter()
            .map(|t| ("time", *t))
            .chain(fields.iter().map(|f| ("field", f.as_str())))
        {
            if !first.contains_key(name) {
                return Err(super::unknown_column(
                    &format!("{source} (topic {topic})"),
                    option,
                    name,
                    &first.keys().cloned().collect::<Vec<_>>(),
                ));
            }
        }
        rows.pending = Some(first);
        Ok(rows)
    }

    /// The numeric fields of the topic's messages (except `t_s`), in name order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    fn mcap_error(&self, e: mcap::McapError) -> Error {
        Invalid::new(
            &self.source,
            "MCAP",
            "unreadable",
            format!("not a valid MCAP file: {e}"),
        )
        .into()
    }

    fn next_message(&mut self) -> Result<Option<serde_json::Map<String, serde_json::Value>>> {
        for m in self.messages.by_ref() {
            let m = m.map_err(|e| {
                Error::from(Invalid::new(
                    self.path.display().to_string(),
                    "MCAP",
                    "unreadable",
                    format!("not a valid MCAP file: {e}"),
                ))
            })?;
            if m.channel.topic != self.topic {
                continue;
            }
            self.index += 1;
            return match serde_json::from_slice::<serde_json::Value>(&m.data) {
                Ok(serde_json::Value::Object(map)) => Ok(Some(map)),
                _ => Err(Invalid::new(
                    self.location(),
                    "message",
                    "not a JSON object",
                    "messages must be JSON objects of numbers (message encoding json)",
                )
                .into()),
            };
        }
        Ok(None)
    }

    fn number(&self, map: &serde_json::Map<String, serde_json::Value>, name: &str) -> Result<f64> {
        match map.get(name) {
            Some(serde_json::Value::Number(n)) => match n.as_f64() {
                Some(v) if v.is_finite() => Ok(v),
                _ => Err(cell_error(&self.location(), name, n)),
            },
            Some(other) => Err(cell_error(&self.location(), name, other)),
            None => Err(cell_error(&self.location(), name, "(missing)")),
        }
    }
}

impl Rows for McapRows {
    fn next_row(&mut self, values: &mut [f64]) -> Result<Option<f64>> {
        let map = match self.pending.take() {
            Some(m) => m,
            None => match self.next_message()? {
                Some(m) => m,
                None => return Ok(None),
            },
        };
        let t = match &self.time {
            Some(name) => self.number(&map, name)?,
            None => f64::NAN,
        };
        for (k, name) in self.fields.iter().enumerate() {
            values[k] = self.number(&map, name)?;
        }
        Ok(Some(t))
    }

    fn location(&self) -> String {
        format!(
            "{}: topic {}, message {}",
            self.source, self.topic, self.index
        )
    }
}
