//! Frames drawn in bands from a prepared frame ([`Renderer::prepare_frame`],
//! [`Renderer::draw_band`]) against the same frame drawn whole ([`Renderer::draw_processed`]):
//! bit-identical for S1 and the demo scenes, every shading mode, with the depth test and
//! without, in bands of 1, 3, 8, 20 and 240 rows; two threads drawing alternate bands; the
//! errors.

use embedded_graphics_core::pixelcolor::{Rgb565, RgbColor};
use microshade::geometry::Mesh;
use microshade::light::Lighting;
use microshade::math::Vec3;
use microshade::pipeline::{
    ActiveTriangle, BandWalker, CachedVertex, Cull, Frame, FrameVertex, GouraudVertex,
    GouraudVertexNoDepth, Interpolation, PhongEval, RenderError, Renderer, Shading,
};
use microshade::target::{DepthBuffer, Framebuffer};
use microshade::transform::Mat4;
use microshade_scenes::{renderer, scene, SCENE_NAMES};

mod common;
use common::{s1_lighting, sphere_32x16};

const BANDS: [u16; 5] = [1, 3, 8, 20, 240];
const BG: Rgb565 = Rgb565::BLACK;

/// The whole frame by the whole-frame path.
fn whole(r: &Renderer<'_>, mesh: &Mesh, w: u16, h: u16) -> Vec<Rgb565> {
    let n = usize::from(w) * usize::from(h);
    let mut px = vec![BG; n];
    let mut zb = vec![0u16; n];
    let mut cache = vec![CachedVertex::default(); mesh.positions().len()];
    let mut fb = Framebuffer::new(&mut px, w, h).unwrap();
    let mut depth = DepthBuffer::new(&mut zb, w, 0..h).unwrap();
    depth.clear();
    r.draw_mesh(mesh, &mut cache, &mut fb, &mut depth).unwrap();
    px
}

/// Generous bins: every triangle visible, every band.
fn bins_for(mesh: &Mesh, band_rows: u16, h: u16) -> Vec<u16> {
    vec![0; mesh.triangles().len() + 2 * usize::from(h.div_ceil(band_rows)) + 1]
}

/// Draws band `b` of `frame` into `img` (rows of the whole image) with a fresh depth band.
fn band_into<V: FrameVertex>(
    r: &Renderer<'_>,
    frame: &Frame<'_, V>,
    walker: &mut BandWalker<'_>,
    b: u16,
    img: &mut [Rgb565],
    w: u16,
    with_depth: bool,
) {
    let rows = frame.rows(b);
    let (s, e) = (
        usize::from(rows.start) * usize::from(w),
        usize::from(rows.end) * usize::from(w),
    );
    let mut fb = Framebuffer::band(&mut img[s..e], w, rows.clone()).unwrap();
    let mut zb = vec![0u16; e - s];
    let mut depth = DepthBuffer::new(&mut zb, w, rows).unwrap();
    depth.clear();
    let d = with_depth.then_some(&mut depth);
    r.draw_band(frame, walker, b, &mut fb, d).unwrap();
}

/// The frame in bands of `band_rows` through a cache of `V`; `with_depth`: a depth band is
/// given (it must be, for the depth test). Returns the image and the walker's peak.
fn banded<V: FrameVertex>(
    r: &Renderer<'_>,
    mesh: &Mesh,
    w: u16,
    h: u16,
    band_rows: u16,
    with_depth: bool,
) -> (Vec<Rgb565>, usize) {
    let mut cache = vec![V::default(); mesh.positions().len()];
    let mut bins = bins_for(mesh, band_rows, h);
    let frame = r
        .prepare_frame(*mesh, band_rows, &mut cache, &mut bins)
        .unwrap();
    let mut slots = vec![ActiveTriangle::EMPTY; mesh.triangles().len()];
    let mut walker = BandWalker::new(&mut slots);
    let mut img = vec![BG; usize::from(w) * usize::from(h)];
    for b in 0..frame.bands() {
        band_into(r, &frame, &mut walker, b, &mut img, w, with_depth);
    }
    let peak = walker.peak();
    (img, peak)
}

