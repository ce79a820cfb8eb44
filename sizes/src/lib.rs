//! The S1 frame (../shared/bench/S1.md) through one configuration, for the flash probes.
#![no_std]

/// S1's mesh as bench-fw bakes it from the definition's generator (and CI checks it fresh).
#[allow(clippy::large_const_arrays)]
pub mod s1 {
    use microshade::math::Vec3;
    include!("../../bench-fw/src/spheres.rs");
}

use embedded_graphics_core::pixelcolor::Rgb565;
use microshade::geometry::Mesh;
use microshade::light::{Light, LightModel, Lighting, Material};
use microshade::math::{Rgb, Vec3};
use microshade::pipeline::config::Config;
use microshade::pipeline::{CachedVertex, Renderer};
use microshade::target::{DepthBuffer, Framebuffer, Pixel};
use microshade::transform::Mat4;

/// The S1 mesh.
// S1's normals are its positions.
pub const MESH: Mesh<'static> =
    match Mesh::new(&s1::S1_POSITIONS, &s1::S1_POSITIONS, &s1::S1_TRIANGLES) {
        Ok(m) => m,
        Err(_) => panic!("invalid mesh"),
    };

/// Image size.
pub const SIZE: u16 = 240;
const PIXELS: usize = SIZE as usize * SIZE as usize;

/// S1's lighting: one white directional light towards (1, 1, 1), OpenGL's model.
pub fn lighting() -> Option<Lighting<1, 128>> {
    let kd = Rgb::from_f32(0.8, 0.3, 0.2).ok()?;
    let material = Material {
        emission: Rgb::BLACK,
        ambient: kd,
        diffuse: kd,
        specular: Rgb::from_f32(0.5, 0.5, 0.5).ok()?,
        shininess: 32,
    };
    let light = Light::directional(Vec3::from_bits(1 << 16, 1 << 16, 1 << 16));
    Lighting::prepare(&LightModel::opengl(), &[light], &material).ok()
}

/// One S1 frame with configuration `config` into a `P` framebuffer: clear, vertex stage,
/// every triangle. The result goes through `black_box` so that nothing is optimized away.
pub fn frame<C: Config, P: Pixel + Default>(
    config: C,
    f: impl FnOnce(&mut Renderer<'_, 1, 128, C>),
) {
    let Some(lighting) = lighting() else { return };
    let Ok(mut r) = Renderer::with_config(&lighting, SIZE, SIZE, config) else {
        return;
    };
    r.set_modelview(Mat4::translate(Vec3::from_bits(0, 0, -3 << 16)));
    r.projection = Mat4::perspective(45.0, 1.0, 1.0, 10.0);
    f(&mut r);
    let mut pixels = [P::default(); PIXELS];
    let mut depth = [0u16; PIXELS];
    let mut cache = [CachedVertex::default(); 482];
    let (Ok(mut fb), Ok(mut zb)) = (
        Framebuffer::new(&mut pixels, SIZE, SIZE),
        DepthBuffer::new(&mut depth, SIZE, 0..SIZE),
    ) else {
        return;
    };
    fb.clear(P::default());
    zb.clear();
    let stats = r.draw_mesh(&MESH, &mut cache, &mut fb, &mut zb);
    let _ = core::hint::black_box((stats, &pixels));
}

/// RGB565, the S1 format.
pub type S1Pixel = Rgb565;
