//! The benchmark's scenes and its measured frame, shared by the firmware (`src/main.rs`, run
//! under QEMU) and the host renderer (`host/`), so that both execute exactly the same code and
//! their checksums can be compared.
//!
//! Scene S1 (normative): a UV sphere (radius 1, poles on y, 32 segments × 16 rings: 482
//! vertices, 960 triangles, counter-clockwise from outside, normal = position) translated to
//! z = −3, identity view, `Mat4::perspective(45, 1, 1, 10)`, a 240 × 240 viewport; one white
//! directional light towards (1, 1, 1) in eye space (no ambient, no attenuation), global
//! ambient 0.2, material ambient = diffuse = (0.8, 0.3, 0.2), specular 0.5, shininess 32,
//! OpenGL light model (infinite viewer, Blinn half vector); Gouraud, screen-linear, back-face
//! culling, 16-bit depth test, RGB565 output.
//!
//! S2 is S1 with Phong shading, S3 with flat shading, and [`Scene::S1Bands`] is S1 drawn in four
//! bands of 60 rows from a prepared frame (`Renderer::prepare_frame` once into a 14-byte
//! `GouraudVertex` cache, `draw_band` per band into a 240 × 60 framebuffer and depth buffer).
//! [`Scene::S1Band8`] is the same in 30 bands of 8 rows, the shape a 16 KiB part needs, and
//! [`Scene::S1Band8NoDepth`] that without the depth buffer (S1's sphere is closed and convex
//! and its back faces are culled, so the depth test decides nothing: the checksum must be S1's;
//! 10-byte `GouraudVertexNoDepth` cache): the scene of the `microbit` harness.
//! [`Scene::CoarseBand4`] is S1's scene with a 12 × 6 sphere in 60 bands of 4 rows through
//! `draw_processed` per band (which re-culls every triangle in every band).
//!
//! The mesh of S1 is S1.md's to the bit: [`spheres`] is baked from the definition's generator.
//!
//! [`VARIANTS`] are S1, S2 and S3 with one numeric setting changed from the library's default
//! ([`Config::DEFAULT`]: 128-entry power tables, 4 subpixel bits, screen-linear
//! interpolation): the power-table size, the subpixel bits or perspective-correct
//! interpolation. They are not normative; they price the accuracy settings (see
//! `docs/tradeoff.md` in the library). The firmware runs them as a second binary,
//! `bench-fw-variants`, so that the normative binary's code and counts do not change.
//!
//! A frame is: clear colour + clear depth (`clear`), `Renderer::process` (`vertex`),
//! `Renderer::draw_processed` (`raster`). `Lighting` preparation is timed separately
//! (`prepare`): it is per frame only when the lights or the material change. Pixel counts and
//! checksums are computed outside the timed regions.
#![no_std]

use embedded_graphics_core::pixelcolor::{IntoStorage, Rgb565, RgbColor};
use microshade::geometry::Mesh;
use microshade::light::{Attenuation, Light, LightModel, Lighting, Material, Spot};
use microshade::math::{Rgb, Vec3};
use microshade::pipeline::config::{
    Config as PipelineConfig, Depth, DepthLess, Directional, Fixed, Gouraud, Linear, NoDepth,
};
use microshade::pipeline::{
    ActiveTriangle, BandWalker, CachedVertex, Cull, DrawStats, FrameVertex, GouraudVertex,
    GouraudVertexNoDepth, Interpolation, PhongEval, Renderer, Shading,
};
use microshade::target::{DepthBuffer, Framebuffer};
use microshade::transform::Mat4;

/// Sphere segments (around y).
pub const SEGMENTS: usize = 32;
/// Sphere rings (pole to pole).
pub const RINGS: usize = 16;
/// Vertices: the two poles and `RINGS − 1` rings of `SEGMENTS`.
pub const VERTICES: usize = 2 + (RINGS - 1) * SEGMENTS;
/// Triangles: two caps of `SEGMENTS` and `RINGS − 2` bands of `2·SEGMENTS`.
pub const TRIANGLES: usize = 2 * SEGMENTS * (RINGS - 1);

/// The filling quad's corners, which are also its normals (normalized by the pipeline): at
/// z = 1 in model space (eye z = −2 after the scenes' translation) it covers the whole
/// viewport, and its normals turn by about 100° across it, so the shaded values vary.
pub const FILL_POSITIONS: [Vec3; 4] = {
    const H: i32 = 78_643; // 1.2
    const Z: i32 = 1 << 16;
    [
        Vec3::from_bits(-H, -H, Z),
        Vec3::from_bits(H, -H, Z),
        Vec3::from_bits(H, H, Z),
        Vec3::from_bits(-H, H, Z),
    ]
};
/// The filling quad's two triangles, counter-clockwise towards the viewer.
pub const FILL_TRIANGLES: [[u16; 3]; 2] = [[0, 1, 2], [0, 2, 3]];

/// [`Scene::Wide`]'s ramp, in eye space: 8 units wide, rising from y = −0.35 at z = −0.5
/// (in front of the near plane, which cuts it about a third of the way up the frame) to
/// y = 3 at z = −9; drawn as [`FILL_TRIANGLES`].
pub const WIDE_POSITIONS: [Vec3; 4] = {
    const X: i32 = 4 << 16;
    const Y0: i32 = -22_938;
    const Z0: i32 = -32_768;
    const Y1: i32 = 3 << 16;
    const Z1: i32 = -9 << 16;
    [
        Vec3::from_bits(-X, Y0, Z0),
        Vec3::from_bits(X, Y0, Z0),
        Vec3::from_bits(X, Y1, Z1),
        Vec3::from_bits(-X, Y1, Z1),
    ]
};

/// The ramp's normals: each corner's a little off the ramp's (so that the colour varies
/// along every span), of unit length to within 10⁻⁵.
pub const WIDE_NORMALS: [Vec3; 4] = [
    Vec3::from_bits(-19_443, 58_330, 22_684),
    Vec3::from_bits(19_443, 58_330, 22_684),
    Vec3::from_bits(13_149, 52_597, 36_818),
    Vec3::from_bits(-13_149, 52_597, 36_818),
];

/// The benchmark's spheres in S1's layout (`ref/S1.md`), baked by `ref/bake_s1.py` from the
/// definition's own generator (`ref/s1_mesh.py`) so that the firmware reads them from flash:
/// [`spheres::S1_POSITIONS`] and [`spheres::S1_TRIANGLES`] are S1 (the host tests compare them
/// with `ref/S1_sphere.obj` and with `microshade::geometry::shapes::uv_sphere`);
/// `COARSE_*` (12 × 6) is the small sphere of the `coarse` scenes (the old band path).
#[allow(clippy::large_const_arrays)]
pub mod spheres {
    use microshade::math::Vec3;
    include!("spheres.rs");
}

/// The baked demo meshes (`microshade bake`, crease 60°, from `assets/` of the library): the
/// files the CLI's tests keep fresh (`cli/tests/bake.rs` bakes them anew and compares).
///
/// `bake` writes `const` arrays so that `Mesh::new` can run at compile time; the bunny's are
/// above clippy's size threshold for `const`, which is what they are for.
#[allow(missing_docs, clippy::large_const_arrays)]
pub mod meshes {
    include!("../../cli/tests/baked/teapot.rs");
    include!("../../cli/tests/baked/bunny.rs");
}

