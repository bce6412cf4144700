//! The constant-parameter kind's image payload ([`crate::table`]), inside the framing of
//! [`crate::image`]: format version 2 kind 0, or the version-1 layout of before (read only),
//! whose fields sit 4 bytes earlier (`n_speed` at 12, no kind tag).
//!
//! | offset (v2) | size | field |
//! |---|---|---|
//! | 0 | 16 | framing: magic, version 2, header bytes = [`HEADER_BYTES`] (88; an 80-byte header, as version 1, reads as m = 1, r = 0), kind 0, reserved |
//! | 16 | 2 | `n_speed` `u16` |
//! | 18 | 2 | `n_torque` `u16` |
//! | 20 | 4×8 | `f32`: torque constant 3p/4, ψm (Wb), Ld (H), Lq (H), Imax (A), Vdc (V), rpm_max, rad/s per rpm |
//! | 52 | 4×4 | `f32`: rs (Ω), c_fe, c_str, γ (loss model, for the record) |
//! | 68 | 4 | poles `u32` |
//! | 72 | 4 | data bytes `u32` = 4·(n_speed + n_speed·n_torque) |
//! | 76 | 4 | `f32` modulation limit m |
//! | 80 | 4 | `f32` voltage reserve r |
//! | 84 | 4 | reserved, zero |
//! | 88 | data | `tmax_nm[n_speed]` then `id_a[n_speed·n_torque]`, `f32` |
//! | end−4 | 4 | CRC-32 |
use super::{
    ImageError, Kind, LEGACY_VERSION, begin_frame, check_frame, end_frame, get_f32, get_u16,
    get_u32, put_f32, put_u16, put_u32,
};
use crate::table::TickLimits;
use crate::table::{Stored, Table, TableHeader, TableLayout};

/// Bytes before the data in version 2: the fields of version 1 and, at 76 and 80, the
/// drive's modulation limit and voltage reserve (`f32`), then 4 reserved bytes.
pub const HEADER_BYTES: usize = 88;
/// Bytes before the data in version 1, and in a version-2 image written before the voltage
/// factors: read with the default factors (modulation limit 1, no reserve).
pub const SHORT_HEADER_BYTES: usize = 80;

/// Where the kind's fields start: after the framing (16) in version 2, at 12 in version 1.
/// Offset of the data-bytes field (`u32`) in an image of the current format version.
pub(super) const DATA_BYTES_AT: usize = 16 + 56;

fn base(version: u16) -> usize {
    if version == LEGACY_VERSION { 12 } else { 16 }
}

/// Motor data stored in an image beside the lookup constants (not needed per tick).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotorRecord {
    /// Number of poles.
    pub poles: u32,
    /// Stator resistance (Ω).
    pub rs: f32,
    /// Iron-loss coefficient c_fe.
    pub c_fe: f32,
    /// Stray-loss coefficient c_str.
    pub c_str: f32,
    /// Iron-loss exponent γ.
    pub gamma: f32,
}

impl MotorRecord {
    /// The record of a validated motor.
    pub fn of(motor: &crate::Motor) -> Self {
        let p = motor.params();
        MotorRecord {
            poles: p.drive.poles,
            rs: p.drive.rs as f32,
            c_fe: p.c_fe as f32,
            c_str: p.drive.c_str as f32,
            gamma: p.gamma as f32,
        }
    }
}

/// Size in bytes of the image of a table with `layout`.
pub fn image_len(layout: TableLayout) -> usize {
    HEADER_BYTES + layout.data_bytes() + 4
}

/// Write the image of a table into `out` (at least [`image_len`] bytes) and return its
/// length.
pub fn encode(
    header: &TableHeader,
    record: &MotorRecord,
    tmax_nm: &[f32],
    id_a: &[f32],
    out: &mut [u8],
) -> Result<usize, ImageError> {
    // Validate through the same checks a reader applies.
    Table::new(*header, tmax_nm, id_a)?;
    let layout = header.layout;
    let len = image_len(layout);
    let out = begin_frame(out, Kind::Constant, HEADER_BYTES, len)?;
    let b = base(super::FORMAT_VERSION);
    put_u16(out, b, layout.n_speed as u16);
    put_u16(out, b + 2, layout.n_torque as u16);
    let m = header.machine();
    let floats = [
        m.torque_const,
        m.psi_m,
        m.ld,
        m.lq,
        m.i_max,
        header.limits.vdc,
        header.limits.rpm_max,
        header.limits.rad_s_per_rpm,
        record.rs,
        record.c_fe,
        record.c_str,
        record.gamma,
    ];
    for (k, v) in floats.iter().enumerate() {
        put_f32(out, b + 4 + 4 * k, *v);
    }
    put_u32(out, b + 52, record.poles);
    put_u32(out, b + 56, layout.data_bytes() as u32);
    put_f32(out, b + 60, header.limits.modulation_limit);
    put_f32(out, b + 64, header.limits.voltage_reserve);
    end_frame(out, HEADER_BYTES, tmax_nm.iter().chain(id_a.iter()));
    Ok(len)
}

