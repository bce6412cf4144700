//! The saturated machine given by flux maps (FEA or measured): the interpolant ([`map`]),
//! the motor's parameter table ([`params`]), the validated motor ([`motor`]) and its exact
//! solver ([`solver`], where it implements [`crate::MachineModel`]). Its per-tick table is
//! [`crate::table::fluxmap`].
pub mod fill;
pub mod map;
pub mod motor;
pub mod params;
pub mod solver;
