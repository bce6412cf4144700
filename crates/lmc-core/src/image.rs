//! The binary table image (`table.bin`): a little-endian header, the f32 data and a CRC-32
//! trailer, validated before use and borrowed in place (no copy) where it is 4-byte
//! aligned.
//!
//! | offset | size | field |
//! |---|---|---|
//! | 0 | 8 | magic `b"LMCTABLE"` |
//! | 8 | 2 | format version `u16` ([`FORMAT_VERSION`]) |
//! | 10 | 2 | header bytes `u16` ([`HEADER_BYTES`] = 80) |
//! | 12 | 2 | `n_speed` `u16` |
//! | 14 | 2 | `n_torque` `u16` |
//! | 16 | 4×8 | `f32`: torque constant 3p/4, ψm (Wb), Ld (H), Lq (H), Imax (A), Vdc (V), rpm_max, rad/s per rpm |
//! | 48 | 4×4 | `f32`: rs (Ω), c_fe, c_str, γ (loss model, for the record) |
//! | 64 | 4 | poles `u32` |
//! | 68 | 4 | data bytes `u32` = 4·(n_speed + n_speed·n_torque) |
//! | 72 | 8 | reserved, zero |
//! | 80 | data | `tmax_nm[n_speed]` then `id_a[n_speed·n_torque]`, `f32` |
//! | end−4 | 4 | CRC-32 (ISO-HDLC, as zlib) of every byte before it |
//!
//! Any mismatch — magic, version, sizes, CRC, or a value the table rejects — is a typed
//! [`TableError`], never a panic or an out-of-bounds read.
use crc::{CRC_32_ISO_HDLC, Crc};

use crate::error::TableError;
use crate::machine::Machine;
use crate::table::{Stored, Table, TableHeader, TableLayout};

/// File magic.
pub const MAGIC: [u8; 8] = *b"LMCTABLE";
/// The format version this build writes and reads.
pub const FORMAT_VERSION: u16 = 1;
/// Bytes before the data.
pub const HEADER_BYTES: usize = 80;