/// The largest vertex count of the scenes' meshes: the variants' vertex cache.
pub const MAX_VERTICES: usize = {
    let (a, b) = (
        meshes::TEAPOT_POSITIONS.len(),
        meshes::BUNNY_POSITIONS.len(),
    );
    let m = if a > b { a } else { b };
    if m > VERTICES {
        m
    } else {
        VERTICES
    }
};

/// Image width.
pub const WIDTH: u16 = 240;
/// Image height.
pub const HEIGHT: u16 = 240;
/// Pixels in the image.
pub const PIXELS: usize = WIDTH as usize * HEIGHT as usize;
/// Rows per band in [`Scene::S1Bands`].
pub const BAND_ROWS: u16 = 60;
/// Pixels in one band of [`Scene::S1Bands`].
pub const BAND_PIXELS: usize = WIDTH as usize * BAND_ROWS as usize;
/// Rows per band in [`Scene::S1Band8`].
pub const SMALL_BAND_ROWS: u16 = 8;
/// Pixels in one band of 8 rows.
pub const SMALL_BAND_PIXELS: usize = WIDTH as usize * SMALL_BAND_ROWS as usize;
/// Rows per band in [`Scene::CoarseBand4`].
pub const TINY_BAND_ROWS: u16 = 4;
/// Pixels in one band of 4 rows.
pub const TINY_BAND_PIXELS: usize = WIDTH as usize * TINY_BAND_ROWS as usize;
/// Vertices of the coarse sphere ([`spheres::COARSE_POSITIONS`]).
pub const COARSE_VERTICES: usize = spheres::COARSE_POSITIONS.len();

/// The clear colour. Every lit pixel of the scenes differs from it (the ambient term alone
/// gives red 5, green 4, blue 1 in RGB565), so covered pixels are the non-background ones.
pub const BACKGROUND: Rgb565 = Rgb565::BLACK;

/// The light capacity of the prepared lighting: the scenes have one light. (The library's
/// default `Lighting` holds 8, about 2.3 KiB more.)
pub const LIGHTS: usize = 1;

/// The benchmark's scenes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scene {
    /// Gouraud, whole frame.
    S1,
    /// Phong, whole frame.
    S2,
    /// Flat (face normals), whole frame.
    S3,
    /// S1 in four bands of 60 rows.
    S1Bands,
    /// S1 in 30 bands of 8 rows.
    S1Band8,
    /// S1 in 30 bands of 8 rows without a depth buffer.
    S1Band8NoDepth,
    /// S1's scene with the coarse 12 × 6 sphere, whole frame (the reference of
    /// [`Scene::CoarseBand4`]).
    Coarse,
    /// The coarse sphere in 60 bands of 4 rows through `draw_processed` per band (the old band
    /// path, which re-culls every triangle in every band).
    CoarseBand4,
    /// A two-triangle quad filling the screen, flat (variants only): the span loop's cost per
    /// pixel, with the set-up spread over 57 600 pixels.
    FillFlat,
    /// The filling quad, Gouraud.
    FillGouraud,
    /// The filling quad, Phong.
    FillPhong,
    /// The S1 sphere, Phong, lit by S1's directional light, an attenuated point light and a
    /// spot (variants only).
    S4,
    /// The Utah teapot (baked with crease 60°: 734 vertices, 992 triangles), Phong, a
    /// directional key light and a spot, no culling (its patches are open; variants only).
    Teapot,
    /// The Stanford bunny (baked: 2 129 vertices, 3 674 triangles), Gouraud, a directional key
    /// light and an attenuated point light, two-sided classical lighting (variants only).
    Bunny,
    /// A ramp ([`WIDE_POSITIONS`]), Gouraud, in a 320 × 180 frame (as many pixels as S1's),
    /// cut by the near plane (variants only): spans of more than 256 pixels, which the span
    /// writers draw in runs, and depths down to 0 where the near plane cuts, the two cases the
    /// M0's batch loop leaves to the compiled spans.
    Wide,
}

impl Scene {
    /// Every scene, in the order they are run.
    pub const ALL: [Scene; 6] = [
        Scene::S1,
        Scene::S2,
        Scene::S3,
        Scene::S1Bands,
        Scene::S1Band8,
        Scene::S1Band8NoDepth,
    ];

    /// Scenes the host renders besides [`Scene::ALL`]: the coarse sphere whole and in 4-row
    /// bands through `draw_processed`.
    pub const SMALL: [Scene; 2] = [Scene::Coarse, Scene::CoarseBand4];

    /// The name printed in the results.
    pub const fn name(self) -> &'static str {
        match self {
            Scene::S1 => "S1",
            Scene::S2 => "S2",
            Scene::S3 => "S3",
            Scene::S1Bands => "S1-bands",
            Scene::S1Band8 => "S1-band8",
            Scene::S1Band8NoDepth => "S1-band8-nodepth",
            Scene::Coarse => "coarse",
            Scene::CoarseBand4 => "coarse-band4",
            Scene::FillFlat => "fill-flat",
            Scene::FillGouraud => "fill-Gouraud",
            Scene::FillPhong => "fill-Phong",
            Scene::S4 => "S4",
            Scene::Teapot => "teapot",
            Scene::Bunny => "bunny",
            Scene::Wide => "wide",
        }
    }

    /// The shading mode.
    pub const fn shading(self) -> Shading {
        match self {
            Scene::S1
            | Scene::S1Bands
            | Scene::S1Band8
            | Scene::S1Band8NoDepth
            | Scene::Coarse
            | Scene::CoarseBand4
            | Scene::FillGouraud
            | Scene::Bunny
            | Scene::Wide => Shading::Gouraud,
            Scene::FillFlat => Shading::Flat,
            Scene::FillPhong | Scene::S4 | Scene::Teapot => Shading::Phong,
            Scene::S2 => Shading::Phong,
            Scene::S3 => Shading::Flat,
        }
    }

    /// The frame's width and height: [`WIDTH`] × [`HEIGHT`], but for [`Scene::Wide`]
    /// (whose 320 × 180 pixels fill the same buffers).
    pub const fn size(self) -> (u16, u16) {
        match self {
            Scene::Wide => (320, 180),
            _ => (WIDTH, HEIGHT),
        }
    }

    /// Whether this is one of the normative scenes S1, S2, S3 (whole frame) with their
    /// variants' settings.
    pub const fn is_s123(self) -> bool {
        matches!(self, Scene::S1 | Scene::S2 | Scene::S3)
    }

    /// Rows per band, for the scenes drawn in bands.
    pub const fn band_rows(self) -> Option<u16> {
        match self {
            Scene::S1Bands => Some(BAND_ROWS),
            Scene::S1Band8 | Scene::S1Band8NoDepth => Some(SMALL_BAND_ROWS),
            Scene::CoarseBand4 => Some(TINY_BAND_ROWS),
            _ => None,
        }
    }

    /// Whether the scene is drawn from a prepared frame (`prepare_frame`, `draw_band`), and
    /// with a depth buffer.
    pub const fn prepared(self) -> Option<bool> {
        match self {
            Scene::S1Bands | Scene::S1Band8 => Some(true),
            Scene::S1Band8NoDepth => Some(false),
            _ => None,
        }
    }

    /// The sphere the scene draws: S1's, or the coarse one.
    pub fn sphere(self) -> (&'static [Vec3], &'static [[u16; 3]]) {
        match self {
            Scene::Coarse | Scene::CoarseBand4 => {
                (&spheres::COARSE_POSITIONS, &spheres::COARSE_TRIANGLES)
            }
            _ => (&spheres::S1_POSITIONS, &spheres::S1_TRIANGLES),
        }
    }

    /// Whether this is one of the filling-quad scenes (drawn from [`FILL_POSITIONS`]).
    pub const fn is_fill(self) -> bool {
        matches!(
            self,
            Scene::FillFlat | Scene::FillGouraud | Scene::FillPhong
        )
    }
}

