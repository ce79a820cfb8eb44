//! See `microshade_fuzz::parsers`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    microshade_fuzz::parsers::scene(data);
});
