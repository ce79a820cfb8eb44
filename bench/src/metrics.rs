//! The comparison of a library image with the f64 reference, in 8 bits per channel.
//!
//! `microshade_scenes::compare`'s figures, with the PSNR.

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

/// Compares `img` with `reference` pixel by pixel (`microshade_scenes::compare`: at a pixel
/// both cover, a channel's error is its difference from the reference's visible fragment, or
/// from a fragment within 2/65535 in depth where that is smaller).
pub fn compare(img: &Image, reference: &rr::Image) -> Errors {
    let c = microshade_scenes::compare(img, reference);
    Errors {
        covered: c.covered,
        coverage_mismatch: c.coverage_mismatch,
        max: c.max,
        mean: c.mean,
        mse: c.mse,
        exact: c.exact,
    }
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
