//! MCAP logs that Foxglove opens and plots without plugins: JSON messages with a JSON Schema
//! per channel, log times in nanoseconds of simulated time; a typed [`Record`] per instant,
//! one record type per channel ([`Channel`]). The file is written to a temporary file in the
//! destination folder and renamed when complete.
//!
//! | topic | fields |
//! |---|---|
//! | `/plant/current` | `id_a`, `iq_a` (measured) |
//! | `/control/current_ref` | `id_a`, `iq_a`, `flags` (per-tick flags) |
//! | `/control/voltage` | `vd_v`, `vq_v` (applied), `saturated` |
//! | `/torque` | `command_nm`, `reference_nm`, `electromagnetic_nm`, `shaft_nm` |
//! | `/speed` | `rpm` |
//! | `/dc_link` | `vdc_v`, `idc_a`, `power_w` |
//! | `/loss` | `copper_w`, `iron_w`, `stray_w`, `inverter_w`, `model_w`, `measured_w` |
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use mcap::records::MessageHeader;
use tempfile::NamedTempFile;

use crate::Error;

/// A logged channel's message: a typed record whose fields are the JSON message's keys.
pub trait Channel {
    /// The MCAP topic.
    const TOPIC: &'static str;
    /// The field names, in message order.
    const FIELDS: &'static [&'static str];
    /// The values, in [`Self::FIELDS`] order.
    fn values(&self) -> impl Iterator<Item = f64>;
}

