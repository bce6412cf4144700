//! Helpers shared by the simulator's tests: MCAP logs read back.
#![allow(dead_code)] // each test crate uses a part

use std::path::Path;

/// Messages of one topic: (t_s, fields).
pub fn read_topic(
    path: &Path,
    topic: &str,
) -> Vec<(f64, serde_json::Map<String, serde_json::Value>)> {
    let log = lmc_sim::log::read(path, |_, _| {}).unwrap();
    let Some(t) = log.get(topic) else {
        return Vec::new();
    };
    (0..t.t_s.len())
        .map(|k| {
            let m = t.fields.iter().map(|(f, v)| (f.clone(), v[k].into()));
            (t.t_s[k], m.collect())
        })
        .collect()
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
