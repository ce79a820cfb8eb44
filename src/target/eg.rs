//! The embedded-graphics adapter: spans go to any `DrawTarget` as `fill_solid` (one colour) or
//! `fill_contiguous` (shaded) rectangles one pixel high, never pixel by pixel.

use super::{Pixel, Target};
use core::ops::Range;
use embedded_graphics_core::draw_target::DrawTarget;
use embedded_graphics_core::geometry::{Point, Size};
use embedded_graphics_core::primitives::Rectangle;

/// Counts of what was sent, for tests and tuning.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FlushStats {
    /// `fill_solid` calls.
    pub solid: u32,
    /// `fill_contiguous` calls.
    pub contiguous: u32,
    /// Pixels sent.
    pub pixels: u32,
    /// Calls that returned an error (the first error is kept in [`DrawTargetSpans::error`]).
    pub errors: u32,
}

/// A [`Target`] that forwards every span to an embedded-graphics [`DrawTarget`].
///
/// Use it with a depth buffer for the band being drawn; pixels that fail the depth test are
/// never sent, so the display receives runs of visible pixels. For displays on a slow bus,
/// rendering a band into a [`super::Framebuffer`] and sending each row once is faster; this
/// adapter suits displays with their own frame memory and no readback.
pub struct DrawTargetSpans<'a, D: DrawTarget> {
    display: &'a mut D,
    width: u16,
    rows: Range<u16>,
    /// What was sent.
    pub stats: FlushStats,
    /// The first error the display returned, if any.
    pub error: Option<D::Error>,
}

impl<'a, D: DrawTarget> DrawTargetSpans<'a, D> {
    /// An adapter for rows `rows` of a display `width` pixels wide.
    pub fn new(display: &'a mut D, width: u16, rows: Range<u16>) -> Self {
        DrawTargetSpans {
            display,
            width,
            rows,
            stats: FlushStats::default(),
            error: None,
        }
    }

    fn record(&mut self, r: Result<(), D::Error>) {
        if let Err(e) = r {
            self.stats.errors += 1;
            if self.error.is_none() {
                self.error = Some(e);
            }
        }
    }
}

fn span(y: u16, x: u16, len: usize) -> Rectangle {
    Rectangle::new(
        Point::new(i32::from(x), i32::from(y)),
        Size::new(len as u32, 1),
    )
}

impl<D> Target for DrawTargetSpans<'_, D>
where
    D: DrawTarget,
    D::Color: Pixel,
{
    type Pixel = D::Color;
    const HAS_MEMORY: bool = false;
    fn width(&self) -> u16 {
        self.width
    }
    fn rows(&self) -> Range<u16> {
        self.rows.clone()
    }
    fn fill_run(&mut self, y: u16, x: u16, len: u16, pixel: D::Color) {
        self.stats.solid += 1;
        self.stats.pixels += u32::from(len);
        let r = self
            .display
            .fill_solid(&span(y, x, usize::from(len)), pixel);
        self.record(r);
    }
    fn write_run(&mut self, y: u16, x: u16, pixels: &[D::Color]) {
        self.stats.contiguous += 1;
        self.stats.pixels += pixels.len() as u32;
        let r = self
            .display
            .fill_contiguous(&span(y, x, pixels.len()), pixels.iter().copied());
        self.record(r);
    }
}
