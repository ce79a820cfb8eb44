//! Scene files: TOML whose keys map one-to-one to OpenGL 1.x fixed-function state.
//!
//! Omitted keys take OpenGL's initial values (see the crate's README for the table). Every
//! value is checked while it is read, so an error names its key path (`light[1].spot_cutoff`)
//! and its line. Parsing does no file I/O apart from reading the scene file itself: an OBJ
//! mesh is read when the mesh is built ([`crate::meshdata::build`]).

use serde::de::Error as _;
use serde::{Deserialize, Deserializer};
use std::path::{Path, PathBuf};

use microshade::math::Vec3;

mod text;

use text::{line_col, locate, read_text, triangle_offsets, value_span};
pub use text::{SceneError, MAX_SCENE_BYTES};

/// Most lights a scene may have (GL_LIGHT0 … GL_LIGHT7).
pub const MAX_LIGHTS: usize = 8;
/// Largest image side: the pipeline needs `side · 2⁴ ≤ 2¹⁵` with its 4 subpixel bits.
pub const MAX_SIDE: u16 = 2048;

/// A whole scene file.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// `[image]`: size, clear colour, depth test.
    #[serde(default)]
    pub image: ImageSpec,
    /// `[camera]`: projection and viewing transform.
    #[serde(default)]
    pub camera: Camera,
    /// `[light_model]`: `glLightModel` and the library's model options.
    #[serde(default)]
    pub light_model: LightModelSpec,
    /// `shade_model`: `glShadeModel` (plus Phong shading).
    #[serde(default)]
    pub shade_model: ShadeModel,
    /// `cull_face`: `glEnable(GL_CULL_FACE)` + `glCullFace`.
    #[serde(default)]
    pub cull_face: CullFace,
    /// `front_face`: `glFrontFace`.
    #[serde(default)]
    pub front_face: FrontFace,
    /// `interpolation`: `GL_PERSPECTIVE_CORRECTION_HINT`.
    #[serde(default)]
    pub interpolation: InterpolationMode,
    /// `perspective_step`: with perspective-correct interpolation, exact every
    /// `2^perspective_step` pixels (0..=8).
    #[serde(default, deserialize_with = "de::perspective_step")]
    pub perspective_step: u8,
    /// `[[light]]`: GL_LIGHT0 … GL_LIGHT7 in order (each table enables one light).
    #[serde(default, rename = "light", deserialize_with = "de::lights")]
    pub lights: Vec<LightSpec>,
    /// `[material]`: `glMaterial` (front and back).
    #[serde(default)]
    pub material: MaterialSpec,
    /// `[[transform]]`: model transforms after the view matrix, in order.
    #[serde(default, rename = "transform")]
    pub transforms: Vec<Transform>,
    /// `[mesh]`: what is drawn.
    pub mesh: MeshSpec,
    /// The directory relative mesh paths are resolved against (the scene file's).
    #[serde(skip)]
    pub base_dir: PathBuf,
}

/// `[image]`.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ImageSpec {
    /// Width in pixels, 1..=2048 (default 240).
    #[serde(deserialize_with = "de::side")]
    pub width: u16,
    /// Height in pixels, 1..=2048 (default 240).
    #[serde(deserialize_with = "de::side")]
    pub height: u16,
    /// `glClearColor` (RGB, default black).
    #[serde(deserialize_with = "de::colour")]
    pub clear: [f32; 3],
    /// `glEnable(GL_DEPTH_TEST)` (default on).
    pub depth: bool,
}

impl Default for ImageSpec {
    fn default() -> Self {
        ImageSpec {
            width: 240,
            height: 240,
            clear: [0.0; 3],
            depth: true,
        }
    }
}

/// `[camera]`: a projection (identity if none) and an optional `gluLookAt`.
#[derive(Clone, Debug, PartialEq, Default, Deserialize)]
#[serde(try_from = "RawCamera")]
pub struct Camera {
    /// The projection matrix.
    pub projection: Projection,
    /// The viewing transform, first on the model-view stack.
    pub look_at: Option<LookAt>,
}

/// The projection matrix.
#[derive(Clone, Debug, PartialEq, Default)]
pub enum Projection {
    /// No projection call: the identity (OpenGL's initial matrix).
    #[default]
    Identity,
    /// `gluPerspective`.
    Perspective(Perspective),
    /// `glFrustum`.
    Frustum(Planes),
    /// `glOrtho`.
    Ortho(Planes),
}

