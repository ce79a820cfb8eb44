//! Targets and pixel formats: banded rendering equals whole-frame rendering, the
//! embedded-graphics adapter sends the right kind of runs and no pixel twice, and ordered
//! dithering to one bit follows the intensity.

mod support;

use embedded_graphics::mock_display::MockDisplay;
use embedded_graphics::pixelcolor::{BinaryColor, Gray8, GrayColor, Rgb565, RgbColor};
use embedded_graphics::prelude::Point;
use microshade::light::Lighting;
use microshade::pipeline::{CachedVertex, Cull, Renderer, Shading};
use microshade::target::{DepthBuffer, DrawTargetSpans, Framebuffer, Pixel, Target};
use microshade_ref::mesh::uv_sphere;
use support::{
    black_lighting, captured, depth_storage, lit_lighting, reference_counts, sphere_camera,
    white_lighting, Owned, S,
};

const W: u16 = 64;
const H: u16 = 64;

fn sphere_mesh() -> Owned {
    Owned::from_ref(&uv_sphere(24, 12))
}

/// The lit sphere's renderer: perspective, back faces culled, depth test on.
fn renderer(lighting: &Lighting, shading: Shading) -> Renderer<'_> {
    let mut r = Renderer::new(lighting, W, H).expect("renderer");
    sphere_camera(&mut r, 25.0);
    r.shading = shading;
    r.cull = Cull::Back;
    r.depth_test = true;
    r
}

/// Renders into a whole-frame framebuffer; returns the pixels and the depth buffer.
fn render_full<P: Pixel>(r: &Renderer<'_>, owned: &Owned, background: P) -> (Vec<P>, Vec<u16>) {
    let mesh = owned.mesh();
    let mut pixels = vec![background; usize::from(W) * usize::from(H)];
    let mut zs = depth_storage(W, H);
    {
        let mut fb = Framebuffer::new(&mut pixels, W, H).expect("framebuffer");
        let mut depth = DepthBuffer::new(&mut zs, W, 0..H).expect("depth");
        depth.clear();
        let mut cache = vec![CachedVertex::default(); mesh.positions().len()];
        r.draw_mesh(&mesh, &mut cache, &mut fb, &mut depth)
            .expect("draw");
    }
    (pixels, zs)
}

#[test]
fn four_bands_of_16_rows_equal_the_full_frame() {
    let lighting = lit_lighting();
    let owned = sphere_mesh();
    let mesh = owned.mesh();
    for shading in [Shading::Gouraud, Shading::Flat, Shading::Phong] {
        let r = renderer(&lighting, shading);
        let (full, _) = render_full(&r, &owned, Rgb565::BLACK);
        assert!(
            full.iter().filter(|&&p| p != Rgb565::BLACK).count() > 1500,
            "{shading:?}: the sphere must fill the view"
        );

        const BAND: u16 = 16;
        let mut band = vec![Rgb565::BLACK; usize::from(W) * usize::from(BAND)];
        let mut band_z = vec![0u16; usize::from(W) * usize::from(BAND)];
        let mut fb = Framebuffer::band(&mut band, W, 0..BAND).expect("band");
        let mut depth = DepthBuffer::new(&mut band_z, W, 0..BAND).expect("band depth");
        let mut cache = vec![CachedVertex::default(); mesh.positions().len()];
        let mut assembled = Vec::new();
        for b in 0..H / BAND {
            fb.set_rows(b * BAND);
            depth.set_rows(b * BAND);
            assert_eq!(fb.rows(), b * BAND..(b + 1) * BAND);
            fb.clear(Rgb565::BLACK);
            depth.clear();
            r.draw_mesh(&mesh, &mut cache, &mut fb, &mut depth)
                .expect("draw band");
            assembled.extend_from_slice(fb.data());
        }
        assert_eq!(assembled.len(), full.len());
        for (i, (a, f)) in assembled.iter().zip(&full).enumerate() {
            assert_eq!(
                a,
                f,
                "{shading:?}: pixel ({}, {}) differs between banded and full rendering",
                i % usize::from(W),
                i / usize::from(W)
            );
        }
    }
}

/// Draws the lit sphere through `DrawTargetSpans` into a `MockDisplay` (overdraw check on).
fn draw_to_mock<C>(
    r: &Renderer<'_>,
    owned: &Owned,
    display: &mut MockDisplay<C>,
) -> microshade::target::FlushStats
where
    C: Pixel + embedded_graphics::pixelcolor::PixelColor,
{
    let mesh = owned.mesh();
    let mut zs = depth_storage(W, H);
    let mut depth = DepthBuffer::new(&mut zs, W, 0..H).expect("depth");
    depth.clear();
    let mut cache = vec![CachedVertex::default(); mesh.positions().len()];
    let mut target = DrawTargetSpans::new(display, W, 0..H);
    r.draw_mesh(&mesh, &mut cache, &mut target, &mut depth)
        .expect("draw");
    assert_eq!(target.error, None);
    assert_eq!(target.stats.errors, 0);
    target.stats
}

/// Pixels covered by the captured triangles (each exactly once for the back-culled sphere).
fn covered_count(r: &Renderer<'_>, owned: &Owned) -> u32 {
    let counts = reference_counts(&captured(r, &owned.mesh()), W, H, S);
    assert!(
        counts.iter().all(|&c| c <= 1),
        "a convex mesh covers no pixel twice"
    );
    counts.iter().sum()
}

