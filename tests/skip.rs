//! Issue 9 §3, "skip at run time what the scene doesn't need": every skip gives the same bits
//! as the work it skips.
//!
//! - Lighting: zero specular products, lights that add nothing, constant attenuation, against
//!   `Lighting::prepare_into_unskipped` (the general evaluation of every term), point by point
//!   and in whole frames of every shading mode, over randomized lights and materials.
//! - Depth: the closed convex shapes drawn with back-face culling and the depth test off (one
//!   shared depth row) against the depth-tested frame; the torus, which an independent check
//!   here finds non-convex, differs (so the comparison can fail).
//! - Rows: a second frame after `clear_drawn` against one after a full clear, and the reported
//!   changed rows against the rows that really differ.

mod common;

use common::Rng;
use microshade::geometry::{shapes, Mesh};
use microshade::light::{
    Attenuation, Facing, Light, LightModel, LightPosition, Lighting, Material, Specular, Spot,
    Viewer,
};
use microshade::math::{Coeff, Rgb, Unit, Vec3};
use microshade::pipeline::{CachedVertex, Cull, PhongEval, Renderer, Shading};
use microshade::target::{DepthBuffer, Framebuffer};
use microshade::transform::Mat4;

use embedded_graphics_core::pixelcolor::Rgb565;
use embedded_graphics_core::prelude::RgbColor;

const W: u16 = 64;
const H: u16 = 64;
const N: usize = W as usize * H as usize;

fn colour(rng: &mut Rng, zero: f64) -> Rgb {
    if rng.chance(zero) {
        return Rgb::BLACK;
    }
    let c = |rng: &mut Rng| Unit::from_bits(rng.below(32769) as u16);
    Rgb::new(c(rng), c(rng), c(rng))
}

fn vec(rng: &mut Rng, scale: f64) -> Vec3 {
    let u = rng.unit();
    let r = rng.range(0.0, scale);
    common::v3([u[0] * r, u[1] * r, u[2] * r])
}

fn coeff(rng: &mut Rng, zero: f64, hi: f64) -> Coeff {
    if rng.chance(zero) {
        Coeff::ZERO
    } else {
        Coeff::from_num(rng.range(0.0, hi))
    }
}

/// A random light: directional or positional, sometimes black (all three colours zero),
/// sometimes without specular, attenuation with kl = kq = 0 half the time, sometimes a spot.
fn light(rng: &mut Rng) -> Light {
    let dead = rng.chance(0.2);
    let z: f64 = if dead { 1.0 } else { 0.3 };
    let mut l = if rng.chance(0.5) {
        Light::directional(vec(rng, 2.0))
    } else {
        let mut l = Light::point(vec(rng, 6.0));
        l.attenuation = Attenuation {
            constant: if rng.chance(0.5) {
                Coeff::ONE
            } else {
                coeff(rng, 0.1, 2.0)
            },
            linear: coeff(rng, 0.5, 0.5),
            quadratic: coeff(rng, 0.5, 0.2),
        };
        l
    };
    l.ambient = colour(rng, z.max(0.5));
    l.diffuse = colour(rng, z);
    l.specular = colour(rng, if dead { 1.0 } else { 0.5 });
    if rng.chance(0.25) {
        l.spot = Spot::from_degrees(
            vec(rng, 1.0),
            rng.below(40) as u8,
            rng.range(5.0, 90.0) as f32,
        )
        .ok();
    }
    l
}

fn material(rng: &mut Rng, spec_zero: f64) -> Material {
    Material {
        emission: colour(rng, 0.7),
        ambient: colour(rng, 0.2),
        diffuse: colour(rng, 0.1),
        specular: colour(rng, spec_zero),
        shininess: rng.below(129) as u8,
    }
}

fn model(rng: &mut Rng) -> LightModel {
    let mut m = if rng.chance(0.5) {
        LightModel::opengl()
    } else {
        LightModel::classical()
    };
    if rng.chance(0.3) {
        m.viewer = Viewer::Local;
    }
    if rng.chance(0.3) {
        m.two_sided = true;
    }
    if rng.chance(0.2) {
        m.specular = Specular::Reflection;
    }
    m
}

struct Case {
    model: LightModel,
    lights: Vec<Light>,
    material: Material,
}

