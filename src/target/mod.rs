//! Where pixels go: pixel formats, the span-oriented [`Target`] trait, a slice-backed
//! framebuffer, the caller-owned depth buffer, and the embedded-graphics adapter.
//!
//! A target may hold only a horizontal band of the image (rows `y0..y1`): the rasterizer clips
//! to it, so a frame can be drawn band by band with a small buffer and a small depth buffer.

mod eg;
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
    pub(crate) fn rows_mut(&mut self) -> (&mut [u16], usize) {
        let h = if self.stride == 0 {
            1
        } else {
            self.rows.end - self.rows.start
        };
        let n = usize::from(self.width) * usize::from(h);
        let len = self.data.len();
        (&mut self.data[..n.min(len)], usize::from(self.stride))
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

/// Whether unaligned 32-bit stores are single instructions: ARM except ARMv6-M (which faults
/// on them), and the hosts.
const UNALIGNED_WORDS: bool = (cfg!(target_arch = "arm") && !crate::math::ARMV6M)
    || cfg!(any(target_arch = "x86_64", target_arch = "aarch64"));

/// Fills `s` with `p`. A plain loop of a constant becomes `memset`, which stores a word per
/// loop turn (1.5 instructions per 16-bit pixel on a Cortex-M); unrolled stores of a value the
/// compiler cannot see through cost about half that (M0) or a third (M4, two pixels per store).
#[inline]
fn fill_pixels<P: Copy>(s: &mut [P], p: P) {
    let p = core::hint::black_box(p);
    if UNALIGNED_WORDS {
        // A pixel pair is one (unaligned) word store; the alignment of `P` is all the compiler
        // may assume, and only v7-M turns such a pair into one store.
        // Each pair passes through `black_box` on its own: the compiler then loads it as one
        // word and keeps it in a register (from a visibly constant array it stores halfwords).
        let (pairs, rest) = s.as_chunks_mut::<2>();
        let pp: [[P; 2]; 4] = core::array::from_fn(|_| core::hint::black_box([p, p]));
        let mut it = pairs.chunks_exact_mut(16);
        for c in &mut it {
            for q in c.chunks_exact_mut(4) {
                q.copy_from_slice(&pp);
            }
        }
        for c in it.into_remainder() {
            *c = [p, p];
        }
        for x in rest {
            *x = p;
        }
    } else {
        let mut it = s.chunks_exact_mut(32);
        for c in &mut it {
            c.copy_from_slice(&[p; 32]);
        }
        for x in it.into_remainder() {
            *x = p;
        }
    }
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
mod tests {
    //! The buffers' plumbing against indices worked by hand: every element of a buffer is
    //! checked, including elements past the held rows, which no operation may touch.
    // The expected row sets are lists of runs, some of one run.
    #![allow(clippy::single_range_in_vec_init)]
    use super::*;

    /// A pixel that names its index.
    fn px(i: usize) -> Rgb565 {
        Rgb565::from(RawU16::new(i as u16))
    }

    fn numbered<const N: usize>() -> [Rgb565; N] {
        core::array::from_fn(px)
    }

    fn runs(r: &Rows) -> heapless::Vec<Range<u16>, 8> {
        r.runs().collect()
    }

    #[test]
    fn buffers_check_their_rows_and_size() {
        let mut d = [px(0); 12];
        assert!(Framebuffer::band(&mut d, 4, 5..8).is_ok());
        let e = Framebuffer::band(&mut d[..11], 4, 5..8).err();
        assert_eq!(
            e,
            Some(BufferError::TooSmall {
                needed: 12,
                given: 11
            })
        );
        let e = Framebuffer::new(&mut d, 4, 4).err();
        assert_eq!(
            e,
            Some(BufferError::TooSmall {
                needed: 16,
                given: 12
            })
        );
        assert_eq!(
            Framebuffer::band(&mut d, 4, 5..5).err(),
            Some(BufferError::BadRows)
        );
        assert_eq!(
            Framebuffer::band(&mut d, 4, Range { start: 6, end: 5 }).err(),
            Some(BufferError::BadRows)
        );
        assert!(Framebuffer::tracked(&mut d, 3, 4).is_ok());
        let e = Framebuffer::tracked(&mut d, 13, 1).err();
        assert_eq!(
            e,
            Some(BufferError::TooSmall {
                needed: 13,
                given: 12
            })
        );
        assert!(Framebuffer::tracked_band(&mut d, 6, 100..102).is_ok());
        let e = Framebuffer::tracked_band(&mut d, 2, 9..9).err();
        assert_eq!(e, Some(BufferError::BadRows));

        let mut z = [0u16; 12];
        assert!(DepthBuffer::new(&mut z, 4, 5..8).is_ok());
        let e = DepthBuffer::new(&mut z, 4, 5..9).err();
        assert_eq!(
            e,
            Some(BufferError::TooSmall {
                needed: 16,
                given: 12
            })
        );
        assert_eq!(
            DepthBuffer::new(&mut z, 4, 7..7).err(),
            Some(BufferError::BadRows)
        );
        // One row's storage, whatever the rows.
        assert!(DepthBuffer::shared_row(&mut z, 12, 0..1000).is_ok());
        let e = DepthBuffer::shared_row(&mut z, 13, 0..1000).err();
        assert_eq!(
            e,
            Some(BufferError::TooSmall {
                needed: 13,
                given: 12
            })
        );
        let e = DepthBuffer::shared_row(&mut z, 4, 8..8).err();
        assert_eq!(e, Some(BufferError::BadRows));
    }

    #[test]
    fn framebuffer_indexes_and_clears_only_its_rows() {
        // 4 × 3 held, and 2 elements more that belong to no row.
        let mut d: [Rgb565; 14] = numbered();
        let mut fb = Framebuffer::band(&mut d, 4, 5..8).unwrap();
        assert_eq!((fb.width(), fb.rows()), (4, 5..8));
        for y in 5..8 {
            for x in 0..4 {
                let i = usize::from((y - 5) * 4 + x);
                assert_eq!(fb.get(x, y), Some(px(i)));
            }
        }
        for (x, y) in [(4, 5), (0, 4), (0, 8), (u16::MAX, 6)] {
            assert_eq!(fb.get(x, y), None);
        }
        assert_eq!(fb.row(6), Some(&mut numbered::<14>()[4..8]));
        assert_eq!(fb.row(4), None);
        assert_eq!(fb.row(8), None);
        assert_eq!(fb.span_mut(7, 1, 3), Some(&mut [px(9), px(10)][..]));
        assert_eq!(fb.span_mut(7, 3, 5), None);
        assert_eq!(fb.span_mut(4, 0, 1), None);
        assert_eq!(fb.pixels_mut(), Some(&mut numbered::<14>()[..12]));
        assert_eq!(fb.data(), &numbered::<14>());

        fb.set_rows(100);
        assert_eq!(fb.rows(), 100..103);
        assert_eq!(fb.get(1, 101), Some(px(5)));
        assert_eq!(fb.get(1, 6), None);

        fb.clear(px(999));
        let mut want = [px(999); 14];
        want[12..].copy_from_slice(&[px(12), px(13)]);
        assert_eq!(d, want);
    }

    #[test]
    fn runs_stay_within_their_row() {
        let mut d = [px(0); 14];
        let mut fb = Framebuffer::band(&mut d, 4, 5..8).unwrap();
        fb.fill_run(6, 1, 2, px(1)); // elements 5, 6
        fb.fill_run(5, 3, 5, px(2)); // element 3 only: the run is cut at the row's end
        fb.fill_run(7, 5, 1, px(3)); // past the row: nothing
        fb.fill_run(8, 0, 4, px(4)); // row not held: nothing
        fb.write_run(7, 2, &[px(5), px(6), px(7)]); // elements 10, 11; the third is cut
        fb.write_run(6, 4, &[px(8)]); // at the row's end: nothing
        fb.write_run(4, 0, &[px(9)]); // row not held: nothing
        let mut want = [px(0); 14];
        want[5] = px(1);
        want[6] = px(1);
        want[3] = px(2);
        want[10] = px(5);
        want[11] = px(6);
        assert_eq!(d, want);
    }

    #[test]
    fn tracked_buffer_records_rows_written_and_cleared() {
        let mut d: [Rgb565; 26] = numbered();
        let mut fb = Framebuffer::tracked_band(&mut d, 4, 10..16).unwrap();
        assert!(fb.drawn_rows().is_empty());
        assert_eq!(runs(&fb.changed_rows()).as_slice(), &[10..16]);
        assert_eq!(fb.pixels_mut(), None);
        fb.clear(px(0));
        assert!(fb.drawn_rows().is_empty());
        assert_eq!(runs(&fb.changed_rows()).as_slice(), &[10..16]);

        fb.span_mut(11, 1, 3).unwrap().fill(px(1));
        fb.fill_run(14, 0, 4, px(2));
        fb.write_run(15, 3, &[px(3)]);
        assert_eq!(fb.span_mut(9, 0, 1), None);
        assert_eq!(fb.span_mut(16, 0, 1), None);
        assert_eq!(fb.span_mut(12, 0, 5), None);
        assert_eq!(runs(&fb.drawn_rows()).as_slice(), &[11..12, 14..16]);
        assert_eq!(runs(&fb.changed_rows()).as_slice(), &[10..16]);

        // Rows 11, 14, 15: elements 4..8 and 16..24.
        fb.clear_drawn(px(7));
        assert!(fb.drawn_rows().is_empty());
        assert_eq!(runs(&fb.changed_rows()).as_slice(), &[11..12, 14..16]);
        fb.fill_run(12, 0, 1, px(8)); // element 8
        assert_eq!(runs(&fb.drawn_rows()).as_slice(), &[12..13]);
        assert_eq!(runs(&fb.changed_rows()).as_slice(), &[11..13, 14..16]);
        fb.clear_drawn(px(9));
        assert_eq!(runs(&fb.changed_rows()).as_slice(), &[12..13]);

        // The records describe the buffer's own rows and move with it.
        fb.set_rows(100);
        assert_eq!(runs(&fb.changed_rows()).as_slice(), &[102..103]);
        let _ = fb.row(101);
        assert_eq!(runs(&fb.drawn_rows()).as_slice(), &[101..102]);
        assert_eq!(runs(&fb.changed_rows()).as_slice(), &[101..103]);

        let mut want = [px(0); 26];
        want[4..8].fill(px(7));
        want[16..24].fill(px(7));
        want[8..12].fill(px(9)); // whole rows are cleared
        want[24..].copy_from_slice(&[px(24), px(25)]);
        assert_eq!(d, want);
        // A band low in the image: the records after a clear still count one row an entry
        // (a record of the band's end row, not its height, would count two).
        let mut d = [px(0); 64];
        let mut fb = Framebuffer::tracked_band(&mut d, 4, 200..216).unwrap();
        fb.clear_drawn(px(0));
        let _ = fb.row(201);
        assert_eq!(runs(&fb.drawn_rows()).as_slice(), &[201..202]);
    }

    #[test]
    fn depth_buffer_indexes_and_clears_only_its_rows() {
        let numbered = || core::array::from_fn::<u16, 14, _>(|i| i as u16);
        let far = DepthBuffer::FAR;
        let mut z = numbered();
        let mut db = DepthBuffer::new(&mut z, 4, 5..8).unwrap();
        assert_eq!((db.width(), db.rows()), (4, 5..8));
        for y in 5..8 {
            for x in 0..4 {
                assert_eq!(db.get(x, y), Some((y - 5) * 4 + x));
            }
        }
        for (x, y) in [(4, 5), (0, 4), (0, 8)] {
            assert_eq!(db.get(x, y), None);
        }
        assert_eq!(db.span_mut(6, 1, 4), Some(&mut [5, 6, 7][..]));
        assert_eq!(db.span_mut(6, 2, 5), None);
        assert_eq!(db.span_mut(6, 3, 2), None);
        assert_eq!(db.span_mut(8, 0, 1), None);
        let (all, stride) = db.rows_mut();
        assert_eq!((&*all, stride), (&numbered()[..12], 4));

        // No rows, rows outside, and a run that starts above the band.
        db.clear_rows(&Rows::none(0, 20));
        let mut r = Rows::none(4, 6);
        r.mark(0); // row 4: not held
        r.mark(2); // row 6: elements 4..8
        r.mark(5); // row 9: not held
        db.clear_rows(&r);
        db.clear_rows(&Rows::all(3, 3)); // rows 3..6: row 5, elements 0..4
        let mut want = numbered();
        want[..8].fill(far);
        assert_eq!(z, want);

        let mut z = numbered();
        let mut db = DepthBuffer::new(&mut z, 4, 5..8).unwrap();
        db.set_rows(20);
        assert_eq!(db.rows(), 20..23);
        assert_eq!((db.get(1, 21), db.get(1, 6)), (Some(5), None));
        db.clear_rows(&Rows::all(22, 5)); // rows 22..27: row 22, elements 8..12
        let mut want = numbered();
        want[8..12].fill(far);
        assert_eq!(z, want);

        let mut z = numbered();
        DepthBuffer::new(&mut z, 4, 5..8).unwrap().clear();
        let mut want = [far; 14];
        want[12..].copy_from_slice(&[12, 13]);
        assert_eq!(z, want);
    }

    #[test]
    fn shared_row_depth_buffer_has_one_row_for_all() {
        let far = DepthBuffer::FAR;
        let mut z = [0, 1, 2, 3, 99];
        let mut db = DepthBuffer::shared_row(&mut z, 4, 10..20).unwrap();
        for y in [10, 15, 19] {
            for x in 0..4 {
                assert_eq!(db.get(x, y), Some(x));
            }
        }
        assert_eq!((db.get(0, 20), db.get(4, 10)), (None, None));
        assert_eq!(db.span_mut(17, 1, 3), Some(&mut [1, 2][..]));
        let (all, stride) = db.rows_mut();
        assert_eq!((&*all, stride), (&[0, 1, 2, 3][..], 0));
        // Whatever rows are asked for, the one row is cleared.
        db.clear_rows(&Rows::none(10, 10));
        assert_eq!(z, [far, far, far, far, 99]);
        let mut z = [0, 1, 2, 3, 99];
        DepthBuffer::shared_row(&mut z, 4, 10..20).unwrap().clear();
        assert_eq!(z, [far, far, far, far, 99]);

        let mut e = DepthBuffer::empty(4, 0..3);
        e.clear();
        assert_eq!((e.get(0, 0), e.span_mut(0, 0, 1)), (None, None));
        let (all, stride) = e.rows_mut();
        assert_eq!((all.len(), stride), (0, 4));
    }

    /// A target that has only `row`: the trait's defaults answer the rest.
    struct OneRow([Rgb565; 4]);

    impl Target for OneRow {
        type Pixel = Rgb565;
        fn width(&self) -> u16 {
            4
        }
        fn rows(&self) -> Range<u16> {
            0..1
        }
        fn row(&mut self, y: u16) -> Option<&mut [Rgb565]> {
            (y == 0).then_some(&mut self.0[..])
        }
        fn fill_run(&mut self, _: u16, _: u16, _: u16, _: Rgb565) {}
        fn write_run(&mut self, _: u16, _: u16, _: &[Rgb565]) {}
    }

    /// A target with no memory.
    struct Bus;

    impl Target for Bus {
        type Pixel = Rgb565;
        fn width(&self) -> u16 {
            4
        }
        fn rows(&self) -> Range<u16> {
            0..1
        }
        fn fill_run(&mut self, _: u16, _: u16, _: u16, _: Rgb565) {}
        fn write_run(&mut self, _: u16, _: u16, _: &[Rgb565]) {}
    }

    #[test]
    fn target_defaults_take_spans_from_rows() {
        let mut t = OneRow(numbered());
        assert_eq!(t.span_mut(0, 1, 3), Some(&mut [px(1), px(2)][..]));
        assert_eq!(t.span_mut(0, 3, 5), None);
        assert_eq!(t.span_mut(1, 0, 1), None);
        assert_eq!(t.pixels_mut(), None);
        assert_eq!((Bus.row(0), Bus.span_mut(0, 0, 1)), (None, None));
    }

    #[test]
    fn fill_pixels_fills_exactly_the_slice() {
        for len in 0..=80 {
            for off in 0..3 {
                let mut a = [1u16; 90];
                fill_pixels(&mut a[off..off + len], 7);
                for (i, v) in a.iter().enumerate() {
                    let inside = (off..off + len).contains(&i);
                    assert_eq!(*v, if inside { 7 } else { 1 }, "len {len} off {off} at {i}");
                }
            }
        }
    }

    #[test]
    fn host_helpers_read_the_channels() {
        assert_eq!(rgb888_of(Rgb888::new(1, 2, 3)), [1, 2, 3]);
        assert_eq!(luma_of(Gray8::new(77)), 77);
    }
}