fn drawn_pixels<C: embedded_graphics::pixelcolor::PixelColor>(
    d: &MockDisplay<C>,
) -> Vec<(Point, C)> {
    let mut v = Vec::new();
    for y in 0..i32::from(H) {
        for x in 0..i32::from(W) {
            if let Some(c) = d.get_pixel(Point::new(x, y)) {
                v.push((Point::new(x, y), c));
            }
        }
    }
    v
}

#[test]
fn flat_shading_sends_only_solid_runs() {
    let lighting = lit_lighting();
    let owned = sphere_mesh();
    let r = renderer(&lighting, Shading::Flat);
    let mut display = MockDisplay::<Rgb565>::new();
    let stats = draw_to_mock(&r, &owned, &mut display);
    assert_eq!(stats.contiguous, 0, "{stats:?}");
    assert!(stats.solid > 0, "{stats:?}");
    let covered = covered_count(&r, &owned);
    assert!(covered > 1500);
    assert_eq!(stats.pixels, covered, "{stats:?}");
    assert_eq!(drawn_pixels(&display).len() as u32, covered);
}

#[test]
fn gouraud_shading_sends_contiguous_runs() {
    let lighting = lit_lighting();
    let owned = sphere_mesh();
    let r = renderer(&lighting, Shading::Gouraud);
    let mut display = MockDisplay::<Rgb565>::new();
    let stats = draw_to_mock(&r, &owned, &mut display);
    assert!(stats.contiguous > 0, "{stats:?}");
    assert_eq!(stats.solid, 0, "{stats:?}");
    let covered = covered_count(&r, &owned);
    assert_eq!(stats.pixels, covered, "{stats:?}");
    assert_eq!(drawn_pixels(&display).len() as u32, covered);
}

#[test]
fn spans_to_a_display_match_the_framebuffer() {
    // The adapter sends exactly the framebuffer's pixels (same colours, same places).
    let lighting = lit_lighting();
    let owned = sphere_mesh();
    for shading in [Shading::Flat, Shading::Gouraud, Shading::Phong] {
        let r = renderer(&lighting, shading);
        let mut display = MockDisplay::<Rgb565>::new();
        draw_to_mock(&r, &owned, &mut display);
        let (full, zs) = render_full(&r, &owned, Rgb565::BLACK);
        for y in 0..H {
            for x in 0..W {
                let i = usize::from(y) * usize::from(W) + usize::from(x);
                let want = (zs[i] != DepthBuffer::FAR).then_some(full[i]);
                let got = display.get_pixel(Point::new(i32::from(x), i32::from(y)));
                assert_eq!(got, want, "{shading:?}: pixel ({x}, {y})");
            }
        }
    }
}

#[test]
fn ordered_dithering_follows_the_intensity() {
    let lighting = lit_lighting();
    let owned = sphere_mesh();
    for shading in [Shading::Gouraud, Shading::Flat, Shading::Phong] {
        let r = renderer(&lighting, shading);
        let (gray, zs) = render_full(&r, &owned, Gray8::BLACK);
        let (bits, _) = render_full(&r, &owned, BinaryColor::Off);
        let mut blocks = 0;
        let (mut lo, mut hi) = (1.0f64, 0.0f64);
        for by in 0..H / 8 {
            for bx in 0..W / 8 {
                let idx = |x: u16, y: u16| {
                    usize::from(by * 8 + y) * usize::from(W) + usize::from(bx * 8 + x)
                };
                let cells: Vec<usize> = (0..8)
                    .flat_map(|y| (0..8).map(move |x| (x, y)))
                    .map(|(x, y)| idx(x, y))
                    .collect();
                if cells.iter().any(|&i| zs[i] == DepthBuffer::FAR) {
                    continue; // not fully inside the sphere
                }
                blocks += 1;
                let mean = cells
                    .iter()
                    .map(|&i| f64::from(gray[i].luma()))
                    .sum::<f64>()
                    / 64.0
                    / 255.0;
                let on = cells
                    .iter()
                    .filter(|&&i| bits[i] == BinaryColor::On)
                    .count() as f64
                    / 64.0;
                lo = lo.min(mean);
                hi = hi.max(mean);
                assert!(
                    (on - mean).abs() <= 2.0 / 64.0 + 1.0 / 16.0,
                    "{shading:?}: block ({bx}, {by}): {on:.3} of the pixels on, mean intensity {mean:.3}"
                );
            }
        }
        assert!(
            blocks >= 16,
            "{shading:?}: only {blocks} blocks inside the sphere"
        );
        assert!(
            hi - lo > 0.3,
            "{shading:?}: the blocks must span a range of intensities ({lo:.2}..{hi:.2})"
        );
    }
}

#[test]
fn black_stays_off_and_white_is_all_on() {
    let owned = sphere_mesh();
    for (lighting, want) in [
        (black_lighting(), BinaryColor::Off),
        (white_lighting(), BinaryColor::On),
    ] {
        for shading in [Shading::Gouraud, Shading::Flat, Shading::Phong] {
            let r = renderer(&lighting, shading);
            // A background opposite to the expected colour, so that a pixel left untouched
            // shows up.
            let background = if want == BinaryColor::On {
                BinaryColor::Off
            } else {
                BinaryColor::On
            };
            let (bits, zs) = render_full(&r, &owned, background);
            let mut covered = 0;
            for (i, (&b, &z)) in bits.iter().zip(&zs).enumerate() {
                if z != DepthBuffer::FAR {
                    covered += 1;
                    assert_eq!(
                        b,
                        want,
                        "{shading:?}: pixel ({}, {})",
                        i % usize::from(W),
                        i / usize::from(W)
                    );
                }
            }
            assert!(covered > 1500, "{shading:?}: {covered} pixels covered");
        }
    }
}