fn first_difference(a: &[Rgb565], b: &[Rgb565], w: u16) -> Option<(usize, usize)> {
    let i = a.iter().zip(b).position(|(x, y)| x != y)?;
    Some((i % usize::from(w), i / usize::from(w)))
}

fn s1_renderer(lighting: &Lighting, shading: Shading, depth: bool, z: i32) -> Renderer<'_> {
    let mut r = Renderer::new(lighting, 240, 240).unwrap();
    r.set_modelview(Mat4::translate(Vec3::from_bits(0, 0, z)));
    r.projection = Mat4::perspective(45.0, 1.0, 1.0, 10.0);
    r.shading = shading;
    r.depth_test = depth;
    r
}

fn covered(img: &[Rgb565]) -> usize {
    img.iter().filter(|p| **p != BG).count()
}

#[test]
fn s1_bands_equal_the_whole_frame_in_every_form() {
    let (positions, triangles) = sphere_32x16();
    let mesh = Mesh::new(&positions, &positions, &triangles).unwrap();
    let lighting = s1_lighting();
    for depth in [true, false] {
        let r = s1_renderer(&lighting, Shading::Gouraud, depth, -3 << 16);
        let want = whole(&r, &mesh, 240, 240);
        assert!(covered(&want) > 30_000, "S1 covers its 32 712 pixels or so");
        for rows in BANDS {
            let (got, peak) = banded::<CachedVertex>(&r, &mesh, 240, 240, rows, depth);
            assert_eq!(
                first_difference(&got, &want, 240),
                None,
                "general, {rows} rows"
            );
            assert!(peak > 0 || rows == 240, "{rows} rows: triangles continue");
            let got = if depth {
                banded::<GouraudVertex>(&r, &mesh, 240, 240, rows, true).0
            } else {
                banded::<GouraudVertexNoDepth>(&r, &mesh, 240, 240, rows, false).0
            };
            assert_eq!(
                first_difference(&got, &want, 240),
                None,
                "compact, {rows} rows"
            );
        }
    }
}

#[test]
fn s1_in_every_mode_and_through_clipping() {
    let (positions, triangles) = sphere_32x16();
    let mesh = Mesh::new(&positions, &positions, &triangles).unwrap();
    let lighting = s1_lighting();
    // z = −1.9: the sphere crosses the near plane (1), which cuts its front faces, and
    // leaves the screen on every side.
    for z in [-3 << 16, -(19 << 16) / 10] {
        for shading in [Shading::Flat, Shading::Gouraud, Shading::Phong] {
            for depth in [true, false] {
                let r = s1_renderer(&lighting, shading, depth, z);
                let want = whole(&r, &mesh, 240, 240);
                assert!(covered(&want) > 1000, "{shading:?} {z}");
                for rows in [3, 8, 240] {
                    let (got, _) = banded::<CachedVertex>(&r, &mesh, 240, 240, rows, depth);
                    assert_eq!(
                        first_difference(&got, &want, 240),
                        None,
                        "{shading:?}, depth {depth}, z {z}, {rows} rows"
                    );
                }
            }
        }
    }
}