/// `gluPerspective(fovy, aspect, near, far)`.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, try_from = "RawPerspective")]
pub struct Perspective {
    /// Vertical field of view in degrees, in (0, 180).
    pub fovy: f32,
    /// Width / height; `None` takes the image's.
    pub aspect: Option<f32>,
    /// Near distance, > 0.
    pub near: f32,
    /// Far distance, > near.
    pub far: f32,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPerspective {
    fovy: f32,
    aspect: Option<f32>,
    near: f32,
    far: f32,
}

impl TryFrom<RawPerspective> for Perspective {
    type Error = String;
    fn try_from(r: RawPerspective) -> Result<Self, String> {
        if !(r.fovy > 0.0 && r.fovy < 180.0) {
            return Err(format!("fovy must be in (0, 180) degrees, got {}", r.fovy));
        }
        if let Some(a) = r.aspect {
            if !(a > 0.0 && a.is_finite()) {
                return Err(format!("aspect must be positive, got {a}"));
            }
        }
        depth_range(r.near, r.far, true)?;
        Ok(Perspective {
            fovy: r.fovy,
            aspect: r.aspect,
            near: r.near,
            far: r.far,
        })
    }
}

/// The six planes of `glFrustum` or `glOrtho`.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Planes {
    /// Left.
    pub left: f32,
    /// Right.
    pub right: f32,
    /// Bottom.
    pub bottom: f32,
    /// Top.
    pub top: f32,
    /// Near.
    pub near: f32,
    /// Far.
    pub far: f32,
}

fn depth_range(near: f32, far: f32, perspective: bool) -> Result<(), String> {
    if !near.is_finite() || !far.is_finite() {
        return Err("near and far must be finite".into());
    }
    if perspective && !(near > 0.0 && far > near) {
        return Err(format!(
            "a perspective projection needs 0 < near < far, got near = {near}, far = {far}"
        ));
    }
    if !perspective && near == far {
        return Err(format!("near and far must differ, both are {near}"));
    }
    Ok(())
}

impl Planes {
    fn check(&self, perspective: bool) -> Result<(), String> {
        let all = [self.left, self.right, self.bottom, self.top];
        if all.iter().any(|v| !v.is_finite()) {
            return Err("left, right, bottom and top must be finite".into());
        }
        if self.left == self.right || self.bottom == self.top {
            return Err("left and right, and bottom and top, must differ".into());
        }
        depth_range(self.near, self.far, perspective)
    }
}

/// `gluLookAt(eye, center, up)`.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, try_from = "RawLookAt")]
pub struct LookAt {
    /// The eye position.
    pub eye: [f32; 3],
    /// The point looked at.
    pub center: [f32; 3],
    /// The up direction (default `[0, 1, 0]`).
    pub up: [f32; 3],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLookAt {
    eye: [f32; 3],
    center: [f32; 3],
    #[serde(default = "y_up")]
    up: [f32; 3],
}

fn y_up() -> [f32; 3] {
    [0.0, 1.0, 0.0]
}

impl TryFrom<RawLookAt> for LookAt {
    type Error = String;
    fn try_from(r: RawLookAt) -> Result<Self, String> {
        for v in [r.eye, r.center, r.up] {
            check_vector(v)?;
        }
        let f = [0, 1, 2].map(|k| r.center[k] - r.eye[k]);
        if f == [0.0; 3] {
            return Err("eye and center must differ".into());
        }
        let c = [
            f[1] * r.up[2] - f[2] * r.up[1],
            f[2] * r.up[0] - f[0] * r.up[2],
            f[0] * r.up[1] - f[1] * r.up[0],
        ];
        if c == [0.0; 3] {
            return Err("up must not be zero or parallel to the view direction".into());
        }
        Ok(LookAt {
            eye: r.eye,
            center: r.center,
            up: r.up,
        })
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCamera {
    perspective: Option<Perspective>,
    frustum: Option<Planes>,
    ortho: Option<Planes>,
    look_at: Option<LookAt>,
}

impl TryFrom<RawCamera> for Camera {
    type Error = String;
    fn try_from(r: RawCamera) -> Result<Self, String> {
        let given = [
            r.perspective.is_some(),
            r.frustum.is_some(),
            r.ortho.is_some(),
        ];
        if given.iter().filter(|&&g| g).count() > 1 {
            return Err(
                "[camera] takes at most one of `perspective`, `frustum` and `ortho`".into(),
            );
        }
        let projection = if let Some(p) = r.perspective {
            Projection::Perspective(p)
        } else if let Some(p) = r.frustum {
            p.check(true).map_err(|e| format!("frustum: {e}"))?;
            Projection::Frustum(p)
        } else if let Some(p) = r.ortho {
            p.check(false).map_err(|e| format!("ortho: {e}"))?;
            Projection::Ortho(p)
        } else {
            Projection::Identity
        };
        Ok(Camera {
            projection,
            look_at: r.look_at,
        })
    }
}

/// `[light_model]`.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LightModelSpec {
    /// `GL_LIGHT_MODEL_AMBIENT` (default 0.2 grey).
    #[serde(deserialize_with = "de::colour")]
    pub ambient: [f32; 3],
    /// `GL_LIGHT_MODEL_LOCAL_VIEWER` (default false).
    pub local_viewer: bool,
    /// `GL_LIGHT_MODEL_TWO_SIDE` (default false).
    pub two_side: bool,
    /// Specular cosine: `half_vector` (OpenGL, default) or `reflection` (classical Phong).
    pub specular: SpecularForm,
    /// `unclamped` (OpenGL, default) or `clamped` to 1 (classical).
    pub attenuation: AttenuationForm,
    /// Spot cones on directional lights too (OpenGL does; default true).
    pub spot_on_directional: bool,
}

impl Default for LightModelSpec {
    fn default() -> Self {
        LightModelSpec {
            ambient: [0.2; 3],
            local_viewer: false,
            two_side: false,
            specular: SpecularForm::HalfVector,
            attenuation: AttenuationForm::Unclamped,
            spot_on_directional: true,
        }
    }
}

/// How the specular cosine is formed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SpecularForm {
    /// Blinn's `N·H` (OpenGL).
    #[default]
    HalfVector,
    /// Phong's `R·V`.
    Reflection,
}

/// Whether the attenuation factor is clamped to 1.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AttenuationForm {
    /// OpenGL: not clamped.
    #[default]
    Unclamped,
    /// Classical: clamped to 1.
    Clamped,
}

