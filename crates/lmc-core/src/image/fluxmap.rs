//! The flux-map kind's image payload ([`crate::table::fluxmap`]), inside the framing of
//! [`crate::image`] (format version 2, kind 1).
//!
//! | offset | size | field |
//! |---|---|---|
//! | 0 | 16 | framing: magic, version 2, header bytes = [`FLUX_HEADER_BYTES`], kind 1, reserved |
//! | 16 | 5×2 | `u16`: n_speed, n_torque, n_eq, n_fd, n_fq |
//! | 26 | 2 | `u16` halves: 0 (one half, serving both signs of torque; images written before this field) or 2 (the `iq ≥ 0` half, then the `iq < 0` half reflected: [`crate::table::fluxmap::FluxTable::with_lower_half`]) |
//! | 28 | 6×4 | `f32`: torque constant (3/2)(p/2), Imax (A), Vdc (V), rpm_max, eq_speed_max (rpm), rad/s per rpm |
//! | 52 | 4 | poles `u32` |
//! | 56 | 4 | data bytes `u32` |
//! | 60 | 4 | `f32` modulation limit m |
//! | 64 | 4 | `f32` voltage reserve r |
//! | 68 | 4 | `f32` flux margin ([`crate::table::fluxmap::FluxTableHeader::flux_margin`] of the `iq ≥ 0` half; zero in images written before it; the `iq < 0` half's is the largest of its `flux_margin_eq`) |
//! | 72 | data | the arrays of [`crate::table::fluxmap::ARRAY_NAMES`] in order (`f32`, lengths of [`FluxTableLayout::lengths`]; an image written before `flux_margin_eq` lacks that last array and reads it as the header's flux margin at every node; one written before `tbind_nm` lacks both, and reads that as [`crate::table::fluxmap::TBIND_ABSENT`]; the data bytes say which; with two halves, the nine arrays of each, one half after the other) |
//! | end−4 | 4 | CRC-32 |
use super::{
    ImageError, Kind, begin_frame, check_frame, end_frame, get_f32, get_u16, get_u32, put_u16,
    put_u32,
};
use crate::table::TickLimits;
use crate::table::fluxmap::{
    ARRAY_NAMES, FluxTable, FluxTableError, FluxTableHeader, FluxTableLayout, N_ARRAYS,
    N_ARRAYS_WITHOUT_MARGIN, N_ARRAYS_WITHOUT_TBIND, TBIND_ABSENT,
};

/// Offset of the data-bytes field (`u32`) of a flux-map image.
pub(super) const DATA_BYTES_AT: usize = 56;

/// Bytes before the data.
pub const FLUX_HEADER_BYTES: usize = 72;
/// Bytes before the data of an image written before the voltage factors: read with the
/// default factors (modulation limit 1, no reserve) and flux margin 0.
pub const FLUX_SHORT_HEADER_BYTES: usize = 64;

/// Offset of the halves field (`u16`).
const HALVES_AT: usize = 26;

/// Size of the image of a table with `layout` and one half.
pub fn flux_image_len(layout: FluxTableLayout) -> usize {
    FLUX_HEADER_BYTES + layout.data_bytes() + 4
}

/// Size of the image of `table` (one half or two).
pub fn flux_table_image_len(table: &FluxTable<'_>) -> usize {
    let halves = if table.lower().is_some() { 2 } else { 1 };
    FLUX_HEADER_BYTES + halves * table.header().layout.data_bytes() + 4
}

/// Write the image of `table` (one half or two, [`FluxTable::with_lower_half`]) into `out`
/// (at least [`flux_table_image_len`] bytes).
pub fn encode_flux_table(
    table: &FluxTable<'_>,
    poles: u32,
    out: &mut [u8],
) -> Result<usize, ImageError> {
    let Some(lower) = table.lower() else {
        return encode_flux(table.header(), poles, table.arrays(), out);
    };
    let (h, l) = (table.header(), table.header().layout);
    let len = flux_table_image_len(table);
    let out = begin_frame(out, Kind::FluxMap, FLUX_HEADER_BYTES, len)?;
    put_header(out, h, poles, 2 * l.data_bytes());
    put_u16(out, HALVES_AT, 2);
    let values = table.arrays().into_iter().chain(lower.arrays());
    end_frame(out, FLUX_HEADER_BYTES, values.flat_map(|a| a.iter()));
    Ok(len)
}

/// The header fields of a flux-map image (after the framing), `data_bytes` of data.
fn put_header(out: &mut [u8], h: &FluxTableHeader, poles: u32, data_bytes: usize) {
    let l = h.layout;
    for (k, n) in [l.n_speed, l.n_torque, l.n_eq, l.n_fd, l.n_fq]
        .iter()
        .enumerate()
    {
        put_u16(out, 16 + 2 * k, *n as u16);
    }
    for (k, (_, v)) in h.constants().iter().enumerate() {
        put_u32(out, 28 + 4 * k, v.to_bits());
    }
    put_u32(out, 52, poles);
    put_u32(out, 56, data_bytes as u32);
    put_u32(out, 60, h.limits.modulation_limit.to_bits());
    put_u32(out, 64, h.limits.voltage_reserve.to_bits());
    put_u32(out, 68, h.flux_margin.to_bits());
}

