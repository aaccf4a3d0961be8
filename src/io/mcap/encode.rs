//! What a run puts in an MCAP file: topics with their JSON Schemas, the JSON messages, the
//! metadata record and the attachments.

use std::collections::BTreeMap;

use serde_json::{Value, json};

use crate::model::system::ChannelGroup;
use crate::sim::trace::{PositionSpectrum, RunInfo, TraceLayout};

/// Schema encoding of every channel (Foxglove's JSON Schema support).
pub const SCHEMA_ENCODING: &str = "jsonschema";
/// Message encoding of every channel.
pub const MESSAGE_ENCODING: &str = "json";
/// Name of the metadata record written for each run.
pub const METADATA_NAME: &str = "railride.run";
/// Media type of the vehicle and track file attachments.
pub const ATTACHMENT_MEDIA_TYPE: &str = "application/toml";
/// JSON Schema dialect of the schemas.
pub const SCHEMA_DIALECT: &str = "https://json-schema.org/draft/2020-12/schema";

/// One topic of a run: full name (with the run prefix), schema name and schema text.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Topic {
    pub name: String,
    pub schema_name: String,
    pub schema: Vec<u8>,
}

/// Everything about a run the file needs besides its messages.
#[derive(Debug, Clone, Default)]
pub(crate) struct RunPlan {
    pub topics: Vec<Topic>,
    pub metadata: BTreeMap<String, String>,
    /// (name, bytes) of the vehicle and track files.
    pub attachments: Vec<(String, Vec<u8>)>,
}

/// One sample topic: which trace channels fill it and the pre-escaped JSON keys.
#[derive(Debug, Clone)]
pub(crate) struct GroupEncoder {
    /// Index of the topic in the plan.
    pub topic: usize,
    /// Indices into the sample's values, with their `"key":` fragments.
    pub fields: Vec<(usize, String)>,
    /// Undefined values allowed (NaN in the trace; the field is left out of the message).
    pub nullable: bool,
}

/// Normalises a topic prefix: empty, or `/a/b` (leading slash, no trailing slash).
pub(crate) fn normalise_prefix(prefix: &str) -> String {
    let p = prefix.trim_matches('/');
    if p.is_empty() {
        String::new()
    } else {
        format!("/{p}")
    }
}

/// Schema name from the full (prefixed) topic: `/v270/base/bogie/front` →
/// `railride.v270.base.bogie.front`. Foxglove keys datatypes by schema name, so runs of a sweep
/// whose groups differ in fields must not share a name.
fn schema_name(topic: &str) -> String {
    format!("railride{}", topic.replace('/', "."))
}

/// Builds the sample topics (one per channel group, in order of first appearance in the
/// layout) and their encoders.
pub(crate) fn sample_topics(
    prefix: &str,
    layout: &TraceLayout,
    path: &std::path::Path,
) -> Result<(Vec<Topic>, Vec<GroupEncoder>), crate::Error> {
    let mut groups: Vec<ChannelGroup> = Vec::new();
    for c in &layout.channels {
        if !groups.contains(&c.group) {
            groups.push(c.group);
        }
    }
    let mut topics = Vec::new();
    let mut encoders = Vec::new();
    for (ti, &g) in groups.iter().enumerate() {
        let nullable = g == ChannelGroup::ComfortContinuous;
        let mut properties = serde_json::Map::new();
        properties.insert(
            "t_s".into(),
            json!({"type": "number", "description": "simulated time from the start of the record, s"}),
        );
        let mut required = vec![Value::from("t_s")];
        let mut fields = Vec::new();
        for (i, c) in layout
            .channels
            .iter()
            .enumerate()
            .filter(|(_, c)| c.group == g)
        {
            if c.field == "t_s" || properties.contains_key(&c.field) {
                return Err(crate::Error::protocol(
                    path,
                    format!("duplicate field `{}` in group {}", c.field, g.topic()),
                ));
            }
            let mut description = format!("{}, {}", c.name, c.unit);
            if nullable {
                // Foxglove's JSON Schema support accepts only a single `type` per field (no
                // `["number", "null"]`), so an undefined value is left out of the message.
                description.push_str("; absent while undefined (the first 5 s of the record)");
            } else {
                required.push(Value::from(c.field.clone()));
            }
            // `title` is the CSV column of the same channel.
            properties.insert(
                c.field.clone(),
                json!({"type": "number", "title": c.name, "description": description}),
            );
            fields.push((
                i,
                format!(",{}:", serde_json::to_string(&c.field).expect("string")),
            ));
        }
        let topic = format!("{prefix}{}", g.topic());
        let schema = json!({
            "$schema": SCHEMA_DIALECT,
            "title": topic,
            "type": "object",
            "properties": properties,
            "required": required,
            "additionalProperties": false,
        });
        topics.push(Topic {
            schema_name: schema_name(&topic),
            schema: serde_json::to_vec(&schema).expect("schema serialises"),
            name: topic,
        });
        encoders.push(GroupEncoder {
            topic: ti,
            fields,
            nullable,
        });
    }
    Ok((topics, encoders))
}