/// `glShadeModel`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ShadeModel {
    /// `GL_SMOOTH` (Gouraud).
    #[default]
    Smooth,
    /// `GL_FLAT` (the provoking vertex's normal).
    Flat,
    /// Per-pixel lighting (an extension).
    Phong,
}

/// `glCullFace` (`none` = `glDisable(GL_CULL_FACE)`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CullFace {
    /// No culling (OpenGL's initial state).
    #[default]
    None,
    /// `GL_BACK`.
    Back,
    /// `GL_FRONT`.
    Front,
    /// `GL_FRONT_AND_BACK`: no triangle is drawn (the image is still cleared).
    FrontAndBack,
}

/// `glFrontFace`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FrontFace {
    /// `GL_CCW`.
    #[default]
    Ccw,
    /// `GL_CW`.
    Cw,
}

/// `GL_PERSPECTIVE_CORRECTION_HINT`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InterpolationMode {
    /// Screen-linear (`GL_FASTEST`; the library's initial state).
    #[default]
    Linear,
    /// Perspective-correct (`GL_NICEST`).
    Perspective,
}

/// One `[[light]]` table, with every default filled in.
#[derive(Clone, Debug, PartialEq)]
pub struct LightSpec {
    /// `GL_POSITION` `[x, y, z, w]`: `w = 0` directional (towards the light), else the point
    /// `(x, y, z)/w`. World space: transformed by the view matrix.
    pub position: [f32; 4],
    /// `GL_AMBIENT`.
    pub ambient: [f32; 3],
    /// `GL_DIFFUSE`.
    pub diffuse: [f32; 3],
    /// `GL_SPECULAR`.
    pub specular: [f32; 3],
    /// `GL_CONSTANT_ATTENUATION`.
    pub constant_attenuation: f32,
    /// `GL_LINEAR_ATTENUATION`.
    pub linear_attenuation: f32,
    /// `GL_QUADRATIC_ATTENUATION`.
    pub quadratic_attenuation: f32,
    /// `GL_SPOT_DIRECTION` (world space).
    pub spot_direction: [f32; 3],
    /// `GL_SPOT_EXPONENT`, 0..=128.
    pub spot_exponent: u8,
    /// `GL_SPOT_CUTOFF` in degrees: 180 (no spot) or 0..=90.
    pub spot_cutoff: f32,
}