fn case(rng: &mut Rng) -> Case {
    // Half the cases with directional lights only (the short path), some with one light.
    let count = 1 + rng.below(4) as usize;
    let directional = rng.chance(0.5);
    let lights = (0..count)
        .map(|_| {
            let mut l = light(rng);
            if directional {
                if let LightPosition::Positional(p) = l.position {
                    l.position = LightPosition::Directional(p);
                }
                l.spot = None;
            }
            l
        })
        .collect();
    let mut model = model(rng);
    if directional && rng.chance(0.7) {
        model = LightModel::opengl();
    }
    Case {
        model,
        lights,
        material: material(rng, 0.6),
    }
}

fn prepared(c: &Case) -> (Lighting<4>, Lighting<4>) {
    let mut skipped = Lighting::<4>::empty();
    skipped
        .prepare_into(&c.model, &c.lights, &c.material)
        .expect("four lights fit");
    let mut general = Lighting::<4>::empty();
    general
        .prepare_into_unskipped(&c.model, &c.lights, &c.material)
        .expect("four lights fit");
    (skipped, general)
}

#[test]
fn prepared_skips_shade_every_point_like_the_general_evaluation() {
    let mut rng = Rng(0x5ce1_0001);
    let (mut no_spec, mut dropped, mut dir) = (0, 0, 0);
    for _ in 0..600 {
        let c = case(&mut rng);
        let (s, g) = prepared(&c);
        assert!(!g.skips_specular() && g.active_lights() == c.lights.len());
        no_spec += usize::from(s.skips_specular());
        dropped += c.lights.len() - s.active_lights();
        dir += usize::from(s.is_directional());
        for _ in 0..200 {
            let p = vec(&mut rng, 8.0);
            let n = if rng.chance(0.02) {
                Vec3::ZERO
            } else {
                vec(&mut rng, 3.0)
            };
            let facing = if rng.chance(0.5) {
                Facing::Front
            } else {
                Facing::Back
            };
            assert_eq!(
                s.shade(p, n, facing),
                g.shade(p, n, facing),
                "lights {:?}, material {:?}, model {:?}, p {p:?}, n {n:?}",
                c.lights,
                c.material,
                c.model
            );
        }
    }
    // The skips were taken often enough to be tested.
    assert!(no_spec > 100, "specular skipped in {no_spec} cases");
    assert!(dropped > 50, "{dropped} lights dropped");
    assert!(dir > 100, "{dir} directional cases");
}

#[test]
fn zero_specular_and_dead_lights_are_found_at_preparation() {
    let model = LightModel::opengl();
    let mut m = Material::DEFAULT; // no specular
    let lights = [
        Light::directional(Vec3::from_bits(1 << 16, 1 << 16, 1 << 16)),
        {
            // Black: adds nothing, and positional, so keeping it would cost the general path.
            let mut l = Light::point(Vec3::from_bits(0, 0, 0));
            l.diffuse = Rgb::BLACK;
            l.specular = Rgb::BLACK;
            l
        },
    ];
    let l = Lighting::<2>::prepare(&model, &lights, &m).unwrap();
    assert!(l.skips_specular());
    assert_eq!(l.active_lights(), 1);
    assert!(l.is_directional() && !l.needs_position());
    m.specular = Rgb::grey(Unit::from_bits(1));
    let l = Lighting::<2>::prepare(&model, &lights, &m).unwrap();
    assert!(!l.skips_specular());
}

/// The S1-like sphere drawn with `r` into fresh buffers.
fn render(r: &Renderer<'_, 4>, mesh: &Mesh, depth: bool) -> Vec<Rgb565> {
    let mut color = vec![Rgb565::BLACK; N];
    let mut z = vec![0u16; N];
    let mut cache = vec![CachedVertex::default(); mesh.positions().len()];
    let mut fb = Framebuffer::new(&mut color, W, H).unwrap();
    fb.clear(Rgb565::BLACK);
    let mut zb = if depth {
        DepthBuffer::new(&mut z, W, 0..H).unwrap()
    } else {
        DepthBuffer::shared_row(&mut z[..usize::from(W)], W, 0..H).unwrap()
    };
    zb.clear();
    r.draw_mesh(mesh, &mut cache, &mut fb, &mut zb).unwrap();
    color
}

struct Shape {
    name: &'static str,
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    triangles: Vec<[u16; 3]>,
}

