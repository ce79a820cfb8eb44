//! Where pixels go: pixel formats, the span-oriented [`Target`] trait, a slice-backed
//! framebuffer, the caller-owned depth buffer, and the embedded-graphics adapter.
//!
//! A target may hold only a horizontal band of the image (rows `y0..y1`): the rasterizer clips
//! to it, so a frame can be drawn band by band with a small buffer and a small depth buffer.

mod eg;
mod fill;
mod raw;
mod rows;

pub use eg::{DrawTargetSpans, FlushStats};
pub use rows::{RowRuns, Rows};

use core::ops::Range;
use embedded_graphics_core::pixelcolor::raw::RawU16;
use embedded_graphics_core::pixelcolor::{BinaryColor, Gray8, Rgb565, Rgb888};
use embedded_graphics_core::prelude::{GrayColor, RgbColor};

/// A pixel format the rasterizer can produce.
///
/// Colours reach it as integer levels per channel in `0..=SCALE[i]`: Gouraud shading
/// interpolates the levels directly, so that a pixel costs no multiply.
pub trait Pixel: Copy {
    /// The number of levels minus one, per channel (R, G, B).
    const SCALE: [u32; 3];
    /// Whether the pixel depends on its position for one colour (ordered dithering).
    const DITHERED: bool = false;
    /// The pixel from levels (each within `SCALE`), at screen position `(x, y)` (for
    /// formats that dither).
    fn from_levels(r: u32, g: u32, b: u32, x: u16, y: u16) -> Self;
    /// The pixel from an RGB565 word in the low 16 bits of `bits` (red in bits 15–11, green
    /// 10–5, blue 4–0; higher bits are ignored), for formats with `SCALE == [31, 63, 31]`:
    /// Gouraud spans into such formats assemble the word directly. The default takes the
    /// three fields to [`Pixel::from_levels`].
    #[inline(always)]
    fn from_rgb565(bits: u32, x: u16, y: u16) -> Self {
        Self::from_levels((bits >> 11) & 0x1F, (bits >> 5) & 0x3F, bits & 0x1F, x, y)
    }
    /// The pixels `s` as the RGB565 words they are stored as, for a format that is stored so
    /// and takes no position ([`Pixel::from_rgb565`] of a word is the pixel whose storage
    /// holds it): Gouraud's depth-tested spans on ARMv6-M then write the words in one loop
    /// of assembly. `None` (the default) for every other format. A format that returns
    /// other words than its own only gets other pixels: the slice is safe to hand out.
    #[inline(always)]
    fn as_rgb565_words(s: &mut [Self]) -> Option<&mut [u16]> {
        let _ = s;
        None
    }
}

impl Pixel for Rgb565 {
    const SCALE: [u32; 3] = [31, 63, 31];
    #[inline(always)]
    fn from_levels(r: u32, g: u32, b: u32, _: u16, _: u16) -> Self {
        Rgb565::new(r as u8, g as u8, b as u8)
    }
    #[inline(always)]
    fn from_rgb565(bits: u32, _: u16, _: u16) -> Self {
        Rgb565::from(RawU16::new(bits as u16))
    }
    #[inline(always)]
    fn as_rgb565_words(s: &mut [Self]) -> Option<&mut [u16]> {
        const {
            assert!(core::mem::size_of::<Rgb565>() == 2 && core::mem::align_of::<Rgb565>() == 2);
        }
        // SAFETY: `Rgb565` is `pub struct Rgb565(u16)` (embedded-graphics-core 0.4,
        // `pixelcolor/rgb_color.rs`, `rgb_color!(Rgb565, RawU16, u16, …)`, which stores the
        // RGB565 word: `from(RawU16::new(w))` holds `w`, `into_storage` returns it). A struct
        // whose one field is a `u16`, with size 2 (asserted above), has that field at offset
        // 0 and no other byte, and alignment 2 (asserted): an `Rgb565` and a `u16` have the
        // same layout, and the valid `Rgb565`s are exactly the `u16`s (the field has no
        // other invariant; every word is a colour). So `s.len()` of them are `s.len()` valid
        // `u16`s at the same address, and back: the slice borrows `s` exclusively for its
        // lifetime, like `s` itself.
        #[allow(unsafe_code)]
        let w = unsafe { core::slice::from_raw_parts_mut(s.as_mut_ptr().cast::<u16>(), s.len()) };
        Some(w)
    }
}