impl LightSpec {
    /// OpenGL's initial values for light `index`: light 0 has white diffuse and specular
    /// colours, the others black.
    pub fn gl_default(index: usize) -> Self {
        let c = if index == 0 { [1.0; 3] } else { [0.0; 3] };
        LightSpec {
            position: [0.0, 0.0, 1.0, 0.0],
            ambient: [0.0; 3],
            diffuse: c,
            specular: c,
            constant_attenuation: 1.0,
            linear_attenuation: 0.0,
            quadratic_attenuation: 0.0,
            spot_direction: [0.0, 0.0, -1.0],
            spot_exponent: 0,
            spot_cutoff: 180.0,
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLight {
    #[serde(default, deserialize_with = "de::opt_position")]
    position: Option<[f32; 4]>,
    #[serde(default, deserialize_with = "de::opt_colour")]
    ambient: Option<[f32; 3]>,
    #[serde(default, deserialize_with = "de::opt_colour")]
    diffuse: Option<[f32; 3]>,
    #[serde(default, deserialize_with = "de::opt_colour")]
    specular: Option<[f32; 3]>,
    #[serde(default, deserialize_with = "de::opt_coefficient")]
    constant_attenuation: Option<f32>,
    #[serde(default, deserialize_with = "de::opt_coefficient")]
    linear_attenuation: Option<f32>,
    #[serde(default, deserialize_with = "de::opt_coefficient")]
    quadratic_attenuation: Option<f32>,
    #[serde(default, deserialize_with = "de::opt_vector")]
    spot_direction: Option<[f32; 3]>,
    #[serde(default, deserialize_with = "de::opt_exponent")]
    spot_exponent: Option<u8>,
    #[serde(default, deserialize_with = "de::opt_cutoff")]
    spot_cutoff: Option<f32>,
}

impl RawLight {
    fn resolve(self, index: usize) -> LightSpec {
        let d = LightSpec::gl_default(index);
        LightSpec {
            position: self.position.unwrap_or(d.position),
            ambient: self.ambient.unwrap_or(d.ambient),
            diffuse: self.diffuse.unwrap_or(d.diffuse),
            specular: self.specular.unwrap_or(d.specular),
            constant_attenuation: self.constant_attenuation.unwrap_or(d.constant_attenuation),
            linear_attenuation: self.linear_attenuation.unwrap_or(d.linear_attenuation),
            quadratic_attenuation: self
                .quadratic_attenuation
                .unwrap_or(d.quadratic_attenuation),
            spot_direction: self.spot_direction.unwrap_or(d.spot_direction),
            spot_exponent: self.spot_exponent.unwrap_or(d.spot_exponent),
            spot_cutoff: self.spot_cutoff.unwrap_or(d.spot_cutoff),
        }
    }
}

/// `[material]` (`glMaterial` for GL_FRONT_AND_BACK).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MaterialSpec {
    /// `GL_AMBIENT` (default 0.2 grey).
    #[serde(deserialize_with = "de::colour")]
    pub ambient: [f32; 3],
    /// `GL_DIFFUSE` (default 0.8 grey).
    #[serde(deserialize_with = "de::colour")]
    pub diffuse: [f32; 3],
    /// `GL_SPECULAR` (default black).
    #[serde(deserialize_with = "de::colour")]
    pub specular: [f32; 3],
    /// `GL_EMISSION` (default black).
    #[serde(deserialize_with = "de::colour")]
    pub emission: [f32; 3],
    /// `GL_SHININESS`, an integer 0..=128 (default 0).
    #[serde(deserialize_with = "de::exponent")]
    pub shininess: u8,
}

impl Default for MaterialSpec {
    fn default() -> Self {
        MaterialSpec {
            ambient: [0.2; 3],
            diffuse: [0.8; 3],
            specular: [0.0; 3],
            emission: [0.0; 3],
            shininess: 0,
        }
    }
}

/// One `[[transform]]` table: `glTranslatef`, `glRotatef` or `glScalef`.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(try_from = "RawTransform")]
pub enum Transform {
    /// `translate = [x, y, z]`.
    Translate([f32; 3]),
    /// `rotate = [degrees, x, y, z]`.
    Rotate([f32; 4]),
    /// `scale = [x, y, z]`.
    Scale([f32; 3]),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTransform {
    #[serde(default, deserialize_with = "de::opt_vector")]
    translate: Option<[f32; 3]>,
    rotate: Option<[f32; 4]>,
    #[serde(default, deserialize_with = "de::opt_vector")]
    scale: Option<[f32; 3]>,
}

impl TryFrom<RawTransform> for Transform {
    type Error = String;
    fn try_from(r: RawTransform) -> Result<Self, String> {
        let names: Vec<&str> = [
            ("translate", r.translate.is_some()),
            ("rotate", r.rotate.is_some()),
            ("scale", r.scale.is_some()),
        ]
        .iter()
        .filter(|(_, given)| *given)
        .map(|(n, _)| *n)
        .collect();
        if names.len() != 1 {
            let found = if names.is_empty() {
                "none".to_string()
            } else {
                names
                    .iter()
                    .map(|n| format!("`{n}`"))
                    .collect::<Vec<_>>()
                    .join(" and ")
            };
            return Err(format!(
                "a [[transform]] table takes exactly one of `translate`, `rotate` and `scale` \
                 (one table per operation); this one has {found}"
            ));
        }
        if let Some(v) = r.translate {
            return Ok(Transform::Translate(v));
        }
        if let Some(v) = r.scale {
            return Ok(Transform::Scale(v));
        }
        let v = r.rotate.unwrap_or_default();
        if v.iter().any(|c| !c.is_finite()) {
            return Err("rotate: values must be finite".into());
        }
        if v[1..] == [0.0; 3] {
            return Err("rotate: the axis [x, y, z] must not be zero".into());
        }
        Ok(Transform::Rotate(v))
    }
}

/// How face normals are weighted in a vertex normal.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WeightingSpec {
    /// Every face once.
    Unit,
    /// By face area.
    Area,
    /// By the face's angle at the vertex (default).
    #[default]
    Angle,
}

impl WeightingSpec {
    /// The library's value.
    pub fn to_lib(self) -> microshade::geometry::normals::Weighting {
        use microshade::geometry::normals::Weighting;
        match self {
            WeightingSpec::Unit => Weighting::Unit,
            WeightingSpec::Area => Weighting::Area,
            WeightingSpec::Angle => Weighting::Angle,
        }
    }

    /// The key's spelling.
    pub fn name(self) -> &'static str {
        match self {
            WeightingSpec::Unit => "unit",
            WeightingSpec::Area => "area",
            WeightingSpec::Angle => "angle",
        }
    }
}

/// `[mesh]`, resolved: the source, and the crease angle normals are computed with.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(try_from = "RawMesh")]
pub struct MeshSpec {
    /// Where the geometry comes from.
    pub source: MeshSource,
    /// Crease angle in degrees for [`crease_normals`](microshade::geometry::normals); `None`
    /// keeps a shape's own analytic normals, and for an OBJ file means "not given" (the
    /// file's normals, or 180).
    pub crease: Option<f32>,
    /// Face weighting for the crease normals.
    pub weighting: WeightingSpec,
}

/// Where a mesh comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum MeshSource {
    /// An OBJ file (relative to the scene file's directory).
    Obj {
        /// The path as written.
        path: PathBuf,
        /// Centre and scale into `[-1, 1]³`.
        normalize: bool,
        /// Where the normals come from.
        normals: ObjNormals,
    },
    /// A procedural shape of the library.
    Shape(Shape),
    /// Inline triangles, 9 coordinates each.
    Triangles {
        /// The triangles.
        triangles: Vec<[f32; 9]>,
        /// The 1-based line of each triangle in the scene file (filled in by
        /// [`Scene::parse`]; empty for a scene built otherwise).
        lines: Vec<usize>,
        /// Centre and scale into `[-1, 1]³`.
        normalize: bool,
    },
}

