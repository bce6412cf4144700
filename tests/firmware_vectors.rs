//! The host values shipped with the firmware example (`firmware/fixtures/vectors.rs`) are what the
//! host computes today with the committed table; regenerate them with
//! `firmware/fixtures/regen.sh` when the per-tick path changes on purpose.
use lmc::core::Table;

mod generated {
    include!("../firmware/fixtures/paper_table.rs");
}
#[path = "../firmware/fixtures/vectors.rs"]
mod vectors;

#[test]
fn shipped_firmware_vectors_match_the_host_lookup() {
    let table = Table::new(
        generated::TABLE_HEADER,
        &generated::TABLE_TMAX_NM,
        &generated::TABLE_ID_A,
    )
    .unwrap();
    let mut stale = 0;
    for &(t, s, v, id, iq, flags) in vectors::VECTORS.iter() {
        let c = table.lookup(t, s, v);
        if (c.id_a.to_bits(), c.iq_a.to_bits(), c.flags.bits()) != (id, iq, flags) {
            stale += 1;
        }
    }
    assert_eq!(
        stale,
        0,
        "{stale} of {} firmware vectors are stale",
        vectors::VECTORS.len()
    );
}
