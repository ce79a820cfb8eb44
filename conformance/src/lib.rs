//! Conformance of microshade against OpenGL itself: each [`Scene`] is rendered by Mesa's
//! fixed-function pipeline (through OSMesa, [`mesa`]) and by microshade with the same state,
//! and the two frames are compared in RGB565 ([`compare`]).
//!
//! Both renderers receive exactly the same numbers: the scene is described in microshade's
//! fixed-point formats, and GL gets those values converted exactly to `f32` (16.16 positions
//! and matrix entries, Q15 colours, 16.16 attenuation coefficients; the spot cutoff as the
//! angle whose cosine is microshade's Q15 cosine). What remains is the difference between the
//! two pipelines, not between two roundings of the inputs.

pub mod mesa;
pub mod scenes;

use embedded_graphics_core::pixelcolor::{Rgb565, RgbColor};
use microshade::geometry::Mesh;
use microshade::light::Light;
use microshade::light::{LightModel, LightPosition, Lighting, Material, Specular, Viewer};
use microshade::math::{Rgb, Vec3};
use microshade::pipeline::{
    CachedVertex, Cull, FlatNormal, FrontFace, Interpolation, Renderer, Shading,
};
use microshade::target::{DepthBuffer, Framebuffer};
use microshade::transform::Mat4;

/// One GL 1.x fixed-function frame, in microshade's formats.
#[derive(Clone, Debug)]
pub struct Scene {
    /// Short name for reports.
    pub name: &'static str,
    /// Image size.
    pub width: u16,
    /// Image size.
    pub height: u16,
    /// Object-space positions.
    pub positions: Vec<Vec3>,
    /// Object-space normals.
    pub normals: Vec<Vec3>,
    /// Triangles (indices), in drawing order.
    pub triangles: Vec<[u16; 3]>,
    /// Model-view matrix.
    pub modelview: Mat4,
    /// Projection matrix.
    pub projection: Mat4,
    /// Lights in eye space.
    pub lights: Vec<Light>,
    /// Material (front and back).
    pub material: Material,
    /// Light model: must be OpenGL's form (half vector, unclamped attenuation, spots on
    /// directional lights), with any viewer, sidedness and global ambient.
    pub model: LightModel,
    /// Flat (provoking vertex, as GL) or Gouraud.
    pub shading: Shading,
    /// Face culling.
    pub cull: Cull,
    /// Front-face winding.
    pub front_face: FrontFace,
}

/// An RGB565 frame with its coverage, row 0 at the top.
pub struct Frame {
    /// Width.
    pub width: usize,
    /// Height.
    pub height: usize,
    /// Levels (r5, g6, b5).
    pub levels: Vec<[u8; 3]>,
    /// Whether the pixel was drawn.
    pub covered: Vec<bool>,
}

fn col(c: Rgb) -> [f32; 4] {
    let [r, g, b] = c.to_f32();
    [r, g, b, 1.0]
}

fn vec3(v: Vec3) -> [f32; 3] {
    v.to_f32()
}

/// GL's column-major array of a matrix (16.16 entries are exact in `f32` below 256).
fn gl_matrix(m: &Mat4) -> [f32; 16] {
    let r = m.to_f32();
    core::array::from_fn(|i| r[i % 4][i / 4])
}

