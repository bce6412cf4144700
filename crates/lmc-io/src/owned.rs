//! [`OwnedTable`]: table data owned on the heap together with the validated
//! [`lmc_core::Table`] that borrows it, for std programs (simulator, Python) that keep a
//! table for many lookups. Validation runs once, at construction.
use lmc_core::image::MotorRecord;
use lmc_core::table::fill;
use lmc_core::{Motor, Table, TableError, TableHeader, TableLayout};
use self_cell::self_cell;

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
}