impl Pixel for Rgb888 {
    const SCALE: [u32; 3] = [255, 255, 255];
    #[inline(always)]
    fn from_levels(r: u32, g: u32, b: u32, _: u16, _: u16) -> Self {
        Rgb888::new(r as u8, g as u8, b as u8)
    }
}

/// Luma (Rec. 601 weights, 8 bits) of 8-bit levels.
#[inline(always)]
fn luma(r: u32, g: u32, b: u32) -> u32 {
    (77 * r + 150 * g + 29 * b + 128) >> 8
}

impl Pixel for Gray8 {
    const SCALE: [u32; 3] = [255, 255, 255];
    #[inline(always)]
    fn from_levels(r: u32, g: u32, b: u32, _: u16, _: u16) -> Self {
        Gray8::new(luma(r, g, b) as u8)
    }
}

/// 8 × 8 Bayer matrix: thresholds for ordered dithering to one bit.
const BAYER8: [[u8; 8]; 8] = [
    [0, 32, 8, 40, 2, 34, 10, 42],
    [48, 16, 56, 24, 50, 18, 58, 26],
    [12, 44, 4, 36, 14, 46, 6, 38],
    [60, 28, 52, 20, 62, 30, 54, 22],
    [3, 35, 11, 43, 1, 33, 9, 41],
    [51, 19, 59, 27, 49, 17, 57, 25],
    [15, 47, 7, 39, 13, 45, 5, 37],
    [63, 31, 55, 23, 61, 29, 53, 21],
];

impl Pixel for BinaryColor {
    const SCALE: [u32; 3] = [255, 255, 255];
    const DITHERED: bool = true;
    /// Ordered dithering of the luma: the share of lit pixels in any 8 × 8 block follows the
    /// intensity, so shading still reads on a 1-bit display.
    #[inline(always)]
    fn from_levels(r: u32, g: u32, b: u32, x: u16, y: u16) -> Self {
        let t = u32::from(BAYER8[usize::from(y & 7)][usize::from(x & 7)]);
        // Levels 0..=255 against thresholds (t + 0.5)·4: 0 is all off, 255 all on.
        if luma(r, g, b) * 64 > t * 255 + 127 {
            BinaryColor::On
        } else {
            BinaryColor::Off
        }
    }
}

/// A destination for spans of pixels.
///
/// The rasterizer calls [`Target::row`] once per span; a target with memory returns the row and
/// receives its pixels directly. A target without (a display behind a bus) returns `None` and
/// receives runs through [`Target::fill_run`] and [`Target::write_run`].
pub trait Target {
    /// The pixel format.
    type Pixel: Pixel;
    /// Width in pixels.
    fn width(&self) -> u16;
    /// The rows of the image this target holds.
    fn rows(&self) -> Range<u16>;
    /// Whether [`Target::span_mut`] may return pixels. A target that never does says `false`,
    /// and the rasterizer does not ask (nor link the code that writes spans in place).
    const HAS_MEMORY: bool = true;
    /// Whether a span that [`Target::span_mut`] does not return goes out through
    /// [`Target::fill_run`] and [`Target::write_run`]. A target whose memory holds every span
    /// it is asked for (the rasterizer clips spans to [`Target::width`] and
    /// [`Target::rows`]) says `false`, and the code that gathers runs is not linked.
    const SENDS_RUNS: bool = true;
    /// The pixels of row `y` (in `rows()`), if the target has them in memory.
    fn row(&mut self, y: u16) -> Option<&mut [Self::Pixel]> {
        let _ = y;
        None
    }
    /// Pixels `x0..x1` of row `y`, if the target has them in memory. The rasterizer asks for
    /// one span per row; a target may answer with a single bounds check.
    #[inline]
    fn span_mut(&mut self, y: u16, x0: u16, x1: u16) -> Option<&mut [Self::Pixel]> {
        self.row(y)?.get_mut(usize::from(x0)..usize::from(x1))
    }
    /// Every held row as one row-major slice, [`Target::width`] pixels a row from row
    /// [`Target::rows`]`.start`, for a target that keeps its pixels so and needs no notice of
    /// which spans are written: the rasterizer then takes each span from it with one bounds
    /// check, rather than asking [`Target::span_mut`] row by row. `None` (the default): spans
    /// are asked for one by one.
    fn pixels_mut(&mut self) -> Option<&mut [Self::Pixel]> {
        None
    }
    /// `len` pixels of one colour from `(x, y)`.
    fn fill_run(&mut self, y: u16, x: u16, len: u16, pixel: Self::Pixel);
    /// Pixels from `(x, y)` rightwards.
    fn write_run(&mut self, y: u16, x: u16, pixels: &[Self::Pixel]);
}