#[test]
fn demo_scenes_in_every_mode_with_and_without_depth() {
    let (w, h) = (120u16, 100u16);
    for name in SCENE_NAMES {
        let sc = scene(name).unwrap();
        let lighting = Lighting::new(&sc.model, &sc.lights, &sc.material).unwrap();
        let mesh = sc.mesh.mesh();
        let modes = [
            (Shading::Flat, PhongEval::Exact),
            (Shading::Gouraud, PhongEval::Exact),
            (Shading::Phong, PhongEval::Exact),
            (Shading::Phong, PhongEval::QUADRATIC),
        ];
        for (shading, phong) in modes {
            for depth in [true, false] {
                let mut r = renderer(&sc, &lighting, shading, w, h);
                r.phong = phong;
                r.depth_test = depth;
                let want = whole(&r, &mesh, w, h);
                assert!(covered(&want) > 500, "{name}");
                for rows in BANDS {
                    let (got, _) = banded::<CachedVertex>(&r, &mesh, w, h, rows, depth);
                    assert_eq!(
                        first_difference(&got, &want, w),
                        None,
                        "{name} {shading:?} {phong:?}, depth {depth}, {rows} rows"
                    );
                }
            }
        }
    }
}

#[test]
fn overlapping_triangles_keep_mesh_order_without_culling() {
    // No culling and no depth test: back faces overdraw front faces in mesh order, which the
    // bands must keep; with perspective-correct interpolation the fallback path draws.
    let (w, h) = (120u16, 100u16);
    for name in ["torus", "teapot"] {
        let sc = scene(name).unwrap();
        let lighting = Lighting::new(&sc.model, &sc.lights, &sc.material).unwrap();
        let mesh = sc.mesh.mesh();
        for interpolation in [
            Interpolation::Linear,
            Interpolation::Perspective { log2_step: 2 },
        ] {
            for shading in [Shading::Flat, Shading::Gouraud] {
                let mut r = renderer(&sc, &lighting, shading, w, h);
                r.cull = Cull::None;
                r.depth_test = false;
                r.interpolation = interpolation;
                let want = whole(&r, &mesh, w, h);
                for rows in [1, 8] {
                    let (got, _) = banded::<CachedVertex>(&r, &mesh, w, h, rows, false);
                    assert_eq!(
                        first_difference(&got, &want, w),
                        None,
                        "{name} {shading:?} {interpolation:?}, {rows} rows"
                    );
                }
            }
        }
    }
}

#[test]
fn two_threads_drawing_alternate_bands_give_the_same_bits() {
    let (positions, triangles) = sphere_32x16();
    let mesh = Mesh::new(&positions, &positions, &triangles).unwrap();
    let lighting = s1_lighting();
    let r = s1_renderer(&lighting, Shading::Gouraud, true, -3 << 16);
    let want = whole(&r, &mesh, 240, 240);
    let mut cache = vec![GouraudVertex::default(); mesh.positions().len()];
    let mut bins = bins_for(&mesh, 8, 240);
    let frame = r.prepare_frame(mesh, 8, &mut cache, &mut bins).unwrap();
    let (frame, r) = (&frame, &r);
    let halves: Vec<Vec<(u16, Vec<Rgb565>)>> = std::thread::scope(|sc| {
        let threads: Vec<_> = (0..2u16)
            .map(|k| {
                sc.spawn(move || {
                    let mut slots = vec![ActiveTriangle::EMPTY; 64];
                    let mut walker = BandWalker::new(&mut slots);
                    let mut out = Vec::new();
                    let mut img = vec![BG; 240 * 240];
                    for b in (k..frame.bands()).step_by(2) {
                        band_into(r, frame, &mut walker, b, &mut img, 240, true);
                        let rows = frame.rows(b);
                        let s = usize::from(rows.start) * 240..usize::from(rows.end) * 240;
                        out.push((b, img[s].to_vec()));
                    }
                    out
                })
            })
            .collect();
        threads.into_iter().map(|t| t.join().unwrap()).collect()
    });
    let mut img = vec![BG; 240 * 240];
    let mut seen = 0;
    for (b, px) in halves.into_iter().flatten() {
        let s = usize::from(b) * 8 * 240;
        img[s..s + px.len()].copy_from_slice(&px);
        seen += 1;
    }
    assert_eq!(seen, 30);
    assert_eq!(first_difference(&img, &want, 240), None);
}

