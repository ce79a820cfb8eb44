//! Raw RGB565 words and bytes of a framebuffer, as a display controller receives them.
//!
//! `Rgb565` keeps its bits behind embedded-graphics' `RawU16` conversions; a checksum or an
//! SPI transfer wants them directly. The library forbids `unsafe`, so these are conversions
//! into a caller's buffer (a few instructions per pixel) rather than a reinterpreted slice.

use super::Framebuffer;
use embedded_graphics_core::pixelcolor::raw::{RawData, RawU16};
use embedded_graphics_core::pixelcolor::Rgb565;

impl<const TRACK: bool> Framebuffer<'_, Rgb565, TRACK> {
    /// The held rows' pixels, row-major.
    fn held(&self) -> &[Rgb565] {
        let n = usize::from(self.width) * usize::from(self.rows.end - self.rows.start);
        &self.data[..n.min(self.data.len())]
    }

    /// The held pixels as RGB565 words (red in bits 15–11, green 10–5, blue 4–0), row-major.
    pub fn raw_u16(&self) -> impl ExactSizeIterator<Item = u16> + '_ {
        self.held().iter().map(|&p| RawU16::from(p).into_inner())
    }

    /// Writes the held pixels' words into `out`, row-major; returns the number written (the
    /// shorter of the two lengths). For an SPI peripheral set to 16-bit frames.
    pub fn write_raw_u16(&self, out: &mut [u16]) -> usize {
        let mut n = 0;
        for (o, w) in out.iter_mut().zip(self.raw_u16()) {
            *o = w;
            n += 1;
        }
        n
    }

    /// Writes the held pixels into `out` as big-endian byte pairs (high byte first, the order
    /// ST7789, ILI9341 and most other TFT controllers take over an 8-bit SPI); returns the
    /// number of bytes written: whole pixels only, as many as `out` holds.
    pub fn write_be_bytes(&self, out: &mut [u8]) -> usize {
        let mut n = 0;
        for (o, w) in out.chunks_exact_mut(2).zip(self.raw_u16()) {
            o.copy_from_slice(&w.to_be_bytes());
            n += 2;
        }
        n
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use embedded_graphics_core::pixelcolor::RgbColor;

    #[test]
    fn words_and_bytes_follow_the_rgb565_layout() {
        let mut px = [Rgb565::BLACK; 6];
        px[0] = Rgb565::new(31, 0, 0);
        px[1] = Rgb565::new(0, 63, 0);
        px[2] = Rgb565::new(0, 0, 31);
        px[3] = Rgb565::new(1, 2, 3);
        let fb = Framebuffer::band(&mut px, 2, 10..12).unwrap();
        // Held: 2 × 2 = 4 pixels; the two beyond are not part of the band.
        let words: [u16; 4] = [0xf800, 0x07e0, 0x001f, (1 << 11) | (2 << 5) | 3];
        assert!(fb.raw_u16().eq(words));
        let mut w = [0u16; 8];
        assert_eq!(fb.write_raw_u16(&mut w), 4);
        assert_eq!(&w[..4], &words);
        let mut b = [0u8; 7];
        assert_eq!(fb.write_be_bytes(&mut b), 6);
        assert_eq!(b, [0xf8, 0x00, 0x07, 0xe0, 0x00, 0x1f, 0]);
    }
}