impl Shape {
    fn mesh(&self) -> Mesh<'_> {
        Mesh::new(&self.positions, &self.normals, &self.triangles).unwrap()
    }
}

fn shape(
    name: &'static str,
    size: shapes::ShapeSize,
    f: impl FnOnce(
        &mut [Vec3],
        &mut [Vec3],
        &mut [[u16; 3]],
    ) -> Result<shapes::ShapeSize, shapes::ShapeError>,
) -> Shape {
    let mut s = Shape {
        name,
        positions: vec![Vec3::ZERO; size.vertices],
        normals: vec![Vec3::ZERO; size.vertices],
        triangles: vec![[0; 3]; size.triangles],
    };
    f(&mut s.positions, &mut s.normals, &mut s.triangles).unwrap();
    s
}

fn convex_shapes() -> Vec<Shape> {
    vec![
        shape(
            "S1 sphere",
            shapes::uv_sphere_size(32, 16).unwrap(),
            |p, n, t| shapes::uv_sphere(1.0, 32, 16, p, n, t),
        ),
        shape(
            "coarse sphere",
            shapes::uv_sphere_size(12, 6).unwrap(),
            |p, n, t| shapes::uv_sphere(1.0, 12, 6, p, n, t),
        ),
        shape(
            "icosphere",
            shapes::icosphere_size(2).unwrap(),
            |p, n, t| shapes::icosphere(1.0, 2, p, n, t),
        ),
        shape("cube", shapes::cube_size(), |p, n, t| {
            shapes::cube(0.8, p, n, t)
        }),
        shape("cylinder", shapes::cylinder_size(20).unwrap(), |p, n, t| {
            shapes::cylinder(0.7, 1.4, 20, p, n, t)
        }),
    ]
}

fn torus() -> Shape {
    shape("torus", shapes::torus_size(24, 12).unwrap(), |p, n, t| {
        shapes::torus(0.7, 0.3, 24, 12, p, n, t)
    })
}

/// Closed (every edge in both directions exactly once, vertices welded by position) and
/// convex (every vertex at most `tol` in front of every face plane), in f64: independent of
/// the library and of `bake`'s own check.
fn closed_convex(s: &Shape, tol: f64) -> bool {
    use std::collections::HashMap;
    let key = |v: Vec3| (v.x.to_bits(), v.y.to_bits(), v.z.to_bits());
    let mut ids = HashMap::new();
    let welded: Vec<usize> = s
        .positions
        .iter()
        .map(|&p| {
            let n = ids.len();
            *ids.entry(key(p)).or_insert(n)
        })
        .collect();
    let mut edges: HashMap<(usize, usize), u32> = HashMap::new();
    for t in &s.triangles {
        for k in 0..3 {
            let (a, b) = (
                welded[usize::from(t[k])],
                welded[usize::from(t[(k + 1) % 3])],
            );
            if a == b {
                return false;
            }
            *edges.entry((a, b)).or_default() += 1;
        }
    }
    let closed = edges
        .iter()
        .all(|(&(a, b), &c)| c == 1 && edges.get(&(b, a)) == Some(&1));
    let p: Vec<[f64; 3]> = s.positions.iter().map(|&v| common::f(v)).collect();
    let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let convex = s.triangles.iter().all(|t| {
        let [a, b, c] = t.map(|i| p[usize::from(i)]);
        let (u, v) = (sub(b, a), sub(c, a));
        let n = [
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        ];
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        len == 0.0
            || p.iter().all(|&q| {
                let d = sub(q, a);
                (n[0] * d[0] + n[1] * d[1] + n[2] * d[2]) / len <= tol
            })
    });
    closed && convex
}

fn renderer<'l>(lighting: &'l Lighting<4>, rng: &mut Rng) -> Renderer<'l, 4> {
    let mut r = Renderer::new(lighting, W, H).unwrap();
    let axis = rng.unit();
    let m = Mat4::translate(common::v3([
        rng.range(-0.6, 0.6),
        rng.range(-0.6, 0.6),
        rng.range(-4.5, -2.5),
    ]))
    .mul(&Mat4::rotate(
        rng.range(0.0, 360.0) as f32,
        axis.map(|c| c as f32),
    ));
    r.set_modelview(m);
    r.projection = Mat4::perspective(45.0, 1.0, 1.0, 10.0);
    r
}