#[test]
fn a_band_drawn_again_or_out_of_order_is_the_same() {
    let (positions, triangles) = sphere_32x16();
    let mesh = Mesh::new(&positions, &positions, &triangles).unwrap();
    let lighting = s1_lighting();
    let r = s1_renderer(&lighting, Shading::Gouraud, true, -3 << 16);
    let want = whole(&r, &mesh, 240, 240);
    let mut cache = vec![GouraudVertex::default(); mesh.positions().len()];
    let mut bins = bins_for(&mesh, 20, 240);
    let frame = r.prepare_frame(mesh, 20, &mut cache, &mut bins).unwrap();
    let mut slots = vec![ActiveTriangle::EMPTY; 64];
    let mut walker = BandWalker::new(&mut slots);
    let mut img = vec![BG; 240 * 240];
    // Backwards: every band restarts the walk from the top.
    for b in (0..frame.bands()).rev() {
        band_into(&r, &frame, &mut walker, b, &mut img, 240, true);
    }
    assert_eq!(first_difference(&img, &want, 240), None);
}

#[test]
fn errors_say_what_is_missing() {
    let (positions, triangles) = sphere_32x16();
    let mesh = Mesh::new(&positions, &positions, &triangles).unwrap();
    let lighting = s1_lighting();
    let r = s1_renderer(&lighting, Shading::Gouraud, true, -3 << 16);
    let mut cache = vec![GouraudVertex::default(); mesh.positions().len()];
    // Too few bins: the error names the length that works, and that length does.
    let mut bins = vec![0u16; 100];
    let needed = match r.prepare_frame(mesh, 8, &mut cache, &mut bins) {
        Err(RenderError::BinsTooSmall { needed, given }) => {
            assert_eq!(given, 100);
            needed
        }
        other => panic!("{:?}", other.map(|f| f.bands())),
    };
    let mut bins = vec![0u16; needed];
    let frame = r.prepare_frame(mesh, 8, &mut cache, &mut bins).unwrap();
    // Each triangle the whole-frame path rasterizes is binned once (S1: 264), and 30 bands
    // take 61 entries.
    let mut whole_cache = vec![CachedVertex::default(); mesh.positions().len()];
    r.process(&mesh, &mut whole_cache).unwrap();
    let mut px = vec![BG; 240 * 240];
    let mut zb = vec![0u16; 240 * 240];
    let stats = r
        .draw_processed(
            &mesh,
            &whole_cache,
            &mut Framebuffer::new(&mut px, 240, 240).unwrap(),
            &mut DepthBuffer::new(&mut zb, 240, 0..240).unwrap(),
        )
        .unwrap();
    assert_eq!(needed - 61, stats.rasterized as usize);
    assert_eq!(frame.stats().rasterized, stats.rasterized);
    assert_eq!(frame.stats().culled, stats.culled);
    // Too few active slots.
    let mut slots = vec![ActiveTriangle::EMPTY; 4];
    let mut walker = BandWalker::new(&mut slots);
    let mut px = vec![BG; 240 * 8];
    let mut zb = vec![0u16; 240 * 8];
    let mut failed = false;
    for b in 0..frame.bands() {
        let mut fb = Framebuffer::band(&mut px, 240, frame.rows(b)).unwrap();
        let mut depth = DepthBuffer::new(&mut zb, 240, frame.rows(b)).unwrap();
        if let Err(e) = r.draw_band(&frame, &mut walker, b, &mut fb, Some(&mut depth)) {
            assert_eq!(e, RenderError::ActiveFull { given: 4 });
            failed = true;
            break;
        }
    }
    assert!(
        failed,
        "S1 keeps more than 4 triangles across some band boundary"
    );
    // A band the frame does not have; a target that does not hold the band; the depth test
    // without a depth buffer.
    let mut fb = Framebuffer::band(&mut px, 240, 0..8).unwrap();
    let mut slots = vec![ActiveTriangle::EMPTY; 64];
    let mut walker = BandWalker::new(&mut slots);
    assert_eq!(
        r.draw_band(&frame, &mut walker, 30, &mut fb, None),
        Err(RenderError::Band)
    );
    assert_eq!(
        r.draw_band(&frame, &mut walker, 1, &mut fb, None),
        Err(RenderError::Band)
    );
    assert_eq!(
        r.draw_band(&frame, &mut walker, 0, &mut fb, None),
        Err(RenderError::Band)
    );
    // A compact form that does not hold the draw: no depth with the depth test on, Gouraud
    // colours for Phong shading.
    let mut small = vec![GouraudVertexNoDepth::default(); mesh.positions().len()];
    assert_eq!(
        r.prepare_frame(mesh, 8, &mut small, &mut bins).err(),
        Some(RenderError::VertexForm)
    );
    let p = s1_renderer(&lighting, Shading::Phong, true, -3 << 16);
    assert_eq!(
        p.prepare_frame(mesh, 8, &mut cache, &mut bins).err(),
        Some(RenderError::VertexForm)
    );
    assert_eq!(
        r.prepare_frame(mesh, 0, &mut cache, &mut bins).err(),
        Some(RenderError::Band)
    );
    assert_eq!(core::mem::size_of::<GouraudVertex>(), 14);
    assert_eq!(core::mem::size_of::<GouraudVertexNoDepth>(), 10);
}

