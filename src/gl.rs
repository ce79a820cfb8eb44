//! An OpenGL 1.x-style immediate interface: `begin`, `normal`, `color`, `vertex`, `end`, a
//! bounded matrix stack, lights, material and switches, over the same pipeline as meshes.
//!
//! A [`Context`] is bound to one target and depth buffer, as a GL context is bound to its
//! drawable. Triangles are drawn as soon as their last vertex arrives; the context keeps only
//! the vertices the primitive in progress still needs (at most three). Misuse does not panic:
//! the call returns an [`GlError`] and the first error is also kept, like `glGetError`.

use crate::light::{Light, LightModel, LightPosition, Lighting, Material};
use crate::math::{Rgb, Vec3};
use crate::pipeline::{
    CachedVertex, Cull, DrawStats, FlatNormal, FrontFace, Interpolation, Renderer, Shading,
};
use crate::target::{DepthBuffer, Target};
use crate::transform::Mat4;
use heapless::Vec;

/// Primitive types for [`Context::begin`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Primitive {
    /// Independent triangles: every three vertices.
    Triangles,
    /// A strip: each vertex after the second makes a triangle with the two before it.
    TriangleStrip,
    /// A fan: each vertex after the second makes a triangle with the first and the previous.
    TriangleFan,
    /// Independent quadrilaterals: every four vertices, drawn as two triangles.
    Quads,
}

/// `glShadeModel`, with Phong shading as an extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShadeModel {
    /// `GL_FLAT`: one colour per primitive, from its provoking vertex.
    Flat,
    /// `GL_SMOOTH`: Gouraud shading.
    Smooth,
    /// Per-pixel lighting with interpolated normals.
    Phong,
}

/// Which matrix the matrix calls act on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MatrixMode {
    /// The model-view matrix.
    ModelView,
    /// The projection matrix.
    Projection,
}

/// The errors a GL call reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GlError {
    /// A call not allowed in the current state (`vertex` outside `begin`/`end`, a nested
    /// `begin`, `end` without `begin`, state changes inside `begin`/`end`).
    InvalidOperation,
    /// An argument out of range (a light index beyond the capacity, a bad viewport).
    InvalidValue,
    /// `push_matrix` on a full stack.
    StackOverflow,
    /// `pop_matrix` on a stack holding one matrix.
    StackUnderflow,
}

#[derive(Clone, Copy, Debug)]
struct Vtx {
    p: Vec3,
    n: Vec3,
    c: Rgb,
}

/// Depth of the model-view stack (OpenGL guarantees 32; 16 keeps the context small).
pub const MODELVIEW_DEPTH: usize = 16;
/// Depth of the projection stack (OpenGL guarantees 2).
pub const PROJECTION_DEPTH: usize = 4;

/// Whether [`Renderer::new`] takes a `width × height` image (with 4 to 1 subpixel bits).
fn size_ok(width: u16, height: u16) -> bool {
    width > 0 && height > 0 && width.max(height) <= 16384
}

/// The most subpixel bits, up to llvmpipe's 8, that an image of this size takes
/// (`side · 2^bits ≤ 2¹⁵`, as [`Renderer::set_viewport`] requires); 1 for sides beyond 16384
/// (which [`size_ok`] refuses).
const fn finest_subpixel_bits(width: u16, height: u16) -> u32 {
    let side = if width > height { width } else { height } as u32;
    let mut bits = 8;
    while bits > 1 && side << bits > 1 << 15 {
        bits -= 1;
    }
    bits
}

