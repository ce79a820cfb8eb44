//! Whether a mesh is closed and convex, for `bake` to say so in the file it writes: drawn alone
//! with back-face culling, such a mesh needs no depth test (see the library's
//! `Mesh::declare_closed_convex`).

use std::collections::HashMap;

use microshade::math::Vec3;

/// How far (model units) a vertex may lie in front of a face's plane for the mesh still to
/// count as convex: four steps of the 16.16 positions. Coplanar vertices (a cube face's two
/// triangles, a cylinder's cap) land within a step or two of each other's planes after
/// rounding; any real dent in a mesh of unit size is far larger.
pub const CONVEX_TOLERANCE: f64 = 4.0 / 65536.0;

/// What [`closed_convex`] found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Convexity {
    /// Every edge (vertices welded by position) is used exactly once in each direction: the
    /// surface is closed and consistently oriented.
    pub closed: bool,
    /// The largest distance of a vertex in front of a face's plane (0 if none is).
    pub worst: f64,
}

impl Convexity {
    /// Closed, and no vertex more than [`CONVEX_TOLERANCE`] in front of any face.
    pub fn is_closed_convex(&self) -> bool {
        self.closed && self.worst <= CONVEX_TOLERANCE
    }
}

/// Checks `triangles` (counter-clockwise from outside) over `positions`. Vertices at the same
/// position are one vertex (a crease split them for their normals only). A triangle with two
/// corners at one position, or of zero area, makes the mesh not closed.
pub fn closed_convex(positions: &[Vec3], triangles: &[[u16; 3]]) -> Convexity {
    let key = |v: &Vec3| (v.x.to_bits(), v.y.to_bits(), v.z.to_bits());
    let mut ids = HashMap::new();
    let welded: Vec<usize> = positions
        .iter()
        .map(|p| {
            let n = ids.len();
            *ids.entry(key(p)).or_insert(n)
        })
        .collect();
    let point = |i: u16| -> Option<[f64; 3]> {
        let v = positions.get(usize::from(i))?;
        Some([v.x.to_num(), v.y.to_num(), v.z.to_num()])
    };
    let mut closed = !triangles.is_empty();
    let mut edges: HashMap<(usize, usize), u32> = HashMap::new();
    for t in triangles {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            match (welded.get(usize::from(a)), welded.get(usize::from(b))) {
                (Some(&a), Some(&b)) if a != b => *edges.entry((a, b)).or_default() += 1,
                _ => closed = false,
            }
        }
    }
    closed = closed
        && edges
            .iter()
            .all(|(&(a, b), &n)| n == 1 && edges.get(&(b, a)) == Some(&1));
    let unique: Vec<[f64; 3]> = {
        let mut seen = vec![false; ids.len()];
        let mut u = Vec::with_capacity(ids.len());
        for (i, &w) in welded.iter().enumerate() {
            if !seen[w] {
                seen[w] = true;
                u.extend(point(i as u16));
            }
        }
        u
    };
    let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let mut worst = 0.0f64;
    for t in triangles {
        let (Some(a), Some(b), Some(c)) = (point(t[0]), point(t[1]), point(t[2])) else {
            continue;
        };
        let (u, v) = (sub(b, a), sub(c, a));
        let n = [
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        ];
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        if len == 0.0 {
            // No plane: a sliver that back-face culling cannot orient.
            closed = false;
            continue;
        }
        for &q in &unique {
            let d = sub(q, a);
            worst = worst.max((n[0] * d[0] + n[1] * d[1] + n[2] * d[2]) / len);
        }
    }
    Convexity { closed, worst }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: i32, y: i32, z: i32) -> Vec3 {
        Vec3::from_bits(x << 16, y << 16, z << 16)
    }

    /// A tetrahedron, counter-clockwise from outside.
    fn tetra() -> (Vec<Vec3>, Vec<[u16; 3]>) {
        let p = vec![v(0, 0, 0), v(1, 0, 0), v(0, 1, 0), v(0, 0, 1)];
        let t = vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];
        (p, t)
    }

    #[test]
    fn a_tetrahedron_is_closed_convex_and_its_variations_are_not() {
        let (p, t) = tetra();
        assert!(closed_convex(&p, &t).is_closed_convex());
        // One face missing: open.
        assert!(!closed_convex(&p, &t[..3]).closed);
        // One face reversed: not consistently oriented.
        let mut r = t.clone();
        r[3] = [1, 3, 2];
        assert!(!closed_convex(&p, &r).closed);
        // Every face reversed (inside out): closed, and every vertex in front of a face.
        let inv: Vec<[u16; 3]> = t.iter().map(|f| [f[0], f[2], f[1]]).collect();
        let c = closed_convex(&p, &inv);
        assert!(c.closed && !c.is_closed_convex());
        // The apex pushed into the base (a dent): closed, not convex.
        let mut d = p.clone();
        d[3] = Vec3::from_bits(1 << 14, 1 << 14, -(1 << 14));
        let c = closed_convex(&d, &t);
        assert!(c.closed && !c.is_closed_convex(), "{c:?}");
    }
}
