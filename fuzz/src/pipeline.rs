//! The pipeline over its whole input domain: any lighting, matrices (raw 16.16 entries over the
//! whole `i32` range, composed), viewports, meshes `Mesh::new` accepts (and the ones it must
//! refuse), shading, culling, interpolation and Phong modes, pixel formats, and targets and
//! depth buffers holding arbitrary bands of arbitrary widths.
//!
//! Checked for each case: no panic; `Mesh::new`, `set_viewport` and the vertex cache accept
//! exactly what their documentation says; nothing is written outside the held rows or into
//! the spare elements after them; a span-writing target and a run-receiving target (no memory)
//! get the same pixels; and with the depth test on, a pixel's colour is written exactly where
//! its depth is (without it, depth is never written).
//!
//! Writes are detected exactly by drawing each case twice, into colour buffers cleared to two
//! different values: the rasterizer never reads colour, so a pixel that was written holds the
//! same value after both draws and a pixel that was not keeps the two different clears.

use crate::input::Input;
use core::ops::Range;
use embedded_graphics_core::pixelcolor::{BinaryColor, Gray8, Rgb565, Rgb888};
use microshade::geometry::{Mesh, MeshError, COORDINATE_LIMIT};
use microshade::light::{LightError, Lighting};
use microshade::math::Vec3;
use microshade::pipeline::{
    CachedVertex, Cull, DrawStats, FlatNormal, FrontFace, Interpolation, PhongEval, Preset,
    RenderError, Renderer, Shading,
};
use microshade::target::{DepthBuffer, Framebuffer, Pixel, Target};

/// Largest colour buffer a case draws into, in pixels (a band of a wide image is one row).
const BUDGET: usize = 8192;

/// What the cases did, summed: the seeded tests check that the drawing code is reached.
#[derive(Clone, Copy, Debug, Default)]
pub struct Report {
    /// Cases that reached drawing.
    pub cases_drawn: u32,
    /// Cases that wrote at least one pixel.
    pub cases_writing: u32,
    /// Cases that wrote pixels with the depth test on.
    pub cases_depth_writing: u32,
    /// Pixels written (counted once per pass).
    pub pixels: u64,
    /// Draw statistics, summed.
    pub triangles: u64,
    /// Triangles clipped.
    pub clipped: u64,
    /// Triangle pieces rasterized.
    pub rasterized: u64,
    /// Of those, by quadratic Phong.
    pub quadratic: u64,
    /// Cases writing pixels, per format (Rgb565, Rgb888, Gray8, BinaryColor, levels).
    pub writing_by_format: [u32; 5],
    /// Inputs that the library refused as documented (mesh, viewport, cache, lights).
    pub refused: u32,
}

impl Report {
    /// Adds another report.
    pub fn add(&mut self, o: &Report) {
        self.cases_drawn += o.cases_drawn;
        self.cases_writing += o.cases_writing;
        self.cases_depth_writing += o.cases_depth_writing;
        self.pixels += o.pixels;
        self.triangles += o.triangles;
        self.clipped += o.clipped;
        self.rasterized += o.rasterized;
        self.quadratic += o.quadratic;
        for i in 0..5 {
            self.writing_by_format[i] += o.writing_by_format[i];
        }
        self.refused += o.refused;
    }
}

/// A pixel that keeps its levels and enforces the [`Pixel`] contract: every level within
/// `SCALE` (the channel scales differ, as in RGB565, so a channel mix-up shows).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Levels(pub [u32; 3]);

impl Pixel for Levels {
    const SCALE: [u32; 3] = [31, 63, 255];
    fn from_levels(r: u32, g: u32, b: u32, _: u16, _: u16) -> Self {
        assert!(
            r <= 31 && g <= 63 && b <= 255,
            "levels ({r}, {g}, {b}) beyond SCALE {:?}",
            Self::SCALE
        );
        Levels([r, g, b])
    }
}

/// Two different clear values of a format.
pub trait Clears: Pixel + PartialEq + core::fmt::Debug {
    /// The first.
    const A: Self;
    /// The second, different from `A`.
    const B: Self;
}

impl Clears for Rgb565 {
    const A: Self = Rgb565::new(1, 2, 3);
    const B: Self = Rgb565::new(30, 61, 28);
}
impl Clears for Rgb888 {
    const A: Self = Rgb888::new(1, 2, 3);
    const B: Self = Rgb888::new(250, 251, 252);
}
impl Clears for Gray8 {
    const A: Self = Gray8::new(3);
    const B: Self = Gray8::new(252);
}
impl Clears for BinaryColor {
    const A: Self = BinaryColor::Off;
    const B: Self = BinaryColor::On;
}
impl Clears for Levels {
    // Levels no shading can produce.
    const A: Self = Levels([u32::MAX; 3]);
    const B: Self = Levels([u32::MAX - 1; 3]);
}