/// An immediate-mode context drawing into `target` and `depth`.
pub struct Context<'a, 'd, T: Target, const L: usize = 8> {
    target: &'a mut T,
    depth: &'a mut DepthBuffer<'d>,
    width: u16,
    height: u16,
    modelview: Vec<Mat4, MODELVIEW_DEPTH>,
    projection: Vec<Mat4, PROJECTION_DEPTH>,
    mode: MatrixMode,
    lights: [Option<Light>; L],
    model: LightModel,
    material: Material,
    lighting_on: bool,
    lighting: Option<Lighting<L>>,
    shade: ShadeModel,
    cull: Cull,
    front_face: FrontFace,
    depth_test: bool,
    interpolation: Interpolation,
    normal: Vec3,
    color: Rgb,
    prim: Option<Primitive>,
    verts: Vec<Vtx, 3>,
    count: u32,
    error: Option<GlError>,
    stats: DrawStats,
    subpixel_bits: Option<u8>,
}

impl<'a, 'd, T: Target, const L: usize> Context<'a, 'd, T, L> {
    /// A context for a `width × height` image, with OpenGL's initial state: identity
    /// matrices, lighting off, colour white, normal (0, 0, 1), smooth shading, no culling, depth
    /// test off, the OpenGL light model (`LightModel::opengl()`), the default material and no
    /// lights. The target and depth buffer may hold a band of the image.
    ///
    /// A size the renderer cannot take (a side of 0 or beyond 16384, see
    /// [`RenderError::Viewport`](crate::pipeline::RenderError::Viewport)) sets the error flag
    /// to [`GlError::InvalidValue`], and nothing is drawn until [`Context::viewport`] sets a
    /// good one.
    pub fn new(target: &'a mut T, depth: &'a mut DepthBuffer<'d>, width: u16, height: u16) -> Self {
        let mut modelview = Vec::new();
        let _ = modelview.push(Mat4::IDENTITY);
        let mut projection = Vec::new();
        let _ = projection.push(Mat4::IDENTITY);
        Context {
            target,
            depth,
            width,
            height,
            modelview,
            projection,
            mode: MatrixMode::ModelView,
            lights: [None; L],
            model: LightModel::opengl(),
            material: Material::DEFAULT,
            lighting_on: false,
            lighting: None,
            shade: ShadeModel::Smooth,
            cull: Cull::None,
            front_face: FrontFace::Ccw,
            depth_test: false,
            interpolation: Interpolation::Linear,
            normal: Vec3::from_bits(0, 0, 1 << 16),
            color: Rgb::WHITE,
            prim: None,
            verts: Vec::new(),
            count: 0,
            error: (!size_ok(width, height)).then_some(GlError::InvalidValue),
            stats: DrawStats::default(),
            subpixel_bits: None,
        }
    }

    fn fail(&mut self, e: GlError) -> Result<(), GlError> {
        if self.error.is_none() {
            self.error = Some(e);
        }
        Err(e)
    }

    fn outside(&mut self) -> Result<(), GlError> {
        if self.prim.is_some() {
            return self.fail(GlError::InvalidOperation);
        }
        Ok(())
    }

    /// The first error since the last call, cleared by reading it (`glGetError`).
    pub fn get_error(&mut self) -> Option<GlError> {
        self.error.take()
    }

    /// What was drawn so far.
    pub fn stats(&self) -> DrawStats {
        self.stats
    }

    /// The target (for reading back or flushing).
    pub fn target(&mut self) -> &mut T {
        self.target
    }

    // ---- matrices ----

    /// `glMatrixMode`.
    pub fn matrix_mode(&mut self, m: MatrixMode) -> Result<(), GlError> {
        self.outside()?;
        self.mode = m;
        Ok(())
    }

    fn top(&mut self) -> &mut Mat4 {
        let stack = match self.mode {
            MatrixMode::ModelView => self.modelview.last_mut(),
            MatrixMode::Projection => self.projection.last_mut(),
        };
        // Stacks are never empty: pop refuses to remove the last matrix.
        stack.expect("matrix stack holds at least one matrix")
    }

    fn apply(&mut self, m: Mat4) -> Result<(), GlError> {
        self.outside()?;
        let t = self.top();
        *t = t.mul(&m);
        Ok(())
    }

    /// `glLoadIdentity`.
    pub fn load_identity(&mut self) -> Result<(), GlError> {
        self.load_matrix(Mat4::IDENTITY)
    }

