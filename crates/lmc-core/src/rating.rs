//! Electro-thermal ratings: the largest torque a motor holds at a speed — continuously (S1)
//! or for a duration from its zero-torque steady state (10 s, 30 s, 60 s peaks) — before
//! the winding or the magnet node of its thermal network ([`crate::thermal`]) reaches its
//! limit, at the loss-minimizing currents and within the electrical envelope.
//!
//! A hold of torque `T` at speed `n` heats the network with the loss breakdown of the
//! loss-minimizing point `(id, iq)(T, n, Vdc)` at the temperatures reached
//! ([`Heat::of`]: copper → winding, a share of iron + stray → magnet, the rest → housing):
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
use crate::temperature::Temperatures;
use crate::thermal::{Heat, NodeTemps, ThermalError, ThermalNetwork, ThermalParams};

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

/// The machine at the four corners of the temperature box `[coolant, winding_max] ×
/// [coolant, magnet_max]` (the magnet clamped into the range the machine covers): the heat
/// and the electrical limit at any temperature inside, bilinear between the corners; and
/// the machine itself, for the exact electrical limit where a hold ends.
pub struct HeatCorners<'a, A: AtTemperature> {
    machine: &'a A,
    /// `[cold winding & cold magnet, hot & cold, cold & hot, hot & hot]`.
    corners: [A::Model; 4],
    winding_c: (f64, f64),
    magnet_c: (f64, f64),
}

/// Bilinear weights of `x` in `(lo, hi)`, clamped to the edges.
fn weight(x: f64, (lo, hi): (f64, f64)) -> f64 {
    if hi > lo {
        ((x - lo) / (hi - lo)).clamp(0.0, 1.0)
    } else {
        0.0
    }
}

impl<'a, A: AtTemperature> HeatCorners<'a, A> {
    /// The corners of `machine` for `setup`'s coolant and limits.
    /// An error is the machine's own, for a corner temperature it refuses.
    pub fn new(machine: &'a A, setup: &RatingSetup) -> Result<Self, A::Error> {
        let (lo, hi) = machine.magnet_range_c();
        let clamp = |t: f64| t.clamp(lo, hi);
        let winding_c = (setup.coolant_c, setup.limits.winding_max_c);
        let magnet_c = (clamp(setup.coolant_c), clamp(setup.limits.magnet_max_c));
        let at = |w: f64, m: f64| {
            machine.at_temperature(Temperatures {
                magnet_c: m,
                winding_c: w,
            })
        };
        Ok(HeatCorners {
            machine,
            corners: [
                at(winding_c.0, magnet_c.0)?,
                at(winding_c.1, magnet_c.0)?,
                at(winding_c.0, magnet_c.1)?,
                at(winding_c.1, magnet_c.1)?,
            ],
            winding_c,
            magnet_c,
        })
    }

    /// Bilinear blend of one value per corner at the node temperatures `t`.
    fn blend(&self, v: [f64; 4], t: &NodeTemps<f64>) -> f64 {
        let (u, w) = (
            weight(t.winding_c, self.winding_c),
            weight(t.magnet_c, self.magnet_c),
        );
        let cold = v[0] + u * (v[1] - v[0]);
        let hot = v[2] + u * (v[3] - v[2]);
        cold + w * (hot - cold)
    }

    /// The machine at the node temperatures `t` (clamped into the box).
    fn exact(&self, t: &NodeTemps<f64>) -> Option<A::Model> {
        let t = Temperatures {
            magnet_c: t.magnet_c.clamp(self.magnet_c.0, self.magnet_c.1),
            winding_c: t.winding_c.clamp(self.winding_c.0, self.winding_c.1),
        };
        self.machine.at_temperature(t).ok()
    }