/// A numeric configuration of the pipeline: the settings the variants change.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Config {
    /// Entries per power table (`K` of `Lighting<L, K>`): one of [`POW_TABLE_SIZES`].
    pub pow_entries: usize,
    /// Subpixel bits of the viewport (`Renderer::set_viewport`).
    pub subpixel_bits: u8,
    /// Attribute interpolation.
    pub interpolation: Interpolation,
    /// How Phong shading evaluates the lighting (S2 only).
    pub phong: PhongEval,
    /// A run-time skip of issue 9 §3 to price, or its control.
    pub skip: Skip,
}

/// The skips of issue 9 §3 the variants price, each with the control it must match to the
/// bit (`S1-K128`, S1's own frame, for the depth and row skips).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Skip {
    /// None: the scene as defined.
    Off,
    /// The material's specular colour zero, the lighting prepared with its skips (`skipped`)
    /// or with `Lighting::prepare_into_unskipped`, the general evaluation of every term.
    Spec0 {
        /// Whether preparation's skips are on.
        skipped: bool,
    },
    /// The depth test off and a one-row `DepthBuffer::shared_row`: the sphere is closed and
    /// convex and drawn with back-face culling.
    NoDepth,
    /// A second frame of the scene, timed after an untimed first: cleared in full, or only
    /// the rows the first drew (`Framebuffer::clear_drawn`, `DepthBuffer::clear_rows`).
    Frame2 {
        /// Whether only the drawn rows are cleared.
        drawn_only: bool,
    },
}

impl Skip {
    /// The variant name's suffix.
    pub const fn name(self) -> &'static str {
        match self {
            Skip::Off => "",
            Skip::Spec0 { skipped: false } => "spec0-general",
            Skip::Spec0 { skipped: true } => "spec0",
            Skip::NoDepth => "nodepth",
            Skip::Frame2 { drawn_only: false } => "frame2-full",
            Skip::Frame2 { drawn_only: true } => "frame2-drawn",
        }
    }
}

impl Config {
    /// The library's defaults, which S1, S2, S3 and S1-bands use.
    pub const DEFAULT: Config = Config {
        pow_entries: 128,
        subpixel_bits: 4,
        interpolation: Interpolation::Linear,
        phong: PhongEval::Exact,
        skip: Skip::Off,
    };

    const fn skip(skip: Skip) -> Config {
        Config {
            skip,
            ..Config::DEFAULT
        }
    }

    const fn k(pow_entries: usize) -> Config {
        Config {
            pow_entries,
            ..Config::DEFAULT
        }
    }

    const fn sub(subpixel_bits: u8) -> Config {
        Config {
            subpixel_bits,
            ..Config::DEFAULT
        }
    }

    const fn quad(tolerance: u8) -> Config {
        Config {
            phong: PhongEval::Quadratic { tolerance },
            ..Config::DEFAULT
        }
    }

    const fn persp(log2_step: u8) -> Config {
        Config {
            interpolation: Interpolation::Perspective { log2_step },
            ..Config::DEFAULT
        }
    }
}

/// The power-table sizes the firmware is built for ([`run_variant`] accepts these).
pub const POW_TABLE_SIZES: [usize; 5] = [16, 32, 64, 128, 256];

/// A whole-frame scene (S1, S2 or S3) with a non-default [`Config`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Variant {
    /// The name printed in the results: the scene, a dash, the changed setting
    /// (`K` power-table entries, `sub` subpixel bits, `persp` perspective-correct every
    /// 2^n pixels).
    pub name: &'static str,
    /// The scene it varies.
    pub scene: Scene,
    /// Its configuration.
    pub config: Config,
}

const fn variant(name: &'static str, scene: Scene, config: Config) -> Variant {
    Variant {
        name,
        scene,
        config,
    }
}

/// The configuration variants, in the order they are run. `S1-K128`, `S2-K128` and `S3-K128`
/// are S1, S2 and S3 (the defaults: their checksums must be equal), run by the variants binary
/// as the controls its other variants compare with: the variants binary holds five
/// instantiations of the library, so the compiler inlines differently there and its counts
/// for the same frame differ slightly from the normative binary's.
pub const VARIANTS: [Variant; 49] = [
    variant("S1-K16", Scene::S1, Config::k(16)),
    variant("S1-K32", Scene::S1, Config::k(32)),
    variant("S1-K64", Scene::S1, Config::k(64)),
    variant("S1-K128", Scene::S1, Config::k(128)),
    variant("S1-K256", Scene::S1, Config::k(256)),
    variant("S1-sub2", Scene::S1, Config::sub(2)),
    variant("S1-sub3", Scene::S1, Config::sub(3)),
    variant("S1-sub6", Scene::S1, Config::sub(6)),
    variant("S1-persp0", Scene::S1, Config::persp(0)),
    variant("S1-persp2", Scene::S1, Config::persp(2)),
    variant("S1-persp3", Scene::S1, Config::persp(3)),
    variant("S1-persp4", Scene::S1, Config::persp(4)),
    variant("S2-K16", Scene::S2, Config::k(16)),
    variant("S2-K32", Scene::S2, Config::k(32)),
    variant("S2-K64", Scene::S2, Config::k(64)),
    variant("S2-K128", Scene::S2, Config::k(128)),
    variant("S2-K256", Scene::S2, Config::k(256)),
    variant("S2-sub2", Scene::S2, Config::sub(2)),
    variant("S2-sub3", Scene::S2, Config::sub(3)),
    variant("S2-sub6", Scene::S2, Config::sub(6)),
    variant("S2-persp0", Scene::S2, Config::persp(0)),
    variant("S2-persp2", Scene::S2, Config::persp(2)),
    variant("S2-persp3", Scene::S2, Config::persp(3)),
    variant("S2-persp4", Scene::S2, Config::persp(4)),
    variant("S2-quad0", Scene::S2, Config::quad(0)),
    variant("S2-quad", Scene::S2, Config::quad(4)),
    variant("S2-quad16", Scene::S2, Config::quad(16)),
    variant("S2-quad-unchecked", Scene::S2, Config::quad(u8::MAX)),
    variant("S3-K128", Scene::S3, Config::k(128)),
    variant("S3-sub2", Scene::S3, Config::sub(2)),
    variant("S3-sub3", Scene::S3, Config::sub(3)),
    variant("S3-sub6", Scene::S3, Config::sub(6)),
    variant("fill-flat", Scene::FillFlat, Config::DEFAULT),
    variant("fill-Gouraud", Scene::FillGouraud, Config::DEFAULT),
    variant("fill-Phong", Scene::FillPhong, Config::DEFAULT),
    variant("fill-Phong-quad", Scene::FillPhong, Config::quad(u8::MAX)),
    variant("S4", Scene::S4, Config::DEFAULT),
    variant("teapot", Scene::Teapot, Config::DEFAULT),
    variant("bunny", Scene::Bunny, Config::DEFAULT),
    variant("wide", Scene::Wide, Config::DEFAULT),
    variant("wide-nodepth", Scene::Wide, Config::skip(Skip::NoDepth)),
    variant(
        "S1-spec0-general",
        Scene::S1,
        Config::skip(Skip::Spec0 { skipped: false }),
    ),
    variant(
        "S1-spec0",
        Scene::S1,
        Config::skip(Skip::Spec0 { skipped: true }),
    ),
    variant(
        "S2-spec0-general",
        Scene::S2,
        Config::skip(Skip::Spec0 { skipped: false }),
    ),
    variant(
        "S2-spec0",
        Scene::S2,
        Config::skip(Skip::Spec0 { skipped: true }),
    ),
    variant("S1-nodepth", Scene::S1, Config::skip(Skip::NoDepth)),
    variant(
        "S1-frame2-full",
        Scene::S1,
        Config::skip(Skip::Frame2 { drawn_only: false }),
    ),
    variant(
        "S1-frame2-drawn",
        Scene::S1,
        Config::skip(Skip::Frame2 { drawn_only: true }),
    ),
    variant("S2-nodepth", Scene::S2, Config::skip(Skip::NoDepth)),
];

