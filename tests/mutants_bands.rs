//! Bands (`Renderer::prepare_frame`, `Renderer::draw_band`) where `tests/bands.rs` did not
//! reach (cargo-mutants' seventh pass, docs/mutants.md): the compact vertex forms of a frame
//! whose triangles must be clipped, the frame's accessors, and `draw_band`'s refusals that
//! only the target's rows or the band number decide. Without the demo scenes, so that the
//! binary builds from the library alone.

use embedded_graphics_core::pixelcolor::{Rgb565, RgbColor};
use microshade::geometry::{shapes, Mesh};
use microshade::light::{Light, LightModel, Lighting, Material};
use microshade::math::{Rgb, Vec3};
use microshade::pipeline::{
    ActiveTriangle, BandWalker, CachedVertex, FrameVertex, GouraudVertex, GouraudVertexNoDepth,
    RenderError, Renderer, Shading,
};
use microshade::target::{DepthBuffer, Framebuffer};
use microshade::transform::Mat4;

const BG: Rgb565 = Rgb565::BLACK;
const W: u16 = 240;
const H: u16 = 240;

/// S1's material and light.
fn lighting() -> Lighting {
    let kd = Rgb::from_f32(0.8, 0.3, 0.2).unwrap();
    let material = Material {
        emission: Rgb::BLACK,
        ambient: kd,
        diffuse: kd,
        specular: Rgb::from_f32(0.5, 0.5, 0.5).unwrap(),
        shininess: 32,
    };
    let light = Light::directional(Vec3::from_bits(1 << 16, 1 << 16, 1 << 16));
    Lighting::new(&LightModel::opengl(), &[light], &material).unwrap()
}

fn sphere() -> (Vec<Vec3>, Vec<Vec3>, Vec<[u16; 3]>) {
    let size = shapes::uv_sphere_size(32, 16).unwrap();
    let mut p = vec![Vec3::ZERO; size.vertices];
    let mut n = vec![Vec3::ZERO; size.vertices];
    let mut t = vec![[0u16; 3]; size.triangles];
    shapes::uv_sphere(1.0, 32, 16, &mut p, &mut n, &mut t).unwrap();
    (p, n, t)
}

fn renderer(lighting: &Lighting, depth: bool, z: i32) -> Renderer<'_> {
    let mut r = Renderer::new(lighting, W, H).unwrap();
    r.set_modelview(Mat4::translate(Vec3::from_bits(0, 0, z)));
    r.projection = Mat4::perspective(45.0, 1.0, 1.0, 10.0);
    r.shading = Shading::Gouraud;
    r.depth_test = depth;
    r
}

fn whole(r: &Renderer<'_>, mesh: &Mesh) -> Vec<Rgb565> {
    let n = usize::from(W) * usize::from(H);
    let (mut px, mut zb) = (vec![BG; n], vec![0u16; n]);
    let mut cache = vec![CachedVertex::default(); mesh.positions().len()];
    let mut fb = Framebuffer::new(&mut px, W, H).unwrap();
    let mut depth = DepthBuffer::new(&mut zb, W, 0..H).unwrap();
    depth.clear();
    r.draw_mesh(mesh, &mut cache, &mut fb, &mut depth).unwrap();
    px
}

/// The frame in bands of `rows` through a cache of `V`, each band with a fresh depth band,
/// and the number of triangles that needed clipping.
fn banded<V: FrameVertex>(r: &Renderer<'_>, mesh: &Mesh, rows: u16) -> (Vec<Rgb565>, u32) {
    let mut cache = vec![V::default(); mesh.positions().len()];
    let mut bins = vec![0u16; mesh.triangles().len() + 2 * usize::from(H.div_ceil(rows)) + 1];
    let frame = r.prepare_frame(*mesh, rows, &mut cache, &mut bins).unwrap();
    let mut slots = vec![ActiveTriangle::EMPTY; mesh.triangles().len()];
    let mut walker = BandWalker::new(&mut slots);
    let mut img = vec![BG; usize::from(W) * usize::from(H)];
    for b in 0..frame.bands() {
        let rs = frame.rows(b);
        let (s, e) = (
            usize::from(rs.start) * usize::from(W),
            usize::from(rs.end) * usize::from(W),
        );
        let mut fb = Framebuffer::band(&mut img[s..e], W, rs.clone()).unwrap();
        let mut zb = vec![0u16; e - s];
        let mut depth = DepthBuffer::new(&mut zb, W, rs).unwrap();
        depth.clear();
        r.draw_band(&frame, &mut walker, b, &mut fb, Some(&mut depth))
            .unwrap();
    }
    (img, frame.stats().clipped)
}