/// Why a buffer was rejected.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BufferError {
    /// The slice is shorter than `width × rows`.
    TooSmall {
        /// Elements needed.
        needed: usize,
        /// Elements given.
        given: usize,
    },
    /// The row range is empty or reversed.
    BadRows,
}

fn check(len: usize, width: u16, rows: &Range<u16>) -> Result<(), BufferError> {
    if rows.start >= rows.end {
        return Err(BufferError::BadRows);
    }
    let needed = usize::from(width) * usize::from(rows.end - rows.start);
    if len < needed {
        return Err(BufferError::TooSmall { needed, given: len });
    }
    Ok(())
}

/// A framebuffer over a caller-owned slice, row-major, holding rows `rows` of an image
/// `width` pixels wide.
///
/// With `TRACK` ([`Framebuffer::tracked`]) it records which rows are written (once per span,
/// not per pixel), so that a frame that redraws a scene can
/// [`clear_drawn`](Framebuffer::clear_drawn) only what the previous one drew, and a display
/// driver can send only [`changed_rows`](Framebuffer::changed_rows). Without (the default,
/// [`Framebuffer::new`]) the rasterizer's path has no such cost: recording costs about 13
/// instructions a span row (S1's frame on the M4F +78 k, about 3 %).
#[derive(Debug)]
pub struct Framebuffer<'a, P, const TRACK: bool = false> {
    data: &'a mut [P],
    width: u16,
    rows: Range<u16>,
    /// Rows written since the last clear.
    drawn: Rows,
    /// Rows the last clear rewrote.
    cleared: Rows,
}

impl<'a, P: Pixel> Framebuffer<'a, P> {
    /// The whole image: `height` rows from row 0.
    pub fn new(data: &'a mut [P], width: u16, height: u16) -> Result<Self, BufferError> {
        Self::band(data, width, 0..height)
    }

    /// A band of the image: rows `rows` only.
    pub fn band(data: &'a mut [P], width: u16, rows: Range<u16>) -> Result<Self, BufferError> {
        Self::make(data, width, rows)
    }
}

impl<'a, P: Pixel> Framebuffer<'a, P, true> {
    /// The whole image, recording which rows are written (see [`Framebuffer`]).
    pub fn tracked(data: &'a mut [P], width: u16, height: u16) -> Result<Self, BufferError> {
        Self::make(data, width, 0..height)
    }

    /// A band of the image, recording which rows are written.
    pub fn tracked_band(
        data: &'a mut [P],
        width: u16,
        rows: Range<u16>,
    ) -> Result<Self, BufferError> {
        Self::make(data, width, rows)
    }