/// The light model: OpenGL's (half vector, infinite viewer, global ambient 0.2).
pub fn light_model() -> LightModel {
    LightModel::opengl()
}

/// The light: white, directional, towards (1, 1, 1) in eye space (normalized by the library).
pub fn light() -> Light {
    Light::directional(Vec3::from_bits(1 << 16, 1 << 16, 1 << 16))
}

/// The material: ambient = diffuse = (0.8, 0.3, 0.2), specular 0.5 grey, shininess 32.
pub fn material() -> Material {
    let kd = Rgb::from_f32(0.8, 0.3, 0.2).unwrap_or(Rgb::BLACK);
    Material {
        emission: Rgb::BLACK,
        ambient: kd,
        diffuse: kd,
        specular: Rgb::from_f32(0.5, 0.5, 0.5).unwrap_or(Rgb::BLACK),
        shininess: 32,
    }
}

/// A monotonic counter read at the edges of the timed regions (instructions on the firmware,
/// nanoseconds on the host).
pub trait Clock {
    /// The current count.
    fn now(&mut self) -> u64;
}

/// The measurements of one scene.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Measure {
    /// The whole frame (clear + vertex + raster).
    pub frame: u64,
    /// Colour and depth clears (all bands for the banded scene).
    pub clear: u64,
    /// `Renderer::process`.
    pub vertex: u64,
    /// `Renderer::draw_processed` (all bands for the banded scene).
    pub raster: u64,
    /// `Lighting::prepare`.
    pub prepare: u64,
    /// `Renderer::new`, `set_modelview` (normal matrix) and the projection matrix: per frame
    /// only when the camera or the object moves.
    pub setup: u64,
    /// Non-background pixels.
    pub pixels: u32,
    /// FNV-1a 32 of the image's RGB565 values (each u16 as two bytes, low byte first), rows
    /// top to bottom.
    pub checksum: u32,
    /// What `draw_processed` did (summed over the bands).
    pub stats: DrawStats,
    /// Bytes of the frame's buffers that the scene used: colour and depth (one band's for a
    /// banded scene) and the vertex cache entries of its mesh; for a prepared frame also its
    /// bins and the active triangles it needed (`active` × their size).
    pub buffer_bytes: u32,
    /// Prepared frames: the most triangles carried across a band boundary at once.
    pub active: u32,
}

impl Measure {
    /// Raster instructions per covered pixel, times 100 (0 if no pixel is covered).
    pub fn per_pixel_x100(&self) -> u64 {
        if self.pixels == 0 {
            0
        } else {
            (self.raster * 100 + u64::from(self.pixels) / 2) / u64::from(self.pixels)
        }
    }
}

/// FNV-1a 32 offset basis.
pub const FNV_OFFSET: u32 = 0x811c_9dc5;
const FNV_PRIME: u32 = 0x0100_0193;

/// Continues an FNV-1a 32 hash over pixels (each RGB565 value as two bytes, low first), and
/// counts the non-background ones.
pub fn hash_pixels(mut h: u32, pixels: &[Rgb565], covered: &mut u32) -> u32 {
    for p in pixels {
        let v: u16 = p.into_storage();
        if *p != BACKGROUND {
            *covered += 1;
        }
        for b in v.to_le_bytes() {
            h ^= u32::from(b);
            h = h.wrapping_mul(FNV_PRIME);
        }
    }
    h
}

/// Why a scene could not run (a library call returned an error).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BenchError {
    /// `Lighting::prepare` failed.
    Lighting,
    /// `Renderer::new` failed.
    Renderer,
    /// A buffer was rejected.
    Buffer,
    /// The mesh was rejected.
    Mesh,
    /// `process` or `draw_processed` failed.
    Draw,
}

/// Memory for one run: the colour and depth buffers (a banded scene uses the first band's
/// worth of elements, so band-sized buffers are enough for it) and the vertex cache.
pub struct Buffers<'a> {
    /// `PIXELS` colour pixels (one band's for banded scenes).
    pub color: &'a mut [Rgb565],
    /// `PIXELS` depth values (one band's for banded scenes).
    pub depth: &'a mut [u16],
    /// At least the mesh's vertex count of cache entries.
    pub cache: &'a mut [CachedVertex],
    /// The prepared frames' caches (with and without depth): the sphere's vertex count, for
    /// the scenes that use them.
    pub frame_cache: &'a mut [GouraudVertex],
    /// See `frame_cache`.
    pub frame_cache_nodepth: &'a mut [GouraudVertexNoDepth],
    /// The prepared frames' bins: [`S1_BIN_ENTRIES`] for 8-row bands.
    pub bins: &'a mut [u16],
    /// The triangles a band walker holds: [`S1_ACTIVE_SLOTS`] for S1's bands.
    pub active: &'a mut [ActiveTriangle],
}

/// S1's triangles after culling (each binned once in a prepared frame).
pub const S1_VISIBLE: usize = 264;

/// Bin entries of S1 prepared for 8-row bands: one per visible triangle, two per band, one.
pub const S1_BIN_ENTRIES: usize = S1_VISIBLE + 2 * (HEIGHT as usize).div_ceil(8) + 1;

