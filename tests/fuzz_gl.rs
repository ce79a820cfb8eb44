//! The `gl::Context` fuzz target's properties (`fuzz/src/gl_calls.rs`: no panic, every result
//! as OpenGL's error rules say, the matrix stacks and triangle counts followed, nothing
//! written outside the band, depth written exactly where colour is) over seeded random call
//! sequences.

mod fuzz_seeded;
#[allow(dead_code)]
#[path = "../fuzz/src/gl_calls.rs"]
mod gl_calls;
#[allow(dead_code)]
#[path = "../fuzz/src/input.rs"]
mod input;
#[allow(dead_code)]
#[path = "../fuzz/src/pipeline.rs"]
mod pipeline;

fn check(n: usize, seed: u64, run: fn(&[u8]) -> gl_calls::Report) {
    let mut total = gl_calls::Report::default();
    fuzz_seeded::run_all(seed, n, 2048, |data| total.add(&run(data)));
    eprintln!("{total:?}");
    assert!(total.cases_writing as usize > n / 20, "{total:?}");
    assert!(total.cases_depth_writing > 0, "{total:?}");
    assert!(
        total.stack_errors > 0 && total.errors < total.calls / 2,
        "{total:?}"
    );
}

/// Matrix calls whose products stay within 64 bits (rotations, small translations and
/// scalings, the camera loaded), every other call and value over its whole domain.
#[test]
fn gl_call_sequences_bounded_matrices() {
    check(40_000, 0x5EED_0062, gl_calls::run_bounded);
}

/// Every call with any arguments.
#[test]
fn gl_call_sequences_whole_domain() {
    check(40_000, 0x5EED_0061, gl_calls::run);
}
