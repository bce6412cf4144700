//! [`OwnedTable`]: table data owned on the heap together with the validated
//! [`lmc_core::Table`] that borrows it, for std programs (simulator, Python) that keep a
//! table for many lookups. Validation runs once, at construction.
use lmc_core::AtTemperature as _;
use lmc_core::fluxmap::motor::FluxMapMotor;
use lmc_core::image::{AnyImage, ImageError, MotorRecord};
use lmc_core::table::fluxmap::FluxTable;
use lmc_core::table::{AnyTable, PerTickTable, fill};
use lmc_core::{Motor, Table, TableError, TableHeader, TableLayout};
use self_cell::self_cell;

use crate::AnyMotor;

/// The owned data.
#[derive(Debug)]
pub struct TableData {
    /// Maximum torque per speed node (N·m).
    pub tmax_nm: Vec<f32>,
    /// Table values (A), row-major by speed.
    pub id_a: Vec<f32>,
}

self_cell!(
    struct Cell {
        owner: TableData,
        #[covariant]
        dependent: Table,
    }
    impl {Debug}
);

/// A validated table that owns its data.
#[derive(Debug)]
pub struct OwnedTable {
    cell: Cell,
    /// The motor record stored in binary images.
    pub record: MotorRecord,
}

impl OwnedTable {
    /// Validate `data` against `header` (as [`Table::new`]).
    pub fn new(
        header: TableHeader,
        record: MotorRecord,
        data: TableData,
    ) -> Result<Self, TableError> {
        let cell = Cell::try_new(data, |d| Table::new(header, &d.tmax_nm, &d.id_a))?;
        Ok(OwnedTable { cell, record })
    }

    /// Fill the table of `motor` at its `vdc` with `layout`.
    pub fn generate(motor: &Motor, layout: TableLayout) -> Result<Self, TableError> {
        layout.validate()?;
        let mut tmax_nm = vec![0.0; layout.n_speed];
        let mut id_a = vec![0.0; layout.id_len()];
        let header = fill(motor, layout, &mut tmax_nm, &mut id_a)?;
        Self::new(header, MotorRecord::of(motor), TableData { tmax_nm, id_a })
    }

    /// The table (cheap: no validation).
    pub fn table(&self) -> &Table<'_> {
        self.cell.borrow_dependent()
    }

    /// The binary image (`table.bin`, format version 2, kind constant).
    pub fn image(&self) -> Vec<u8> {
        let t = self.table();
        let mut out = vec![0u8; lmc_core::image::image_len(t.header().layout)];
        // The data passed `Table::new` at construction, so encoding cannot fail.
        let _ = lmc_core::image::encode(t.header(), &self.record, t.tmax_nm(), t.id_a(), &mut out);
        out
    }

    /// A copy of a validated image's table.
    pub fn from_image(img: &lmc_core::image::TableImage<'_>) -> Result<Self, ImageError> {
        let layout = img.header.layout;
        let (mut tmax_nm, mut id_a) = (vec![0.0; layout.n_speed], vec![0.0; layout.id_len()]);
        img.copy_into(&mut tmax_nm, &mut id_a)?;
        Ok(Self::new(
            img.header,
            img.record,
            TableData { tmax_nm, id_a },
        )?)
    }
}

/// The arrays of a flux-map table, owned.
#[derive(Clone, Debug)]
pub struct FluxTableData {
    /// The lookup constants.
    pub header: lmc_core::table::fluxmap::FluxTableHeader,
    /// The arrays of [`lmc_core::table::fluxmap::ARRAY_NAMES`], in order.
    pub arrays: [Vec<f32>; lmc_core::table::fluxmap::N_ARRAYS],
    /// Number of poles (for the image).
    pub poles: u32,
    /// The `iq < 0` half (its header and arrays), for a map whose measured halves differ
    /// ([`FluxTable::with_lower_half`]).
    pub lower: Option<FluxHalfData>,
}

/// The `iq < 0` half of a flux-map table, owned: the table of the map reflected in iq.
#[derive(Clone, Debug)]
pub struct FluxHalfData {
    /// Its lookup constants.
    pub header: lmc_core::table::fluxmap::FluxTableHeader,
    /// Its arrays, in the order of [`lmc_core::table::fluxmap::ARRAY_NAMES`].
    pub arrays: [Vec<f32>; lmc_core::table::fluxmap::N_ARRAYS],
}

self_cell!(
    struct FluxCell {
        owner: FluxTableData,
        #[covariant]
        dependent: FluxTable,
    }
    impl {Debug}
);