    /// `glLoadMatrix`.
    pub fn load_matrix(&mut self, m: Mat4) -> Result<(), GlError> {
        self.outside()?;
        *self.top() = m;
        Ok(())
    }

    /// `glMultMatrix`.
    pub fn mult_matrix(&mut self, m: Mat4) -> Result<(), GlError> {
        self.apply(m)
    }

    /// `glPushMatrix`.
    pub fn push_matrix(&mut self) -> Result<(), GlError> {
        self.outside()?;
        let r = match self.mode {
            MatrixMode::ModelView => {
                let t = *self.modelview.last().unwrap_or(&Mat4::IDENTITY);
                self.modelview.push(t).is_ok()
            }
            MatrixMode::Projection => {
                let t = *self.projection.last().unwrap_or(&Mat4::IDENTITY);
                self.projection.push(t).is_ok()
            }
        };
        if r {
            Ok(())
        } else {
            self.fail(GlError::StackOverflow)
        }
    }

    /// `glPopMatrix`.
    pub fn pop_matrix(&mut self) -> Result<(), GlError> {
        self.outside()?;
        let stack_len = match self.mode {
            MatrixMode::ModelView => self.modelview.len(),
            MatrixMode::Projection => self.projection.len(),
        };
        if stack_len <= 1 {
            return self.fail(GlError::StackUnderflow);
        }
        match self.mode {
            MatrixMode::ModelView => self.modelview.pop(),
            MatrixMode::Projection => self.projection.pop(),
        };
        Ok(())
    }

    /// `glTranslatef`.
    pub fn translate(&mut self, x: f32, y: f32, z: f32) -> Result<(), GlError> {
        match Vec3::from_f32(x, y, z) {
            Ok(v) => self.apply(Mat4::translate(v)),
            Err(_) => self.fail(GlError::InvalidValue),
        }
    }

    /// `glScalef`.
    pub fn scale(&mut self, x: f32, y: f32, z: f32) -> Result<(), GlError> {
        match Vec3::from_f32(x, y, z) {
            Ok(v) => self.apply(Mat4::scale(v)),
            Err(_) => self.fail(GlError::InvalidValue),
        }
    }

    /// `glRotatef`: `degrees` about the axis `(x, y, z)`.
    pub fn rotate(&mut self, degrees: f32, x: f32, y: f32, z: f32) -> Result<(), GlError> {
        self.apply(Mat4::rotate(degrees, [x, y, z]))
    }

    /// `glFrustum`.
    pub fn frustum(
        &mut self,
        l: f32,
        r: f32,
        b: f32,
        t: f32,
        n: f32,
        f: f32,
    ) -> Result<(), GlError> {
        self.apply(Mat4::frustum(l, r, b, t, n, f))
    }

    /// `gluPerspective`.
    pub fn perspective(
        &mut self,
        fovy: f32,
        aspect: f32,
        near: f32,
        far: f32,
    ) -> Result<(), GlError> {
        self.apply(Mat4::perspective(fovy, aspect, near, far))
    }

    /// `glOrtho`.
    pub fn ortho(&mut self, l: f32, r: f32, b: f32, t: f32, n: f32, f: f32) -> Result<(), GlError> {
        self.apply(Mat4::ortho(l, r, b, t, n, f))
    }

    /// `gluLookAt`.
    pub fn look_at(
        &mut self,
        eye: [f32; 3],
        center: [f32; 3],
        up: [f32; 3],
    ) -> Result<(), GlError> {
        self.apply(Mat4::look_at(eye, center, up))
    }

    /// The current model-view matrix.
    pub fn modelview(&self) -> Mat4 {
        *self.modelview.last().unwrap_or(&Mat4::IDENTITY)
    }

    /// The current projection matrix.
    pub fn projection(&self) -> Mat4 {
        *self.projection.last().unwrap_or(&Mat4::IDENTITY)
    }

    // ---- state ----

