//! The 16 KiB firmware, for QEMU's `microbit` machine (nRF51, Cortex-M0, 256 KiB flash,
//! 16 KiB RAM). Build with `--features microbit` (its memory map, `memory-microbit.x`) for
//! thumbv6m-none-eabi; `run.sh` does.
//!
//! It runs [`Scene::CoarseBand4`] (S1's scene with a 12 × 6 sphere in 4-row bands). S1 itself
//! in 8-row bands from a prepared frame does not fit yet: without depth ([`Scene::S1Band8NoDepth`])
//! it needs a 240 × 8 colour band (3 840 bytes), S1's vertices in the 10-byte
//! `GouraudVertexNoDepth` (4 820), the bins ([`microshade_bench::S1_BIN_ENTRIES`], 650) and
//! the triangles carried across band boundaries ([`microshade_bench::S1_ACTIVE`] × 132 = 3 432):
//! 12 756 bytes static, plus 5.6 KB of peak stack (measured on mps2), about 18.4 KB; with the
//! depth band and the 14-byte `GouraudVertex` about 24 KB. Both run on mps2 (their figures are
//! in the results). To try S1 here, set [`SCENE`] to `Scene::S1Band8NoDepth`,
//! [`COLOR_PIXELS`] to `SMALL_BAND_PIXELS`, [`DEPTH_PIXELS`] and [`CACHE_VERTICES`] to 0,
//! `FRAME_VERTICES_NODEPTH` to `VERTICES`, `BIN_ENTRIES` to `S1_BIN_ENTRIES` and
//! `ACTIVE_SLOTS` to `S1_ACTIVE`. The firmware fails if its stack reaches the statics.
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