/// A validated flux-map table that owns its data.
#[derive(Debug)]
pub struct OwnedFluxTable {
    cell: FluxCell,
}

impl OwnedFluxTable {
    /// Validate `data` (as [`FluxTable::new`]).
    pub fn new(data: FluxTableData) -> Result<Self, lmc_core::table::fluxmap::FluxTableError> {
        let cell = FluxCell::try_new(data, |d| {
            let table = FluxTable::new(d.header, d.arrays.each_ref().map(|v| v.as_slice()))?;
            match &d.lower {
                Some(l) => {
                    table.with_lower_half(l.header, l.arrays.each_ref().map(|v| v.as_slice()))
                }
                None => Ok(table),
            }
        })?;
        Ok(OwnedFluxTable { cell })
    }

    /// Fill `layout` for `motor` (DC-link voltages down to 55 % of its own); a layout outside
    /// the flux table's rule (every axis 2 ..= 256) is an error naming it. A map whose halves
    /// are not mirror images gets its `iq < 0` half too: the table of the map reflected in iq
    /// ([`crate::fluxmap_file::reflected`]).
    pub fn generate(
        motor: &FluxMapMotor<'_>,
        layout: lmc_core::table::fluxmap::FluxTableLayout,
    ) -> Result<Self, crate::Error> {
        if !layout.is_valid() {
            return Err(lmc_core::table::fluxmap::FluxTableError::BadLayout { layout }.into());
        }
        let (header, arrays) = fill_half(motor, layout)?;
        let lower = if motor.halves_mirrored() {
            None
        } else {
            let map = crate::fluxmap_file::reflected(motor.map());
            let m = map
                .map()
                .and_then(|m| FluxMapMotor::new(m, *motor.params()));
            let reflected = m.map_err(|source| crate::Error::FluxMapMotor {
                path: "(the map reflected in iq)".into(),
                source,
            })?;
            let (header, arrays) = fill_half(&reflected, layout)?;
            Some(FluxHalfData { header, arrays })
        };
        Self::new(FluxTableData {
            header,
            arrays,
            poles: motor.params().drive.poles,
            lower,
        })
        .map_err(crate::Error::FluxTable)
    }

    /// The table (cheap: no validation).
    pub fn table(&self) -> &FluxTable<'_> {
        self.cell.borrow_dependent()
    }

    /// The data.
    pub fn data(&self) -> &FluxTableData {
        self.cell.borrow_owner()
    }

    /// The binary image (`table.bin`, format version 2, kind flux map; one half or two).
    pub fn image(&self) -> Vec<u8> {
        let t = self.table();
        let mut out = vec![0u8; lmc_core::image::flux_table_image_len(t)];
        // The data passed `FluxTable::new` at construction, so encoding cannot fail.
        let _ = lmc_core::image::encode_flux_table(t, self.data().poles, &mut out);
        out
    }

    /// A copy of a validated image's table (both halves where it has two).
    pub fn from_image(img: &lmc_core::image::FluxImage<'_>) -> Result<Self, ImageError> {
        let empty = || img.header.layout.lengths().map(|n| vec![0.0f32; n]);
        let mut arrays = empty();
        img.copy_into(arrays.each_mut().map(|v| v.as_mut_slice()))?;
        let mut lower = empty();
        let lower = match img.lower_header() {
            Some(header) => {
                img.copy_lower_into(lower.each_mut().map(|v| v.as_mut_slice()))?;
                Some(FluxHalfData {
                    header,
                    arrays: lower,
                })
            }
            None => None,
        };
        Ok(Self::new(FluxTableData {
            header: img.header,
            arrays,
            poles: img.poles,
            lower,
        })?)
    }
}

/// One half of `motor`'s flux-map table (its `iq ≥ 0` half): header and arrays.
fn fill_half(
    motor: &FluxMapMotor<'_>,
    layout: lmc_core::table::fluxmap::FluxTableLayout,
) -> Result<
    (
        lmc_core::table::fluxmap::FluxTableHeader,
        [Vec<f32>; lmc_core::table::fluxmap::N_ARRAYS],
    ),
    crate::Error,
> {
    let mut arrays = layout.lengths().map(|n| vec![0.0f32; n]);
    let out = arrays.each_mut().map(|v| v.as_mut_slice());
    let header =
        lmc_core::table::fluxmap::fill(motor, layout, motor.params().drive.rpm_max / 0.55, out)
            .map_err(|e| crate::Error::Table(lmc_core::TableError::Solve(e)))?;
    Ok((header, arrays))
}