const CRC32: Crc<u32> = Crc::<u32>::new(&CRC_32_ISO_HDLC);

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
) -> Result<usize, TableError> {
    // Validate through the same checks a reader applies.
    Table::new(*header, tmax_nm, id_a)?;
    let layout = header.layout;
    let len = image_len(layout);
    if out.len() < len {
        return Err(TableError::BadSize {
            expected: len,
            got: out.len(),
        });
    }
    let out = &mut out[..len];
    out.fill(0);
    out[0..8].copy_from_slice(&MAGIC);
    put_u16(out, 8, FORMAT_VERSION);
    put_u16(out, 10, HEADER_BYTES as u16);
    put_u16(out, 12, layout.n_speed as u16);
    put_u16(out, 14, layout.n_torque as u16);
    let m = header.machine;
    let floats = [
        m.torque_const,
        m.psi_m,
        m.ld,
        m.lq,
        m.i_max,
        header.vdc,
        header.rpm_max,
        header.rad_s_per_rpm,
        record.rs,
        record.c_fe,
        record.c_str,
        record.gamma,
    ];
    for (k, v) in floats.iter().enumerate() {
        put_f32(out, 16 + 4 * k, *v);
    }
    put_u32(out, 64, record.poles);
    put_u32(out, 68, layout.data_bytes() as u32);
    for (k, v) in tmax_nm.iter().chain(id_a.iter()).enumerate() {
        put_f32(out, HEADER_BYTES + 4 * k, *v);
    }
    let crc = CRC32.checksum(&out[..len - 4]);
    put_u32(out, len - 4, crc);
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
    /// Check magic, version, sizes and CRC of `bytes`.
    pub fn parse(bytes: &'a [u8]) -> Result<Self, TableError> {
        let layout = parse_layout(bytes)?;
        let len = image_len(layout);
        if bytes.len() != len {
            return Err(TableError::BadSize {
                expected: len,
                got: bytes.len(),
            });
        }
        let stored = get_u32(bytes, len - 4);
        let computed = CRC32.checksum(&bytes[..len - 4]);
        if stored != computed {
            return Err(TableError::BadCrc { stored, computed });
        }
        let (header, record) = parse_constants(bytes, layout);
        let image = TableImage {
            header,
            record,
            data: &bytes[HEADER_BYTES..len - 4],
        };
        // Validate the values now, so that a parsed image always makes a table.
        let (tmax, id) = image.split();
        let i_max = header.machine.i_max;
        let values = |part: &'a [u8], n: usize| (0..n).map(move |k| get_f32(part, 4 * k));
        Stored::TmaxNm.check(values(tmax, layout.n_speed), i_max)?;
        Stored::IdA.check(values(id, layout.id_len()), i_max)?;
        Ok(image)
    }

    fn split(&self) -> (&'a [u8], &'a [u8]) {
        self.data.split_at(4 * self.header.layout.n_speed)
    }

    /// Borrow the data in place as a [`Table`]. Needs the data 4-byte aligned in memory
    /// (put the image in a `#[repr(align(4))]` buffer or a flash section) and a
    /// little-endian target; otherwise use [`Self::copy_into`].
    pub fn table(&self) -> Result<Table<'a>, TableError> {
        if cfg!(target_endian = "big") {
            return Err(TableError::Misaligned);
        }
        let (tmax, id) = self.split();
        let tmax: &[f32] = bytemuck::try_cast_slice(tmax).map_err(|_| TableError::Misaligned)?;
        let id: &[f32] = bytemuck::try_cast_slice(id).map_err(|_| TableError::Misaligned)?;
        Table::new(self.header, tmax, id)
    }

    /// Copy the data into caller buffers (any alignment, any endianness):
    /// `tmax_nm` needs `n_speed` values, `id_a` `n_speed·n_torque`.
    pub fn copy_into(&self, tmax_nm: &mut [f32], id_a: &mut [f32]) -> Result<(), TableError> {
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

fn put_u16(out: &mut [u8], at: usize, v: u16) {
    out[at..at + 2].copy_from_slice(&v.to_le_bytes());
}

fn put_u32(out: &mut [u8], at: usize, v: u32) {
    out[at..at + 4].copy_from_slice(&v.to_le_bytes());
}

fn put_f32(out: &mut [u8], at: usize, v: f32) {
    out[at..at + 4].copy_from_slice(&v.to_le_bytes());
}

fn get_u16(b: &[u8], at: usize) -> u16 {
    let mut a = [0u8; 2];
    if let Some(s) = b.get(at..at + 2) {
        a.copy_from_slice(s);
    }
    u16::from_le_bytes(a)
}

fn get_u32(b: &[u8], at: usize) -> u32 {
    let mut a = [0u8; 4];
    if let Some(s) = b.get(at..at + 4) {
        a.copy_from_slice(s);
    }
    u32::from_le_bytes(a)
}

fn get_f32(b: &[u8], at: usize) -> f32 {
    f32::from_bits(get_u32(b, at))
}

/// Magic, version, header size and layout of an image (before its CRC is checked).
fn parse_layout(bytes: &[u8]) -> Result<TableLayout, TableError> {
    if bytes.len() < HEADER_BYTES + 4 {
        return Err(TableError::BadSize {
            expected: HEADER_BYTES + 4,
            got: bytes.len(),
        });
    }
    if bytes[0..8] != MAGIC {
        return Err(TableError::BadMagic);
    }
    let version = get_u16(bytes, 8);
    if version != FORMAT_VERSION {
        return Err(TableError::UnsupportedVersion { found: version });
    }
    if usize::from(get_u16(bytes, 10)) != HEADER_BYTES {
        return Err(TableError::BadSize {
            expected: HEADER_BYTES,
            got: usize::from(get_u16(bytes, 10)),
        });
    }
    let layout = TableLayout {
        n_speed: usize::from(get_u16(bytes, 12)),
        n_torque: usize::from(get_u16(bytes, 14)),
    };
    layout.validate()?;
    let data_bytes = get_u32(bytes, 68) as usize;
    if data_bytes != layout.data_bytes() {
        return Err(TableError::BadSize {
            expected: layout.data_bytes(),
            got: data_bytes,
        });
    }
    Ok(layout)
}

/// The lookup constants and the motor record of a header whose layout is `layout`.
fn parse_constants(bytes: &[u8], layout: TableLayout) -> (TableHeader, MotorRecord) {
    let f = |k: usize| get_f32(bytes, 16 + 4 * k);
    let header = TableHeader {
        machine: Machine {
            torque_const: f(0),
            psi_m: f(1),
            ld: f(2),
            lq: f(3),
            i_max: f(4),
        },
        vdc: f(5),
        rpm_max: f(6),
        rad_s_per_rpm: f(7),
        layout,
    };
    let record = MotorRecord {
        rs: f(8),
        c_fe: f(9),
        c_str: f(10),
        gamma: f(11),
        poles: get_u32(bytes, 64),
    };
    (header, record)
}