    /// `glViewport` over the whole image (the image size is fixed at creation; this sets the
    /// size the projection maps to). `Err` for a side of 0 or beyond 16384.
    pub fn viewport(&mut self, width: u16, height: u16) -> Result<(), GlError> {
        self.outside()?;
        if !size_ok(width, height) {
            return self.fail(GlError::InvalidValue);
        }
        self.width = width;
        self.height = height;
        Ok(())
    }

    /// How finely vertices are snapped: `None` (the initial state) snaps to the most subpixel
    /// bits the viewport allows, up to llvmpipe's 8, which is what brings smooth-shaded scenes
    /// to at least 99 % of pixels equal to Mesa's in RGB565 (`conformance/`); `Some(b)` to at
    /// most `b` bits (fewer where the size does not allow `b`, none below 1): `Some(4)` draws
    /// what [`Renderer::new`] draws, the default of a firmware, whose triangle set-up stays in
    /// 32 bits there. Not an OpenGL call (GL fixes the precision per implementation).
    pub fn subpixel_bits(&mut self, bits: Option<u8>) -> Result<(), GlError> {
        self.outside()?;
        self.subpixel_bits = bits;
        Ok(())
    }

    /// `glShadeModel`.
    pub fn shade_model(&mut self, m: ShadeModel) -> Result<(), GlError> {
        self.outside()?;
        self.shade = m;
        Ok(())
    }

    /// `glEnable/glDisable(GL_LIGHTING)`.
    pub fn set_lighting(&mut self, on: bool) -> Result<(), GlError> {
        self.outside()?;
        self.lighting_on = on;
        Ok(())
    }

    /// `glEnable/glDisable(GL_DEPTH_TEST)`.
    pub fn set_depth_test(&mut self, on: bool) -> Result<(), GlError> {
        self.outside()?;
        self.depth_test = on;
        Ok(())
    }

    /// `glEnable/glDisable(GL_CULL_FACE)` with `glCullFace`: `Cull::None` disables.
    pub fn cull_face(&mut self, c: Cull) -> Result<(), GlError> {
        self.outside()?;
        self.cull = c;
        Ok(())
    }

    /// `glFrontFace`.
    pub fn front_face(&mut self, f: FrontFace) -> Result<(), GlError> {
        self.outside()?;
        self.front_face = f;
        Ok(())
    }

    /// Screen-linear or perspective-correct interpolation (`GL_PERSPECTIVE_CORRECTION_HINT`).
    pub fn interpolation(&mut self, i: Interpolation) -> Result<(), GlError> {
        self.outside()?;
        self.interpolation = i;
        Ok(())
    }

    /// `glLightModel`: the whole light model at once.
    pub fn light_model(&mut self, m: LightModel) -> Result<(), GlError> {
        self.outside()?;
        self.model = m;
        self.lighting = None;
        Ok(())
    }

    /// `glMaterial` (front and back alike).
    pub fn material(&mut self, m: Material) -> Result<(), GlError> {
        self.outside()?;
        self.material = m;
        self.lighting = None;
        Ok(())
    }

    /// `glLight` + `glEnable(GL_LIGHTi)`: sets light `i`, its position and spot direction
    /// transformed by the current model-view matrix as OpenGL does. `None` disables it. Any
    /// light and any matrix: the transformed position and direction are exact, then saturated
    /// at the 16.16 range ([`Mat4::transform_point`], [`Mat4::transform_direction`]).
    pub fn light(&mut self, i: usize, light: Option<Light>) -> Result<(), GlError> {
        self.outside()?;
        if i >= L {
            return self.fail(GlError::InvalidValue);
        }
        let mv = self.modelview();
        self.lights[i] = light.map(|mut l| {
            l.position = match l.position {
                LightPosition::Directional(d) => {
                    LightPosition::Directional(mv.transform_direction(d))
                }
                LightPosition::Positional(p) => LightPosition::Positional(mv.transform_point(p)),
            };
            if let Some(s) = l.spot.as_mut() {
                s.direction = mv.transform_direction(s.direction);
            }
            l
        });
        self.lighting = None;
        Ok(())
    }

