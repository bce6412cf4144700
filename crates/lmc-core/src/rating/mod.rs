//! Electro-thermal ratings: the largest torque a motor holds at a speed — continuously (S1)
//! or for a duration from its zero-torque steady state (10 s, 30 s, 60 s peaks) — before
//! the winding or the magnet node of its thermal network ([`crate::thermal`]) reaches its
//! limit, at the loss-minimizing currents and within the electrical envelope.
//!
//! A hold of torque `T` at speed `n` heats the network with the loss breakdown of the
//! loss-minimizing point `(id, iq)(T, n, Vdc)` at the temperatures reached
//! ([`Heat::of`](crate::thermal::Heat::of): copper → winding, a share of iron + stray → magnet, the rest → housing):
//!
//! ```text
//!   S1:        T_s = steady_state(q(T, T_s))           (fixed point, from the coolant)
//!   duration:  C·dT/dt = q(T, θ(t)) − G·(θ − θ_c),  θ(0) = S1 state at zero torque
//!   holds ⇔    θ_w ≤ winding_max_c, θ_m ≤ magnet_max_c, T ≤ T_max(n, Vdc, θ) throughout
//! ```
//!
//! Heating grows with torque, so whether a torque holds is monotone in it: the rating is the
//! bisection edge between `0` and the electrical envelope. The heat at a temperature comes
//! from [`HeatCorners`]: the machine solved at the four corners of the temperature box
//! (coolant … limit, winding × magnet), bilinear in between, so one hold costs four solves
//! whatever its length (a flux-map motor rebuilds its maps only at the corners, once per
//! rating). A torque some corner cannot make (near the electrical envelope, where the heat
//! changes fastest) is held on the machine rebuilt at the temperatures reached instead,
//! [`EXACT_SEGMENTS`] times per hold; where a hold ends, the exact envelope there decides.
//! The transient is stepped by the network's own backward Euler, its step a 200th of the
//! network's fastest time constant. Generic over [`AtTemperature`]; no heap.
//! `lmc-io/tests/ratings.rs` checks the ratings against brute-force holds.
use core::fmt;

#[allow(unused_imports)] // no_std: the float methods come from num_traits
use num_traits::Float;

use crate::model::{AtTemperature, MachineModel};
use crate::thermal::{NodeTemps, ThermalError, ThermalNetwork, ThermalParams};

mod heat;
mod hold;

use heat::Load;
pub use heat::{EXACT_SEGMENTS, HeatCorners};
pub use hold::{
    MAX_TRANSIENT_STEPS, STEADY_ITERATIONS, STEADY_TOLERANCE_K, STEPS_PER_TIME_CONSTANT,
    fastest_time_constant_s,
};
use hold::{Outcome, steady, transient};

/// Relative torque resolution of the bisection.
pub const TORQUE_TOLERANCE: f64 = 1e-5;

/// The temperatures the ratings must not exceed (°C).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThermalLimits {
    /// Hottest allowed winding (°C): its insulation class's hot spot, e.g. 180 (class H).
    pub winding_max_c: f64,
    /// Hottest allowed magnet (°C): where it starts to demagnetize.
    pub magnet_max_c: f64,
}

impl ThermalLimits {
    /// 180 °C winding (class H), 150 °C magnet: what a motor file's `[thermal]` means
    /// when it gives no `winding_max_c` / `magnet_max_c`.
    pub const DEFAULT: ThermalLimits = ThermalLimits {
        winding_max_c: 180.0,
        magnet_max_c: 150.0,
    };

