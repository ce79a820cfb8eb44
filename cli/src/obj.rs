//! A Wavefront OBJ reader for triangle meshes: `v` and `f` lines only.
//!
//! Polygons are fan-triangulated (`f a b c d` gives `a b c` and `a c d`), face corners may be
//! written `v`, `v/vt`, `v/vt/vn` or `v//vn` (only the position index is used), and indices
//! may be negative (relative to the vertices defined so far, `-1` being the last). Texture
//! coordinates, normals, groups, objects, smoothing groups, materials, lines and points are
//! skipped; any other statement is an error, so that unsupported geometry (free-form curves
//! and surfaces) is not silently lost. Every error names its line.

use std::fmt;

/// A triangle mesh as read from an OBJ file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Obj {
    /// Vertex positions, in file order.
    pub positions: Vec<[f64; 3]>,
    /// Triangles (0-based indices into `positions`), after fan triangulation.
    pub triangles: Vec<[usize; 3]>,
    /// For each triangle, the 1-based line of the `f` statement it comes from.
    pub lines: Vec<usize>,
}

/// An error reading an OBJ file, at a 1-based line.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ObjError {
    /// The line (1-based).
    pub line: usize,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for ObjError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "line {}: {}", self.line, self.message)
    }
}

impl std::error::Error for ObjError {}

/// Statements that carry nothing a triangle mesh needs.
const SKIPPED: [&str; 10] = [
    "vt", "vn", "vp", "g", "o", "s", "usemtl", "mtllib", "l", "p",
];

/// Parses OBJ text.
pub fn parse(text: &str) -> Result<Obj, ObjError> {
    let mut obj = Obj::default();
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let err = |message: String| ObjError { line, message };
        let content = raw.split('#').next().unwrap_or("");
        let mut words = content.split_whitespace();
        let Some(keyword) = words.next() else {
            continue;
        };
        match keyword {
            "v" => {
                let coords: Vec<&str> = words.collect();
                if !(3..=4).contains(&coords.len()) {
                    return Err(err(format!(
                        "a `v` statement takes 3 coordinates (and an optional w), found {}",
                        coords.len()
                    )));
                }
                let mut p = [0.0f64; 4];
                p[3] = 1.0;
                for (k, c) in coords.iter().enumerate() {
                    p[k] = c
                        .parse::<f64>()
                        .ok()
                        .filter(|v| v.is_finite())
                        .ok_or_else(|| err(format!("`{c}` is not a finite number")))?;
                }
                if p[3] == 0.0 {
                    return Err(err("vertex with w = 0".into()));
                }
                obj.positions.push([p[0] / p[3], p[1] / p[3], p[2] / p[3]]);
            }
            "f" => {
                let count = obj.positions.len();
                let mut corners = Vec::new();
                for word in words {
                    let index = word.split('/').next().unwrap_or("");
                    let v: i64 = index.parse().map_err(|_| {
                        err(format!(
                            "`{word}` is not a vertex index (expected v, v/vt, v/vt/vn or v//vn)"
                        ))
                    })?;
                    let resolved = if v > 0 {
                        (v as u64 - 1) as usize
                    } else if v < 0 {
                        let back = v.unsigned_abs() as usize;
                        if back > count {
                            return Err(err(format!(
                                "relative index {v} reaches before the first vertex ({count} defined so far)"
                            )));
                        }
                        count - back
                    } else {
                        return Err(err("vertex index 0 (OBJ indices start at 1)".into()));
                    };
                    if resolved >= count {
                        return Err(err(format!(
                            "vertex index {v} refers to a vertex not defined yet ({count} defined so far)"
                        )));
                    }
                    corners.push(resolved);
                }
                if corners.len() < 3 {
                    return Err(err(format!(
                        "a face needs at least 3 vertices, found {}",
                        corners.len()
                    )));
                }
                for k in 1..corners.len() - 1 {
                    let t = [corners[0], corners[k], corners[k + 1]];
                    if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
                        return Err(err(format!(
                            "the face uses vertex {} twice in one triangle (microshade rejects \
                             triangles that use a vertex twice)",
                            if t[0] == t[1] || t[0] == t[2] {
                                t[0] + 1
                            } else {
                                t[1] + 1
                            }
                        )));
                    }
                    obj.triangles.push(t);
                    obj.lines.push(line);
                }
            }
            k if SKIPPED.contains(&k) => {}
            k => {
                return Err(err(format!(
                    "unsupported OBJ statement `{k}` (only v and f are read; vt, vn, vp, g, o, s, \
                     usemtl, mtllib, l and p are skipped)"
                )))
            }
        }
    }
    Ok(obj)
}

impl Obj {
    /// Centres the bounding box on the origin and scales uniformly so that its largest
    /// half-extent is 1: the mesh then fits `[-1, 1]³`.
    pub fn normalize(&mut self) {
        normalize_positions(&mut self.positions);
    }
}

/// Centres the bounding box of `positions` on the origin and scales it uniformly into
/// `[-1, 1]³` (its largest half-extent becomes 1).
pub fn normalize_positions(positions: &mut [[f64; 3]]) {
    if positions.is_empty() {
        return;
    }
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in positions.iter() {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let centre = [0, 1, 2].map(|k| (lo[k] + hi[k]) / 2.0);
    let half = (0..3).map(|k| (hi[k] - lo[k]) / 2.0).fold(0.0, f64::max);
    let s = if half > 0.0 { 1.0 / half } else { 1.0 };
    for p in positions.iter_mut() {
        for k in 0..3 {
            p[k] = (p[k] - centre[k]) * s;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polygons_slashes_and_negative_indices() {
        let o = parse(
            "# a quad\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nf 1/1/1 2//1 3/2 -1\ng x\n",
        )
        .unwrap();
        assert_eq!(o.positions.len(), 4);
        assert_eq!(o.triangles, vec![[0, 1, 2], [0, 2, 3]]);
        assert_eq!(o.lines, vec![7, 7]);
    }

    #[test]
    fn errors_name_the_line() {
        let e = parse("v 0 0 0\nv 1 0 0\nf 1 2 3\n").unwrap_err();
        assert_eq!(e.line, 3);
        assert!(e.message.contains("not defined yet"), "{e}");
        assert_eq!(parse("v 0 0\n").unwrap_err().line, 1);
        assert_eq!(parse("v 0 0 x\n").unwrap_err().line, 1);
        assert_eq!(parse("\n\nf 1 2\n").unwrap_err().line, 3);
        assert_eq!(parse("v 0 0 0\nf 0 1 1\n").unwrap_err().line, 2);
        assert_eq!(parse("v 0 0 0\nf -2 -1 -1\n").unwrap_err().line, 2);
        assert_eq!(parse("v 0 0 0\nv 1 0 0\nf 1 2 1\n").unwrap_err().line, 3);
        assert_eq!(parse("curv 0 1 2\n").unwrap_err().line, 1);
    }

    #[test]
    fn normalize_fits_the_unit_cube() {
        let mut o = parse("v 1 1 1\nv 5 2 1\nv 3 3 2\n").unwrap();
        o.normalize();
        assert_eq!(o.positions[0], [-1.0, -0.5, -0.25]);
        assert_eq!(o.positions[1], [1.0, 0.0, -0.25]);
    }
}
