//! Exports: CSV for plotting and checking, Rust and C sources for firmware, and the
//! binary image (see [`lmc_core::image`]).
//!
//! Floats in the Rust and C sources are printed with the shortest decimal that reads
//! back to the same f32, so every export holds bit-for-bit the numbers the core looks up.
use lmc_core::table::PerTickTable as _;
use std::fmt::Write as _;

use lmc_core::{Table, TableHeader};
use lmc_io::owned::{FluxTableData, OwnedAnyTable, OwnedTables};

use crate::certificate::Certificate;
use crate::efficiency::MapPoint;
use crate::generate::GridPoint;
use crate::scan::ScanRow;
use lmc_core::ActiveConstraint;

fn csv_bytes(header: &[&str], rows: impl Iterator<Item = Vec<String>>) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    // Writing to a Vec cannot fail.
    w.write_record(header).expect("in-memory CSV");
    for r in rows {
        w.write_record(&r).expect("in-memory CSV");
    }
    w.into_inner().expect("in-memory CSV")
}

fn num(v: f64) -> String {
    if v.is_finite() {
        format!("{v}")
    } else {
        String::new()
    }
}

/// `table.csv`: one row per grid point, the exact operating point at the table's Vdc,
/// the stored table value and `vmax_v`, the effective voltage limit
/// `(1 − voltage_reserve)·modulation_limit·Vdc/√3` the point is held to.
pub fn table_csv(points: &[GridPoint], vmax_v: f64) -> Vec<u8> {
    let header = [
        "speed_rpm",
        "tau",
        "torque_nm",
        "id_a",
        "iq_a",
        "loss_w",
        "copper_w",
        "iron_w",
        "stray_w",
        "efficiency",
        "voltage_v",
        "current_a",
        "constraint",
        "derated",
        "table_id_a",
        "vmax_v",
    ];
    let rows = points.iter().map(|p| {
        let op = p.op;
        let shaft = p.torque_nm * p.speed_rpm * lmc_core::conventions::RPM_TO_RAD_S;
        let eff = if shaft > 0.0 {
            shaft / (shaft + op.loss.total_w)
        } else {
            0.0
        };
        vec![
            num(p.speed_rpm),
            num(p.tau),
            num(p.torque_nm),
            num(op.id_a),
            num(op.iq_a),
            num(op.loss.total_w),
            num(op.loss.copper_w),
            num(op.loss.iron_w),
            num(op.loss.stray_w),
            num(eff),
            num(op.voltage_v),
            num(op.current_a),
            op.constraint.name().to_string(),
            u8::from(op.derated).to_string(),
            num(f64::from(p.table_id_a)),
            num(vmax_v),
        ]
    });
    csv_bytes(&header, rows)
}

/// `crosscheck.csv`: the quartic method beside clarabel's certificate and/or the scan,
/// per point.
pub fn crosscheck_csv(
    points: &[GridPoint],
    kkt: Option<&[Certificate]>,
    scan: Option<&[ScanRow]>,
) -> Vec<u8> {
    let mut header = vec![
        "speed_rpm",
        "torque_nm",
        "id_a",
        "iq_a",
        "loss_w",
        "constraint",
    ];
    if kkt.is_some() {
        header.extend([
            "id_kkt_a",
            "iq_kkt_a",
            "loss_kkt_w",
            "lower_bound_w",
            "gap_rel",
            "d_current_a",
            "curvature_w_per_a2",
            "mu_current",
            "mu_voltage",
            "kkt_active",
            "kkt_status",
            "kkt_attempts",
            "kkt_verdict",
        ]);
    }
    if scan.is_some() {
        header.extend(["id_scan_a", "iq_scan_a", "loss_scan_w", "scan_verdict"]);
    }
    let rows = points.iter().enumerate().map(|(k, p)| {
        let op = p.op;
        let mut r = vec![
            num(p.speed_rpm),
            num(p.torque_nm),
            num(op.id_a),
            num(op.iq_a),
            num(op.loss.total_w),
            op.constraint.name().into(),
        ];
        if let Some(rows) = kkt {
            r.extend(certificate_columns(&rows[k]));
        }
        if let Some(rows) = scan {
            let s = &rows[k];
            r.extend([
                num(s.id_scan_a),
                num(s.iq_scan_a),
                num(s.loss_scan_w),
                s.verdict.name().into(),
            ]);
        }
        r
    });
    csv_bytes(&header, rows)
}

