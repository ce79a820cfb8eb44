//! Rendering a scene through the library's OpenGL-style immediate [`Context`]: the scene's
//! keys become the GL calls they are named after, in the order a GL program makes them.

use embedded_graphics_core::pixelcolor::raw::RawU16;
use embedded_graphics_core::pixelcolor::{Rgb565, Rgb888, RgbColor};
use embedded_graphics_core::prelude::RawData;

use microshade::gl::{self, Context, MatrixMode, Primitive};
use microshade::light::{
    Attenuation, Light, LightModel, LightPosition, Material, Specular, Spot, Viewer,
};
use microshade::math::{Rgb, Vec3};
use microshade::pipeline::{Cull, DrawStats, FrontFace as LibFrontFace, Interpolation};
use microshade::target::{DepthBuffer, Framebuffer, Pixel};

use crate::image::RgbImage;
use crate::meshdata::MeshData;
use crate::scene::{
    AttenuationForm, CullFace, FrontFace, InterpolationMode, LightModelSpec, LightSpec,
    MaterialSpec, Projection, Scene, ShadeModel, SpecularForm, Transform,
};
use crate::Error;

fn rgb(key: &str, c: [f32; 3]) -> Result<Rgb, Error> {
    Rgb::from_f32(c[0], c[1], c[2]).map_err(|_| Error::input(format!("{key}: bad colour {c:?}")))
}

fn vec3(key: &str, v: [f32; 3]) -> Result<Vec3, Error> {
    Vec3::from_f32(v[0], v[1], v[2])
        .map_err(|_| Error::input(format!("{key}: {v:?} is not finite or outside ±32768")))
}

/// `glLightModel` plus the library's model options.
pub fn light_model(s: &LightModelSpec) -> Result<LightModel, Error> {
    Ok(LightModel {
        global_ambient: rgb("light_model.ambient", s.ambient)?,
        viewer: if s.local_viewer {
            Viewer::Local
        } else {
            Viewer::Infinite
        },
        two_sided: s.two_side,
        specular: match s.specular {
            SpecularForm::HalfVector => Specular::HalfVector,
            SpecularForm::Reflection => Specular::Reflection,
        },
        clamp_attenuation: s.attenuation == AttenuationForm::Clamped,
        spot_on_directional: s.spot_on_directional,
    })
}

/// `glMaterial`.
pub fn material(s: &MaterialSpec) -> Result<Material, Error> {
    Ok(Material {
        emission: rgb("material.emission", s.emission)?,
        ambient: rgb("material.ambient", s.ambient)?,
        diffuse: rgb("material.diffuse", s.diffuse)?,
        specular: rgb("material.specular", s.specular)?,
        shininess: s.shininess,
    })
}

/// The light as `glLight` receives it (before the model-view transform).
pub fn light(i: usize, s: &LightSpec) -> Result<Light, Error> {
    let key = |k: &str| format!("light[{i}].{k}");
    let [x, y, z, w] = s.position;
    let position = if w == 0.0 {
        LightPosition::Directional(vec3(&key("position"), [x, y, z])?)
    } else {
        LightPosition::Positional(vec3(&key("position"), [x / w, y / w, z / w])?)
    };
    let attenuation = Attenuation::from_f32(
        s.constant_attenuation,
        s.linear_attenuation,
        s.quadratic_attenuation,
    )
    .map_err(|_| Error::input(key("*_attenuation: coefficients must be in [0, 65536)")))?;
    let spot = if s.spot_cutoff == 180.0 {
        None
    } else {
        let d = vec3(&key("spot_direction"), s.spot_direction)?;
        Some(
            Spot::from_degrees(d, s.spot_exponent, s.spot_cutoff)
                .map_err(|_| Error::input(key("spot_cutoff: not a number")))?,
        )
    };
    Ok(Light {
        position,
        ambient: rgb(&key("ambient"), s.ambient)?,
        diffuse: rgb(&key("diffuse"), s.diffuse)?,
        specular: rgb(&key("specular"), s.specular)?,
        attenuation,
        spot,
    })
}

/// The library's shade model.
pub fn shade_model(s: ShadeModel) -> gl::ShadeModel {
    match s {
        ShadeModel::Smooth => gl::ShadeModel::Smooth,
        ShadeModel::Flat => gl::ShadeModel::Flat,
        ShadeModel::Phong => gl::ShadeModel::Phong,
    }
}

/// The library's culling.
pub fn cull(c: CullFace) -> Cull {
    match c {
        CullFace::None => Cull::None,
        CullFace::Back => Cull::Back,
        CullFace::Front => Cull::Front,
        // The library has no such mode: `render` draws no triangle at all instead.
        CullFace::FrontAndBack => Cull::None,
    }
}

