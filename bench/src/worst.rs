//! The worst-case suite: seeded random scenes with the hard cases, each rendered at 160 × 160
//! in every mode and fast setting ([`modes`]) and compared pixel by pixel with the f64
//! reference rendered from the scene's inputs alone (`microshade_scenes::
//! render_reference_independent`: its own transform, clipping, snapping and culling).
//!
//! The scenes ([`case`]): UV spheres and tori of 6 × 4 to 32 × 16 segments, the teapot, the
//! bunny and a coarse floor; 1–8 lights of every type (directional, point, spot; attenuated or
//! not), local and infinite viewer, both specular forms, shininess 1..=128, two-sided
//! lighting; ordinary views, close-ups that cross the near plane and the screen's edges, and
//! grazing views. About two cases in five have what quadratic Phong evaluates (1–4
//! directional lights without cones, infinite viewer); the others take its exact fallback.
//!
//! Per image and mode ([`Errors`]): the largest channel error in 8-bit levels, the pixels
//! more than one level off, the mean; each raw and "away from the discontinuities": a pixel's
//! error is then the smallest against the reference evaluated with the spot cutoff and the
//! `N·L > 0` gate shifted by `±`[`GATE_BIAS`] (`microshade_ref::shade`'s bias, an angle),
//! which accepts either side of the model's two discontinuous tests within that margin; for
//! Gouraud, which evaluates them at the corners, each corner on either side independently.
//! The reference takes the library's rounding of a corner where the 16.16 precision explains
//! it (`crate::worst_snap`). Pixels covered by only one image (the two snappings disagree at
//! an edge) are counted apart.

use microshade::light::{Attenuation, Light, LightModel, Specular, Spot, Viewer};
use microshade::math::{Rgb, Vec3};
use microshade::pipeline::{Cull, FrontFace, Interpolation, PhongEval, Shading};
use microshade::transform::Mat4;
use microshade_ref::mesh as rm;
use microshade_ref::pipeline::near_edges;
use microshade_ref::raster as rr;
use microshade_scenes::{ref_lighting, ref_polygons, ref_view, Image, OwnedMesh, Scene};

use crate::render::{self, Config, BACKGROUND, DEFAULT_SUBPIXEL_BITS};

/// Image side.
pub const SIZE: u16 = 160;
/// The shift of the spot cutoff and the specular gate (an angle, radians: 0.06°) within which
/// a pixel may take either side of them.
pub const GATE_BIAS: f64 = 1e-3;
/// The suite's default seed.
pub const SEED: u64 = 0x5ca1_ab1e;
/// The scenes CI renders (`tests/worst_case.rs`): the first of the default suite.
pub const CI_IMAGES: usize = 40;

/// One mode and fast setting.
#[derive(Clone, Debug, PartialEq)]
pub struct Mode {
    /// Short name (`gouraud`, `phong-persp4`, `quad16`, …).
    pub name: String,
    /// The configuration (default K and subpixel bits).
    pub config: Config,
}

impl Mode {
    /// Whether its reference is perspective-correct.
    pub fn perspective(&self) -> bool {
        matches!(self.config.interpolation, Interpolation::Perspective { .. })
    }
}

/// Quadratic Phong tolerances measured (eighths of a level; `u8::MAX` unchecked).
pub const QUADRATIC_TOLERANCES: [u8; 4] = [0, 4, 16, u8::MAX];

/// Every mode measured: Gouraud and exact Phong, screen-linear and perspective-correct with
/// exact points at most 1, 2, 4, 8, 16 and 256 pixels apart (closer where the interval bound
/// requires); quadratic Phong at each tolerance and unchecked (screen-linear).
pub fn modes() -> Vec<Mode> {
    let mut v = Vec::new();
    for (shading, base) in [(Shading::Gouraud, "gouraud"), (Shading::Phong, "phong")] {
        v.push(Mode {
            name: base.into(),
            config: Config::defaults(shading),
        });
        for log2_step in [0, 1, 2, 3, 4, 8u8] {
            v.push(Mode {
                name: format!("{base}-persp{}", 1u32 << log2_step),
                config: Config {
                    interpolation: Interpolation::Perspective { log2_step },
                    ..Config::defaults(shading)
                },
            });
        }
    }
    for tolerance in QUADRATIC_TOLERANCES {
        v.push(Mode {
            name: match tolerance {
                u8::MAX => "quad-unchecked".into(),
                t => format!("quad{t}"),
            },
            config: Config {
                phong: PhongEval::Quadratic { tolerance },
                ..Config::defaults(Shading::Phong)
            },
        });
    }
    v
}