impl Scene {
    /// The scene as GL state.
    pub fn to_gl(&self) -> mesa::GlScene {
        let lights = self
            .lights
            .iter()
            .map(|l| {
                let position = match l.position {
                    LightPosition::Directional(d) => {
                        let [x, y, z] = vec3(d);
                        [x, y, z, 0.0]
                    }
                    LightPosition::Positional(p) => {
                        let [x, y, z] = vec3(p);
                        [x, y, z, 1.0]
                    }
                };
                let (spot_direction, spot_exponent, spot_cutoff) = match l.spot {
                    Some(s) => {
                        // The angle whose cosine is the stored Q15 cosine: GL's cone is then
                        // the one microshade tests.
                        let c = s.cos_cutoff.to_num::<f64>().clamp(0.0, 1.0);
                        let deg = c.acos().to_degrees() as f32;
                        (vec3(s.direction), f32::from(s.exponent.min(128)), deg)
                    }
                    None => ([0.0, 0.0, -1.0], 0.0, 180.0),
                };
                let a = l.attenuation;
                mesa::GlLight {
                    position,
                    ambient: col(l.ambient),
                    diffuse: col(l.diffuse),
                    specular: col(l.specular),
                    spot_direction,
                    spot_exponent,
                    spot_cutoff,
                    attenuation: [a.constant.to_num(), a.linear.to_num(), a.quadratic.to_num()],
                }
            })
            .collect();
        let m = &self.material;
        mesa::GlScene {
            width: self.width,
            height: self.height,
            projection: gl_matrix(&self.projection),
            modelview: gl_matrix(&self.modelview),
            lights,
            global_ambient: col(self.model.global_ambient),
            local_viewer: self.model.viewer == Viewer::Local,
            two_side: self.model.two_sided,
            material: mesa::GlMaterial {
                emission: col(m.emission),
                ambient: col(m.ambient),
                diffuse: col(m.diffuse),
                specular: col(m.specular),
                shininess: f32::from(m.shininess.min(128)),
            },
            smooth: self.shading != Shading::Flat,
            normalize: true,
            cull: match self.cull {
                Cull::None => None,
                Cull::Back => Some(mesa::face::BACK),
                Cull::Front => Some(mesa::face::FRONT),
            },
            front_ccw: self.front_face == FrontFace::Ccw,
            triangles: self
                .triangles
                .iter()
                .map(|t| {
                    t.map(|i| {
                        let i = usize::from(i);
                        (vec3(self.positions[i]), vec3(self.normals[i]))
                    })
                })
                .collect(),
        }
    }

    /// Renders with Mesa into a float colour buffer and applies GL's float → fixed rule for
    /// RGB565 (`floor(c·31 + 0.5)`, `floor(c·63 + 0.5)`) once, to Mesa's interpolated colour:
    /// what a GL rendering into an RGB565 buffer computes. (Mesa's own RGB565 buffer truncates
    /// its 8-bit value instead, and quantizing the 8-bit image rounds twice: see
    /// [`Scene::render_mesa_via_8bit`].) The float buffer rounds to exactly Mesa's 8-bit image
    /// (all 32,720 pixels of S1, measured).
    pub fn render_mesa(&self) -> Result<Frame, String> {
        let img = mesa::render(&self.to_gl(), mesa::Format::Float)?;
        let q = |c: f32, k: f32| (c.clamp(0.0, 1.0) * k + 0.5).floor() as u8;
        Ok(Frame {
            width: img.width,
            height: img.height,
            levels: img
                .float
                .iter()
                .map(|p| [q(p[0], 31.0), q(p[1], 63.0), q(p[2], 31.0)])
                .collect(),
            covered: img.covered,
        })
    }

    /// Renders with Mesa in 8 bits and quantizes to RGB565 as `../shared/bench/rgb565.py`
    /// does (`floor(c8/255·31 + 0.5)`): how `S1_mesa_565.png` was made. The double rounding
    /// moves about a tenth of the pixels by one step against [`Scene::render_mesa`].
    pub fn render_mesa_via_8bit(&self) -> Result<Frame, String> {
        let img = mesa::render(&self.to_gl(), mesa::Format::Rgba8)?;
        let q = |c: u8, k: f64| ((f64::from(c) / 255.0) * k + 0.5).floor() as u8;
        Ok(Frame {
            width: img.width,
            height: img.height,
            levels: img
                .rgb
                .iter()
                .map(|p| [q(p[0], 31.0), q(p[1], 63.0), q(p[2], 31.0)])
                .collect(),
            covered: img.covered,
        })
    }

