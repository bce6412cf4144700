//! The motor TOML parser with arbitrary text: a motor or an error, never a panic.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        if let Ok(m) = lmc_io::parse_motor(text, std::path::Path::new("fuzz.toml")) {
            assert!(m.motor.params().ld > 0.0 && m.motor.params().ld <= m.motor.params().lq);
        }
    }
});
