//! The row walk of a perspective-correct triangle into memory, split from the span writing as
//! [`super::walk`] splits the screen-linear one: the walker steps the edges and the
//! perspective-correct values ([`Perspective`]) and cuts each span into runs along which the
//! values are linear; a span writer ([`RunSink`], behind one indirect call per run) writes each
//! run as a linear span.
//!
//! Why: the walker (set-up, edges, segments with their divisions) then depends on the raster
//! settings and the attribute count only, not on the pixel format, the target or the shading,
//! and is linked once per attribute count; only the small run writers are instantiated per
//! format and shading (which, for Phong, are the linear spans already linked). Per format and
//! shading, a whole perspective-correct triangle was some 3–6 KB of flash on the M0.
//!
//! A run is found, not predicted: the walker steps [`Perspective`] pixel by pixel as the
//! per-pixel loop did, and extends a run while each value is the previous one plus the run's
//! step (in wrapping arithmetic, as the run writer steps it). The pixels written are therefore
//! those of the per-pixel loop, whatever [`Perspective`]'s segments are.

use super::plane::{Perspective, Stepper, Track};
use super::setup::{setup_in, Setup};
use super::span::LinearSpan;
use super::{RasterCfg, Shade};
use crate::clip::ScreenVertex;
use crate::target::{DepthBuffer, Target};

/// Writes the runs of a perspective-correct triangle's spans.
pub(super) trait RunSink<const N: usize> {
    /// [`Shade::interval_tolerance`] of the shading.
    fn tolerance(&self, corners: &[[i64; N]; 3]) -> [u64; N];
    /// Pixels `sp.x0..x1` of row `sp.y`, their values and depths linear from `sp`'s.
    fn run(&mut self, sp: &LinearSpan<N>, x1: u16);
}

/// Sets up a triangle (perspective-correct attributes, exact every `2^cfg.perspective()`
/// pixels) within the rows `rows.0..rows.1` of an image `width` pixels wide and walks its
/// spans, as runs, into `sink`.
#[inline(never)]
pub(super) fn walk_perspective<R: RasterCfg, const N: usize>(
    cfg: &R,
    v: [&ScreenVertex<N>; 3],
    rows: (i64, i64),
    width: i32,
    sink: &mut dyn RunSink<N>,
) {
    let Some(s) = setup_positions(cfg, &positions(v), rows, width) else {
        return;
    };
    let mut st = state(cfg, v, &s, |raw| sink.tolerance(raw));
    let Setup {
        row_lo,
        width,
        halves,
        zplane,
        ..
    } = s;
    // The rows as `span::rows_loop` walks them.
    let mut zt = Track::new(&zplane);
    let y0 = row_lo as i32;
    zt.row(&zplane, 0, y0 - 1, 0, true);
    st.row(0, y0 - 1, 0, true);
    let mut prev = 0i32;
    let (mut cur_l, mut cur_r) = (None, None);
    for &(from, to, left, right) in &halves {
        cur_l = left.or(cur_l);
        cur_r = right.or(cur_r);
        let (Some(l), Some(r)) = (cur_l.as_mut(), cur_r.as_mut()) else {
            continue;
        };
        for y in from as i32..to as i32 {
            let (lo, hi) = (l.q.max(0), r.q.min(width));
            let dx = lo.wrapping_sub(prev);
            zt.row(&zplane, lo, y, dx, false);
            st.row(lo, y, dx, false);
            prev = lo;
            if lo < hi {
                st.begin_span(hi - lo);
                // Within `0..=width`, a u16, as the row.
                span_runs(
                    &mut st,
                    (y as u16, lo as u16, hi as u16),
                    zt.row,
                    zt.gx,
                    sink,
                );
            }
            l.step();
            r.step();
        }
    }
}

/// The corners `v` without their attributes.
#[inline(always)]
pub(super) fn positions<const N: usize>(v: [&ScreenVertex<N>; 3]) -> [ScreenVertex<0>; 3] {
    v.map(|v| ScreenVertex {
        x: v.x,
        y: v.y,
        z: v.z,
        w: v.w,
        attrs: [],
    })
}

/// [`setup_in`] of the corners `p`: the set-up depends on their positions only, so that one
/// copy serves the perspective-correct walkers of every attribute count and the quadratic
/// one (inlined into each, it was some 1.5 KB per walker on the M0). Left to the compiler to
/// inline where it has one caller; where it has several, a call and a copy of the set-up
/// (some 120 instructions on the M0) against triangles whose spans cost divisions or
/// quadratic lighting.
pub(super) fn setup_positions<R: RasterCfg>(
    cfg: &R,
    p: &[ScreenVertex<0>; 3],
    rows: (i64, i64),
    width: i32,
) -> Option<Setup> {
    setup_in(cfg, [&p[0], &p[1], &p[2]], rows, width)
}