/// `normals` for an OBJ mesh.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ObjNormals {
    /// Not given: the file's `vn` normals if every face corner has one and no `crease` is
    /// given, else crease normals.
    #[default]
    Auto,
    /// The file's `vn` normals (an error if a corner has none).
    File,
    /// Crease-angle normals from the library (`crease`, default 180).
    Crease,
}

/// A procedural shape with its parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    /// `uv_sphere(radius, segments, rings)`.
    UvSphere {
        /// Radius (default 1).
        radius: f32,
        /// Segments around y (default 32).
        segments: u16,
        /// Rings from pole to pole (default 16).
        rings: u16,
    },
    /// `icosphere(radius, subdivisions)`.
    Icosphere {
        /// Radius (default 1).
        radius: f32,
        /// Subdivisions 0..=5 (default 3).
        subdivisions: u8,
    },
    /// `torus(major, minor, segments, sides)`.
    Torus {
        /// Radius of the tube's centre circle (default 0.7).
        major: f32,
        /// Tube radius (default 0.3).
        minor: f32,
        /// Segments around y (default 48).
        segments: u16,
        /// Sides around the tube (default 24).
        sides: u16,
    },
    /// `cube(half)`.
    Cube {
        /// Half the edge length (default 1).
        half: f32,
    },
    /// `cylinder(radius, height, segments)`.
    Cylinder {
        /// Radius (default 1).
        radius: f32,
        /// Height along y (default 2).
        height: f32,
        /// Segments around y (default 32).
        segments: u16,
    },
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
enum ShapeKind {
    UvSphere,
    Icosphere,
    Torus,
    Cube,
    Cylinder,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMesh {
    obj: Option<PathBuf>,
    shape: Option<ShapeKind>,
    triangles: Option<Vec<InlineTriangle>>,
    normals: Option<ObjNormals>,
    crease: Option<f32>,
    weighting: Option<WeightingSpec>,
    normalize: Option<bool>,
    radius: Option<f32>,
    segments: Option<u16>,
    rings: Option<u16>,
    subdivisions: Option<u8>,
    major: Option<f32>,
    minor: Option<f32>,
    sides: Option<u16>,
    half: Option<f32>,
    height: Option<f32>,
}

impl RawMesh {
    /// The shape parameters given.
    fn params(&self) -> Vec<&'static str> {
        [
            ("radius", self.radius.is_some()),
            ("segments", self.segments.is_some()),
            ("rings", self.rings.is_some()),
            ("subdivisions", self.subdivisions.is_some()),
            ("major", self.major.is_some()),
            ("minor", self.minor.is_some()),
            ("sides", self.sides.is_some()),
            ("half", self.half.is_some()),
            ("height", self.height.is_some()),
        ]
        .into_iter()
        .filter(|(_, given)| *given)
        .map(|(name, _)| name)
        .collect()
    }
}

