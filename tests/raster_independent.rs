//! Coverage against a reference that shares nothing with the pipeline's geometry: the f64
//! stage of `microshade_ref::pipeline` transforms, clips (near/far), projects, snaps and
//! culls from the scene's inputs alone (the exact values of the 16.16 matrices, the viewport,
//! the mesh), then decides coverage with the document's top-left rule. The pipeline draws the
//! same scene with the depth test off into a counting target; the two counts are compared
//! pixel by pixel.
//!
//! Tolerance, from `docs/raster-model.md`'s precision: a snapped corner is within half a
//! subpixel of its ideal position per axis (√2/2 subpixel), in the reference as in the
//! pipeline, whose 16.16 transform adds at most a few 2⁻¹⁶ of the clip coordinates (under a
//! quarter subpixel for these windows). A snapped edge is then within √2/2 + ¼ < 1 subpixel
//! of the ideal edge, so a pixel the two may legitimately disagree on has its centre within
//! [`BAND`] = 1 subpixel of an ideal edge: a rounding tie, or a corner the 16.16 transform
//! puts on the other side of one. Every other difference fails. The differing pixels within
//! the band are counted, printed and bounded (a share of the covered pixels), not hidden.

mod common;
mod support;

use common::Rng;
use embedded_graphics::pixelcolor::Rgb565;
use microshade::pipeline::{Cull, FrontFace, Renderer, Shading};
use microshade::transform::Mat4;
use microshade_ref::mesh as rm;
use microshade_scenes::{ref_polygons, ref_view, scene, SCENE_NAMES};
use support::{draw_counting, white_lighting, Owned};

/// Distance in subpixels from an ideal edge within which two snappings may disagree.
const BAND: f64 = 1.0;

/// What one comparison found.
#[derive(Clone, Copy, Debug, Default)]
struct Tally {
    /// Pixels the reference covers at least once.
    covered: u64,
    /// Pixels whose write count differs, centre within the band.
    in_band: u64,
    /// The largest distance (subpixels) of a differing pixel from an ideal edge.
    worst: f64,
    /// Polygons with a snapped corner on a rounding tie.
    ties: u64,
    /// Reference polygons (after culling).
    polygons: u64,
    /// Polygons cut by the near or far plane (more than three corners, or a corner on a
    /// plane).
    cut: u64,
}

impl Tally {
    fn add(&mut self, o: Tally) {
        self.covered += o.covered;
        self.in_band += o.in_band;
        self.worst = self.worst.max(o.worst);
        self.ties += o.ties;
        self.polygons += o.polygons;
        self.cut += o.cut;
    }
}

/// Draws `mesh` with `r` (configured for `w × h` at `bits` subpixel bits) and compares its
/// writes with the independent reference's coverage; fails on any difference outside the
/// band.
fn check(what: &str, r: &mut Renderer<'_>, owned: &Owned, size: (u16, u16, u32)) -> Tally {
    let (t, outside) = compare(what, r, owned, size, (*r.modelview(), r.front_face));
    assert!(
        outside.is_empty(),
        "{what}: {} pixels differ from the independent reference beyond the {BAND}-subpixel \
         band, first: {:?}",
        outside.len(),
        &outside[..outside.len().min(8)]
    );
    t
}