fn certificate_columns(c: &Certificate) -> [String; 13] {
    let active = ActiveConstraint::from_limits(c.kkt.voltage_active, c.kkt.current_active).name();
    [
        num(c.kkt.id_a),
        num(c.kkt.iq_a),
        num(c.kkt.loss_w),
        num(c.lower_bound_w),
        num(c.gap_rel()),
        num(c.current_diff_a()),
        num(c.curvature_w_per_a2),
        num(c.kkt.mu_current),
        num(c.kkt.mu_voltage),
        active.into(),
        c.kkt.status.name().into(),
        c.attempts.to_string(),
        c.verdict.name().into(),
    ]
}

/// `efficiency_map.csv` (paper Fig. 12); beyond the envelope the operating columns are
/// empty and `feasible` is 0. `s1_torque_nm` is the continuous (S1) envelope at the row's
/// speed ([`crate::ratings`]; 0 where even idling overheats) and `continuous` whether the
/// row's torque is within it.
pub fn efficiency_csv(map: &[MapPoint], ratings: &crate::ratings::Ratings) -> Vec<u8> {
    let header = [
        "speed_rpm",
        "torque_nm",
        "feasible",
        "id_a",
        "iq_a",
        "loss_w",
        "shaft_power_w",
        "efficiency",
        "mtpa_loss_w",
        "inverter_w",
        "drive_efficiency",
        "s1_torque_nm",
        "continuous",
    ];
    let rows = map.iter().map(|p| {
        let (id, iq, loss) = p.op.map_or((f64::NAN, f64::NAN, f64::NAN), |o| {
            (o.id_a, o.iq_a, o.loss.total_w)
        });
        let inverter = p.op.map_or(f64::NAN, |o| o.inverter_w);
        let s1 = ratings.s1_at(p.speed_rpm);
        vec![
            num(p.speed_rpm),
            num(p.torque_nm),
            u8::from(p.op.is_some()).to_string(),
            num(id),
            num(iq),
            num(loss),
            num(p.shaft_power_w()),
            num(p.efficiency().unwrap_or(f64::NAN)),
            num(p.mtpa_loss_w.unwrap_or(f64::NAN)),
            num(inverter),
            num(p.drive_efficiency().unwrap_or(f64::NAN)),
            num(s1),
            u8::from(p.op.is_some() && s1 > 0.0 && p.torque_nm <= s1).to_string(),
        ]
    });
    csv_bytes(&header, rows)
}

fn describe(name: &str, h: &TableHeader) -> String {
    let l = h.layout;
    format!(
        "motor `{name}`: {} speeds over 0..={} rpm x {} torques normalised to the envelope at {} V; {} bytes of f32",
        l.n_speed,
        h.limits.rpm_max,
        l.n_torque,
        h.limits.vdc,
        l.data_bytes()
    )
}

fn rust_floats(out: &mut String, values: &[f32]) {
    for (k, v) in values.iter().enumerate() {
        if k % 8 == 0 {
            out.push_str("\n   ");
        }
        let _ = write!(out, " {v:?},");
    }
    out.push('\n');
}

/// The firmware files of `tables` (one table of either kind, or a set over magnet
/// temperature): `table.bin`, `table.rs`, `table.h`, `table.c`.
pub fn table_files(name: &str, tables: &OwnedTables) -> Vec<(String, Vec<u8>)> {
    vec![
        ("table.bin".to_string(), tables.image()),
        (
            "table.rs".to_string(),
            rust_source(name, tables).into_bytes(),
        ),
        ("table.h".to_string(), c_header(name, tables).into_bytes()),
        ("table.c".to_string(), c_source(name, tables).into_bytes()),
    ]
}

/// `table.rs` of the tables (`include!` it in firmware): a table's arrays for its kind's
/// `new`, or a set's image for `TableSet::parse`.
pub fn rust_source(name: &str, tables: &OwnedTables) -> String {
    if tables.is_set() {
        return set_rust_source(name, tables);
    }
    match tables.table() {
        OwnedAnyTable::Constant(t) => constant_rust_source(name, t.table()),
        OwnedAnyTable::FluxMap(t) => flux_rust_source(name, t.data()),
    }
}

