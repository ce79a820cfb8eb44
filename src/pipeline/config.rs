//! What a draw call does, chosen at compile time or at run time.
//!
//! Every choice the pipeline makes per triangle or per pixel (shading mode, interpolation,
//! depth test, Phong evaluation, which lighting path) is asked of a [`Config`]. [`Dynamic`]
//! answers from fields set at run time, so one renderer can do everything, and everything is
//! linked. [`Fixed`] answers with constants: the compiler folds every question away, and a
//! firmware that draws Gouraud with directional lights links the Gouraud path and nothing else,
//! with the same pixels as [`Dynamic`] set to the same choices.
//!
//! ```
//! use microshade::pipeline::config::{DepthLess, Directional, Fixed, Gouraud, Linear};
//! // S1's configuration: Gouraud, screen-linear, depth test, directional lights only.
//! type S1 = Fixed<Gouraud, Linear, DepthLess, Directional>;
//! ```

use core::marker::PhantomData;

use super::{FlatNormal, Interpolation, PhongEval, Shading};

/// The choices of a draw call. Implemented by [`Dynamic`] and [`Fixed`].
pub trait Config: Copy {
    /// The shading mode.
    fn shading(&self) -> Shading;
    /// Attribute interpolation.
    fn interpolation(&self) -> Interpolation;
    /// Depth test (less) and depth writes.
    fn depth_test(&self) -> bool;
    /// How Phong shading evaluates the lighting.
    fn phong(&self) -> PhongEval;
    /// Whether only the directional lighting path is linked: directional lights without spot
    /// cones, an infinite viewer and Blinn's half vector (OpenGL's defaults). A renderer with
    /// such a configuration refuses any other lighting when it is made.
    fn directional_only(&self) -> bool;
    /// Whether triangles that cross the near or far plane or the guard band are clipped. If
    /// not, they are not drawn (and counted in [`DrawStats::dropped`](super::DrawStats)):
    /// for scenes known to lie inside the view volume, which then do not link the clipper.
    fn clipping(&self) -> bool {
        true
    }
    /// Lighting off: vertices carry their own colours (immediate mode's `color`).
    fn unlit(&self) -> bool {
        false
    }
    /// The normal of flat shading if fixed at compile time ([`FlatFace`]); `None`: the
    /// renderer's `flat_normal` field decides.
    fn flat_normal(&self) -> Option<FlatNormal> {
        None
    }
    /// Whether images of a side of 2¹³ subpixels or more are taken (512 pixels and more at 4
    /// subpixel bits; see [`ImageSize`]). If not, every corner the rasterizer receives lies
    /// in its 32-bit set-up's domain, and the 64-bit set-up is not linked.
    fn large_images(&self) -> bool {
        true
    }
    /// Whether the draw path above the span writers (shading set-up, the choice of walker)
    /// is linked once for every pixel format and target, reached through one indirect call
    /// per triangle, rather than once per format: for a configuration that links every mode
    /// ([`Dynamic`]), where the copies per format were most of its flash. Either way the same
    /// pixels.
    fn shares_formats(&self) -> bool {
        false
    }
}

/// Choices made at run time: the renderer's fields `shading`, `interpolation`, `depth_test`
/// and `phong` (reached through the renderer itself). Every path is linked.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Dynamic {
    /// The shading mode.
    pub shading: Shading,
    /// Attribute interpolation.
    pub interpolation: Interpolation,
    /// Depth test (less) and depth writes.
    pub depth_test: bool,
    /// How Phong shading evaluates the lighting.
    pub phong: PhongEval,
    pub(crate) unlit: bool,
}

impl Default for Dynamic {
    /// Gouraud, screen-linear, depth test on, exact Phong.
    fn default() -> Self {
        Dynamic {
            shading: Shading::Gouraud,
            interpolation: Interpolation::Linear,
            depth_test: true,
            phong: PhongEval::Exact,
            unlit: false,
        }
    }
}

impl Config for Dynamic {
    #[inline(always)]
    fn shading(&self) -> Shading {
        self.shading
    }
    #[inline(always)]
    fn interpolation(&self) -> Interpolation {
        self.interpolation
    }
    #[inline(always)]
    fn depth_test(&self) -> bool {
        self.depth_test
    }
    #[inline(always)]
    fn phong(&self) -> PhongEval {
        self.phong
    }
    #[inline(always)]
    fn directional_only(&self) -> bool {
        false
    }
    #[inline(always)]
    fn unlit(&self) -> bool {
        self.unlit
    }
    #[inline(always)]
    fn shares_formats(&self) -> bool {
        true
    }
}

