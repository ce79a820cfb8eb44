//! `microshade bake`: an OBJ mesh as `const` Rust data in the library's formats.

use std::fmt::Write as _;

use crate::meshdata::{self, MeshData};
use crate::obj::Obj;
use crate::scene::WeightingSpec;

/// What to bake.
#[derive(Clone, Debug, PartialEq)]
pub struct BakeOptions {
    /// Crease angle in degrees, 0..=180, for the library's crease normals; `None` takes the
    /// file's own `vn` normals.
    pub crease: Option<f32>,
    /// The constants' prefix (`NAME_POSITIONS`, …): an upper-case Rust identifier.
    pub name: String,
    /// Face weighting for crease normals.
    pub weighting: WeightingSpec,
    /// Centre and scale into `[-1, 1]³` first.
    pub normalize: bool,
}

/// The default constant prefix for a mesh file: its stem in upper case, other characters
/// than letters and digits replaced by `_` (and a leading `_` before a digit).
pub fn default_name(file_stem: &str) -> String {
    let mut s: String = file_stem
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_uppercase()
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() || s.starts_with(|c: char| c.is_ascii_digit()) {
        s.insert(0, '_');
    }
    s
}

/// Whether `name` is an upper-case identifier usable as the constants' prefix.
pub fn valid_name(name: &str) -> bool {
    let mut chars = name.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_uppercase() || c == '_')
        && chars.all(|c| c.is_ascii_uppercase() || c.is_ascii_digit() || c == '_')
        && name != "_"
}

/// A file name as it may appear in a Rust comment: ASCII printable characters and letters or
/// digits of any script as they are, everything else escaped as in a Rust string (`\n`,
/// `\u{202e}`), bytes that are not UTF-8 as `\xff`. No line break, no bidirectional control
/// (which rustc rejects in comments) and nothing the reader cannot see survives.
pub fn comment_text(name: &[u8]) -> String {
    let mut out = String::new();
    for chunk in name.utf8_chunks() {
        for c in chunk.valid().chars() {
            if c == '\\' {
                out.push_str("\\\\");
            } else if (' '..='~').contains(&c) || c.is_alphanumeric() {
                out.push(c);
            } else {
                out.extend(c.escape_default());
            }
        }
        for b in chunk.invalid() {
            out.push_str(&format!("\\x{b:02x}"));
        }
    }
    out
}

/// `word` quoted for a POSIX shell, on one line: bare if it needs no quoting, in single
/// quotes if it is plain text, else in `$'…'` (POSIX.1-2024, bash, zsh, ksh) with every byte
/// outside printable ASCII and letters written `\xHH`, so that the line can be pasted back.
pub fn shell_quote(word: &[u8]) -> String {
    let bare = |b: &u8| b.is_ascii_alphanumeric() || b"._-+,/:=@%".contains(b);
    if !word.is_empty() && word.iter().all(bare) {
        return String::from_utf8_lossy(word).into_owned();
    }
    let plain = std::str::from_utf8(word).ok().filter(|s| {
        s.chars()
            .all(|c| (' '..='~').contains(&c) || c.is_alphanumeric())
    });
    if let Some(s) = plain {
        return format!("'{}'", s.replace('\'', "'\\''"));
    }
    let mut out = String::from("$'");
    for chunk in word.utf8_chunks() {
        for c in chunk.valid().chars() {
            match c {
                '\'' => out.push_str("\\'"),
                '\\' => out.push_str("\\\\"),
                c if (' '..='~').contains(&c) || c.is_alphanumeric() => out.push(c),
                c => {
                    let mut buf = [0u8; 4];
                    for b in c.encode_utf8(&mut buf).bytes() {
                        out.push_str(&format!("\\x{b:02x}"));
                    }
                }
            }
        }
        for b in chunk.invalid() {
            out.push_str(&format!("\\x{b:02x}"));
        }
    }
    out.push('\'');
    out
}

/// The mesh `bake` writes: the OBJ (optionally normalized) with crease normals, or with its
/// own.
pub fn bake_mesh(obj: &Obj, opts: &BakeOptions) -> Result<MeshData, String> {
    match opts.crease {
        Some(c) => meshdata::from_obj(obj, opts.normalize, c, opts.weighting.to_lib()),
        None => meshdata::from_obj_normals(obj, opts.normalize),
    }
}

/// The Rust source for `obj` (read from a file named `source_name`, any bytes): deterministic,
/// a function of the file's content, its name and the options only. The name reaches the
/// output only escaped ([`comment_text`], [`shell_quote`]); the other text is the tool's own.
pub fn bake(obj: &Obj, source_name: &[u8], opts: &BakeOptions) -> Result<String, String> {
    if !valid_name(&opts.name) {
        return Err(format!(
            "--name `{}` is not an upper-case Rust identifier (A-Z, 0-9, _)",
            opts.name
        ));
    }
    if let Some(c) = opts.crease.filter(|c| !(0.0..=180.0).contains(c)) {
        return Err(format!("--crease must be in 0..=180 degrees, got {c}"));
    }
    let m = bake_mesh(obj, opts)?;
    Ok(source(&m, obj, source_name, opts))
}