/// [`check`]'s comparison, the reference taking its own model-view and front face; returns the differences
/// outside the band.
fn compare(
    what: &str,
    r: &mut Renderer<'_>,
    owned: &Owned,
    (w, h, bits): (u16, u16, u32),
    (ref_modelview, ref_front): (Mat4, FrontFace),
) -> (Tally, Vec<String>) {
    r.set_viewport(w, h, bits).expect("viewport");
    r.depth_test = false;
    r.shading = Shading::Flat;
    let mesh = owned.mesh();
    let (target, _) = draw_counting::<Rgb565>(r, &mesh, w, h);
    target.assert_nothing_outside(what);
    let view = ref_view(
        &ref_modelview,
        &r.projection,
        r.cull,
        ref_front,
        (w, h, bits),
    );
    let polys = ref_polygons(&view, &mesh);
    let (want, dist) = microshade_ref::pipeline::coverage(&view, &polys, BAND + 1.0);
    let mut t = Tally {
        polygons: polys.iter().filter(|p| !p.culled).count() as u64,
        ties: polys.iter().filter(|p| p.tie).count() as u64,
        cut: polys.iter().filter(|p| p.snapped.len() > 3).count() as u64,
        ..Tally::default()
    };
    let mut outside = Vec::new();
    for (i, (&got, &exp)) in target.counts.iter().zip(&want).enumerate() {
        t.covered += u64::from(exp > 0);
        if got == exp {
            continue;
        }
        if dist[i] <= BAND {
            t.in_band += 1;
            t.worst = t.worst.max(dist[i]);
        } else {
            outside.push(format!(
                "({}, {}): wrote {got}, covered {exp}, {:.2} subpixels from an edge",
                i % usize::from(w),
                i / usize::from(w),
                dist[i]
            ));
        }
    }
    (t, outside)
}

fn v3(p: [f64; 3]) -> microshade::math::Vec3 {
    support::v3(p[0] as f32, p[1] as f32, p[2] as f32)
}

#[test]
fn demo_scenes_cover_the_independent_reference_pixels() {
    let lighting = white_lighting();
    let mut all = Tally::default();
    for name in SCENE_NAMES.iter().copied().chain(["floor"]) {
        let s = scene(name).expect("scene");
        let owned = Owned::from_ref(&s.mesh.source);
        for (w, h, bits) in [(160, 160, 4), (240, 240, 4), (97, 61, 2), (128, 128, 6)] {
            let mut r = Renderer::new(&lighting, w, h).expect("renderer");
            r.set_modelview(s.modelview);
            r.projection = s.projection;
            r.cull = s.cull;
            let t = check(
                &format!("{name} {w}x{h} {bits} bits"),
                &mut r,
                &owned,
                (w, h, bits),
            );
            assert!(t.covered > 200, "{name}: only {} pixels covered", t.covered);
            all.add(t);
        }
    }
    println!("demo scenes: {all:?}");
    // Measured on main de1cd50: 2 of 300 046 covered pixels differ, at most 0.40 subpixel
    // from an ideal edge. Bounds: 1 in 20 000, 0.6 subpixel.
    assert!(all.in_band * 20_000 <= all.covered, "{all:?}");
    assert!(all.worst <= 0.6, "{all:?}");
}

/// A random projection: perspective, an off-centre frustum or an orthographic box, with near
/// and far planes that the meshes below cross.
fn random_projection(rng: &mut Rng) -> (Mat4, f64, f64) {
    let near = rng.range(0.05, 2.0);
    let far = near * rng.range(1.5, 60.0);
    let m = match rng.below(3) {
        0 => Mat4::perspective(
            rng.range(15.0, 120.0) as f32,
            rng.range(0.5, 2.0) as f32,
            near as f32,
            far as f32,
        ),
        1 => {
            let (l, b) = (rng.range(-1.5, 0.2) * near, rng.range(-1.5, 0.2) * near);
            let (r, t) = (
                l + rng.range(0.2, 2.0) * near,
                b + rng.range(0.2, 2.0) * near,
            );
            Mat4::frustum(
                l as f32,
                r as f32,
                b as f32,
                t as f32,
                near as f32,
                far as f32,
            )
        }
        _ => {
            let half = rng.range(0.5, 8.0);
            Mat4::ortho(
                -half as f32,
                half as f32,
                -half as f32,
                half as f32,
                near as f32,
                far as f32,
            )
        }
    };
    (m, near, far)
}