/// A per-tick table of either kind owning its data; the seam [`PerTickTable`] through its
/// borrowed table (dispatched by [`lmc_core::each_table!`]).
#[derive(Debug)]
pub enum OwnedAnyTable {
    /// Constant parameters.
    Constant(OwnedTable),
    /// A flux map.
    FluxMap(OwnedFluxTable),
}

impl OwnedAnyTable {
    /// The borrowed table of either kind.
    pub fn as_any(&self) -> AnyTable<'_> {
        match self {
            OwnedAnyTable::Constant(t) => AnyTable::Constant(*t.table()),
            OwnedAnyTable::FluxMap(t) => AnyTable::FluxMap(*t.table()),
        }
    }

    /// The per-tick table of `motor` at its `vdc`, either kind: `n_speed` speeds and
    /// `n_torque` torques, or the kind's default layout (constant parameters 64 × 32,
    /// [`TableLayout::DEFAULT`]; flux maps 48 × 24 with 48 equivalent speeds,
    /// [`lmc_core::table::fluxmap::FluxTableLayout::DEFAULT`], `n_speed` setting both speed
    /// axes). A layout outside the kind's rule is an error naming it.
    pub fn generate(
        motor: &AnyMotor,
        n_speed: Option<usize>,
        n_torque: Option<usize>,
    ) -> Result<Self, crate::Error> {
        Ok(match motor {
            AnyMotor::Constant(m) => {
                let d = TableLayout::DEFAULT;
                let layout = TableLayout {
                    n_speed: n_speed.unwrap_or(d.n_speed),
                    n_torque: n_torque.unwrap_or(d.n_torque),
                };
                OwnedAnyTable::Constant(OwnedTable::generate(&m.motor, layout)?)
            }
            AnyMotor::FluxMap(m) => {
                let d = lmc_core::table::fluxmap::FluxTableLayout::DEFAULT;
                let layout = lmc_core::table::fluxmap::FluxTableLayout {
                    n_speed: n_speed.unwrap_or(d.n_speed),
                    n_torque: n_torque.unwrap_or(d.n_torque),
                    n_eq: n_speed.unwrap_or(d.n_eq),
                    ..d
                };
                OwnedAnyTable::FluxMap(OwnedFluxTable::generate(m.motor(), layout)?)
            }
        })
    }

    /// Validate a `table.bin` image of either kind ([`lmc_core::image::parse`]) and copy its
    /// table.
    pub fn from_image(bytes: &[u8]) -> Result<Self, ImageError> {
        Ok(match lmc_core::image::parse(bytes)? {
            AnyImage::Constant(img) => OwnedAnyTable::Constant(OwnedTable::from_image(&img)?),
            AnyImage::FluxMap(img) => OwnedAnyTable::FluxMap(OwnedFluxTable::from_image(&img)?),
            AnyImage::Set(_) => return Err(lmc_core::image::SetError::NeedsTemperature.into()),
        })
    }

    /// The binary image (`table.bin` of its kind).
    pub fn image(&self) -> Vec<u8> {
        lmc_core::each_table!(self, OwnedAnyTable, t => t.image())
    }

    /// The stored interior-optimum d currents (A, row-major by speed) if this is a
    /// constant-parameter table of `n_speed × n_torque` nodes (the flux-map table's
    /// interior values sit on its own axes).
    pub fn interior_id_a(&self, n_speed: usize, n_torque: usize) -> Option<&[f32]> {
        match self {
            OwnedAnyTable::Constant(t) => {
                let l = t.table().header().layout;
                (l.n_speed == n_speed && l.n_torque == n_torque).then(|| t.table().id_a())
            }
            OwnedAnyTable::FluxMap(_) => None,
        }
    }
}

lmc_core::per_tick_by_kind!(OwnedAnyTable, OwnedAnyTable, t => t.table());

/// The per-tick tables of a motor over magnet temperature, owning their data: one table (a
/// set of one, the same at every temperature) or a table set ([`lmc_core::image::set`]) —
/// what `tablegen`, `lmc.Table`, the simulator's controller and the exports each hold.
#[derive(Debug)]
pub struct OwnedTables {
    /// The slices, coldest first (one for a single table).
    slices: Vec<OwnedAnyTable>,
    /// Their magnet temperatures (°C); empty for a single table.
    magnet_temps_c: Vec<f32>,
    /// A set's winding temperatures (°C); empty without a winding axis.
    winding_temps_c: Vec<f32>,
    /// The reference magnet temperature (°C): what "no temperature given" means.
    reference_temp_c: f32,
    /// A set's image (the blend reads it at any alignment); `None` for a single table.
    set_image: Option<Vec<u8>>,
    /// A set's working table at the reference temperature, blended once.
    at_reference: Option<OwnedAnyTable>,
}