/// The library's front-face winding.
pub fn front_face(f: FrontFace) -> LibFrontFace {
    match f {
        FrontFace::Ccw => LibFrontFace::Ccw,
        FrontFace::Cw => LibFrontFace::Cw,
    }
}

/// The library's interpolation.
pub fn interpolation(scene: &Scene) -> Interpolation {
    match scene.interpolation {
        InterpolationMode::Linear => Interpolation::Linear,
        InterpolationMode::Perspective => Interpolation::Perspective {
            log2_step: scene.perspective_step,
        },
    }
}

fn gl_err(what: &str) -> impl Fn(gl::GlError) -> Error + '_ {
    move |e| Error::input(format!("the library refused {what}: {e:?}"))
}

/// The framebuffer format a scene is rendered into.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum Format {
    /// 8 bits per channel.
    #[default]
    Rgb888,
    /// 5-6-5 bits, as most SPI TFTs take them.
    Rgb565,
}

/// One rendered frame.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Frame {
    /// The image in 8 bits (RGB565 expanded by bit replication).
    pub image: RgbImage,
    /// The RGB565 pixels, row-major from the top (empty for [`Format::Rgb888`]).
    pub raw565: Vec<u16>,
    /// What the pipeline did.
    pub stats: DrawStats,
    /// Pixels that differ from the clear colour (in the framebuffer's own format).
    pub covered: usize,
}

/// An RGB565 pixel in 8 bits by bit replication (`r8 = r5 << 3 | r5 >> 2`, …), as
/// `../shared/bench/S1.md` expands it.
pub fn expand_565(p: u16) -> [u8; 3] {
    let (r, g, b) = ((p >> 11) as u8, ((p >> 5) & 63) as u8, (p & 31) as u8);
    [r << 3 | r >> 2, g << 2 | g >> 4, b << 3 | b >> 2]
}

/// The clear colour in RGB565 by GL's rule, `floor(c·31 + 0.5)` (63 for green).
fn clear_565(c: [f32; 3]) -> Rgb565 {
    let q = |v: f32, m: f32| (v.clamp(0.0, 1.0) * m + 0.5).floor() as u8;
    Rgb565::new(q(c[0], 31.0), q(c[1], 63.0), q(c[2], 31.0))
}

/// Renders one frame of `scene` in `format`, with the model turned by `turn_degrees` about
/// its own y axis (a rotation after the scene's transforms; 0 leaves the scene as it is).
pub fn render_frame(
    scene: &Scene,
    mesh: &MeshData,
    format: Format,
    turn_degrees: f32,
) -> Result<Frame, Error> {
    let turned;
    let scene = if turn_degrees == 0.0 {
        scene
    } else {
        let mut s = scene.clone();
        s.transforms
            .push(Transform::Rotate([turn_degrees, 0.0, 1.0, 0.0]));
        turned = s;
        &turned
    };
    let (w, h) = (scene.image.width, scene.image.height);
    match format {
        Format::Rgb888 => {
            let c = rgb("image.clear", scene.image.clear)?.to_rgb888();
            let clear = Rgb888::new(c[0], c[1], c[2]);
            let (px, stats) = draw(scene, mesh, clear)?;
            Ok(Frame {
                covered: px.iter().filter(|&&p| p != clear).count(),
                image: RgbImage {
                    width: w,
                    height: h,
                    pixels: px.iter().map(|p| [p.r(), p.g(), p.b()]).collect(),
                },
                raw565: Vec::new(),
                stats,
            })
        }
        Format::Rgb565 => {
            let clear = clear_565(scene.image.clear);
            let (px, stats) = draw(scene, mesh, clear)?;
            let raw: Vec<u16> = px.iter().map(|&p| RawU16::from(p).into_inner()).collect();
            Ok(Frame {
                covered: px.iter().filter(|&&p| p != clear).count(),
                image: RgbImage {
                    width: w,
                    height: h,
                    pixels: raw.iter().map(|&p| expand_565(p)).collect(),
                },
                raw565: raw,
                stats,
            })
        }
    }
}

/// Renders `mesh` under `scene`'s state into an RGB888 image (see [`render_frame`] for the
/// other formats).
pub fn render(scene: &Scene, mesh: &MeshData) -> Result<(RgbImage, DrawStats), Error> {
    render_frame(scene, mesh, Format::Rgb888, 0.0).map(|f| (f.image, f.stats))
}