/// A shading mode fixed at compile time: [`Flat`], [`FlatFace`], [`Gouraud`], [`Phong`] or
/// [`PhongQuadratic`].
pub trait Mode {
    /// The mode.
    const SHADING: Shading;
    /// The Phong evaluation (exact for the modes that are not Phong).
    const PHONG: PhongEval = PhongEval::Exact;
    /// The flat-shading normal, if the mode fixes it (see [`Config::flat_normal`]).
    const FLAT_NORMAL: Option<FlatNormal> = None;
}

/// Flat shading (one lighting evaluation per triangle).
#[derive(Clone, Copy, Debug, Default)]
pub struct Flat;
/// Flat shading with the face normal ([`FlatNormal::Face`], the renderer's default) fixed:
/// the renderer's `flat_normal` is not read, and the vertex stage neither transforms nor
/// normalizes normals (the face normal comes from the eye positions), so none of that is
/// linked. The same pixels as [`Flat`] with face normals.
#[derive(Clone, Copy, Debug, Default)]
pub struct FlatFace;
/// Gouraud shading (lighting per vertex, colours interpolated).
#[derive(Clone, Copy, Debug, Default)]
pub struct Gouraud;
/// Phong shading evaluated exactly at every pixel.
#[derive(Clone, Copy, Debug, Default)]
pub struct Phong;
/// Quadratic Phong ([`PhongEval::Quadratic`]) with a tolerance in eighths of a level (default
/// half a level, [`PhongEval::QUADRATIC`]).
#[derive(Clone, Copy, Debug, Default)]
pub struct PhongQuadratic<const TOLERANCE: u8 = 4>;

impl Mode for Flat {
    const SHADING: Shading = Shading::Flat;
}
impl Mode for FlatFace {
    const SHADING: Shading = Shading::Flat;
    const FLAT_NORMAL: Option<FlatNormal> = Some(FlatNormal::Face);
}
impl Mode for Gouraud {
    const SHADING: Shading = Shading::Gouraud;
}
impl Mode for Phong {
    const SHADING: Shading = Shading::Phong;
}
impl<const TOLERANCE: u8> Mode for PhongQuadratic<TOLERANCE> {
    const SHADING: Shading = Shading::Phong;
    const PHONG: PhongEval = PhongEval::Quadratic {
        tolerance: TOLERANCE,
    };
}

/// Interpolation fixed at compile time: [`Linear`] or [`Perspective`].
pub trait Interp {
    /// The interpolation.
    const INTERPOLATION: Interpolation;
}

/// Screen-space linear interpolation.
#[derive(Clone, Copy, Debug, Default)]
pub struct Linear;
/// Perspective-correct interpolation, exact at points at most `2^LOG2_STEP` pixels apart
/// (0..=8), closer where the interval bound requires (see [`Interpolation::Perspective`]).
#[derive(Clone, Copy, Debug, Default)]
pub struct Perspective<const LOG2_STEP: u8 = 0>;

impl Interp for Linear {
    const INTERPOLATION: Interpolation = Interpolation::Linear;
}
impl<const LOG2_STEP: u8> Interp for Perspective<LOG2_STEP> {
    const INTERPOLATION: Interpolation = Interpolation::Perspective {
        log2_step: LOG2_STEP,
    };
}

/// The depth test fixed at compile time: [`DepthLess`] or [`NoDepth`].
pub trait Depth {
    /// Whether fragments are depth tested (less) and their depth written.
    const TEST: bool;
}

/// Depth test "less", with depth writes.
#[derive(Clone, Copy, Debug, Default)]
pub struct DepthLess;
/// No depth test and no depth writes (the depth buffer is neither read nor written).
#[derive(Clone, Copy, Debug, Default)]
pub struct NoDepth;

impl Depth for DepthLess {
    const TEST: bool = true;
}
impl Depth for NoDepth {
    const TEST: bool = false;
}

/// The lighting path fixed at compile time: [`AnyLights`] or [`Directional`].
pub trait Lights {
    /// Whether only the directional path is linked (see [`Config::directional_only`]).
    const DIRECTIONAL_ONLY: bool;
}

/// Any lighting the light model allows.
#[derive(Clone, Copy, Debug, Default)]
pub struct AnyLights;
/// Directional lights without spot cones, an infinite viewer and Blinn's half vector only.
#[derive(Clone, Copy, Debug, Default)]
pub struct Directional;

impl Lights for AnyLights {
    const DIRECTIONAL_ONLY: bool = false;
}
impl Lights for Directional {
    const DIRECTIONAL_ONLY: bool = true;
}