/// The name a release kept: a table set is [`OwnedTables`] with two or more slices.
#[deprecated(note = "use OwnedTables (a single table is a set of one)")]
pub type OwnedTableSet = OwnedTables;

impl OwnedTables {
    /// One table: a set of one at `reference_temp_c` (°C).
    pub fn single(table: OwnedAnyTable, reference_temp_c: f32) -> Self {
        OwnedTables {
            slices: vec![table],
            magnet_temps_c: Vec::new(),
            winding_temps_c: Vec::new(),
            reference_temp_c,
            set_image: None,
            at_reference: None,
        }
    }

    /// The tables of `motor` with the layout of [`OwnedAnyTable::generate`]: one at its
    /// reference temperatures, or with `magnet_temps_c` (°C, strictly increasing, 2 ..=
    /// [`lmc_core::image::set::MAX_SLICES`], within the motor's range; winding at its
    /// `temp_ref_c`) one per magnet temperature, as a set.
    pub fn generate(
        motor: &AnyMotor,
        n_speed: Option<usize>,
        n_torque: Option<usize>,
        magnet_temps_c: Option<&[f64]>,
    ) -> Result<Self, crate::Error> {
        Self::generate_over(motor, n_speed, n_torque, magnet_temps_c, &[])
    }

    /// [`Self::generate`] with a winding-temperature axis too: with `winding_temps_c` (°C,
    /// strictly increasing, within the motor's `rs_temp_coeff` range; empty: none) one table
    /// per magnet and winding temperature, magnet-major ([`lmc_core::image::set`]); without
    /// `magnet_temps_c` the magnet axis is the reference temperature alone. At most
    /// [`lmc_core::image::set::MAX_SLICES`] tables in all.
    pub fn generate_over(
        motor: &AnyMotor,
        n_speed: Option<usize>,
        n_torque: Option<usize>,
        magnet_temps_c: Option<&[f64]>,
        winding_temps_c: &[f64],
    ) -> Result<Self, crate::Error> {
        let reference = motor.reference_magnet_temp_c();
        let magnet = match (magnet_temps_c, winding_temps_c.is_empty()) {
            (None, true) => {
                let table = OwnedAnyTable::generate(motor, n_speed, n_torque)?;
                return Ok(Self::single(table, reference as f32));
            }
            (None, false) => vec![reference],
            (Some(t), _) => t.to_vec(),
        };
        check_temperature_lists(motor, &magnet, winding_temps_c)?;
        let winding: Vec<Option<f64>> = match winding_temps_c {
            [] => vec![None],
            w => w.iter().copied().map(Some).collect(),
        };
        let mut slices = Vec::with_capacity(magnet.len() * winding.len());
        for &t in &magnet {
            for &w in &winding {
                let hot = motor.at_temperatures(Some(t), w)?;
                slices.push(OwnedAnyTable::generate(&hot, n_speed, n_torque)?);
            }
        }
        let images: Vec<Vec<u8>> = slices.iter().map(OwnedAnyTable::image).collect();
        let refs: Vec<&[u8]> = images.iter().map(Vec::as_slice).collect();
        let f32s = |t: &[f64]| t.iter().map(|&t| t as f32).collect::<Vec<f32>>();
        let (magnet, winding) = (f32s(&magnet), f32s(winding_temps_c));
        let axes = lmc_core::image::SetAxes {
            reference_magnet_c: reference as f32,
            magnet_temps_c: &magnet,
            reference_winding_c: lmc_core::MachineModel::drive(motor).temp_ref_c as f32,
            winding_temps_c: &winding,
        };
        let mut bytes = vec![0u8; lmc_core::image::set_axes_image_len(winding.len(), &refs)];
        lmc_core::image::encode_set_axes(&axes, &refs, &mut bytes).map_err(image_error)?;
        Self::set_of(bytes, slices).map_err(image_error)
    }