    /// Fills with one colour only the rows written since the last clear: the same contents as
    /// [`Framebuffer::clear`] when the rest already holds `p` (after a clear to `p`, every
    /// unwritten row does). A frame that redraws a scene on the same background then clears
    /// only what the previous frame drew.
    pub fn clear_drawn(&mut self, p: P) {
        let w = usize::from(self.width);
        let drawn = self.drawn;
        for r in drawn.local_runs() {
            let (a, b) = (usize::from(r.start) * w, usize::from(r.end) * w);
            if let Some(s) = self.data.get_mut(a..b.min(self.data.len())) {
                fill_pixels(s, p);
            }
        }
        self.cleared = drawn;
        self.drawn = Rows::none(self.rows.start, self.rows.end - self.rows.start);
    }

    /// The rows written since the last clear (every write through the [`Target`] methods
    /// counts, whether or not it changed a pixel). Empty: the buffer holds only the clear
    /// colour, and a band of it need not be sent if the display already shows that.
    pub fn drawn_rows(&self) -> Rows {
        self.drawn
    }

    /// The rows that may differ from the contents just before the last clear: those the
    /// clear rewrote and those drawn since. With one clear per frame, every row outside this
    /// set is the same as in the previous frame, so a display driver may send only these.
    /// (Before the first clear, and after [`Framebuffer::clear`], every row.)
    pub fn changed_rows(&self) -> Rows {
        self.drawn.union(&self.cleared)
    }
}

impl<'a, P: Pixel, const TRACK: bool> Framebuffer<'a, P, TRACK> {
    fn make(data: &'a mut [P], width: u16, rows: Range<u16>) -> Result<Self, BufferError> {
        check(data.len(), width, &rows)?;
        let h = rows.end - rows.start;
        Ok(Framebuffer {
            data,
            width,
            drawn: Rows::none(rows.start, h),
            // Until the first clear the contents are the caller's: any row may differ.
            cleared: Rows::all(rows.start, h),
            rows,
        })
    }

    /// Fills the held rows with one colour.
    pub fn clear(&mut self, p: P) {
        let n = usize::from(self.width) * usize::from(self.rows.end - self.rows.start);
        let n = n.min(self.data.len());
        fill_pixels(&mut self.data[..n], p);
        let h = self.rows.end - self.rows.start;
        self.cleared = Rows::all(self.rows.start, h);
        self.drawn = Rows::none(self.rows.start, h);
    }

    /// The pixel at `(x, y)`, if held.
    pub fn get(&self, x: u16, y: u16) -> Option<P> {
        if x >= self.width || !self.rows.contains(&y) {
            return None;
        }
        let i = usize::from(y - self.rows.start) * usize::from(self.width) + usize::from(x);
        self.data.get(i).copied()
    }

    /// Moves the band to other rows of the image (the same size), for banded rendering. The
    /// row records move with it: they describe the buffer's own rows.
    pub fn set_rows(&mut self, start: u16) {
        let h = self.rows.end - self.rows.start;
        self.rows = start..start.saturating_add(h);
        self.drawn.set_start(start);
        self.cleared.set_start(start);
    }

    /// The held pixels, row-major.
    pub fn data(&self) -> &[P] {
        self.data
    }
}

