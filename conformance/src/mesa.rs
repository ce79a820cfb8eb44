//! OpenGL 1.x fixed-function rendering through Mesa's off-screen interface (OSMesa).
//!
//! The only unsafe code of the crate: the C declarations and one function that issues the GL
//! calls for a [`GlScene`]. Everything it passes to C is a value or a pointer into a live Rust
//! array of the length the GL call reads.

use std::os::raw::{c_float, c_int, c_uint, c_void};
use std::sync::Mutex;

type GLenum = c_uint;

/// Everything GL needs for one frame, in GL's own terms (column-major matrices, RGBA colours,
/// light positions with `w`, cutoff in degrees).
#[derive(Clone, Debug)]
pub struct GlScene {
    /// Image size.
    pub width: u16,
    /// Image size.
    pub height: u16,
    /// `glLoadMatrixf` for the projection.
    pub projection: [f32; 16],
    /// `glLoadMatrixf` for the model-view (lights are set under the identity: eye space).
    pub modelview: [f32; 16],
    /// Enabled lights, in eye space.
    pub lights: Vec<GlLight>,
    /// `GL_LIGHT_MODEL_AMBIENT`.
    pub global_ambient: [f32; 4],
    /// `GL_LIGHT_MODEL_LOCAL_VIEWER`.
    pub local_viewer: bool,
    /// `GL_LIGHT_MODEL_TWO_SIDE`.
    pub two_side: bool,
    /// Material (front and back).
    pub material: GlMaterial,
    /// `GL_SMOOTH` (else `GL_FLAT`).
    pub smooth: bool,
    /// `glCullFace` mode (`GL_FRONT`, `GL_BACK`), or culling off.
    pub cull: Option<u32>,
    /// `glFrontFace(GL_CCW)` (else `GL_CW`).
    pub front_ccw: bool,
    /// `GL_NORMALIZE` (microshade always normalizes; unit normals under a rigid model-view need
    /// not be).
    pub normalize: bool,
    /// Triangles: per corner position and normal (object space).
    pub triangles: Vec<[([f32; 3], [f32; 3]); 3]>,
}

/// One light's `glLight` parameters.
#[derive(Clone, Copy, Debug)]
pub struct GlLight {
    /// `GL_POSITION` (w = 0 for directional lights).
    pub position: [f32; 4],
    /// `GL_AMBIENT`.
    pub ambient: [f32; 4],
    /// `GL_DIFFUSE`.
    pub diffuse: [f32; 4],
    /// `GL_SPECULAR`.
    pub specular: [f32; 4],
    /// `GL_SPOT_DIRECTION`.
    pub spot_direction: [f32; 3],
    /// `GL_SPOT_EXPONENT`.
    pub spot_exponent: f32,
    /// `GL_SPOT_CUTOFF` in degrees (180: no spot).
    pub spot_cutoff: f32,
    /// Constant, linear and quadratic attenuation.
    pub attenuation: [f32; 3],
}

/// `glMaterial` parameters.
#[derive(Clone, Copy, Debug)]
pub struct GlMaterial {
    /// `GL_EMISSION`.
    pub emission: [f32; 4],
    /// `GL_AMBIENT`.
    pub ambient: [f32; 4],
    /// `GL_DIFFUSE`.
    pub diffuse: [f32; 4],
    /// `GL_SPECULAR`.
    pub specular: [f32; 4],
    /// `GL_SHININESS`.
    pub shininess: f32,
}

/// The colour buffer's format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// 8 bits per channel (`OSMESA_RGBA`).
    Rgba8,
    /// RGB565 (`OSMESA_RGB_565`). Mesa 22.3 fills it with the 8-bit value truncated
    /// (`c8 >> 3`, `c8 >> 2`), not with GL's rounding: measured, for looking only.
    Rgb565,
    /// 32-bit float per channel (`OSMESA_RGBA`, `GL_FLOAT`): the interpolated colour itself,
    /// for applying GL's float → fixed rule for any target format exactly.
    Float,
}