/// Clipping fixed at compile time: [`Clipped`] or [`NoClip`].
pub trait Clip {
    /// Whether triangles are clipped (see [`Config::clipping`]).
    const CLIPPING: bool;
}

/// Triangles crossing the near or far plane or the guard band are clipped.
#[derive(Clone, Copy, Debug, Default)]
pub struct Clipped;
/// Triangles that would need clipping are not drawn: for scenes that stay inside the view
/// volume and the guard band, which then do not link the clipper. For images below 2¹³
/// subpixels a side (see [`Small`]) the band reaches as far as the 32-bit set-up allows (one
/// image width beyond each side of the screen at 240 pixels and 4 subpixel bits, none at 480),
/// for larger ones it is about 2¹⁵ subpixels wide.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoClip;

impl Clip for Clipped {
    const CLIPPING: bool = true;
}
impl Clip for NoClip {
    const CLIPPING: bool = false;
}

/// The image sizes fixed at compile time: [`Small`] or [`Large`].
pub trait ImageSize {
    /// Whether large images are taken (see [`Config::large_images`]).
    const LARGE: bool;
}

/// Images whose larger side, in subpixels, is below 2¹³ (8 190 at most): up to 511 pixels
/// at 4 subpixel bits, 1 023 at 3, 2 047 at 2, 4 095 at 1. The guard band then keeps every
/// corner within the rasterizer's 32-bit set-up, and the 64-bit one is not linked (2.6 KB
/// of the Gouraud firmware on the M0). [`Renderer::with_config`](super::Renderer::with_config)
/// takes the most subpixel bits, up to 4, for which the image fits (fewer than
/// [`Dynamic`]'s for sides from 512 pixels: set the same bits for the same pixels), and
/// refuses larger images ([`RenderError::Viewport`](super::RenderError)), as
/// [`Renderer::set_viewport`](super::Renderer::set_viewport) refuses bits beyond them.
#[derive(Clone, Copy, Debug, Default)]
pub struct Small;
/// Every image size the renderer takes (up to 16 384 pixels a side), the 64-bit set-up linked.
#[derive(Clone, Copy, Debug, Default)]
pub struct Large;

impl ImageSize for Small {
    const LARGE: bool = false;
}
impl ImageSize for Large {
    const LARGE: bool = true;
}

/// Choices fixed at compile time: shading mode `M`, interpolation `I`, depth test `D`,
/// lighting path `Lt`, clipping `Cl`, image sizes `Sz`. A zero-sized value.
pub struct Fixed<M, I = Linear, D = DepthLess, Lt = AnyLights, Cl = Clipped, Sz = Small>(
    PhantomData<(M, I, D, Lt, Cl, Sz)>,
);

impl<M, I, D, Lt, Cl, Sz> Fixed<M, I, D, Lt, Cl, Sz> {
    /// The configuration.
    pub const NEW: Self = Fixed(PhantomData);
}

impl<M, I, D, Lt, Cl, Sz> Default for Fixed<M, I, D, Lt, Cl, Sz> {
    fn default() -> Self {
        Self::NEW
    }
}

impl<M, I, D, Lt, Cl, Sz> Clone for Fixed<M, I, D, Lt, Cl, Sz> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<M, I, D, Lt, Cl, Sz> Copy for Fixed<M, I, D, Lt, Cl, Sz> {}

impl<M, I, D, Lt, Cl, Sz> core::fmt::Debug for Fixed<M, I, D, Lt, Cl, Sz> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str("Fixed")
    }
}

impl<M: Mode, I: Interp, D: Depth, Lt: Lights, Cl: Clip, Sz: ImageSize> Config
    for Fixed<M, I, D, Lt, Cl, Sz>
{
    #[inline(always)]
    fn shading(&self) -> Shading {
        M::SHADING
    }
    #[inline(always)]
    fn interpolation(&self) -> Interpolation {
        I::INTERPOLATION
    }
    #[inline(always)]
    fn depth_test(&self) -> bool {
        D::TEST
    }
    #[inline(always)]
    fn phong(&self) -> PhongEval {
        M::PHONG
    }
    #[inline(always)]
    fn directional_only(&self) -> bool {
        Lt::DIRECTIONAL_ONLY
    }
    #[inline(always)]
    fn clipping(&self) -> bool {
        Cl::CLIPPING
    }
    #[inline(always)]
    fn flat_normal(&self) -> Option<FlatNormal> {
        M::FLAT_NORMAL
    }
    #[inline(always)]
    fn large_images(&self) -> bool {
        Sz::LARGE
    }
}
