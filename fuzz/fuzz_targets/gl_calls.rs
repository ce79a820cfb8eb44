//! See `microshade_fuzz::gl_calls`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    microshade_fuzz::gl_calls::run(data);
});