    /// The exact electrical limit (N·m) at the node temperatures `t`; `None` where the
    /// machine refuses them.
    fn exact_max_nm(&self, speed_rpm: f64, vdc: f64, t: &NodeTemps<f64>) -> Option<f64> {
        let hot = self.exact(t)?;
        Some(hot.max_torque(speed_rpm, vdc).ok()?.torque_nm)
    }

    /// The electrical limit (N·m) at each corner.
    fn max_torques(&self, speed_rpm: f64, vdc: f64) -> Result<[f64; 4], RatingError> {
        let mut out = [0.0; 4];
        for (o, m) in out.iter_mut().zip(&self.corners) {
            *o = m
                .max_torque(speed_rpm, vdc)
                .map_err(RatingError::Solve)?
                .torque_nm;
        }
        Ok(out)
    }
}

/// Where a hold's heat comes from.
enum Source {
    /// Bilinear between the corners' heats (every corner makes the torque).
    Blend([Heat<f64>; 4]),
    /// The machine rebuilt at the temperatures reached (some corner cannot make the
    /// torque, whose heat there would be a smaller torque's), every [`EXACT_SEGMENTS`]th of
    /// the hold.
    Exact,
}

/// One torque held at one speed: where its heat comes from.
struct Load<'a, 'b, A: AtTemperature> {
    corners: &'a HeatCorners<'b, A>,
    torque_nm: f64,
    speed_rpm: f64,
    vdc: f64,
    source: Source,
}

impl<'a, 'b, A: AtTemperature> Load<'a, 'b, A> {
    /// `torque_nm` at `speed_rpm`: blended if every corner makes it, else exact.
    fn new(
        corners: &'a HeatCorners<'b, A>,
        torque_nm: f64,
        speed_rpm: f64,
        vdc: f64,
    ) -> Result<Self, RatingError> {
        let mut heats = [Heat {
            winding_w: 0.0,
            magnet_w: 0.0,
            housing_w: 0.0,
        }; 4];
        let mut source_is_blend = true;
        for (h, m) in heats.iter_mut().zip(&corners.corners) {
            let op = m
                .optimal_current(torque_nm, speed_rpm, vdc)
                .map_err(RatingError::Solve)?;
            source_is_blend &= !op.derated;
            *h = Heat::of(&op.loss);
        }
        let source = if source_is_blend {
            Source::Blend(heats)
        } else {
            Source::Exact
        };
        Ok(Load {
            corners,
            torque_nm,
            speed_rpm,
            vdc,
            source,
        })
    }

    /// The heat at the node temperatures `t`; `None` where the machine cannot make the
    /// torque there.
    fn heat(&self, t: &NodeTemps<f64>) -> Option<Heat<f64>> {
        let c = self.corners;
        match &self.source {
            Source::Blend(h) => Some(Heat {
                winding_w: c.blend(h.map(|q| q.winding_w), t),
                magnet_w: c.blend(h.map(|q| q.magnet_w), t),
                housing_w: c.blend(h.map(|q| q.housing_w), t),
            }),
            Source::Exact => {
                let op = c
                    .exact(t)?
                    .optimal_current(self.torque_nm, self.speed_rpm, self.vdc);
                op.ok()
                    .filter(|op| !op.derated)
                    .map(|op| Heat::of(&op.loss))
            }
        }
    }

    /// Transient steps per heat update: one blended, a [`EXACT_SEGMENTS`]th of the hold exact.
    fn stride(&self, steps: usize) -> usize {
        match self.source {
            Source::Blend(_) => 1,
            Source::Exact => steps.div_ceil(EXACT_SEGMENTS),
        }
    }
}

/// What the temperatures `t` break, if anything.
fn broken(t: &NodeTemps<f64>, limits: &ThermalLimits) -> Option<RatingLimit> {
    if t.winding_c > limits.winding_max_c {
        Some(RatingLimit::Winding)
    } else if t.magnet_c > limits.magnet_max_c {
        Some(RatingLimit::Magnet)
    } else {
        None
    }
}

