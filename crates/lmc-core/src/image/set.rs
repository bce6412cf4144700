//! A table set over magnet temperature, and optionally over winding temperature too
//! (`table.bin` of kind 2): one complete table image of either kind per temperature node,
//! all of one layout, and the slow call that blends the slices bracketing the estimated
//! temperatures into a working table ([`TableSet::blend`], [`TableSet::blend_with_winding`])
//! — off the current-control tick, as temperatures change over minutes; the per-tick lookup
//! is then the plain one of the working table, whatever the axes.
//!
//! | offset | size | field |
//! |---|---|---|
//! | 0 | 16 | framing ([`super`]): magic, version 2, header bytes `24 + 4n` (no winding axis) or `32 + 4n + 4m`, kind 2 |
//! | 16 | 2 | the slices' kind `u16` (0 constant, 1 flux map) |
//! | 18 | 2 | `n`, the number of magnet temperatures |
//! | 20 | 4 | the reference magnet temperature (°C, `f32`): the motor's `temp_ref_c`, what "no temperature given" means |
//! | 24 | 4n | magnet temperatures (°C, `f32`), strictly increasing |
//! | 24 + 4n | 2 | `m`, the number of winding temperatures (only with a winding axis) |
//! | 26 + 4n | 2 | reserved, zero |
//! | 28 + 4n | 4 | the reference winding temperature (°C, `f32`) |
//! | 32 + 4n | 4m | winding temperatures (°C, `f32`), strictly increasing |
//! | header | … | the `n·m` slices (2 ..= [`MAX_SLICES`]; `m = 1` without the axis), each a complete image of its kind (own framing and CRC), magnet-major: slice `k·m + j` at magnet temperature `k`, winding temperature `j` |
//! | end−4 | 4 | CRC-32 of every byte before it |
//!
//! Between slices every stored value is blended linearly in each temperature (bilinear over
//! the four slices around the two temperatures), and so is a constant table's ψm (linear in
//! temperature by [`crate::temperature`]); a flux-map table's flux grid is blended too, so
//! its Newton steps see the map interpolated in temperature, as the exact model does. The
//! winding temperature moves only the loss-minimizing interior points (through `rs`, the
//! weight of copper against iron loss), so that axis is what a hot winding costs in excess
//! loss (docs/results.md, "Per tick at the limit"). Outside an axis' range the nearest node
//! is used and every lookup carries [`Flags::TEMPERATURE_CLAMPED`]; a NaN temperature takes
//! the coldest node (for the magnet the largest flux: the conservative choice for the
//! voltage limit), flagged too. A set without a winding axis was made at the motor's
//! reference winding temperature and ignores the winding temperature it is given.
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
    /// Fewer than 2 or more than [`MAX_SLICES`] slices (magnet × winding temperatures).
    Count {
        /// The number given.
        n: usize,
    },
    /// A temperature not finite or not above the one before (magnet temperatures first,
    /// then the reference, then the winding temperatures and their reference).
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
            SetError::Count { n } => write!(
                f,
                "a table set holds 2 ..= {MAX_SLICES} slices, magnet times winding temperatures (got {n})"
            ),
            SetError::Temperatures { index } => write!(
                f,
                "the set's magnet and winding temperatures must be finite and strictly increasing (temperature {index})"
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
    magnet: Axis,
    /// `n = 1` and a NaN reference without a winding axis.
    winding: Axis,
    slices: [&'a [u8]; MAX_SLICES],
}

/// One temperature axis of a set: its nodes (°C, strictly increasing) and reference.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Axis {
    n: usize,
    reference_c: f32,
    temps_c: [f32; MAX_SLICES],
}

/// The two nodes of an axis around a temperature and the weight of the upper one.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Bracket {
    lo: usize,
    hi: usize,
    weight: f32,
    clamped: bool,
}

impl Axis {
    const NONE: Axis = Axis {
        n: 1,
        reference_c: f32::NAN,
        temps_c: [f32::NAN; MAX_SLICES],
    };

    fn temps(&self) -> &[f32] {
        &self.temps_c[..self.n]
    }

    /// Read `n` temperatures at `at`, each finite and above the one before; `first` numbers
    /// them in errors.
    fn read(
        bytes: &[u8],
        at: usize,
        n: usize,
        reference_c: f32,
        first: usize,
    ) -> Result<Axis, SetError> {
        let mut axis = Axis {
            n,
            reference_c,
            temps_c: [0.0; MAX_SLICES],
        };
        for k in 0..n {
            let t = get_f32(bytes, at + 4 * k);
            if !t.is_finite() || (k > 0 && t <= axis.temps_c[k - 1]) {
                return Err(SetError::Temperatures { index: first + k });
            }
            axis.temps_c[k] = t;
        }
        if !reference_c.is_finite() {
            return Err(SetError::Temperatures { index: first + n });
        }
        Ok(axis)
    }

