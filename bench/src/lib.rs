//! Host benchmarks of microshade.
//!
//! - [`render`]: the library's pipeline with a chosen power-table size `K` (`Lighting<8, K>`),
//!   subpixel bits and interpolation, timed on the host; and the f64 reference rendered from
//!   the same snapped triangles ([`render::reference`]).
//! - [`metrics`]: the per-pixel comparison with the reference in 8 bits (max, mean, PSNR,
//!   share of exact channels).
//! - [`pareto`]: the Pareto front of configurations (cost against error).
//! - [`cases`]: every configuration the `tradeoff` program renders, and the emulator variant
//!   each S1 configuration corresponds to.
//! - [`fw_results`]: the results file `bench-fw/run.sh` writes (instructions per frame).
//! - [`report`]: the Markdown table and the SVG plot.
//! - [`worst`], [`worst_tsv`]: the randomized worst-case suite and its figures per mode;
//!   [`worst_front`]: the section `docs/tradeoff.md` leads with (max error against cost).
//! - [`fw`]: the emulator benchmark's scenes (`bench-fw/src/lib.rs`, compiled here from the
//!   same source), for the S1 sphere, its light and material, and the variants' definitions.
//!
//! The `tradeoff` binary writes `docs/tradeoff.md` and `docs/tradeoff.svg`; the criterion
//! benches are the root package's `benches/pipeline.rs` (`cargo bench` at the root), which
//! uses [`fw`] from here.

// The emulator benchmark's scene file, compiled as a module: bench-fw is a Cargo workspace of
// its own inside this one's directory, which Cargo cannot take as a path dependency. Its
// `#![no_std]` applies only as a crate attribute there.
#[allow(unused_attributes)]
#[path = "../../bench-fw/src/lib.rs"]
pub mod fw;

pub mod cases;
pub mod fw_results;
pub mod metrics;
pub mod pareto;
pub mod render;
pub mod report;
pub mod worst;
pub mod worst_front;
pub mod worst_probe;
pub mod worst_snap;
pub mod worst_tsv;
