//! Rendering with a chosen numeric configuration, timed; and the f64 reference for it.
//!
//! The same steps as `microshade_scenes::render_fixed_with` and `render_reference_with`, with
//! the power-table size `K` (a const generic of `Lighting<L, K>`: one instantiation per
//! size in [`POW_TABLE_SIZES`]), the subpixel bits, the interpolation and the Phong evaluation
//! as parameters.

use std::time::{Duration, Instant};

use embedded_graphics_core::pixelcolor::{Rgb888, RgbColor};
use microshade::light::Lighting;
use microshade::math::Vec3;
use microshade::pipeline::{
    CachedVertex, DrawStats, FlatNormal, Interpolation, PhongEval, Renderer, Shading,
};
use microshade::target::{DepthBuffer, Framebuffer, Pixel};
use microshade::transform::Mat4;
use microshade_ref::mesh::Mesh as RefMesh;
use microshade_ref::raster as rr;
use microshade_scenes::{f, Image, OwnedMesh, Scene};

use crate::fw;

/// Power-table sizes `K` this crate is built for.
pub const POW_TABLE_SIZES: [usize; 5] = [16, 32, 64, 128, 256];
/// The library's default power-table size.
pub const DEFAULT_K: usize = 128;
/// The library's default subpixel bits.
pub const DEFAULT_SUBPIXEL_BITS: u32 = 4;
/// The finest subpixel precision a 240-pixel viewport allows (`240 · 2^7 ≤ 2^15`): the
/// coverage every other setting is compared with.
pub const FINEST_SUBPIXEL_BITS: u32 = 7;
/// Light capacity of the prepared lighting (the library's default).
pub const LIGHTS: usize = 8;

/// A numeric configuration of the pipeline.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Config {
    /// Shading mode.
    pub shading: Shading,
    /// Power-table entries (`K`).
    pub k: usize,
    /// Subpixel bits of the viewport.
    pub subpixel_bits: u32,
    /// Attribute interpolation.
    pub interpolation: Interpolation,
    /// How Phong shading evaluates the lighting (no effect on flat and Gouraud).
    pub phong: PhongEval,
}

impl Config {
    /// The library's defaults for `shading`: K = 128, 4 subpixel bits, screen-linear, exact
    /// Phong.
    pub const fn defaults(shading: Shading) -> Config {
        Config {
            shading,
            k: DEFAULT_K,
            subpixel_bits: DEFAULT_SUBPIXEL_BITS,
            interpolation: Interpolation::Linear,
            phong: PhongEval::Exact,
        }
    }

    /// Whether every numeric setting is the library's default.
    pub fn is_default(&self) -> bool {
        *self == Config::defaults(self.shading)
    }

    /// Bytes of the prepared lighting (`Lighting<8, K>`): the memory cost of `K`.
    pub fn lighting_bytes(&self) -> usize {
        match self.k {
            16 => core::mem::size_of::<Lighting<LIGHTS, 16>>(),
            32 => core::mem::size_of::<Lighting<LIGHTS, 32>>(),
            64 => core::mem::size_of::<Lighting<LIGHTS, 64>>(),
            128 => core::mem::size_of::<Lighting<LIGHTS, 128>>(),
            256 => core::mem::size_of::<Lighting<LIGHTS, 256>>(),
            _ => 0,
        }
    }
}

/// The S1 scene of the emulator benchmark (`bench-fw`) as a host scene: the same sphere,
/// camera, light, material and light model as the firmware (Gouraud S1, Phong S2 and flat S3
/// are its three modes).
pub fn s1_scene() -> Scene {
    let (p, t) = (&fw::spheres::S1_POSITIONS, &fw::spheres::S1_TRIANGLES);
    let source = RefMesh {
        positions: p.iter().map(|&v| f(v)).collect(),
        normals: p.iter().map(|&v| f(v)).collect(),
        triangles: t.iter().map(|tri| tri.map(usize::from)).collect(),
    };
    Scene {
        name: "S1",
        mesh: OwnedMesh {
            positions: p.to_vec(),
            normals: p.to_vec(),
            triangles: t.to_vec(),
            source,
        },
        modelview: Mat4::translate(Vec3::from_bits(0, 0, -3 << 16)),
        projection: Mat4::perspective(45.0, 1.0, 1.0, 10.0),
        lights: vec![fw::light()],
        material: fw::material(),
        model: fw::light_model(),
        cull: microshade::pipeline::Cull::Back,
    }
}

