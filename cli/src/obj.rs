//! A Wavefront OBJ reader for triangle meshes: `v`, `vn` and `f` lines.
//!
//! Polygons are fan-triangulated (`f a b c d` gives `a b c` and `a c d`), face corners may be
//! written `v`, `v/vt`, `v/vt/vn` or `v//vn`, and indices may be negative (relative to the
//! vertices or normals defined so far, `-1` being the last). Texture coordinates, groups,
//! objects, smoothing groups, materials, lines and points are skipped; any other statement is
//! an error, so that unsupported geometry (free-form curves and surfaces) is not silently lost.
//! Every error names its line.
//!
//! The reader streams: it holds one line at a time and stops at the first limit it meets
//! ([`Limits`]), so an endless or huge file (`/dev/zero`, a 200 MB scan) costs neither memory
//! nor much time before it is refused. Text is checked for UTF-8 only where it is read: a
//! comment may hold any bytes.

use std::fmt;
use std::io::{BufRead, Read};

/// Bounds on what one file may hold. A mesh the library accepts fits far inside the defaults.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limits {
    /// Bytes in the whole file.
    pub bytes: u64,
    /// Bytes in one line.
    pub line: usize,
    /// `v` statements: the library indexes vertices with `u16`.
    pub vertices: usize,
    /// `vn` statements (a file may give a normal per corner).
    pub normals: usize,
    /// Triangles after fan triangulation.
    pub triangles: usize,
}

impl Limits {
    /// 64 MiB, 64 KiB lines, 65536 vertices, 262144 normals and triangles (a closed mesh
    /// has about twice as many triangles as vertices).
    pub const DEFAULT: Limits = Limits {
        bytes: 64 << 20,
        line: 64 << 10,
        vertices: 65536,
        normals: 4 * 65536,
        triangles: 4 * 65536,
    };
}

/// A triangle mesh as read from an OBJ file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Obj {
    /// Vertex positions, in file order.
    pub positions: Vec<[f64; 3]>,
    /// For each position, the 1-based line of its `v` statement.
    pub position_lines: Vec<usize>,
    /// `vn` normals as written (not normalized), in file order.
    pub normals: Vec<[f64; 3]>,
    /// For each normal, the 1-based line of its `vn` statement.
    pub normal_lines: Vec<usize>,
    /// Triangles (0-based indices into `positions`), after fan triangulation.
    pub triangles: Vec<[usize; 3]>,
    /// For each triangle, its corners' indices into `normals` if its face gives them.
    pub triangle_normals: Vec<Option<[usize; 3]>>,
    /// For each triangle, the 1-based line of the `f` statement it comes from.
    pub lines: Vec<usize>,
}

