//! Geometry the pipeline draws: meshes that borrow their data (so they can live in flash).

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
}

impl<'a> Mesh<'a> {
    /// A validated mesh: one normal per position, every index in range.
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
            t += 1;
        }
        Ok(Mesh {
            positions,
            normals,
            triangles,
        })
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
