//! A table set over magnet temperature (`table.bin` of kind 2): one complete table image of
//! either kind per magnet temperature, all of one layout, and the slow call that blends the
//! two slices bracketing the measured magnet temperature into a working table
//! ([`TableSet::blend`]) — off the current-control tick, as temperature changes over
//! minutes; the per-tick lookup is then the plain one of the working table.
//!
//! | offset | size | field |
//! |---|---|---|
//! | 0 | 16 | framing ([`super`]): magic, version 2, header bytes `24 + 4n`, kind 2 |
//! | 16 | 2 | the slices' kind `u16` (0 constant, 1 flux map) |
//! | 18 | 2 | `n`, the number of slices (2 ..= [`MAX_SLICES`]) |
//! | 20 | 4 | the reference magnet temperature (°C, `f32`): the motor's `temp_ref_c`, what "no temperature given" means |
//! | 24 | 4n | magnet temperatures (°C, `f32`), strictly increasing |
//! | 24 + 4n | … | the slices, each a complete image of its kind (own framing and CRC), coldest first |
//! | end−4 | 4 | CRC-32 of every byte before it |
//!
//! Between two slices every stored value is blended linearly in temperature, and so is a
//! constant table's ψm (linear in temperature by [`crate::temperature`]); a flux-map table's
//! flux grid is blended too, so its Newton steps see the map interpolated in temperature,
//! as the exact model does. Outside the slices' range the nearest slice is used and every
//! lookup carries [`Flags::TEMPERATURE_CLAMPED`]; a NaN temperature takes the coldest slice
//! (the largest magnet flux: the conservative choice for the voltage limit), flagged too.
use core::fmt;

use super::{
    AnyImage, ImageError, Kind, begin_frame, check_frame, end_frame_bytes, get_f32, get_u16, parse,
    put_f32, put_u16,
};
use crate::table::fluxmap::{FluxTable, FluxTableHeader, N_ARRAYS};
use crate::table::{AnyTable, Flags, Table};

/// Most slices a set holds.
pub const MAX_SLICES: usize = 16;

/// Why a set was rejected.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SetError {
    /// Fewer than 2 or more than [`MAX_SLICES`] slices.
    Count {
        /// The number given.
        n: usize,
    },
    /// A temperature not finite or not above the one before.
    Temperatures {
        /// Index of the offending temperature.
        index: usize,
    },
    /// A slice of another kind or layout, or with other constants than the first.
    SliceMismatch {
        /// Index of the slice.
        index: usize,
    },
    /// The working buffer is shorter than [`TableSet::working_len`].
    WorkTooShort {
        /// Values needed.
        needed: usize,
        /// Values given.
        got: usize,
    },
    /// A set needs a magnet temperature (and a working buffer) to make a table.
    NeedsTemperature,
    /// The image is a single table (of the kind tag `kind`), not a set over magnet
    /// temperature.
    NotASet {
        /// The image's kind tag.
        kind: u16,
    },
}

impl fmt::Display for SetError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            SetError::Count { n } => write!(f, "a table set holds 2 ..= {MAX_SLICES} slices (got {n})"),
            SetError::Temperatures { index } => write!(
                f,
                "the set's magnet temperatures must be finite and strictly increasing (temperature {index})"
            ),
            SetError::SliceMismatch { index } => write!(
                f,
                "slice {index} differs from slice 0 in kind, layout or constants"
            ),
            SetError::WorkTooShort { needed, got } => {
                write!(f, "working buffer of {got} values, the set needs {needed}")
            }
            SetError::NeedsTemperature => f.write_str(
                "a table set over magnet temperature: blend it at a magnet temperature into a working table",
            ),
            SetError::NotASet { kind } => write!(
                f,
                "this image is a single table (kind {kind}), not a table set over magnet temperature: make the table from it directly (C: lmc_table_from_image)"
            ),
        }
    }
}