#[test]
fn lighting_skips_render_every_mode_like_the_general_evaluation() {
    let mut rng = Rng(0x5ce1_0002);
    let sphere = &convex_shapes()[1];
    let mesh = sphere.mesh();
    for _ in 0..120 {
        let c = case(&mut rng);
        let (s, g) = prepared(&c);
        let mut rs = renderer(&s, &mut rng);
        let mut rg = renderer(&g, &mut Rng(0));
        rg.set_modelview(*rs.modelview());
        rg.projection = rs.projection;
        for (shading, phong) in [
            (Shading::Gouraud, PhongEval::Exact),
            (Shading::Flat, PhongEval::Exact),
            (Shading::Phong, PhongEval::Exact),
            (Shading::Phong, PhongEval::QUADRATIC),
        ] {
            for r in [&mut rs, &mut rg] {
                r.shading = shading;
                r.phong = phong;
                r.cull = if c.model.two_sided {
                    Cull::None
                } else {
                    Cull::Back
                };
            }
            assert!(
                render(&rs, &mesh, true) == render(&rg, &mesh, true),
                "{shading:?} {phong:?}: lights {:?}, material {:?}, model {:?}",
                c.lights,
                c.material,
                c.model
            );
        }
    }
}

#[test]
fn the_checker_finds_the_convex_shapes_convex_and_the_torus_not() {
    for s in convex_shapes() {
        assert!(closed_convex(&s, 4.0 / 65536.0), "{}", s.name);
    }
    assert!(!closed_convex(&torus(), 4.0 / 65536.0));
}

/// The smallest |cos| between a face's normal and the eye ray to its first corner, in f64
/// from the model-view's bits: how close to edge-on the most grazing face is.
fn most_grazing(s: &Shape, m: &Mat4) -> f64 {
    let m = m.m.map(|r| r.map(|x| f64::from(x) / 65536.0));
    let eye = |v: Vec3| {
        let p = common::f(v);
        [0, 1, 2].map(|i| m[i][0] * p[0] + m[i][1] * p[1] + m[i][2] * p[2] + m[i][3])
    };
    let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    s.triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| eye(s.positions[usize::from(i)]));
            let (u, v) = (sub(b, a), sub(c, a));
            let n = [
                u[1] * v[2] - u[2] * v[1],
                u[2] * v[0] - u[0] * v[2],
                u[0] * v[1] - u[1] * v[0],
            ];
            (dot(n, a) / (dot(n, n) * dot(a, a)).sqrt()).abs()
        })
        .fold(f64::INFINITY, f64::min)
}

/// Without the depth test a closed convex mesh drawn with back-face culling gives the
/// depth-tested frame, bit for bit, except where subpixel snapping turns a back face that is
/// edge-on to within about 10⁻³ (in cosine) to the front: that sliver then overlaps the
/// front face beside it, and draw order, not depth, picks the pixel. Found on the cube (one
/// pixel, a face at cos −0.0007) and the S1 sphere (one pixel, 5.8·10⁻⁴). So: every frame
/// whose most grazing face is beyond 0.01 must match, and the others may differ by a few
/// pixels only.
#[test]
fn closed_convex_shapes_need_no_depth_buffer() {
    let mut rng = Rng(0x5ce1_0003);
    let lighting = Lighting::<4>::prepare(
        &LightModel::opengl(),
        &[Light::directional(vec(&mut rng, 1.0))],
        &{
            let mut m = material(&mut rng, 0.0);
            m.shininess = 32;
            m
        },
    )
    .unwrap();
    let (mut drawn, mut frames, mut grazing_diffs) = (0, 0, 0);
    for s in convex_shapes() {
        let mesh = s.mesh().declare_closed_convex();
        assert!(mesh.is_closed_convex());
        for _ in 0..60 {
            let mut r = renderer(&lighting, &mut rng);
            let grazing = most_grazing(&s, r.modelview());
            for shading in [Shading::Gouraud, Shading::Flat, Shading::Phong] {
                r.shading = shading;
                r.depth_test = true;
                let with = render(&r, &mesh, true);
                r.depth_test = false;
                let without = render(&r, &mesh, false);
                let diff = with.iter().zip(&without).filter(|(a, b)| a != b).count();
                frames += 1;
                drawn += with.iter().filter(|&&p| p != Rgb565::BLACK).count();
                if diff == 0 {
                    continue;
                }
                assert!(
                    grazing < 0.01 && diff <= 4,
                    "{} {shading:?}: {diff} pixels differ, most grazing face {grazing:.2e}, \
                     modelview {:?}",
                    s.name,
                    r.modelview()
                );
                grazing_diffs += 1;
            }
        }
    }
    assert!(drawn > 200_000, "{drawn} pixels compared");
    // Most frames are exact; the exceptions are rare (measured: see the README's table).
    assert!(
        grazing_diffs * 50 < frames,
        "{grazing_diffs} of {frames} frames differ"
    );
    println!("{grazing_diffs} of {frames} frames differ (all with a face within 0.01 of edge-on)");
    // The same comparison fails for the torus: it does test the depth buffer's work.
    let t = torus();
    let mesh = t.mesh();
    let differs = (0..40).any(|_| {
        let mut r = renderer(&lighting, &mut rng);
        r.depth_test = true;
        let with = render(&r, &mesh, true);
        r.depth_test = false;
        with != render(&r, &mesh, false)
    });
    assert!(differs);
}

