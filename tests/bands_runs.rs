//! Bands drawn into targets that do not hand the band walker their memory: a display behind a
//! bus (spans arrive as runs through `fill_run` and `write_run`) and a framebuffer that records
//! the rows written (`Framebuffer::tracked_band`, spans asked for one by one). The walker's
//! batches then go through the per-span writer rather than the batched one; the image must
//! still be the whole frame's, drawn into a plain framebuffer, bit for bit.

use core::ops::Range;
use embedded_graphics_core::pixelcolor::{Rgb565, RgbColor};
use microshade::geometry::Mesh;
use microshade::math::Vec3;
use microshade::pipeline::{
    ActiveTriangle, BandWalker, CachedVertex, FrameVertex, GouraudVertex, Renderer, Shading,
};
use microshade::target::{DepthBuffer, Framebuffer, Target};
use microshade::transform::Mat4;

mod common;
use common::{s1_lighting, sphere_32x16};

const BG: Rgb565 = Rgb565::BLACK;
const W: u16 = 240;
const H: u16 = 240;

/// A band of a display without memory: what arrives, row-major, and how many runs did.
struct Display<'a> {
    rows: Range<u16>,
    px: &'a mut [Rgb565],
    runs: usize,
}

impl Target for Display<'_> {
    type Pixel = Rgb565;
    const HAS_MEMORY: bool = false;
    fn width(&self) -> u16 {
        W
    }
    fn rows(&self) -> Range<u16> {
        self.rows.clone()
    }
    fn fill_run(&mut self, y: u16, x: u16, len: u16, pixel: Rgb565) {
        let at = usize::from(y - self.rows.start) * usize::from(W) + usize::from(x);
        self.px[at..at + usize::from(len)].fill(pixel);
        self.runs += 1;
    }
    fn write_run(&mut self, y: u16, x: u16, pixels: &[Rgb565]) {
        let at = usize::from(y - self.rows.start) * usize::from(W) + usize::from(x);
        self.px[at..at + pixels.len()].copy_from_slice(pixels);
        self.runs += 1;
    }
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

/// The frame in bands of `rows`, each into a fresh target (`display`: a display without
/// memory; else a tracked framebuffer band); returns the image and the runs the display
/// received.
fn banded<V: FrameVertex>(
    r: &Renderer<'_>,
    mesh: &Mesh,
    rows: u16,
    display: bool,
) -> (Vec<Rgb565>, usize) {
    let mut cache = vec![V::default(); mesh.positions().len()];
    let mut bins = vec![0u16; mesh.triangles().len() + 2 * usize::from(H.div_ceil(rows)) + 1];
    let frame = r.prepare_frame(*mesh, rows, &mut cache, &mut bins).unwrap();
    let mut slots = vec![ActiveTriangle::EMPTY; mesh.triangles().len()];
    let mut walker = BandWalker::new(&mut slots);
    let mut img = vec![BG; usize::from(W) * usize::from(H)];
    let mut runs = 0;
    for b in 0..frame.bands() {
        let rs = frame.rows(b);
        let (s, e) = (
            usize::from(rs.start) * usize::from(W),
            usize::from(rs.end) * usize::from(W),
        );
        let mut zb = vec![0u16; e - s];
        let mut depth = DepthBuffer::new(&mut zb, W, rs.clone()).unwrap();
        depth.clear();
        // Without the depth test, every other band draws with no depth buffer at all (then
        // `draw_band` gives an empty one, and the spans' lengths cannot come from it).
        let d = if r.depth_test || b % 2 == 0 {
            Some(&mut depth)
        } else {
            None
        };
        if display {
            let mut t = Display {
                rows: rs.clone(),
                px: &mut img[s..e],
                runs: 0,
            };
            r.draw_band(&frame, &mut walker, b, &mut t, d).unwrap();
            runs += t.runs;
        } else {
            let mut fb = Framebuffer::tracked_band(&mut img[s..e], W, rs.clone()).unwrap();
            r.draw_band(&frame, &mut walker, b, &mut fb, d).unwrap();
        }
    }
    (img, runs)
}

#[test]
fn bands_into_targets_without_memory_equal_the_whole_frame() {
    let (positions, triangles) = sphere_32x16();
    let mesh = Mesh::new(&positions, &positions, &triangles).unwrap();
    let lighting = s1_lighting();
    for shading in [Shading::Gouraud, Shading::Flat] {
        for depth_test in [true, false] {
            let mut r = Renderer::new(&lighting, W, H).unwrap();
            r.set_modelview(Mat4::translate(Vec3::from_bits(0, 0, -3 << 16)));
            r.projection = Mat4::perspective(45.0, 1.0, 1.0, 10.0);
            r.shading = shading;
            r.depth_test = depth_test;
            let want = whole(&r, &mesh);
            // The sphere covers pixels: an empty image would pass.
            assert!(want.iter().filter(|&&p| p != BG).count() > 30_000);
            // 1 and 8 rows: every piece within one batch; 60 and 240: pieces of more rows
            // than a batch holds.
            for rows in [1, 8, 60, 240] {
                for display in [true, false] {
                    // Gouraud through its compact vertices, flat through the general ones.
                    let (img, runs) = if shading == Shading::Gouraud {
                        banded::<GouraudVertex>(&r, &mesh, rows, display)
                    } else {
                        banded::<CachedVertex>(&r, &mesh, rows, display)
                    };
                    let diff = img.iter().zip(&want).position(|(a, b)| a != b);
                    assert_eq!(
                        diff.map(|i| (i % usize::from(W), i / usize::from(W))),
                        None,
                        "{shading:?}, depth {depth_test}, {rows} rows, display {display}"
                    );
                    if display {
                        assert!(runs > 4_000, "{runs} runs");
                    }
                }
            }
        }
    }
}