/// The most triangles a band walker holds at once for S1 in 8-row bands
/// (`BandWalker::peak`: those carried across a band boundary and the one being set up), as
/// measured; the host tests pin it.
pub const S1_ACTIVE: usize = 26;

/// The walker entries the firmware gives S1's bands: the measured [`S1_ACTIVE`] and a margin
/// of four (15 %); past them `draw_band` fails with `ActiveFull` (the scene's `Draw` error).
pub const S1_ACTIVE_SLOTS: usize = S1_ACTIVE + 4;

/// The bytes of `pixels` colour and depth values and `vertices` cache entries.
fn buffer_bytes(pixels: usize, vertices: usize) -> u32 {
    let b = pixels * (core::mem::size_of::<Rgb565>() + core::mem::size_of::<u16>())
        + vertices * core::mem::size_of::<CachedVertex>();
    u32::try_from(b).unwrap_or(u32::MAX)
}

/// Renders `scene` once from its sphere ([`Scene::sphere`]) and measures it.
///
/// Nothing is cached from an earlier call: the lighting is prepared, the renderer set up, the
/// buffers cleared and the vertices processed anew.
#[inline(never)]
pub fn run<C: Clock>(
    scene: Scene,
    buf: &mut Buffers<'_>,
    clock: &mut C,
) -> Result<Measure, BenchError> {
    run_in::<false, C>(scene, buf, clock)
}

/// [`run`], but the scenes drawn from a prepared frame through a renderer of fixed
/// configuration, `Fixed<Gouraud, Linear, D, Directional>` (`D`: the scene's depth test), as a
/// 16 KiB firmware would draw them: it links and stacks only that path, with the same pixels
/// as the run-time renderer (`tests/config.rs` of the library). The `microbit` harness runs
/// [`Scene::S1Band8NoDepth`] so.
#[inline(never)]
pub fn run_fixed<C: Clock>(
    scene: Scene,
    buf: &mut Buffers<'_>,
    clock: &mut C,
) -> Result<Measure, BenchError> {
    run_in::<true, C>(scene, buf, clock)
}

/// [`run`] (`FIXED`: [`run_fixed`]).
#[inline(always)]
fn run_in<const FIXED: bool, C: Clock>(
    scene: Scene,
    buf: &mut Buffers<'_>,
    clock: &mut C,
) -> Result<Measure, BenchError> {
    let (positions, triangles) = scene.sphere();
    // The cost of reading the clock, subtracted from every region.
    let overhead = {
        let a = clock.now();
        let b = clock.now();
        b - a
    };
    let mesh = Mesh::new(positions, positions, triangles).map_err(|_| BenchError::Mesh)?;
    match scene.prepared() {
        Some(with_depth) => run_prepared::<FIXED, C>(scene, with_depth, mesh, buf, clock, overhead),
        None => run_whole(scene, mesh, buf, clock, overhead),
    }
}

/// A scene drawn through `process` and `draw_processed`: whole, or in bands that re-cull
/// every triangle. Out of line, as [`run_prepared`] is.
#[inline(never)]
fn run_whole<C: Clock>(
    scene: Scene,
    mesh: Mesh<'_>,
    buf: &mut Buffers<'_>,
    clock: &mut C,
    overhead: u64,
) -> Result<Measure, BenchError> {
    let positions = mesh.positions();
    let mut m = Measure::default();

    let (model, lights, material) = (light_model(), [light()], material());
    let t0 = clock.now();
    let lighting = Lighting::<LIGHTS>::prepare(&model, &lights, &material);
    let t1 = clock.now();
    m.prepare = (t1 - t0).saturating_sub(overhead);
    let lighting = lighting.map_err(|_| BenchError::Lighting)?;

    let t0 = clock.now();
    let r = renderer(&lighting, scene);
    let t1 = clock.now();
    m.setup = (t1 - t0).saturating_sub(overhead);
    let r = r.map_err(|_| BenchError::Renderer)?;

    let mut covered = 0u32;
    let mut hash = FNV_OFFSET;
    let cache = buf
        .cache
        .get_mut(..positions.len())
        .ok_or(BenchError::Buffer)?;
    if let Some(rows) = scene.band_rows() {
        let pixels = usize::from(WIDTH) * usize::from(rows);
        m.buffer_bytes = buffer_bytes(pixels, positions.len());
        let color = buf.color.get_mut(..pixels).ok_or(BenchError::Buffer)?;
        let depth = buf.depth.get_mut(..pixels).ok_or(BenchError::Buffer)?;
        let mut fb = Framebuffer::band(color, WIDTH, 0..rows).map_err(|_| BenchError::Buffer)?;
        let mut zb = DepthBuffer::new(depth, WIDTH, 0..rows).map_err(|_| BenchError::Buffer)?;
        let t0 = clock.now();
        let done = r.process(&mesh, cache);
        let t1 = clock.now();
        done.map_err(|_| BenchError::Draw)?;
        m.vertex = (t1 - t0).saturating_sub(overhead);
        for band in 0..HEIGHT / rows {
            fb.set_rows(band * rows);
            zb.set_rows(band * rows);
            let t0 = clock.now();
            fb.clear(BACKGROUND);
            zb.clear();
            let t1 = clock.now();
            let stats = r.draw_processed(&mesh, cache, &mut fb, &mut zb);
            let t2 = clock.now();
            let stats = stats.map_err(|_| BenchError::Draw)?;
            m.clear += (t1 - t0).saturating_sub(overhead);
            m.raster += (t2 - t1).saturating_sub(overhead);
            m.stats.triangles += stats.triangles;
            m.stats.rejected += stats.rejected;
            m.stats.culled += stats.culled;
            m.stats.clipped += stats.clipped;
            m.stats.rasterized += stats.rasterized;
            hash = hash_pixels(hash, fb.data(), &mut covered);
        }
        m.frame = m.clear + m.vertex + m.raster;
    } else {
        m.buffer_bytes = buffer_bytes(PIXELS, positions.len());
        let color = buf.color.get_mut(..PIXELS).ok_or(BenchError::Buffer)?;
        let depth = buf.depth.get_mut(..PIXELS).ok_or(BenchError::Buffer)?;
        let mut fb = Framebuffer::new(color, WIDTH, HEIGHT).map_err(|_| BenchError::Buffer)?;
        let mut zb = DepthBuffer::new(depth, WIDTH, 0..HEIGHT).map_err(|_| BenchError::Buffer)?;
        let t0 = clock.now();
        fb.clear(BACKGROUND);
        zb.clear();
        let t1 = clock.now();
        let done = r.process(&mesh, cache);
        let t2 = clock.now();
        let stats = r.draw_processed(&mesh, cache, &mut fb, &mut zb);
        let t3 = clock.now();
        done.map_err(|_| BenchError::Draw)?;
        m.stats = stats.map_err(|_| BenchError::Draw)?;
        m.clear = (t1 - t0).saturating_sub(overhead);
        m.vertex = (t2 - t1).saturating_sub(overhead);
        m.raster = (t3 - t2).saturating_sub(overhead);
        m.frame = (t3 - t0).saturating_sub(overhead);
        hash = hash_pixels(hash, fb.data(), &mut covered);
    }
    m.pixels = covered;
    m.checksum = hash;
    Ok(m)
}