    // ---- vertices ----

    /// `glNormal3f`.
    pub fn normal(&mut self, x: f32, y: f32, z: f32) -> Result<(), GlError> {
        match Vec3::from_f32(x, y, z) {
            Ok(n) => {
                self.normal = n;
                Ok(())
            }
            Err(_) => self.fail(GlError::InvalidValue),
        }
    }

    /// `glNormal` from fixed-point components: any `Vec3` (only its direction matters; zero
    /// lights with the ambient and emitted terms only).
    pub fn normal_v(&mut self, n: Vec3) {
        self.normal = n;
    }

    /// `glColor3f` (used when lighting is off).
    pub fn color(&mut self, r: f32, g: f32, b: f32) -> Result<(), GlError> {
        match Rgb::from_f32(r, g, b) {
            Ok(c) => {
                self.color = c;
                Ok(())
            }
            Err(_) => self.fail(GlError::InvalidValue),
        }
    }

    /// `glColor` from a fixed-point colour.
    pub fn color_v(&mut self, c: Rgb) {
        self.color = c;
    }

    /// `glBegin`.
    pub fn begin(&mut self, p: Primitive) -> Result<(), GlError> {
        self.outside()?;
        if self.lighting.is_none() {
            let lights: Vec<Light, L> = self.lights.iter().flatten().copied().collect();
            self.lighting = Lighting::prepare(&self.model, &lights, &self.material).ok();
        }
        self.prim = Some(p);
        self.verts.clear();
        self.count = 0;
        Ok(())
    }

    /// `glEnd`. Vertices of an incomplete last primitive are dropped, as in OpenGL.
    pub fn end(&mut self) -> Result<(), GlError> {
        if self.prim.is_none() {
            return self.fail(GlError::InvalidOperation);
        }
        self.prim = None;
        self.verts.clear();
        Ok(())
    }

    /// `glVertex3f`: draws every triangle this vertex completes. `Err` (`InvalidValue`) for
    /// NaN, infinities and components beyond ±32768 (what [`Vec3::from_f32`] refuses).
    pub fn vertex(&mut self, x: f32, y: f32, z: f32) -> Result<(), GlError> {
        match Vec3::from_f32(x, y, z) {
            Ok(p) => self.vertex_v(p),
            Err(_) => self.fail(GlError::InvalidValue),
        }
    }

    /// `glVertex` from a fixed-point position: any `Vec3`. Unlike [`Mesh::new`], which holds
    /// positions to ±16384, immediate mode takes the whole 16.16 range: the vertex stage is
    /// exact for every position and matrix, and saturates eye-space coordinates at the 16.16
    /// range (see [`Mat4`]).
    ///
    /// [`Mesh::new`]: crate::geometry::Mesh::new
    pub fn vertex_v(&mut self, p: Vec3) -> Result<(), GlError> {
        let Some(prim) = self.prim else {
            return self.fail(GlError::InvalidOperation);
        };
        let v = Vtx {
            p,
            n: self.normal,
            c: self.color,
        };
        let i = self.count;
        self.count = self.count.wrapping_add(1);
        let vs = &mut self.verts;
        // Each arm draws the triangles `v` completes (provoking vertex last) and keeps what the
        // primitive still needs.
        match prim {
            Primitive::Triangles => {
                let _ = vs.push(v);
                if vs.len() == 3 {
                    let t = [vs[0], vs[1], vs[2]];
                    vs.clear();
                    self.triangle(t, t[2]);
                }
            }
            Primitive::TriangleStrip => {
                if vs.len() == 2 {
                    // Odd triangles swap the first two to keep the strip's winding.
                    let t = if i.is_multiple_of(2) {
                        [vs[0], vs[1], v]
                    } else {
                        [vs[1], vs[0], v]
                    };
                    let (a, b) = (vs[1], v);
                    vs.clear();
                    let _ = vs.push(a);
                    let _ = vs.push(b);
                    self.triangle(t, v);
                } else {
                    let _ = vs.push(v);
                }
            }
            Primitive::TriangleFan => {
                if vs.len() == 2 {
                    let t = [vs[0], vs[1], v];
                    vs[1] = v;
                    self.triangle(t, v);
                } else {
                    let _ = vs.push(v);
                }
            }
            Primitive::Quads => {
                if vs.len() == 3 {
                    let (a, b, c) = (vs[0], vs[1], vs[2]);
                    vs.clear();
                    // Both halves take their flat colour from the quad's last vertex.
                    self.triangle([a, b, c], v);
                    self.triangle([a, c, v], v);
                } else {
                    let _ = vs.push(v);
                }
            }
        }
        Ok(())
    }