    /// The nodes around `t` (°C): outside the range (or NaN) the nearest node (NaN: the
    /// coldest), clamped; on one node that node, clamped at any other temperature.
    fn bracket(&self, t: f32) -> Bracket {
        let temps = self.temps();
        let (first, last) = (temps[0], temps[self.n - 1]);
        let at = |k: usize, clamped: bool| Bracket {
            lo: k,
            hi: k,
            weight: 0.0,
            clamped,
        };
        if t.is_nan() || t <= first {
            return at(0, t.is_nan() || t < first);
        }
        if t >= last {
            return at(self.n - 1, t > last);
        }
        let hi = (1..self.n).find(|&k| t <= temps[k]).unwrap_or(self.n - 1);
        Bracket {
            lo: hi - 1,
            hi,
            weight: (t - temps[hi - 1]) / (temps[hi] - temps[hi - 1]),
            clamped: false,
        }
    }
}

/// Bytes before the first slice of a set of `n` magnet temperatures and no winding axis.
pub const fn set_header_bytes(n: usize) -> usize {
    24 + 4 * n
}

/// Bytes before the first slice of a set of `n` magnet and `m` winding temperatures (`m = 0`:
/// no winding axis).
pub const fn set_axes_header_bytes(n: usize, m: usize) -> usize {
    if m == 0 {
        set_header_bytes(n)
    } else {
        32 + 4 * n + 4 * m
    }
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
        let stated = usize::from(get_u16(bytes, 10));
        let m = if n <= MAX_SLICES && stated != set_header_bytes(n) {
            usize::from(get_u16(bytes, set_header_bytes(n)))
        } else {
            0
        };
        let count = n * m.max(1);
        if n == 0 || !(2..=MAX_SLICES).contains(&count) {
            return Err(SetError::Count { n: count }.into());
        }
        let header = set_axes_header_bytes(n, m);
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
        let magnet = Axis::read(bytes, 24, n, get_f32(bytes, 20), 0)?;
        let winding = match m {
            0 => Axis::NONE,
            m => Axis::read(bytes, 32 + 4 * n, m, get_f32(bytes, 28 + 4 * n), n + 1)?,
        };
        let mut set = TableSet {
            kind: slice_kind,
            magnet,
            winding,
            slices: [&[]; MAX_SLICES],
        };
        let mut rest = body;
        for k in 0..count {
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
        self.magnet.reference_c
    }

    /// The kind of the slices.
    pub fn slice_kind(&self) -> Kind {
        self.kind
    }

    /// The slices' magnet temperatures (°C), coldest first.
    pub fn magnet_temps_c(&self) -> &[f32] {
        self.magnet.temps()
    }

    /// The winding temperatures (°C), coldest first; empty for a set without a winding axis.
    pub fn winding_temps_c(&self) -> &[f32] {
        if self.has_winding_axis() {
            self.winding.temps()
        } else {
            &[]
        }
    }

    /// The reference winding temperature (°C) a set with a winding axis blends at when no
    /// winding temperature is given ([`Self::blend`]); NaN without the axis.
    pub fn reference_winding_temp_c(&self) -> f32 {
        self.winding.reference_c
    }

    /// Whether the set has a winding-temperature axis.
    pub fn has_winding_axis(&self) -> bool {
        !self.winding.reference_c.is_nan()
    }

    /// The number of slices: magnet × winding temperatures.
    pub fn slice_count(&self) -> usize {
        self.magnet.n * self.winding.n
    }

    /// Slice `k`'s image bytes (a complete table image of its kind; magnet-major, so slice
    /// `k·m + j` is at magnet temperature `k` and winding temperature `j` of `m`).
    pub fn slice(&self, k: usize) -> Option<&'a [u8]> {
        self.slices[..self.slice_count()].get(k).copied()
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

    /// The working table at `magnet_temp_c` (°C) and the reference winding temperature: the
    /// slices around it blended into `work` ([`Self::working_len`] values), ψm of a constant
    /// table likewise; outside the slices' range (or NaN) the nearest (coldest) slice, and
    /// every lookup of the table flags [`Flags::TEMPERATURE_CLAMPED`]. The slow call: a CRC
    /// and value check of the slices used, a blend of every value and the table's
    /// construction (instructions measured by `scripts/firmware.sh`).
    pub fn blend<'b>(
        &self,
        magnet_temp_c: f32,
        work: &'b mut [f32],
    ) -> Result<AnyTable<'b>, ImageError> {
        let winding = Bracket {
            clamped: false,
            ..self.winding.bracket(self.winding.reference_c)
        };
        self.blend_between(self.magnet.bracket(magnet_temp_c), winding, work)
    }

    /// [`Self::blend`] at the winding temperature `winding_temp_c` (°C) too: bilinear over
    /// the four slices around the two temperatures; outside the winding axis' range (or
    /// NaN) its nearest (NaN: coldest) node, flagged [`Flags::TEMPERATURE_CLAMPED`]. A set
    /// without a winding axis ignores `winding_temp_c` ([`Self::blend`]).
    pub fn blend_with_winding<'b>(
        &self,
        magnet_temp_c: f32,
        winding_temp_c: f32,
        work: &'b mut [f32],
    ) -> Result<AnyTable<'b>, ImageError> {
        if !self.has_winding_axis() {
            return self.blend(magnet_temp_c, work);
        }
        let (magnet, winding) = (
            self.magnet.bracket(magnet_temp_c),
            self.winding.bracket(winding_temp_c),
        );
        self.blend_between(magnet, winding, work)
    }

    /// Blend the four slices around `magnet` and `winding` into `work`.
    fn blend_between<'b>(
        &self,
        magnet: Bracket,
        winding: Bracket,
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
        let m = self.winding.n;
        let corners = [
            magnet.lo * m + winding.lo,
            magnet.hi * m + winding.lo,
            magnet.lo * m + winding.hi,
            magnet.hi * m + winding.hi,
        ];
        let w = Weights {
            magnet: magnet.weight,
            winding: winding.weight,
        };
        let extra = if magnet.clamped || winding.clamped {
            Flags::TEMPERATURE_CLAMPED
        } else {
            Flags::empty()
        };
        let work = &mut work[..needed];
        let table = match self.kind {
            Kind::Constant => {
                let c = self.corners(corners, |b| match parse(b)? {
                    AnyImage::Constant(i) => Ok(i),
                    _ => Err(SetError::SliceMismatch { index: 0 }.into()),
                })?;
                blend_constant(&c, w, work)?
            }
            _ => {
                let c = self.corners(corners, |b| match parse(b)? {
                    AnyImage::FluxMap(i) => Ok(i),
                    _ => Err(SetError::SliceMismatch { index: 0 }.into()),
                })?;
                blend_flux(&c, w, work)?
            }
        };
        Ok(table.with_flags(extra))
    }

    /// The images of the four corner slices, each distinct slice parsed (CRC and values
    /// checked) once.
    fn corners<T: Copy>(
        &self,
        index: [usize; 4],
        parse_one: impl Fn(&'a [u8]) -> Result<T, ImageError>,
    ) -> Result<[T; 4], ImageError> {
        let first = parse_one(self.slices[index[0]])?;
        let mut out = [first; 4];
        for i in 1..4 {
            out[i] = match (0..i).find(|&p| index[p] == index[i]) {
                Some(p) => out[p],
                None => parse_one(self.slices[index[i]])?,
            };
        }
        Ok(out)
    }
}