impl TryFrom<RawMesh> for MeshSpec {
    type Error = String;
    fn try_from(r: RawMesh) -> Result<Self, String> {
        let sources = [r.obj.is_some(), r.shape.is_some(), r.triangles.is_some()];
        if sources.iter().filter(|&&s| s).count() != 1 {
            return Err(
                "[mesh] takes exactly one of `obj = \"path\"`, `shape = \"…\"` and \
                 `triangles = [[x, y, z, x, y, z, x, y, z], …]`"
                    .into(),
            );
        }
        if let Some(c) = r.crease {
            if !(0.0..=180.0).contains(&c) {
                return Err(format!("crease must be in 0..=180 degrees, got {c}"));
            }
        }
        let given = r.params();
        let weighting = r.weighting.unwrap_or_default();
        if r.normals.is_some() && r.obj.is_none() {
            return Err("`normals` applies to `obj` meshes only".into());
        }
        let normals = r.normals.unwrap_or_default();
        if normals == ObjNormals::File && (r.crease.is_some() || r.weighting.is_some()) {
            return Err(
                "`normals = \"file\"` takes the file's normals: `crease` and `weighting` \
                 need `normals = \"crease\"`"
                    .into(),
            );
        }
        let Some(kind) = r.shape else {
            if let Some(p) = given.first() {
                return Err(format!(
                    "`{p}` is a shape parameter: it needs `shape = \"…\"`"
                ));
            }
            let normalize = r.normalize.unwrap_or(false);
            let source = if let Some(path) = r.obj {
                MeshSource::Obj {
                    path,
                    normalize,
                    normals,
                }
            } else {
                let triangles = r.triangles.unwrap_or_default();
                if triangles.is_empty() {
                    return Err("`triangles` is empty".into());
                }
                // Lines are known only with the text: `Scene::parse` fills them in.
                MeshSource::Triangles {
                    triangles: triangles.into_iter().map(|t| t.0).collect(),
                    lines: Vec::new(),
                    normalize,
                }
            };
            // An OBJ file's own normals, when they are taken, have no crease angle.
            let crease = match source {
                MeshSource::Obj { .. } => r.crease,
                _ => Some(r.crease.unwrap_or(0.0)),
            };
            return Ok(MeshSpec {
                source,
                crease,
                weighting,
            });
        };
        if r.normalize.is_some() {
            return Err("`normalize` applies to `obj` and `triangles` meshes, not shapes".into());
        }
        if r.weighting.is_some() && r.crease.is_none() {
            return Err(
                "`weighting` needs `crease` for a shape (without it the shape keeps its own \
                 normals)"
                    .into(),
            );
        }
        let (name, allowed): (&str, &[&str]) = match kind {
            ShapeKind::UvSphere => ("uv_sphere", &["radius", "segments", "rings"]),
            ShapeKind::Icosphere => ("icosphere", &["radius", "subdivisions"]),
            ShapeKind::Torus => ("torus", &["major", "minor", "segments", "sides"]),
            ShapeKind::Cube => ("cube", &["half"]),
            ShapeKind::Cylinder => ("cylinder", &["radius", "height", "segments"]),
        };
        if let Some(p) = given.iter().find(|p| !allowed.contains(p)) {
            return Err(format!(
                "`{p}` does not apply to shape \"{name}\" (it takes {})",
                allowed
                    .iter()
                    .map(|a| format!("`{a}`"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
        }
        let shape = match kind {
            ShapeKind::UvSphere => Shape::UvSphere {
                radius: r.radius.unwrap_or(1.0),
                segments: r.segments.unwrap_or(32),
                rings: r.rings.unwrap_or(16),
            },
            ShapeKind::Icosphere => Shape::Icosphere {
                radius: r.radius.unwrap_or(1.0),
                subdivisions: r.subdivisions.unwrap_or(3),
            },
            ShapeKind::Torus => Shape::Torus {
                major: r.major.unwrap_or(0.7),
                minor: r.minor.unwrap_or(0.3),
                segments: r.segments.unwrap_or(48),
                sides: r.sides.unwrap_or(24),
            },
            ShapeKind::Cube => Shape::Cube {
                half: r.half.unwrap_or(1.0),
            },
            ShapeKind::Cylinder => Shape::Cylinder {
                radius: r.radius.unwrap_or(1.0),
                height: r.height.unwrap_or(2.0),
                segments: r.segments.unwrap_or(32),
            },
        };
        crate::meshdata::check_shape(&shape)?;
        Ok(MeshSpec {
            source: MeshSource::Shape(shape),
            crease: r.crease,
            weighting,
        })
    }
}

/// One inline triangle, checked while it is read so that an error has its line.
#[derive(Clone, Debug, PartialEq)]
struct InlineTriangle([f32; 9]);

impl<'de> Deserialize<'de> for InlineTriangle {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let t = <[f32; 9]>::deserialize(d)?;
        for k in 0..3 {
            check_vector([t[3 * k], t[3 * k + 1], t[3 * k + 2]])
                .map_err(|e| D::Error::custom(format!("corner {k}: {e}")))?;
        }
        Ok(InlineTriangle(t))
    }
}

/// A vector the library can hold: finite, within ±32768.
fn check_vector(v: [f32; 3]) -> Result<[f32; 3], String> {
    Vec3::from_f32(v[0], v[1], v[2])
        .map(|_| v)
        .map_err(|_| format!("{v:?} is not finite or lies outside ±32768"))
}

/// Deserializers that check ranges while reading, so errors carry the key and line.
mod de {
    use super::*;

    fn colour_value(c: [f32; 3]) -> Result<[f32; 3], String> {
        for v in c {
            if !(0.0..=1.0).contains(&v) {
                return Err(format!(
                    "colour channels must be in [0, 1] (the library clamps them), got {v}"
                ));
            }
        }
        Ok(c)
    }

    pub fn colour<'de, D: Deserializer<'de>>(d: D) -> Result<[f32; 3], D::Error> {
        colour_value(<[f32; 3]>::deserialize(d)?).map_err(D::Error::custom)
    }

    pub fn opt_colour<'de, D: Deserializer<'de>>(d: D) -> Result<Option<[f32; 3]>, D::Error> {
        colour(d).map(Some)
    }

    fn exponent_value(v: i64) -> Result<u8, String> {
        u8::try_from(v)
            .ok()
            .filter(|&e| e <= 128)
            .ok_or_else(|| format!("expected an integer in 0..=128, got {v}"))
    }

    pub fn exponent<'de, D: Deserializer<'de>>(d: D) -> Result<u8, D::Error> {
        exponent_value(i64::deserialize(d)?).map_err(D::Error::custom)
    }

    pub fn opt_exponent<'de, D: Deserializer<'de>>(d: D) -> Result<Option<u8>, D::Error> {
        exponent(d).map(Some)
    }

    pub fn opt_coefficient<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f32>, D::Error> {
        let v = f32::deserialize(d)?;
        if !(0.0..65536.0).contains(&v) {
            return Err(D::Error::custom(format!(
                "an attenuation coefficient must be in [0, 65536), got {v}"
            )));
        }
        Ok(Some(v))
    }

    pub fn opt_cutoff<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f32>, D::Error> {
        let v = f32::deserialize(d)?;
        if v != 180.0 && !(0.0..=90.0).contains(&v) {
            return Err(D::Error::custom(format!(
                "spot_cutoff must be 180 (no spot) or in 0..=90 degrees, got {v}"
            )));
        }
        Ok(Some(v))
    }

    pub fn opt_vector<'de, D: Deserializer<'de>>(d: D) -> Result<Option<[f32; 3]>, D::Error> {
        check_vector(<[f32; 3]>::deserialize(d)?)
            .map(Some)
            .map_err(D::Error::custom)
    }

    pub fn opt_position<'de, D: Deserializer<'de>>(d: D) -> Result<Option<[f32; 4]>, D::Error> {
        let p = <[f32; 4]>::deserialize(d)?;
        if !p[3].is_finite() {
            return Err(D::Error::custom("w must be finite"));
        }
        let w = if p[3] == 0.0 { 1.0 } else { p[3] };
        check_vector([p[0] / w, p[1] / w, p[2] / w]).map_err(D::Error::custom)?;
        Ok(Some(p))
    }

    pub fn side<'de, D: Deserializer<'de>>(d: D) -> Result<u16, D::Error> {
        let v = i64::deserialize(d)?;
        u16::try_from(v)
            .ok()
            .filter(|s| (1..=MAX_SIDE).contains(s))
            .ok_or_else(|| {
                D::Error::custom(format!("expected an integer in 1..={MAX_SIDE}, got {v}"))
            })
    }

    pub fn perspective_step<'de, D: Deserializer<'de>>(d: D) -> Result<u8, D::Error> {
        let v = i64::deserialize(d)?;
        u8::try_from(v)
            .ok()
            .filter(|&s| s <= 8)
            .ok_or_else(|| D::Error::custom(format!("expected an integer in 0..=8, got {v}")))
    }

    pub fn lights<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<LightSpec>, D::Error> {
        let raw = Vec::<RawLight>::deserialize(d)?;
        if raw.len() > MAX_LIGHTS {
            return Err(D::Error::custom(format!(
                "at most {MAX_LIGHTS} [[light]] tables (GL_LIGHT0 … GL_LIGHT7), found {}",
                raw.len()
            )));
        }
        Ok(raw
            .into_iter()
            .enumerate()
            .map(|(i, l)| l.resolve(i))
            .collect())
    }
}

impl Scene {
    /// Parses scene text; relative mesh paths will resolve against `base_dir`.
    pub fn parse(text: &str, base_dir: &Path) -> Result<Scene, SceneError> {
        let de = toml::Deserializer::parse(text).map_err(|e| {
            let (position, token) = match e.span() {
                Some(s) => {
                    let (p, t) = locate(text, s);
                    (Some(p), t)
                }
                None => (None, None),
            };
            SceneError {
                key: String::new(),
                position,
                message: e.message().trim().to_string(),
                token,
            }
        })?;
        let mut scene: Scene = serde_path_to_error::deserialize(de).map_err(|e| {
            let key = if e.path().iter().next().is_none() {
                String::new()
            } else {
                e.path().to_string()
            };
            // The value the path leads to, where it lies within the place toml reports.
            let deeper = e.inner().span().and_then(|outer| {
                value_span(text, e.path()).filter(|s| {
                    outer.start <= s.start && s.end <= outer.end && s.len() < outer.len()
                })
            });
            let inner = e.into_inner();
            let (position, token) = match deeper.or_else(|| inner.span()) {
                Some(s) => {
                    let (p, t) = locate(text, s);
                    (Some(p), t)
                }
                None => (None, None),
            };
            SceneError {
                key,
                position,
                message: inner.message().trim().to_string(),
                token,
            }
        })?;
        if let MeshSource::Triangles {
            lines, triangles, ..
        } = &mut scene.mesh.source
        {
            *lines = triangle_offsets(text)
                .filter(|o| o.len() == triangles.len())
                .map(|o| o.iter().map(|&at| line_col(text, at).0).collect())
                .unwrap_or_default();
        }
        scene.base_dir = base_dir.to_path_buf();
        Ok(scene)
    }

    /// Reads and parses a scene file (at most [`MAX_SCENE_BYTES`], UTF-8 as TOML requires).
    pub fn load(path: &Path) -> Result<Scene, crate::Error> {
        let text = read_text(path, MAX_SCENE_BYTES)
            .map_err(|e| crate::Error::input(format!("{}{e}", path.display())))?;
        let base = path.parent().unwrap_or(Path::new("")).to_path_buf();
        Scene::parse(&text, &base)
            .map_err(|e| crate::Error::input(format!("{}:{e}", path.display())))
    }

    /// The image's aspect ratio, width / height.
    pub fn image_aspect(&self) -> f32 {
        f32::from(self.image.width) / f32::from(self.image.height)
    }
}
