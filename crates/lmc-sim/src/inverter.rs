//! The inverter: its voltage limit `m·Vdc/√3` (linear SVPWM for m = 1, overmodulation up
//! to six-step), its loss, the motor file's `[inverter]` ([`lmc_core::inverter`]: the
//! averaged two-level model, or the paper's §4 model), and — when asked for
//! ([`VoltageErrors`]) — the voltage a real one gets wrong: dead time and device drop per
//! phase, and the controller's compensation of them with a dead time that is off.
use lmc_core::DriveParams;
use lmc_core::inverter::InverterParams;
use nalgebra::Vector2;

/// A real inverter's voltage errors (module docs), and the controller's compensation.
///
/// Per phase x the mean voltage over a PWM period falls short by
/// `e_x = (t_d·f_sw·Vdc + vce0 + r_on·|i_x|)·s(i_x)`, with `s(i) = tanh(i/i_ripple)` the
/// sign of the phase current smoothed by the PWM ripple (near a zero crossing the ripple
/// current takes both signs within the period). The controller adds the same with its
/// assumed dead time and the currents it measures. Phases at the electrical angle θe,
/// amplitude-invariant Clarke–Park.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VoltageErrors {
    /// The true dead time (s).
    pub dead_time_s: f64,
    /// The dead time the controller compensates (s).
    pub compensated_dead_time_s: f64,
    /// The ripple current that smooths the sign (A).
    pub ripple_a: f64,
}

/// The controller's dead-time compensation assumes this share of the true dead time
/// (20 % off).
pub const COMPENSATED_SHARE: f64 = 0.8;
/// The ripple current of [`VoltageErrors`] as a share of `i_max`.
pub const RIPPLE_SHARE: f64 = 0.03;

/// `Σ_x f(i_x)·(cos(θ − φx), −sin(θ − φx))·2/3` for the phase currents of `i_dq` at `theta`.
fn park_of_phase(i_dq: Vector2<f64>, theta: f64, f: impl Fn(f64) -> f64) -> Vector2<f64> {
    let third = 2.0 * std::f64::consts::PI / 3.0;
    let mut v = Vector2::zeros();
    for phi in [0.0, -third, third] {
        let (s, c) = (theta + phi).sin_cos();
        let i_x = i_dq.x * c - i_dq.y * s;
        let e = f(i_x);
        v += Vector2::new(e * c, -e * s) * (2.0 / 3.0);
    }
    v
}

impl VoltageErrors {
    /// Dead time `dead_time_s` compensated as [`COMPENSATED_SHARE`] of it, ripple
    /// [`RIPPLE_SHARE`] of `i_max_a`.
    pub fn new(dead_time_s: f64, i_max_a: f64) -> Self {
        VoltageErrors {
            dead_time_s,
            compensated_dead_time_s: COMPENSATED_SHARE * dead_time_s,
            ripple_a: RIPPLE_SHARE * i_max_a,
        }
    }

    fn per_phase(
        &self,
        p: &InverterParams,
        dead_time_s: f64,
        i_dq: Vector2<f64>,
        theta: f64,
        vdc: f64,
    ) -> Vector2<f64> {
        let dead = dead_time_s * p.f_sw_hz * vdc.max(0.0);
        let ripple = self.ripple_a.max(1e-6);
        park_of_phase(i_dq, theta, |i| {
            (dead + p.vce0_v + p.r_on_ohm * i.abs()) * (i / ripple).tanh()
        })
    }

    /// The voltage the inverter loses (V, dq) at plant currents `i_dq`, angle `theta`.
    pub fn loss_dq(
        &self,
        p: &InverterParams,
        i_dq: Vector2<f64>,
        theta: f64,
        vdc: f64,
    ) -> Vector2<f64> {
        self.per_phase(p, self.dead_time_s, i_dq, theta, vdc)
    }

    /// The controller's compensation (V, dq) at measured currents `i_dq`, angle `theta`.
    pub fn compensation_dq(
        &self,
        p: &InverterParams,
        i_dq: Vector2<f64>,
        theta: f64,
        vdc: f64,
    ) -> Vector2<f64> {
        self.per_phase(p, self.compensated_dead_time_s, i_dq, theta, vdc)
    }
}

/// The simulated inverter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inverter {
    /// Its devices and switching ([`InverterParams`]; the motor file's `[inverter]`).
    pub params: InverterParams,
    /// Modulation limit m: the inverter applies at most `m·Vdc/√3` (1 linear SVPWM; the
    /// motor's [`lmc_core::DriveParams::modulation_limit`] in every scenario).
    pub modulation_limit: f64,
    /// Its voltage errors and the controller's compensation; `None`: an ideal inverter.
    pub errors: Option<VoltageErrors>,
}

impl Inverter {
    /// The inverter of a drive: its `[inverter]` and its modulation limit.
    pub fn of_drive(d: &DriveParams) -> Self {
        Inverter {
            params: d.inverter,
            modulation_limit: d.modulation_limit,
            errors: None,
        }
    }

    /// The largest voltage it applies (V, peak phase) at DC-link voltage `vdc`: `m·Vdc/√3`.
    pub fn vmax(&self, vdc: f64) -> f64 {
        lmc_core::conventions::vmax_from_vdc(vdc.max(0.0)) * self.modulation_limit
    }

    /// The voltage the inverter applies for a request `v` at DC-link voltage `vdc`: the
    /// request scaled down onto the circle `|v| ≤ m·Vdc/√3` if it asks for more (direction
    /// kept). Returns `(applied, saturated)`.
    pub fn apply(&self, v: Vector2<f64>, vdc: f64) -> (Vector2<f64>, bool) {
        let vmax = self.vmax(vdc);
        let n = v.norm();
        if n > vmax && n > 0.0 {
            (v * (vmax / n), true)
        } else {
            (v, false)
        }
    }

    /// Inverter loss (W) at peak phase current `i_peak_a` and DC link `vdc` (V)
    /// ([`InverterParams::loss_w`]).
    pub fn loss_w(&self, i_peak_a: f64, vdc: f64) -> f64 {
        self.params.loss_w(i_peak_a, vdc)
    }
}
