//! Geometry the pipeline draws: meshes that borrow their data (so they can live in flash),
//! vertex normals with a crease angle, and procedural shapes, all into caller-provided buffers.

pub mod normals;
pub mod shapes;

use crate::math::Vec3;

/// A triangle mesh borrowing positions, per-vertex normals and `u16` index triples.
///
/// Triangles are counter-clockwise seen from their front. Build one with [`Mesh::new`], which
/// validates it once so that drawing needs no checks.
#[derive(Clone, Copy, Debug)]
pub struct Mesh<'a> {
    positions: &'a [Vec3],
    normals: &'a [Vec3],
    triangles: &'a [[u16; 3]],
    /// The user's word that the mesh is closed and convex (see
    /// [`Mesh::declare_closed_convex`]).
    closed_convex: bool,
}

/// Why a mesh was rejected.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeshError {
    /// `normals` and `positions` differ in length.
    NormalCount {
        /// Positions given.
        positions: usize,
        /// Normals given.
        normals: usize,
    },
    /// More than 65536 vertices: they cannot all be indexed by `u16`.
    TooManyVertices(usize),
    /// A triangle refers to a vertex that does not exist.
    IndexOutOfRange {
        /// The triangle.
        triangle: usize,
        /// The bad index.
        index: u16,
    },
    /// A triangle uses the same vertex twice (it could never cover a pixel). Triangles with
    /// three distinct vertices that happen to be collinear are accepted and draw nothing.
    DegenerateFace {
        /// The triangle.
        triangle: usize,
    },
    /// A position or normal component lies outside ±16384: the range in which the vertex
    /// stage's plain 64-bit sums are exact for any matrix, and the lighting works (beyond it,
    /// immediate mode, which takes any position, uses wider sums).
    CoordinateOutOfRange {
        /// The vertex.
        vertex: usize,
    },
}

/// Largest coordinate magnitude accepted in meshes, in 16.16 bits.
pub const COORDINATE_LIMIT: i32 = 16384 << 16;

const fn ok(c: i32) -> bool {
    c >= -COORDINATE_LIMIT && c <= COORDINATE_LIMIT
}

const fn in_range(v: Vec3) -> bool {
    ok(v.x.to_bits()) && ok(v.y.to_bits()) && ok(v.z.to_bits())
}

impl<'a> Mesh<'a> {
    /// A validated mesh: one normal per position, every index in range, no triangle using a
    /// vertex twice, every coordinate within ±16384.
    pub const fn new(
        positions: &'a [Vec3],
        normals: &'a [Vec3],
        triangles: &'a [[u16; 3]],
    ) -> Result<Self, MeshError> {
        if normals.len() != positions.len() {
            return Err(MeshError::NormalCount {
                positions: positions.len(),
                normals: normals.len(),
            });
        }
        if positions.len() > 65536 {
            return Err(MeshError::TooManyVertices(positions.len()));
        }
        let mut v = 0;
        while v < positions.len() {
            if !in_range(positions[v]) || !in_range(normals[v]) {
                return Err(MeshError::CoordinateOutOfRange { vertex: v });
            }
            v += 1;
        }
        let mut t = 0;
        while t < triangles.len() {
            let mut k = 0;
            while k < 3 {
                let i = triangles[t][k];
                if i as usize >= positions.len() {
                    return Err(MeshError::IndexOutOfRange {
                        triangle: t,
                        index: i,
                    });
                }
                k += 1;
            }
            let [a, b, c] = triangles[t];
            if a == b || b == c || a == c {
                return Err(MeshError::DegenerateFace { triangle: t });
            }
            t += 1;
        }
        Ok(Mesh {
            positions,
            normals,
            triangles,
            closed_convex: false,
        })
    }

    /// Declares the mesh closed (every edge shared by exactly two triangles, in opposite
    /// directions) and convex (every vertex on or behind every face's plane), as
    /// `microshade bake` detects and says in the file it writes. Nothing checks the word.
    ///
    /// Seen from outside with back-face culling ([`Cull::Back`](crate::pipeline::Cull)), such
    /// a mesh's front faces do not overlap on screen, and the fill rule gives each pixel to
    /// one of them: the image is the same with the depth test off
    /// ([`Dynamic::depth_test`](crate::pipeline::config::Dynamic) `= false`, or
    /// [`NoDepth`](crate::pipeline::config::NoDepth)), which saves the per-pixel test, and a
    /// [`DepthBuffer::shared_row`](crate::target::DepthBuffer::shared_row) saves the depth
    /// buffer's memory. This holds for one such mesh drawn alone on the background, with the
    /// eye outside it (from inside every face is culled either way); `tests/skip.rs` checks it
    /// bit for bit on the sphere and the convex shapes of [`shapes`].
    pub const fn declare_closed_convex(mut self) -> Self {
        self.closed_convex = true;
        self
    }

    /// Whether the mesh was declared closed and convex ([`Mesh::declare_closed_convex`]): if
    /// so, and it is drawn alone with back-face culling, it needs no depth test.
    pub const fn is_closed_convex(&self) -> bool {
        self.closed_convex
    }

    /// The vertex positions.
    pub const fn positions(&self) -> &'a [Vec3] {
        self.positions
    }

    /// The vertex normals.
    pub const fn normals(&self) -> &'a [Vec3] {
        self.normals
    }

    /// The triangles.
    pub const fn triangles(&self) -> &'a [[u16; 3]] {
        self.triangles
    }
}
