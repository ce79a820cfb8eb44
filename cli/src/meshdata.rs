//! Building a mesh in the library's formats from a scene's `[mesh]`: OBJ files, procedural
//! shapes and inline triangles, with crease-angle normals from the library.

use std::path::Path;

use microshade::geometry::normals::{crease_normals, normals_size, NormalsError, Weighting};
use microshade::geometry::shapes::{self, ShapeError, ShapeSize};
use microshade::geometry::{Mesh, MeshError, COORDINATE_LIMIT};
use microshade::math::{Scalar, Vec3};

use crate::obj::{self, Obj};
use crate::scene::{MeshSource, MeshSpec, ObjNormals, Shape};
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

/// Where a mesh's vertices and triangles come from (source lines), for error messages.
#[derive(Clone, Copy, Debug, Default)]
pub struct Origins<'a> {
    /// The line of each input vertex.
    pub vertices: Option<&'a [usize]>,
    /// The line of each input triangle.
    pub triangles: Option<&'a [usize]>,
    /// What a triangle is called there ("the face" in OBJ files).
    pub triangle: &'static str,
}

impl Origins<'_> {
    fn triangle(&self, t: usize) -> String {
        match self.triangles.and_then(|l| l.get(t)) {
            Some(l) if self.triangle.is_empty() => format!("triangle {t} at line {l}"),
            Some(l) => format!("{} at line {l}", self.triangle),
            None => format!("triangle {t}"),
        }
    }

    fn vertex(&self, v: usize) -> String {
        match self.vertices.and_then(|l| l.get(v)) {
            Some(l) => format!("the vertex at line {l}"),
            None => format!("vertex {}", v + 1),
        }
    }
}

/// What the library says about a mesh it rejects, in words.
fn mesh_error(e: MeshError, at: Origins) -> String {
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
                at.triangle(triangle)
            )
        }
        MeshError::DegenerateFace { triangle } => format!(
            "{} uses one vertex twice (two of its corners are at the same position); \
             microshade rejects such triangles",
            at.triangle(triangle)
        ),
        // Only reachable through a mesh whose vertices were not split (a shape).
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
/// ±16384 (with its line if `at` maps vertices to lines).
pub fn to_positions(points: &[[f64; 3]], at: Origins) -> Result<Vec<Vec3>, String> {
    points
        .iter()
        .enumerate()
        .map(|(i, p)| match (scalar(p[0]), scalar(p[1]), scalar(p[2])) {
            (Some(x), Some(y), Some(z)) => Ok(Vec3::new(x, y, z)),
            _ => Err(format!(
                "{} at {p:?} lies outside ±16384, the coordinate range microshade \
                 accepts (scale the mesh down, e.g. with `normalize = true`)",
                at.vertex(i)
            )),
        })
        .collect()
}

/// Vertex normals with a crease angle (the library's [`crease_normals`]): the split mesh.
/// `at` maps triangles to source lines for error messages.
pub fn with_crease(
    positions: &[Vec3],
    triangles: &[[u16; 3]],
    crease: f32,
    weighting: Weighting,
    at: Origins,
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
                at.triangle(triangle)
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
    data.mesh().map_err(|e| mesh_error(e, at))?;
    Ok(data)
}

/// A mesh from `f64` points and 0-based triangles: converted, then crease normals.
pub fn from_points(
    points: &[[f64; 3]],
    triangles: &[[usize; 3]],
    crease: f32,
    weighting: Weighting,
    at: Origins,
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
    let positions = to_positions(points, at)?;
    let tris: Vec<[u16; 3]> = triangles.iter().map(|t| t.map(|i| i as u16)).collect();
    with_crease(&positions, &tris, crease, weighting, at)
}

/// Reads and parses an OBJ file within [`obj::Limits::DEFAULT`], streaming: a file too large
/// for any mesh the library takes is refused from its size, an endless one (`/dev/zero`) at
/// the first limit it reaches. Errors name the file (and the line).
pub fn read_obj(path: &Path) -> Result<Obj, String> {
    let limits = obj::Limits::DEFAULT;
    let cannot = |e: std::io::Error| format!("cannot read OBJ file `{}`: {e}", path.display());
    let file = std::fs::File::open(path).map_err(cannot)?;
    let meta = file.metadata().map_err(cannot)?;
    if meta.is_dir() {
        return Err(format!(
            "cannot read OBJ file `{}`: it is a directory",
            path.display()
        ));
    }
    if meta.is_file() && meta.len() > limits.bytes {
        return Err(format!(
            "{}: {} bytes, longer than the {} bytes a mesh of 65536 vertices needs",
            path.display(),
            meta.len(),
            limits.bytes
        ));
    }
    obj::read(std::io::BufReader::new(file), limits).map_err(|e| format!("{}:{e}", path.display()))
}