/// SplitMix64: a small seeded generator (no dependency).
#[derive(Clone, Debug)]
pub struct Rng(pub u64);

impl Rng {
    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn f(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.f()
    }
    /// Uniform in 0..n.
    pub fn below(&mut self, n: u64) -> u64 {
        self.next_u64() % n.max(1)
    }
    /// True with probability p.
    pub fn chance(&mut self, p: f64) -> bool {
        self.f() < p
    }
    /// A random unit vector.
    pub fn unit(&mut self) -> [f64; 3] {
        loop {
            let v = [
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
            ];
            let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            if l > 0.1 && l <= 1.0 {
                return v.map(|x| x / l);
            }
        }
    }
}

/// The two loaded meshes (teapot and bunny, unit size), read once.
pub struct Meshes {
    teapot: rm::Mesh,
    bunny: rm::Mesh,
}

impl Meshes {
    /// Reads the repository's teapot and bunny (`assets/`).
    pub fn load() -> Result<Meshes, String> {
        let get = |name: &str| {
            microshade_scenes::scene(name)
                .map(|s| s.mesh.source)
                .ok_or(format!("cannot load the {name} mesh"))
        };
        Ok(Meshes {
            teapot: get("teapot")?,
            bunny: get("bunny")?,
        })
    }
}

/// One random scene of the suite.
pub struct Case {
    /// Its index in the suite.
    pub index: usize,
    /// The scene.
    pub scene: Scene,
    /// What it is, for the report (mesh, view, lights).
    pub what: String,
    /// Whether quadratic Phong evaluates it (else it falls back to exact Phong).
    pub quadratic: bool,
}

fn v3(p: [f64; 3]) -> Vec3 {
    Vec3::from_f32(p[0] as f32, p[1] as f32, p[2] as f32).expect("in range")
}

fn colour(rng: &mut Rng, lo: f64, hi: f64) -> Rgb {
    let mut c = || rng.range(lo, hi) as f32;
    Rgb::from_f32(c(), c(), c()).expect("colour")
}

/// A shininess biased towards the narrow highlights: half in 1..=128, half in 64..=128.
fn shininess(rng: &mut Rng) -> u8 {
    if rng.chance(0.5) {
        1 + rng.below(128) as u8
    } else {
        64 + rng.below(65) as u8
    }
}