/// Write the image of a flux-map table into `out` (at least [`flux_image_len`] bytes).
pub fn encode_flux(
    h: &FluxTableHeader,
    poles: u32,
    arrays: [&[f32]; N_ARRAYS],
    out: &mut [u8],
) -> Result<usize, ImageError> {
    FluxTable::new(*h, arrays)?;
    let l = h.layout;
    let len = flux_image_len(l);
    let out = begin_frame(out, Kind::FluxMap, FLUX_HEADER_BYTES, len)?;
    put_header(out, h, poles, l.data_bytes());
    end_frame(out, FLUX_HEADER_BYTES, arrays.iter().flat_map(|a| a.iter()));
    Ok(len)
}

/// A validated flux-map image: its header, pole count and data (copy it out with
/// [`FluxImage::copy_into`]).
#[derive(Clone, Copy, Debug)]
pub struct FluxImage<'a> {
    /// The lookup constants.
    pub header: FluxTableHeader,
    /// Number of poles.
    pub poles: u32,
    /// Arrays stored per half: [`N_ARRAYS`], [`N_ARRAYS_WITHOUT_MARGIN`] or
    /// [`N_ARRAYS_WITHOUT_TBIND`] (written before the later ones).
    arrays: usize,
    /// Halves stored: 1, or 2 (the `iq < 0` half after the other, all arrays).
    halves: usize,
    data: &'a [u8],
}

impl<'a> FluxImage<'a> {
    /// Validate `bytes`: the framing (version 2, kind 1), sizes, CRC, and the table's own
    /// checks.
    pub fn parse(bytes: &'a [u8]) -> Result<Self, ImageError> {
        super::version_and_kind(bytes)?;
        let header_bytes = if usize::from(get_u16(bytes, 10)) == FLUX_SHORT_HEADER_BYTES {
            FLUX_SHORT_HEADER_BYTES
        } else {
            FLUX_HEADER_BYTES
        };
        if bytes.len() < header_bytes + 4 {
            return Err(ImageError::BadSize {
                expected: header_bytes + 4,
                got: bytes.len(),
            });
        }
        let n = |k: usize| usize::from(get_u16(bytes, 16 + 2 * k));
        let layout = FluxTableLayout {
            n_speed: n(0),
            n_torque: n(1),
            n_eq: n(2),
            n_fd: n(3),
            n_fq: n(4),
        };
        if !layout.is_valid() {
            return Err(FluxTableError::BadLayout { layout }.into());
        }
        let stated = get_u32(bytes, DATA_BYTES_AT) as usize;
        let halves = if get_u16(bytes, HALVES_AT) == 2 { 2 } else { 1 };
        let older = [N_ARRAYS_WITHOUT_MARGIN, N_ARRAYS_WITHOUT_TBIND];
        let Some(arrays) = core::iter::once(N_ARRAYS)
            .chain(older.into_iter().filter(|_| halves == 1))
            .find(|&a| stated == halves * layout.data_bytes_of(a))
        else {
            return Err(ImageError::BadSize {
                expected: halves * layout.data_bytes(),
                got: stated,
            });
        };
        let (_, data) = check_frame(bytes, Kind::FluxMap, header_bytes, stated)?;
        let factor = |at: usize, default: f32| {
            if header_bytes == FLUX_HEADER_BYTES {
                get_f32(bytes, at)
            } else {
                default
            }
        };
        let f = |k: usize| get_f32(bytes, 28 + 4 * k);
        let header = FluxTableHeader {
            limits: TickLimits {
                torque_const: f(0),
                i_max: f(1),
                vdc: f(2),
                rpm_max: f(3),
                rad_s_per_rpm: f(5),
                modulation_limit: factor(60, 1.0),
                voltage_reserve: factor(64, 0.0),
            },
            eq_speed_max: f(4),
            flux_margin: factor(68, 0.0),
            layout,
        };
        let image = FluxImage {
            header,
            poles: get_u32(bytes, 52),
            arrays,
            halves,
            data,
        };
        // Validate the values now, through the table's own checks, on a copy of each array.
        image.check()?;
        Ok(image)
    }

    /// Whether the image holds `tbind_nm` (images written before it do not: the borrowed
    /// table has it empty, a copy [`TBIND_ABSENT`]).
    pub fn has_tbind(&self) -> bool {
        self.arrays > N_ARRAYS_WITHOUT_TBIND
    }

    /// Whether the image holds `flux_margin_eq` (images written before it do not: the
    /// borrowed table has it empty, a copy the header's flux margin at every node).
    pub fn has_margins(&self) -> bool {
        self.arrays == N_ARRAYS
    }