/// A target without memory: it receives runs, and checks each lies within it.
struct Runs<P> {
    width: u16,
    rows: Range<u16>,
    px: Vec<P>,
}

impl<P: Pixel> Runs<P> {
    fn put(&mut self, y: u16, x: u16, n: usize, p: impl Fn(usize) -> P) {
        assert!(
            self.rows.contains(&y) && usize::from(x) + n <= usize::from(self.width),
            "run of {n} at ({x}, {y}) outside {} × {:?}",
            self.width,
            self.rows
        );
        let i = usize::from(y - self.rows.start) * usize::from(self.width) + usize::from(x);
        for k in 0..n {
            self.px[i + k] = p(k);
        }
    }
}

impl<P: Pixel> Target for Runs<P> {
    type Pixel = P;
    fn width(&self) -> u16 {
        self.width
    }
    fn rows(&self) -> Range<u16> {
        self.rows.clone()
    }
    fn fill_run(&mut self, y: u16, x: u16, len: u16, pixel: P) {
        self.put(y, x, usize::from(len), |_| pixel);
    }
    fn write_run(&mut self, y: u16, x: u16, pixels: &[P]) {
        self.put(y, x, pixels.len(), |k| pixels[k]);
    }
}

/// A band: width, the rows asked for at creation, where `set_rows` moves it, and how many
/// spare elements follow it in its slice.
#[derive(Clone, Debug)]
pub struct Band {
    /// Width.
    pub width: u16,
    /// Rows held.
    pub height: u16,
    /// The first row at creation.
    pub start: u16,
    /// The first row after `set_rows`.
    pub moved_to: u16,
    /// Spare elements after the band.
    pub slack: usize,
}

impl Band {
    /// Elements held.
    pub fn len(&self) -> usize {
        usize::from(self.width) * usize::from(self.height)
    }

    /// The rows at creation.
    pub fn rows(&self) -> Range<u16> {
        self.start..self.start + self.height
    }
}

/// A band of a `vw × vh` image at any rows (beyond the image too), of any width within
/// [`BUDGET`] pixels.
pub fn band(inp: &mut Input, vw: u16, vh: u16) -> Band {
    let width = match inp.byte() % 4 {
        0 => inp.range(1, BUDGET as u32) as u16,
        1 => vw.saturating_add(inp.below(4) as u16).max(1),
        _ => vw,
    }
    .min(BUDGET as u16);
    let max_h = (BUDGET / usize::from(width)).clamp(1, 64) as u32;
    let height = inp.range(1, max_h) as u16;
    let mut start = || match inp.byte() % 8 {
        0..=2 => 0,
        3 | 4 => inp.below(u32::from(vh)) as u16,
        5 => inp.u16(),
        6 => vh.saturating_sub(height),
        _ => (vh / 2).saturating_sub(height / 2),
    };
    let (s, m) = (start(), start());
    Band {
        width,
        height,
        start: s.min(u16::MAX - height),
        moved_to: m,
        slack: inp.below(5) as usize,
    }
}

/// The expected verdict of `Mesh::new`, from its documentation.
fn mesh_verdict(pos: &[Vec3], nrm: &[Vec3], tris: &[[u16; 3]]) -> Result<(), MeshError> {
    let ok = |v: &Vec3| {
        [v.x, v.y, v.z]
            .iter()
            .all(|c| c.to_bits().unsigned_abs() <= COORDINATE_LIMIT as u32)
    };
    if let Some(v) = (0..pos.len()).find(|&v| !ok(&pos[v]) || !ok(&nrm[v])) {
        return Err(MeshError::CoordinateOutOfRange { vertex: v });
    }
    for (t, tri) in tris.iter().enumerate() {
        if let Some(&index) = tri.iter().find(|&&i| usize::from(i) >= pos.len()) {
            return Err(MeshError::IndexOutOfRange { triangle: t, index });
        }
        if tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2] {
            return Err(MeshError::DegenerateFace { triangle: t });
        }
    }
    Ok(())
}

/// Decodes and checks one case over the whole domain.
pub fn run(data: &[u8]) -> Report {
    check(Input::new(data))
}

/// Decodes and checks one case with bounded matrices ([`Input::bounded`]).
pub fn run_bounded(data: &[u8]) -> Report {
    check(Input::new_bounded(data))
}