    /// Renders with microshade: perspective-correct interpolation exact at every pixel (what
    /// Mesa does), the provoking vertex's normal for flat shading, vertices snapped to
    /// `subpixel_bits` (llvmpipe snaps to 8; [`Scene::max_subpixel_bits`] is the closest this
    /// image size allows, `Renderer::new`'s default is 4).
    pub fn render_microshade(&self, subpixel_bits: u32) -> Result<Frame, String> {
        let m = &self.model;
        if m.specular != Specular::HalfVector || m.clamp_attenuation || !m.spot_on_directional {
            return Err(format!("{}: not OpenGL's light model", self.name));
        }
        let lighting: Lighting = Lighting::new(&self.model, &self.lights, &self.material)
            .map_err(|e| format!("{e:?}"))?;
        let mesh = Mesh::new(&self.positions, &self.normals, &self.triangles)
            .map_err(|e| format!("{e:?}"))?;
        let mut r =
            Renderer::new(&lighting, self.width, self.height).map_err(|e| format!("{e:?}"))?;
        r.set_viewport(self.width, self.height, subpixel_bits)
            .map_err(|e| format!("{e:?}"))?;
        r.set_modelview(self.modelview);
        r.projection = self.projection;
        r.shading = self.shading;
        r.cull = self.cull;
        r.front_face = self.front_face;
        r.depth_test = true;
        r.flat_normal = FlatNormal::Provoking;
        r.interpolation = Interpolation::Perspective { log2_step: 0 };
        let (w, h) = (usize::from(self.width), usize::from(self.height));
        let mut pixels = vec![Rgb565::BLACK; w * h];
        let mut depth = vec![0u16; w * h];
        let mut cache = vec![CachedVertex::default(); self.positions.len()];
        let mut fb =
            Framebuffer::new(&mut pixels, self.width, self.height).map_err(|e| format!("{e:?}"))?;
        let mut zb = DepthBuffer::new(&mut depth, self.width, 0..self.height)
            .map_err(|e| format!("{e:?}"))?;
        zb.clear();
        r.draw_mesh(&mesh, &mut cache, &mut fb, &mut zb)
            .map_err(|e| format!("{e:?}"))?;
        Ok(Frame {
            width: w,
            height: h,
            levels: pixels.iter().map(|p| [p.r(), p.g(), p.b()]).collect(),
            covered: depth.iter().map(|&d| d != DepthBuffer::FAR).collect(),
        })
    }
}

impl Scene {
    /// Renders through the immediate-mode context (`microshade::gl`), as a GL 1.x program
    /// would: the matrices loaded, the lights given with an identity model-view (the scene's
    /// lights are in eye space), every triangle between `begin` and `end` with its normals.
    /// The context picks the subpixel bits itself.
    pub fn render_gl(&self) -> Result<Frame, String> {
        use microshade::gl::{Context, MatrixMode, Primitive, ShadeModel};
        let (w, h) = (usize::from(self.width), usize::from(self.height));
        let mut pixels = vec![Rgb565::BLACK; w * h];
        let mut depth = vec![0u16; w * h];
        {
            let mut fb = Framebuffer::new(&mut pixels, self.width, self.height)
                .map_err(|e| format!("{e:?}"))?;
            let mut zb = DepthBuffer::new(&mut depth, self.width, 0..self.height)
                .map_err(|e| format!("{e:?}"))?;
            zb.clear();
            let mut gl: Context<'_, '_, _, 8> =
                Context::new(&mut fb, &mut zb, self.width, self.height);
            let e = |r: Result<(), microshade::gl::GlError>| r.map_err(|e| format!("{e:?}"));
            e(gl.matrix_mode(MatrixMode::Projection))?;
            e(gl.load_matrix(self.projection))?;
            e(gl.matrix_mode(MatrixMode::ModelView))?;
            e(gl.load_identity())?;
            for (i, l) in self.lights.iter().enumerate() {
                e(gl.light(i, Some(*l)))?;
            }
            e(gl.load_matrix(self.modelview))?;
            e(gl.light_model(self.model))?;
            e(gl.material(self.material))?;
            e(gl.set_lighting(true))?;
            e(gl.set_depth_test(true))?;
            e(gl.cull_face(self.cull))?;
            e(gl.front_face(self.front_face))?;
            e(gl.shade_model(match self.shading {
                Shading::Flat => ShadeModel::Flat,
                _ => ShadeModel::Smooth,
            }))?;
            e(gl.interpolation(Interpolation::Perspective { log2_step: 0 }))?;
            e(gl.begin(Primitive::Triangles))?;
            for t in &self.triangles {
                for &i in t {
                    let i = usize::from(i);
                    gl.normal_v(self.normals[i]);
                    e(gl.vertex_v(self.positions[i]))?;
                }
            }
            e(gl.end())?;
            if let Some(err) = gl.get_error() {
                return Err(format!("{err:?}"));
            }
        }
        Ok(Frame {
            width: w,
            height: h,
            levels: pixels.iter().map(|p| [p.r(), p.g(), p.b()]).collect(),
            covered: depth.iter().map(|&d| d != DepthBuffer::FAR).collect(),
        })
    }