/// Declare the channels: one record type per topic (fields in SI units, named as in the
/// log), its [`Channel`] impl, and [`Record`] holding one of each.
macro_rules! channels {
    ($(
        $(#[$meta:meta])*
        $record:ident $field:ident = $topic:literal { $($(#[$fmeta:meta])* $name:ident),+ $(,)? }
    )+) => {
        $(
            $(#[$meta])*
            #[derive(Clone, Copy, Debug, Default, PartialEq)]
            pub struct $record {
                $(
                    $(#[$fmeta])*
                    #[doc = concat!("`", stringify!($name), "` (the unit is in the name).")]
                    pub $name: f64
                ),+
            }

            impl Channel for $record {
                const TOPIC: &'static str = $topic;
                const FIELDS: &'static [&'static str] = &[$(stringify!($name)),+];
                fn values(&self) -> impl Iterator<Item = f64> {
                    [$(self.$name),+].into_iter()
                }
            }
        )+

        /// One logged instant: a record per channel.
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        pub struct Record { $(#[doc = $topic] pub $field: $record),+ }

        /// The channels, in log order: (topic, fields).
        pub const CHANNELS: &[(&str, &[&str])] = &[$(($record::TOPIC, $record::FIELDS)),+];

        impl Record {
            /// Every channel's values, in [`CHANNELS`] order.
            fn messages(&self) -> impl Iterator<Item = Vec<f64>> + '_ {
                [$(self.$field.values().collect::<Vec<f64>>()),+].into_iter()
            }
        }
    };
}

channels! {
    /// The plant's measured current (A).
    PlantCurrent plant_current = "/plant/current" { id_a, iq_a }
    /// The controller's current reference (A) and the per-tick flags (bits).
    CurrentRef current_ref = "/control/current_ref" { id_a, iq_a, flags }
    /// The applied voltage (V) and whether the inverter saturated it (0/1).
    Voltage voltage = "/control/voltage" { vd_v, vq_v, saturated }
    /// Torques (N·m): commanded, the reference after derating, electromagnetic, at the shaft.
    Torque torque = "/torque" { command_nm, reference_nm, electromagnetic_nm, shaft_nm }
    /// Mechanical speed (rpm).
    Speed speed = "/speed" { rpm }
    /// The DC link: voltage (V), current (A), power (W).
    DcLink dc_link = "/dc_link" { vdc_v, idc_a, power_w }
    /// Losses (W): the plant's copper, iron, stray and inverter loss, the model's motor total
    /// and the measured one.
    Loss loss = "/loss" { copper_w, iron_w, stray_w, inverter_w, model_w, measured_w }
    /// Temperatures (°C): the plant's magnet, winding, housing and the controller's magnet
    /// estimate.
    Temperature temperature = "/temperature" { magnet_c, winding_c, housing_c, magnet_estimate_c }
}

/// One logged instant, by position (deprecated: use the typed [`Record`]).
#[deprecated(note = "use the typed `Record`, one field per channel")]
pub type Sample = [Vec<f64>; 8];

/// An MCAP log being written.
pub struct McapLog {
    path: PathBuf,
    tmp: NamedTempFile,
    writer: mcap::Writer<BufWriter<std::fs::File>>,
    channels: Vec<u16>,
    sequence: u32,
    /// Messages written.
    pub messages: u64,
}

fn schema(name: &str, fields: &[&str]) -> String {
    let props: Vec<String> = fields
        .iter()
        .map(|f| format!("\"{f}\":{{\"type\":\"number\"}}"))
        .collect();
    format!(
        "{{\"$schema\":\"https://json-schema.org/draft/2020-12/schema\",\"title\":\"{name}\",\"type\":\"object\",\"properties\":{{{}}}}}",
        props.join(",")
    )
}

impl McapLog {
    /// Start a log that will appear at `path` when [`Self::finish`] succeeds.
    pub fn create(path: &Path) -> Result<Self, Error> {
        let err = |e: &dyn std::fmt::Display| Error::Log {
            path: path.into(),
            message: e.to_string(),
        };
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        std::fs::create_dir_all(dir).map_err(|e| err(&e))?;
        let tmp = tempfile::Builder::new()
            .prefix(".lmc-sim.")
            .suffix(".mcap.tmp")
            .tempfile_in(dir)
            .map_err(|e| err(&e))?;
        let file = tmp.reopen().map_err(|e| err(&e))?;
        let mut writer = mcap::Writer::new(BufWriter::new(file)).map_err(|e| err(&e))?;
        let mut channels = Vec::new();
        for (topic, fields) in CHANNELS {
            let name = format!("lmc{}", topic.replace('/', "."));
            let sid = writer
                .add_schema(&name, "jsonschema", schema(&name, fields).as_bytes())
                .map_err(|e| err(&e))?;
            channels.push(
                writer
                    .add_channel(sid, topic, "json", &BTreeMap::new())
                    .map_err(|e| err(&e))?,
            );
        }
        Ok(McapLog {
            path: path.into(),
            tmp,
            writer,
            channels,
            sequence: 0,
            messages: 0,
        })
    }

    /// Write one record at simulated time `t_ns` (a message per channel).
    pub fn write(&mut self, t_ns: u64, record: &Record) -> Result<(), Error> {
        let mut buf = String::with_capacity(160);
        let channels = self.channels.iter().zip(CHANNELS);
        for ((ch, (_, fields)), values) in channels.zip(record.messages()) {
            buf.clear();
            buf.push('{');
            for (k, (f, v)) in fields.iter().zip(&values).enumerate() {
                if k > 0 {
                    buf.push(',');
                }
                let v = if v.is_finite() { *v } else { 0.0 };
                let _ = write!(buf, "\"{f}\":{v}");
            }
            buf.push('}');
            let header = MessageHeader {
                channel_id: *ch,
                sequence: self.sequence,
                log_time: t_ns,
                publish_time: t_ns,
            };
            self.writer
                .write_to_known_channel(&header, buf.as_bytes())
                .map_err(|e| Error::Log {
                    path: self.path.clone(),
                    message: e.to_string(),
                })?;
            self.messages += 1;
        }
        self.sequence = self.sequence.wrapping_add(1);
        Ok(())
    }

    /// Finish the file and move it into place.
    pub fn finish(mut self) -> Result<(), Error> {
        let path = self.path.clone();
        let err = |e: &dyn std::fmt::Display| Error::Log {
            path: path.clone(),
            message: e.to_string(),
        };
        self.writer.finish().map_err(|e| err(&e))?;
        drop(self.writer);
        lmc_io::atomic::set_ordinary_mode(self.tmp.as_file()).map_err(|e| err(&e))?;
        self.tmp.as_file().sync_all().map_err(|e| err(&e))?;
        self.tmp.persist(&path).map_err(|e| err(&e.error))?;
        Ok(())
    }
}