impl Obj {
    /// Whether every face gives a normal for each corner.
    pub fn has_normals(&self) -> bool {
        !self.triangle_normals.is_empty() && self.triangle_normals.iter().all(Option::is_some)
    }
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
const SKIPPED: [&str; 9] = ["vt", "vp", "g", "o", "s", "usemtl", "mtllib", "l", "p"];

/// A token from the input, fit to be quoted in a message: at most 24 characters, control
/// characters escaped. The file may not be an OBJ file at all (a path mistyped or a symlink
/// to anything), so a message never repeats more of it than the one word at fault.
pub fn quote(token: &str) -> String {
    const MAX: usize = 24;
    let mut s: String = token
        .chars()
        .take(MAX)
        .flat_map(char::escape_debug)
        .collect();
    if token.chars().count() > MAX {
        s.push('…');
    }
    format!("`{s}`")
}

/// Parses OBJ text held in memory (with the default limits).
pub fn parse(text: &str) -> Result<Obj, ObjError> {
    read(text.as_bytes(), Limits::DEFAULT)
}

/// Reads OBJ statements from `input` within `limits`, one line at a time.
pub fn read<R: BufRead>(mut input: R, limits: Limits) -> Result<Obj, ObjError> {
    let mut obj = Obj::default();
    let mut buf = Vec::new();
    let mut total: u64 = 0;
    let mut line = 0usize;
    loop {
        buf.clear();
        // One byte past the line limit tells a too-long line from one that just fits.
        let take = limits.line as u64 + 1;
        let n = (&mut input)
            .take(take)
            .read_until(b'\n', &mut buf)
            .map_err(|e| ObjError {
                line: line + 1,
                message: format!("cannot read: {e}"),
            })?;
        if n == 0 {
            return Ok(obj);
        }
        line += 1;
        total += n as u64;
        if total > limits.bytes {
            return Err(ObjError {
                line,
                message: format!(
                    "the file is longer than {} bytes, more than a mesh of 65536 vertices needs",
                    limits.bytes
                ),
            });
        }
        if buf.len() > limits.line && buf.last() != Some(&b'\n') {
            return Err(ObjError {
                line,
                message: format!("the line is longer than {} bytes", limits.line),
            });
        }
        statement(&mut obj, &buf, line, &limits).map_err(|message| ObjError { line, message })?;
    }
}

/// One line: its statement (if any) added to `obj`.
fn statement(obj: &mut Obj, raw: &[u8], line: usize, limits: &Limits) -> Result<(), String> {
    let content = match raw.iter().position(|&b| b == b'#') {
        Some(i) => &raw[..i],
        None => raw,
    };
    let content = std::str::from_utf8(content).map_err(|e| {
        format!(
            "byte 0x{:02x} at column {} is not UTF-8 text",
            content[e.valid_up_to()],
            e.valid_up_to() + 1
        )
    })?;
    let mut words = content.split_whitespace();
    let Some(keyword) = words.next() else {
        return Ok(());
    };
    match keyword {
        "v" => {
            if obj.positions.len() >= limits.vertices {
                return Err(format!(
                    "more than {} vertices: microshade indexes vertices with u16",
                    limits.vertices
                ));
            }
            let p = coordinates(words, "v", true)?;
            obj.positions.push(p);
            obj.position_lines.push(line);
        }
        "vn" => {
            if obj.normals.len() >= limits.normals {
                return Err(format!("more than {} normals", limits.normals));
            }
            let n = coordinates(words, "vn", false)?;
            obj.normals.push(n);
            obj.normal_lines.push(line);
        }
        "f" => face(obj, words, line, limits)?,
        k if SKIPPED.contains(&k) => {}
        k if k.len() <= 16 && k.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'_') => {
            return Err(format!(
                "unsupported OBJ statement `{k}` (only v, vn and f are read; vt, vp, g, o, s, \
                 usemtl, mtllib, l and p are skipped)"
            ))
        }
        // Not even shaped like a keyword: likely not an OBJ file at all, so none of it is
        // repeated.
        _ => {
            return Err(
                "the line does not start with an OBJ statement (is this an OBJ file?)".into(),
            )
        }
    }
    Ok(())
}

/// `x y z` (and `w` for positions, divided out).
fn coordinates<'a>(
    words: impl Iterator<Item = &'a str>,
    what: &str,
    homogeneous: bool,
) -> Result<[f64; 3], String> {
    let mut p = [0.0f64, 0.0, 0.0, 1.0];
    let most = if homogeneous { 4 } else { 3 };
    let mut count = 0;
    for c in words {
        if count == most {
            count += 1;
            break;
        }
        p[count] = c
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("{} is not a finite number", quote(c)))?;
        count += 1;
    }
    if !(3..=most).contains(&count) {
        let optional = if homogeneous {
            " (and an optional w)"
        } else {
            ""
        };
        return Err(format!(
            "a `{what}` statement takes 3 coordinates{optional}, found {}",
            if count > most {
                format!("more than {most}")
            } else {
                count.to_string()
            }
        ));
    }
    if p[3] == 0.0 {
        return Err("vertex with w = 0".into());
    }
    Ok([p[0] / p[3], p[1] / p[3], p[2] / p[3]])
}

