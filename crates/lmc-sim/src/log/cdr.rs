//! The log's message encoding: ROS 2 CDR (OMG CDR, little endian, behind the 4-byte
//! encapsulation header `00 01 00 00`) of a flat message of `float32` fields, described by a
//! `ros2msg` schema, one `float32 <name>` line per field. Encoding and decoding are
//! `cdr-encoding`'s serde serializer; this module only states the message's shape.
//!
//! A `float32` keeps 7 significant digits, far below what the simulator's signals mean; a
//! field keeps NaN and ±∞ as they are.
use std::fmt;

use byteorder::{BigEndian, LittleEndian};
use cdr_encoding::CdrDeserializer;
use serde::de::{DeserializeSeed, SeqAccess, Visitor};
use serde::ser::{Serialize, SerializeTuple, Serializer};

/// MCAP's names for the encodings: the schema's and the messages'.
pub const SCHEMA_ENCODING: &str = "ros2msg";
/// MCAP's message encoding name for ROS 2 CDR.
pub const MESSAGE_ENCODING: &str = "cdr";
/// The encapsulation header of little-endian plain CDR (`CDR_LE`).
const HEADER_LE: [u8; 4] = [0, 1, 0, 0];

/// The schema's name for a message type: `lmc/msg/<type>`.
pub fn schema_name(type_name: &str) -> String {
    format!("lmc/msg/{type_name}")
}

/// The `ros2msg` schema of a flat message: one `float32 <field>` line per field.
pub fn schema(fields: &[&str]) -> String {
    fields.iter().map(|f| format!("float32 {f}\n")).collect()
}

/// A field type a `ros2msg` schema may give a flat numeric field.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scalar {
    /// `float32`.
    F32,
    /// `float64`.
    F64,
}

/// The fields of a flat `ros2msg` schema (`<type> <name>` lines; comments and blank lines
/// skipped), or the line that is not a `float32`/`float64` field.
pub fn parse_schema(text: &str) -> Result<Vec<(String, Scalar)>, String> {
    let mut fields = Vec::new();
    for line in text.lines() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let mut words = line.split_whitespace();
        let scalar = match words.next() {
            Some("float32") => Scalar::F32,
            Some("float64") => Scalar::F64,
            _ => return Err(format!("not a float32/float64 field: `{line}`")),
        };
        match (words.next(), words.next()) {
            (Some(name), None) => fields.push((name.to_string(), scalar)),
            _ => return Err(format!("not a `<type> <name>` line: `{line}`")),
        }
    }
    Ok(fields)
}

/// The fields as one CDR struct of `float32`s (a serde tuple: CDR writes no length).
struct F32s<'a>(&'a [f32]);

impl Serialize for F32s<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut t = s.serialize_tuple(self.0.len())?;
        for v in self.0 {
            t.serialize_element(v)?;
        }
        t.end()
    }
}

/// Encode one message: the header and the values as `float32`s, into `out` (cleared).
pub fn encode(values: impl Iterator<Item = f64>, out: &mut Vec<u8>) -> Result<(), String> {
    let values: Vec<f32> = values.map(|v| v as f32).collect();
    out.clear();
    out.extend_from_slice(&HEADER_LE);
    cdr_encoding::to_writer::<_, LittleEndian, _>(&mut *out, &F32s(&values))
        .map_err(|e| e.to_string())
}

/// A message's fields of the given types, decoded as `f64`s.
struct Fields<'a>(&'a [(String, Scalar)]);

impl<'de> DeserializeSeed<'de> for Fields<'_> {
    type Value = Vec<f64>;
    fn deserialize<D: serde::Deserializer<'de>>(self, d: D) -> Result<Vec<f64>, D::Error> {
        d.deserialize_tuple(self.0.len(), self)
    }
}

impl<'de> Visitor<'de> for Fields<'_> {
    type Value = Vec<f64>;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "{} numeric fields", self.0.len())
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Vec<f64>, A::Error> {
        let mut out = Vec::with_capacity(self.0.len());
        for (k, (_, scalar)) in self.0.iter().enumerate() {
            let v = match scalar {
                Scalar::F32 => seq.next_element::<f32>()?.map(f64::from),
                Scalar::F64 => seq.next_element::<f64>()?,
            };
            out.push(v.ok_or_else(|| serde::de::Error::invalid_length(k, &self))?);
        }
        Ok(out)
    }
}

/// Decode one message of a flat schema (either byte order).
pub fn decode(data: &[u8], fields: &[(String, Scalar)]) -> Result<Vec<f64>, String> {
    let (header, body) = data
        .split_first_chunk::<4>()
        .ok_or("a CDR message shorter than its header")?;
    let out = match header[1] {
        1 => Fields(fields).deserialize(&mut CdrDeserializer::<LittleEndian>::new(body)),
        0 => Fields(fields).deserialize(&mut CdrDeserializer::<BigEndian>::new(body)),
        _ => return Err(format!("not a plain CDR encapsulation: {header:02x?}")),
    };
    out.map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bytes are ROS 2's: the header, then IEEE-754 little-endian `float32`s packed
    /// (4-byte aligned, so no padding).
    #[test]
    fn a_message_is_the_header_and_packed_floats() {
        let mut out = Vec::new();
        encode([1.5, -2.0].into_iter(), &mut out).unwrap();
        let mut expect = vec![0, 1, 0, 0];
        expect.extend(1.5f32.to_le_bytes());
        expect.extend((-2.0f32).to_le_bytes());
        assert_eq!(out, expect);
        let fields = parse_schema(&schema(&["a_x", "b_y"])).unwrap();
        assert_eq!(decode(&out, &fields).unwrap(), vec![1.5, -2.0]);
        assert!(decode(&out[..6], &fields).is_err());
        assert!(parse_schema("string name\n").is_err());
    }

    /// A float64 field after a float32 one is aligned to 8 (CDR), as ROS 2 writes it.
    #[test]
    fn a_float64_after_a_float32_is_aligned() {
        let mut data = vec![0, 1, 0, 0];
        data.extend(1.0f32.to_le_bytes());
        data.extend([0; 4]);
        data.extend(2.5f64.to_le_bytes());
        let fields = parse_schema("float32 a\n# comment\nfloat64 b\n").unwrap();
        assert_eq!(decode(&data, &fields).unwrap(), vec![1.0, 2.5]);
    }
}