/// A walker needs exactly the entries its `peak` reports: with that many the bands are the
/// whole frame, with one fewer some band fails with `ActiveFull` (never a wrong image), for
/// S1 in every band height, with depth and without.
#[test]
fn the_peak_is_the_buffer_a_frame_needs() {
    let (positions, triangles) = sphere_32x16();
    let mesh = Mesh::new(&positions, &positions, &triangles).unwrap();
    let lighting = s1_lighting();
    for depth in [true, false] {
        let r = s1_renderer(&lighting, Shading::Gouraud, depth, -3 << 16);
        let want = whole(&r, &mesh, 240, 240);
        for rows in BANDS {
            let (_, peak) = banded::<GouraudVertex>(&r, &mesh, 240, 240, rows, depth);
            let mut cache = vec![GouraudVertex::default(); mesh.positions().len()];
            let mut bins = bins_for(&mesh, rows, 240);
            let frame = r.prepare_frame(mesh, rows, &mut cache, &mut bins).unwrap();
            for n in [peak, peak - 1] {
                let mut slots = vec![ActiveTriangle::EMPTY; n];
                let mut walker = BandWalker::new(&mut slots);
                let mut img = vec![BG; 240 * 240];
                let mut result = Ok(());
                for b in 0..frame.bands() {
                    let rs = frame.rows(b);
                    let (s, e) = (usize::from(rs.start) * 240, usize::from(rs.end) * 240);
                    let mut fb = Framebuffer::band(&mut img[s..e], 240, rs.clone()).unwrap();
                    let mut zb = vec![0u16; e - s];
                    let mut d = DepthBuffer::new(&mut zb, 240, rs).unwrap();
                    d.clear();
                    result = r.draw_band(&frame, &mut walker, b, &mut fb, depth.then_some(&mut d));
                    if result.is_err() {
                        break;
                    }
                }
                if n == peak {
                    assert_eq!(result, Ok(()), "{rows} rows, {n} entries");
                    assert_eq!(first_difference(&img, &want, 240), None, "{rows} rows");
                    assert_eq!(walker.peak(), peak);
                } else {
                    assert_eq!(
                        result,
                        Err(RenderError::ActiveFull { given: n }),
                        "{rows} rows"
                    );
                }
            }
        }
    }
    // What a 16 KiB part pays per entry (S1 in 8-row bands needs 26 of them).
    assert_eq!(core::mem::size_of::<ActiveTriangle>(), 104);
}
