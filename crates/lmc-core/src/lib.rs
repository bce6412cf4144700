//! # lmc-core
//!
//! The `#![no_std]`, allocation-free core of **lmc**, a toolkit for loss-minimizing
//! current control (LMC) of interior permanent-magnet synchronous motors, after
//! J.-G. Lee, K.-H. Nam et al., *"A Lookup Table Based Loss Minimizing Control for
//! FCEV Permanent Magnet Synchronous Motors"*, JEET 4(2), 2009 (called "the paper").
//!
//! Two machine kinds share one seam ([`MachineModel`]), two per-tick table kinds another
//! ([`table::PerTickTable`]). Folders by concept; the groups below point one way: the shared
//! vocabulary is used by all; the machine kinds by the tables' offline fills (each kind's
//! `fill` beside its machine); the per-tick lookups use only the kinds' f32 primitives
//! ([`constant::machine`], [`constant::envelope`]) and `interp`; [`image`] reads
//! and writes the tables; [`thermal`] stands beside them.
//!
//! | module | content | paper |
//! |---|---|---|
//! | **shared vocabulary** | | |
//! | [`conventions`] | units, speeds, voltage limit — stated once | §2.2, eq. 10 |
//! | [`vocabulary`](mod@vocabulary) | one definition per name list (TOML keys, CSV columns, CLI values) | — |
//! | [`rule`] | what values a parameter accepts ([`rule::Rule`]), the rules keys share | — |
//! | [`drive`] | the drive constants both kinds share ([`DriveParams`]), their parameter table ([`DriveParam`]), [`VoltageModel`] | Table 1 |
//! | [`params`] | the constant-parameter motor's own parameter table ([`Param`]) | Tables 1–2 |
//! | [`inverter`] | the inverter's loss: the averaged two-level model, the paper's as a variant ([`inverter::InverterParams`]) | §4 |
//! | [`temperature`] | ψm(θm) and the one rs(θw) rule against magnet and winding temperature | — |
//! | [`error`] | the typed errors of parameters, solvers, tables, maps | — |
//! | [`numeric`] | bracketed Newton, golden section, bisection to an edge | — |
//! | [`sqrt`] | the square root of the per-tick path: the FPU's `VSQRT.F32` on ARM hard float, `libm` elsewhere (the crate's first `unsafe`) | — |
//! | `interp` | the f32 cell and linear interpolation every table shares | — |
//! | `nodes` | a table's node values read a pair of neighbours at a time, a clamp in place of the bounds check (the crate's second `unsafe`) | — |
//! | **the seam** | | |
//! | [`model`] | [`MachineModel`]: drive constants, physics and solvers, for every kind; [`AtTemperature`] beside it | — |
//! | [`operating_point`] | what every solver returns: operating and envelope points, the input check, `finish` | §3 |
//! | **constant parameters** ([`constant`]) | | |
//! | [`constant::machine`] | flux linkage, torque, the torque curve (generic f32/f64) | eqs. 1–5 |
//! | [`constant::loss`] | copper / iron / stray loss and the k1…k4 form | eqs. 6–9 |
//! | [`constant::motor`] | the validated motor, the paper's preset | Tables 1–2 |
//! | [`constant::quartic`] | the interior optimum: quartic f(id) and its root | eqs. 15–17, A1 |
//! | [`constant::envelope`] | MTPA, MTPV, circle ∩ ellipse, maximum torque (closed form) | Fig. 3 |
//! | [`constant::boundary`], [`constant::march`] | the optimum on the limits: exact intersection, the A2 march | A2, Fig. 2 |
//! | [`constant::solver`] | the exact solver (f64) and the kind's [`MachineModel`] | §3 |
//! | [`constant::fill`] | its per-tick table filled offline (A1 at every node) | §3.1 |
//! | **flux maps** ([`fluxmap`]) | | |
//! | [`fluxmap::map`] | the C¹ interpolant of ψd, ψq and the loss maps | — |
//! | [`fluxmap::params`] | the flux-map motor's parameter table | — |
//! | [`fluxmap::motor`] | the validated flux-map motor: flux, torque, loss | — |
//! | [`fluxmap::solver`] | its exact solver (global bracket, local refinement) and [`MachineModel`] | §3 |
//! | [`fluxmap::fill`] | its per-tick table filled offline (interior, flux-limit and flux-grid tables) | — |
//! | **per-tick tables** ([`table`], f32, bounded work) | | |
//! | [`table`] | the seam: [`table::TickLimits`] in every header, [`table::PerTickTable`], [`Command`], [`Flags`], [`table::AnyTable`] | — |
//! | [`table::constant`] | the constant-parameter table: layout, lookup with run-time Vdc correction, its ellipse pieces | §3.1–3.2, Fig. 4 |
//! | [`table::fluxmap`] | the flux-map table: interior and flux-limit tables, Newton steps on the map | — |
//! | [`thermal`] | the lumped thermal network (winding, magnet, housing) heated by the loss | — |
//! | [`rating`] | electro-thermal ratings: S1 and short-time torque at a speed, from the network and the loss-minimizing points | — |
//! | [`derating`] | thermal derating of the torque command near the winding or magnet limit (slow task) | — |
//! | [`estimator`] | the magnet temperature without a sensor: flux observer per tick, fused with the thermal network in the slow task | eq. 1 |
//! | [`image`] | the binary table file of either kind: one framing, a payload per kind ([`image::constant`], [`image::fluxmap`]), one [`image::parse`] | — |
//!
//! The per-tick paths ([`table::PerTickTable::lookup`] of every kind) are
//! f32, have a fixed worst-case amount of work, never panic and never return NaN: invalid
//! inputs produce a safe, in-limit output with [`table::Flags`] set.
#![no_std]
// No unsafe code but the one instruction of `sqrt` and the clamped reads of `nodes` (allowed
// there, and only there).
#![deny(unsafe_code)]

pub mod constant;
pub mod conventions;
pub mod derating;
pub mod drive;
pub mod error;
pub mod estimator;
pub mod fluxmap;
pub mod image;
mod interp;
pub mod inverter;
pub mod model;
mod nodes;
pub mod numeric;
pub mod operating_point;
pub mod params;
pub mod rating;
pub mod rule;
pub mod sqrt;
pub mod table;
pub mod temperature;
pub mod thermal;
pub mod vocabulary;

pub use constant::loss::LossCoefficients;
pub use constant::machine::Machine;
pub use constant::motor::Motor;
pub use constant::solver::{max_torque, optimal_current};
pub use drive::{DriveParam, DriveParams, VoltageModel};
pub use error::{FluxMapError, ParamError, SolveError, TableError};
pub use model::{AtTemperature, MachineModel};
pub use operating_point::{ActiveConstraint, LossBreakdown, OperatingPoint};
pub use params::{MotorParams, Param};
pub use table::{Command, Flags, Table, TableHeader, TableLayout};
pub use temperature::{TemperatureError, Temperatures};