    /// The set of the image `bytes` and its slices (parsed from it or generated beside it).
    fn set_of(bytes: Vec<u8>, slices: Vec<OwnedAnyTable>) -> Result<Self, ImageError> {
        let parsed = lmc_core::image::TableSet::parse(&bytes)?;
        let (magnet_temps_c, winding_temps_c, reference_temp_c) = (
            parsed.magnet_temps_c().to_vec(),
            parsed.winding_temps_c().to_vec(),
            parsed.reference_temp_c(),
        );
        let mut set = OwnedTables {
            slices,
            magnet_temps_c,
            winding_temps_c,
            reference_temp_c,
            set_image: Some(bytes),
            at_reference: None,
        };
        set.at_reference = Some(set.blend_at(set.reference_temp_c)?.0);
        Ok(set)
    }

    /// Validate a `table.bin` of any kind (a single table of either kind, or a set) and copy
    /// it; a single table's reference temperature is unknown to its image (NaN).
    pub fn from_image(bytes: &[u8]) -> Result<Self, ImageError> {
        if !matches!(
            lmc_core::image::version_and_kind(bytes),
            Ok((_, lmc_core::image::Kind::Set))
        ) {
            return Ok(Self::single(OwnedAnyTable::from_image(bytes)?, f32::NAN));
        }
        let set = lmc_core::image::TableSet::parse(bytes)?;
        let slices = (0..set.slice_count())
            .map(|k| OwnedAnyTable::from_image(set.slice(k).unwrap_or_default()))
            .collect::<Result<Vec<_>, _>>()?;
        Self::set_of(bytes.to_vec(), slices)
    }

    /// Whether this is a set of two or more slices (else one table).
    pub fn is_set(&self) -> bool {
        self.set_image.is_some()
    }

    /// The slices, coldest first (one for a single table); with a winding axis
    /// magnet-major (slice `k·m + j` at magnet temperature `k`, winding temperature `j`).
    pub fn slices(&self) -> &[OwnedAnyTable] {
        &self.slices
    }

    /// A set's magnet temperatures (°C), or `None` for a single table.
    pub fn magnet_temps_c(&self) -> Option<&[f32]> {
        self.is_set().then_some(self.magnet_temps_c.as_slice())
    }

    /// The reference magnet temperature (°C): what "no temperature given" means.
    pub fn reference_temp_c(&self) -> f32 {
        self.reference_temp_c
    }

    /// A set's winding temperatures (°C), or `None` without a winding axis.
    pub fn winding_temps_c(&self) -> Option<&[f32]> {
        (!self.winding_temps_c.is_empty()).then_some(self.winding_temps_c.as_slice())
    }

    /// The image: a single table's `table.bin` of its kind, or the set's (kind 2).
    pub fn image(&self) -> Vec<u8> {
        match &self.set_image {
            Some(bytes) => bytes.clone(),
            None => self.slices[0].image(),
        }
    }

    /// The table at the reference temperature: a single table itself, a set's blend there.
    pub fn table(&self) -> &OwnedAnyTable {
        self.at_reference.as_ref().unwrap_or(&self.slices[0])
    }

    /// `f(table, clamped)` with the table at `magnet_temp_c` (°C; `None`: the reference
    /// temperature): a single table is itself at every temperature, `clamped` at any but its
    /// reference temperature (the range it covers); a set blends the two slices around it
    /// as firmware does ([`lmc_core::image::TableSet::blend`]), `clamped` where it was
    /// outside the set's range (the lookups then carry
    /// [`lmc_core::Flags::TEMPERATURE_CLAMPED`]).
    pub fn with_table_at<R>(
        &self,
        magnet_temp_c: Option<f32>,
        f: impl FnOnce(&OwnedAnyTable, bool) -> R,
    ) -> Result<R, ImageError> {
        self.with_table_at_temperatures(magnet_temp_c, None, f)
    }

    /// [`Self::with_table_at`] at the winding temperature `winding_temp_c` (°C; `None`: the
    /// reference) too: a set with a winding axis blends over both
    /// ([`lmc_core::image::TableSet::blend_with_winding`]); a set without one, and a single
    /// table, were made at the reference winding temperature and ignore it.
    pub fn with_table_at_temperatures<R>(
        &self,
        magnet_temp_c: Option<f32>,
        winding_temp_c: Option<f32>,
        f: impl FnOnce(&OwnedAnyTable, bool) -> R,
    ) -> Result<R, ImageError> {
        let winding = winding_temp_c.filter(|_| !self.winding_temps_c.is_empty());
        match (magnet_temp_c, winding) {
            (None, None) => Ok(f(self.table(), false)),
            (m, w) if self.is_set() => {
                let m = m.unwrap_or(self.reference_temp_c);
                let (table, clamped) = self.blend_at_temperatures(m, w)?;
                Ok(f(&table, clamped))
            }
            // A single table covers its reference temperature only: any other is clamped.
            (m, _) => Ok(f(
                self.table(),
                m.is_some_and(|t| t != self.reference_temp_c),
            )),
        }
    }

