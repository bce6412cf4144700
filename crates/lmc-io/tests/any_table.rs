//! An image of either kind borrowed in place (`AnyImage::table`, what the C library does)
//! looks up exactly as the owned table it was written from, and a misaligned one is refused.
use lmc_core::table::PerTickTable as _;

use lmc_core::MachineModel;
use lmc_core::image::{ImageError, parse};
use lmc_io::owned::OwnedAnyTable;
use lmc_io::{AnyMotor, load_motor_spec};
use rand::{Rng, SeedableRng, rngs::StdRng};

fn motors() -> Vec<AnyMotor> {
    let paper = lmc_testkit::cli::repo_root().join("motors/paper-fcev.toml");
    vec![
        load_motor_spec(&paper).unwrap(),
        lmc_testkit::pm270l8::any(),
    ]
}

/// `bytes` copied to a 4-byte aligned buffer, starting `offset` bytes in.
fn placed(bytes: &[u8], offset: usize) -> Vec<u32> {
    let mut words = vec![0u32; (bytes.len() + offset).div_ceil(4)];
    let view: &mut [u8] = bytemuck::cast_slice_mut(&mut words);
    view[offset..offset + bytes.len()].copy_from_slice(bytes);
    words
}

#[test]
fn a_borrowed_image_of_either_kind_looks_up_as_the_owned_table() {
    for motor in motors() {
        let owned = OwnedAnyTable::generate(&motor, None, None).unwrap();
        let bytes = owned.image();
        let words = placed(&bytes, 0);
        let view = &bytemuck::cast_slice::<u32, u8>(&words)[..bytes.len()];
        let table = parse(view).unwrap().table().unwrap();
        let mut rng = StdRng::seed_from_u64(7);
        let (rpm_max, vdc) = (motor.drive().rpm_max, motor.drive().vdc);
        let t_max = motor.max_torque(0.0, vdc).unwrap().torque_nm;
        for _ in 0..2000 {
            let t = rng.random_range(-1.1 * t_max..1.1 * t_max) as f32;
            let s = rng.random_range(-1.1 * rpm_max..1.1 * rpm_max) as f32;
            let v = rng.random_range(0.5 * vdc..1.05 * vdc) as f32;
            let (a, b) = (table.lookup(t, s, v), owned.lookup(t, s, v));
            assert_eq!(
                (
                    a.id_a.to_bits(),
                    a.iq_a.to_bits(),
                    a.torque_nm.to_bits(),
                    a.flags
                ),
                (
                    b.id_a.to_bits(),
                    b.iq_a.to_bits(),
                    b.torque_nm.to_bits(),
                    b.flags
                ),
                "{} at ({t}, {s}, {v})",
                motor.name()
            );
        }
        let shifted = placed(&bytes, 1);
        let view = &bytemuck::cast_slice::<u32, u8>(&shifted)[1..1 + bytes.len()];
        assert_eq!(
            parse(view).unwrap().table().err(),
            Some(ImageError::Misaligned)
        );
    }
}