/// The scenes' renderer: S1's camera and viewport, `scene`'s shading, the run-time
/// configuration.
fn renderer<'l>(
    lighting: &'l Lighting<LIGHTS>,
    scene: Scene,
) -> Result<Renderer<'l, LIGHTS>, microshade::pipeline::RenderError> {
    Renderer::new(lighting, WIDTH, HEIGHT).map(|mut r| {
        r.set_modelview(Mat4::translate(Vec3::from_bits(0, 0, -3 << 16)));
        r.projection = Mat4::perspective(45.0, 1.0, 1.0, 10.0);
        r.shading = scene.shading();
        r
    })
}

/// `Lighting::prepare_into`, out of line: the light being prepared then takes stack only
/// while it is.
#[inline(never)]
fn prepare_into(
    lighting: &mut Lighting<LIGHTS>,
    model: &LightModel,
    lights: &[Light],
    material: &Material,
) -> Result<(), microshade::light::LightError> {
    lighting.prepare_into(model, lights, material)
}

/// A scene drawn from a prepared frame ([`Scene::prepared`]), out of line so that the
/// whole-frame path's values take none of its stack. The lighting is prepared in place
/// (`prepare_into`: one `Lighting` on the stack, no moves of it).
#[inline(never)]
fn run_prepared<const FIXED: bool, C: Clock>(
    scene: Scene,
    with_depth: bool,
    mesh: Mesh<'_>,
    buf: &mut Buffers<'_>,
    clock: &mut C,
    overhead: u64,
) -> Result<Measure, BenchError> {
    let mut m = Measure::default();
    let (model, lights, material) = (light_model(), [light()], material());
    let mut lighting = Lighting::<LIGHTS>::empty();
    let t0 = clock.now();
    let done = prepare_into(&mut lighting, &model, &lights, &material);
    let t1 = clock.now();
    m.prepare = (t1 - t0).saturating_sub(overhead);
    done.map_err(|_| BenchError::Lighting)?;
    let rows = scene.band_rows().unwrap_or(HEIGHT);
    let n = mesh.positions().len();
    let b = Band {
        color: &mut *buf.color,
        depth: &mut *buf.depth,
        bins: &mut *buf.bins,
        active: &mut *buf.active,
    };
    if FIXED {
        return if with_depth {
            let cache = buf.frame_cache.get_mut(..n).ok_or(BenchError::Buffer)?;
            banded_fixed::<DepthLess, _, _>(&lighting, mesh, rows, cache, b, clock, overhead, m)
        } else {
            let cache = buf
                .frame_cache_nodepth
                .get_mut(..n)
                .ok_or(BenchError::Buffer)?;
            banded_fixed::<NoDepth, _, _>(&lighting, mesh, rows, cache, b, clock, overhead, m)
        };
    }
    let t0 = clock.now();
    let r = renderer(&lighting, scene).map(|mut r| {
        r.depth_test = with_depth;
        r
    });
    let t1 = clock.now();
    m.setup = (t1 - t0).saturating_sub(overhead);
    let r = r.map_err(|_| BenchError::Renderer)?;
    if with_depth {
        let cache = buf.frame_cache.get_mut(..n).ok_or(BenchError::Buffer)?;
        banded(&r, true, mesh, rows, cache, b, clock, overhead, m)
    } else {
        let cache = buf
            .frame_cache_nodepth
            .get_mut(..n)
            .ok_or(BenchError::Buffer)?;
        banded(&r, false, mesh, rows, cache, b, clock, overhead, m)
    }
}

/// [`banded`] through `Fixed<Gouraud, Linear, D, Directional>` (S1's configuration, depth
/// test `D`), the renderer made in place.
#[allow(clippy::too_many_arguments)]
fn banded_fixed<D: Depth, V: FrameVertex, C: Clock>(
    lighting: &Lighting<LIGHTS>,
    mesh: Mesh<'_>,
    rows: u16,
    cache: &mut [V],
    b: Band<'_>,
    clock: &mut C,
    overhead: u64,
    mut m: Measure,
) -> Result<Measure, BenchError> {
    let t0 = clock.now();
    let f = Renderer::with_config(
        lighting,
        WIDTH,
        HEIGHT,
        Fixed::<Gouraud, Linear, D, Directional>::NEW,
    );
    let mut f = match f {
        Ok(f) => f,
        Err(_) => return Err(BenchError::Renderer),
    };
    f.set_modelview(Mat4::translate(Vec3::from_bits(0, 0, -3 << 16)));
    f.projection = Mat4::perspective(45.0, 1.0, 1.0, 10.0);
    let t1 = clock.now();
    m.setup = (t1 - t0).saturating_sub(overhead);
    banded(&f, D::TEST, mesh, rows, cache, b, clock, overhead, m)
}

/// The buffers of a banded frame besides its vertex cache.
struct Band<'a> {
    color: &'a mut [Rgb565],
    depth: &'a mut [u16],
    bins: &'a mut [u16],
    active: &'a mut [ActiveTriangle],
}

/// Draws a prepared frame in bands of `rows` through a vertex cache of `V`, each band sent
/// to the checksum as a display driver would receive it; with a depth band if the renderer's
/// depth test is on.
#[allow(clippy::too_many_arguments)]
#[inline(never)]
fn banded<V: FrameVertex, C: Clock, K: PipelineConfig>(
    r: &Renderer<'_, LIGHTS, 128, K>,
    depth_test: bool,
    mesh: Mesh<'_>,
    rows: u16,
    cache: &mut [V],
    buf: Band<'_>,
    clock: &mut C,
    overhead: u64,
    mut m: Measure,
) -> Result<Measure, BenchError> {
    let pixels = usize::from(WIDTH) * usize::from(rows);
    let color = buf.color.get_mut(..pixels).ok_or(BenchError::Buffer)?;
    let mut fb = Framebuffer::band(color, WIDTH, 0..rows).map_err(|_| BenchError::Buffer)?;
    let mut zb = if depth_test {
        let depth = buf.depth.get_mut(..pixels).ok_or(BenchError::Buffer)?;
        Some(DepthBuffer::new(depth, WIDTH, 0..rows).map_err(|_| BenchError::Buffer)?)
    } else {
        None
    };
    let cache_bytes = core::mem::size_of_val(cache);
    let t0 = clock.now();
    let frame = r.prepare_frame(mesh, rows, cache, buf.bins);
    let t1 = clock.now();
    let frame = frame.map_err(|_| BenchError::Draw)?;
    m.vertex = (t1 - t0).saturating_sub(overhead);
    let mut walker = BandWalker::new(buf.active);
    let (mut covered, mut hash) = (0u32, FNV_OFFSET);
    for band in 0..frame.bands() {
        let start = frame.rows(band).start;
        fb.set_rows(start);
        let t0 = clock.now();
        fb.clear(BACKGROUND);
        if let Some(zb) = zb.as_mut() {
            zb.set_rows(start);
            zb.clear();
        }
        let t1 = clock.now();
        let done = r.draw_band(&frame, &mut walker, band, &mut fb, zb.as_mut());
        let t2 = clock.now();
        done.map_err(|_| BenchError::Draw)?;
        m.clear += (t1 - t0).saturating_sub(overhead);
        m.raster += (t2 - t1).saturating_sub(overhead);
        // The sink: the band's pixels as they would go to the display, into the checksum.
        hash = hash_pixels(hash, fb.data(), &mut covered);
    }
    m.frame = m.clear + m.vertex + m.raster;
    m.stats = frame.stats();
    m.active = walker.peak() as u32;
    let depth_bytes = if depth_test { pixels * 2 } else { 0 };
    let bytes = pixels * core::mem::size_of::<Rgb565>()
        + depth_bytes
        + cache_bytes
        + (m.stats.rasterized as usize + 2 * usize::from(frame.bands()) + 1) * 2
        + walker.peak() * core::mem::size_of::<ActiveTriangle>();
    m.buffer_bytes = u32::try_from(bytes).unwrap_or(u32::MAX);
    m.pixels = covered;
    m.checksum = hash;
    Ok(m)
}