/// A validated table set, borrowing its bytes.
#[derive(Clone, Copy, Debug)]
pub struct TableSet<'a> {
    kind: Kind,
    n: usize,
    reference_c: f32,
    temps_c: [f32; MAX_SLICES],
    slices: [&'a [u8]; MAX_SLICES],
}

/// Bytes before the first slice of a set of `n` slices.
pub const fn set_header_bytes(n: usize) -> usize {
    24 + 4 * n
}

/// The length of the slice image at the start of `bytes`: its header size, its stated data
/// bytes and the CRC (checked against the bytes when the slice is parsed).
fn slice_len(bytes: &[u8]) -> Result<usize, ImageError> {
    let data_field = match super::version_and_kind(bytes)? {
        (super::FORMAT_VERSION, Kind::Constant) => super::constant::DATA_BYTES_AT,
        (super::FORMAT_VERSION, Kind::FluxMap) => super::fluxmap::DATA_BYTES_AT,
        _ => return Err(SetError::SliceMismatch { index: 0 }.into()),
    };
    let header = usize::from(get_u16(bytes, 10));
    Ok(header + super::get_u32(bytes, data_field) as usize + 4)
}

impl<'a> TableSet<'a> {
    /// Validate `bytes`: the set's framing and CRC, its temperatures, and every slice through
    /// its kind's own checks; slices of one kind and layout with the same constants (a
    /// constant table's ψm aside).
    pub fn parse(bytes: &'a [u8]) -> Result<Self, ImageError> {
        let (_, kind) = super::version_and_kind(bytes)?;
        if kind != Kind::Set {
            return Err(SetError::NotASet { kind: kind as u16 }.into());
        }
        let n = usize::from(get_u16(bytes, 18));
        if !(2..=MAX_SLICES).contains(&n) {
            return Err(SetError::Count { n }.into());
        }
        let header = set_header_bytes(n);
        let data = bytes.len().saturating_sub(header + 4);
        let (_, body) = check_frame(bytes, Kind::Set, header, data)?;
        let slice_kind = match get_u16(bytes, 16) {
            0 => Kind::Constant,
            1 => Kind::FluxMap,
            k => {
                return Err(ImageError::UnsupportedVersion {
                    version: 2,
                    kind: k,
                });
            }
        };
        let mut set = TableSet {
            kind: slice_kind,
            n,
            reference_c: get_f32(bytes, 20),
            temps_c: [0.0; MAX_SLICES],
            slices: [&[]; MAX_SLICES],
        };
        for k in 0..n {
            let t = get_f32(bytes, 24 + 4 * k);
            if !t.is_finite() || (k > 0 && t <= set.temps_c[k - 1]) {
                return Err(SetError::Temperatures { index: k }.into());
            }
            set.temps_c[k] = t;
        }
        let mut rest = body;
        if !set.reference_c.is_finite() {
            return Err(SetError::Temperatures { index: n }.into());
        }
        for k in 0..n {
            let len = slice_len(rest)?.min(rest.len());
            let (slice, tail) = rest.split_at(len);
            set.slices[k] = slice;
            rest = tail;
            set.check_slice(k)?;
        }
        if !rest.is_empty() {
            return Err(ImageError::BadSize {
                expected: bytes.len() - rest.len(),
                got: bytes.len(),
            });
        }
        Ok(set)
    }