/// `table.h` of the tables, for C firmware.
pub fn c_header(name: &str, tables: &OwnedTables) -> String {
    if tables.is_set() {
        return set_c_header(name, tables);
    }
    match tables.table() {
        OwnedAnyTable::Constant(t) => constant_c_header(name, t.table()),
        OwnedAnyTable::FluxMap(t) => flux_c_header(name, t.data()),
    }
}

/// The lines of `table.h` that declare `table.c`'s image (`len` bytes).
fn image_declaration(len: usize) -> String {
    format!(
        "#include <stdint.h>\n/* The table.bin image, defined in table.c: lmc_table_from_image(storage, sizeof storage,\n * lmc_table_image, LMC_TABLE_IMAGE_BYTES, &table) (lmc.h). */\n#define LMC_TABLE_IMAGE_BYTES {len}\nextern const uint8_t lmc_table_image[LMC_TABLE_IMAGE_BYTES];\n\n"
    )
}

/// `table.c`: the `table.bin` image as `const uint8_t lmc_table_image[]`, 4-byte aligned
/// (the C library borrows it in place), for `lmc_table_from_image` of `lmc.h` (crate
/// `lmc-c`), e.g. in flash. Either kind; `table.h` declares it.
pub fn c_source(name: &str, tables: &OwnedTables) -> String {
    let kind = if tables.is_set() {
        "temperature-set"
    } else {
        tables.table().kind_name()
    };
    c_image_source(name, kind, &tables.image())
}

fn c_image_source(name: &str, kind: &str, image: &[u8]) -> String {
    let mut s = format!(
        "/* Generated by lmc-tablegen {} -- do not edit. The {kind} table of `{name}` as its table.bin\n * image ({} bytes), for lmc.h; table.h declares it. */\n#include <stdint.h>\n\n__attribute__((aligned(4))) const uint8_t lmc_table_image[{}] = {{",
        env!("CARGO_PKG_VERSION"),
        image.len(),
        image.len()
    );
    for (k, b) in image.iter().enumerate() {
        if k % 16 == 0 {
            s.push_str("\n   ");
        }
        let _ = write!(s, " 0x{b:02x},");
    }
    s.push_str("\n};\n");
    s
}

/// `table.h` of a table set: the slices' temperatures, the working buffer's size and the
/// declaration of `table.c`'s image.
fn set_c_header(name: &str, set: &OwnedTables) -> String {
    let slice_temps = set.magnet_temps_c().unwrap_or_default();
    let temps: Vec<String> = slice_temps.iter().map(|t| format!("{t:e}f")).collect();
    let mut s = format!(
        "/* Generated by lmc-tablegen {} -- do not edit. Table set of `{name}` over magnet temperature:\n * {} slices at {} degC (reference {} degC), each a complete {} table.\n * Usage (lmc.h): parse the set once at boot; blend its working table at boot and whenever the\n * magnet temperature estimate moves (slow: off the current-control tick); look up every tick.\n *   static _Alignas(LMC_TABLE_STORAGE_ALIGN) unsigned char set_mem[LMC_TABLE_STORAGE_BYTES];\n *   static _Alignas(LMC_TABLE_STORAGE_ALIGN) unsigned char table_mem[LMC_TABLE_STORAGE_BYTES];\n *   static float work[LMC_TABLE_SET_WORK_FLOATS];\n *   const lmc_set *set;\n *   const lmc_table *table;\n *   lmc_set_from_image(set_mem, sizeof set_mem, lmc_table_image, LMC_TABLE_IMAGE_BYTES, &set);\n *   lmc_table_from_set(table_mem, sizeof table_mem, work, LMC_TABLE_SET_WORK_FLOATS, set,\n *                      magnet_temp_c, &table);\n * End of usage; then lmc_lookup(table, torque_nm, speed_rpm, vdc) every tick. A set with a\n * winding axis (LMC_TABLE_SET_WINDING_TEMPS_C) blends at the winding temperature too:\n * lmc_table_from_set_winding(..., magnet_temp_c, winding_temp_c, &table). */\n#ifndef LMC_TABLE_SET_H\n#define LMC_TABLE_SET_H\n\n",
        env!("CARGO_PKG_VERSION"),
        set.slices().len(),
        slice_temps
            .iter()
            .map(|t| t.to_string())
            .collect::<Vec<_>>()
            .join(", "),
        set.reference_temp_c(),
        set.slices()[0].kind_name()
    );
    let _ = writeln!(s, "#define LMC_TABLE_SET_SLICES {}", set.slices().len());
    if let Some(w) = set.winding_temps_c() {
        let w: Vec<String> = w.iter().map(|t| format!("{t:e}f")).collect();
        let _ = writeln!(
            s,
            "#define LMC_TABLE_SET_WINDING_TEMPS_C {{ {} }}",
            w.join(", ")
        );
    }
    let _ = writeln!(
        s,
        "#define LMC_TABLE_SET_TEMPS_C {{ {} }}",
        temps.join(", ")
    );
    let _ = writeln!(
        s,
        "#define LMC_TABLE_SET_REFERENCE_C ({:e}f)",
        set.reference_temp_c()
    );
    let _ = writeln!(
        s,
        "/* float work[LMC_TABLE_SET_WORK_FLOATS]: the working table's values (RAM). */\n#define LMC_TABLE_SET_WORK_FLOATS {}\n",
        set.slices()[0].data_bytes() / 4
    );
    s.push_str(&image_declaration(set.image().len()));
    s + "#endif\n"
}