    /// The limits as `(key, value)`, in the names of a motor file's `[thermal]` table.
    pub fn keyed(&self) -> [(&'static str, f64); 2] {
        [
            ("winding_max_c", self.winding_max_c),
            ("magnet_max_c", self.magnet_max_c),
        ]
    }

    /// Each limit finite and above `coolant_c`; an error names the first that is not.
    pub fn check(&self, coolant_c: f64) -> Result<(), RatingError> {
        match self
            .keyed()
            .into_iter()
            .find(|(_, v)| !(*v > coolant_c && v.is_finite()))
        {
            Some((key, value_c)) => Err(RatingError::Limit {
                key,
                value_c,
                coolant_c,
            }),
            None => Ok(()),
        }
    }
}

impl Default for ThermalLimits {
    fn default() -> Self {
        ThermalLimits::DEFAULT
    }
}

/// What a rating is made with: the network, its coolant, the limits and the DC link.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RatingSetup {
    /// The thermal network.
    pub network: ThermalParams<f64>,
    /// Coolant temperature (°C).
    pub coolant_c: f64,
    /// The node limits.
    pub limits: ThermalLimits,
    /// DC-link voltage (V) of the electrical envelope and the operating points.
    pub vdc: f64,
}

impl RatingSetup {
    /// Every value physical; an error names the first that is not.
    pub fn check(&self) -> Result<(), RatingError> {
        ThermalParams::from_values(self.network.values()).map_err(RatingError::Network)?;
        let (lo, hi) = crate::temperature::PHYSICAL_RANGE_C;
        if !(self.coolant_c.is_finite() && (lo..=hi).contains(&self.coolant_c)) {
            return Err(RatingError::Coolant(self.coolant_c));
        }
        if !(self.vdc.is_finite() && self.vdc > 0.0) {
            return Err(RatingError::Vdc(self.vdc));
        }
        self.limits.check(self.coolant_c)
    }
}

/// How long a torque is held.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Hold {
    /// Forever: the steady state (S1).
    Continuous,
    /// For this many seconds from the zero-torque steady state (a short-time rating).
    For(f64),
}

impl Hold {
    /// The duration (s), `None` for [`Hold::Continuous`]: the inverse of [`Hold::of`].
    pub fn duration_s(self) -> Option<f64> {
        match self {
            Hold::Continuous => None,
            Hold::For(d) => Some(d),
        }
    }

    /// `duration_s`: `None` continuous; an error for a duration that is not finite and > 0.
    pub fn of(duration_s: Option<f64>) -> Result<Hold, RatingError> {
        match duration_s {
            None => Ok(Hold::Continuous),
            Some(d) if d.is_finite() && d > 0.0 => Ok(Hold::For(d)),
            Some(d) => Err(RatingError::Duration(d)),
        }
    }
}

/// What ends a rating.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RatingLimit {
    /// The winding reaches its limit.
    Winding,
    /// The magnet reaches its limit.
    Magnet,
    /// The electrical envelope (current and voltage limits) at the temperatures reached.
    Electrical,
}

impl RatingLimit {
    /// `"winding"`, `"magnet"` or `"electrical"`.
    pub fn name(self) -> &'static str {
        match self {
            RatingLimit::Winding => "winding",
            RatingLimit::Magnet => "magnet",
            RatingLimit::Electrical => "electrical",
        }
    }
}

/// A rating at one speed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rated {
    /// The largest torque held (N·m, ≥ 0; 0 when even zero torque exceeds a limit).
    pub torque_nm: f64,
    /// What stops more torque.
    pub limited_by: RatingLimit,
    /// The node temperatures (°C) at the end of the hold (S1: its steady state).
    pub temps: NodeTemps<f64>,
}

/// Why a rating was refused.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RatingError {
    /// A duration that is not finite and > 0.
    Duration(f64),
    /// A limit that is not finite or not above the coolant.
    Limit {
        /// `winding_max_c` or `magnet_max_c`.
        key: &'static str,
        /// Its value (°C).
        value_c: f64,
        /// The coolant (°C).
        coolant_c: f64,
    },
    /// A coolant temperature that is not finite or not physical.
    Coolant(f64),
    /// A DC link that is not finite and > 0.
    Vdc(f64),
    /// A network value that is not finite and > 0.
    Network(ThermalError),
    /// The machine refused a speed (beyond `rpm_max`, not finite).
    Solve(crate::SolveError),
    /// A derating band ([`crate::derating`]) that is not finite and > 0.
    Band(f64),
}

