//! Every crate's `lib.rs` names each of its modules in its module table (the `//! |` rows of
//! its docs), so the table a reader starts from lists the whole crate.
use std::path::Path;

/// The modules `lib.rs` of `krate` declares that its module table does not name.
fn unlisted_modules(krate: &str) -> Vec<String> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("crates")
        .join(krate)
        .join("src/lib.rs");
    let src = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let table: String = src
        .lines()
        .filter(|l| l.starts_with("//! |"))
        .collect::<Vec<_>>()
        .join("\n");
    src.lines()
        .filter_map(|l| {
            let l = l
                .trim_start_matches("pub ")
                .trim_start_matches("pub(crate) ");
            l.strip_prefix("mod ")?
                .strip_suffix(';')
                .map(str::to_string)
        })
        .filter(|m| !table.contains(&format!("[`{m}`]")) && !table.contains(&format!("`{m}`")))
        .collect()
}

macro_rules! module_table_tests {
    ($($test:ident => $krate:literal),* $(,)?) => {$(
        #[test]
        fn $test() {
            assert_eq!(unlisted_modules($krate), Vec::<String>::new(), "{}: modules missing from lib.rs's module table", $krate);
        }
    )*};
}

module_table_tests! {
    lmc_core_lists_every_module => "lmc-core",
    lmc_io_lists_every_module => "lmc-io",
    lmc_tablegen_lists_every_module => "lmc-tablegen",
    lmc_sim_lists_every_module => "lmc-sim",
    lmc_py_lists_every_module => "lmc-py",
    lmc_c_lists_every_module => "lmc-c",
    lmc_testkit_lists_every_module => "lmc-testkit",
}