/// Case `index` of the suite seeded by `seed` (each case has its own generator, so any
/// subset is reproducible alone).
pub fn case(seed: u64, index: usize, meshes: &Meshes) -> Case {
    let mut rng = Rng(seed ^ (index as u64).wrapping_mul(0xd1b5_4a32_d192_ed03));
    let segments = 6 + rng.below(27) as usize;
    let rings = 4 + rng.below(13) as usize;
    let (mesh, mesh_name, closed) = match rng.below(10) {
        0..=2 => (
            rm::uv_sphere(segments, rings),
            format!("sphere {segments}x{rings}"),
            true,
        ),
        3..=4 => (
            rm::torus(0.7, 0.3, segments, rings),
            format!("torus {segments}x{rings}"),
            true,
        ),
        5..=6 => (meshes.teapot.clone(), "teapot".into(), false),
        7 => (meshes.bunny.clone(), "bunny".into(), false),
        _ => {
            let n = 1 + rng.below(4) as usize;
            (
                microshade_scenes::floor_grid(n),
                format!("floor {n}x{n}"),
                false,
            )
        }
    };
    let floor = mesh_name.starts_with("floor");
    // View: ordinary, close-up (crossing the near plane and the screen's edges) or grazing.
    let view = rng.below(3);
    let near = rng.range(0.1, 0.5);
    let projection = Mat4::perspective(rng.range(25.0, 70.0) as f32, 1.0, near as f32, 30.0);
    let distance = match view {
        0 => rng.range(2.2, 4.0),
        1 => rng.range(0.6, 1.5),
        _ => rng.range(1.2, 3.0),
    };
    let offset = if view == 1 { 0.6 } else { 0.25 };
    let at = [
        rng.range(-offset, offset),
        rng.range(-offset, offset),
        -distance,
    ];
    let rotation = if floor {
        // The floor's normal is +y: tilt it towards the eye by a few degrees only when
        // grazing, else anywhere from 10° to 80°.
        let tilt = if view == 2 {
            rng.range(1.0, 12.0)
        } else {
            rng.range(10.0, 80.0)
        };
        Mat4::rotate(tilt as f32, [1.0, 0.0, 0.0])
            .mul(&Mat4::rotate(rng.range(0.0, 360.0) as f32, [0.0, 1.0, 0.0]))
    } else {
        let axis = rng.unit().map(|x| x as f32);
        Mat4::rotate(rng.range(0.0, 360.0) as f32, axis)
    };
    let scale = if floor { 2.0 } else { 1.0 };
    let modelview = Mat4::translate(v3(at))
        .mul(&rotation)
        .mul(&Mat4::scale(v3([scale, scale, scale])));

    let quadratic = rng.chance(0.4);
    let n_lights = if quadratic {
        1 + rng.below(4) as usize
    } else {
        1 + rng.below(8) as usize
    };
    let mut lights = Vec::new();
    let mut kinds = String::new();
    for _ in 0..n_lights {
        let kind = if quadratic { 0 } else { rng.below(3) };
        let mut l = match kind {
            0 => Light::directional(v3(rng.unit())),
            _ => {
                // A positional light around the object, within a few units.
                let u = rng.unit();
                let r = rng.range(0.8, 3.0);
                let p = [at[0] + u[0] * r, at[1] + u[1] * r, at[2] + u[2].abs() * r];
                if kind == 1 {
                    Light::point(v3(p))
                } else {
                    let aim = [
                        at[0] - p[0] + rng.range(-0.3, 0.3),
                        at[1] - p[1] + rng.range(-0.3, 0.3),
                        at[2] - p[2] + rng.range(-0.3, 0.3),
                    ];
                    let spot = Spot::from_degrees(
                        v3(aim),
                        rng.below(65) as u8,
                        rng.range(4.0, 60.0) as f32,
                    )
                    .expect("spot");
                    Light::spot(v3(p), spot)
                }
            }
        };
        kinds.push(['D', 'P', 'S'][kind as usize]);
        l.ambient = colour(&mut rng, 0.0, 0.15);
        l.diffuse = colour(&mut rng, 0.2, 1.0);
        l.specular = colour(&mut rng, 0.3, 1.0);
        if kind != 0 && rng.chance(0.6) {
            l.attenuation =
                Attenuation::from_f32(1.0, rng.range(0.0, 0.5) as f32, rng.range(0.0, 0.3) as f32)
                    .expect("attenuation");
        }
        lights.push(l);
    }
    let mut model = if rng.chance(0.5) {
        LightModel::opengl()
    } else {
        LightModel::classical()
    };
    model.global_ambient = colour(&mut rng, 0.0, 0.2);
    model.viewer = if !quadratic && rng.chance(0.5) {
        Viewer::Local
    } else {
        Viewer::Infinite
    };
    model.specular = if rng.chance(0.5) {
        Specular::HalfVector
    } else {
        Specular::Reflection
    };
    model.two_sided = rng.chance(0.3);
    let diffuse = colour(&mut rng, 0.1, 0.9);
    let material = microshade::light::Material {
        emission: Rgb::BLACK,
        ambient: diffuse,
        diffuse,
        specular: colour(&mut rng, 0.3, 1.0),
        shininess: shininess(&mut rng),
    };
    let cull = if closed && rng.chance(0.7) {
        Cull::Back
    } else {
        Cull::None
    };
    let what = format!(
        "{mesh_name}, {} view, lights {kinds}, {:?} viewer, {:?}, n = {}{}",
        ["ordinary", "close-up", "grazing"][view as usize],
        model.viewer,
        model.specular,
        material.shininess,
        if model.two_sided { ", two-sided" } else { "" }
    );
    Case {
        index,
        scene: Scene {
            name: "random",
            mesh: OwnedMesh::from_ref(mesh),
            modelview,
            projection,
            lights,
            material,
            model,
            cull,
        },
        what,
        quadratic,
    }
}