fn check(mut inp: Input) -> Report {
    let mut rep = Report::default();

    // Switches first: the leading bytes decide the structure.
    let format = inp.below(5);
    let shading = [Shading::Flat, Shading::Gouraud, Shading::Phong][inp.below(3) as usize];
    let cull = [Cull::None, Cull::Back, Cull::Front][inp.below(3) as usize];
    let front_face = if inp.bool() {
        FrontFace::Ccw
    } else {
        FrontFace::Cw
    };
    let depth_test = !inp.byte().is_multiple_of(4);
    let flat_normal = if inp.bool() {
        FlatNormal::Face
    } else {
        FlatNormal::Provoking
    };
    let interpolation = if inp.bool() {
        Interpolation::Linear
    } else {
        Interpolation::Perspective {
            log2_step: inp.byte(),
        }
    };
    let phong = match inp.below(3) {
        0 => PhongEval::Exact,
        1 => PhongEval::QUADRATIC,
        _ => PhongEval::Quadratic {
            tolerance: inp.byte(),
        },
    };
    let preset = match inp.below(16) {
        0 => Some(Preset::Fast),
        1 => Some(Preset::Balanced),
        2 => Some(Preset::PerspectiveCorrect),
        _ => None,
    };

    // Lighting: up to 8 lights, anything in them.
    let n_lights = inp.below(9) as usize;
    let plain = inp.byte().is_multiple_of(4);
    let lights: Vec<_> = (0..n_lights)
        .map(|_| {
            if plain {
                inp.plain_light()
            } else {
                inp.light()
            }
        })
        .collect();
    let mut model = inp.light_model();
    if plain {
        model.viewer = microshade::light::Viewer::Infinite;
    }
    let material = inp.material();
    if n_lights > 2 {
        let e = Lighting::<2, 16>::prepare(&model, &lights, &material).err();
        assert_eq!(
            e,
            Some(LightError::TooManyLights {
                given: n_lights,
                max: 2
            })
        );
    }
    let lighting =
        Lighting::<8, 128>::prepare(&model, &lights, &material).expect("up to 8 lights fit");

    // Viewport: any request is accepted exactly when documented.
    let (rw, rh, rb) = (inp.u16(), inp.u16(), inp.below(10));
    let valid = |w: u16, h: u16, b: u32| {
        (1..=8).contains(&b) && w > 0 && h > 0 && (u32::from(w.max(h)) << b) <= 1 << 15
    };
    // Renderer::new takes the most subpixel bits, from 4 down, that the size allows.
    let r = Renderer::new(&lighting, rw, rh);
    assert_eq!(r.is_ok(), valid(rw, rh, 1), "Renderer::new({rw}, {rh})");
    let mut r = Renderer::new(&lighting, 1, 1).expect("1 × 1");
    assert_eq!(r.set_viewport(rw, rh, rb).is_ok(), valid(rw, rh, rb));
    let bits = inp.range(1, 8);
    let max_side = (1u32 << 15) >> bits;
    let mut side = || match inp.byte() % 4 {
        0 => inp.range(1, max_side) as u16,
        1 => max_side as u16,
        _ => inp.range(1, max_side.min(64)) as u16,
    };
    let (vw, vh) = (side(), side());
    r.set_viewport(vw, vh, bits).expect("a valid viewport");
    r.shading = shading;
    r.cull = cull;
    r.front_face = front_face;
    r.depth_test = depth_test;
    r.flat_normal = flat_normal;
    r.interpolation = interpolation;
    r.phong = phong;
    if let Some(p) = preset {
        assert_eq!(r.apply_preset(p).is_ok(), valid(vw, vh, 4));
    }
    r.set_modelview(inp.matrix());
    r.projection = if inp.bool() {
        inp.camera()
    } else {
        inp.matrix()
    };

    // The mesh: coordinates over the whole range or near the origin.
    let nv = inp.range(3, 16) as usize;
    let wide = inp.byte().is_multiple_of(4);
    let mut pos = Vec::with_capacity(nv);
    let mut nrm = Vec::with_capacity(nv);
    for _ in 0..nv {
        pos.push(if wide || inp.byte().is_multiple_of(16) {
            inp.vec3()
        } else {
            inp.small_vec3()
        });
        nrm.push(if inp.bool() {
            inp.vec3()
        } else {
            inp.small_vec3()
        });
    }
    let nt = inp.below(25) as usize;
    let stray = inp.byte().is_multiple_of(8);
    let tris: Vec<[u16; 3]> = (0..nt)
        .map(|_| {
            let n = nv as u32 + if stray { 2 } else { 0 };
            [0; 3].map(|_: u16| inp.below(n) as u16)
        })
        .collect();
    let verdict = mesh_verdict(&pos, &nrm, &tris);
    let got = Mesh::new(&pos, &nrm, &tris).map(|_| ());
    assert_eq!(got, verdict, "Mesh::new");
    if verdict.is_err() {
        rep.refused += 1;
        // Bring it into the accepted domain and go on.
        let clamp = |v: Vec3| {
            let c = |s: i32| s.clamp(-COORDINATE_LIMIT, COORDINATE_LIMIT);
            Vec3::from_bits(c(v.x.to_bits()), c(v.y.to_bits()), c(v.z.to_bits()))
        };
        pos.iter_mut().for_each(|v| *v = clamp(*v));
        nrm.iter_mut().for_each(|v| *v = clamp(*v));
    }
    let tris: Vec<[u16; 3]> = tris
        .into_iter()
        .filter(|t| {
            t.iter().all(|&i| usize::from(i) < nv) && t[0] != t[1] && t[1] != t[2] && t[0] != t[2]
        })
        .collect();
    let mesh = Mesh::new(&pos, &nrm, &tris).expect("a repaired mesh");

    let target = band(&mut inp, vw, vh);
    let depth = if inp.byte().is_multiple_of(4) {
        band(&mut inp, vw, vh)
    } else {
        Band {
            slack: inp.below(5) as usize,
            ..target.clone()
        }
    };
    let far = inp.bool();
    let mut seed = inp.u32() | 1;
    let mut zinit = vec![0u16; depth.len() + depth.slack];
    for z in zinit.iter_mut() {
        // xorshift32: depth contents the input need not spell out.
        seed ^= seed << 13;
        seed ^= seed >> 17;
        seed ^= seed << 5;
        *z = if far { DepthBuffer::FAR } else { seed as u16 };
    }
    let passes = 1 + inp.below(3);
    let short_cache = inp.byte().is_multiple_of(16);
    let cache_len = if short_cache {
        inp.below(nv as u32) as usize
    } else {
        nv + inp.below(3) as usize
    };
    let mut cache = vec![CachedVertex::default(); cache_len];
    let c = Case {
        r: &r,
        mesh: &mesh,
        target,
        depth,
        zinit,
        passes,
        nt: tris.len(),
        r_height: vh,
    };
    if short_cache {
        let want = RenderError::CacheTooSmall {
            needed: nv,
            given: cache_len,
        };
        assert_eq!(r.process(&mesh, &mut cache), Err(want));
        rep.refused += 1;
    }
    rep.cases_drawn = 1;
    match format {
        0 => c.check::<Rgb565>(&mut cache, &mut inp, 0, &mut rep),
        1 => c.check::<Rgb888>(&mut cache, &mut inp, 1, &mut rep),
        2 => c.check::<Gray8>(&mut cache, &mut inp, 2, &mut rep),
        3 => c.check::<BinaryColor>(&mut cache, &mut inp, 3, &mut rep),
        _ => c.check::<Levels>(&mut cache, &mut inp, 4, &mut rep),
    }
    rep
}