/// A validated image borrowing its bytes.
#[derive(Clone, Copy, Debug)]
pub struct TableImage<'a> {
    /// The lookup constants.
    pub header: TableHeader,
    /// The motor record.
    pub record: MotorRecord,
    data: &'a [u8],
}

impl<'a> TableImage<'a> {
    /// Check the framing (version 2 kind 0, or version 1), sizes, CRC and every value.
    pub fn parse(bytes: &'a [u8]) -> Result<Self, ImageError> {
        let (version, _) = super::version_and_kind(bytes)?;
        let b = base(version);
        let stated_header = usize::from(get_u16(bytes, 10));
        let header_bytes = if version == LEGACY_VERSION || stated_header == SHORT_HEADER_BYTES {
            SHORT_HEADER_BYTES
        } else {
            HEADER_BYTES
        };
        if bytes.len() < header_bytes + 4 {
            return Err(ImageError::BadSize {
                expected: header_bytes + 4,
                got: bytes.len(),
            });
        }
        let layout = TableLayout {
            n_speed: usize::from(get_u16(bytes, b)),
            n_torque: usize::from(get_u16(bytes, b + 2)),
        };
        layout.validate()?;
        let stated = get_u32(bytes, b + 56) as usize;
        if stated != layout.data_bytes() {
            return Err(ImageError::BadSize {
                expected: layout.data_bytes(),
                got: stated,
            });
        }
        let (_, data) = check_frame(bytes, Kind::Constant, header_bytes, layout.data_bytes())?;
        let (mut header, record) = parse_constants(bytes, b, layout);
        if header_bytes == HEADER_BYTES {
            header.limits.modulation_limit = get_f32(bytes, b + 60);
            header.limits.voltage_reserve = get_f32(bytes, b + 64);
        }
        crate::table::check_voltage_factors(&header.limits)?;
        let image = TableImage {
            header,
            record,
            data,
        };
        // Validate the values now, so that a parsed image always makes a table.
        let (tmax, id) = image.split();
        let i_max = header.limits.i_max;
        let values = |part: &'a [u8], n: usize| (0..n).map(move |k| get_f32(part, 4 * k));
        Stored::TmaxNm.check(values(tmax, layout.n_speed), i_max)?;
        Stored::IdA.check(values(id, layout.id_len()), i_max)?;
        Ok(image)
    }

    /// The `k`-th stored value (`tmax_nm` then `id_a`; 0 beyond the end).
    pub(crate) fn value(&self, k: usize) -> f32 {
        get_f32(self.data, 4 * k)
    }

    fn split(&self) -> (&'a [u8], &'a [u8]) {
        self.data.split_at(4 * self.header.layout.n_speed)
    }

    /// Borrow the data in place as a [`Table`]. Needs the data 4-byte aligned in memory
    /// (put the image in a `#[repr(align(4))]` buffer or a flash section) and a
    /// little-endian target; otherwise use [`Self::copy_into`].
    pub fn table(&self) -> Result<Table<'a>, ImageError> {
        if cfg!(target_endian = "big") {
            return Err(ImageError::Misaligned);
        }
        let (tmax, id) = self.split();
        let tmax: &[f32] = bytemuck::try_cast_slice(tmax).map_err(|_| ImageError::Misaligned)?;
        let id: &[f32] = bytemuck::try_cast_slice(id).map_err(|_| ImageError::Misaligned)?;
        Ok(Table::new(self.header, tmax, id)?)
    }

    /// Copy the data into caller buffers (any alignment, any endianness):
    /// `tmax_nm` needs `n_speed` values, `id_a` `n_speed·n_torque`.
    pub fn copy_into(&self, tmax_nm: &mut [f32], id_a: &mut [f32]) -> Result<(), ImageError> {
        let layout = self.header.layout;
        layout.check_lengths(tmax_nm.len(), id_a.len())?;
        let (t, i) = self.split();
        for (k, v) in tmax_nm.iter_mut().enumerate() {
            *v = get_f32(t, 4 * k);
        }
        for (k, v) in id_a.iter_mut().enumerate() {
            *v = get_f32(i, 4 * k);
        }
        Ok(())
    }
}

/// The lookup constants and the motor record of a header whose fields start at `b` and
/// whose layout is `layout`.
fn parse_constants(bytes: &[u8], b: usize, layout: TableLayout) -> (TableHeader, MotorRecord) {
    let f = |k: usize| get_f32(bytes, b + 4 + 4 * k);
    let header = TableHeader {
        limits: TickLimits {
            torque_const: f(0),
            i_max: f(4),
            vdc: f(5),
            rpm_max: f(6),
            rad_s_per_rpm: f(7),
            modulation_limit: 1.0,
            voltage_reserve: 0.0,
        },
        psi_m: f(1),
        ld: f(2),
        lq: f(3),
        layout,
    };
    let record = MotorRecord {
        rs: f(8),
        c_fe: f(9),
        c_str: f(10),
        gamma: f(11),
        poles: get_u32(bytes, b + 52),
    };
    (header, record)
}
