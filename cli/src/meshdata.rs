//! Building a mesh in the library's formats from a scene's `[mesh]`: OBJ files, procedural
//! shapes and inline triangles, with crease-angle normals from the library.

use std::path::Path;

use microshade::geometry::normals::{crease_normals, normals_size, NormalsError, Weighting};
use microshade::geometry::shapes::{self, ShapeError, ShapeSize};
use microshade::geometry::{Mesh, MeshError, COORDINATE_LIMIT};
use microshade::math::{Scalar, Vec3};

use crate::obj::{self, Obj};
use crate::scene::{MeshSource, MeshSpec, Shape};
use crate::Error;

/// A mesh owning its data, in the library's formats, valid for [`Mesh::new`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MeshData {
    /// Positions (16.16).
    pub positions: Vec<Vec3>,
    /// Unit normals (16.16).
    pub normals: Vec<Vec3>,
    /// Counter-clockwise index triples.
    pub triangles: Vec<[u16; 3]>,
}

impl MeshData {
    /// The library's view of the data (validated when the data was built, so this succeeds).
    pub fn mesh(&self) -> Result<Mesh<'_>, MeshError> {
        Mesh::new(&self.positions, &self.normals, &self.triangles)
    }
}

/// Where a triangle came from, for error messages.
fn origin(t: usize, lines: Option<&[usize]>) -> String {
    match lines.and_then(|l| l.get(t)) {
        Some(l) => format!("the face at line {l}"),
        None => format!("triangle {t}"),
    }
}

/// What the library says about a mesh it rejects, in words.
fn mesh_error(e: MeshError, lines: Option<&[usize]>) -> String {
    match e {
        MeshError::NormalCount { positions, normals } => {
            format!("{positions} positions but {normals} normals")
        }
        MeshError::TooManyVertices(n) => {
            format!("{n} vertices: microshade indexes vertices with u16 (at most 65536 per mesh)")
        }
        MeshError::IndexOutOfRange { triangle, index } => {
            format!(
                "{} refers to vertex {index}, which does not exist",
                origin(triangle, lines)
            )
        }
        MeshError::DegenerateFace { triangle } => format!(
            "{} uses one vertex twice (two of its corners are at the same position); \
             microshade rejects such triangles",
            origin(triangle, lines)
        ),
        MeshError::CoordinateOutOfRange { vertex } => format!(
            "vertex {vertex} lies outside ±16384, the coordinate range microshade accepts \
             (scale the mesh down, e.g. with `normalize = true`)"
        ),
    }
}

/// A coordinate as 16.16, within the library's ±16384.
fn scalar(v: f64) -> Option<Scalar> {
    Scalar::checked_from_num(v).filter(|s| s.to_bits().abs() <= COORDINATE_LIMIT)
}

/// Converts `f64` points to the library's positions; `Err` names the first point outside
/// ±16384 (with its OBJ line if `lines` maps vertices to lines).
pub fn to_positions(points: &[[f64; 3]]) -> Result<Vec<Vec3>, String> {
    points
        .iter()
        .enumerate()
        .map(|(i, p)| match (scalar(p[0]), scalar(p[1]), scalar(p[2])) {
            (Some(x), Some(y), Some(z)) => Ok(Vec3::new(x, y, z)),
            _ => Err(format!(
                "vertex {} at {p:?} lies outside ±16384, the coordinate range microshade \
                 accepts (scale the mesh down, e.g. with `normalize = true`)",
                i + 1
            )),
        })
        .collect()
}

/// Vertex normals with a crease angle (the library's [`crease_normals`]): the split mesh.
/// `lines` maps triangles to source lines for error messages.
pub fn with_crease(
    positions: &[Vec3],
    triangles: &[[u16; 3]],
    crease: f32,
    weighting: Weighting,
    lines: Option<&[usize]>,
) -> Result<MeshData, String> {
    let size = normals_size(positions.len(), triangles.len());
    let mut scratch = vec![0u32; size.scratch];
    let mut op = vec![Vec3::ZERO; size.vertices];
    let mut on = vec![Vec3::ZERO; size.vertices];
    let mut ot = vec![[0u16; 3]; size.triangles];
    let out = crease_normals(
        positions,
        triangles,
        crease,
        weighting,
        &mut scratch,
        &mut op,
        &mut on,
        &mut ot,
    )
    .map_err(|e| match e {
        NormalsError::TooManyVertices => "with this crease angle the mesh splits into more \
             than 65536 vertices, more than u16 indices reach"
            .to_string(),
        NormalsError::TooLarge => "the mesh is too large (more than 65536 vertices)".into(),
        NormalsError::IndexOutOfRange { triangle } => {
            format!(
                "{} refers to a vertex that does not exist",
                origin(triangle, lines)
            )
        }
        NormalsError::BufferTooSmall { .. } => "internal error: normal buffers too small".into(),
    })?;
    op.truncate(out.vertices);
    on.truncate(out.vertices);
    ot.truncate(out.triangles);
    let data = MeshData {
        positions: op,
        normals: on,
        triangles: ot,
    };
    data.mesh().map_err(|e| mesh_error(e, lines))?;
    Ok(data)
}

/// A mesh from `f64` points and 0-based triangles: converted, then crease normals.
pub fn from_points(
    points: &[[f64; 3]],
    triangles: &[[usize; 3]],
    crease: f32,
    weighting: Weighting,
    lines: Option<&[usize]>,
) -> Result<MeshData, String> {
    if triangles.is_empty() {
        return Err("the mesh has no triangles".into());
    }
    if points.len() > 65536 {
        return Err(format!(
            "{} vertices: microshade indexes vertices with u16 (at most 65536 per mesh)",
            points.len()
        ));
    }
    let positions = to_positions(points)?;
    let tris: Vec<[u16; 3]> = triangles.iter().map(|t| t.map(|i| i as u16)).collect();
    with_crease(&positions, &tris, crease, weighting, lines)
}

