//! Reading a log back into columns: one [`Topic`] per channel, a time column and one column
//! per field, in the schema's field order. Reads the CDR logs [`super::McapLog`] writes and
//! the JSON logs of lmc-sim before 0.5 (any flat `ros2msg` float schema, any flat JSON
//! object of numbers).
use std::collections::BTreeMap;
use std::collections::btree_map::Entry;
use std::path::Path;

use super::cdr::{self, Scalar};
use crate::Error;

/// One topic's columns.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Topic {
    /// Log time of each message (s).
    pub t_s: Vec<f64>,
    /// `(field, values)`, in the schema's order (a JSON log's: first message's key order).
    pub fields: Vec<(String, Vec<f64>)>,
}

/// A log's topics, by name.
pub type Log = BTreeMap<String, Topic>;

/// How a channel's messages decode.
enum Decoder {
    Cdr(Vec<(String, Scalar)>),
    Json,
}

impl Decoder {
    fn of(channel: &mcap::Channel) -> Result<Self, String> {
        match channel.message_encoding.as_str() {
            cdr::MESSAGE_ENCODING => {
                let schema = channel
                    .schema
                    .as_ref()
                    .ok_or("a CDR channel without schema")?;
                let text = std::str::from_utf8(&schema.data).map_err(|e| e.to_string())?;
                Ok(Decoder::Cdr(cdr::parse_schema(text)?))
            }
            "json" => Ok(Decoder::Json),
            other => Err(format!("message encoding `{other}` is not cdr or json")),
        }
    }

    /// Append one message's values to `topic`.
    fn push(&self, data: &[u8], topic: &mut Topic) -> Result<(), String> {
        match self {
            Decoder::Cdr(fields) => {
                if topic.fields.is_empty() {
                    topic.fields = fields
                        .iter()
                        .map(|(f, _)| (f.clone(), Vec::new()))
                        .collect();
                }
                for ((_, col), v) in topic.fields.iter_mut().zip(cdr::decode(data, fields)?) {
                    col.push(v);
                }
            }
            Decoder::Json => push_json(data, topic)?,
        }
        Ok(())
    }
}

/// Append a flat JSON object's numbers (a key the first message lacked is an error).
fn push_json(data: &[u8], topic: &mut Topic) -> Result<(), String> {
    let value: serde_json::Map<String, serde_json::Value> =
        serde_json::from_slice(data).map_err(|e| e.to_string())?;
    if topic.fields.is_empty() {
        topic.fields = value.keys().map(|k| (k.clone(), Vec::new())).collect();
    }
    for (name, col) in &mut topic.fields {
        let v = value.get(name).and_then(|v| v.as_f64());
        col.push(v.ok_or_else(|| format!("field `{name}` is not a number in every message"))?);
    }
    Ok(())
}

/// Read the log at `path`; `progress(done, total)` is called every 65 536 messages and at
/// the end (`total` from the file's statistics, 0 when it has none).
pub fn read(path: &Path, progress: impl FnMut(u64, u64)) -> Result<Log, Error> {
    let bytes = std::fs::read(path).map_err(|e| read_error(path, &e))?;
    read_bytes(&bytes, progress).map_err(|e| read_error(path, &e))
}

/// [`read`] of a log in memory.
pub fn read_bytes(bytes: &[u8], mut progress: impl FnMut(u64, u64)) -> Result<Log, String> {
    let total = mcap::Summary::read(bytes)
        .ok()
        .flatten()
        .and_then(|s| s.stats)
        .map_or(0, |s| s.message_count);
    let mut channels: BTreeMap<u16, (String, Decoder, Topic)> = BTreeMap::new();
    let mut done = 0u64;
    for message in mcap::MessageStream::new(bytes).map_err(|e| e.to_string())? {
        let message = message.map_err(|e| e.to_string())?;
        let ch = &message.channel;
        let (name, decoder, topic) = match channels.entry(ch.id) {
            Entry::Occupied(e) => e.into_mut(),
            Entry::Vacant(e) => {
                let d = Decoder::of(ch).map_err(|e| format!("topic {}: {e}", ch.topic))?;
                e.insert((ch.topic.clone(), d, Topic::default()))
            }
        };
        topic.t_s.push(message.log_time as f64 * 1e-9);
        decoder
            .push(&message.data, topic)
            .map_err(|e| format!("topic {name}: {e}"))?;
        done += 1;
        if done.is_multiple_of(1 << 16) {
            progress(done, total);
        }
    }
    progress(done, total);
    Ok(channels
        .into_values()
        .map(|(name, _, t)| (name, t))
        .collect())
}

/// The read error for `path`.
fn read_error(path: &Path, e: &dyn std::fmt::Display) -> Error {
    Error::ReadLog {
        path: path.into(),
        message: e.to_string(),
    }
}