struct Case<'a, 'l> {
    r: &'a Renderer<'l>,
    mesh: &'a Mesh<'a>,
    target: Band,
    depth: Band,
    zinit: Vec<u16>,
    passes: u32,
    nt: usize,
    /// The viewport's height.
    r_height: u16,
}

/// One draw's results: colour buffer, depth buffer, stats, the rows held after `set_rows`.
struct Drawn<P> {
    px: Vec<P>,
    z: Vec<u16>,
    stats: Result<DrawStats, RenderError>,
    rows: Range<u16>,
    zrows: Range<u16>,
}

impl Case<'_, '_> {
    /// Draws into a framebuffer cleared to `clear`, or with `runs` (the rows the framebuffer
    /// held) into a target without memory.
    fn draw<P: Clears>(
        &self,
        clear: P,
        cache: &[CachedVertex],
        runs: Option<Range<u16>>,
    ) -> Drawn<P> {
        let (t, d) = (&self.target, &self.depth);
        let mut z = self.zinit.clone();
        let mut db = DepthBuffer::new(&mut z, d.width, d.start..d.start + d.height).expect("depth");
        db.set_rows(d.moved_to);
        let zrows = db.rows();
        let (px, stats, rows) = if let Some(rows) = runs {
            let mut target = Runs {
                width: t.width,
                rows: rows.clone(),
                px: vec![clear; usize::from(t.width) * rows.len()],
            };
            let s = self
                .r
                .draw_processed(self.mesh, cache, &mut target, &mut db);
            (target.px, s, rows)
        } else {
            let mut px = vec![clear; t.len() + t.slack];
            let mut fb = Framebuffer::band(&mut px, t.width, t.start..t.start + t.height)
                .expect("framebuffer");
            fb.set_rows(t.moved_to);
            let rows = fb.rows();
            let s = self.r.draw_processed(self.mesh, cache, &mut fb, &mut db);
            (px, s, rows)
        };
        Drawn {
            px,
            z,
            stats,
            rows,
            zrows,
        }
    }

