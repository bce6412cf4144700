//! Helpers shared by the simulator's tests: MCAP logs read back.
#![allow(dead_code)] // each test crate uses a part

use std::path::Path;

/// Messages of one topic: (t_s, fields).
pub fn read_topic(
    path: &Path,
    topic: &str,
) -> Vec<(f64, serde_json::Map<String, serde_json::Value>)> {
    let bytes = std::fs::read(path).unwrap();
    let mut out = Vec::new();
    for msg in mcap::MessageStream::new(&bytes).unwrap() {
        let msg = msg.unwrap();
        if msg.channel.topic == topic {
            let v: serde_json::Value = serde_json::from_slice(&msg.data).unwrap();
            out.push((msg.log_time as f64 * 1e-9, v.as_object().unwrap().clone()));
        }
    }
    out
}

/// A number field of a message.
pub fn f(m: &serde_json::Map<String, serde_json::Value>, k: &str) -> f64 {
    m[k].as_f64().unwrap()
}

/// `(t_s, field)` of one topic.
pub fn series(path: &Path, topic: &str, field: &str) -> Vec<(f64, f64)> {
    read_topic(path, topic)
        .into_iter()
        .map(|(t, m)| (t, f(&m, field)))
        .collect()
}