/// `table.rs` of a table set: the image as an aligned `static`, for
/// `lmc_core::image::TableSet::parse` and `blend`.
fn set_rust_source(name: &str, set: &OwnedTables) -> String {
    let image = set.image();
    let mut s = format!(
        "// Generated by lmc-tablegen {} — do not edit. Table set of `{name}` over magnet temperature ({:?} °C).\n// Use: let set = lmc_core::image::TableSet::parse(&TABLE_SET_IMAGE.0)?;\n//      let table = set.blend(magnet_temp_c, &mut WORK)?;   // WORK: [f32; TABLE_SET_WORK_LEN], off the tick\n\n",
        env!("CARGO_PKG_VERSION"),
        set.magnet_temps_c().unwrap_or_default()
    );
    s += "/// 4-byte alignment, so the blend reads the slices' floats in place.\n#[repr(C, align(4))]\npub struct Aligned<T: ?Sized>(pub T);\n\n";
    s += &format!(
        "/// Values of the working table `TableSet::blend` fills.\npub const TABLE_SET_WORK_LEN: usize = {};\n\n",
        set.slices()[0].data_bytes() / 4
    );
    s += &format!(
        "/// The set image (`table.bin`).\npub static TABLE_SET_IMAGE: Aligned<[u8; {}]> = Aligned([",
        image.len()
    );
    for (k, b) in image.iter().enumerate() {
        if k % 16 == 0 {
            s += "\n   ";
        }
        s += &format!(" 0x{b:02x},");
    }
    s + "\n]);\n"
}

/// The Rust literal of `limits` (a `lmc_core::table::TickLimits`), indented for a header.
fn limits_literal(l: &lmc_core::table::TickLimits) -> String {
    format!(
        "lmc_core::table::TickLimits {{\n        torque_const: {:?},\n        i_max: {:?},\n        vdc: {:?},\n        rpm_max: {:?},\n        rad_s_per_rpm: {:?},\n        modulation_limit: {:?},\n        voltage_reserve: {:?},\n    }}",
        l.torque_const,
        l.i_max,
        l.vdc,
        l.rpm_max,
        l.rad_s_per_rpm,
        l.modulation_limit,
        l.voltage_reserve
    )
}