/// The light capacity of the variants' lighting (S4 has three lights).
pub const VARIANT_LIGHTS: usize = 4;

/// What a variant draws: mesh, model-view, lights, material, light model and culling.
struct Staging<'a> {
    positions: &'a [Vec3],
    normals: &'a [Vec3],
    triangles: &'a [[u16; 3]],
    modelview: Mat4,
    lights: [Light; 3],
    count: usize,
    material: Material,
    model: LightModel,
    cull: Cull,
}

/// A white-ish directional key light from the upper left front.
fn key_light() -> Light {
    let mut l = Light::directional(Vec3::from_bits(-(1 << 16), 1 << 16, 1 << 16));
    l.diffuse = Rgb::from_f32(0.9, 0.9, 0.85).unwrap_or(Rgb::WHITE);
    l
}

/// An attenuated point light at `at` (eye space, 16.16 bits) of colour `c`.
fn point_light(at: [i32; 3], c: [f32; 3]) -> Light {
    let mut l = Light::point(Vec3::from_bits(at[0], at[1], at[2]));
    l.diffuse = Rgb::from_f32(c[0], c[1], c[2]).unwrap_or(Rgb::WHITE);
    l.specular = l.diffuse;
    l.attenuation = Attenuation::from_f32(0.3, 0.15, 0.1).unwrap_or_default();
    l
}

/// A spot light at `at` aimed at the scenes' centre (0, 0, −3).
fn spot_light(at: [i32; 3], cutoff: f32, exponent: u8) -> Light {
    let d = Vec3::from_bits(-at[0], -at[1], (-3 << 16) - at[2]);
    // The cutoff is a finite constant: `from_degrees` fails only for NaN.
    let Ok(spot) = Spot::from_degrees(d, exponent, cutoff) else {
        return light();
    };
    let mut l = Light::spot(Vec3::from_bits(at[0], at[1], at[2]), spot);
    l.diffuse = Rgb::from_f32(1.0, 0.95, 0.8).unwrap_or(Rgb::WHITE);
    l
}

/// A plastic material: ambient = diffuse, a white highlight.
fn plastic(r: f32, g: f32, b: f32, shininess: u8) -> Material {
    let k = Rgb::from_f32(r, g, b).unwrap_or(Rgb::BLACK);
    Material {
        emission: Rgb::BLACK,
        ambient: k,
        diffuse: k,
        specular: Rgb::from_f32(0.6, 0.6, 0.6).unwrap_or(Rgb::BLACK),
        shininess,
    }
}

/// The model-view that centres `positions` at (0, 0, −3) with a largest extent of 2 (the S1
/// sphere's), turned by `yaw` degrees about y. `f32` arithmetic rounds alike everywhere.
fn fit(positions: &[Vec3], yaw: f32) -> Mat4 {
    let (mut lo, mut hi) = ([i32::MAX; 3], [i32::MIN; 3]);
    for p in positions {
        for (i, v) in [p.x, p.y, p.z].map(|c| c.to_bits()).into_iter().enumerate() {
            lo[i] = lo[i].min(v);
            hi[i] = hi[i].max(v);
        }
    }
    let ext = (0..3)
        .map(|i| hi[i].saturating_sub(lo[i]))
        .max()
        .unwrap_or(1)
        .max(1);
    let s = 2.0 * 65536.0 / ext as f32;
    let c = Vec3::from_bits(
        -((lo[0] / 2) + (hi[0] / 2)),
        -((lo[1] / 2) + (hi[1] / 2)),
        -((lo[2] / 2) + (hi[2] / 2)),
    );
    Mat4::translate(Vec3::from_bits(0, 0, -3 << 16))
        .mul(&Mat4::rotate(yaw, [0.0, 1.0, 0.0]))
        .mul(&Mat4::scale(
            Vec3::from_f32(s, s, s).unwrap_or(Vec3::from_bits(1 << 16, 1 << 16, 1 << 16)),
        ))
        .mul(&Mat4::translate(c))
}

fn staging(scene: Scene) -> Staging<'static> {
    let (positions, triangles) = scene.sphere();
    let sphere = Staging {
        positions,
        normals: positions,
        triangles,
        modelview: Mat4::translate(Vec3::from_bits(0, 0, -3 << 16)),
        lights: [light(); 3],
        count: 1,
        material: material(),
        model: light_model(),
        cull: Cull::Back,
    };
    match scene {
        Scene::FillFlat | Scene::FillGouraud | Scene::FillPhong => Staging {
            positions: &FILL_POSITIONS,
            normals: &FILL_POSITIONS,
            triangles: &FILL_TRIANGLES,
            ..sphere
        },
        Scene::S4 => Staging {
            lights: [
                light(),
                point_light([98_304, -65_536, -98_304], [0.3, 0.4, 1.0]),
                spot_light([-98_304, 98_304, -65_536], 20.0, 8),
            ],
            count: 3,
            ..sphere
        },
        Scene::Teapot => Staging {
            positions: &meshes::TEAPOT_POSITIONS,
            normals: &meshes::TEAPOT_NORMALS,
            triangles: &meshes::TEAPOT_TRIANGLES,
            modelview: fit(&meshes::TEAPOT_POSITIONS, -30.0),
            lights: [
                key_light(),
                spot_light([98_304, 98_304, -65_536], 25.0, 4),
                light(),
            ],
            count: 2,
            material: plastic(0.85, 0.75, 0.3, 48),
            model: LightModel::opengl(),
            cull: Cull::None,
        },
        Scene::Wide => Staging {
            positions: &WIDE_POSITIONS,
            normals: &WIDE_NORMALS,
            triangles: &FILL_TRIANGLES,
            modelview: Mat4::IDENTITY,
            ..sphere
        },
        Scene::Bunny => Staging {
            positions: &meshes::BUNNY_POSITIONS,
            normals: &meshes::BUNNY_NORMALS,
            triangles: &meshes::BUNNY_TRIANGLES,
            modelview: fit(&meshes::BUNNY_POSITIONS, 20.0),
            lights: [
                key_light(),
                point_light([65_536, 65_536, -65_536], [0.6, 0.6, 0.9]),
                light(),
            ],
            count: 2,
            material: plastic(0.75, 0.7, 0.65, 24),
            model: LightModel {
                two_sided: true,
                ..LightModel::classical()
            },
            cull: Cull::None,
        },
        _ => sphere,
    }
}

