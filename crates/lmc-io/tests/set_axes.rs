//! A table set over magnet and winding temperature (`lmc_core::image::set`): the blend is
//! the slice itself at every node pair, the mean of the four slices midway (bilinear), a
//! clamped and flagged node outside either axis, and a set without the winding axis ignores
//! the winding temperature — checked on the values of the slices, not on earlier output.
use lmc_core::image::TableSet;
use lmc_core::table::{AnyTable, Flags, PerTickTable as _};
use lmc_core::{Motor, image::AnyImage};
use lmc_io::AnyMotor;
use lmc_io::owned::OwnedTables;

const MAGNET_C: [f64; 2] = [20.0, 100.0];
const WINDING_C: [f64; 2] = [-20.0, 150.0];

fn motor() -> AnyMotor {
    let mut p = *Motor::paper().params();
    p.psi_m_temp_coeff = -0.0011;
    AnyMotor::from(Motor::new(p).unwrap())
}

/// `(tmax_nm, id_a)` of a constant table.
fn values(t: &AnyTable<'_>) -> (Vec<f32>, Vec<f32>) {
    match t {
        AnyTable::Constant(t) => (t.tmax_nm().to_vec(), t.id_a().to_vec()),
        AnyTable::FluxMap(_) => panic!("a constant table"),
    }
}

fn slice_values(set: &TableSet<'_>, k: usize) -> (Vec<f32>, Vec<f32>) {
    match lmc_core::image::parse(set.slice(k).unwrap()).unwrap() {
        AnyImage::Constant(i) => {
            let mut tmax = vec![0.0; i.header.layout.n_speed];
            let mut id = vec![0.0; i.header.layout.id_len()];
            i.copy_into(&mut tmax, &mut id).unwrap();
            (tmax, id)
        }
        _ => panic!("a constant slice"),
    }
}

#[test]
fn the_blend_is_each_slice_at_its_nodes_and_bilinear_between() {
    let m = motor();
    let owned =
        OwnedTables::generate_over(&m, Some(12), Some(10), Some(&MAGNET_C), &WINDING_C).unwrap();
    let image = owned.image();
    let set = TableSet::parse(&image).unwrap();
    assert_eq!(set.slice_count(), 4);
    assert_eq!(set.winding_temps_c(), &[-20.0, 150.0]);
    let mut work = vec![0.0f32; set.working_len()];
    for (k, &tm) in MAGNET_C.iter().enumerate() {
        for (j, &tw) in WINDING_C.iter().enumerate() {
            let t = set
                .blend_with_winding(tm as f32, tw as f32, &mut work)
                .unwrap();
            assert!(t.carried_flags().is_empty());
            assert_eq!(values(&t), slice_values(&set, 2 * k + j), "({tm}, {tw}) °C");
        }
    }
    let corners: Vec<_> = (0..4).map(|k| slice_values(&set, k)).collect();
    let t = set.blend_with_winding(60.0, 65.0, &mut work).unwrap();
    let (_, id) = values(&t);
    let mut moved = 0.0f32;
    for (i, v) in id.iter().enumerate() {
        let mean = corners.iter().map(|c| c.1[i]).sum::<f32>() / 4.0;
        assert!(
            (v - mean).abs() <= 1e-4 * (1.0 + mean.abs()),
            "id_a[{i}] {v} vs {mean}"
        );
        moved = moved.max((corners[0].1[i] - corners[1].1[i]).abs());
    }
    // The winding axis holds different tables (rs moves the interior optimum).
    assert!(moved > 1e-3, "winding slices differ by {moved} A at most");
}

#[test]
fn outside_either_axis_the_nearest_node_is_flagged_and_no_axis_ignores_the_winding() {
    let m = motor();
    let owned =
        OwnedTables::generate_over(&m, Some(12), Some(10), Some(&MAGNET_C), &WINDING_C).unwrap();
    let image = owned.image();
    let set = TableSet::parse(&image).unwrap();
    let mut work = vec![0.0f32; set.working_len()];
    for (tw, node) in [(200.0, 1), (-60.0, 0), (f32::NAN, 0)] {
        let t = set.blend_with_winding(20.0, tw, &mut work).unwrap();
        assert!(
            t.carried_flags().contains(Flags::TEMPERATURE_CLAMPED),
            "{tw}"
        );
        assert_eq!(values(&t), slice_values(&set, node), "{tw}");
    }
    // The reference winding (20 °C) inside the axis: the plain blend is unflagged.
    let t = set.blend(100.0, &mut work).unwrap();
    assert!(t.carried_flags().is_empty());

    let plain = OwnedTables::generate(&m, Some(12), Some(10), Some(&MAGNET_C)).unwrap();
    let image = plain.image();
    let set = TableSet::parse(&image).unwrap();
    assert!(!set.has_winding_axis() && set.winding_temps_c().is_empty());
    let mut other = vec![0.0f32; set.working_len()];
    let a = values(&set.blend(60.0, &mut work).unwrap());
    let b = values(&set.blend_with_winding(60.0, 180.0, &mut other).unwrap());
    assert_eq!(a, b);
}

#[test]
fn a_winding_axis_too_long_for_its_header_is_refused() {
    let m = motor();
    let owned =
        OwnedTables::generate_over(&m, Some(8), Some(8), Some(&MAGNET_C), &WINDING_C).unwrap();
    let mut image = owned.image();
    // `m` sits after the two magnet temperatures: 9 winding nodes make 18 slices.
    image[32..34].copy_from_slice(&9u16.to_le_bytes());
    let e = TableSet::parse(&image).unwrap_err().to_string();
    assert!(e.contains("slices"), "{e}");
    image[32..34].copy_from_slice(&3u16.to_le_bytes());
    let e = TableSet::parse(&image).unwrap_err().to_string();
    assert!(e.contains("header"), "{e}");
}
