//! Shared helpers for the rasterization tests: a constant-white lighting, a pixel-exact
//! orthographic renderer, one-off meshes, a write-counting target and the reference coverage
//! of captured triangles.
#![allow(dead_code)]

use core::ops::Range;

use microshade::geometry::Mesh;
use microshade::light::{Light, LightModel, Lighting, Material};
use microshade::math::{Rgb, Vec3};
use microshade::pipeline::{CachedVertex, CapturedTriangle, Cull, DrawStats, Renderer, Shading};
use microshade::target::{DepthBuffer, Pixel, Target};
use microshade::transform::Mat4;
use microshade_ref::raster::covers;

/// Subpixels per pixel (the renderer's default of 4 bits).
pub const S: i64 = 16;

/// One white directional light with a highlight (shininess 32) and white emission: every
/// fragment is drawn, and Phong shading can take its quadratic path.
pub fn directional_lighting() -> Lighting {
    let material = Material {
        emission: Rgb::WHITE,
        specular: Rgb::WHITE,
        shininess: 32,
        ..Material::DEFAULT
    };
    let light = Light::directional(Vec3::from_f32(0.3, 0.5, 1.0).expect("direction"));
    Lighting::new(&LightModel::opengl(), &[light], &material).expect("directional lighting")
}

/// No lights, white emission: every fragment is white, whatever its normal.
pub fn white_lighting() -> Lighting {
    let model = LightModel {
        global_ambient: Rgb::BLACK,
        ..LightModel::classical()
    };
    let material = Material {
        emission: Rgb::WHITE,
        ambient: Rgb::BLACK,
        ..Material::DEFAULT
    };
    Lighting::new(&model, &[], &material).expect("white lighting")
}

/// No lights, no emission: every fragment is black.
pub fn black_lighting() -> Lighting {
    let model = LightModel {
        global_ambient: Rgb::BLACK,
        ..LightModel::classical()
    };
    let material = Material {
        emission: Rgb::BLACK,
        ambient: Rgb::BLACK,
        diffuse: Rgb::BLACK,
        specular: Rgb::BLACK,
        ..Material::DEFAULT
    };
    Lighting::new(&model, &[], &material).expect("black lighting")
}

/// The default material under one white directional light from the upper left front, with
/// some specular, so that a sphere shows a full range of intensities.
pub fn lit_lighting() -> Lighting {
    let mut light = Light::directional(v3(-0.4, 0.5, 0.77));
    light.ambient = Rgb::BLACK;
    let material = Material {
        specular: Rgb::from_f32(0.5, 0.5, 0.5).expect("colour"),
        shininess: 20,
        ..Material::DEFAULT
    };
    Lighting::new(&LightModel::classical(), &[light], &material).expect("lit lighting")
}

pub fn v3(x: f32, y: f32, z: f32) -> Vec3 {
    Vec3::from_f32(x, y, z).expect("coordinates in range")
}

/// A renderer for a `w × h` window where eye-space `(x, y, 0)` lands on window pixel
/// coordinate `(x, y)` (y down): flat, no culling, depth test off.
pub fn pixel_renderer(lighting: &Lighting, w: u16, h: u16) -> Renderer<'_> {
    let mut r = Renderer::new(lighting, w, h).expect("renderer");
    r.projection = Mat4::ortho(0.0, f32::from(w), f32::from(h), 0.0, -1.0, 1.0);
    r.set_modelview(Mat4::IDENTITY);
    r.shading = Shading::Flat;
    r.cull = Cull::None;
    r.depth_test = false;
    r
}

/// A mesh owning its data.
#[derive(Clone, Debug, Default)]
pub struct Owned {
    pub positions: Vec<Vec3>,
    pub normals: Vec<Vec3>,
    pub triangles: Vec<[u16; 3]>,
}

impl Owned {
    /// Triangles given by their eye-space corners (each triangle its own three vertices).
    pub fn triangles(tris: &[[[f32; 3]; 3]]) -> Owned {
        let mut m = Owned::default();
        for t in tris {
            let base = m.positions.len() as u16;
            for p in t {
                m.positions.push(v3(p[0], p[1], p[2]));
                m.normals.push(v3(0.0, 0.0, 1.0));
            }
            m.triangles.push([base, base + 1, base + 2]);
        }
        m
    }

