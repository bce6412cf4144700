//! The per-tick seam: what every consumer — the firmware, the C library, the simulator,
//! Python, tablegen's per-tick check, the benches — asks of a table, whatever its kind
//! ([`PerTickTable`]). Each kind implements it in its folder; [`crate::table::AnyTable`]
//! dispatches it once ([`crate::each_table!`]).
use crate::table::{Command, Flags, TickLimits};

/// A validated per-tick table (f32, bounded work, never panics, never NaN).
pub trait PerTickTable {
    /// The kind's name: `"constant"` or `"flux-map"` (as in the CLI, Python and C).
    fn kind_name(&self) -> &'static str;

    /// Current references for `torque_nm` (N·m, either sign) at `speed_rpm` (mechanical rpm,
    /// either sign) and the measured DC-link voltage `vdc` (V), with the run-time
    /// correction of the paper's Fig. 4. Bad inputs are saturated and flagged.
    fn lookup(&self, torque_nm: f32, speed_rpm: f32, vdc: f32) -> Command;

    /// [`Self::lookup`] over equal-length columns into `out` (as `idsp`'s `Process::block`):
    /// the shortest of the four lengths is done, the rest of `out` left as it was.
    fn lookup_block(&self, torque_nm: &[f32], speed_rpm: &[f32], vdc: &[f32], out: &mut [Command]) {
        let inputs = torque_nm.iter().zip(speed_rpm).zip(vdc);
        for (o, ((&t, &s), &v)) in out.iter_mut().zip(inputs) {
            *o = self.lookup(t, s, v);
        }
    }

    /// The drive limits the table was made for and keeps to.
    fn limits(&self) -> &TickLimits;

    /// The envelope: the maximum torque (N·m) at each speed node of the interior table, at
    /// the table's Vdc; node `i` of `n` is at `rpm_max·i/(n − 1)` ([`Self::speed_node_rpm`]).
    fn tmax_nm(&self) -> &[f32];

    /// Speed (rpm) of envelope node `i`.
    fn speed_node_rpm(&self, i: usize) -> f32 {
        let n = self.tmax_nm().len().max(2);
        let rpm_max = self.limits().rpm_max;
        (rpm_max * i as f32 / (n - 1) as f32).min(rpm_max)
    }

    /// Flags every lookup carries (a set's blend outside its range:
    /// [`Flags::TEMPERATURE_CLAMPED`]; empty for a plain table).
    fn carried_flags(&self) -> Flags;

    /// Bytes of f32 data (the image less its header and CRC).
    fn data_bytes(&self) -> usize;
}