/// The suffix of a scene name that asks for its directional version.
pub const DIRECTIONAL_SUFFIX: &str = "-dir";

/// A host scene by name: one of `microshade_scenes::SCENE_NAMES`, `floor`, `S1`, or a
/// scenes-crate name with [`DIRECTIONAL_SUFFIX`] (`sphere-dir`: the scene with every
/// positional light made directional, `microshade_scenes::directional_scene`, which quadratic
/// Phong evaluates).
pub fn scene(name: &'static str) -> Option<Scene> {
    if name == "S1" {
        Some(s1_scene())
    } else if let Some(base) = name.strip_suffix(DIRECTIONAL_SUFFIX) {
        let mut s = microshade_scenes::directional_scene(base)?;
        s.name = name;
        Some(s)
    } else {
        microshade_scenes::scene(name)
    }
}

/// The library's renderer for `scene` with `cfg` (not drawn; for `capture` and tools).
pub fn renderer<'l, const K: usize>(
    scene: &Scene,
    lighting: &'l Lighting<LIGHTS, K>,
    cfg: &Config,
    w: u16,
    h: u16,
) -> Result<Renderer<'l, LIGHTS, K>, String> {
    let mut r = Renderer::new(lighting, w, h).map_err(|e| format!("renderer: {e:?}"))?;
    r.set_viewport(w, h, cfg.subpixel_bits)
        .map_err(|e| format!("viewport: {e:?}"))?;
    r.set_modelview(scene.modelview);
    r.projection = scene.projection;
    r.shading = cfg.shading;
    r.cull = scene.cull;
    r.flat_normal = FlatNormal::Face;
    r.interpolation = cfg.interpolation;
    r.phong = cfg.phong;
    Ok(r)
}

/// A rendered frame and the time of each timed repetition.
pub struct Frame<P> {
    /// Pixels, row-major.
    pub pixels: Vec<P>,
    /// Depth per pixel (`u16::MAX` where nothing was drawn).
    pub depth: Vec<u16>,
    /// Wall time of each timed frame (clear colour and depth, `Renderer::draw_mesh`).
    pub times: Vec<Duration>,
}

impl<P> Frame<P> {
    /// The median of [`Frame::times`] (zero if there are none).
    pub fn median(&self) -> Duration {
        median(&self.times)
    }
}

/// The median of some durations (the mean of the two middle ones for an even count).
pub fn median(times: &[Duration]) -> Duration {
    let mut t = times.to_vec();
    t.sort();
    match t.len() {
        0 => Duration::ZERO,
        n if n % 2 == 1 => t[n / 2],
        n => (t[n / 2 - 1] + t[n / 2]) / 2,
    }
}

/// A configuration ready to render frame after frame: its lighting prepared, its buffers
/// allocated. [`prepare`] makes one for any `K` in [`POW_TABLE_SIZES`], so that frames of
/// different configurations can be interleaved (each timing round renders every
/// configuration once, so a change in the machine's load falls on all of them).
pub trait Timed<P> {
    /// Renders one frame and returns its wall time (colour and depth clear plus
    /// `Renderer::draw_mesh`; the renderer's setup is outside).
    fn frame(&mut self) -> Result<Duration, String>;
    /// The last frame's pixels and depth.
    fn buffers(&self) -> (&[P], &[u16]);
    /// What the last frame's draw call did.
    fn stats(&self) -> DrawStats;
}

struct Prepared<'s, P, const K: usize> {
    scene: &'s Scene,
    cfg: Config,
    lighting: Lighting<LIGHTS, K>,
    w: u16,
    h: u16,
    background: P,
    px: Vec<P>,
    zb: Vec<u16>,
    cache: Vec<CachedVertex>,
    stats: DrawStats,
}

impl<P: Pixel, const K: usize> Timed<P> for Prepared<'_, P, K> {
    fn frame(&mut self) -> Result<Duration, String> {
        let r = renderer(self.scene, &self.lighting, &self.cfg, self.w, self.h)?;
        let mesh = self.scene.mesh.mesh();
        let mut fb =
            Framebuffer::new(&mut self.px, self.w, self.h).map_err(|e| format!("{e:?}"))?;
        let mut depth =
            DepthBuffer::new(&mut self.zb, self.w, 0..self.h).map_err(|e| format!("{e:?}"))?;
        let t0 = Instant::now();
        fb.clear(self.background);
        depth.clear();
        let drawn = r.draw_mesh(&mesh, &mut self.cache, &mut fb, &mut depth);
        let t = t0.elapsed();
        self.stats = drawn.map_err(|e| format!("draw: {e:?}"))?;
        Ok(t)
    }

    fn buffers(&self) -> (&[P], &[u16]) {
        (&self.px, &self.zb)
    }

    fn stats(&self) -> DrawStats {
        self.stats
    }
}