    /// The working table at `magnet_temp_c` (°C) as an owned copy, and whether it was
    /// clamped into the set's range (a single table: a copy of itself, never clamped).
    pub fn blend_at(&self, magnet_temp_c: f32) -> Result<(OwnedAnyTable, bool), ImageError> {
        self.blend_at_temperatures(magnet_temp_c, None)
    }

    /// [`Self::blend_at`] at the winding temperature `winding_temp_c` (°C; `None`: the
    /// reference) too, for a set with a winding axis (without one it is ignored).
    pub fn blend_at_temperatures(
        &self,
        magnet_temp_c: f32,
        winding_temp_c: Option<f32>,
    ) -> Result<(OwnedAnyTable, bool), ImageError> {
        let Some(bytes) = &self.set_image else {
            return Ok((self.copy_of(&self.slices[0].as_any())?, false));
        };
        let set = lmc_core::image::TableSet::parse(bytes)?;
        let mut work = vec![0.0f32; set.working_len()];
        let table = match winding_temp_c {
            Some(w) => set.blend_with_winding(magnet_temp_c, w, &mut work)?,
            None => set.blend(magnet_temp_c, &mut work)?,
        };
        let clamped = table
            .carried_flags()
            .contains(lmc_core::Flags::TEMPERATURE_CLAMPED);
        Ok((self.copy_of(&table)?, clamped))
    }

    /// An owned copy of a blended table, with the slices' own record (constant) or poles.
    fn copy_of(&self, table: &AnyTable<'_>) -> Result<OwnedAnyTable, ImageError> {
        Ok(match (table, &self.slices[0]) {
            (AnyTable::Constant(t), OwnedAnyTable::Constant(slice)) => {
                let data = TableData {
                    tmax_nm: t.tmax_nm().to_vec(),
                    id_a: t.id_a().to_vec(),
                };
                OwnedAnyTable::Constant(OwnedTable::new(*t.header(), slice.record, data)?)
            }
            (AnyTable::FluxMap(t), OwnedAnyTable::FluxMap(slice)) => {
                OwnedAnyTable::FluxMap(OwnedFluxTable::new(FluxTableData {
                    header: *t.header(),
                    arrays: t.arrays().map(<[f32]>::to_vec),
                    poles: slice.data().poles,
                    lower: t.lower().map(|l| FluxHalfData {
                        header: *l.header(),
                        arrays: l.arrays().map(<[f32]>::to_vec),
                    }),
                })?)
            }
            _ => return Err(lmc_core::image::SetError::SliceMismatch { index: 0 }.into()),
        })
    }
}

/// The magnet list `magnet` (two or more without a winding axis) and the winding list
/// `winding` each strictly increasing, finite and within the motor's range, at most
/// MAX_SLICES tables in all.
fn check_temperature_lists(
    motor: &AnyMotor,
    magnet: &[f64],
    winding: &[f64],
) -> Result<(), crate::Error> {
    use lmc_core::temperature::{Which, linear_range_c};
    let n = magnet.len() * winding.len().max(1);
    let most = lmc_core::image::set::MAX_SLICES;
    if !(2..=most).contains(&n) || magnet.is_empty() {
        return Err(lmc_core::image::SetError::Count { n }.into());
    }
    check_list(Which::Magnet, magnet, motor.magnet_range_c(), 0)?;
    let d = lmc_core::MachineModel::drive(motor);
    let range = linear_range_c(d.rs_temp_coeff, d.temp_ref_c);
    check_list(Which::Winding, winding, range, magnet.len() + 1)
}

/// `temps` strictly increasing, finite, within `range`; `first` numbers them in errors.
fn check_list(
    which: lmc_core::temperature::Which,
    temps: &[f64],
    range: (f64, f64),
    first: usize,
) -> Result<(), crate::Error> {
    for (k, &t) in temps.iter().enumerate() {
        lmc_core::temperature::check(which, t, range)?;
        if k > 0 && t <= temps[k - 1] {
            let index = first + k;
            return Err(lmc_core::image::SetError::Temperatures { index }.into());
        }
    }
    Ok(())
}

fn image_error(e: ImageError) -> crate::Error {
    crate::Error::Image(e)
}
