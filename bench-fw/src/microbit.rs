//! The 16 KiB firmware: S1 in 30 bands of 8 rows from a prepared frame, for QEMU's `microbit`
//! machine (nRF51, Cortex-M0, 256 KiB flash, 16 KiB RAM). Build with `--features microbit`
//! (its memory map, `memory-microbit.x`) for thumbv6m-none-eabi; `run.sh` does.
//!
//! It runs [`Scene::S1Band8NoDepth`]: a 240 × 8 colour band (3 840 bytes), S1's vertices in
//! the 10-byte `GouraudVertexNoDepth` (4 820), the bins ([`microshade_bench::S1_BIN_ENTRIES`])
//! and the triangles carried across band boundaries ([`microshade_bench::S1_ACTIVE`]). With
//! the depth band (3 840 bytes more) and the 14-byte `GouraudVertex` (1 928 more) S1 in 8-row
//! bands does not fit 16 KiB ([`Scene::S1Band8`] runs on mps2; its figures are in the
//! results). The firmware fails if its stack reaches the statics.
#![cfg_attr(target_os = "none", no_std)]
#![cfg_attr(target_os = "none", no_main)]

#[cfg(target_os = "none")]
mod fw;

#[cfg(target_os = "none")]
use microshade_bench::{run, BenchError, Buffers, Clock, Measure, Scene};

/// The scene this firmware renders.
#[cfg(target_os = "none")]
const SCENE: Scene = Scene::S1Band8NoDepth;

/// Colour and depth values: one band of [`SCENE`].
#[cfg(target_os = "none")]
const COLOR_PIXELS: usize = microshade_bench::SMALL_BAND_PIXELS;

/// No depth band.
#[cfg(target_os = "none")]
const DEPTH_PIXELS: usize = 0;

/// No general vertex cache: the prepared frame has its own.
#[cfg(target_os = "none")]
const CACHE_VERTICES: usize = 0;

/// No depth-band vertex cache.
#[cfg(target_os = "none")]
const FRAME_VERTICES: usize = 0;

/// S1's vertices without depth.
#[cfg(target_os = "none")]
const FRAME_VERTICES_NODEPTH: usize = microshade_bench::VERTICES;

/// S1's bins for 8-row bands.
#[cfg(target_os = "none")]
const BIN_ENTRIES: usize = microshade_bench::S1_BIN_ENTRIES;

/// S1's most active triangles in 8-row bands.
#[cfg(target_os = "none")]
const ACTIVE_SLOTS: usize = microshade_bench::S1_ACTIVE;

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