/// Where an OBJ file's vertices and triangles are.
pub fn obj_origins(obj: &Obj) -> Origins<'_> {
    Origins {
        vertices: Some(&obj.position_lines),
        triangles: Some(&obj.lines),
        triangle: "the face",
    }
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
    from_points(&points, &obj.triangles, crease, weighting, obj_origins(obj))
}

/// A mesh from an OBJ file with the normals its faces give (`vn`), each normalized: a vertex
/// of the mesh for each distinct (position, normal) pair, in the order the faces use them.
pub fn from_obj_normals(obj: &Obj, normalize: bool) -> Result<MeshData, String> {
    if obj.triangles.is_empty() {
        return Err("the mesh has no triangles".into());
    }
    let mut points = obj.positions.clone();
    if normalize {
        obj::normalize_positions(&mut points);
    }
    let at = obj_origins(obj);
    let all = to_positions(&points, at)?;
    let mut units = Vec::with_capacity(obj.normals.len());
    for (n, line) in obj.normals.iter().zip(&obj.normal_lines) {
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        let unit = (len > 1e-12 && len.is_finite())
            .then(|| {
                Vec3::from_f32(
                    (n[0] / len) as f32,
                    (n[1] / len) as f32,
                    (n[2] / len) as f32,
                )
            })
            .and_then(Result::ok);
        units.push(unit.ok_or_else(|| format!("the normal at line {line} has no direction"))?);
    }
    let mut index = std::collections::HashMap::new();
    let mut data = MeshData {
        positions: Vec::new(),
        normals: Vec::new(),
        triangles: Vec::with_capacity(obj.triangles.len()),
    };
    for (t, (tri, normals)) in obj.triangles.iter().zip(&obj.triangle_normals).enumerate() {
        let Some(normals) = normals else {
            return Err(format!(
                "{} gives no normals (`normals = \"file\"` needs a `vn` for every corner; \
                 `normals = \"crease\"` computes them)",
                at.triangle(t)
            ));
        };
        let mut out = [0u16; 3];
        for k in 0..3 {
            let key = (tri[k], normals[k]);
            let next = data.positions.len();
            let i = *index.entry(key).or_insert(next);
            if i == next {
                if next == 65536 {
                    return Err(format!(
                        "{} makes the mesh's 65537th distinct (position, normal) pair: \
                         microshade indexes vertices with u16",
                        at.triangle(t)
                    ));
                }
                data.positions.push(all[tri[k]]);
                data.normals.push(units[normals[k]]);
            }
            out[k] = i as u16;
        }
        data.triangles.push(out);
    }
    data.mesh().map_err(|e| mesh_error(e, at))?;
    Ok(data)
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
    data.mesh().map_err(|e| mesh_error(e, Origins::default()))?;
    Ok(data)
}

/// Builds the mesh a scene describes (reading its OBJ file relative to `base_dir`).
pub fn build(spec: &MeshSpec, base_dir: &Path) -> Result<MeshData, Error> {
    let weighting = spec.weighting.to_lib();
    let crease = spec.crease.unwrap_or(180.0);
    let r = match &spec.source {
        MeshSource::Obj {
            path,
            normalize,
            normals,
        } => {
            let full = base_dir.join(path);
            read_obj(&full)
                .and_then(|obj| {
                    let file = match normals {
                        ObjNormals::File => true,
                        ObjNormals::Crease => false,
                        ObjNormals::Auto => spec.crease.is_none() && obj.has_normals(),
                    };
                    if file {
                        from_obj_normals(&obj, *normalize)
                    } else {
                        from_obj(&obj, *normalize, crease, weighting)
                    }
                    .map_err(|e| format!("{}: {e}", full.display()))
                })
                .map_err(|e| format!("mesh.obj: {e}"))
        }
        MeshSource::Shape(shape) => from_shape(shape)
            .and_then(|m| match spec.crease {
                Some(c) => {
                    with_crease(&m.positions, &m.triangles, c, weighting, Origins::default())
                }
                None => Ok(m),
            })
            .map_err(|e| format!("mesh.shape: {e}")),
        MeshSource::Triangles {
            triangles,
            lines,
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
            let vertex_lines: Vec<usize> = lines.iter().flat_map(|&l| [l; 3]).collect();
            let at = Origins {
                vertices: (!lines.is_empty()).then_some(&vertex_lines[..]),
                triangles: (!lines.is_empty()).then_some(&lines[..]),
                triangle: "",
            };
            from_points(&points, &tris, crease, weighting, at)
                .map_err(|e| format!("mesh.triangles: {e}"))
        }
    };
    r.map_err(Error::input)
}
