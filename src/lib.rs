//! # microshade
//!
//! A `no_std`, allocation-free, fixed-point 3D triangle renderer with real lighting, for
//! microcontrollers without an FPU driving small displays.
//!
//! ## Design rationale
//!
//! Microcontrollers such as the Cortex-M0+ have a fast 32 × 32 → 32 multiply but no 64-bit
//! multiply, no divider worth the name and no floating point. microshade therefore splits every
//! computation into two phases:
//!
//! - **Preparation** (once per frame, per light change or per triangle) may use 64-bit integer
//!   arithmetic and divisions: it builds power tables, normalizes light directions and folds
//!   light × material colour products, in the manner of Mesa's fixed-function lighting, and per
//!   triangle it sets up edges, plane equations and (quadratic Phong) the fitted terms.
//! - **Per point lighting** (per vertex, and per pixel for Phong shading) uses only 32-bit
//!   integer multiplies, additions, shifts and small table look-ups. It never calls a 64-bit
//!   multiply or any division routine; the CI checks the Cortex-M0 machine code for that. The
//!   span loops step their values by 32-bit additions. The vertex transform and projection
//!   use exact 64-bit products (built from 32-bit halves on the M0), summed exactly in 64
//!   bits for points within ±16384 and in a wider accumulator beyond, and one reciprocal per
//!   vertex.
//!
//! The pipeline flows one way through the modules: [`math`] → [`light`] → [`geometry`] and
//! [`transform`] → [`clip`] → [`raster`] → [`target`], tied together by [`pipeline`].
//!
//! ## Guarantees
//!
//! - No heap: every buffer is a fixed-size array inside the value or borrowed from the caller.
//! - No `unsafe` but in the clears (`target/fill.rs`): aligned word stores to the buffers'
//!   middle, which safe code cannot show the compiler to be aligned (S1's clear 5× faster on
//!   the M0); in RGB565 pixels seen as their words (`Pixel::as_rgb565_words`); in the M0's
//!   and the M4F's Gouraud batch loops (`raster/batch_asm.rs`, assembly: on the M0 the pixel
//!   steps in the high registers the compiler does not use, 18 instructions a drawn pixel
//!   against 23; each plane's row value stepped by one addition); and in the spans of a batch,
//!   sliced on the M0 or handed to those loops, after one bounds test a batch
//!   (`raster/walk.rs`, `Memory::batch_width`).
//!   Each with the proof that it writes only its slices and only valid pixels.
//! - No panic and no arithmetic overflow on any input, and no write outside a target or a
//!   buffer. Every public function either accepts every value of its argument types, with
//!   clamping or saturation documented at the type (matrix products and eye positions
//!   saturate to the 16.16 range, see [`transform::Mat4`]; the lighting clamps positions to
//!   ±16384), or returns an `Err`: conversions from `f32` for NaN or out-of-range values,
//!   [`geometry::Mesh::new`] for coordinates beyond ±16384 or bad indices,
//!   [`pipeline::Renderer::new`] for sides of 0 or beyond 16384, `gl::Context` calls for
//!   misuse. The README's "Guarantees" section gives each stage's domain and what happens
//!   outside it; `tests/domain_*.rs` check it over the whole domain in the debug build.
//! - Accuracy against the f64 reference of `docs/lighting-model.md`: within one 8-bit level per
//!   channel (measured over the randomized suite in `tests/`, see the README for figures).
//!
//! ## Numeric formats
//!
//! | quantity | public type | range | resolution |
//! |---|---|---|---|
//! | positions, directions, normals | [`math::Scalar`] (`I16F16`) | ±32768 (lighting clamps to ±16384) | 2⁻¹⁶ |
//! | colours, intensities | [`math::Unit`] (`U1F15`) | [0, 1] (larger values are clamped) | 2⁻¹⁵ |
//! | attenuation coefficients | [`math::Coeff`] (`U16F16`) | [0, 65536) | 2⁻¹⁶ |
//! | shininess, spot exponent | `u8` | 0..=128 (larger values are clamped) | 1 |
//! | spot cutoff | cosine as [`math::Unit`] | [0, 1] (cutoff 90° … 0°) | 2⁻¹⁵ |
//!
//! Internally, unit vectors, cosines, powers and colour terms are Q15 integers (1.0 = 2¹⁵) held
//! in 32 bits, so that every product of two of them fits a 32-bit register. Lengths and
//! attenuation factors, whose range is wide, use a small mantissa-and-exponent form
//! (16-bit mantissa) so that no distance or coefficient overflows.
//!
//! ## Cargo features
//!
//! Whole subsystems can be left out of a firmware; all are on by default and each is additive.
//! A configuration that asks for one left out gets a fallback, never a panic:
//!
//! | feature | what it links | without it |
//! |---|---|---|
//! | `phong` | per-pixel (Phong) shading | Phong shading draws flat |
//! | `quadratic` | quadratic Phong (implies `phong`) | quadratic Phong is exact Phong |
//! | `perspective` | perspective-correct interpolation | interpolation is screen-linear |
//! | `clip` | the clipper (near, far, guard band) | triangles needing it are dropped, as with `NoClip` |
//! | `gl` | the immediate-mode context, `gl::Context` | no `gl` module |
#![no_std]
#![deny(missing_docs)]
#![deny(unsafe_code)]

pub mod clip;
pub mod geometry;
#[cfg(feature = "gl")]
pub mod gl;
pub mod light;
pub mod math;
pub mod pipeline;
pub mod prelude;
pub mod raster;
pub mod target;
pub mod transform;

/// The README's examples, compiled and run as doctests so that they stay true.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