/// The perspective-correct values of the set-up triangle `s` of the corners `v`, their
/// interval tolerances from `tolerance` (not called where every pixel is exact: it costs
/// per triangle and is not needed there).
#[inline(always)]
pub(super) fn state<R: RasterCfg, const N: usize>(
    cfg: &R,
    v: [&ScreenVertex<N>; 3],
    s: &Setup,
    tolerance: impl FnOnce(&[[i64; N]; 3]) -> [u64; N],
) -> Perspective<N> {
    let log2 = cfg.perspective().unwrap_or(0);
    let w = s.order.map(|i| v[i].w);
    let raw = s.order.map(|i| v[i].attrs.map(i64::from));
    let tol = if log2 > 0 { tolerance(&raw) } else { [0; N] };
    Perspective::new(s.p, w, raw, tol, &s.recip, cfg.sub_bits(), log2)
}

/// The runs of the span `x0..x1` of row `y`, the values from `st` (at `x0` on entry), the
/// depth from `z` at `x0`, stepped by `dz`.
#[inline(always)]
fn span_runs<const N: usize>(
    st: &mut Perspective<N>,
    (y, x0, x1): (u16, u16, u16),
    z: i32,
    dz: i32,
    sink: &mut dyn RunSink<N>,
) {
    let mut sp = LinearSpan {
        z,
        dz,
        v: *st.current(),
        d: [0; N],
        x0,
        y,
    };
    // The run's last value and its length.
    let mut last = sp.v;
    let mut n = 1u16;
    for x in x0 + 1..x1 {
        st.step();
        let c = *st.current();
        let on = n == 1 || (0..N).all(|k| c[k] == last[k].wrapping_add(sp.d[k]));
        if !on {
            sink.run(&sp, x);
            sp.z = sp.z.wrapping_add(dz.wrapping_mul(i32::from(n)));
            sp.v = c;
            sp.x0 = x;
            n = 0;
        } else if n == 1 {
            sp.d = core::array::from_fn(|k| c[k].wrapping_sub(last[k]));
        }
        last = c;
        n += 1;
    }
    sink.run(&sp, x1);
}

/// Writes runs straight into a target's memory (a target that sends no runs, see
/// [`Target::SENDS_RUNS`]): per run, one slice of each buffer, bounds checked once, written by
/// [`Shade::exact_span`].
pub(super) struct Memory<'a, 'd, R, T, S> {
    pub(super) cfg: &'a R,
    pub(super) target: &'a mut T,
    pub(super) depth: &'a mut DepthBuffer<'d>,
    pub(super) shade: &'a S,
}

