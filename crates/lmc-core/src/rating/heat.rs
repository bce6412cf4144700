//! The heat of a held torque at any temperature of the box: bilinear between the machine
//! solved at the box's corners, or the machine rebuilt where a corner cannot make it (see
//! the [module docs](super)).
use crate::model::{AtTemperature, MachineModel};
use crate::temperature::Temperatures;
use crate::thermal::{Heat, NodeTemps};

use super::{RatingError, RatingSetup};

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
    pub(super) fn exact_max_nm(&self, speed_rpm: f64, vdc: f64, t: &NodeTemps<f64>) -> Option<f64> {
        let hot = self.exact(t)?;
        Some(hot.max_torque(speed_rpm, vdc).ok()?.torque_nm)
    }

    /// The electrical limit (N·m) at each corner.
    pub(super) fn max_torques(&self, speed_rpm: f64, vdc: f64) -> Result<[f64; 4], RatingError> {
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
pub(super) enum Source {
    /// Bilinear between the corners' heats (every corner makes the torque).
    Blend([Heat<f64>; 4]),
    /// The machine rebuilt at the temperatures reached (some corner cannot make the
    /// torque, whose heat there would be a smaller torque's), every [`EXACT_SEGMENTS`]th of
    /// the hold.
    Exact,
}

/// One torque held at one speed: where its heat comes from.
pub(super) struct Load<'a, 'b, A: AtTemperature> {
    corners: &'a HeatCorners<'b, A>,
    torque_nm: f64,
    speed_rpm: f64,
    vdc: f64,
    source: Source,
}

impl<'a, 'b, A: AtTemperature> Load<'a, 'b, A> {
    /// `torque_nm` at `speed_rpm`: blended if every corner makes it, else exact.
    pub(super) fn new(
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
    pub(super) fn heat(&self, t: &NodeTemps<f64>) -> Option<Heat<f64>> {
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
    pub(super) fn stride(&self, steps: usize) -> usize {
        match self.source {
            Source::Blend(_) => 1,
            Source::Exact => steps.div_ceil(EXACT_SEGMENTS),
        }
    }
}

/// Heat updates of a hold whose heat is exact (a torque some corner of the box cannot make).
pub const EXACT_SEGMENTS: usize = 48;
