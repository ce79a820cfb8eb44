//! The benchmark firmware: renders every scene of `microshade_bench` once under QEMU, timing the
//! stages with the instruction counter, and prints one line per scene over semihosting.
//!
//! Build with `--release --target` one of `thumbv6m-none-eabi` (run on `mps2-an385`),
//! `thumbv7em-none-eabihf` (`mps2-an386`) or `riscv32imc-unknown-none-elf` (`virt`); see
//! `run.sh`. On the host this binary only explains that.
#![cfg_attr(target_os = "none", no_std)]
#![cfg_attr(target_os = "none", no_main)]

#[cfg(target_os = "none")]
mod fw;

#[cfg(target_os = "none")]
use microshade_bench::{run, BenchError, Buffers, Clock, Measure, Scene};

/// Vertex cache entries: the sphere's.
#[cfg(target_os = "none")]
/// Colour and depth values: a whole frame.
const COLOR_PIXELS: usize = microshade_bench::PIXELS;

#[cfg(target_os = "none")]
const CACHE_VERTICES: usize = microshade_bench::VERTICES;

/// The prepared frames' vertex caches: the sphere's.
#[cfg(target_os = "none")]
const FRAME_VERTICES: usize = microshade_bench::VERTICES;
#[cfg(target_os = "none")]
const FRAME_VERTICES_NODEPTH: usize = microshade_bench::VERTICES;

/// Bins: S1 in 8-row bands (more than 4 bands of 60 rows need).
#[cfg(target_os = "none")]
const BIN_ENTRIES: usize = microshade_bench::S1_BIN_ENTRIES;

/// Active triangles: S1's most in 8-row bands.
#[cfg(target_os = "none")]
const ACTIVE_SLOTS: usize = microshade_bench::S1_ACTIVE_SLOTS;

/// Depth values: as many as colour values.
#[cfg(target_os = "none")]
const DEPTH_PIXELS: usize = COLOR_PIXELS;

/// This binary's scenes: the normative ones, [`Scene::ALL`].
#[cfg(target_os = "none")]
const SUITE: [&str; Scene::ALL.len()] = {
    let mut names = [""; Scene::ALL.len()];
    let mut i = 0;
    while i < names.len() {
        names[i] = Scene::ALL[i].name();
        i += 1;
    }
    names
};

/// Runs scene `i` of [`SUITE`].
#[cfg(target_os = "none")]
fn run_scene<C: Clock>(
    i: usize,
    buf: &mut Buffers<'_>,
    clock: &mut C,
) -> Result<Measure, BenchError> {
    run(Scene::ALL[i], buf, clock)
}

#[cfg(not(target_os = "none"))]
fn main() {
    eprintln!(
        "bench-fw is firmware: build it with --release --target thumbv6m-none-eabi, \
         thumbv7em-none-eabihf or riscv32imc-unknown-none-elf and run it under QEMU (run.sh); \
         the host renderer is the microshade-bench-host package"
    );
    std::process::exit(2);
}
