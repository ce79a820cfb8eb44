//! The host side of the emulator benchmark: the comparison of a frame with Mesa's image of S1
//! (`bench-fw/ref/S1_mesa_565.png`, S1.md's reference for an RGB565 renderer).

use embedded_graphics_core::pixelcolor::{IntoStorage, Rgb565};

/// Mesa's S1 image quantized to RGB565 and expanded back to 8 bits (`ref/rgb565.py`).
pub const MESA_S1_PNG: &[u8] = include_bytes!("../../ref/S1_mesa_565.png");

/// How a frame compares with a reference image, as S1.md measures it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Comparison {
    /// Pixels covered (not 0) in both images.
    pub both: u32,
    /// Of those, the pixels whose RGB565 value is the reference's.
    pub exact: u32,
    /// The largest difference of one channel, in RGB565 steps, over the pixels in both.
    pub max_steps: u8,
    /// Pixels covered in one image but not in the other.
    pub coverage_difference: u32,
}

impl Comparison {
    /// `exact / both` in hundredths of a percent (0 when nothing is covered in both).
    pub fn exact_basis_points(&self) -> u32 {
        if self.both == 0 {
            return 0;
        }
        ((u64::from(self.exact) * 10_000) / u64::from(self.both)) as u32
    }
}

/// The least agreement with Mesa that S1 (screen-linear, as the benchmark renders it) must
/// keep: a guard against regressions, a little under what it reaches. Measured on the
/// normative mesh (library f7c11e8): 88.96 % of the pixels covered in both exact, at most one
/// step, 8 pixels of coverage difference. (S1.md quotes 95.6 % for that library; this harness
/// does not reproduce it: with bench-fw's former, non-normative sphere it was 67.7 %, and
/// perspective-correct interpolation gives 89.8 %.)
pub const S1_MIN_EXACT_BASIS_POINTS: u32 = 8_850;
/// See [`S1_MIN_EXACT_BASIS_POINTS`].
pub const S1_MAX_STEPS: u8 = 1;
/// See [`S1_MIN_EXACT_BASIS_POINTS`].
pub const S1_MAX_COVERAGE_DIFFERENCE: u32 = 16;

/// A PNG expanded from RGB565 by bit replication, back to RGB565 values (the expansion is
/// inverted exactly by dropping the replicated low bits), with its width and height.
pub fn decode_565_png(bytes: &[u8]) -> Result<(Vec<u16>, u32, u32), String> {
    let mut dec = png::Decoder::new(bytes);
    dec.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    let mut reader = dec.read_info().map_err(|e| e.to_string())?;
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).map_err(|e| e.to_string())?;
    let channels = match info.color_type {
        png::ColorType::Rgb => 3,
        png::ColorType::Rgba => 4,
        c => return Err(format!("unexpected PNG colour type {c:?}")),
    };
    let px = buf[..info.buffer_size()]
        .chunks_exact(channels)
        .map(|p| (u16::from(p[0] >> 3) << 11) | (u16::from(p[1] >> 2) << 5) | u16::from(p[2] >> 3))
        .collect();
    Ok((px, info.width, info.height))
}

/// Compares `frame` (rows top to bottom) with `reference` (RGB565 values, same layout); `None`
/// if their sizes differ.
pub fn compare(frame: &[Rgb565], reference: &[u16]) -> Option<Comparison> {
    if frame.len() != reference.len() {
        return None;
    }
    let mut c = Comparison {
        both: 0,
        exact: 0,
        max_steps: 0,
        coverage_difference: 0,
    };
    for (p, &r) in frame.iter().zip(reference) {
        let v: u16 = p.into_storage();
        match (v != 0, r != 0) {
            (true, true) => {
                c.both += 1;
                c.exact += u32::from(v == r);
                let ch = |x: u16| [x >> 11, (x >> 5) & 63, x & 31];
                let (a, b) = (ch(v), ch(r));
                for k in 0..3 {
                    c.max_steps = c.max_steps.max(a[k].abs_diff(b[k]) as u8);
                }
            }
            (false, false) => {}
            _ => c.coverage_difference += 1,
        }
    }
    Some(c)
}
