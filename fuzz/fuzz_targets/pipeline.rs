//! See `microshade_fuzz::pipeline`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    microshade_fuzz::pipeline::run(data);
});