    /// The most subpixel bits (up to llvmpipe's 8) that `Renderer::set_viewport` accepts for
    /// this image size.
    pub fn max_subpixel_bits(&self) -> u32 {
        let size = u32::from(self.width.max(self.height)).max(1);
        (1..=8).rev().find(|b| size << b <= 1 << 15).unwrap_or(1)
    }
}

/// How two RGB565 frames differ.
#[derive(Clone, Copy, Debug, Default)]
pub struct Comparison {
    /// Pixels covered in both.
    pub common: usize,
    /// Of those, pixels equal in all three channels.
    pub exact: usize,
    /// Largest channel difference in RGB565 steps over common pixels.
    pub max_steps: u8,
    /// Pixels covered in one frame only.
    pub coverage_diff: usize,
    /// Where the largest difference is (x, y).
    pub worst_at: (usize, usize),
}

impl Comparison {
    /// Exact share of the common pixels, in percent.
    pub fn exact_pct(&self) -> f64 {
        100.0 * self.exact as f64 / self.common.max(1) as f64
    }
}

/// Compares `a` with `b` (same size).
pub fn compare(a: &Frame, b: &Frame) -> Comparison {
    let mut c = Comparison::default();
    for (i, ((la, ca), (lb, cb))) in a
        .levels
        .iter()
        .zip(&a.covered)
        .zip(b.levels.iter().zip(&b.covered))
        .enumerate()
    {
        match (ca, cb) {
            (true, true) => {
                c.common += 1;
                let d = (0..3).map(|k| la[k].abs_diff(lb[k])).max().unwrap_or(0);
                c.exact += usize::from(d == 0);
                if d > c.max_steps {
                    c.max_steps = d;
                    c.worst_at = (i % a.width, i / a.width);
                }
            }
            (false, false) => {}
            _ => c.coverage_diff += 1,
        }
    }
    c
}

/// Writes a frame as a binary PPM expanded to 8 bits (bit replication), for looking at.
pub fn save_ppm(path: &std::path::Path, f: &Frame) -> std::io::Result<()> {
    let mut out = format!("P6\n{} {}\n255\n", f.width, f.height).into_bytes();
    for l in &f.levels {
        out.extend([
            (l[0] << 3) | (l[0] >> 2),
            (l[1] << 2) | (l[1] >> 4),
            (l[2] << 3) | (l[2] >> 2),
        ]);
    }
    std::fs::write(path, out)
}

/// The default light model with OpenGL's form, for scenes to adjust.
pub fn gl_model() -> LightModel {
    LightModel::opengl()
}

/// A default material, for scenes to adjust.
pub fn default_material() -> Material {
    Material::DEFAULT
}