impl<R: RasterCfg, T: Target, S, const N: usize> RunSink<N> for Memory<'_, '_, R, T, S>
where
    S: Shade<N, T::Pixel>,
{
    fn tolerance(&self, corners: &[[i64; N]; 3]) -> [u64; N] {
        self.shade.interval_tolerance(corners)
    }

    fn run(&mut self, sp: &LinearSpan<N>, x1: u16) {
        // As `span::span` takes a span's rows: the target's first, then the depth's (an empty
        // one without the depth test).
        let Some(row) = self.target.span_mut(sp.y, sp.x0, x1) else {
            return;
        };
        let depth_test = self.cfg.depth_test();
        let zrow = match self.depth.span_mut(sp.y, sp.x0, x1) {
            Some(z) => z,
            None if !depth_test => &mut [],
            None => return,
        };
        if depth_test {
            self.shade.exact_span::<true>(row, zrow, sp);
        } else {
            self.shade.exact_span::<false>(row, zrow, sp);
        }
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::super::tests::{Raw, Runs};
    use super::super::{triangle, RasterCfg, Shade, F};
    use crate::clip::ScreenVertex;
    use crate::math::test_rng::Rng;
    use crate::target::{DepthBuffer, Framebuffer};

    #[derive(Clone, Copy)]
    struct Cfg {
        depth: bool,
        log2: u32,
    }

    impl RasterCfg for Cfg {
        fn sub_bits(&self) -> u32 {
            4
        }
        fn depth_test(&self) -> bool {
            self.depth
        }
        fn perspective(&self) -> Option<u32> {
            Some(self.log2)
        }
    }

    struct Mix;

    impl Shade<2, Raw> for Mix {
        fn pixel(&self, a: &[i32; 2], x: u16, y: u16) -> Raw {
            Raw((a[0] as u32) ^ (a[1] as u32).rotate_left(13) ^ u32::from(x) << 7 ^ u32::from(y))
        }
        fn interval_tolerance(&self, _: &[[i64; 2]; 3]) -> [u64; 2] {
            [1 << F, 4 << F]
        }
    }

    /// Perspective-correct triangles into memory (walked as runs, [`super::walk_perspective`])
    /// draw the pixels and depths of the per-pixel walk into a target without memory: random
    /// triangles, within the image and beyond its edges, corners' `w` a thousandfold apart,
    /// every step length, with and without the depth test, over a half-drawn depth buffer.
    #[test]
    fn runs_draw_the_per_pixel_walk() {
        let mut rng = Rng(0x9e11_0a5c);
        let (mut drawn, mut cut) = (0usize, 0usize);
        for case in 0..3000 {
            let cfg = Cfg {
                depth: case % 3 != 0,
                log2: rng.range(0, 9) as u32,
            };
            let reach = [64, 160, 1600][case % 3];
            let v = [0; 3].map(|_| ScreenVertex {
                x: rng.range(-reach, 64 * 16 + reach) as i32,
                y: rng.range(-reach, 48 * 16 + reach) as i32,
                z: rng.range(0, 65536 << 6) as i32,
                w: rng.range(1 << 12, 1 << 22) as i32,
                attrs: [rng.range(-1 << 24, 1 << 24) as i32, rng.next() as i32 >> 4],
            });
            let mut z0 = [u16::MAX; 64 * 48];
            for z in z0.iter_mut().step_by(3) {
                *z = rng.range(0, 65536) as u16;
            }
            let mut mem = [Raw(7); 64 * 48];
            let mut zm = z0;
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
            let n = mem.iter().filter(|p| p.0 != 7).count();
            drawn += n;
            cut += usize::from(n > 0 && n < 64 * 48 && v.iter().any(|v| v.x < 0 || v.y < 0));
        }
        // Not vacuous: most triangles draw, and many reach beyond the image.
        assert!(drawn > 3000 * 200, "{drawn} pixels drawn");
        assert!(cut > 300, "{cut} triangles cut by the edges");
    }
    /// As [`Mix`], with tolerances wide enough for long intervals wherever `w` varies little.
    struct Wide;

    impl Shade<2, Raw> for Wide {
        fn pixel(&self, a: &[i32; 2], x: u16, y: u16) -> Raw {
            Mix.pixel(a, x, y)
        }
        fn interval_tolerance(&self, _: &[[i64; 2]; 3]) -> [u64; 2] {
            [1 << 20, 1 << 21]
        }
    }

    /// A triangle into memory (walked as runs) and into a target without memory (per pixel),
    /// over the same depth buffer: pixels and depths of both.
    fn both<S: Shade<2, Raw>>(
        cfg: Cfg,
        v: &[ScreenVertex<2>; 3],
        z0: &[u16; 64 * 48],
        shade: &S,
    ) -> (
        [Raw; 64 * 48],
        [u16; 64 * 48],
        [Raw; 64 * 48],
        [u16; 64 * 48],
    ) {
        let mut mem = [Raw(7); 64 * 48];
        let mut zm = *z0;
        let mut runs = Runs {
            px: [Raw(7); 64 * 48],
        };
        let mut zr = *z0;
        let mut fb = Framebuffer::new(&mut mem, 64, 48).expect("buffer");
        let mut depth = DepthBuffer::new(&mut zm, 64, 0..48).expect("depth");
        triangle(&cfg, [&v[0], &v[1], &v[2]], &mut fb, &mut depth, shade);
        let mut depth = DepthBuffer::new(&mut zr, 64, 0..48).expect("depth");
        triangle(&cfg, [&v[0], &v[1], &v[2]], &mut runs, &mut depth, shade);
        (mem, zm, runs.px, zr)
    }

    /// The same with segments of many pixels: `w` within a factor 2 over the triangle and
    /// tolerances of an eighth and a quarter of the attributes' ranges, so that [`Wide`]'s
    /// intervals are long (the test above, with `w` a thousandfold apart and tolerances of 2⁻¹⁷
    /// and 2⁻¹⁸ of the ranges, gets one-pixel segments: its tolerance mutants survived).
    /// Not vacuous: the values then differ from exact-every-pixel in many triangles. An empty
    /// depth buffer with the depth test off draws the same pixels as a full one.
    #[test]
    fn long_segments_draw_the_per_pixel_walk() {
        let mut rng = Rng(0x51de_5eed);
        let (mut differ, mut drawn) = (0u32, 0u32);
        for case in 0..1500 {
            let cfg = Cfg {
                depth: case % 2 == 0,
                log2: rng.range(1, 9) as u32,
            };
            let v = [0; 3].map(|_| ScreenVertex {
                x: rng.range(-160, 64 * 16 + 160) as i32,
                y: rng.range(-160, 48 * 16 + 160) as i32,
                z: rng.range(0, 65536 << 6) as i32,
                w: rng.range(1 << 16, 1 << 17) as i32,
                attrs: [
                    rng.range(-1 << 22, 1 << 22) as i32,
                    rng.range(-1 << 23, 1 << 23) as i32,
                ],
            });
            let mut z0 = [u16::MAX; 64 * 48];
            for z in z0.iter_mut().step_by(5) {
                *z = rng.range(0, 65536) as u16;
            }
            let (mem, zm, runs, zr) = both(cfg, &v, &z0, &Wide);
            assert!(mem == runs, "case {case}: pixels differ");
            assert!(zm == zr, "case {case}: depths differ");
            let exact = Cfg { log2: 0, ..cfg };
            let (e, ..) = both(exact, &v, &z0, &Wide);
            differ += u32::from(e != mem);
            drawn += u32::from(mem.iter().any(|p| p.0 != 7));
            if !cfg.depth {
                let mut none = [Raw(7); 64 * 48];
                let mut fb = Framebuffer::new(&mut none, 64, 48).expect("buffer");
                let mut depth = DepthBuffer::empty(64, 0..48);
                triangle(&cfg, [&v[0], &v[1], &v[2]], &mut fb, &mut depth, &Wide);
                assert!(none == mem, "case {case}: without depth memory");
            }
        }
        assert!(
            drawn > 1000 && differ > 300,
            "{drawn} drawn, {differ} off exact"
        );
    }
    /// A run as sent: row, first pixel, end, first values, step.
    type Run = (u16, u16, u16, [i32; 2], [i32; 2]);

    /// Records the runs it is sent.
    struct Record(std::vec::Vec<Run>);

    impl super::RunSink<2> for Record {
        fn tolerance(&self, c: &[[i64; 2]; 3]) -> [u64; 2] {
            Wide.interval_tolerance(c)
        }
        fn run(&mut self, sp: &super::LinearSpan<2>, x1: u16) {
            self.0.push((sp.y, sp.x0, x1, sp.v, sp.d));
        }
    }

    /// Runs are as long as the values stay linear (the module's contract: a run is extended
    /// while each value is the previous one plus the run's step): a run that another follows
    /// on its row has at least two pixels, and the next one's first values are not its own
    /// continued. Not vacuous: with [`Wide`]'s long segments, runs of four pixels and more.
    #[test]
    fn runs_are_as_long_as_the_values_are_linear() {
        let mut rng = Rng(0x0123_4567);
        let (mut runs, mut long) = (0usize, 0usize);
        for _ in 0..400 {
            let cfg = Cfg {
                depth: false,
                log2: rng.range(3, 9) as u32,
            };
            let v = [0; 3].map(|_| ScreenVertex {
                x: rng.range(0, 64 * 16) as i32,
                y: rng.range(0, 48 * 16) as i32,
                z: rng.range(0, 65536 << 6) as i32,
                w: rng.range(1 << 16, 1 << 17) as i32,
                attrs: [
                    rng.range(-1 << 22, 1 << 22) as i32,
                    rng.range(-1 << 23, 1 << 23) as i32,
                ],
            });
            let mut rec = Record(std::vec::Vec::new());
            super::walk_perspective(&cfg, [&v[0], &v[1], &v[2]], (0, 48), 64, &mut rec);
            for w in rec.0.windows(2) {
                let ((y, x0, x1, a, d), (y2, x2, _, b, _)) = (w[0], w[1]);
                long += usize::from(x1 - x0 >= 4);
                runs += 1;
                if y2 != y {
                    continue;
                }
                assert_eq!(x2, x1, "runs of a row are contiguous");
                assert!(x1 - x0 >= 2, "a one-pixel run followed by another: {:?}", w);
                let n = i32::from(x1 - x0);
                let cont = [0, 1].map(|k| a[k].wrapping_add(d[k].wrapping_mul(n)));
                assert_ne!(cont, b, "a run stopped where its values went on: {:?}", w);
            }
        }
        assert!(long > 1000, "{long} of {runs} runs of 4 pixels or more");
    }
}