/// One image's errors against the reference.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Errors {
    /// Pixels both images cover.
    pub both: u64,
    /// Pixels only one image covers.
    pub coverage_mismatch: u64,
    /// Pixels whose visible surface differs because the snappings decide an edge there
    /// differently (measured against the surface behind that edge).
    pub edge: u64,
    /// Largest channel error (levels).
    pub max: u8,
    /// Largest channel error away from the discontinuities.
    pub max_away: u8,
    /// Pixels with a channel more than one level off.
    pub over1: u64,
    /// The same away from the discontinuities.
    pub over1_away: u64,
    /// Sum of the channel errors (levels).
    pub sum: u64,
    /// Where the largest error away from the discontinuities is.
    pub worst_at: (usize, usize),
}

/// The three reference renders of one mode (bias 0, `+GATE_BIAS`, `−GATE_BIAS`), with what
/// tells a geometric difference from a shading one.
pub struct References {
    /// `[0, +b, −b]`.
    pub images: [rr::Image; 3],
    /// The polygon (index into the reference's polygons) of each triangle of the images.
    pub poly_of: Vec<usize>,
    /// Per pixel, the polygons with an ideal edge within [`EDGE_BAND`] of its centre.
    pub near: Vec<Vec<usize>>,
    /// Per polygon (index as in [`References::near`]), its triangles.
    pub pieces: Vec<Vec<rr::RefTriangle>>,
    /// The triangles of the images (fragments' `tri` index them).
    pub tris: Vec<rr::RefTriangle>,
    /// The parameters and lighting of the images.
    pub params: rr::Params,
    /// The corners snapped where the library snapped them
    /// ([`crate::worst_snap::adopt_library_snapping`]).
    pub snapping: crate::worst_snap::SnapStats,
    /// The reference's lighting.
    pub lighting: (
        microshade_ref::Model,
        Vec<microshade_ref::Light>,
        microshade_ref::Material,
    ),
}

/// Distance in subpixels from an ideal edge within which the library's snapping and the
/// reference's may decide a pixel's coverage differently (`tests/raster_independent.rs`
/// bounds it: measured at most 0.47).
pub const EDGE_BAND: f64 = 1.0;

/// The references of `scene` for `shading`, screen-linear or perspective-correct, from the
/// scene's inputs alone (`microshade_ref::pipeline`).
pub fn references(scene: &Scene, shading: Shading, perspective: bool) -> References {
    let view = ref_view(
        &scene.modelview,
        &scene.projection,
        scene.cull,
        FrontFace::Ccw,
        (SIZE, SIZE, DEFAULT_SUBPIXEL_BITS),
    );
    let (polys, snapping) = crate::worst_snap::adopt_library_snapping(
        scene,
        &view,
        ref_polygons(&view, &scene.mesh.mesh()),
    );
    let mut tris = Vec::new();
    let mut poly_of = Vec::new();
    for (k, p) in polys.iter().enumerate().filter(|(_, p)| !p.culled) {
        tris.extend_from_slice(&p.triangles);
        poly_of.extend(std::iter::repeat_n(k, p.triangles.len()));
    }
    let (model, lights, material) = ref_lighting(scene);
    let params = rr::Params {
        width: usize::from(SIZE),
        height: usize::from(SIZE),
        subpixel: 1 << DEFAULT_SUBPIXEL_BITS,
        mode: match shading {
            Shading::Flat => rr::Mode::Flat,
            Shading::Gouraud => rr::Mode::Gouraud,
            Shading::Phong => rr::Mode::Phong,
        },
        perspective,
    };
    let at = |bias: f64| rr::render_biased(&params, &model, &lights, &material, &tris, bias);
    References {
        images: [at(0.0), at(GATE_BIAS), at(-GATE_BIAS)],
        tris: tris.clone(),
        poly_of,
        near: near_edges(&view, &polys, EDGE_BAND),
        pieces: polys.iter().map(|p| p.triangles.clone()).collect(),
        params,
        lighting: (model, lights, material),
        snapping,
    }
}

/// Largest channel difference of `px` from the visible fragment at `(x, y)` among the
/// fragments `keep` accepts (a fragment within 2/65535 in depth of it may win instead in the
/// library's 16-bit depth buffer); None if none is visible.
fn error_among(
    px: [u8; 3],
    img: &rr::Image,
    (x, y): (usize, usize),
    keep: impl Fn(&rr::Fragment) -> bool,
) -> Option<u8> {
    let frags: Vec<&rr::Fragment> = img.pixel(x, y).iter().filter(|f| keep(f)).collect();
    let mut stored = 1.0;
    let mut visible = None;
    for f in &frags {
        if f.z < stored {
            stored = f.z;
            visible = Some(*f);
        }
    }
    let v = visible?;
    let d = |c: [f64; 3]| {
        let r = microshade_ref::to_u8(c);
        (0..3).map(|k| px[k].abs_diff(r[k])).max().unwrap_or(0)
    };
    Some(
        frags
            .iter()
            .filter(|f| (f.z - v.z).abs() <= 2.0 / 65535.0)
            .map(|f| d(f.color))
            .fold(d(v.color), u8::min),
    )
}