/// A rendered frame: RGB levels (8-bit, or 5/6/5-bit for [`Format::Rgb565`]) and coverage
/// (depth written), row 0 at the top.
pub struct GlImage {
    /// Width.
    pub width: usize,
    /// Height.
    pub height: usize,
    /// Colours, row-major from the top (levels for the integer formats).
    pub rgb: Vec<[u8; 3]>,
    /// The float colours for [`Format::Float`] (else empty).
    pub float: Vec<[f32; 3]>,
    /// Whether a fragment was written (depth below the clear value).
    pub covered: Vec<bool>,
}

/// Whether this build found libOSMesa.
pub const AVAILABLE: bool = cfg!(have_osmesa);

/// OSMesa keeps its current context per thread, but Mesa's state tracker is not meant to be
/// entered by several test threads at once: one frame at a time.
static LOCK: Mutex<()> = Mutex::new(());

/// Renders `scene` with Mesa, or says why it cannot.
pub fn render(scene: &GlScene, format: Format) -> Result<GlImage, String> {
    if !AVAILABLE {
        return Err("libOSMesa not found at build time: apt-get install libosmesa6-dev".into());
    }
    let _guard = LOCK.lock().unwrap_or_else(|e| e.into_inner());
    imp::render(scene, format)
}

#[cfg(not(have_osmesa))]
mod imp {
    pub fn render(_: &super::GlScene, _: super::Format) -> Result<super::GlImage, String> {
        unreachable!("checked by the caller")
    }
}

#[cfg(have_osmesa)]
mod imp {
    use super::*;

    const GL_RGBA: GLenum = 0x1908;
    const GL_UNSIGNED_BYTE: GLenum = 0x1401;
    const GL_FLOAT: GLenum = 0x1406;
    const GL_DEPTH_COMPONENT: GLenum = 0x1902;
    const GL_TRIANGLES: GLenum = 0x0004;
    const GL_LIGHTING: GLenum = 0x0B50;
    const GL_LIGHT0: GLenum = 0x4000;
    const GL_DEPTH_TEST: GLenum = 0x0B71;
    const GL_CULL_FACE: GLenum = 0x0B44;
    const GL_NORMALIZE: GLenum = 0x0BA1;
    const GL_DITHER: GLenum = 0x0BD0;
    const GL_AMBIENT: GLenum = 0x1200;
    const GL_DIFFUSE: GLenum = 0x1201;
    const GL_SPECULAR: GLenum = 0x1202;
    const GL_POSITION: GLenum = 0x1203;
    const GL_SPOT_DIRECTION: GLenum = 0x1204;
    const GL_SPOT_EXPONENT: GLenum = 0x1205;
    const GL_SPOT_CUTOFF: GLenum = 0x1206;
    const GL_CONSTANT_ATTENUATION: GLenum = 0x1207;
    const GL_LINEAR_ATTENUATION: GLenum = 0x1208;
    const GL_QUADRATIC_ATTENUATION: GLenum = 0x1209;
    const GL_EMISSION: GLenum = 0x1600;
    const GL_SHININESS: GLenum = 0x1601;
    const GL_FRONT_AND_BACK: GLenum = 0x0408;
    const GL_LIGHT_MODEL_LOCAL_VIEWER: GLenum = 0x0B51;
    const GL_LIGHT_MODEL_TWO_SIDE: GLenum = 0x0B52;
    const GL_LIGHT_MODEL_AMBIENT: GLenum = 0x0B53;
    const GL_FLAT: GLenum = 0x1D00;
    const GL_SMOOTH: GLenum = 0x1D01;
    const GL_CW: GLenum = 0x0900;
    const GL_CCW: GLenum = 0x0901;
    const GL_MODELVIEW: GLenum = 0x1700;
    const GL_PROJECTION: GLenum = 0x1701;
    const GL_COLOR_BUFFER_BIT: c_uint = 0x4000;
    const GL_DEPTH_BUFFER_BIT: c_uint = 0x0100;
    const GL_LESS: GLenum = 0x0201;
    const GL_PERSPECTIVE_CORRECTION_HINT: GLenum = 0x0C50;
    const GL_NICEST: GLenum = 0x1102;

