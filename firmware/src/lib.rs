//! The library's per-frame and per-point entry points with C linkage, so that the machine code
//! of each can be inspected on the microcontroller targets.
//!
//! `.ci/check-machine-code` builds this crate for `thumbv6m-none-eabi` and verifies that
//! nothing reachable from the per-point entry points, or from the span writers that the draw
//! entry points link, calls a 64-bit multiply, a division or a floating-point routine (the
//! Cortex-M0 has none of these in hardware).
#![cfg_attr(target_os = "none", no_std)]
#![allow(improper_ctypes_definitions)]

use embedded_graphics_core::pixelcolor::{Gray8, Rgb565};
use microshade::geometry::Mesh;
use microshade::light::{Facing, Light, LightModel, Lighting, Material};
use microshade::math::{Rgb, Vec3};
use microshade::pipeline::{CachedVertex, Renderer};
use microshade::target::{DepthBuffer, Framebuffer};

/// Per frame: prepares lighting (64-bit arithmetic and divisions are allowed here).
#[no_mangle]
pub extern "C" fn microshade_prepare(
    model: &LightModel,
    lights: &[Light; 8],
    count: usize,
    material: &Material,
    out: &mut Option<Lighting>,
) {
    *out = Lighting::new(model, &lights[..count.min(8)], material).ok();
}

/// Per point: one lighting evaluation (must stay within 32-bit multiplies).
#[no_mangle]
pub extern "C" fn microshade_point_shade(
    lighting: &Lighting,
    p: &Vec3,
    n: &Vec3,
    back: bool,
    out: &mut Rgb,
) {
    let facing = if back { Facing::Back } else { Facing::Front };
    *out = lighting.shade(*p, *n, facing);
}

/// Per frame: a mesh drawn by the run-time-configured renderer into RGB565, every shading
/// mode and setting linked. Its set-up may divide; the span writers it reaches
/// (`SpanSink::spans`, per span and per pixel) must stay within 32-bit multiplies.
#[no_mangle]
pub extern "C" fn microshade_draw_rgb565(
    renderer: &Renderer,
    mesh: &Mesh,
    cache: &mut [CachedVertex],
    target: &mut Framebuffer<Rgb565>,
    depth: &mut DepthBuffer,
) -> bool {
    renderer.draw_mesh(mesh, cache, target, depth).is_ok()
}

/// [`microshade_draw_rgb565`] into 8-bit grey (another format's span writers).
#[no_mangle]
pub extern "C" fn microshade_draw_gray8(
    renderer: &Renderer,
    mesh: &Mesh,
    cache: &mut [CachedVertex],
    target: &mut Framebuffer<Gray8>,
    depth: &mut DepthBuffer,
) -> bool {
    renderer.draw_mesh(mesh, cache, target, depth).is_ok()
}

#[cfg(target_os = "none")]
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}