/// A random mesh of about unit size: a coarse or fine sphere or torus, or a soup of random,
/// sliver, grazing and degenerate triangles.
fn random_mesh(rng: &mut Rng) -> Owned {
    match rng.below(3) {
        0 => Owned::from_ref(&rm::uv_sphere(
            6 + rng.below(27) as usize,
            4 + rng.below(13) as usize,
        )),
        1 => Owned::from_ref(&rm::torus(
            0.7,
            0.3,
            6 + rng.below(27) as usize,
            4 + rng.below(13) as usize,
        )),
        _ => {
            let mut tris = Vec::new();
            for _ in 0..40 {
                let a = [
                    rng.range(-1.0, 1.0),
                    rng.range(-1.0, 1.0),
                    rng.range(-1.0, 1.0),
                ];
                let mut b = [
                    rng.range(-1.0, 1.0),
                    rng.range(-1.0, 1.0),
                    rng.range(-1.0, 1.0),
                ];
                let t = rng.f();
                let mut c = [0.0; 3];
                for k in 0..3 {
                    c[k] = a[k] + t * (b[k] - a[k]);
                }
                match rng.below(4) {
                    // Collinear: draws nothing.
                    0 => {}
                    // A sliver: off the line by a little.
                    1 => c[rng.below(3) as usize] += rng.range(-0.01, 0.01),
                    // Grazing: in a plane nearly containing the line of sight (z).
                    2 => {
                        c = [a[0] + rng.range(-0.02, 0.02), a[1], rng.range(-1.0, 1.0)];
                        b[2] = rng.range(-1.0, 1.0);
                    }
                    _ => {
                        c = [
                            rng.range(-1.0, 1.0),
                            rng.range(-1.0, 1.0),
                            rng.range(-1.0, 1.0),
                        ]
                    }
                }
                tris.push([a, b, c].map(|p| p.map(|x| x as f32)));
            }
            Owned::triangles(&tris)
        }
    }
}

#[test]
fn random_scenes_cover_the_independent_reference_pixels() {
    let lighting = white_lighting();
    let mut rng = Rng(0x1dee_0001);
    let mut all = Tally::default();
    let mut cut_scenes = 0;
    for i in 0..240 {
        let (projection, near, far) = random_projection(&mut rng);
        let owned = random_mesh(&mut rng);
        // Place the mesh so that it crosses the near plane, the far plane or the screen's
        // edges, or lies well inside: eye z around −near, −far or in between.
        let size = rng.range(0.3, 1.0)
            * if rng.chance(0.3) {
                far * 0.5
            } else {
                near.max(0.5)
            };
        let z = match rng.below(3) {
            0 => -near + rng.range(-0.8, 0.8) * size,
            1 => -far + rng.range(-0.8, 0.8) * size,
            _ => -rng.range(near, far),
        };
        let spread = (-z).max(near) * rng.range(0.0, 1.2);
        let at = [rng.range(-spread, spread), rng.range(-spread, spread), z];
        let scale = if rng.chance(0.1) {
            // Mirrored: the winding on screen flips.
            [-size, size, size]
        } else {
            [size, size * rng.range(0.5, 2.0), size]
        };
        let axis = rng.unit();
        let mv = Mat4::translate(v3(at))
            .mul(&Mat4::rotate(
                rng.range(0.0, 360.0) as f32,
                axis.map(|x| x as f32),
            ))
            .mul(&Mat4::scale(v3(scale)));
        let (w, h) = [(160, 160), (64, 48), (31, 97)][i % 3];
        let bits = [4, 4, 2, 6, 1, 8][i % 6];
        if (u32::from(u16::max(w, h)) << bits) > 1 << 15 {
            continue;
        }
        let mut r = Renderer::new(&lighting, w, h).expect("renderer");
        r.projection = projection;
        r.set_modelview(mv);
        r.cull = [Cull::None, Cull::Back, Cull::Front][rng.below(3) as usize];
        r.front_face = if rng.chance(0.5) {
            FrontFace::Ccw
        } else {
            FrontFace::Cw
        };
        let what = format!("#{i} {w}x{h} {bits} bits near {near:.3} far {far:.3} at {at:?}");
        let t = check(&what, &mut r, &owned, (w, h, bits));
        cut_scenes += u32::from(t.cut > 0);
        all.add(t);
    }
    println!("random scenes: {all:?}, {cut_scenes} scenes with cut polygons");
    // Not vacuous: plenty drawn, plenty cut by near or far.
    assert!(all.covered > 200_000, "{all:?}");
    assert!(
        cut_scenes > 40,
        "only {cut_scenes} scenes crossed near or far"
    );
    // Measured on main de1cd50: 23 of 244 279 covered pixels differ, at most 0.40 subpixel
    // from an ideal edge. Bounds: 1 in 2 000, 0.6 subpixel.
    assert!(all.in_band * 2_000 <= all.covered, "{all:?}");
    assert!(all.worst <= 0.6, "{all:?}");
}