/// `table.rs` of a constant-parameter table: `TABLE_HEADER`, `TABLE_TMAX_NM` and
/// `TABLE_ID_A` for [`lmc_core::Table::new`].
fn constant_rust_source(name: &str, t: &Table<'_>) -> String {
    let h: &TableHeader = t.header();
    let l = h.layout;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "// Generated by lmc-tablegen {} — do not edit.",
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(s, "// {}", describe(name, h));
    s.push_str("// Use: include!(\"table.rs\"); let table = lmc_core::Table::new(TABLE_HEADER, &TABLE_TMAX_NM, &TABLE_ID_A)?;\n\n");
    s.push_str("/// Lookup constants of the table.\n");
    let _ = writeln!(
        s,
        "pub const TABLE_HEADER: lmc_core::TableHeader = lmc_core::TableHeader {{\n    limits: {},\n    psi_m: {:?},\n    ld: {:?},\n    lq: {:?},\n    layout: lmc_core::TableLayout {{ n_speed: {}, n_torque: {} }},\n}};",
        limits_literal(&h.limits),
        h.psi_m,
        h.ld,
        h.lq,
        l.n_speed,
        l.n_torque
    );
    let _ = write!(
        s,
        "\n/// Maximum torque (N·m) at each speed node.\npub static TABLE_TMAX_NM: [f32; {}] = [",
        l.n_speed
    );
    rust_floats(&mut s, t.tmax_nm());
    s.push_str("];\n");
    let _ = write!(
        s,
        "\n/// Interior-optimum d current (A) at each node, row-major by speed.\npub static TABLE_ID_A: [f32; {}] = [",
        l.id_len()
    );
    rust_floats(&mut s, t.id_a());
    s.push_str("];\n");
    s
}

fn c_floats(out: &mut String, values: &[f32]) {
    for (k, v) in values.iter().enumerate() {
        if k % 8 == 0 {
            out.push_str("\n   ");
        }
        let _ = write!(out, " {v:e}f,");
    }
    out.push('\n');
}

/// `table.h` of a constant-parameter table (`static const float` arrays and `#define`s).
fn constant_c_header(name: &str, t: &Table<'_>) -> String {
    let h = t.header();
    let m = h.machine();
    let l = h.layout;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "/* Generated by lmc-tablegen {} -- do not edit.",
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(s, " * {}", describe(name, h));
    s.push_str(" * Layout and lookup: see lmc_core::table (the Rust crate is the reference implementation). */\n");
    s.push_str("#ifndef LMC_TABLE_H\n#define LMC_TABLE_H\n\n");
    let defs: [(&str, f32, &str); 10] = [
        ("LMC_TORQUE_CONST", m.torque_const, "3p/4"),
        ("LMC_PSI_M_WB", m.psi_m, "magnet flux linkage"),
        ("LMC_LD_H", m.ld, "d-axis inductance"),
        ("LMC_LQ_H", m.lq, "q-axis inductance"),
        ("LMC_I_MAX_A", m.i_max, "peak current limit"),
        ("LMC_VDC_V", h.limits.vdc, "DC-link voltage of the table"),
        ("LMC_RPM_MAX", h.limits.rpm_max, "top of the speed axis"),
        (
            "LMC_RAD_S_PER_RPM",
            h.limits.rad_s_per_rpm,
            "electrical rad/s per mechanical rpm",
        ),
        (
            "LMC_MODULATION_LIMIT",
            h.limits.modulation_limit,
            "Vmax = m Vdc/sqrt(3)",
        ),
        (
            "LMC_VOLTAGE_RESERVE",
            h.limits.voltage_reserve,
            "share of Vmax left to the current controller",
        ),
    ];
    for (k, v, what) in defs {
        let _ = writeln!(s, "#define {k} ({v:e}f) /* {what} */");
    }
    let _ = writeln!(
        s,
        "#define LMC_N_SPEED {}\n#define LMC_N_TORQUE {}\n",
        l.n_speed, l.n_torque
    );
    s.push_str("/* lmc_constant_header h = LMC_CONSTANT_HEADER_INIT; for lmc_table_from_constant_arrays (lmc.h). */\n");
    s.push_str("#define LMC_CONSTANT_HEADER_INIT { LMC_TORQUE_CONST, LMC_PSI_M_WB, LMC_LD_H, LMC_LQ_H, LMC_I_MAX_A, LMC_VDC_V, LMC_RPM_MAX, LMC_RAD_S_PER_RPM, LMC_MODULATION_LIMIT, LMC_VOLTAGE_RESERVE, LMC_N_SPEED, LMC_N_TORQUE }\n\n");
    s.push_str(&image_declaration(lmc_core::image::image_len(l)));
    s.push_str("/* Maximum torque (N m) at each speed node. */\nstatic const float lmc_tmax_nm[LMC_N_SPEED] = {");
    c_floats(&mut s, t.tmax_nm());
    s.push_str("};\n\n/* Interior-optimum d current (A) at each node, row-major by speed. */\nstatic const float lmc_id_a[LMC_N_SPEED * LMC_N_TORQUE] = {");
    c_floats(&mut s, t.id_a());
    s.push_str("};\n\n#endif /* LMC_TABLE_H */\n");
    s
}