    #[allow(non_snake_case)]
    extern "C" {
        fn OSMesaCreateContextExt(
            format: GLenum,
            depth_bits: c_int,
            stencil_bits: c_int,
            accum_bits: c_int,
            share: *mut c_void,
        ) -> *mut c_void;
        fn OSMesaMakeCurrent(
            ctx: *mut c_void,
            buffer: *mut c_void,
            kind: GLenum,
            width: c_int,
            height: c_int,
        ) -> u8;
        fn OSMesaDestroyContext(ctx: *mut c_void);
        fn glViewport(x: c_int, y: c_int, w: c_int, h: c_int);
        fn glMatrixMode(m: GLenum);
        fn glLoadIdentity();
        fn glLoadMatrixf(m: *const c_float);
        fn glEnable(cap: GLenum);
        fn glDisable(cap: GLenum);
        fn glLightfv(light: GLenum, pname: GLenum, params: *const c_float);
        fn glLightf(light: GLenum, pname: GLenum, param: c_float);
        fn glLightModelfv(pname: GLenum, params: *const c_float);
        fn glLightModeli(pname: GLenum, param: c_int);
        fn glMaterialfv(face: GLenum, pname: GLenum, params: *const c_float);
        fn glMaterialf(face: GLenum, pname: GLenum, param: c_float);
        fn glShadeModel(m: GLenum);
        fn glCullFace(m: GLenum);
        fn glFrontFace(m: GLenum);
        fn glDepthFunc(f: GLenum);
        fn glHint(target: GLenum, mode: GLenum);
        fn glClearColor(r: c_float, g: c_float, b: c_float, a: c_float);
        fn glClearDepth(d: f64);
        fn glClear(mask: c_uint);
        fn glBegin(m: GLenum);
        fn glEnd();
        fn glNormal3f(x: c_float, y: c_float, z: c_float);
        fn glVertex3f(x: c_float, y: c_float, z: c_float);
        fn glFinish();
        fn glReadPixels(
            x: c_int,
            y: c_int,
            w: c_int,
            h: c_int,
            format: GLenum,
            kind: GLenum,
            data: *mut c_void,
        );
    }

    const OSMESA_RGB_565: GLenum = 0x5;
    const GL_UNSIGNED_SHORT_5_6_5: GLenum = 0x8363;

