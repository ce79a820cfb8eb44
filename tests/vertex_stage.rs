//! The vertex stage's shortcuts against its plain form: with culling on, Gouraud
//! `Renderer::process` lights only the vertices of the triangles that culling keeps. The
//! same frame drawn from a cache in which every vertex is lit (processed with culling off,
//! which takes the one-pass stage, then drawn with culling on) must have the same pixels and
//! the same statistics, for the demo scenes turned every way, both windings, back and front
//! culling, one- and two-sided lighting, a positional light with a local viewer, a near
//! plane that cuts the mesh, and meshes partly beside the screen (whose triangles wholly
//! beside it the draw loop passes over by their unlit corners, yet counts as rejected).

use embedded_graphics_core::pixelcolor::{Rgb565, RgbColor};
use microshade::geometry::Mesh;
use microshade::light::{Light, Lighting, Viewer};
use microshade::math::Vec3;
use microshade::pipeline::{CachedVertex, Cull, DrawStats, FrontFace, Renderer, Shading};
use microshade::target::{DepthBuffer, Framebuffer};
use microshade::transform::Mat4;
use microshade_scenes::{renderer, scene, SCENE_NAMES};

const W: u16 = 96;
const H: u16 = 80;

/// The frame and its statistics, the cache filled by `fill` and drawn by `draw`.
fn frame(fill: &Renderer<'_>, draw: &Renderer<'_>, mesh: &Mesh) -> (Vec<Rgb565>, DrawStats) {
    let n = usize::from(W) * usize::from(H);
    let mut px = vec![Rgb565::BLACK; n];
    let mut zb = vec![0u16; n];
    let mut cache = vec![CachedVertex::default(); mesh.positions().len()];
    let mut fb = Framebuffer::new(&mut px, W, H).unwrap();
    let mut depth = DepthBuffer::new(&mut zb, W, 0..H).unwrap();
    depth.clear();
    fill.process(mesh, &mut cache).unwrap();
    let stats = draw
        .draw_processed(mesh, &cache, &mut fb, &mut depth)
        .unwrap();
    (px, stats)
}

fn lightings(sc: &microshade_scenes::Scene) -> Vec<(&'static str, Lighting)> {
    let mut out = vec![(
        "scene",
        Lighting::new(&sc.model, &sc.lights, &sc.material).unwrap(),
    )];
    let mut two = sc.model;
    two.two_sided = true;
    out.push((
        "two-sided",
        Lighting::new(&two, &sc.lights, &sc.material).unwrap(),
    ));
    let mut local = sc.model;
    local.viewer = Viewer::Local;
    let point = Light::point(Vec3::from_f32(0.5, 1.0, -1.0).unwrap());
    out.push((
        "point, local viewer",
        Lighting::new(&local, &[point], &sc.material).unwrap(),
    ));
    out
}

#[test]
fn lighting_only_kept_vertices_draws_the_same_frame() {
    let mut drawn = 0usize;
    for name in SCENE_NAMES {
        let sc = scene(name).unwrap();
        let mesh = sc.mesh.mesh();
        let mut clipped = 0;
        for (what, lighting) in lightings(&sc) {
            for turn in 0..6 {
                // Turned about two axes; the last two centred just beyond the near plane
                // (z = −1), which cuts them.
                let view = if turn >= 4 {
                    Mat4::translate(Vec3::from_f32(0.0, 0.0, -1.2).unwrap())
                } else {
                    sc.modelview
                };
                let m = view.mul(&Mat4::rotate(37.0 * turn as f32, [0.3, 1.0, 0.2]));
                for cull in [Cull::Back, Cull::Front] {
                    for front_face in [FrontFace::Ccw, FrontFace::Cw] {
                        let mut r = renderer(&sc, &lighting, Shading::Gouraud, W, H);
                        r.set_modelview(m);
                        r.cull = cull;
                        r.front_face = front_face;
                        let mut all = renderer(&sc, &lighting, Shading::Gouraud, W, H);
                        all.set_modelview(m);
                        all.cull = Cull::None;
                        all.front_face = front_face;
                        let (want, want_stats) = frame(&all, &r, &mesh);
                        let (got, got_stats) = frame(&r, &r, &mesh);
                        let at = format!("{name} {what} turn {turn} {cull:?} {front_face:?}");
                        assert_eq!(got_stats, want_stats, "{at}");
                        assert!(got == want, "{at}: pixels differ");
                        drawn += want.iter().filter(|p| **p != Rgb565::BLACK).count();
                        clipped += want_stats.clipped;
                    }
                }
            }
        }
        assert!(clipped > 100, "{name}: {clipped} clipped");
    }
    assert!(drawn > 500_000, "{drawn}");
}

