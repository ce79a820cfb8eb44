//! The 16 KiB firmware, for QEMU's `microbit` machine (nRF51, Cortex-M0, 256 KiB flash,
//! 16 KiB RAM). Build with `--features microbit` (its memory map, `memory-microbit.x`) for
//! thumbv6m-none-eabi; `run.sh` does.
//!
//! It runs S1 in 30 bands of 8 rows without a depth buffer ([`Scene::S1Band8NoDepth`]: S1's
//! sphere is closed and convex and drawn with back-face culling, so the depth test decides
//! nothing) through `run_fixed`, a renderer of fixed configuration (Gouraud, screen-linear,
//! no depth, directional lights), each band sent to the checksum as a display driver would
//! receive it; the checksum must be S1's. Its RAM, all static but the stack: a 240 × 8 colour
//! band (3 840 bytes), S1's 482 vertices in the 10-byte `GouraudVertexNoDepth` (4 820), the
//! bins ([`microshade_bench::S1_BIN_ENTRIES`] × 2 = 650) and the band walker's entries
//! ([`microshade_bench::S1_ACTIVE_SLOTS`] × 104 = 3 120: the measured bound
//! [`microshade_bench::S1_ACTIVE`] and a margin of four); the `Lighting` and the renderer
//! are on the stack (`run_prepared` in `src/lib.rs`). The firmware fails if its stack reaches
//! the statics, and `run.sh --check` if statics and peak stack exceed 16 KiB.
#![cfg_attr(target_os = "none", no_std)]
#![cfg_attr(target_os = "none", no_main)]

#[cfg(target_os = "none")]
mod fw;

#[cfg(target_os = "none")]
use microshade_bench::{run_fixed, BenchError, Buffers, Clock, Measure, Scene};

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
const ACTIVE_SLOTS: usize = microshade_bench::S1_ACTIVE_SLOTS;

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
    run_fixed(SCENE, buf, clock)
}

#[cfg(not(target_os = "none"))]
fn main() {
    eprintln!(
        "bench-fw-microbit is firmware: build it with --release --features microbit --target \
         thumbv6m-none-eabi and run it on qemu-system-arm -M microbit (run.sh)"
    );
    std::process::exit(2);
}