/// Heat updates of a hold whose heat is exact (a torque some corner of the box cannot make).
pub const EXACT_SEGMENTS: usize = 48;
/// Fixed-point iterations of the steady state (at most; it stops at [`STEADY_TOLERANCE_K`]).
pub const STEADY_ITERATIONS: usize = 60;
/// Change (K) at which the steady-state fixed point stops.
pub const STEADY_TOLERANCE_K: f64 = 1e-4;
/// Backward-Euler steps per fastest time constant of the network in a transient hold.
pub const STEPS_PER_TIME_CONSTANT: f64 = 200.0;
/// At most this many transient steps per hold (a longer hold takes longer steps).
pub const MAX_TRANSIENT_STEPS: usize = 50_000;
/// Relative torque resolution of the bisection.
pub const TORQUE_TOLERANCE: f64 = 1e-5;

/// The outcome of holding one torque.
enum Outcome {
    /// Held; the temperatures at the end.
    Holds(NodeTemps<f64>),
    /// A limit broken (or, S1, no steady state within the box: a runaway).
    Breaks(RatingLimit),
}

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

/// The S1 steady state of `load`: the fixed point `θ = steady_state(q(θ))` from the coolant.
fn steady<A: AtTemperature>(load: &Load<'_, '_, A>, setup: &RatingSetup) -> Outcome {
    let net = ThermalNetwork::new(setup.network, setup.coolant_c);
    let mut t = net.temps;
    for _ in 0..STEADY_ITERATIONS {
        let Some(q) = load.heat(&t) else {
            return Outcome::Breaks(RatingLimit::Electrical);
        };
        let next = net.steady_state(q, setup.coolant_c);
        let moved = (next.winding_c - t.winding_c)
            .abs()
            .max((next.magnet_c - t.magnet_c).abs());
        t = next;
        if moved < STEADY_TOLERANCE_K {
            return match broken(&t, &setup.limits) {
                Some(l) => Outcome::Breaks(l),
                None => Outcome::Holds(t),
            };
        }
    }
    // No fixed point: the heat grows faster with temperature than the network sheds it.
    Outcome::Breaks(broken(&t, &setup.limits).unwrap_or(RatingLimit::Winding))
}

/// `load` held for `duration_s` from `start`, stepped by backward Euler.
fn transient<A: AtTemperature>(
    load: &Load<'_, '_, A>,
    setup: &RatingSetup,
    start: NodeTemps<f64>,
    duration_s: f64,
) -> Outcome {
    let mut net = ThermalNetwork::new(setup.network, setup.coolant_c);
    net.temps = start;
    let tau = fastest_time_constant_s(&setup.network);
    let wanted = (duration_s * STEPS_PER_TIME_CONSTANT / tau).ceil();
    let steps = (wanted as usize).clamp(EXACT_SEGMENTS, MAX_TRANSIENT_STEPS);
    let dt = duration_s / steps as f64;
    let stride = load.stride(steps);
    let mut q = None;
    for k in 0..steps {
        if k % stride == 0 {
            q = load.heat(&net.temps);
        }
        let Some(q) = q else {
            return Outcome::Breaks(RatingLimit::Electrical);
        };
        let t = net.step(q, setup.coolant_c, dt);
        if let Some(l) = broken(&t, &setup.limits) {
            return Outcome::Breaks(l);
        }
    }
    Outcome::Holds(net.temps)
}

/// The fastest time constant (s) of a node on its own: `C / Σ G` of each node.
pub fn fastest_time_constant_s(p: &ThermalParams<f64>) -> f64 {
    let (gw, gm, gc) = (
        1.0 / p.r_winding_housing_k_per_w,
        1.0 / p.r_magnet_housing_k_per_w,
        1.0 / p.r_housing_coolant_k_per_w,
    );
    (p.c_winding_j_per_k / gw)
        .min(p.c_magnet_j_per_k / gm)
        .min(p.c_housing_j_per_k / (gw + gm + gc))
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