    pub fn render(s: &GlScene, format: Format) -> Result<GlImage, String> {
        let (w, h) = (usize::from(s.width), usize::from(s.height));
        if w == 0 || h == 0 || s.lights.len() > 8 {
            return Err("empty image or more than 8 lights".into());
        }
        let (osmesa_format, kind) = match format {
            Format::Rgba8 => (GL_RGBA, GL_UNSIGNED_BYTE),
            Format::Rgb565 => (OSMESA_RGB_565, GL_UNSIGNED_SHORT_5_6_5),
            Format::Float => (GL_RGBA, GL_FLOAT),
        };
        // Sixteen bytes a pixel hold every format; f32 alignment for the float one.
        let mut color_words = vec![0u32; 4 * w * h];
        let byte = |words: &[u32], k: usize| words[k / 4].to_ne_bytes()[k % 4];
        let mut depth = vec![0f32; w * h];
        // SAFETY: every pointer passed below points into a live array (`color_words` and
        // `depth` sized for the whole image, the scene's fixed-size parameter arrays of the length
        // each GL call reads: 4 for colours and positions, 3 for the spot direction, 16 for
        // matrices). The context is made current on this thread before any GL call, with the
        // colour buffer, and destroyed after the last one; `color_words` outlives it.
        unsafe {
            let ctx = OSMesaCreateContextExt(osmesa_format, 24, 0, 0, std::ptr::null_mut());
            if ctx.is_null() {
                return Err("OSMesaCreateContextExt failed".into());
            }
            let ok = OSMesaMakeCurrent(
                ctx,
                color_words.as_mut_ptr().cast(),
                kind,
                w as c_int,
                h as c_int,
            );
            if ok == 0 {
                OSMesaDestroyContext(ctx);
                return Err("OSMesaMakeCurrent failed".into());
            }
            glViewport(0, 0, w as c_int, h as c_int);
            glDisable(GL_DITHER);
            glHint(GL_PERSPECTIVE_CORRECTION_HINT, GL_NICEST);
            glEnable(GL_DEPTH_TEST);
            glDepthFunc(GL_LESS);
            glClearColor(0.0, 0.0, 0.0, 1.0);
            glClearDepth(1.0);
            glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
            glMatrixMode(GL_PROJECTION);
            glLoadMatrixf(s.projection.as_ptr());
            glMatrixMode(GL_MODELVIEW);
            glLoadIdentity();
            glEnable(GL_LIGHTING);
            if s.normalize {
                glEnable(GL_NORMALIZE);
            }
            glLightModelfv(GL_LIGHT_MODEL_AMBIENT, s.global_ambient.as_ptr());
            glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, c_int::from(s.local_viewer));
            glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, c_int::from(s.two_side));
            for (i, l) in s.lights.iter().enumerate() {
                let id = GL_LIGHT0 + i as GLenum;
                glEnable(id);
                glLightfv(id, GL_POSITION, l.position.as_ptr());
                glLightfv(id, GL_AMBIENT, l.ambient.as_ptr());
                glLightfv(id, GL_DIFFUSE, l.diffuse.as_ptr());
                glLightfv(id, GL_SPECULAR, l.specular.as_ptr());
                glLightfv(id, GL_SPOT_DIRECTION, l.spot_direction.as_ptr());
                glLightf(id, GL_SPOT_EXPONENT, l.spot_exponent);
                glLightf(id, GL_SPOT_CUTOFF, l.spot_cutoff);
                glLightf(id, GL_CONSTANT_ATTENUATION, l.attenuation[0]);
                glLightf(id, GL_LINEAR_ATTENUATION, l.attenuation[1]);
                glLightf(id, GL_QUADRATIC_ATTENUATION, l.attenuation[2]);
            }
            let m = &s.material;
            glMaterialfv(GL_FRONT_AND_BACK, GL_EMISSION, m.emission.as_ptr());
            glMaterialfv(GL_FRONT_AND_BACK, GL_AMBIENT, m.ambient.as_ptr());
            glMaterialfv(GL_FRONT_AND_BACK, GL_DIFFUSE, m.diffuse.as_ptr());
            glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, m.specular.as_ptr());
            glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, m.shininess);
            glShadeModel(if s.smooth { GL_SMOOTH } else { GL_FLAT });
            match s.cull {
                Some(face) => {
                    glEnable(GL_CULL_FACE);
                    glCullFace(face);
                }
                None => glDisable(GL_CULL_FACE),
            }
            glFrontFace(if s.front_ccw { GL_CCW } else { GL_CW });
            glLoadMatrixf(s.modelview.as_ptr());
            glBegin(GL_TRIANGLES);
            for t in &s.triangles {
                for (p, n) in t {
                    glNormal3f(n[0], n[1], n[2]);
                    glVertex3f(p[0], p[1], p[2]);
                }
            }
            glEnd();
            glFinish();
            glReadPixels(
                0,
                0,
                w as c_int,
                h as c_int,
                GL_DEPTH_COMPONENT,
                GL_FLOAT,
                depth.as_mut_ptr().cast(),
            );
            OSMesaDestroyContext(ctx);
        }
        // GL's rows run bottom-up.
        let mut img = GlImage {
            width: w,
            height: h,
            rgb: Vec::with_capacity(w * h),
            float: Vec::new(),
            covered: Vec::with_capacity(w * h),
        };
        for row in (0..h).rev() {
            for x in 0..w {
                let i = row * w + x;
                img.rgb.push(match format {
                    Format::Rgba8 | Format::Float => {
                        let c = &color_words;
                        [byte(c, 4 * i), byte(c, 4 * i + 1), byte(c, 4 * i + 2)]
                    }
                    Format::Rgb565 => {
                        let v = u16::from_ne_bytes([
                            byte(&color_words, 2 * i),
                            byte(&color_words, 2 * i + 1),
                        ]);
                        [(v >> 11) as u8, ((v >> 5) & 63) as u8, (v & 31) as u8]
                    }
                });
                img.covered.push(depth[i] < 1.0);
                if format == Format::Float {
                    let c = |k: usize| f32::from_bits(color_words[4 * i + k]);
                    img.float.push([c(0), c(1), c(2)]);
                }
            }
        }
        Ok(img)
    }
}

/// GL's constants for [`GlScene::cull`].
pub mod face {
    /// `GL_FRONT`.
    pub const FRONT: u32 = 0x0404;
    /// `GL_BACK`.
    pub const BACK: u32 = 0x0405;
    /// `GL_FRONT_AND_BACK`.
    pub const FRONT_AND_BACK: u32 = 0x0408;
}