fn first_difference(a: &[Rgb565], b: &[Rgb565]) -> Option<(usize, usize)> {
    let i = a.iter().zip(b).position(|(x, y)| x != y)?;
    Some((i % usize::from(W), i / usize::from(W)))
}

/// The sphere crossing the near plane (z = −1.9) and leaving the screen on every side: some
/// vertices need clipping, which the compact forms mark as not held, so their triangles take
/// the whole-frame path in every band. The bands are still the whole frame, bit for bit.
#[test]
fn compact_forms_through_clipping_equal_the_whole_frame() {
    let (p, n, t) = sphere();
    let mesh = Mesh::new(&p, &n, &t).unwrap();
    let lighting = lighting();
    for depth in [true, false] {
        let r = renderer(&lighting, depth, -(19 << 16) / 10);
        let want = whole(&r, &mesh);
        let covered = want.iter().filter(|&&p| p != BG).count();
        assert!(covered > 5_000, "{covered} pixels (10 762 when written)");
        for rows in [3, 8, 240] {
            let (got, clipped) = if depth {
                banded::<GouraudVertex>(&r, &mesh, rows)
            } else {
                banded::<GouraudVertexNoDepth>(&r, &mesh, rows)
            };
            assert_eq!(
                first_difference(&got, &want),
                None,
                "depth {depth}, {rows} rows"
            );
            assert!(clipped > 10, "{clipped} triangles clipped");
        }
    }
}

/// `bands`, `band_rows` and `rows` describe the bands asked for: `⌈h / rows⌉` bands of
/// `rows` rows, the last one cut at the image's bottom, together every row once.
#[test]
fn a_frame_reports_its_bands() {
    let (p, n, t) = sphere();
    let mesh = Mesh::new(&p, &n, &t).unwrap();
    let lighting = lighting();
    let r = renderer(&lighting, true, -3 << 16);
    for (rows, bands, last) in [
        (1u16, 240u16, 239..240),
        (7, 35, 238..240),
        (8, 30, 232..240),
        (240, 1, 0..240),
        (300, 1, 0..240),
    ] {
        let mut cache = vec![GouraudVertex::default(); mesh.positions().len()];
        let mut bins = vec![0u16; mesh.triangles().len() + 2 * usize::from(bands) + 1];
        let frame = r.prepare_frame(mesh, rows, &mut cache, &mut bins).unwrap();
        assert_eq!(frame.band_rows(), rows);
        assert_eq!(frame.bands(), bands);
        assert_eq!(frame.rows(bands - 1), last, "{rows} rows");
        let mut next = 0;
        for b in 0..bands {
            let rs = frame.rows(b);
            assert_eq!(rs.start, next);
            assert!(rs.end > rs.start && rs.end - rs.start <= rows);
            next = rs.end;
        }
        assert_eq!(next, H);
    }
}

