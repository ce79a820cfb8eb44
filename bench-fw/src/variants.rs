//! The variants firmware: renders every configuration variant of `microshade_bench`
//! ([`microshade_bench::VARIANTS`]: S1, S2 and S3 with another power-table size, other
//! subpixel bits or perspective-correct interpolation) once under QEMU, like the benchmark
//! firmware (`main.rs`) does the normative scenes, and prints the same lines. It is a binary
//! of its own so that the normative firmware's code (and so its counts and sizes) does not
//! carry the extra instantiations of the library.
//!
//! Build with `--release --target` one of `thumbv6m-none-eabi` (run on `mps2-an385`),
//! `thumbv7em-none-eabihf` (`mps2-an386`) or `riscv32imc-unknown-none-elf` (`virt`); see
//! `run.sh`. On the host this binary only explains that.
#![cfg_attr(target_os = "none", no_std)]
#![cfg_attr(target_os = "none", no_main)]

#[cfg(target_os = "none")]
mod fw;

#[cfg(target_os = "none")]
use microshade_bench::{run_variant, BenchError, Buffers, Clock, Measure, VARIANTS};

/// Vertex cache entries: enough for every variant's mesh.
#[cfg(target_os = "none")]
/// Colour and depth values: a whole frame.
const COLOR_PIXELS: usize = microshade_bench::PIXELS;

#[cfg(target_os = "none")]
const CACHE_VERTICES: usize = microshade_bench::MAX_VERTICES;

/// No prepared frame in this binary.
#[cfg(target_os = "none")]
const FRAME_VERTICES: usize = 0;
#[cfg(target_os = "none")]
const FRAME_VERTICES_NODEPTH: usize = 0;
#[cfg(target_os = "none")]
const BIN_ENTRIES: usize = 0;
#[cfg(target_os = "none")]
const ACTIVE_SLOTS: usize = 0;

/// Depth values: as many as colour values.
#[cfg(target_os = "none")]
const DEPTH_PIXELS: usize = COLOR_PIXELS;

/// This binary's scenes: [`VARIANTS`].
#[cfg(target_os = "none")]
const SUITE: [&str; VARIANTS.len()] = {
    let mut names = [""; VARIANTS.len()];
    let mut i = 0;
    while i < names.len() {
        names[i] = VARIANTS[i].name;
        i += 1;
    }
    names
};

/// Runs variant `i` of [`SUITE`].
#[cfg(target_os = "none")]
fn run_scene<C: Clock>(
    i: usize,
    buf: &mut Buffers<'_>,
    clock: &mut C,
) -> Result<Measure, BenchError> {
    run_variant(&VARIANTS[i], buf, clock)
}

#[cfg(not(target_os = "none"))]
fn main() {
    eprintln!(
        "bench-fw-variants is firmware: build it with --release --target thumbv6m-none-eabi, \
         thumbv7em-none-eabihf or riscv32imc-unknown-none-elf and run it under QEMU (run.sh); \
         the host renderer is the microshade-bench-host package"
    );
    std::process::exit(2);
}
