//! What a firmware needs to draw a lit mesh: `use microshade::prelude::*;`.
//!
//! The mesh, lighting, pipeline and target types, the matrix type, and the embedded-graphics
//! pixel colours the targets produce. Tools and tests name the modules instead.

pub use crate::geometry::Mesh;
pub use crate::light::{Facing, Light, LightModel, Lighting, Material};
pub use crate::math::{Rgb, Scalar, Unit, Vec3};
pub use crate::pipeline::{
    CachedVertex, Cull, DrawStats, FrontFace, Interpolation, PhongEval, Preset, RenderError,
    Renderer, Shading,
};
pub use crate::target::{DepthBuffer, DrawTargetSpans, Framebuffer, Pixel, Target};
pub use crate::transform::Mat4;
pub use embedded_graphics_core::pixelcolor::{BinaryColor, Gray8, Rgb565, Rgb888, RgbColor};
