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