    /// The subpixel bits of the current viewport ([`Context::subpixel_bits`]). By default as
    /// fine as the size allows, as llvmpipe snaps to 8 bits: with `Renderer::new`'s 4,
    /// vertices land up to 1/32 pixel from GL's and move a few percent of smooth-shaded pixels
    /// by one RGB565 step (measured in `conformance/`).
    fn snapping(&self) -> u32 {
        let finest = finest_subpixel_bits(self.width, self.height);
        match self.subpixel_bits {
            None => finest,
            Some(b) => u32::from(b).clamp(1, finest),
        }
    }

    fn triangle(&mut self, t: [Vtx; 3], provoking: Vtx) {
        // Prepared at `begin` (at most L lights can be enabled, so preparation succeeds).
        let Some(lighting) = &self.lighting else {
            return;
        };
        let Ok(mut r) = Renderer::new(lighting, self.width, self.height) else {
            return;
        };
        if r.set_viewport(self.width, self.height, self.snapping())
            .is_err()
        {
            return;
        }
        r.set_modelview(self.modelview());
        r.projection = self.projection();
        r.shading = match self.shade {
            ShadeModel::Flat => Shading::Flat,
            ShadeModel::Smooth => Shading::Gouraud,
            ShadeModel::Phong => Shading::Phong,
        };
        r.cull = self.cull;
        r.front_face = self.front_face;
        r.depth_test = self.depth_test;
        r.flat_normal = FlatNormal::Provoking;
        r.interpolation = self.interpolation;
        r.unlit = !self.lighting_on;
        let cv: [CachedVertex; 3] = t.map(|v| r.vertex_colored(v.p, v.n, v.c));
        let pv = if provoking.p == t[2].p && provoking.n == t[2].n && provoking.c == t[2].c {
            cv[2]
        } else {
            r.vertex_colored(provoking.p, provoking.n, provoking.c)
        };
        r.draw_cached(
            [&cv[0], &cv[1], &cv[2]],
            [&t[0].p, &t[1].p, &t[2].p],
            [&cv[0].attrs, &cv[1].attrs, &pv.attrs],
            self.target,
            self.depth,
            &mut self.stats,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::finest_subpixel_bits;

    #[test]
    fn finest_subpixel_bits_is_the_largest_the_viewport_takes() {
        for side in 1..=16384u32 {
            let b = finest_subpixel_bits(side as u16, 1);
            assert!((1..=8).contains(&b), "{side}: {b}");
            assert!(side << b <= 1 << 15, "{side}: {b}");
            assert!(b == 8 || side << (b + 1) > 1 << 15, "{side}: {b}");
            assert_eq!(finest_subpixel_bits(1, side as u16), b);
        }
        assert_eq!(finest_subpixel_bits(240, 240), 7);
        assert_eq!(finest_subpixel_bits(128, 64), 8);
        assert_eq!(finest_subpixel_bits(2048, 16), 4);
        // Beyond 16384 (sizes `size_ok` refuses) no bits fit: 1, the fewest the viewport
        // takes, as documented.
        for side in 16385..=u16::MAX {
            assert_eq!(finest_subpixel_bits(side, 1), 1, "{side}");
            assert_eq!(finest_subpixel_bits(1, side), 1, "{side}");
        }
    }
}
