//! The comparison of a library image with the f64 reference, in 8 bits per channel.
//!
//! As `microshade_scenes::compare` (the same handling of near depth ties), with the squared
//! error summed too, for the PSNR.

use microshade_ref as reference;
use microshade_ref::raster as rr;
use microshade_scenes::Image;

/// Errors of one image against its reference, over the pixels both cover.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Errors {
    /// Pixels the reference covers.
    pub covered: usize,
    /// Pixels covered by one image and not the other.
    pub coverage_mismatch: usize,
    /// Largest channel difference (8-bit levels).
    pub max: u8,
    /// Mean channel difference (levels).
    pub mean: f64,
    /// Mean squared channel difference (levels²).
    pub mse: f64,
    /// Share of channels exactly equal, in [0, 1].
    pub exact: f64,
}

impl Errors {
    /// Peak signal-to-noise ratio in dB, `10·log10(255² / MSE)`; infinite when every channel
    /// is exact.
    pub fn psnr(&self) -> f64 {
        psnr(self.mse)
    }
}

/// `10·log10(255² / mse)` (infinite for 0).
pub fn psnr(mse: f64) -> f64 {
    if mse <= 0.0 {
        f64::INFINITY
    } else {
        10.0 * (255.0 * 255.0 / mse).log10()
    }
}

/// Compares `img` with `reference` pixel by pixel.
///
/// At a pixel both cover, a channel's error is its difference from the reference's visible
/// fragment; where that exceeds one level and another fragment lies within 2/65535 in depth
/// (a tie the 16-bit depth buffer may resolve the other way), the smaller difference counts.
pub fn compare(img: &Image, reference: &rr::Image) -> Errors {
    let mut e = Errors::default();
    let (mut sum, mut sq, mut exact, mut channels) = (0u64, 0u64, 0u64, 0u64);
    for py in 0..img.height {
        for px in 0..img.width {
            let i = py * img.width + px;
            let drawn = img.depth[i] != u16::MAX;
            let vis = reference.visible(px, py);
            if vis.is_some() {
                e.covered += 1;
            }
            match (drawn, vis) {
                (true, Some(v)) => {
                    let d = |col: [f64; 3]| {
                        let r = reference::to_u8(col);
                        (0..3)
                            .map(|k| img.rgb[i][k].abs_diff(r[k]))
                            .max()
                            .unwrap_or(0)
                    };
                    let mut worst = d(v.color);
                    if worst > 1 {
                        for fr in reference.pixel(px, py) {
                            if (fr.z - v.z).abs() <= 2.0 / 65535.0 && d(fr.color) < worst {
                                worst = d(fr.color);
                            }
                        }
                    }
                    let r = reference::to_u8(v.color);
                    for (&fk, &rk) in img.rgb[i].iter().zip(r.iter()) {
                        let dk = u64::from(fk.abs_diff(rk).min(worst));
                        sum += dk;
                        sq += dk * dk;
                        exact += u64::from(dk == 0);
                        channels += 1;
                    }
                    e.max = e.max.max(worst);
                }
                (false, None) => {}
                _ => e.coverage_mismatch += 1,
            }
        }
    }
    let n = channels.max(1) as f64;
    e.mean = sum as f64 / n;
    e.mse = sq as f64 / n;
    e.exact = exact as f64 / n;
    e
}

/// Pixels whose coverage (drawn or not, from the depth buffers) differs between two renders
/// of the same size.
pub fn coverage_difference(a: &[u16], b: &[u16]) -> usize {
    a.iter()
        .zip(b)
        .filter(|(x, y)| (**x == u16::MAX) != (**y == u16::MAX))
        .count()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn psnr_of_known_errors() {
        assert_eq!(psnr(0.0), f64::INFINITY);
        // One level everywhere: 20·log10(255) = 48.13 dB.
        assert!((psnr(1.0) - 48.1308).abs() < 1e-3);
        assert!((psnr(4.0) - (48.1308 - 6.0206)).abs() < 1e-3);
    }

    #[test]
    fn coverage_difference_counts_drawn_against_empty() {
        let a = [0, u16::MAX, 5, u16::MAX];
        let b = [1, 2, u16::MAX, u16::MAX];
        assert_eq!(coverage_difference(&a, &b), 2);
    }
}