fn prepare_k<'s, P: Pixel + 's, const K: usize>(
    scene: &'s Scene,
    cfg: &Config,
    w: u16,
    h: u16,
    background: P,
) -> Result<Box<dyn Timed<P> + 's>, String> {
    let lighting = Lighting::<LIGHTS, K>::prepare(&scene.model, &scene.lights, &scene.material)
        .map_err(|e| format!("lighting: {e:?}"))?;
    // Checks the settings once.
    renderer(scene, &lighting, cfg, w, h)?;
    let n = usize::from(w) * usize::from(h);
    Ok(Box::new(Prepared {
        scene,
        cfg: *cfg,
        lighting,
        w,
        h,
        background,
        px: vec![background; n],
        zb: vec![0u16; n],
        cache: vec![CachedVertex::default(); scene.mesh.positions.len()],
        stats: DrawStats::default(),
    }))
}

/// `scene` with `cfg` prepared for rendering into a `w × h` framebuffer of `P`. `Err` for a
/// power-table size outside [`POW_TABLE_SIZES`] or a rejected setting.
pub fn prepare<'s, P: Pixel + 's>(
    scene: &'s Scene,
    cfg: &Config,
    w: u16,
    h: u16,
    background: P,
) -> Result<Box<dyn Timed<P> + 's>, String> {
    match cfg.k {
        16 => prepare_k::<P, 16>(scene, cfg, w, h, background),
        32 => prepare_k::<P, 32>(scene, cfg, w, h, background),
        64 => prepare_k::<P, 64>(scene, cfg, w, h, background),
        128 => prepare_k::<P, 128>(scene, cfg, w, h, background),
        256 => prepare_k::<P, 256>(scene, cfg, w, h, background),
        k => Err(format!(
            "no instantiation for K = {k} (have {POW_TABLE_SIZES:?})"
        )),
    }
}

/// Renders `scene` with `cfg` `1 + runs` times (the first untimed) and returns the last
/// frame with the times.
pub fn render<P: Pixel>(
    scene: &Scene,
    cfg: &Config,
    w: u16,
    h: u16,
    background: P,
    runs: usize,
) -> Result<Frame<P>, String> {
    let mut t = prepare(scene, cfg, w, h, background)?;
    t.frame()?;
    let times = (0..runs)
        .map(|_| t.frame())
        .collect::<Result<Vec<_>, _>>()?;
    let (px, zb) = t.buffers();
    Ok(Frame {
        pixels: px.to_vec(),
        depth: zb.to_vec(),
        times,
    })
}

/// RGB888 pixels and their depth buffer as the scenes crate's [`Image`] (for comparison with
/// the reference).
pub fn image(pixels: &[Rgb888], depth: &[u16], w: u16, h: u16) -> Image {
    Image {
        width: usize::from(w),
        height: usize::from(h),
        rgb: pixels.iter().map(|p| [p.r(), p.g(), p.b()]).collect(),
        depth: depth.to_vec(),
    }
}

/// Renders `scene` with the f64 reference from the triangles the library rasterizes with
/// `subpixel_bits` (its captured, clipped, snapped triangles): screen-linear or
/// perspective-correct (`microshade_scenes::render_reference_from` with this crate's
/// renderer).
pub fn reference(
    scene: &Scene,
    shading: Shading,
    subpixel_bits: u32,
    perspective: bool,
    w: u16,
    h: u16,
) -> Result<rr::Image, String> {
    let lighting = Lighting::<LIGHTS>::prepare(&scene.model, &scene.lights, &scene.material)
        .map_err(|e| format!("lighting: {e:?}"))?;
    let cfg = Config {
        subpixel_bits,
        ..Config::defaults(shading)
    };
    let r = renderer(scene, &lighting, &cfg, w, h)?;
    Ok(microshade_scenes::render_reference_from(
        scene,
        &r,
        shading,
        perspective,
        subpixel_bits,
        w,
        h,
    ))
}

/// Black, the background of every host render.
pub const BACKGROUND: Rgb888 = Rgb888::BLACK;