impl<P: Pixel, const TRACK: bool> Target for Framebuffer<'_, P, TRACK> {
    type Pixel = P;
    const SENDS_RUNS: bool = false;
    fn width(&self) -> u16 {
        self.width
    }
    fn rows(&self) -> Range<u16> {
        self.rows.clone()
    }
    #[inline]
    fn row(&mut self, y: u16) -> Option<&mut [P]> {
        if !self.rows.contains(&y) {
            return None;
        }
        let w = usize::from(self.width);
        let i = usize::from(y - self.rows.start) * w;
        if TRACK {
            self.drawn.mark(y - self.rows.start);
        }
        self.data.get_mut(i..i + w)
    }
    #[inline]
    fn span_mut(&mut self, y: u16, x0: u16, x1: u16) -> Option<&mut [P]> {
        if !TRACK {
            return span_of(self.data, self.width, self.width, &self.rows, y, x0, x1);
        }
        let s = span_of(self.data, self.width, self.width, &self.rows, y, x0, x1)?;
        // In range: `span_of` checked `rows` holds `y`.
        self.drawn.mark(y.wrapping_sub(self.rows.start));
        Some(s)
    }
    /// The held rows, unless rows written are recorded (`TRACK`): that takes a mark per span.
    /// (Always `Some` otherwise, so that the row-by-row path is not linked.)
    #[inline]
    fn pixels_mut(&mut self) -> Option<&mut [P]> {
        if TRACK {
            return None;
        }
        let n = usize::from(self.width) * usize::from(self.rows.end - self.rows.start);
        let len = self.data.len();
        Some(&mut self.data[..n.min(len)])
    }
    fn fill_run(&mut self, y: u16, x: u16, len: u16, pixel: P) {
        if let Some(r) = self.row(y) {
            let x = usize::from(x);
            if let Some(s) = r.get_mut(x..(x + usize::from(len)).min(r.len())) {
                s.fill(pixel);
            }
        }
    }
    fn write_run(&mut self, y: u16, x: u16, pixels: &[P]) {
        if let Some(r) = self.row(y) {
            let x = usize::from(x);
            let n = pixels.len().min(r.len().saturating_sub(x));
            if let (Some(d), Some(s)) = (r.get_mut(x..x + n), pixels.get(..n)) {
                d.copy_from_slice(s);
            }
        }
    }
}

/// A 16-bit depth buffer over a caller-owned slice, matching a target's width and rows.
#[derive(Debug)]
pub struct DepthBuffer<'a> {
    data: &'a mut [u16],
    width: u16,
    rows: Range<u16>,
    /// Elements from one row to the next: `width`, or 0 for [`DepthBuffer::shared_row`].
    stride: u16,
}

impl<'a> DepthBuffer<'a> {
    /// The far value every clear writes.
    pub const FAR: u16 = u16::MAX;

    /// A depth buffer for rows `rows` of an image `width` pixels wide.
    pub fn new(data: &'a mut [u16], width: u16, rows: Range<u16>) -> Result<Self, BufferError> {
        check(data.len(), width, &rows)?;
        Ok(DepthBuffer {
            data,
            width,
            rows,
            stride: width,
        })
    }

    /// A depth buffer for rows `rows` with the storage of one row, which every row shares:
    /// for drawing with the depth test off, where the rasterizer neither reads nor writes
    /// depth but still asks for a row. A closed convex mesh drawn with back-face culling
    /// needs no depth test (its front faces do not overlap: see
    /// [`Mesh::declare_closed_convex`](crate::geometry::Mesh::declare_closed_convex)), and so
    /// saves `width × (rows − 1) × 2` bytes. With the depth test on its results are wrong
    /// (never out of bounds). `data` needs `width` elements.
    pub fn shared_row(
        data: &'a mut [u16],
        width: u16,
        rows: Range<u16>,
    ) -> Result<Self, BufferError> {
        if rows.start >= rows.end {
            return Err(BufferError::BadRows);
        }
        check(data.len(), width, &(0..1))?;
        Ok(DepthBuffer {
            data,
            width,
            rows,
            stride: 0,
        })
    }

