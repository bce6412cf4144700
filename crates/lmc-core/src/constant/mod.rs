//! The constant-parameter machine — the paper's model (constant `Ld`, `Lq`, `ψm`; eqs. 1–17)
//! — and its exact solver. Its own pieces (the quartic of eq. 17, the closed-form envelope,
//! the A2 march) stay here; what the tools ask of any machine is [`crate::MachineModel`],
//! implemented in [`solver`].
pub mod boundary;
pub mod envelope;
pub mod fill;
pub mod interior;
pub mod loss;
pub mod machine;
pub mod march;
pub mod motor;
pub mod quartic;
pub mod solver;
