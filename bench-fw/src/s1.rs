//! The S1-only firmware: renders S1 (whole frame) and nothing else, so that its code is what
//! an S1 firmware links: the size configurations (`size.py`) are built from it.
//!
//! Build with `--release --target thumbv6m-none-eabi` (run on `mps2-an385`), or one of the
//! other targets of `run.sh`. On the host this binary only explains that.
#![cfg_attr(target_os = "none", no_std)]
#![cfg_attr(target_os = "none", no_main)]

#[cfg(target_os = "none")]
mod fw;

#[cfg(target_os = "none")]
use microshade_bench::{run, BenchError, Buffers, Clock, Measure, Scene};

/// Colour and depth values: a whole frame.
#[cfg(target_os = "none")]
const COLOR_PIXELS: usize = microshade_bench::PIXELS;

/// Vertex cache entries: the sphere's.
#[cfg(target_os = "none")]
const CACHE_VERTICES: usize = microshade_bench::VERTICES;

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

/// This binary's one scene.
#[cfg(target_os = "none")]
const SUITE: [&str; 1] = [Scene::S1.name()];

/// Runs S1.
#[cfg(target_os = "none")]
fn run_scene<C: Clock>(
    _: usize,
    buf: &mut Buffers<'_>,
    clock: &mut C,
) -> Result<Measure, BenchError> {
    run(Scene::S1, buf, clock)
}

#[cfg(not(target_os = "none"))]
fn main() {
    eprintln!(
        "bench-fw-s1 is firmware: build it with --release --target thumbv6m-none-eabi (or \
         another target of run.sh) and run it under QEMU (size.py, run.sh)"
    );
    std::process::exit(2);
}
