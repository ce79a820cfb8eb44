//! `Target::span_mut` of a framebuffer at the edges of its band and its rows, for the
//! `cargo mutants` survivors in `span_of` (docs/mutants.md). The rasterizer clips spans
//! before asking, so no rendering test reaches these edges; the method is public, and its
//! contract is "pixels `x0..x1` of row `y`, if held". The storage here is longer than the
//! band needs (allowed), so that a missing check shows as a span taken from beyond it.

use embedded_graphics::pixelcolor::Gray8;
use embedded_graphics::prelude::GrayColor;
use microshade::target::{Framebuffer, Target};

/// A 4-pixel-wide band of rows 10..12 over 16 pixels of storage, each pixel its own index.
fn storage() -> Vec<Gray8> {
    (0..16).map(Gray8::new).collect()
}

fn lumas(s: &[Gray8]) -> Vec<u8> {
    s.iter().map(|p| p.luma()).collect()
}

#[test]
fn spans_inside_the_band_are_the_row_slices() {
    let mut data = storage();
    let mut fb = Framebuffer::band(&mut data, 4, 10..12).expect("band");
    assert_eq!(
        fb.span_mut(10, 0, 4).map(|s| lumas(s)),
        Some(vec![0, 1, 2, 3])
    );
    assert_eq!(
        fb.span_mut(11, 0, 4).map(|s| lumas(s)),
        Some(vec![4, 5, 6, 7])
    );
    assert_eq!(fb.span_mut(11, 1, 3).map(|s| lumas(s)), Some(vec![5, 6]));
    // An empty span at the right edge is still a span of the row.
    assert_eq!(fb.span_mut(10, 4, 4).map(|s| s.len()), Some(0));
}

#[test]
fn spans_past_the_row_or_outside_the_band_are_refused() {
    let mut data = storage();
    let mut fb = Framebuffer::band(&mut data, 4, 10..12).expect("band");
    // Past the right edge: would run into the next row's pixels.
    assert!(fb.span_mut(10, 2, 5).is_none());
    assert!(fb.span_mut(10, 0, 5).is_none());
    // Below and above the band: would take pixels of the storage beyond it, or wrap.
    assert!(fb.span_mut(12, 0, 4).is_none());
    assert!(fb.span_mut(13, 0, 2).is_none());
    assert!(fb.span_mut(9, 0, 4).is_none());
    // Reversed.
    assert!(fb.span_mut(10, 3, 1).is_none());
}

/// The host helpers read a pixel's channels back unchanged.
#[test]
fn luma_of_and_rgb888_of_read_the_channels() {
    use embedded_graphics::pixelcolor::Rgb888;
    use microshade::target::{luma_of, rgb888_of};
    for v in [0u8, 1, 77, 200, 255] {
        assert_eq!(luma_of(Gray8::new(v)), v);
    }
    assert_eq!(rgb888_of(Rgb888::new(201, 37, 142)), [201, 37, 142]);
}

/// A display whose every other call fails, with the call's number as its error.
struct Flaky {
    calls: u32,
}

impl embedded_graphics::prelude::OriginDimensions for Flaky {
    fn size(&self) -> embedded_graphics::prelude::Size {
        embedded_graphics::prelude::Size::new(16, 16)
    }
}

impl embedded_graphics::prelude::DrawTarget for Flaky {
    type Color = Gray8;
    type Error = u32;
    fn draw_iter<I>(&mut self, pixels: I) -> Result<(), u32>
    where
        I: IntoIterator<Item = embedded_graphics::Pixel<Gray8>>,
    {
        pixels.into_iter().for_each(drop);
        self.calls += 1;
        if self.calls.is_multiple_of(2) {
            Err(self.calls)
        } else {
            Ok(())
        }
    }
}

/// `DrawTargetSpans` counts every failed call and keeps the first error (its documented
/// `stats.errors` and `error`): five calls, of which the 2nd and 4th fail.
#[test]
fn draw_target_spans_counts_errors_and_keeps_the_first() {
    use microshade::target::DrawTargetSpans;
    let mut display = Flaky { calls: 0 };
    let mut t = DrawTargetSpans::new(&mut display, 16, 0..16);
    let px = [Gray8::new(7); 3];
    t.fill_run(0, 0, 4, Gray8::new(1));
    t.write_run(1, 2, &px);
    t.fill_run(2, 0, 16, Gray8::new(2));
    t.write_run(3, 5, &px[..2]);
    t.fill_run(4, 1, 1, Gray8::new(3));
    assert_eq!(t.error, Some(2));
    assert_eq!(t.stats.errors, 2);
    assert_eq!(
        (t.stats.solid, t.stats.contiguous, t.stats.pixels),
        (3, 2, 4 + 3 + 16 + 2 + 1)
    );
}
