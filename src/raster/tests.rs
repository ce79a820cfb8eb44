//! The screen-linear paths of [`triangle`]: into memory (walked by rows, spans stepped by
//! [`Shade::linear_span`] from [`Shade::pack`]'s values) against a target without memory,
//! which takes every pixel from the walk's own stepping ([`Shade::pixel`]).
use super::{triangle, RasterCfg, Shade};
use crate::clip::ScreenVertex;
use crate::math::test_rng::Rng;
use crate::target::{DepthBuffer, Framebuffer, Pixel, Target};
use core::ops::Range;
extern crate std;

#[derive(Clone, Copy)]
struct Cfg {
    depth: bool,
}

impl RasterCfg for Cfg {
    fn sub_bits(&self) -> u32 {
        4
    }
    fn depth_test(&self) -> bool {
        self.depth
    }
    fn perspective(&self) -> Option<u32> {
        None
    }
}

/// Every bit of the values it was made from, so that any value off anywhere shows (also for
/// `perspective`'s tests).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(super) struct Raw(pub(super) u32);

impl Pixel for Raw {
    const SCALE: [u32; 3] = [255; 3];
    fn from_levels(r: u32, g: u32, b: u32, _: u16, _: u16) -> Self {
        Raw(r ^ g << 8 ^ b << 16)
    }
}

/// A shading with every default of [`Shade`] but the pixel.
struct Mix;

impl Shade<2, Raw> for Mix {
    fn pixel(&self, a: &[i32; 2], x: u16, y: u16) -> Raw {
        Raw((a[0] as u32) ^ (a[1] as u32).rotate_left(13) ^ u32::from(x) << 7 ^ u32::from(y))
    }
}

/// A target without memory: the rasterizer sends it runs, each drawn per pixel by the
/// stepper ([`super::span::rows_loop`]), the path that neither walks rows into memory nor cuts
/// spans into runs (also for `perspective`'s tests).
pub(super) struct Runs {
    pub(super) px: [Raw; 64 * 48],
}

impl Target for Runs {
    type Pixel = Raw;
    const HAS_MEMORY: bool = false;
    fn width(&self) -> u16 {
        64
    }
    fn rows(&self) -> Range<u16> {
        0..48
    }
    fn fill_run(&mut self, y: u16, x: u16, len: u16, p: Raw) {
        let i = usize::from(y) * 64 + usize::from(x);
        self.px[i..i + usize::from(len)].fill(p);
    }
    fn write_run(&mut self, y: u16, x: u16, p: &[Raw]) {
        let i = usize::from(y) * 64 + usize::from(x);
        self.px[i..i + p.len()].copy_from_slice(p);
    }
}

/// Random triangles within and beyond the image, with and without the depth test, over a
/// part-drawn depth buffer: the memory path's pixels and depths are the per-pixel walk's.
/// Not vacuous: most triangles draw, and without the depth test an empty depth buffer draws
/// the same.
#[test]
fn linear_spans_into_memory_draw_the_per_pixel_walk() {
    let mut rng = Rng(0x11ea_5ea5);
    let mut drawn = 0usize;
    for case in 0..2000 {
        let cfg = Cfg {
            depth: case % 2 == 0,
        };
        let reach = [64, 400][case % 2];
        let v = [0; 3].map(|_| ScreenVertex {
            x: rng.range(-reach, 64 * 16 + reach) as i32,
            y: rng.range(-reach, 48 * 16 + reach) as i32,
            z: rng.range(0, 65536 << 6) as i32,
            w: 1 << 16,
            attrs: [rng.range(-1 << 24, 1 << 24) as i32, rng.next() as i32 >> 4],
        });
        let mut z0 = [u16::MAX; 64 * 48];
        for z in z0.iter_mut().step_by(3) {
            *z = rng.range(0, 65536) as u16;
        }
        let (mut mem, mut zm) = ([Raw(7); 64 * 48], z0);
        let mut runs = Runs {
            px: [Raw(7); 64 * 48],
        };
        let mut zr = z0;
        {
            let mut fb = Framebuffer::new(&mut mem, 64, 48).expect("buffer");
            let mut depth = DepthBuffer::new(&mut zm, 64, 0..48).expect("depth");
            triangle(&cfg, [&v[0], &v[1], &v[2]], &mut fb, &mut depth, &Mix);
            let mut depth = DepthBuffer::new(&mut zr, 64, 0..48).expect("depth");
            triangle(&cfg, [&v[0], &v[1], &v[2]], &mut runs, &mut depth, &Mix);
        }
        assert!(mem == runs.px, "case {case}: pixels differ");
        assert!(zm == zr, "case {case}: depths differ");
        drawn += mem.iter().filter(|p| p.0 != 7).count();
        if !cfg.depth {
            let mut none = [Raw(7); 64 * 48];
            let mut fb = Framebuffer::new(&mut none, 64, 48).expect("buffer");
            let mut depth = DepthBuffer::empty(64, 0..48);
            triangle(&cfg, [&v[0], &v[1], &v[2]], &mut fb, &mut depth, &Mix);
            assert!(none == mem, "case {case}: without depth memory");
        }
    }
    assert!(drawn > 2000 * 200, "{drawn} pixels drawn");
}

/// The first attribute itself, as the pixel.
struct First;

impl Shade<2, Raw> for First {
    fn pixel(&self, a: &[i32; 2], _: u16, _: u16) -> Raw {
        Raw(a[0] as u32)
    }
}

#[derive(Clone, Copy)]
struct Exact;

impl RasterCfg for Exact {
    fn sub_bits(&self) -> u32 {
        4
    }
    fn depth_test(&self) -> bool {
        false
    }
    fn perspective(&self) -> Option<u32> {
        Some(0)
    }
}

/// Screen-linear values against an independent evaluation: with the same `w` at every corner,
/// perspective correction exact at every pixel (its own barycentric weights, no
/// [`Shade::pack`]) gives the screen-linear value within its weights' rounding (2⁻¹³ of the
/// attribute's range); the same coverage.
#[test]
fn linear_values_are_the_barycentric_ones() {
    let mut rng = Rng(0x7e57_11ea);
    let mut worst = 0i64;
    for _ in 0..500 {
        let v = [0; 3].map(|_| ScreenVertex {
            x: rng.range(-64, 64 * 16 + 64) as i32,
            y: rng.range(-64, 48 * 16 + 64) as i32,
            z: 0,
            w: 1 << 16,
            attrs: [rng.range(-1 << 20, 1 << 20) as i32, 0],
        });
        let (mut lin, mut per) = ([Raw(7); 64 * 48], [Raw(7); 64 * 48]);
        {
            let mut fb = Framebuffer::new(&mut lin, 64, 48).expect("buffer");
            let mut depth = DepthBuffer::empty(64, 0..48);
            triangle(
                &Cfg { depth: false },
                [&v[0], &v[1], &v[2]],
                &mut fb,
                &mut depth,
                &First,
            );
            let mut fb = Framebuffer::new(&mut per, 64, 48).expect("buffer");
            triangle(&Exact, [&v[0], &v[1], &v[2]], &mut fb, &mut depth, &First);
        }
        for (a, b) in lin.iter().zip(per.iter()) {
            assert_eq!(a.0 == 7, b.0 == 7, "coverage");
            worst = worst.max((i64::from(a.0 as i32) - i64::from(b.0 as i32)).abs());
        }
    }
    // The attributes span 2²⁹ in the stepped units (2²¹ with `F` = 8 extra bits); the exact
    // path's weights are good to about 2⁻¹⁵ of that (measured 14 964).
    assert!(worst <= 1 << 16, "{worst}");
}
