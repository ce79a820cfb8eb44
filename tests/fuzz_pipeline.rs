//! The pipeline fuzz target's properties (`fuzz/src/pipeline.rs`: no panic, documented
//! refusals, nothing written outside the band, run and span targets alike, depth written
//! exactly where colour is) over seeded random inputs.

mod fuzz_seeded;
#[allow(dead_code)]
#[path = "../fuzz/src/input.rs"]
mod input;
#[allow(dead_code)]
#[path = "../fuzz/src/pipeline.rs"]
mod pipeline;

fn check(n: usize, seed: u64, run: fn(&[u8]) -> pipeline::Report) {
    let mut total = pipeline::Report::default();
    fuzz_seeded::run_all(seed, n, 1024, |data| total.add(&run(data)));
    eprintln!("{total:?}");
    // The cases must reach the code they check.
    assert!(total.cases_writing as usize > n / 25, "{total:?}");
    assert!(total.cases_depth_writing as usize > n / 50, "{total:?}");
    assert!(total.writing_by_format.iter().all(|&c| c > 0), "{total:?}");
    assert!(
        total.clipped > 0 && total.quadratic > 0 && total.refused > 0,
        "{total:?}"
    );
}

/// Matrices whose products stay within 64 bits, everything else over its whole domain.
#[test]
fn pipeline_properties_bounded_matrices() {
    check(120_000, 0x5EED_0002, pipeline::run_bounded);
}

/// Matrices with any entries: raw 16.16 bits over the whole `i32` range, composed.
#[test]
fn pipeline_properties_whole_domain() {
    check(120_000, 0x5EED_0001, pipeline::run);
}