    /// Triangles given by their eye-space corners, which may reach ±32767 although meshes
    /// accept coordinates within ±16384 only: if any corner is beyond that, the mesh holds
    /// the corners halved and the returned model-view (a scale by 2) restores them.
    pub fn eye_triangles(tris: &[[[f32; 3]; 3]]) -> (Owned, Mat4) {
        let big = tris.iter().flatten().flatten().any(|c| c.abs() > 16384.0);
        if !big {
            return (Owned::triangles(tris), Mat4::IDENTITY);
        }
        let halved: Vec<[[f32; 3]; 3]> =
            tris.iter().map(|t| t.map(|p| p.map(|c| c / 2.0))).collect();
        (Owned::triangles(&halved), Mat4::scale(v3(2.0, 2.0, 2.0)))
    }

    /// One triangle in the z = 0 plane, corners in window pixels.
    pub fn flat(tri: [[f32; 2]; 3]) -> Owned {
        Owned::triangles(&[tri.map(|p| [p[0], p[1], 0.0])])
    }

    /// An indexed mesh from the f64 reference's.
    pub fn from_ref(m: &microshade_ref::mesh::Mesh) -> Owned {
        let v = |p: [f64; 3]| v3(p[0] as f32, p[1] as f32, p[2] as f32);
        Owned {
            positions: m.positions.iter().map(|&p| v(p)).collect(),
            normals: m.normals.iter().map(|&p| v(p)).collect(),
            triangles: m
                .triangles
                .iter()
                .map(|t| t.map(|i| u16::try_from(i).expect("u16 index")))
                .collect(),
        }
    }

    pub fn mesh(&self) -> Mesh<'_> {
        Mesh::new(&self.positions, &self.normals, &self.triangles).expect("valid mesh")
    }
}

/// A target without row memory that counts every pixel written, and every write outside
/// `width × rows`.
pub struct Counting<P> {
    pub width: u16,
    pub rows: Range<u16>,
    /// Writes per pixel of the held rows, row-major.
    pub counts: Vec<u32>,
    /// Writes outside the target: `(x, y)` of each (x may exceed u16 if a run overflows).
    pub outside: Vec<(u32, u16)>,
    pub fill_runs: u32,
    pub write_runs: u32,
    _pixel: core::marker::PhantomData<P>,
}

impl<P> Counting<P> {
    pub fn new(width: u16, rows: Range<u16>) -> Self {
        let n = usize::from(width) * usize::from(rows.end - rows.start);
        Counting {
            width,
            rows,
            counts: vec![0; n],
            outside: Vec::new(),
            fill_runs: 0,
            write_runs: 0,
            _pixel: core::marker::PhantomData,
        }
    }

    fn hit(&mut self, y: u16, x: u32) {
        if self.rows.contains(&y) && x < u32::from(self.width) {
            let i = usize::from(y - self.rows.start) * usize::from(self.width) + x as usize;
            self.counts[i] += 1;
        } else {
            self.outside.push((x, y));
        }
    }

    /// Writes of pixel `(x, y)` (an image pixel within the held rows).
    pub fn at(&self, x: u16, y: u16) -> u32 {
        self.counts[usize::from(y - self.rows.start) * usize::from(self.width) + usize::from(x)]
    }

    pub fn total(&self) -> u64 {
        self.counts.iter().map(|&c| u64::from(c)).sum()
    }

    pub fn assert_nothing_outside(&self, what: &str) {
        assert!(
            self.outside.is_empty(),
            "{what}: {} writes outside the {}x{:?} target, first {:?}",
            self.outside.len(),
            self.width,
            self.rows,
            &self.outside[..self.outside.len().min(8)]
        );
    }
}

impl<P: Pixel> Target for Counting<P> {
    type Pixel = P;
    fn width(&self) -> u16 {
        self.width
    }
    fn rows(&self) -> Range<u16> {
        self.rows.clone()
    }
    fn fill_run(&mut self, y: u16, x: u16, len: u16, _: P) {
        self.fill_runs += 1;
        for i in 0..u32::from(len) {
            self.hit(y, u32::from(x) + i);
        }
    }
    fn write_run(&mut self, y: u16, x: u16, pixels: &[P]) {
        self.write_runs += 1;
        for i in 0..pixels.len() as u32 {
            self.hit(y, u32::from(x) + i);
        }
    }
}

