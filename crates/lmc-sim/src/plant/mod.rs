//! The motor's dq electrical dynamics in the rotor frame, for either kind of motor
//! ([`Plant`]).
//!
//! **Constant parameters** ([`LinearPlant`], paper eqs. 1–2 with linear flux):
//!
//! ```text
//! Ld·did/dt = vd − rs·id + ω·Lq·iq
//! Lq·diq/dt = vq − rs·iq − ω·(Ld·id + ψm)
//! ```
//!
//! At fixed electrical speed ω this is linear, `ẋ = A·x + B·v + c`, and is integrated
//! **exactly** over a step of length `T` with the voltage held (zero-order hold):
//! `x⁺ = Φ·x + Γ·(B·v + c)` with `Φ = e^{AT}`, `Γ = ∫₀ᵀ e^{Aτ}dτ = A⁻¹(Φ − I)`. `Φ` is the
//! closed-form exponential of a 2×2 matrix (Putzer/Cayley–Hamilton: with `s = tr A/2`,
//! `q² = s² − det A`, `e^{AT} = e^{sT}(cos qT·I + sin qT/q·(A − sI))` for `q² < 0`, and the
//! hyperbolic form otherwise), checked against nalgebra's general matrix exponential in
//! the tests. The only approximations are that ω is constant within a step (125 µs) and
//! that Φ and Γ are recomputed only when ω has moved by 1e-4 relative.
//!
//! **Flux maps** ([`FluxPlant`], module [`flux`]): the flux linkages are the state.
//!
//! Both report a step the same way ([`PlantStep`]): currents at both ends, the trapezoid mean
//! current and flux, and the energy put into the magnetic field, `1.5·ī·Δψ` — for the linear
//! machine exactly the change of `0.75·(Ld·id² + Lq·iq²)`.
//!
//! | module | content |
//! |---|---|
//! | [`step`] | the shared integrator pieces and the step report |
//! | [`linear`] | constant parameters |
//! | [`flux`] | flux maps |
//! | [`inverse_map`] | the inverted flux map the flux plant reads |
use lmc_io::AnyMotor;
use nalgebra::Vector2;

use crate::Error;

pub mod flux;
pub mod inverse_map;
pub mod linear;
pub mod step;

pub use flux::FluxPlant;
pub use linear::LinearPlant;
pub use step::{PlantStep, expm2, expm2_reference, speed_moved, zero_order_hold};

/// The electrical state of a motor of either kind.
#[derive(Debug)]
#[allow(clippy::large_enum_variant)] // one plant per simulation: boxing buys nothing
pub enum Plant {
    /// Constant parameters, exact.
    Linear(LinearPlant),
    /// A flux map.
    FluxMap(Box<FluxPlant>),
}

impl Plant {
    /// A plant of `motor` at rest (zero current) stepped every `step_s` seconds.
    pub fn new(motor: &AnyMotor, step_s: f64) -> Result<Self, Error> {
        Ok(match motor {
            AnyMotor::Constant(m) => Plant::Linear(LinearPlant::new(m.motor, step_s)),
            AnyMotor::FluxMap(m) => Plant::FluxMap(Box::new(FluxPlant::new(m.clone(), step_s)?)),
        })
    }

    /// The same electrical state (the currents) on `motor` — the motor at new temperatures
    /// (temperature moves over seconds: the currents are continuous, the fluxes follow).
    pub fn retemper(&mut self, motor: &AnyMotor, step_s: f64) -> Result<(), Error> {
        let current = self.current();
        *self = match motor {
            AnyMotor::Constant(m) => {
                Plant::Linear(LinearPlant::with_current(m.motor, step_s, current))
            }
            AnyMotor::FluxMap(m) => Plant::FluxMap(Box::new(FluxPlant::with_current(
                m.clone(),
                step_s,
                current,
            )?)),
        };
        Ok(())
    }

    /// Currents (id, iq) (A).
    pub fn current(&self) -> Vector2<f64> {
        match self {
            Plant::Linear(p) => p.current,
            Plant::FluxMap(p) => p.current(),
        }
    }

    /// Flux linkages (ψd, ψq) (Wb).
    pub fn flux(&self) -> Vector2<f64> {
        match self {
            Plant::Linear(p) => p.flux(),
            Plant::FluxMap(p) => p.flux(),
        }
    }

    /// Advance one step with voltage `v` (V, dq, held) at electrical speed `omega` (rad/s).
    pub fn step(&mut self, v: Vector2<f64>, omega: f64) -> PlantStep {
        match self {
            Plant::Linear(p) => p.step(v, omega),
            Plant::FluxMap(p) => p.step(v, omega),
        }
    }
}