impl fmt::Display for RatingError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RatingError::Duration(d) => write!(
                f,
                "`duration_s` = {d} must be finite and > 0 (None: continuous)"
            ),
            RatingError::Limit {
                key,
                value_c,
                coolant_c,
            } => write!(
                f,
                "`{key}` = {value_c} °C must be finite and above the coolant ({coolant_c} °C)"
            ),
            RatingError::Coolant(c) => write!(
                f,
                "`coolant_c` = {c} must be a finite temperature in -60..=250 °C"
            ),
            RatingError::Vdc(v) => write!(f, "`vdc` = {v} must be finite and > 0"),
            RatingError::Network(e) => write!(f, "{e}"),
            RatingError::Solve(e) => write!(f, "{e}"),
            RatingError::Band(b) => write!(
                f,
                "the derating band `band_k` = {b} K must be finite and > 0"
            ),
        }
    }
}

impl core::error::Error for RatingError {}

/// The rating at `speed_rpm` for `hold` — the largest torque that holds (see the [module
/// docs](self)) — from a machine's [`HeatCorners`].
pub fn rated_torque<A: AtTemperature>(
    corners: &HeatCorners<'_, A>,
    setup: &RatingSetup,
    hold: Hold,
    speed_rpm: f64,
) -> Result<Rated, RatingError> {
    setup.check()?;
    let load = |torque_nm: f64| Load::new(corners, torque_nm, speed_rpm, setup.vdc);
    let idle = match steady(&load(0.0)?, setup) {
        Outcome::Holds(t) => t,
        Outcome::Breaks(limited_by) => {
            let temps = ThermalNetwork::new(setup.network, setup.coolant_c).temps;
            return Ok(Rated {
                torque_nm: 0.0,
                limited_by,
                temps,
            });
        }
    };
    let run = |torque_nm: f64| -> Result<Outcome, RatingError> {
        let l = load(torque_nm)?;
        let outcome = match hold {
            Hold::Continuous => steady(&l, setup),
            Hold::For(d) => transient(&l, setup, idle, d),
        };
        // The exact electrical limit where the hold ends.
        Ok(match outcome {
            Outcome::Holds(t) => match corners.exact_max_nm(speed_rpm, setup.vdc, &t) {
                Some(max) if torque_nm <= max => Outcome::Holds(t),
                _ => Outcome::Breaks(RatingLimit::Electrical),
            },
            broken => broken,
        })
    };
    let top = corners
        .max_torques(speed_rpm, setup.vdc)?
        .iter()
        .fold(0.0f64, |a, &b| a.max(b));
    let (mut lo, mut hi) = ((0.0, idle), top);
    let mut limited_by = RatingLimit::Electrical;
    match run(top)? {
        Outcome::Holds(temps) => lo = (top, temps),
        Outcome::Breaks(l) => limited_by = l,
    }
    while hi - lo.0 > TORQUE_TOLERANCE * top {
        let mid = 0.5 * (lo.0 + hi);
        match run(mid)? {
            Outcome::Holds(t) => lo = (mid, t),
            Outcome::Breaks(l) => (hi, limited_by) = (mid, l),
        }
    }
    Ok(Rated {
        torque_nm: lo.0,
        limited_by,
        temps: lo.1,
    })
}

/// The base speed (rpm) at DC link `vdc`: the highest speed at which the envelope still
/// holds the standstill peak torque (within 0.1 %), by bisection on `max_torque` — where a
/// design's S1 and short-time ratings are quoted.
pub fn base_speed_rpm<M: MachineModel + ?Sized>(m: &M, vdc: f64) -> Result<f64, crate::SolveError> {
    let peak = m.max_torque(0.0, vdc)?.torque_nm;
    let holds =
        |rpm: f64| Ok::<_, crate::SolveError>(m.max_torque(rpm, vdc)?.torque_nm >= 0.999 * peak);
    let (mut lo, mut hi) = (0.0, m.drive().rpm_max);
    if holds(hi)? {
        return Ok(hi);
    }
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if holds(mid)? {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(lo)
}
