//! The committed Rust export of the paper motor's default table (`firmware/fixtures/paper_table.rs`,
//! written by `tablegen`) compiles as firmware would `include!` it and holds bit-for-bit the
//! table the core fills today. Regenerate it with `firmware/fixtures/regen.sh` when the
//! table content changes on purpose.
use lmc::core::table::fill;
use lmc::core::{Motor, Table, TableHeader, TableLayout};

mod generated {
    include!("../firmware/fixtures/paper_table.rs");
}

#[test]
fn committed_rust_export_is_the_core_table() {
    let table = Table::new(
        generated::TABLE_HEADER,
        &generated::TABLE_TMAX_NM,
        &generated::TABLE_ID_A,
    )
    .unwrap();
    let motor = Motor::paper();
    let layout = TableLayout::DEFAULT;
    let mut tmax = vec![0.0f32; layout.n_speed];
    let mut id = vec![0.0f32; layout.id_len()];
    let header = fill(&motor, layout, &mut tmax, &mut id).unwrap();
    assert_eq!(header, TableHeader::for_motor(&motor, layout));
    assert_eq!(*table.header(), header);
    let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(table.tmax_nm()), bits(&tmax));
    assert_eq!(bits(table.id_a()), bits(&id));
}