/// `table.rs`: `FLUX_TABLE_HEADER`, the `FLUX_*` arrays and `FLUX_ARRAYS` for
/// `lmc_core::table::fluxmap::FluxTable::new` (and, for a map whose halves differ, the same
/// with `FLUX_LOWER_` for `with_lower_half`); floats as the shortest decimal that reads back
/// to the same f32.
fn flux_rust_source(name: &str, d: &FluxTableData) -> String {
    let halves = if d.lower.is_some() { 2 } else { 1 };
    let use_line = match d.lower {
        Some(_) => {
            "let t = lmc_core::table::fluxmap::FluxTable::new(FLUX_TABLE_HEADER, FLUX_ARRAYS)?.with_lower_half(FLUX_LOWER_TABLE_HEADER, FLUX_LOWER_ARRAYS)?;"
        }
        None => {
            "let t = lmc_core::table::fluxmap::FluxTable::new(FLUX_TABLE_HEADER, FLUX_ARRAYS)?;"
        }
    };
    let mut s = format!(
        "// Generated by lmc-tablegen {} — do not edit. Flux-map table of `{name}`, {} bytes of f32.\n// Use: {use_line}\n\n",
        env!("CARGO_PKG_VERSION"),
        halves * d.header.layout.data_bytes()
    );
    s += &flux_rust_half("FLUX", &d.header, &d.arrays);
    if let Some(l) = &d.lower {
        s += "\n// The iq < 0 half: the table of the map reflected in iq.\n";
        s += &flux_rust_half("FLUX_LOWER", &l.header, &l.arrays);
    }
    s
}