    /// Slice `k` parsed, and matching slice 0.
    fn check_slice(&self, k: usize) -> Result<(), ImageError> {
        let mismatch = ImageError::from(SetError::SliceMismatch { index: k });
        match (parse(self.slices[k])?, parse(self.slices[0])?) {
            (AnyImage::Constant(a), AnyImage::Constant(b)) if self.kind == Kind::Constant => {
                // One table's constants, each slice with its own ψm.
                let plain = |h: crate::TableHeader| crate::TableHeader { psi_m: 0.0, ..h };
                let same = plain(a.header) == plain(b.header);
                if same { Ok(()) } else { Err(mismatch) }
            }
            (AnyImage::FluxMap(a), AnyImage::FluxMap(b)) if self.kind == Kind::FluxMap => {
                // Each slice measured its own flux-grid margin; the rest is one table's.
                let plain = |h: crate::table::fluxmap::FluxTableHeader| {
                    crate::table::fluxmap::FluxTableHeader {
                        flux_margin: 0.0,
                        ..h
                    }
                };
                // Slices with and without `tbind_nm` and `flux_margin_eq`: all or none.
                let arrays =
                    |i: &super::FluxImage<'_>| (i.has_tbind(), i.has_margins(), i.has_lower_half());
                if plain(a.header) == plain(b.header) && arrays(&a) == arrays(&b) {
                    Ok(())
                } else {
                    Err(mismatch)
                }
            }
            _ => Err(mismatch),
        }
    }

    /// The reference magnet temperature (°C): what "no temperature given" means.
    pub fn reference_temp_c(&self) -> f32 {
        self.reference_c
    }

    /// The kind of the slices.
    pub fn slice_kind(&self) -> Kind {
        self.kind
    }

    /// The slices' magnet temperatures (°C), coldest first.
    pub fn magnet_temps_c(&self) -> &[f32] {
        &self.temps_c[..self.n]
    }

    /// Slice `k`'s image bytes (a complete table image of its kind).
    pub fn slice(&self, k: usize) -> Option<&'a [u8]> {
        self.slices[..self.n].get(k).copied()
    }

    /// `f32` values of the working buffer [`Self::blend`] fills.
    pub fn working_len(&self) -> usize {
        match parse(self.slices[0]) {
            Ok(AnyImage::Constant(i)) => i.header.layout.data_bytes() / 4,
            Ok(AnyImage::FluxMap(i)) => {
                let halves = if i.has_lower_half() { 2 } else { 1 };
                halves * i.header.layout.data_bytes() / 4
            }
            _ => 0,
        }
    }

    /// `(lower slice, weight of the upper one, clamped)` for `magnet_temp_c`.
    fn bracket(&self, magnet_temp_c: f32) -> (usize, f32, bool) {
        let t = &self.temps_c[..self.n];
        let (lo, hi) = (t[0], t[self.n - 1]);
        if magnet_temp_c.is_nan() || magnet_temp_c <= lo {
            return (0, 0.0, magnet_temp_c.is_nan() || magnet_temp_c < lo);
        }
        if magnet_temp_c >= hi {
            return (self.n - 2, 1.0, magnet_temp_c > hi);
        }
        let k = (1..self.n)
            .find(|&k| magnet_temp_c <= t[k])
            .unwrap_or(self.n - 1)
            - 1;
        (k, (magnet_temp_c - t[k]) / (t[k + 1] - t[k]), false)
    }

    /// The working table at `magnet_temp_c` (°C): the two bracketing slices blended into
    /// `work` ([`Self::working_len`] values), ψm of a constant table likewise; outside the
    /// slices' range (or NaN) the nearest (coldest) slice, and every lookup of the table
    /// flags [`Flags::TEMPERATURE_CLAMPED`]. The slow call: a CRC and value check of two
    /// slices, a blend of every value and the table's construction (instructions measured
    /// by `scripts/firmware.sh`).
    pub fn blend<'b>(
        &self,
        magnet_temp_c: f32,
        work: &'b mut [f32],
    ) -> Result<AnyTable<'b>, ImageError> {
        let needed = self.working_len();
        if work.len() < needed {
            return Err(SetError::WorkTooShort {
                needed,
                got: work.len(),
            }
            .into());
        }
        let (k, w, clamped) = self.bracket(magnet_temp_c);
        let extra = if clamped {
            Flags::TEMPERATURE_CLAMPED
        } else {
            Flags::empty()
        };
        // At a slice's own temperature the blend is that slice, bit for bit.
        let mix = |a: f32, b: f32| if w >= 1.0 { b } else { a + w * (b - a) };
        let work = &mut work[..needed];
        match (parse(self.slices[k])?, parse(self.slices[k + 1])?) {
            (AnyImage::Constant(a), AnyImage::Constant(b)) => {
                blend_values(work, |i| mix(a.value(i), b.value(i)));
                let mut h = a.header;
                h.psi_m = mix(a.header.psi_m, b.header.psi_m);
                let (tmax, id) = work.split_at(h.layout.n_speed);
                Ok(AnyTable::Constant(
                    Table::new(h, tmax, id)?.with_flags(extra),
                ))
            }
            (AnyImage::FluxMap(a), AnyImage::FluxMap(b)) => {
                blend_values(work, |i| mix(a.value(i), b.value(i)));
                let mut rest: &[f32] = work;
                let mut half = || {
                    let mut arrays: [&[f32]; N_ARRAYS] = [&[]; N_ARRAYS];
                    for (slot, n) in arrays.iter_mut().zip(a.header.layout.lengths()) {
                        let (head, tail) = rest.split_at(n.min(rest.len()));
                        *slot = head;
                        rest = tail;
                    }
                    arrays
                };
                // The blended margins are within the larger slice's.
                let margin = |x: Option<FluxTableHeader>, y: Option<FluxTableHeader>| {
                    let m = |h: Option<FluxTableHeader>| h.map_or(0.0, |h| h.flux_margin);
                    FluxTableHeader {
                        flux_margin: m(x).max(m(y)),
                        ..a.header
                    }
                };
                let upper = FluxTable::new(margin(Some(a.header), Some(b.header)), half())?;
                let table = match (a.lower_header(), b.lower_header()) {
                    (Some(x), Some(y)) => {
                        upper.with_lower_half(margin(Some(x), Some(y)), half())?
                    }
                    _ => upper,
                };
                Ok(AnyTable::FluxMap(table.with_flags(extra)))
            }
            _ => Err(SetError::SliceMismatch { index: k }.into()),
        }
    }
}

