//! The 16 KiB firmware: a banded scene with band-sized colour and depth buffers, for QEMU's `microbit` machine (nRF51, Cortex-M0, 256 KiB flash, 16 KiB RAM). Build
//! with `--features microbit` (its memory map, `memory-microbit.x`) for thumbv6m-none-eabi;
//! `run.sh` does.
//!
//! Today it runs [`Scene::CoarseBand4`] (S1's scene with a 12 × 6 sphere in 4-row bands): the
//! 32 × 16 sphere's vertex cache (44 bytes per vertex, 21 KiB) does not fit, and with 8-row
//! bands (7.5 KiB of band buffers) the 7 KiB of peak stack did not either. When the pipeline's
//! per-vertex data and stack are compact enough, set [`SCENE`] to [`Scene::S1Band8`],
//! [`COLOR_PIXELS`] to [`microshade_bench::SMALL_BAND_PIXELS`] and [`CACHE_VERTICES`] to
//! [`microshade_bench::VERTICES`]: the host already renders that scene for the checksum, and
//! the firmware fails if its stack reaches the statics.
#![cfg_attr(target_os = "none", no_std)]
#![cfg_attr(target_os = "none", no_main)]

#[cfg(target_os = "none")]
mod fw;

#[cfg(target_os = "none")]
use microshade_bench::{run, BenchError, Buffers, Clock, Measure, Scene};

/// The scene this firmware renders.
#[cfg(target_os = "none")]
const SCENE: Scene = Scene::CoarseBand4;

/// Colour and depth values: one band of [`SCENE`].
#[cfg(target_os = "none")]
const COLOR_PIXELS: usize = microshade_bench::TINY_BAND_PIXELS;

/// Vertex cache entries: the coarse sphere's.
#[cfg(target_os = "none")]
const CACHE_VERTICES: usize = microshade_bench::COARSE_VERTICES;

/// This binary's one scene.
#[cfg(target_os = "none")]
const SUITE: [&str; 1] = [SCENE.name()];

/// Runs [`SCENE`].
#[cfg(target_os = "none")]
fn run_scene<C: Clock>(
    _: usize,
    buf: &mut Buffers<'_>,
    clock: &mut C,
) -> Result<Measure, BenchError> {
    run(SCENE, buf, clock)
}

#[cfg(not(target_os = "none"))]
fn main() {
    eprintln!(
        "bench-fw-microbit is firmware: build it with --release --features microbit --target \
         thumbv6m-none-eabi and run it on qemu-system-arm -M microbit (run.sh)"
    );
    std::process::exit(2);
}