/// The error at one pixel against one reference image: against its visible fragment, or,
/// where polygons' ideal edges pass within [`EDGE_BAND`] of the centre, against the visible
/// fragment without one of those polygons or without all of them if that is smaller (the snappings may differ on
/// whether they cover it). The second value says whether that was needed.
fn error_at(
    px: [u8; 3],
    (img, bias): (&rr::Image, f64),
    refs: &References,
    at: (usize, usize),
) -> Option<(u8, bool)> {
    let raw = error_among(px, img, at, |_| true)?;
    let near = &refs.near[at.1 * img.width + at.0];
    if raw <= 1 || near.is_empty() {
        return Some((raw, false));
    }
    // Without any one of those polygons, or without all of them.
    let without_one = near
        .iter()
        .filter_map(|&k| error_among(px, img, at, |f| refs.poly_of[f.tri] != k));
    let without_all = error_among(px, img, at, |f| !near.contains(&refs.poly_of[f.tri]));
    // Or the colour a near polygon would give it if its snapping covered the pixel.
    let px_of = |c: [f64; 3]| {
        let r = microshade_ref::to_u8(c);
        (0..3).map(|k| px[k].abs_diff(r[k])).max().unwrap_or(0)
    };
    let (model, lights, material) = &refs.lighting;
    let covering = near.iter().filter_map(|&k| {
        refs.pieces[k]
            .iter()
            .filter_map(|t| {
                rr::extrapolate(
                    &refs.params,
                    model,
                    lights,
                    material,
                    t,
                    (at.0 as i64, at.1 as i64),
                    bias,
                )
            })
            .max_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(_, f)| px_of(f.color))
    });
    match without_one.chain(without_all).chain(covering).min() {
        Some(e) if e < raw => Some((e, true)),
        _ => Some((raw, false)),
    }
}

/// Gouraud evaluates the discontinuities at the corners: the error at a pixel of the
/// visible reference triangle with each of its corners on either side of them within
/// [`GATE_BIAS`], independently (`microshade_ref::raster::gouraud_range`); `u8::MAX` where
/// no reference triangle is visible.
fn gouraud_either_side(px: [u8; 3], refs: &References, (x, y): (usize, usize)) -> u8 {
    let Some(f) = refs.images[0].visible(x, y) else {
        return u8::MAX;
    };
    let (model, lights, material) = &refs.lighting;
    let Some((lo, hi)) = rr::gouraud_range(
        &refs.params,
        model,
        lights,
        material,
        &refs.tris[f.tri],
        (x as i64, y as i64),
        &[0.0, GATE_BIAS, -GATE_BIAS],
    ) else {
        return u8::MAX;
    };
    let (lo, hi) = (microshade_ref::to_u8(lo), microshade_ref::to_u8(hi));
    (0..3)
        .map(|k| lo[k].saturating_sub(px[k]).max(px[k].saturating_sub(hi[k])))
        .max()
        .unwrap_or(0)
}

/// Compares a library image with its references.
pub fn measure(img: &Image, refs: &References) -> Errors {
    let mut e = Errors::default();
    for y in 0..img.height {
        for x in 0..img.width {
            let i = y * img.width + x;
            let drawn = img.depth[i] != u16::MAX;
            let raw = error_at(img.rgb[i], (&refs.images[0], 0.0), refs, (x, y));
            match (drawn, raw) {
                (true, Some((raw, edge))) => {
                    let mut away = refs.images[1..]
                        .iter()
                        .zip([GATE_BIAS, -GATE_BIAS])
                        .filter_map(|(r, b)| error_at(img.rgb[i], (r, b), refs, (x, y)))
                        .map(|(e, _)| e)
                        .fold(raw, u8::min);
                    if away > 1 && refs.params.mode == rr::Mode::Gouraud {
                        away = away.min(gouraud_either_side(img.rgb[i], refs, (x, y)));
                    }
                    e.both += 1;
                    e.edge += u64::from(edge);
                    e.sum += u64::from(raw);
                    e.over1 += u64::from(raw > 1);
                    e.over1_away += u64::from(away > 1);
                    e.max = e.max.max(raw);
                    if away > e.max_away {
                        e.max_away = away;
                        e.worst_at = (x, y);
                    }
                }
                (false, None) => {}
                _ => e.coverage_mismatch += 1,
            }
        }
    }
    e
}

