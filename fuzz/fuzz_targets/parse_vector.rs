//! The CLI's vector parser on arbitrary text: an error or finite numbers, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok(v) = rpr_cli::vector::parse_vector("q", text, None, "fuzz") {
        assert!(!v.is_empty() && v.iter().all(|x| x.is_finite()), "{text:?} -> {v:?}");
    }
    let _ = rpr_cli::vector::parse_vector("q", text, Some(3), "fuzz");
    let _ = rpr_dh::parse_angle(text);
});