/// A full-window depth buffer's storage.
pub fn depth_storage(w: u16, h: u16) -> Vec<u16> {
    vec![DepthBuffer::FAR; usize::from(w) * usize::from(h)]
}

/// Draws `mesh` into a fresh counting target of `w × h`.
pub fn draw_counting<P: Pixel>(
    r: &Renderer<'_>,
    mesh: &Mesh,
    w: u16,
    h: u16,
) -> (Counting<P>, DrawStats) {
    let mut target = Counting::<P>::new(w, 0..h);
    let mut zs = depth_storage(w, h);
    let mut depth = DepthBuffer::new(&mut zs, w, 0..h).expect("depth");
    depth.clear();
    let mut cache = vec![CachedVertex::default(); mesh.positions().len()];
    let stats = r
        .draw_mesh(mesh, &mut cache, &mut target, &mut depth)
        .expect("draw");
    (target, stats)
}

/// The triangles the rasterizer receives.
pub fn captured(r: &Renderer<'_>, mesh: &Mesh) -> Vec<CapturedTriangle> {
    let mut v = Vec::new();
    r.capture(mesh, |t| v.push(*t));
    v
}

/// The subpixel corners of a captured triangle.
pub fn corners(t: &CapturedTriangle) -> [(i64, i64); 3] {
    t.corners.map(|c| (i64::from(c.x), i64::from(c.y)))
}

/// How many of `tris` cover each pixel of the `w × h` image per the reference rule
/// (`microshade_ref::raster::covers`, subpixel `s`), row-major.
pub fn reference_counts(tris: &[CapturedTriangle], w: u16, h: u16, s: i64) -> Vec<u32> {
    let (wi, hi) = (i64::from(w), i64::from(h));
    let mut counts = vec![0u32; usize::from(w) * usize::from(h)];
    for t in tris {
        let v = corners(t);
        // Only the pixels whose centre can lie in the bounding box need the test.
        let lo = |m: i64| (m - s / 2).div_euclid(s);
        let hi_ = |m: i64| (m - s / 2).div_euclid(s) + 1;
        let (xs, ys) = (v.map(|p| p.0), v.map(|p| p.1));
        let x0 = lo(*xs.iter().min().unwrap()).max(0);
        let x1 = hi_(*xs.iter().max().unwrap()).min(wi - 1);
        let y0 = lo(*ys.iter().min().unwrap()).max(0);
        let y1 = hi_(*ys.iter().max().unwrap()).min(hi - 1);
        for py in y0..=y1 {
            for px in x0..=x1 {
                if covers(&v, px, py, s) {
                    counts[(py * wi + px) as usize] += 1;
                }
            }
        }
    }
    counts
}

/// Asserts that the writes equal the reference counts pixel by pixel, listing the first
/// differences.
pub fn assert_counts_equal(what: &str, got: &[u32], want: &[u32], w: u16) {
    assert_eq!(got.len(), want.len());
    let diffs: Vec<String> = got
        .iter()
        .zip(want)
        .enumerate()
        .filter(|(_, (g, e))| g != e)
        .map(|(i, (g, e))| {
            format!(
                "({}, {}): wrote {g}, covered {e}",
                i % usize::from(w),
                i / usize::from(w)
            )
        })
        .collect();
    assert!(
        diffs.is_empty(),
        "{what}: {} pixels differ from the reference coverage, first: {:?}",
        diffs.len(),
        &diffs[..diffs.len().min(10)]
    );
}

/// A perspective camera for the sphere scenes: 40° field of view, near 1, far 10.
pub fn sphere_camera(r: &mut Renderer<'_>, spin: f32) {
    r.projection = Mat4::perspective(40.0, 1.0, 1.0, 10.0);
    let mv = Mat4::translate(v3(0.05, -0.03, -3.2))
        .mul(&Mat4::rotate(spin, [0.3, 1.0, 0.2]))
        .mul(&Mat4::rotate(20.0, [1.0, 0.0, 0.0]));
    r.set_modelview(mv);
}
