//! RGB8 images and PNG files.

use std::path::Path;

use crate::Error;

/// An 8-bit RGB image, row-major from the top-left corner.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RgbImage {
    /// Width in pixels.
    pub width: u16,
    /// Height in pixels.
    pub height: u16,
    /// `width × height` pixels.
    pub pixels: Vec<[u8; 3]>,
}

impl RgbImage {
    /// The pixel at `(x, y)`.
    pub fn get(&self, x: u16, y: u16) -> Option<[u8; 3]> {
        if x >= self.width || y >= self.height {
            return None;
        }
        self.pixels
            .get(usize::from(y) * usize::from(self.width) + usize::from(x))
            .copied()
    }

    /// Encodes the image as an RGB8 PNG.
    pub fn to_png(&self) -> Result<Vec<u8>, Error> {
        let mut out = Vec::new();
        {
            let mut enc =
                png::Encoder::new(&mut out, u32::from(self.width), u32::from(self.height));
            enc.set_color(png::ColorType::Rgb);
            enc.set_depth(png::BitDepth::Eight);
            let mut w = enc
                .write_header()
                .map_err(|e| Error::input(format!("PNG encoding failed: {e}")))?;
            let data: Vec<u8> = self.pixels.iter().flatten().copied().collect();
            w.write_image_data(&data)
                .map_err(|e| Error::input(format!("PNG encoding failed: {e}")))?;
        }
        Ok(out)
    }

    /// Writes the image as an RGB8 PNG file.
    pub fn save_png(&self, path: &Path) -> Result<(), Error> {
        let bytes = self.to_png()?;
        std::fs::write(path, bytes)
            .map_err(|e| Error::input(format!("cannot write `{}`: {e}", path.display())))
    }

    /// Reads an 8-bit RGB or RGBA PNG file (alpha dropped; the first frame of an animated
    /// one).
    pub fn load_png(path: &Path) -> Result<RgbImage, Error> {
        let bad = |e: String| Error::input(format!("`{}`: {e}", path.display()));
        let file = std::fs::File::open(path).map_err(|e| bad(e.to_string()))?;
        let mut reader = png::Decoder::new(std::io::BufReader::new(file))
            .read_info()
            .map_err(|e| bad(e.to_string()))?;
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader
            .next_frame(&mut buf)
            .map_err(|e| bad(e.to_string()))?;
        let channels = match (info.color_type, info.bit_depth) {
            (png::ColorType::Rgb, png::BitDepth::Eight) => 3,
            (png::ColorType::Rgba, png::BitDepth::Eight) => 4,
            other => return Err(bad(format!("unsupported PNG format {other:?}"))),
        };
        let (Ok(width), Ok(height)) = (u16::try_from(info.width), u16::try_from(info.height))
        else {
            return Err(bad("image too large".into()));
        };
        let pixels = buf[..info.buffer_size()]
            .chunks_exact(channels)
            .map(|c| [c[0], c[1], c[2]])
            .collect();
        Ok(RgbImage {
            width,
            height,
            pixels,
        })
    }
}

/// Writes `frames` (all of one size) as an animated RGB8 PNG (APNG) looping forever, 25
/// frames per second; the first frame is also the still image viewers without APNG show.
pub fn save_apng(frames: &[RgbImage], path: &Path) -> Result<(), Error> {
    let fail = |e: String| Error::input(format!("cannot write `{}`: {e}", path.display()));
    let first = frames.first().ok_or_else(|| fail("no frames".into()))?;
    let count = u32::try_from(frames.len()).map_err(|_| fail("too many frames".into()))?;
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, u32::from(first.width), u32::from(first.height));
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_animated(count, 0)
            .map_err(|e| fail(e.to_string()))?;
        enc.set_frame_delay(1, 25)
            .map_err(|e| fail(e.to_string()))?;
        let mut w = enc.write_header().map_err(|e| fail(e.to_string()))?;
        for f in frames {
            if (f.width, f.height) != (first.width, first.height) {
                return Err(fail("frames of different sizes".into()));
            }
            let data: Vec<u8> = f.pixels.iter().flatten().copied().collect();
            w.write_image_data(&data).map_err(|e| fail(e.to_string()))?;
        }
        w.finish().map_err(|e| fail(e.to_string()))?;
    }
    std::fs::write(path, out).map_err(|e| fail(e.to_string()))
}
