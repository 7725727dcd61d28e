//! Fuzz target: `decode` of arbitrary bytes never panics, and whatever decodes re-encodes to
//! the same bytes. Run with `cargo +nightly fuzz run decode` from `fuzz/`.
#![no_main]

use libfuzzer_sys::fuzz_target;
use snet_core::protocol::{decode, encode};

fuzz_target!(|data: &[u8]| {
    if let Ok(msg) = decode(data) {
        let bytes = encode(&msg).expect("a decoded message encodes");
        assert_eq!(bytes, data);
    }
});