    /// A depth buffer with no memory for rows `rows`: for drawing without the depth test,
    /// which reads none.
    pub(crate) fn empty(width: u16, rows: Range<u16>) -> DepthBuffer<'static> {
        DepthBuffer {
            data: &mut [],
            width,
            rows,
            stride: width,
        }
    }

    /// Clears to the far value.
    pub fn clear(&mut self) {
        let h = if self.stride == 0 {
            1
        } else {
            self.rows.end - self.rows.start
        };
        let n = usize::from(self.width) * usize::from(h);
        let n = n.min(self.data.len());
        fill_pixels(&mut self.data[..n], Self::FAR);
    }

    /// Clears to the far value only `rows` (of the image, for example a framebuffer's
    /// [`drawn_rows`](Framebuffer::drawn_rows) when it holds the same rows as this buffer):
    /// the same as [`DepthBuffer::clear`] when the other rows already hold the far value.
    pub fn clear_rows(&mut self, rows: &Rows) {
        if self.stride == 0 {
            self.clear();
            return;
        }
        let w = usize::from(self.width);
        for r in rows.runs() {
            let lo = r.start.max(self.rows.start);
            let hi = r.end.min(self.rows.end);
            if lo >= hi {
                continue;
            }
            let a = usize::from(lo - self.rows.start) * w;
            let b = usize::from(hi - self.rows.start) * w;
            if let Some(s) = self.data.get_mut(a..b.min(self.data.len())) {
                fill_pixels(s, Self::FAR);
            }
        }
    }

    /// Moves the band to other rows (the same size).
    pub fn set_rows(&mut self, start: u16) {
        let h = self.rows.end - self.rows.start;
        self.rows = start..start.saturating_add(h);
    }

    /// The rows held.
    pub fn rows(&self) -> Range<u16> {
        self.rows.clone()
    }

    /// Width in pixels.
    pub fn width(&self) -> u16 {
        self.width
    }

    /// The stored depth at `(x, y)`.
    pub fn get(&self, x: u16, y: u16) -> Option<u16> {
        if x >= self.width || !self.rows.contains(&y) {
            return None;
        }
        let i = usize::from(y - self.rows.start) * usize::from(self.stride) + usize::from(x);
        self.data.get(i).copied()
    }

    /// Every held row, row-major, and the elements from one row to the next: the stride
    /// (0 for [`DepthBuffer::shared_row`], whose rows are its one row; an empty slice for a
    /// buffer without memory).
    #[inline]
    pub(crate) fn rows_mut(&mut self) -> (&mut [u16], u16) {
        let h = if self.stride == 0 {
            1
        } else {
            self.rows.end - self.rows.start
        };
        let n = usize::from(self.width) * usize::from(h);
        let len = self.data.len();
        (&mut self.data[..n.min(len)], self.stride)
    }

    /// Values `x0..x1` of row `y`.
    #[inline]
    pub(crate) fn span_mut(&mut self, y: u16, x0: u16, x1: u16) -> Option<&mut [u16]> {
        span_of(self.data, self.width, self.stride, &self.rows, y, x0, x1)
    }
}

/// Elements `x0..x1` of row `y` of a `width`-wide buffer holding `rows`, `stride` elements
/// from one row to the next: one index and one bounds check. A row above the band wraps, as an
/// offset from its first row, beyond its height: one comparison tells both ends.
#[inline(always)]
fn span_of<'s, T>(
    data: &'s mut [T],
    width: u16,
    stride: u16,
    rows: &Range<u16>,
    y: u16,
    x0: u16,
    x1: u16,
) -> Option<&'s mut [T]> {
    let r = y.wrapping_sub(rows.start);
    if r >= rows.end.wrapping_sub(rows.start) || x1 > width || x0 > x1 {
        return None;
    }
    let i = usize::from(r) * usize::from(stride) + usize::from(x0);
    data.get_mut(i..i + usize::from(x1 - x0))
}

/// Fills `s` with `p`: aligned word stores for the middle (see [`fill`]).
#[inline]
fn fill_pixels<P: Copy>(s: &mut [P], p: P) {
    fill::fill(s, p);
}

/// Converts a Q15 colour to a pixel with rounding to the nearest level.
#[inline(always)]
pub(crate) fn pixel_from_q15<P: Pixel>(c: [u32; 3], x: u16, y: u16) -> P {
    let l = |i: usize| (c[i] * P::SCALE[i] + (1 << 14)) >> 15;
    P::from_levels(l(0), l(1), l(2), x, y)
}

/// The 8-bit RGB levels of a pixel, for tests and host tools.
pub fn rgb888_of(p: Rgb888) -> [u8; 3] {
    [p.r(), p.g(), p.b()]
}

/// The luma of a gray pixel.
pub fn luma_of(p: Gray8) -> u8 {
    p.luma()
}

#[cfg(test)]
mod tests;