fn source(m: &MeshData, obj: &Obj, file_name: &[u8], opts: &BakeOptions) -> String {
    let name = &opts.name;
    let source_name = comment_text(file_name);
    let command_name = shell_quote(file_name);
    let (nv, nt) = (m.positions.len(), m.triangles.len());
    let normalize = if opts.normalize { " --normalize" } else { "" };
    let normalized = if opts.normalize {
        ", normalized into [-1, 1]³"
    } else {
        ""
    };
    // The crease form is unchanged from before file normals existed: baked files stay valid.
    let (normals, options, split) = match opts.crease {
        Some(c) => (
            format!("crease {c}°, {} weighting", opts.weighting.name()),
            format!(
                "--crease {c} --name {name} --weighting {}",
                opts.weighting.name()
            ),
            "after splitting at creases",
        ),
        None => (
            "the file's own normals".to_string(),
            format!("--normals file --name {name}"),
            "(distinct position and normal pairs)",
        ),
    };
    let what = format!("`{source_name}`{normalized}, {normals}");
    let convexity = crate::convex::closed_convex(&m.positions, &m.triangles);
    // Only a closed convex mesh gets the declaration: other files stay as they were.
    let (declare, convex_note) = if convexity.is_closed_convex() {
        (
            ".declare_closed_convex()",
            format!(
                "//
                 // Closed and convex (every edge shared by two triangles in opposite directions;
                 // no vertex more than 4/65536 in front of a face's plane, the worst {:.2e}): drawn
                 // alone with back-face culling it needs no depth test. Hence the
                 // `declare_closed_convex()` above; draw it with `depth_test = false` and a
                 // one-row `DepthBuffer::shared_row` instead of a depth buffer.
",
                convexity.worst
            ),
        )
    } else {
        ("", String::new())
    };
    let mut s = String::new();
    let _ = writeln!(
        s,
        "// Generated by `microshade bake` from `{source_name}`: do not edit. Regenerate with\n\
         //     microshade bake {command_name} {options}{normalize}\n\
         // {} OBJ vertices and {} triangles; {nv} vertices {split}.\n\
         //\n\
         // `include!` this file, then build the mesh (`Mesh::new` is a `const fn`):\n\
         //     const {name}: microshade::geometry::Mesh<'static> =\n\
         //         match microshade::geometry::Mesh::new(&{name}_POSITIONS, &{name}_NORMALS, &{name}_TRIANGLES) {{\n\
         //             Ok(m) => m{declare},\n\
         //             Err(_) => panic!(\"invalid mesh\"),\n\
         //         }};\n{convex_note}",
        obj.positions.len(),
        obj.triangles.len(),
    );
    let vec3 = |s: &mut String, v: &microshade::math::Vec3| {
        let _ = writeln!(
            s,
            "    microshade::math::Vec3::from_bits({}, {}, {}),",
            v.x.to_bits(),
            v.y.to_bits(),
            v.z.to_bits()
        );
    };
    let _ = writeln!(
        s,
        "/// Vertex positions of `{name}` (16.16 bit patterns, 1.0 = 65536): {nv} vertices from\n\
         /// {what}. Generated by `microshade bake`.\n\
         pub const {name}_POSITIONS: [microshade::math::Vec3; {nv}] = ["
    );
    for p in &m.positions {
        vec3(&mut s, p);
    }
    s.push_str("];\n\n");
    let _ = writeln!(
        s,
        "/// Unit vertex normals of `{name}` (16.16), one per position: {what}.\n\
         /// Generated by `microshade bake`.\n\
         pub const {name}_NORMALS: [microshade::math::Vec3; {nv}] = ["
    );
    for n in &m.normals {
        vec3(&mut s, n);
    }
    s.push_str("];\n\n");
    let _ = writeln!(
        s,
        "/// Triangles of `{name}` ({nt}, counter-clockwise seen from the front), indices into\n\
         /// `{name}_POSITIONS` and `{name}_NORMALS`. Generated by `microshade bake`.\n\
         pub const {name}_TRIANGLES: [[u16; 3]; {nt}] = ["
    );
    for t in &m.triangles {
        let _ = writeln!(s, "    [{}, {}, {}],", t[0], t[1], t[2]);
    }
    s.push_str("];\n");
    if convexity.is_closed_convex() {
        let _ = writeln!(
            s,
            "\n/// `{name}` is closed and convex (checked by `microshade bake`): drawn alone with\n\
             /// back-face culling it needs no depth test.\n\
             pub const {name}_CLOSED_CONVEX: bool = true;"
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names() {
        assert_eq!(default_name("teapot"), "TEAPOT");
        assert_eq!(default_name("my-mesh.v2"), "MY_MESH_V2");
        assert_eq!(default_name("3d"), "_3D");
        assert!(valid_name("TEAPOT_2"));
        assert!(!valid_name("teapot"));
        assert!(!valid_name("2X"));
        assert!(!valid_name(""));
    }

    #[test]
    fn names_in_comments_and_commands() {
        assert_eq!(comment_text(b"teapot.obj"), "teapot.obj");
        assert_eq!(
            comment_text("t\u{e9}a pot.obj".as_bytes()),
            "t\u{e9}a pot.obj"
        );
        assert_eq!(comment_text(b"a\nb\r\\\xff"), "a\\nb\\r\\\\\\xff");
        assert_eq!(comment_text("x\u{202e}y".as_bytes()), "x\\u{202e}y");
        assert_eq!(shell_quote(b"teapot.obj"), "teapot.obj");
        assert_eq!(shell_quote(b"my mesh's.obj"), "'my mesh'\\''s.obj'");
        assert_eq!(shell_quote(b"$(rm x).obj"), "'$(rm x).obj'");
        assert_eq!(shell_quote(b"a\nb'\xff"), "$'a\\x0ab\\'\\xff'");
        assert_eq!(shell_quote(b""), "''");
    }
}