/// One half's header, arrays and array list in `table.rs`, named with `prefix`.
fn flux_rust_half(
    prefix: &str,
    h: &lmc_core::table::fluxmap::FluxTableHeader,
    arrays: &[Vec<f32>; lmc_core::table::fluxmap::N_ARRAYS],
) -> String {
    let l = h.layout;
    let mut s = format!(
        "pub const {prefix}_TABLE_HEADER: lmc_core::table::fluxmap::FluxTableHeader = lmc_core::table::fluxmap::FluxTableHeader {{\n    limits: {},\n    eq_speed_max: {:?},\n    flux_margin: {:?},\n    layout: lmc_core::table::fluxmap::FluxTableLayout {{ n_speed: {}, n_torque: {}, n_eq: {}, n_fd: {}, n_fq: {} }},\n}};\n",
        limits_literal(&h.limits),
        h.eq_speed_max,
        h.flux_margin,
        l.n_speed,
        l.n_torque,
        l.n_eq,
        l.n_fd,
        l.n_fq
    );
    let names = lmc_core::table::fluxmap::ARRAY_NAMES.map(str::to_uppercase);
    s += &format!(
        "\n/// The arrays in the order `FluxTable::new` takes them.\npub static {prefix}_ARRAYS: [&[f32]; {}] = [{}];\n",
        names.len(),
        names
            .iter()
            .map(|n| format!("&{prefix}_{n}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    for (name, a) in names.iter().zip(arrays.iter()) {
        s += &format!("\npub static {prefix}_{name}: [f32; {}] = [", a.len());
        for (k, v) in a.iter().enumerate() {
            if k % 8 == 0 {
                s += "\n   ";
            }
            s += &format!(" {v:?},");
        }
        s += "\n];\n";
    }
    s
}

/// `table.h`: the same for C (`#define`s and `static const float` arrays).
fn flux_c_header(name: &str, d: &FluxTableData) -> String {
    let h = &d.header;
    let l = h.layout;
    let mut s = format!(
        "/* Generated by lmc-tablegen {} — do not edit. Flux-map table of `{name}`. */\n#ifndef LMC_FLUX_TABLE_H\n#define LMC_FLUX_TABLE_H\n",
        env!("CARGO_PKG_VERSION")
    );
    for (k, v) in [
        ("N_SPEED", l.n_speed),
        ("N_TORQUE", l.n_torque),
        ("N_EQ", l.n_eq),
        ("N_FD", l.n_fd),
        ("N_FQ", l.n_fq),
    ] {
        s += &format!("#define LMC_FLUX_{k} {v}\n");
    }
    for (k, v) in [
        ("TORQUE_CONST", h.limits.torque_const),
        ("I_MAX_A", h.limits.i_max),
        ("VDC_V", h.limits.vdc),
        ("RPM_MAX", h.limits.rpm_max),
        ("EQ_SPEED_MAX_RPM", h.eq_speed_max),
        ("RAD_S_PER_RPM", h.limits.rad_s_per_rpm),
        ("MODULATION_LIMIT", h.limits.modulation_limit),
        ("VOLTAGE_RESERVE", h.limits.voltage_reserve),
        ("FLUX_MARGIN", h.flux_margin),
    ] {
        s += &format!("#define LMC_FLUX_{k} {v:e}f\n");
    }
    let halves: Vec<(&str, &[Vec<f32>; lmc_core::table::fluxmap::N_ARRAYS])> =
        core::iter::once(("lmc_flux_", &d.arrays))
            .chain(d.lower.as_ref().map(|l| ("lmc_flux_lower_", &l.arrays)))
            .collect();
    s += &format!(
        "/* lmc_flux_header h = LMC_FLUX_HEADER_INIT; const float *a[LMC_FLUX_N_ARRAYS] =\n * LMC_FLUX_ARRAYS_INIT; size_t n[LMC_FLUX_N_ARRAYS] = LMC_FLUX_LENGTHS_INIT; for\n * lmc_table_from_flux_arrays (lmc.h){}. */\n#define LMC_FLUX_N_ARRAYS {}\n",
        if halves.len() == 2 {
            "; the iq >= 0 half's arrays, then the iq < 0 half's (lmc_flux_lower_*)"
        } else {
            ""
        },
        halves.len() * lmc_core::table::fluxmap::N_ARRAYS
    );
    s += "#define LMC_FLUX_HEADER_INIT { LMC_FLUX_TORQUE_CONST, LMC_FLUX_I_MAX_A, LMC_FLUX_VDC_V, LMC_FLUX_RPM_MAX, LMC_FLUX_EQ_SPEED_MAX_RPM, LMC_FLUX_RAD_S_PER_RPM, LMC_FLUX_MODULATION_LIMIT, LMC_FLUX_VOLTAGE_RESERVE, LMC_FLUX_FLUX_MARGIN, LMC_FLUX_N_SPEED, LMC_FLUX_N_TORQUE, LMC_FLUX_N_EQ, LMC_FLUX_N_FD, LMC_FLUX_N_FQ }\n";
    let names = lmc_core::table::fluxmap::ARRAY_NAMES;
    let all = |f: &dyn Fn(&str, &str, &Vec<f32>) -> String| {
        halves
            .iter()
            .flat_map(|(prefix, arrays)| {
                names
                    .iter()
                    .zip(arrays.iter())
                    .map(|(n, a)| f(prefix, n, a))
            })
            .collect::<Vec<_>>()
    };
    s += &format!(
        "#define LMC_FLUX_ARRAYS_INIT {{ {} }}\n#define LMC_FLUX_LENGTHS_INIT {{ {} }}\n",
        all(&|p, n, _| format!("{p}{n}")).join(", "),
        all(&|_, _, a| a.len().to_string()).join(", ")
    );
    let image_len = lmc_core::image::flux_image_len(l) + (halves.len() - 1) * l.data_bytes();
    s += &image_declaration(image_len);
    for array in all(&|p, n, a| {
        let mut c = format!("static const float {p}{n}[{}] = {{", a.len());
        for (k, v) in a.iter().enumerate() {
            if k % 8 == 0 {
                c += "\n   ";
            }
            c += &format!(" {v:e}f,");
        }
        c + "\n};\n"
    }) {
        s += &array;
    }
    s + "#endif\n"
}