    fn check<P: Clears>(
        mut self,
        cache: &mut [CachedVertex],
        inp: &mut Input,
        format: usize,
        rep: &mut Report,
    ) {
        let nv = self.mesh.positions().len();
        if cache.len() < nv {
            // A short cache is refused and nothing is drawn.
            let a = self.draw::<P>(P::A, cache, None);
            let want = RenderError::CacheTooSmall {
                needed: nv,
                given: cache.len(),
            };
            assert_eq!(a.stats, Err(want));
            assert!(a.px.iter().all(|p| *p == P::A), "drew with a short cache");
            assert_eq!(a.z, self.zinit, "depth written with a short cache");
            return;
        }
        self.r.process(self.mesh, cache).expect("cache fits");
        let mut wrote = false;
        for pass in 0..self.passes {
            if pass > 0 {
                // The next band: the same cache, the buffers moved to other rows.
                let vh = self.r_height;
                let row = |inp: &mut Input| {
                    if inp.bool() {
                        inp.below(u32::from(vh)) as u16
                    } else {
                        inp.u16()
                    }
                };
                self.target.moved_to = row(inp);
                self.depth.moved_to = if inp.bool() {
                    self.target.moved_to
                } else {
                    row(inp)
                };
            }
            let a = self.draw(P::A, cache, None);
            let b = self.draw(P::B, cache, None);
            let runs = self.draw(P::A, cache, Some(a.rows.clone()));
            let stats = a.stats.expect("draw");
            assert_eq!(b.stats, Ok(stats), "the same draw, different stats");
            assert_eq!(runs.stats, Ok(stats), "run target, different stats");
            assert_eq!(stats.triangles as usize, self.nt);
            assert!(stats.quadratic <= stats.rasterized);
            assert_eq!(a.z, b.z, "depth differs between identical draws");
            assert_eq!(runs.z, a.z, "run target: depth differs");
            let (t, d) = (&self.target, &self.depth);
            let n = usize::from(t.width) * a.rows.len();
            assert_eq!(&runs.px[..], &a.px[..n], "run target: pixels differ");
            assert!(a.px[n..].iter().all(|p| *p == P::A), "wrote past the band");
            assert!(b.px[n..].iter().all(|p| *p == P::B), "wrote past the band");
            let zn = usize::from(d.width) * a.zrows.len();
            assert_eq!(a.z[zn..], self.zinit[zn..], "depth written past the band");

            let written = |x: u16, y: u16| -> bool {
                if x >= t.width || !a.rows.contains(&y) {
                    return false;
                }
                let i = usize::from(y - a.rows.start) * usize::from(t.width) + usize::from(x);
                a.px[i] == b.px[i]
            };
            let zchanged = |x: u16, y: u16| -> bool {
                if x >= d.width || !a.zrows.contains(&y) {
                    return false;
                }
                let i = usize::from(y - a.zrows.start) * usize::from(d.width) + usize::from(x);
                a.z[i] != self.zinit[i]
            };
            let mut count = 0u64;
            for y in a.rows.clone() {
                for x in 0..t.width {
                    if written(x, y) {
                        count += 1;
                        if self.r.depth_test {
                            assert!(zchanged(x, y), "colour without depth at ({x}, {y})");
                        }
                    }
                }
            }
            for y in a.zrows.clone() {
                for x in 0..d.width {
                    if zchanged(x, y) {
                        assert!(self.r.depth_test, "depth written with the test off");
                        assert!(written(x, y), "depth without colour at ({x}, {y})");
                    }
                }
            }
            rep.pixels += count;
            rep.triangles += u64::from(stats.triangles);
            rep.clipped += u64::from(stats.clipped);
            rep.rasterized += u64::from(stats.rasterized);
            rep.quadratic += u64::from(stats.quadratic);
            if count > 0 {
                wrote = true;
                if self.r.depth_test {
                    rep.cases_depth_writing = 1;
                }
            }
        }
        if wrote {
            rep.cases_writing = 1;
            rep.writing_by_format[format] = 1;
        }
    }
}