/// A 1-based or negative (relative) OBJ index into `count` items defined so far.
fn index(word: &str, text: &str, count: usize, what: &str) -> Result<usize, String> {
    let v: i64 = text.parse().map_err(|_| {
        format!(
            "{} is not a vertex index (expected v, v/vt, v/vt/vn or v//vn)",
            quote(word)
        )
    })?;
    let resolved = if v > 0 {
        usize::try_from(v - 1).unwrap_or(usize::MAX)
    } else if v < 0 {
        let back = usize::try_from(v.unsigned_abs()).unwrap_or(usize::MAX);
        if back > count {
            return Err(format!(
                "relative {what} index {v} reaches before the first one ({count} defined so far)"
            ));
        }
        count - back
    } else {
        return Err(format!("{what} index 0 (OBJ indices start at 1)"));
    };
    if resolved >= count {
        return Err(format!(
            "{what} index {v} refers to a {what} not defined yet ({count} defined so far)"
        ));
    }
    Ok(resolved)
}

fn face<'a>(
    obj: &mut Obj,
    words: impl Iterator<Item = &'a str>,
    line: usize,
    limits: &Limits,
) -> Result<(), String> {
    let mut corners = Vec::new();
    let mut normals = Vec::new();
    for word in words {
        let mut parts = word.split('/');
        let v = parts.next().unwrap_or("");
        let _vt = parts.next();
        let vn = parts.next().filter(|s| !s.is_empty());
        if parts.next().is_some() {
            return Err(format!(
                "{} is not a face corner (expected v, v/vt, v/vt/vn or v//vn)",
                quote(word)
            ));
        }
        corners.push(index(word, v, obj.positions.len(), "vertex")?);
        if let Some(n) = vn {
            normals.push(index(word, n, obj.normals.len(), "normal")?);
        }
    }
    if corners.len() < 3 {
        return Err(format!(
            "a face needs at least 3 vertices, found {}",
            corners.len()
        ));
    }
    if !normals.is_empty() && normals.len() != corners.len() {
        return Err("the face gives normals for some corners but not all".into());
    }
    if obj.triangles.len() + corners.len() - 2 > limits.triangles {
        return Err(format!(
            "more than {} triangles, more than a mesh of 65536 vertices needs",
            limits.triangles
        ));
    }
    for k in 1..corners.len() - 1 {
        let t = [corners[0], corners[k], corners[k + 1]];
        if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
            return Err(format!(
                "the face uses vertex {} twice in one triangle (microshade rejects \
                 triangles that use a vertex twice)",
                if t[0] == t[1] || t[0] == t[2] {
                    t[0] + 1
                } else {
                    t[1] + 1
                }
            ));
        }
        obj.triangles.push(t);
        obj.triangle_normals
            .push((!normals.is_empty()).then(|| [normals[0], normals[k], normals[k + 1]]));
        obj.lines.push(line);
    }
    Ok(())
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
            "# a quad\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nf 1/1/1 2//1 3/2/-1 -1/1/1\ng x\n",
        )
        .unwrap();
        assert_eq!(o.positions.len(), 4);
        assert_eq!(o.position_lines, vec![2, 3, 4, 5]);
        assert_eq!(o.triangles, vec![[0, 1, 2], [0, 2, 3]]);
        assert_eq!(o.triangle_normals, vec![Some([0, 0, 0]); 2]);
        assert!(o.has_normals());
        assert_eq!(o.lines, vec![7, 7]);
    }

    #[test]
    fn errors_name_the_line() {
        let e = parse("v 0 0 0\nv 1 0 0\nf 1 2 3\n").unwrap_err();
        assert_eq!(e.line, 3);
        assert!(e.message.contains("not defined yet"), "{e}");
        assert_eq!(parse("v 0 0\n").unwrap_err().line, 1);
        assert_eq!(parse("v 0 0 x\n").unwrap_err().line, 1);
        assert_eq!(parse("v 0 0 0 1 2\n").unwrap_err().line, 1);
        assert_eq!(parse("\n\nf 1 2\n").unwrap_err().line, 3);
        assert_eq!(parse("v 0 0 0\nf 0 1 1\n").unwrap_err().line, 2);
        assert_eq!(parse("v 0 0 0\nf -2 -1 -1\n").unwrap_err().line, 2);
        assert_eq!(parse("v 0 0 0\nv 1 0 0\nf 1 2 1\n").unwrap_err().line, 3);
        assert_eq!(parse("curv 0 1 2\n").unwrap_err().line, 1);
        let e = parse("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2 3\n").unwrap_err();
        assert_eq!(e.line, 5);
        assert!(e.message.contains("some corners"), "{e}");
        let e = parse("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//1 2//1 3//1\n").unwrap_err();
        assert!(
            e.message.contains("normal index 1 refers to a normal"),
            "{e}"
        );
    }

    #[test]
    fn non_utf8_is_an_error_only_outside_comments() {
        let mut text =
            b"# caf\xe9 in Latin-1\nv 0 0 0\nv 1 0 0 # \xff\xfe\nv 0 1 0\nf 1 2 3\n".to_vec();
        let o = read(&text[..], Limits::DEFAULT).unwrap();
        assert_eq!(o.triangles.len(), 1);
        text.extend_from_slice(b"g caf\xe9\n");
        let e = read(&text[..], Limits::DEFAULT).unwrap_err();
        assert_eq!(e.line, 6);
        assert!(e.message.contains("0xe9 at column 6"), "{e}");
    }

    #[test]
    fn messages_quote_one_short_token() {
        let e = parse("root:x:0:0:root:/root:/bin/bash\n").unwrap_err();
        assert!(!e.message.contains("root"), "{e}");
        let e = parse("v 0 0 0\nWord 1 2\n").unwrap_err();
        assert!(e.message.contains("`Word`"), "a keyword is named: {e}");
        let e = parse("v 1 2 secret-word-that-goes-on-and-on\n").unwrap_err();
        assert!(!e.message.contains("on-and-on"), "{e}");
        let e = parse("v 1 2 a\u{7}b\n").unwrap_err();
        assert!(e.message.contains("`a\\u{7}b`"), "{e}");
    }

    #[test]
    fn limits_stop_the_reader() {
        let small = Limits {
            bytes: 100,
            line: 20,
            vertices: 2,
            normals: 1,
            triangles: 1,
        };
        let e = read(&b"v 0 0 0\nv 0 0 0\nv 0 0 0\n"[..], small).unwrap_err();
        assert_eq!(e.line, 3);
        assert!(e.message.contains("more than 2 vertices"), "{e}");
        let e = read(&b"vn 0 0 1\nvn 0 0 1\n"[..], small).unwrap_err();
        assert_eq!(e.line, 2);
        let e = read(
            &b"v 0 0 0\nv 1 0 0\n# 0123456789012345678901234\n"[..],
            small,
        )
        .unwrap_err();
        assert_eq!(
            (e.line, e.message.as_str()),
            (3, "the line is longer than 20 bytes")
        );
        let e = read(&[b'\n'; 101][..], small).unwrap_err();
        assert_eq!(e.line, 101);
        assert!(e.message.contains("longer than"), "{e}");
        let e = read(
            &b"v 0 0 0\nv 1 0 0\nf 1 2 -1 -2\n"[..],
            Limits { line: 100, ..small },
        );
        assert!(e.unwrap_err().message.contains("more than 1 triangles"));
        // A line of exactly the limit is fine, with or without its newline.
        let exact = format!("#{}\n", "x".repeat(19));
        assert!(read(exact.as_bytes(), small).is_ok());
        assert!(read(&exact.as_bytes()[..20], small).is_ok());
    }

    #[test]
    fn normalize_fits_the_unit_cube() {
        let mut o = parse("v 1 1 1\nv 5 2 1\nv 3 3 2\n").unwrap();
        o.normalize();
        assert_eq!(o.positions[0], [-1.0, -0.5, -0.25]);
        assert_eq!(o.positions[1], [1.0, 0.0, -0.25]);
    }
}