/// The spectrum topic of a position.
pub(crate) fn spectrum_topic(prefix: &str, position: &str) -> Topic {
    let safe: String = position
        .chars()
        .map(|c| {
            if c == '/' || c.is_whitespace() {
                '_'
            } else {
                c
            }
        })
        .collect();
    let array = |d: &str| json!({"type": "array", "items": {"type": "number"}, "description": d});
    let schema = json!({
        "$schema": SCHEMA_DIALECT,
        "title": "railride spectrum",
        "type": "object",
        "properties": {
            "position": {"type": "string", "description": "comfort position"},
            "frequency_hz": array("frequencies, Hz"),
            "psd": array("vertical acceleration PSD, (m/s^2)^2/Hz"),
            "psd_wb": array("Wb-weighted vertical acceleration PSD, (m/s^2)^2/Hz"),
        },
        "required": ["position", "frequency_hz", "psd", "psd_wb"],
        "additionalProperties": false,
    });
    Topic {
        name: format!("{prefix}/spectrum/{safe}"),
        schema_name: "railride.spectrum".into(),
        schema: serde_json::to_vec(&schema).expect("schema serialises"),
    }
}

/// The spectrum message of a position; non-finite values are an error.
pub(crate) fn spectrum_message(
    s: &PositionSpectrum,
    path: &std::path::Path,
) -> Result<Vec<u8>, crate::Error> {
    for (name, v) in [
        ("frequency_hz", &s.frequency_hz),
        ("psd", &s.psd),
        ("psd_wb", &s.psd_wb),
    ] {
        if let Some(x) = v.iter().find(|x| !x.is_finite()) {
            return Err(crate::Error::NonFiniteRecord {
                path: path.to_path_buf(),
                channel: format!("spectrum {} {name}", s.position),
                value: *x,
                t_s: f64::NAN,
            });
        }
    }
    Ok(serde_json::to_vec(&json!({
        "position": s.position,
        "frequency_hz": s.frequency_hz,
        "psd": s.psd,
        "psd_wb": s.psd_wb,
    }))
    .expect("spectrum serialises"))
}

/// The metadata record of a run: every [`RunInfo`] field as a string, plus the railride
/// version, the topic prefix and the MCAP rate.
pub(crate) fn run_metadata(
    info: &RunInfo,
    prefix: &str,
    rate_hz: Option<f64>,
) -> BTreeMap<String, String> {
    let mut m = BTreeMap::new();
    let mut put = |k: &str, v: String| {
        m.insert(k.to_string(), v);
    };
    put("vehicle", info.vehicle.clone());
    put("variant", info.variant.clone());
    put("track", info.track.clone());
    put("seed", info.seed.to_string());
    put("speed_kmh", info.speed_kmh.to_string());
    put("integrator", info.integrator.clone());
    put("duration_s", info.duration_s.to_string());
    put("sample_rate_hz", info.sample_rate_hz.to_string());
    put(
        "vehicle_file",
        info.vehicle_file
            .as_ref()
            .map(|f| f.0.clone())
            .unwrap_or_default(),
    );
    put(
        "track_file",
        info.track_file
            .as_ref()
            .map(|f| f.0.clone())
            .unwrap_or_default(),
    );
    put("railride_version", env!("CARGO_PKG_VERSION").to_string());
    put("topic_prefix", prefix.to_string());
    put(
        "mcap_rate_hz",
        rate_hz
            .map(|r| r.to_string())
            .unwrap_or_else(|| info.sample_rate_hz.to_string()),
    );
    m
}

/// Writes one sample message of a group into `buf` (cleared first). Returns `Err(channel)` for
/// a non-finite value on a channel that must be finite.
pub(crate) fn sample_message(
    buf: &mut Vec<u8>,
    enc: &GroupEncoder,
    t_s: f64,
    values: &[f64],
) -> Result<(), usize> {
    buf.clear();
    buf.extend_from_slice(b"{\"t_s\":");
    push_json_f64(buf, t_s);
    for (i, key) in &enc.fields {
        buf.extend_from_slice(key.as_bytes());
        let v = values[*i];
        if v.is_finite() {
            push_json_f64(buf, v);
        } else if enc.nullable && v.is_nan() {
            // Undefined: leave the field out. Each key fragment starts with its comma and `t_s`
            // always comes first, so the object stays well formed.
            let len = buf.len() - key.len();
            buf.truncate(len);
        } else {
            return Err(*i);
        }
    }
    buf.push(b'}');
    Ok(())
}

/// Shortest round-trip JSON number.
fn push_json_f64(buf: &mut Vec<u8>, v: f64) {
    serde_json::to_writer(&mut *buf, &v).expect("writing to a Vec cannot fail");
}
