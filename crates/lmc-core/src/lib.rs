//! # lmc-core
//!
//! The `#![no_std]`, allocation-free core of **lmc**, a toolkit for loss-minimizing
//! current control (LMC) of interior permanent-magnet synchronous motors, after
//! J.-G. Lee, K.-H. Nam et al., *"A Lookup Table Based Loss Minimizing Control for
//! FCEV Permanent Magnet Synchronous Motors"*, JEET 4(2), 2009 (called "the paper").
//!
//! Layers, from physics to firmware:
//!
//! | module | content | paper |
//! |---|---|---|
//! | [`conventions`] | units, speeds, voltage limit — stated once | §2.2, eq. 10 |
//! | [`drive`] | the drive constants both machine kinds share | Table 1 |
//! | [`motor`] | validated motor parameters, the paper's preset | Tables 1–2 |
//! | [`machine`] | flux linkage, torque, the torque curve (generic f32/f64) | eqs. 1–5 |
//! | [`loss`] | copper / iron / stray loss and the k1…k4 form | eqs. 6–9 |
//! | [`quartic`] | the interior optimum: quartic f(id) and its root | eqs. 15–17, A1 |
//! | [`envelope`] | MTPA, MTPV, circle ∩ ellipse, maximum torque | Fig. 3 |
//! | [`boundary`] | optimum on the limits: exact intersection and the A2 march | A2, Fig. 2 |
//! | [`ellipse_start`] | tabulated start points of the per-tick ellipse intersection | §3.2 |
//! | [`model`] | the machine seam [`MachineModel`]: drive constants, physics, solvers, for every kind | — |
//! | [`operating_point`] | what every solver returns: operating and envelope points, the input check | §3 |
//! | [`solver`] | [`optimal_current`]: the exact solver (f64) | §3 |
//! | [`table`] | the flash table, its filling, and the per-tick f32 lookup | §3.1–3.2, Fig. 4 |
//! | [`image`] | the binary table file of either kind: one framing, a payload per kind, one [`image::parse`] | — |
//!
//! The per-tick path ([`table::Table::lookup`]) is f32, has a fixed worst-case amount of
//! work, never panics and never returns NaN: invalid inputs produce a safe, in-limit
//! output with [`table::Flags`] set.
#![no_std]
#![forbid(unsafe_code)]

pub mod boundary;
pub mod conic;
pub mod conventions;
pub mod drive;
pub mod ellipse_start;
pub mod envelope;
pub mod error;
pub mod fluxmap;
pub mod fluxmap_motor;
pub mod fluxmap_params;
pub mod fluxmap_solver;
pub mod fluxmap_table;
pub mod image;
mod interp;
pub mod loss;
pub mod machine;
pub mod march;
pub mod model;
pub mod motor;
pub mod numeric;
pub mod operating_point;
pub mod params;
pub mod quartic;
pub mod solver;
pub mod table;
pub mod vocabulary;

pub use drive::DriveParams;
pub use error::{FluxMapError, ParamError, SolveError, TableError};
pub use loss::{LossBreakdown, LossCoefficients};
pub use machine::Machine;
pub use model::MachineModel;
pub use motor::Motor;
pub use params::{MotorParams, Param, VoltageModel};
pub use solver::{ActiveConstraint, OperatingPoint, max_torque, optimal_current};
pub use table::{Command, Flags, Table, TableHeader, TableLayout};
