//! MCAP logs that Foxglove, `ros2 bag` tooling and the Python `mcap` reader (with
//! `mcap-ros2-support`) open and plot without plugins: one channel per topic, ROS 2 CDR
//! messages of `float32` fields with their `ros2msg` schema in the file ([`cdr`]), chunks
//! compressed with zstd, log times in nanoseconds of simulated time; a typed [`Record`] per
//! instant, one record type per channel ([`Channel`]). [`McapLog`] writes to a temporary file
//! in the destination folder and renames it when complete; [`read`] reads a log back into
//! columns (also the JSON logs lmc-sim wrote before 0.5).
//!
//! Size: about 245 bytes per logged instant at the drive cycles' rate, 195 at every tick (eight
//! messages of 4–24 bytes, compressed, and the 16-byte index entry each that Foxglove's indexed
//! reader needs); see
//! [`crate::scenario::DRIVE_CYCLE_LOG_EVERY`] for the drive cycles' default rate.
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
pub mod cdr;
mod read;
mod write;

pub use read::{Log, Topic, read, read_bytes};
pub use write::McapLog;

/// A logged channel's message: a typed record whose fields are the JSON message's keys.
pub trait Channel {
    /// The MCAP topic.
    const TOPIC: &'static str;
    /// The message type's name (`lmc/msg/<TYPE>` in the schema).
    const TYPE: &'static str;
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
                const TYPE: &'static str = stringify!($record);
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

        /// The channels' message type names, in [`CHANNELS`] order.
        pub const CHANNEL_TYPES: &[&str] = &[$($record::TYPE),+];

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
