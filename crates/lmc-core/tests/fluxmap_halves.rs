//! Both halves of a measured map as measured (issue 29, item 4): a negative torque is solved
//! on the map's `iq < 0` half, checked against a brute-force scan of that half; a map whose
//! halves are mirror images gives the mirror of the positive solution, bit for bit.
use lmc_core::MachineModel;
use lmc_core::fluxmap::motor::FluxMapMotor;
use lmc_core::fluxmap::params::FluxMapParams;
use lmc_testkit::saturated::{self, Grid};

/// The 5 A grid over ±150 A: `5·k`, so that the axis is exactly symmetric.
fn grid() -> Grid {
    let axis: Vec<f64> = (-30..=30).map(|k| 5.0 * f64::from(k)).collect();
    Grid {
        id_a: axis.clone(),
        iq_a: axis,
    }
}

fn params() -> FluxMapParams {
    let mut p = saturated::params(145.0);
    p.drive.poles = 10;
    p.drive.vdc = 400.0;
    p.drive.rpm_max = 9000.0;
    p
}

/// The least loss making `torque_nm < 0` at `speed_rpm` on the `iq < 0` half, by brute
/// force: 3001 values of `id` in `[−Imax, 0]`, iq by bisection on the map's torque, inside
/// both limits.
fn brute_force(m: &FluxMapMotor<'_>, torque_nm: f64, speed_rpm: f64) -> f64 {
    let (i_max, vdc) = (m.params().drive.i_max, m.params().drive.vdc);
    let (omega, vmax) = (m.omega(speed_rpm), m.vmax(vdc));
    let mut best = f64::INFINITY;
    for k in 0..=3000 {
        let id = -i_max * f64::from(k) / 3000.0;
        let lo_end = -(i_max * i_max - id * id).max(0.0).sqrt();
        if m.torque_nm(id, lo_end) > torque_nm {
            continue; // the circle does not reach the curve here
        }
        let (mut lo, mut hi) = (lo_end, 0.0);
        for _ in 0..80 {
            let mid = 0.5 * (lo + hi);
            if m.torque_nm(id, mid) > torque_nm {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        let iq = 0.5 * (lo + hi);
        if m.voltage_sq(id, iq, omega) <= vmax * vmax {
            best = best.min(m.objective_w(id, iq, omega, vdc));
        }
    }
    best
}

/// The reproduction: ψd with a part odd in iq and ψq with a part even in iq (real
/// asymmetry, or noise, of a measured rotor). `optimal_current(−30, 1000)` returned a point
/// making −28.0 N·m on the map; now it makes −30 and is no worse than brute force.
#[test]
fn a_negative_torque_is_solved_on_the_measured_lower_half() {
    let flux = |d: f64, q: f64| {
        let t = (q / 50.0).tanh();
        (0.04 + 2.5e-4 * d + 2e-6 * q, 6e-4 * q + 0.004 * t * t)
    };
    let owned = saturated::sample(flux, &grid());
    let m = FluxMapMotor::new(owned.map().unwrap(), params()).unwrap();
    assert!(!m.halves_mirrored());
    for (share, rpm) in [(0.0, 1000.0), (0.6, 4000.0), (0.8, 8000.0)] {
        // The issue's −30 N·m at 1000 rpm, then shares of the motoring envelope.
        let t = if share == 0.0 {
            -30.0
        } else {
            -share * m.max_torque(rpm, 400.0).unwrap().torque_nm
        };
        let op = m.optimal_current(t, rpm, 400.0).unwrap();
        assert!(!op.derated && op.iq_a < 0.0, "{op:?}");
        assert!(
            (m.torque_nm(op.id_a, op.iq_a) - t).abs() < 1e-6 * t.abs(),
            "{op:?}"
        );
        let brute = brute_force(&m, t, rpm);
        let got = m.objective_w(op.id_a, op.iq_a, m.omega(rpm), 400.0);
        assert!(
            got <= brute * (1.0 + 1e-6),
            "{t} N·m at {rpm} rpm: {got} W against {brute} W"
        );
    }
    // Braking beyond the envelope derates to the lower half's own envelope.
    let op = m.optimal_current(-1e4, 3000.0, 400.0).unwrap();
    assert!(op.derated && op.iq_a < 0.0 && m.torque_nm(op.id_a, op.iq_a) < 0.0);
    // MTPA and MTPA with field weakening make the torque on the map too.
    let (id, iq) = m.mtpa(-30.0).unwrap();
    assert!((m.torque_nm(id, iq) + 30.0).abs() < 1e-6);
    let (id, iq) = m.mtpa_field_weakening(-30.0, 6000.0, 400.0).unwrap();
    assert!((m.torque_nm(id, iq) + 30.0).abs() < 1e-6);
}

/// A map whose halves are exact mirror images: the negative solution is the positive one
/// with iq negated, to the bit (its loss, read on the other half, to rounding).
#[test]
fn mirror_image_halves_give_the_mirrored_solution_bit_for_bit() {
    let flux = |d: f64, q: f64| (0.04 + 2.5e-4 * d + 2e-6 * q * q, 6e-4 * q);
    let owned = saturated::sample(flux, &grid());
    let m = FluxMapMotor::new(owned.map().unwrap(), params()).unwrap();
    assert!(m.halves_mirrored());
    for (t, rpm) in [(30.0, 1000.0), (60.0, 6000.0), (1e4, 3000.0)] {
        let (pos, neg) = (
            m.optimal_current(t, rpm, 400.0).unwrap(),
            m.optimal_current(-t, rpm, 400.0).unwrap(),
        );
        assert_eq!((pos.id_a, pos.iq_a), (neg.id_a, -neg.iq_a));
        assert!((pos.loss.total_w - neg.loss.total_w).abs() <= 1e-12 * pos.loss.total_w);
    }
}