#[test]
fn a_consistent_geometry_error_is_visible() {
    // The comparison is not blind to what the pipeline and a captured-triangle reference
    // would share: a model-view off by 0.2 % in scale (as a transform bug would make it)
    // moves the sphere's silhouette by about 0.1 pixel, and pixels beyond the band differ.
    let lighting = white_lighting();
    let s = scene("sphere").expect("scene");
    let owned = Owned::from_ref(&s.mesh.source);
    let mut r = Renderer::new(&lighting, 160, 160).expect("renderer");
    r.projection = s.projection;
    r.cull = s.cull;
    r.set_modelview(s.modelview.mul(&Mat4::scale(v3([1.002, 1.002, 1.002]))));
    let (_, outside) = compare(
        "scaled",
        &mut r,
        &owned,
        (160, 160, 4),
        (s.modelview, FrontFace::Ccw),
    );
    assert!(outside.len() > 20, "only {} pixels differ", outside.len());
    // The winding reversed on an open mesh (the floor, back faces culled): nothing drawn.
    let f = scene("floor").expect("scene");
    let floor = Owned::from_ref(&f.mesh.source);
    r.projection = f.projection;
    r.cull = f.cull;
    r.set_modelview(f.modelview);
    let both = (f.modelview, FrontFace::Ccw);
    let (_, none) = compare("same", &mut r, &floor, (160, 160, 4), both);
    r.front_face = FrontFace::Cw;
    let (_, outside) = compare("reversed", &mut r, &floor, (160, 160, 4), both);
    assert!(
        none.is_empty() && outside.len() > 1000,
        "{} / {}",
        none.len(),
        outside.len()
    );
}

#[test]
fn corners_on_rounding_ties_cover_the_independent_reference_pixels() {
    // Corners on the 1/32-pixel grid under the pixel-exact orthographic view: every odd
    // coordinate is a rounding tie of the 16-step grid (x·16 = k + 1/2), which the document's
    // `round` leaves open; the differences they make are counted here.
    let lighting = white_lighting();
    let mut rng = Rng(0x1dee_0002);
    let mut all = Tally::default();
    for i in 0..300 {
        let c = [rng.range(-4.0, 68.0), rng.range(-4.0, 52.0)];
        let mut p = || {
            let q = |c: f64, rng: &mut Rng| ((c + rng.range(-10.0, 10.0)) * 32.0).round() / 32.0;
            [q(c[0], &mut rng), q(c[1], &mut rng), 0.0]
        };
        let tris: Vec<[[f32; 3]; 3]> = (0..8)
            .map(|_| [p(), p(), p()].map(|v| v.map(|x| x as f32)))
            .collect();
        let mut r = support::pixel_renderer(&lighting, 64, 48);
        let t = check(
            &format!("ties #{i}"),
            &mut r,
            &Owned::triangles(&tris),
            (64, 48, 4),
        );
        all.add(t);
    }
    println!("ties: {all:?}");
    assert!(all.ties > 1000 && all.covered > 30_000, "{all:?}");
    // Measured on main de1cd50: 9 of 35 461 covered pixels differ (2 078 polygons with a tie),
    // at most 0.47 subpixel from an ideal edge: the pipeline resolves some ties the other way
    // (the document does not say which way). Bounds: 1 in 1 000, 0.6 subpixel.
    assert!(all.in_band * 1_000 <= all.covered, "{all:?}");
    assert!(all.worst <= 0.6, "{all:?}");
}