/// Reads and parses an OBJ file; errors name the file (and the line).
pub fn read_obj(path: &Path) -> Result<Obj, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read OBJ file `{}`: {e}", path.display()))?;
    obj::parse(&text).map_err(|e| format!("{}:{e}", path.display()))
}

/// A mesh from an OBJ file (optionally normalized into `[-1, 1]³`) with crease normals.
pub fn from_obj(
    obj: &Obj,
    normalize: bool,
    crease: f32,
    weighting: Weighting,
) -> Result<MeshData, String> {
    let mut points = obj.positions.clone();
    if normalize {
        obj::normalize_positions(&mut points);
    }
    from_points(&points, &obj.triangles, crease, weighting, Some(&obj.lines))
}

fn shape_rules(shape: &Shape) -> &'static str {
    match shape {
        Shape::UvSphere { .. } => {
            "uv_sphere needs segments ≥ 3, rings ≥ 2, at most 65536 vertices \
             (segments·(rings − 1) + 2) and radius in (0, 16384]"
        }
        Shape::Icosphere { .. } => "icosphere needs subdivisions ≤ 5 and radius in (0, 16384]",
        Shape::Torus { .. } => {
            "torus needs segments ≥ 3, sides ≥ 3, segments·sides ≤ 65536 and \
             0 < minor < major with major + minor ≤ 16384"
        }
        Shape::Cube { .. } => "cube needs half in (0, 16384]",
        Shape::Cylinder { .. } => {
            "cylinder needs 3 ≤ segments ≤ 32767, radius in (0, 16384] and height in (0, 32768]"
        }
    }
}

fn generate(
    shape: &Shape,
    p: &mut [Vec3],
    n: &mut [Vec3],
    t: &mut [[u16; 3]],
) -> Result<ShapeSize, ShapeError> {
    match *shape {
        Shape::UvSphere {
            radius,
            segments,
            rings,
        } => shapes::uv_sphere(radius, segments, rings, p, n, t),
        Shape::Icosphere {
            radius,
            subdivisions,
        } => shapes::icosphere(radius, subdivisions, p, n, t),
        Shape::Torus {
            major,
            minor,
            segments,
            sides,
        } => shapes::torus(major, minor, segments, sides, p, n, t),
        Shape::Cube { half } => shapes::cube(half, p, n, t),
        Shape::Cylinder {
            radius,
            height,
            segments,
        } => shapes::cylinder(radius, height, segments, p, n, t),
    }
}

/// Checks a shape's parameters without generating it (the generators check parameters before
/// buffers, so empty buffers tell good parameters by `BufferTooSmall`).
pub fn check_shape(shape: &Shape) -> Result<(), String> {
    match generate(shape, &mut [], &mut [], &mut []) {
        Err(ShapeError::BadParameters) => Err(shape_rules(shape).into()),
        _ => Ok(()),
    }
}

/// Generates a shape with its own normals.
pub fn from_shape(shape: &Shape) -> Result<MeshData, String> {
    let needed = match generate(shape, &mut [], &mut [], &mut []) {
        Err(ShapeError::BufferTooSmall { needed }) => needed,
        Err(ShapeError::BadParameters) => return Err(shape_rules(shape).into()),
        Ok(s) => s,
    };
    let mut p = vec![Vec3::ZERO; needed.vertices];
    let mut n = vec![Vec3::ZERO; needed.vertices];
    let mut t = vec![[0u16; 3]; needed.triangles];
    let s = generate(shape, &mut p, &mut n, &mut t).map_err(|_| shape_rules(shape).to_string())?;
    p.truncate(s.vertices);
    n.truncate(s.vertices);
    t.truncate(s.triangles);
    let data = MeshData {
        positions: p,
        normals: n,
        triangles: t,
    };
    data.mesh().map_err(|e| mesh_error(e, None))?;
    Ok(data)
}

/// Builds the mesh a scene describes (reading its OBJ file relative to `base_dir`).
pub fn build(spec: &MeshSpec, base_dir: &Path) -> Result<MeshData, Error> {
    let weighting = spec.weighting.to_lib();
    let crease = spec.crease.unwrap_or(180.0);
    let r = match &spec.source {
        MeshSource::Obj { path, normalize } => {
            let full = base_dir.join(path);
            read_obj(&full)
                .and_then(|obj| {
                    from_obj(&obj, *normalize, crease, weighting)
                        .map_err(|e| format!("{}: {e}", full.display()))
                })
                .map_err(|e| format!("mesh.obj: {e}"))
        }
        MeshSource::Shape(shape) => from_shape(shape)
            .and_then(|m| match spec.crease {
                Some(c) => with_crease(&m.positions, &m.triangles, c, weighting, None),
                None => Ok(m),
            })
            .map_err(|e| format!("mesh.shape: {e}")),
        MeshSource::Triangles {
            triangles,
            normalize,
        } => {
            let mut points: Vec<[f64; 3]> = triangles
                .iter()
                .flat_map(|t| (0..3).map(move |k| [0, 1, 2].map(|i| f64::from(t[3 * k + i]))))
                .collect();
            if *normalize {
                obj::normalize_positions(&mut points);
            }
            let tris: Vec<[usize; 3]> = (0..triangles.len())
                .map(|t| [3 * t, 3 * t + 1, 3 * t + 2])
                .collect();
            from_points(&points, &tris, crease, weighting, None)
                .map_err(|e| format!("mesh.triangles: {e}"))
        }
    };
    r.map_err(Error::input)
}