/// The weights of the upper magnet and winding nodes (0 ..= 1).
#[derive(Clone, Copy, Debug)]
struct Weights {
    magnet: f32,
    winding: f32,
}

impl Weights {
    /// Bilinear in the corners' values `v(c)` (corners ordered magnet-fastest, as in
    /// `TableSet::blend_between`); a zero weight reads only the lower corners, so at a
    /// slice's own temperatures the blend is that slice, bit for bit.
    fn mix(&self, v: impl Fn(usize) -> f32) -> f32 {
        let row = |j: usize| lerp(v(2 * j), || v(2 * j + 1), self.magnet);
        lerp(row(0), || row(1), self.winding)
    }
}

/// `a + w·(b − a)`, `a` itself at `w = 0` (`b` not evaluated) and `b` at `w ≥ 1`.
fn lerp(a: f32, b: impl FnOnce() -> f32, w: f32) -> f32 {
    if w <= 0.0 {
        a
    } else if w >= 1.0 {
        b()
    } else {
        a + w * (b() - a)
    }
}

/// The constant table blended from four corner slices into `work`.
fn blend_constant<'b>(
    c: &[super::TableImage<'_>; 4],
    w: Weights,
    work: &'b mut [f32],
) -> Result<AnyTable<'b>, ImageError> {
    blend_values(work, |i| w.mix(|k| c[k].value(i)));
    let mut h = c[0].header;
    h.psi_m = w.mix(|k| c[k].header.psi_m);
    let (tmax, id) = work.split_at(h.layout.n_speed);
    Ok(AnyTable::Constant(Table::new(h, tmax, id)?))
}

