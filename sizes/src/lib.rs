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

/// S1's material (diffuse and ambient 0.8, 0.3, 0.2; specular 0.5, shininess 32), a
/// constant as a firmware with a fixed scene has it.
pub const MATERIAL: Material = {
    let (Ok(kd), Ok(ks)) = (Rgb::from_f32(0.8, 0.3, 0.2), Rgb::from_f32(0.5, 0.5, 0.5)) else {
        panic!("colours")
    };
    Material {
        emission: Rgb::BLACK,
        ambient: kd,
        diffuse: kd,
        specular: ks,
        shininess: 32,
    }
};

/// S1's projection (fovy 45°, aspect 1, near 1, far 10), a constant.
pub const PROJECTION: Mat4 = Mat4::perspective(45.0, 1.0, 1.0, 10.0);

/// S1's light: white, directional, towards (1, 1, 1) in eye space.
pub const LIGHTS: [Light; 1] = [Light::directional(Vec3::from_bits(
    1 << 16,
    1 << 16,
    1 << 16,
))];

/// S1's lighting prepared at build time, as a firmware with S1's fixed light and material
/// has it: data, no preparation code. `measure.py` counts this static as the library's
/// read-only data.
pub static PREPARED_LIGHTING: Lighting<1, 128> =
    match Lighting::prepare(&LightModel::opengl(), &LIGHTS, &MATERIAL) {
        Ok(l) => l,
        Err(_) => panic!("one light fits"),
    };

/// S1's lighting prepared at run time, as a firmware whose lights may change prepares it.
pub fn lighting() -> Option<Lighting<1, 128>> {
    Lighting::prepare(&LightModel::opengl(), &LIGHTS, &MATERIAL).ok()
}

/// Where a probe's lighting comes from.
#[derive(Clone, Copy)]
pub enum Prep {
    /// [`PREPARED_LIGHTING`].
    Build,
    /// [`lighting`].
    Run,
}

/// One S1 frame with configuration `config` into a `P` framebuffer, the lighting prepared as
/// `prep` says: clear, vertex stage, every triangle. The result goes through `black_box` so that nothing is optimized away.
pub fn frame<C: Config, P: Pixel + Default>(
    prep: Prep,
    config: C,
    f: impl FnOnce(&mut Renderer<'_, 1, 128, C>),
) {
    let run;
    let lighting = match prep {
        Prep::Build => &PREPARED_LIGHTING,
        Prep::Run => match lighting() {
            Some(l) => {
                run = l;
                &run
            }
            None => return,
        },
    };
    let Ok(mut r) = Renderer::with_config(lighting, SIZE, SIZE, config) else {
        return;
    };
    r.set_modelview(Mat4::translate(Vec3::from_bits(0, 0, -3 << 16)));
    r.projection = PROJECTION;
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