fn blend_values(work: &mut [f32], value: impl Fn(usize) -> f32) {
    for (i, v) in work.iter_mut().enumerate() {
        *v = value(i);
    }
}

/// Bytes of the set image of `slices` (each a complete image).
pub fn set_image_len(slices: &[&[u8]]) -> usize {
    set_header_bytes(slices.len()) + slices.iter().map(|s| s.len()).sum::<usize>() + 4
}

/// Write the set of `slices` (complete images of one kind, coldest first) at
/// `magnet_temps_c`, with the reference magnet temperature `reference_temp_c`, into `out` (at least [`set_image_len`] bytes); checked by reading it
/// back with [`TableSet::parse`]. Returns the length.
pub fn encode_set(
    reference_temp_c: f32,
    magnet_temps_c: &[f32],
    slices: &[&[u8]],
    out: &mut [u8],
) -> Result<usize, ImageError> {
    let n = slices.len();
    if !(2..=MAX_SLICES).contains(&n) || magnet_temps_c.len() != n {
        return Err(SetError::Count { n }.into());
    }
    let kind = match super::version_and_kind(slices[0])? {
        (_, Kind::Set) => return Err(SetError::SliceMismatch { index: 0 }.into()),
        (_, k) => k,
    };
    let header = set_header_bytes(n);
    let len = set_image_len(slices);
    let img = begin_frame(out, Kind::Set, header, len)?;
    put_u16(img, 16, kind as u16);
    put_u16(img, 18, n as u16);
    put_f32(img, 20, reference_temp_c);
    for (k, t) in magnet_temps_c.iter().enumerate() {
        put_f32(img, 24 + 4 * k, *t);
    }
    let mut at = header;
    for s in slices {
        img[at..at + s.len()].copy_from_slice(s);
        at += s.len();
    }
    end_frame_bytes(img);
    TableSet::parse(img)?;
    Ok(len)
}

// Used by the framing in `super` for a set's own kind.
impl From<SetError> for ImageError {
    fn from(e: SetError) -> Self {
        ImageError::Set(e)
    }
}