/// Without the depth test and without a depth buffer (so that only the target's rows and the
/// band number decide): a band past the last, and targets that hold only part of the band,
/// are refused; the target that holds exactly the band, or more, is drawn into.
#[test]
fn draw_band_refuses_targets_that_do_not_hold_the_band() {
    let (p, n, t) = sphere();
    let mesh = Mesh::new(&p, &n, &t).unwrap();
    let lighting = lighting();
    let r = renderer(&lighting, false, -3 << 16);
    let mut cache = vec![GouraudVertexNoDepth::default(); mesh.positions().len()];
    let mut bins = vec![0u16; mesh.triangles().len() + 61];
    let frame = r.prepare_frame(mesh, 8, &mut cache, &mut bins).unwrap();
    assert_eq!(frame.rows(14), 112..120);
    let mut px = vec![BG; usize::from(W) * usize::from(H)];
    let mut slots = vec![ActiveTriangle::EMPTY; 64];
    for (rows, ok) in [
        (112..120, true),
        (100..130, true),
        (0..240, true),
        (113..120, false),
        (112..119, false),
        (113..119, false),
        (104..112, false),
        (120..128, false),
    ] {
        let len = usize::from(rows.end - rows.start) * usize::from(W);
        let mut fb = Framebuffer::band(&mut px[..len], W, rows.clone()).unwrap();
        let mut walker = BandWalker::new(&mut slots);
        let got = r.draw_band(&frame, &mut walker, 14, &mut fb, None);
        assert_eq!(got.is_ok(), ok, "{rows:?}: {got:?}");
        if !ok {
            assert_eq!(got, Err(RenderError::Band), "{rows:?}");
        }
    }
    // Band 30 does not exist (30 bands: 0..30), whatever the target holds.
    let mut fb = Framebuffer::new(&mut px, W, H).unwrap();
    let mut walker = BandWalker::new(&mut slots);
    assert_eq!(
        r.draw_band(&frame, &mut walker, 30, &mut fb, None),
        Err(RenderError::Band)
    );
    assert_eq!(r.draw_band(&frame, &mut walker, 29, &mut fb, None), Ok(()));
}

/// Triangles wholly left or right of the image, on rows it has, are rejected when the frame
/// is prepared (as the whole-frame path rejects them), not binned: counted in `rejected`,
/// left out of `rasterized` and of the bins, and the bands draw the whole frame.
#[test]
fn triangles_beside_the_image_are_rejected_not_binned() {
    let lighting = lighting();
    let mut r = Renderer::new(&lighting, W, H).unwrap();
    r.projection = Mat4::ortho(-1.0, 1.0, -1.0, 1.0, -1.0, 1.0);
    r.shading = Shading::Gouraud;
    r.depth_test = false;
    let f = |x: f32, y: f32| Vec3::from_f32(x, y, 0.0).unwrap();
    // Counter-clockwise (front-facing): left of the image (x from −1.3 to −1.05, 6 to 36
    // pixels beyond its left edge), right of it, and one inside.
    let positions = [
        f(-1.3, -0.2),
        f(-1.05, -0.2),
        f(-1.2, 0.3),
        f(1.05, -0.2),
        f(1.3, -0.2),
        f(1.2, 0.3),
        f(-0.2, -0.2),
        f(0.2, -0.2),
        f(0.0, 0.3),
    ];
    let normals = [Vec3::from_bits(0, 0, 1 << 16); 9];
    let triangles = [[0u16, 1, 2], [3, 4, 5], [6, 7, 8]];
    let mesh = Mesh::new(&positions, &normals, &triangles).unwrap();
    let want_stats = {
        let n = usize::from(W) * usize::from(H);
        let (mut px, mut zb) = (vec![BG; n], vec![0u16; n]);
        let mut cache = vec![CachedVertex::default(); 9];
        let mut fb = Framebuffer::new(&mut px, W, H).unwrap();
        let mut depth = DepthBuffer::new(&mut zb, W, 0..H).unwrap();
        r.draw_mesh(&mesh, &mut cache, &mut fb, &mut depth).unwrap()
    };
    assert_eq!(
        (
            want_stats.rejected,
            want_stats.rasterized,
            want_stats.clipped
        ),
        (2, 1, 0)
    );
    let mut cache = vec![GouraudVertexNoDepth::default(); 9];
    // One visible triangle and 30 bands: 1 + 61 entries, and no more.
    let mut bins = vec![0u16; 62];
    let frame = r.prepare_frame(mesh, 8, &mut cache, &mut bins).unwrap();
    let s = frame.stats();
    assert_eq!(
        (s.triangles, s.rejected, s.rasterized, s.culled),
        (3, 2, 1, 0)
    );
    let mut bins = vec![0u16; 61];
    assert_eq!(
        r.prepare_frame(mesh, 8, &mut cache, &mut bins).err(),
        Some(RenderError::BinsTooSmall {
            needed: 62,
            given: 61
        })
    );
}
