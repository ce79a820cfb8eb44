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

/// An animated RGB8 PNG (APNG, looping forever, 25 frames per second) written a frame at a
/// time, so that a long turntable holds one frame in memory. The first frame is also the
/// still image viewers without APNG show.
pub struct Apng {
    writer: png::Writer<std::io::BufWriter<std::fs::File>>,
    size: (u16, u16),
    path: std::path::PathBuf,
}

impl Apng {
    fn fail(path: &Path, e: impl std::fmt::Display) -> Error {
        Error::input(format!("cannot write `{}`: {e}", path.display()))
    }

    /// Starts the file for `frames` frames of `width × height`.
    pub fn create(path: &Path, width: u16, height: u16, frames: u32) -> Result<Apng, Error> {
        let file = std::fs::File::create(path).map_err(|e| Self::fail(path, e))?;
        let mut enc = png::Encoder::new(
            std::io::BufWriter::new(file),
            u32::from(width),
            u32::from(height),
        );
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_animated(frames, 0)
            .map_err(|e| Self::fail(path, e))?;
        enc.set_frame_delay(1, 25)
            .map_err(|e| Self::fail(path, e))?;
        let writer = enc.write_header().map_err(|e| Self::fail(path, e))?;
        Ok(Apng {
            writer,
            size: (width, height),
            path: path.to_path_buf(),
        })
    }

    /// Adds the next frame (of the size given to [`Apng::create`]).
    pub fn add(&mut self, frame: &RgbImage) -> Result<(), Error> {
        if (frame.width, frame.height) != self.size {
            return Err(Self::fail(&self.path, "frames of different sizes"));
        }
        let data: Vec<u8> = frame.pixels.iter().flatten().copied().collect();
        self.writer
            .write_image_data(&data)
            .map_err(|e| Self::fail(&self.path, e))
    }

    /// Ends the file (an error if fewer frames were added than announced).
    pub fn finish(self) -> Result<(), Error> {
        let path = self.path.clone();
        self.writer.finish().map_err(|e| Self::fail(&path, e))
    }
}