/// One mode's figures over the suite.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Summary {
    /// The mode's name.
    pub name: String,
    /// Images measured.
    pub images: u64,
    /// Images where the mode's quadratic path could apply (for the quadratic modes).
    pub quadratic_images: u64,
    /// Pixels compared.
    pub pixels: u64,
    /// Pixels only one image covers.
    pub coverage_mismatch: u64,
    /// Pixels measured against the surface behind an edge the snappings decide differently.
    pub edge: u64,
    /// Largest error (levels).
    pub max: u8,
    /// Largest error away from the discontinuities, and the case and pixel where it is.
    pub max_away: u8,
    /// The case of [`Summary::max_away`] (index and description) and the pixel.
    pub worst: Option<(usize, String, (usize, usize))>,
    /// Pixels more than one level off.
    pub over1: u64,
    /// The same away from the discontinuities.
    pub over1_away: u64,
    /// Images with a pixel more than one level off away from the discontinuities.
    pub images_over1: u64,
    /// Sum of the channel errors.
    pub sum: u64,
    /// Host time of all its frames (seconds).
    pub seconds: f64,
    /// The corners its references snapped as the library did.
    pub snapping: crate::worst_snap::SnapStats,
}

impl Summary {
    /// Mean channel error (levels).
    pub fn mean(&self) -> f64 {
        self.sum as f64 / (3 * self.pixels).max(1) as f64
    }

    /// Share of the compared pixels more than one level off (away from the
    /// discontinuities).
    pub fn share_over1(&self) -> f64 {
        self.over1_away as f64 / self.pixels.max(1) as f64
    }

    fn add(&mut self, c: &Case, e: &Errors, refs: &References, seconds: f64) {
        self.snapping.add(&refs.snapping);
        self.images += 1;
        self.quadratic_images += u64::from(c.quadratic);
        self.pixels += e.both;
        self.coverage_mismatch += e.coverage_mismatch;
        self.edge += e.edge;
        self.max = self.max.max(e.max);
        if e.max_away > self.max_away || self.worst.is_none() {
            self.max_away = self.max_away.max(e.max_away);
            self.worst = Some((c.index, c.what.clone(), e.worst_at));
        }
        self.over1 += e.over1;
        self.over1_away += e.over1_away;
        self.images_over1 += u64::from(e.over1_away > 0);
        self.sum += e.sum;
        self.seconds += seconds;
    }
}

/// Runs cases `range` of the suite seeded by `seed` in every mode; `progress` is called after
/// each case with its index and the summaries so far. Returns one summary per mode, in
/// [`modes`] order.
pub fn run(
    seed: u64,
    range: core::ops::Range<usize>,
    mut progress: impl FnMut(usize, &[Summary]),
) -> Result<Vec<Summary>, String> {
    let meshes = Meshes::load()?;
    let modes = modes();
    let mut out: Vec<Summary> = modes
        .iter()
        .map(|m| Summary {
            name: m.name.clone(),
            ..Summary::default()
        })
        .collect();
    for index in range {
        let c = case(seed, index, &meshes);
        let mut refs: Vec<((Shading, bool), References)> = Vec::new();
        for (m, summary) in modes.iter().zip(out.iter_mut()) {
            let key = (m.config.shading, m.perspective());
            if !refs.iter().any(|(k, _)| *k == key) {
                refs.push((key, references(&c.scene, key.0, key.1)));
            }
            let r = &refs.iter().find(|(k, _)| *k == key).expect("made above").1;
            let frame = render::render(&c.scene, &m.config, SIZE, SIZE, BACKGROUND, 1)?;
            let img = render::image(&frame.pixels, &frame.depth, SIZE, SIZE);
            let e = measure(&img, r);
            summary.add(&c, &e, r, frame.median().as_secs_f64());
        }
        progress(index, &out);
    }
    Ok(out)
}