#[test]
fn clearing_only_the_drawn_rows_gives_the_same_frames() {
    let mut rng = Rng(0x5ce1_0004);
    let lighting = Lighting::<4>::prepare(
        &LightModel::opengl(),
        &[Light::directional(Vec3::from_bits(
            1 << 16,
            1 << 16,
            1 << 16,
        ))],
        &material(&mut rng, 0.0),
    )
    .unwrap();
    let shapes = convex_shapes();
    let bg = Rgb565::new(3, 7, 3);
    let (mut full_c, mut full_z) = (vec![bg; N], vec![0u16; N]);
    let (mut part_c, mut part_z) = (vec![bg; N], vec![0u16; N]);
    let mut full = Framebuffer::new(&mut full_c, W, H).unwrap();
    let mut part = Framebuffer::tracked(&mut part_c, W, H).unwrap();
    let mut fz = DepthBuffer::new(&mut full_z, W, 0..H).unwrap();
    let mut pz = DepthBuffer::new(&mut part_z, W, 0..H).unwrap();
    part.clear(bg);
    pz.clear();
    assert_eq!(part.changed_rows().count(), u32::from(H));
    let mut previous: Vec<Rgb565> = vec![bg; N];
    let mut partial_rows = 0;
    for frame in 0..200 {
        let s = &shapes[rng.below(shapes.len() as u64) as usize];
        let mesh = s.mesh();
        let mut r = renderer(&lighting, &mut rng);
        // Some frames far off to the side or behind: few or no rows drawn.
        if rng.chance(0.1) {
            r.set_modelview(Mat4::translate(common::v3([
                rng.range(-3.0, 3.0),
                0.0,
                -3.0,
            ])));
        }
        let mut cache = vec![CachedVertex::default(); mesh.positions().len()];
        full.clear(bg);
        fz.clear();
        if frame > 0 {
            let drawn = part.drawn_rows();
            part.clear_drawn(bg);
            pz.clear_rows(&drawn);
        }
        r.draw_mesh(&mesh, &mut cache, &mut full, &mut fz).unwrap();
        r.draw_mesh(&mesh, &mut cache, &mut part, &mut pz).unwrap();
        assert!(full.data() == part.data(), "frame {frame}");
        let (changed, drawn) = (part.changed_rows(), part.drawn_rows());
        for y in 0..H {
            let row =
                |d: &[Rgb565]| d[usize::from(y) * usize::from(W)..][..usize::from(W)].to_vec();
            if row(part.data()) != row(&previous) {
                assert!(
                    changed.contains(y),
                    "frame {frame}: row {y} changed, not reported"
                );
            }
            if row(part.data()).iter().any(|&p| p != bg) {
                assert!(
                    drawn.contains(y),
                    "frame {frame}: row {y} drawn, not reported"
                );
            }
        }
        partial_rows += u32::from(frame > 0 && changed.count() < u32::from(H));
        previous = part.data().to_vec();
    }
    assert!(
        partial_rows > 100,
        "{partial_rows} frames with fewer changed rows than all"
    );
}