/// The culled frame against the fully lit one for one model-view: its statistics.
fn compare(
    sc: &microshade_scenes::Scene,
    lighting: &Lighting,
    m: Mat4,
    cull: Cull,
    front_face: FrontFace,
    at: &str,
) -> DrawStats {
    let mesh = sc.mesh.mesh();
    let mut r = renderer(sc, lighting, Shading::Gouraud, W, H);
    r.set_modelview(m);
    r.cull = cull;
    r.front_face = front_face;
    let mut all = renderer(sc, lighting, Shading::Gouraud, W, H);
    all.set_modelview(m);
    all.cull = Cull::None;
    all.front_face = front_face;
    let (want, want_stats) = frame(&all, &r, &mesh);
    let (got, got_stats) = frame(&r, &r, &mesh);
    assert_eq!(got_stats, want_stats, "{at}");
    assert!(got == want, "{at}: pixels differ");
    want_stats
}

#[test]
fn meshes_beside_the_screen_count_the_same_rejections() {
    let (mut rejected, mut culled) = (0, 0);
    for name in SCENE_NAMES {
        let sc = scene(name).unwrap();
        for (what, lighting) in lightings(&sc) {
            // Slid sideways and up in eye space, from half off the screen to wholly beside
            // it: triangles wholly left of, right of, above or below the screen.
            for (k, (dx, dy)) in [(1.0, 0.0), (-1.5, 0.0), (0.0, 1.2), (2.0, -2.0), (6.0, 0.5)]
                .into_iter()
                .enumerate()
            {
                let slide = Mat4::translate(Vec3::from_f32(dx, dy, 0.0).unwrap());
                let m = slide
                    .mul(&sc.modelview)
                    .mul(&Mat4::rotate(23.0 * k as f32, [1.0, 0.4, 0.0]));
                for cull in [Cull::Back, Cull::Front] {
                    let at = format!("{name} {what} slide {dx} {dy} {cull:?}");
                    let st = compare(&sc, &lighting, m, cull, FrontFace::Ccw, &at);
                    rejected += st.rejected;
                    culled += st.culled;
                }
            }
        }
    }
    assert!(rejected > 1000, "{rejected} rejected");
    assert!(culled > 1000, "{culled} culled");
}

/// More than four triangles a vertex (each scene's triangles repeated, every other copy in
/// reverse order): past the cache's capacity for decisions the draw loop classifies the
/// triangles itself, with the same pixels and statistics.
#[test]
fn triangles_beyond_four_a_vertex_are_classified_by_the_draw_loop() {
    let mut drawn = 0;
    for name in SCENE_NAMES {
        let sc = scene(name).unwrap();
        let m = sc.mesh.mesh();
        let mut tris: Vec<[u16; 3]> = m.triangles().to_vec();
        while tris.len() <= 4 * m.positions().len() + m.triangles().len() {
            tris.extend(m.triangles().iter().rev());
            tris.extend(m.triangles().iter());
        }
        assert!(tris.len() > 4 * m.positions().len(), "{name}");
        let mesh = Mesh::new(m.positions(), m.normals(), &tris).unwrap();
        let lighting = Lighting::new(&sc.model, &sc.lights, &sc.material).unwrap();
        for cull in [Cull::Back, Cull::Front] {
            let mut r = renderer(&sc, &lighting, Shading::Gouraud, W, H);
            r.cull = cull;
            let mut all = renderer(&sc, &lighting, Shading::Gouraud, W, H);
            all.cull = Cull::None;
            let (want, want_stats) = frame(&all, &r, &mesh);
            let (got, got_stats) = frame(&r, &r, &mesh);
            assert_eq!(got_stats, want_stats, "{name} {cull:?}");
            assert!(got == want, "{name} {cull:?}: pixels differ");
            drawn += want_stats.rasterized;
        }
    }
    assert!(drawn > 1000, "{drawn}");
}
