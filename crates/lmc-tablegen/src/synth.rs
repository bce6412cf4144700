//! `tablegen synth`: the analytic saturated machine of the test kit
//! ([`lmc_testkit::saturated`]) written as a flux-map motor (CSV + TOML), to try every tool on
//! a machine with a known truth — the same machine the tests judge the flux-map path on.
use lmc_testkit::saturated::{self, Grid, Saturated};

use crate::Error;

/// The current limit of the synthetic machine (A, peak): its map covers the half disc.
pub const I_MAX_A: f64 = 400.0;
/// Nodes per axis accepted by [`files`].
pub const NODES: std::ops::RangeInclusive<usize> = 5..=201;

/// The files of the synthetic machine on an `n × n` grid over the half disc (id ∈ [−400, 0] A,
/// iq ∈ [−400, 400] A): `synthetic.csv` (id_a, iq_a, psi_d_wb, psi_q_wb) and `synthetic.toml`
/// (the paper's drive, eq. 7 iron loss c_fe 1.5, γ 1.6). `strong`: [`Saturated::STRONG`],
/// else [`Saturated::MILD`].
pub fn files(n: usize, strong: bool) -> Result<Vec<(String, Vec<u8>)>, Error> {
    if !NODES.contains(&n) {
        return Err(Error::Usage(format!(
            "--n {n}: the grid takes {} ..= {} nodes per axis",
            NODES.start(),
            NODES.end()
        )));
    }
    let (machine, name) = if strong {
        (Saturated::STRONG, "synthetic-strong")
    } else {
        (Saturated::MILD, "synthetic-saturated")
    };
    let grid = Grid::half_disc(I_MAX_A, n, n);
    let motor = machine.motor(name, &grid, saturated::params(I_MAX_A))?;
    Ok(vec![
        ("synthetic.csv".into(), motor.map().to_csv().into_bytes()),
        (
            "synthetic.toml".into(),
            motor.to_toml("synthetic.csv").into_bytes(),
        ),
    ])
}