    /// Whether the image holds the `iq < 0` half too ([`FluxTable::with_lower_half`]).
    pub fn has_lower_half(&self) -> bool {
        self.halves == 2
    }

    /// The header of the `iq < 0` half: the image's with the flux margin the largest of that
    /// half's `flux_margin_eq` (`None` with one half).
    pub fn lower_header(&self) -> Option<FluxTableHeader> {
        if !self.has_lower_half() {
            return None;
        }
        let l = self.header.layout;
        let (start, n) = (2 * l.data_bytes() / 4 - l.n_eq, l.n_eq);
        let most = (start..start + n).fold(0.0f32, |m, k| m.max(self.value(k)));
        Some(FluxTableHeader {
            flux_margin: most,
            ..self.header
        })
    }

    /// Lengths of the stored arrays of one half (0 for those an older image lacks).
    fn stored_lengths(&self) -> [usize; N_ARRAYS] {
        let mut n = self.header.layout.lengths();
        n[self.arrays..].fill(0);
        n
    }

    /// The `k`-th value of the arrays in order: stored; for an array an older image lacks,
    /// what the lookup reads it as ([`TBIND_ABSENT`] for `tbind_nm`, the header's flux margin
    /// for `flux_margin_eq`); 0 beyond the end.
    pub(crate) fn value(&self, k: usize) -> f32 {
        let l = self.header.layout;
        if k < self.data.len() / 4 {
            get_f32(self.data, 4 * k)
        } else if k < l.data_bytes_of(N_ARRAYS_WITHOUT_MARGIN) / 4 {
            TBIND_ABSENT
        } else if k < l.data_bytes() / 4 {
            self.header.flux_margin
        } else {
            0.0
        }
    }

    fn check(&self) -> Result<(), ImageError> {
        let mut start = 0;
        let lengths = self.stored_lengths();
        let halves = ARRAY_NAMES
            .into_iter()
            .zip(lengths)
            .cycle()
            .take(self.halves * N_ARRAYS);
        for (array, n) in halves {
            if let Some(index) = (0..n).find(|&i| !self.value(start + i).is_finite()) {
                let value = self.value(start + index);
                return Err(FluxTableError::NonFiniteValue {
                    array,
                    index,
                    value,
                }
                .into());
            }
            start += n;
        }
        Ok(())
    }

    /// Borrow the data in place as a [`FluxTable`]. Needs the data 4-byte aligned in memory
    /// and a little-endian target (as [`super::TableImage::table`]); otherwise use
    /// [`Self::copy_into`].
    pub fn table(&self) -> Result<FluxTable<'a>, ImageError> {
        if cfg!(target_endian = "big") {
            return Err(ImageError::Misaligned);
        }
        let all: &'a [f32] =
            bytemuck::try_cast_slice(self.data).map_err(|_| ImageError::Misaligned)?;
        let mut rest = all;
        let mut half = || {
            let mut arrays: [&'a [f32]; N_ARRAYS] = [&[]; N_ARRAYS];
            for (a, n) in arrays.iter_mut().zip(self.stored_lengths()) {
                let (head, tail) = rest.split_at(n.min(rest.len()));
                *a = head;
                rest = tail;
            }
            arrays
        };
        let table = FluxTable::new(self.header, half())?;
        Ok(match self.lower_header() {
            Some(h) => table.with_lower_half(h, half())?,
            None => table,
        })
    }

    /// Copy the arrays into caller buffers (lengths of [`FluxTableLayout::lengths`]); the
    /// `tbind_nm` of an image without it is filled with [`TBIND_ABSENT`] (the lookup then
    /// tests the voltage at the interior point, as for the borrowed table), the
    /// `flux_margin_eq` of one without it with the header's flux margin (the lookup keeps to
    /// it everywhere, as for the borrowed table).
    pub fn copy_into(&self, out: [&mut [f32]; N_ARRAYS]) -> Result<(), ImageError> {
        self.copy_half(0, out)
    }

    /// Copy the `iq < 0` half's arrays into caller buffers (as [`Self::copy_into`]); an image
    /// with one half leaves them as they are and returns `false`.
    pub fn copy_lower_into(&self, out: [&mut [f32]; N_ARRAYS]) -> Result<bool, ImageError> {
        if !self.has_lower_half() {
            return Ok(false);
        }
        self.copy_half(self.header.layout.data_bytes() / 4, out)?;
        Ok(true)
    }

    /// Copy one half's arrays, its values from the `start`-th on, into `out`.
    fn copy_half(&self, start: usize, out: [&mut [f32]; N_ARRAYS]) -> Result<(), ImageError> {
        let mut k = start;
        for ((buf, n), array) in out
            .into_iter()
            .zip(self.header.layout.lengths())
            .zip(ARRAY_NAMES)
        {
            if buf.len() != n {
                return Err(FluxTableError::LengthMismatch {
                    array,
                    expected: n,
                    got: buf.len(),
                }
                .into());
            }
            for v in buf.iter_mut() {
                *v = self.value(k);
                k += 1;
            }
        }
        Ok(())
    }
}
