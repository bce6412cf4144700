//! The per-tick tables (f32, bounded work, never panic, never NaN), both kinds behind one
//! seam:
//!
//! | module | content |
//! |---|---|
//! | [`limits`] | [`TickLimits`]: the drive limits every table's header embeds |
//! | [`command`](mod@command) | what every lookup returns: [`Command`] and its [`Flags`] |
//! | [`per_tick`] | [`PerTickTable`]: what every consumer asks of a table (lookup, block lookup, limits, envelope, flags) |
//! | [`constant`] | the constant-parameter table: layout, lookup with the run-time Vdc correction (paper §3.1–3.2, Fig. 4) |
//! | [`fluxmap`] | the flux-map table: interior and flux-limit tables, Newton steps on the map |
//! | [`any`] | [`AnyTable`]: either kind, dispatched once ([`each_table!`](crate::each_table)) |
//!
//! A third kind is a folder here implementing [`PerTickTable`], one variant of [`AnyTable`]
//! and one line of [`each_table!`](crate::each_table).
pub mod any;
pub mod command;
pub mod constant;
pub mod fluxmap;
pub mod limits;
pub mod per_tick;

pub use crate::constant::fill::{RowBuf, check_servable, fill, fill_speed_row};
pub use any::AnyTable;
pub use command::{Command, Flags};
pub(crate) use constant::check_voltage_factors;
pub use constant::{
    CONIC_ITERATIONS, CONIC_TOLERANCE, FAST_HALLEY_STEPS, FAST_TOLERANCE, LIMIT_MARGIN,
    MAX_SPEED_NODES, MAX_TORQUE_NODES, Stored, Table, TableHeader, TableLayout, conic,
    ellipse_start,
};
pub use limits::TickLimits;
pub use per_tick::PerTickTable;