/// The flux-map table (one half or two) blended from four corner slices into `work`.
fn blend_flux<'b>(
    c: &[super::FluxImage<'_>; 4],
    w: Weights,
    work: &'b mut [f32],
) -> Result<AnyTable<'b>, ImageError> {
    blend_values(work, |i| w.mix(|k| c[k].value(i)));
    let layout = c[0].header.layout;
    let mut rest: &[f32] = work;
    let mut half = || {
        let mut arrays: [&[f32]; N_ARRAYS] = [&[]; N_ARRAYS];
        for (slot, n) in arrays.iter_mut().zip(layout.lengths()) {
            let (head, tail) = rest.split_at(n.min(rest.len()));
            *slot = head;
            rest = tail;
        }
        arrays
    };
    // The blended margins are within the largest corner's.
    let margin = |of: &dyn Fn(&super::FluxImage<'_>) -> Option<FluxTableHeader>| {
        let most = c
            .iter()
            .fold(0.0f32, |m, i| m.max(of(i).map_or(0.0, |h| h.flux_margin)));
        FluxTableHeader {
            flux_margin: most,
            ..c[0].header
        }
    };
    let upper = FluxTable::new(margin(&|i| Some(i.header)), half())?;
    let table = if c.iter().all(|i| i.lower_header().is_some()) {
        upper.with_lower_half(margin(&|i| i.lower_header()), half())?
    } else {
        upper
    };
    Ok(AnyTable::FluxMap(table))
}

fn blend_values(work: &mut [f32], value: impl Fn(usize) -> f32) {
    for (i, v) in work.iter_mut().enumerate() {
        *v = value(i);
    }
}

/// Bytes of the set image of `slices` (each a complete image), without a winding axis.
pub fn set_image_len(slices: &[&[u8]]) -> usize {
    set_axes_image_len(0, slices)
}

/// Bytes of the set image of `slices` over `n_winding` winding temperatures (0: no axis).
pub fn set_axes_image_len(n_winding: usize, slices: &[&[u8]]) -> usize {
    let n_magnet = slices.len() / n_winding.max(1);
    set_axes_header_bytes(n_magnet, n_winding) + slices.iter().map(|s| s.len()).sum::<usize>() + 4
}

/// The temperature axes of a set to write ([`encode_set_axes`]).
#[derive(Clone, Copy, Debug)]
pub struct SetAxes<'t> {
    /// The reference magnet temperature (°C): what "no temperature given" means.
    pub reference_magnet_c: f32,
    /// Magnet temperatures (°C), strictly increasing.
    pub magnet_temps_c: &'t [f32],
    /// The reference winding temperature (°C; ignored without a winding axis).
    pub reference_winding_c: f32,
    /// Winding temperatures (°C), strictly increasing; empty: no winding axis.
    pub winding_temps_c: &'t [f32],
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
    let axes = SetAxes {
        reference_magnet_c: reference_temp_c,
        magnet_temps_c,
        reference_winding_c: f32::NAN,
        winding_temps_c: &[],
    };
    encode_set_axes(&axes, slices, out)
}

/// Write the set of `slices` (complete images of one kind, magnet-major: slice `k·m + j` at
/// magnet temperature `k`, winding temperature `j`) over `axes` into `out` (at least
/// [`set_axes_image_len`] bytes); checked by reading it back with [`TableSet::parse`].
/// Returns the length.
pub fn encode_set_axes(
    axes: &SetAxes<'_>,
    slices: &[&[u8]],
    out: &mut [u8],
) -> Result<usize, ImageError> {
    let (n, m) = (axes.magnet_temps_c.len(), axes.winding_temps_c.len());
    let count = slices.len();
    if !(2..=MAX_SLICES).contains(&count) || n == 0 || n * m.max(1) != count {
        return Err(SetError::Count { n: count }.into());
    }
    let kind = match super::version_and_kind(slices[0])? {
        (_, Kind::Set) => return Err(SetError::SliceMismatch { index: 0 }.into()),
        (_, k) => k,
    };
    let header = set_axes_header_bytes(n, m);
    let len = set_axes_image_len(m, slices);
    let img = begin_frame(out, Kind::Set, header, len)?;
    put_u16(img, 16, kind as u16);
    put_u16(img, 18, n as u16);
    put_f32(img, 20, axes.reference_magnet_c);
    for (k, t) in axes.magnet_temps_c.iter().enumerate() {
        put_f32(img, 24 + 4 * k, *t);
    }
    if m > 0 {
        let at = set_header_bytes(n);
        put_u16(img, at, m as u16);
        put_f32(img, at + 4, axes.reference_winding_c);
        for (j, t) in axes.winding_temps_c.iter().enumerate() {
            put_f32(img, at + 8 + 4 * j, *t);
        }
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