/// [`run`] for a configuration variant: the same measured frame (whole frame only), with the
/// variant's power-table size, subpixel bits and interpolation. A power-table size outside
/// [`POW_TABLE_SIZES`] is a [`BenchError::Lighting`].
///
/// [`run`] itself is left as it was, so that the normative scenes' machine code does not
/// change; `S1-K128` and `S2-K128` (the defaults) must give S1's and S2's pixels.
#[inline(never)]
pub fn run_variant<C: Clock>(
    variant: &Variant,
    buf: &mut Buffers<'_>,
    clock: &mut C,
) -> Result<Measure, BenchError> {
    let (s, c) = (variant.scene, variant.config);
    match c.pow_entries {
        16 => frame::<C, 16>(s, c, buf, clock),
        32 => frame::<C, 32>(s, c, buf, clock),
        64 => frame::<C, 64>(s, c, buf, clock),
        128 => frame::<C, 128>(s, c, buf, clock),
        256 => frame::<C, 256>(s, c, buf, clock),
        _ => Err(BenchError::Lighting),
    }
}

/// The whole-frame path of [`run`] with `K`-entry power tables and `config`'s subpixel bits
/// and interpolation (`config.pow_entries` is not read: `K` is).
#[inline(always)]
fn frame<C: Clock, const K: usize>(
    scene: Scene,
    config: Config,
    buf: &mut Buffers<'_>,
    clock: &mut C,
) -> Result<Measure, BenchError> {
    if scene.band_rows().is_some() {
        return Err(BenchError::Buffer);
    }
    let st = staging(scene);
    let (width, height) = scene.size();
    let overhead = {
        let a = clock.now();
        let b = clock.now();
        b - a
    };
    let mut m = Measure::default();
    let mesh = Mesh::new(st.positions, st.normals, st.triangles).map_err(|_| BenchError::Mesh)?;

    let mut material = st.material;
    if let Skip::Spec0 { .. } = config.skip {
        material.specular = Rgb::BLACK;
    }
    let lights = &st.lights[..st.count];
    let t0 = clock.now();
    let lighting = match config.skip {
        Skip::Spec0 { skipped: false } => {
            let mut l = Lighting::<VARIANT_LIGHTS, K>::empty();
            l.prepare_into_unskipped(&st.model, lights, &material)
                .map(|()| l)
        }
        _ => Lighting::<VARIANT_LIGHTS, K>::prepare(&st.model, lights, &material),
    };
    let t1 = clock.now();
    m.prepare = (t1 - t0).saturating_sub(overhead);
    let lighting = lighting.map_err(|_| BenchError::Lighting)?;

    let t0 = clock.now();
    let r = Renderer::new(&lighting, width, height).and_then(|mut r| {
        r.set_modelview(st.modelview);
        r.projection = Mat4::perspective(45.0, 1.0, 1.0, 10.0);
        r.shading = scene.shading();
        r.cull = st.cull;
        r.set_viewport(width, height, u32::from(config.subpixel_bits))?;
        r.interpolation = config.interpolation;
        r.phong = config.phong;
        r.depth_test = config.skip != Skip::NoDepth;
        Ok(r)
    });
    let t1 = clock.now();
    m.setup = (t1 - t0).saturating_sub(overhead);
    let r = r.map_err(|_| BenchError::Renderer)?;

    let depth_pixels = if config.skip == Skip::NoDepth {
        usize::from(width)
    } else {
        PIXELS
    };
    let depth = buf
        .depth
        .get_mut(..depth_pixels)
        .ok_or(BenchError::Buffer)?;
    let zb = if config.skip == Skip::NoDepth {
        DepthBuffer::shared_row(depth, width, 0..height)
    } else {
        DepthBuffer::new(depth, width, 0..height)
    }
    .map_err(|_| BenchError::Buffer)?;
    let cache = &mut *buf.cache;
    let mut m = if let Skip::Frame2 { drawn_only } = config.skip {
        // Only these frames pay for recording rows.
        let fb =
            Framebuffer::tracked(&mut *buf.color, width, height).map_err(|_| BenchError::Buffer)?;
        let clear = |fb: &mut Framebuffer<'_, Rgb565, true>, zb: &mut DepthBuffer<'_>| {
            if drawn_only {
                let drawn = fb.drawn_rows();
                fb.clear_drawn(BACKGROUND);
                zb.clear_rows(&drawn);
            } else {
                fb.clear(BACKGROUND);
                zb.clear();
            }
        };
        timed(&r, &mesh, cache, fb, zb, true, clear, clock, overhead, m)?
    } else {
        let fb =
            Framebuffer::new(&mut *buf.color, width, height).map_err(|_| BenchError::Buffer)?;
        let clear = |fb: &mut Framebuffer<'_, Rgb565>, zb: &mut DepthBuffer<'_>| {
            fb.clear(BACKGROUND);
            zb.clear();
        };
        timed(&r, &mesh, cache, fb, zb, false, clear, clock, overhead, m)?
    };
    m.buffer_bytes = buffer_bytes(PIXELS, st.positions.len())
        - u32::try_from((PIXELS - depth_pixels) * core::mem::size_of::<u16>()).unwrap_or(0);
    Ok(m)
}

/// The timed part of [`frame`]: `clear`, `process`, `draw_processed`, after an untimed first
/// frame if `twice` (the frame a second one clears).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn timed<C: Clock, const K: usize, const TRACK: bool>(
    r: &Renderer<'_, VARIANT_LIGHTS, K>,
    mesh: &Mesh<'_>,
    cache: &mut [CachedVertex],
    mut fb: Framebuffer<'_, Rgb565, TRACK>,
    mut zb: DepthBuffer<'_>,
    twice: bool,
    clear: impl Fn(&mut Framebuffer<'_, Rgb565, TRACK>, &mut DepthBuffer<'_>),
    clock: &mut C,
    overhead: u64,
    mut m: Measure,
) -> Result<Measure, BenchError> {
    if twice {
        fb.clear(BACKGROUND);
        zb.clear();
        r.draw_mesh(mesh, cache, &mut fb, &mut zb)
            .map_err(|_| BenchError::Draw)?;
    }
    let t0 = clock.now();
    clear(&mut fb, &mut zb);
    let t1 = clock.now();
    let done = r.process(mesh, cache);
    let t2 = clock.now();
    let stats = r.draw_processed(mesh, cache, &mut fb, &mut zb);
    let t3 = clock.now();
    done.map_err(|_| BenchError::Draw)?;
    m.stats = stats.map_err(|_| BenchError::Draw)?;
    m.clear = (t1 - t0).saturating_sub(overhead);
    m.vertex = (t2 - t1).saturating_sub(overhead);
    m.raster = (t3 - t2).saturating_sub(overhead);
    m.frame = (t3 - t0).saturating_sub(overhead);
    let mut covered = 0u32;
    m.checksum = hash_pixels(FNV_OFFSET, fb.data(), &mut covered);
    m.pixels = covered;
    Ok(m)
}