/// Renders `mesh` under `scene`'s state into a fresh framebuffer cleared to `clear`, issuing
/// the GL calls in a GL program's order: projection; `gluLookAt`; light model, material and
/// lights (so light positions and spot directions are transformed by the view matrix only:
/// world space); the model transforms; the switches; then `glBegin(GL_TRIANGLES)`, a
/// `glNormal` and a `glVertex` per corner, and `glEnd`.
fn draw<P: Pixel>(scene: &Scene, mesh: &MeshData, clear: P) -> Result<(Vec<P>, DrawStats), Error> {
    let (w, h) = (scene.image.width, scene.image.height);
    let n = usize::from(w) * usize::from(h);
    let mut px = vec![clear; n];
    let mut zb = vec![0u16; n];
    let mut fb =
        Framebuffer::new(&mut px, w, h).map_err(|e| Error::input(format!("framebuffer: {e:?}")))?;
    fb.clear(clear);
    let mut depth = DepthBuffer::new(&mut zb, w, 0..h)
        .map_err(|e| Error::input(format!("depth buffer: {e:?}")))?;
    depth.clear();
    let stats = {
        let mut c: Context<_> = Context::new(&mut fb, &mut depth, w, h);
        // Snapped as a firmware's `Renderer::new` snaps (4 bits), so that the preview is the
        // firmware's frame, bit for bit, rather than the finer snapping GL programs get.
        c.subpixel_bits(Some(4)).map_err(gl_err("subpixel_bits"))?;
        c.matrix_mode(MatrixMode::Projection)
            .map_err(gl_err("glMatrixMode"))?;
        c.load_identity().map_err(gl_err("glLoadIdentity"))?;
        match &scene.camera.projection {
            Projection::Identity => {}
            Projection::Perspective(p) => c
                .perspective(
                    p.fovy,
                    p.aspect.unwrap_or(scene.image_aspect()),
                    p.near,
                    p.far,
                )
                .map_err(gl_err("gluPerspective"))?,
            Projection::Frustum(p) => c
                .frustum(p.left, p.right, p.bottom, p.top, p.near, p.far)
                .map_err(gl_err("glFrustum"))?,
            Projection::Ortho(p) => c
                .ortho(p.left, p.right, p.bottom, p.top, p.near, p.far)
                .map_err(gl_err("glOrtho"))?,
        }
        c.matrix_mode(MatrixMode::ModelView)
            .map_err(gl_err("glMatrixMode"))?;
        c.load_identity().map_err(gl_err("glLoadIdentity"))?;
        if let Some(l) = &scene.camera.look_at {
            c.look_at(l.eye, l.center, l.up)
                .map_err(gl_err("gluLookAt"))?;
        }
        c.light_model(light_model(&scene.light_model)?)
            .map_err(gl_err("glLightModel"))?;
        c.material(material(&scene.material)?)
            .map_err(gl_err("glMaterial"))?;
        for (i, l) in scene.lights.iter().enumerate() {
            c.light(i, Some(light(i, l)?)).map_err(gl_err("glLight"))?;
        }
        for (i, t) in scene.transforms.iter().enumerate() {
            let r = match *t {
                Transform::Translate([x, y, z]) => c.translate(x, y, z),
                Transform::Rotate([a, x, y, z]) => c.rotate(a, x, y, z),
                Transform::Scale([x, y, z]) => c.scale(x, y, z),
            };
            r.map_err(|e| Error::input(format!("transform[{i}]: the library refused it: {e:?}")))?;
        }
        c.shade_model(shade_model(scene.shade_model))
            .map_err(gl_err("glShadeModel"))?;
        c.cull_face(cull(scene.cull_face))
            .map_err(gl_err("glCullFace"))?;
        c.front_face(front_face(scene.front_face))
            .map_err(gl_err("glFrontFace"))?;
        c.set_depth_test(scene.image.depth)
            .map_err(gl_err("glEnable(GL_DEPTH_TEST)"))?;
        c.interpolation(interpolation(scene))
            .map_err(gl_err("glHint"))?;
        c.set_lighting(true)
            .map_err(gl_err("glEnable(GL_LIGHTING)"))?;

        if scene.cull_face == CullFace::FrontAndBack {
            // GL_FRONT_AND_BACK culls every polygon; the library has no such mode, so the
            // triangles are counted as culled without being sent.
            let count = u32::try_from(mesh.triangles.len()).unwrap_or(u32::MAX);
            DrawStats {
                triangles: count,
                culled: count,
                ..DrawStats::default()
            }
        } else {
            c.begin(Primitive::Triangles).map_err(gl_err("glBegin"))?;
            for t in &mesh.triangles {
                for &i in t {
                    let i = usize::from(i);
                    c.normal_v(mesh.normals[i]);
                    c.vertex_v(mesh.positions[i]).map_err(gl_err("glVertex"))?;
                }
            }
            c.end().map_err(gl_err("glEnd"))?;
            if let Some(e) = c.get_error() {
                return Err(gl_err("a call")(e));
            }
            c.stats()
        }
    };
    Ok((px, stats))
}
