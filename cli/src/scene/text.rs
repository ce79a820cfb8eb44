//! Scene text: read with a bound on its size, and errors located in it (line, column, and the
//! token at fault, never more of the file).

use std::fmt;
use std::path::Path;

/// A scene file that could not be read: where, and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SceneError {
    /// The key path (`light[1].spot_cutoff`), empty for syntax errors.
    pub key: String,
    /// 1-based line and column, if known.
    pub position: Option<(usize, usize)>,
    /// What is wrong.
    pub message: String,
    /// The offending token, quoted and shortened (never the whole line: the file may be
    /// anything the path leads to), if known.
    pub token: Option<String>,
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some((l, c)) = self.position {
            write!(f, "{l}:{c}: ")?;
        }
        if !self.key.is_empty() {
            write!(f, "key `{}`: ", self.key)?;
        }
        write!(f, "{}", self.message)?;
        if let Some(t) = &self.token {
            write!(f, " (at {t})")?;
        }
        Ok(())
    }
}

/// 1-based line and column of byte `at` in `text`.
pub(super) fn line_col(text: &str, at: usize) -> (usize, usize) {
    let mut at = at.min(text.len());
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    let line_start = text[..at].rfind('\n').map_or(0, |i| i + 1);
    let line = text[..at].matches('\n').count() + 1;
    (line, text[line_start..at].chars().count() + 1)
}

/// Where an error is, and the token there (on its line only).
pub(super) fn locate(text: &str, span: std::ops::Range<usize>) -> ((usize, usize), Option<String>) {
    let pos = line_col(text, span.start);
    let start = span.start.min(text.len());
    let end = span.end.clamp(start, text.len());
    let token = text
        .get(start..end)
        .and_then(|t| t.lines().next())
        .map(str::trim)
        .filter(|t| !t.is_empty())
        .map(crate::obj::quote);
    (pos, token)
}

/// The span of the value at `path` (serde's key path), from a second, spanned parse of the
/// same text: serde reports an error inside an array element at the whole array.
pub(super) fn value_span(
    text: &str,
    path: &serde_path_to_error::Path,
) -> Option<std::ops::Range<usize>> {
    use serde_path_to_error::Segment;
    use toml::de::{DeTable, DeValue};
    let doc = DeTable::parse(text).ok()?;
    let mut span = doc.span();
    let mut value = DeValue::Table(doc.into_inner());
    for seg in path.iter() {
        let next = match (seg, &value) {
            (Segment::Map { key }, DeValue::Table(t)) => t
                .iter()
                .find(|(k, _)| k.get_ref().as_ref() == key.as_str())
                .map(|(_, v)| v.clone()),
            (Segment::Seq { index }, DeValue::Array(a)) => a.get(*index).cloned(),
            _ => None,
        }?;
        span = next.span();
        value = next.into_inner();
    }
    Some(span)
}

/// The byte offset of each element of `mesh.triangles`.
pub(super) fn triangle_offsets(text: &str) -> Option<Vec<usize>> {
    use toml::de::{DeTable, DeValue};
    fn get<'i>(t: &DeTable<'i>, key: &str) -> Option<DeValue<'i>> {
        t.iter()
            .find(|(k, _)| k.get_ref().as_ref() == key)
            .map(|(_, v)| v.get_ref().clone())
    }
    let doc = DeTable::parse(text).ok()?;
    let DeValue::Table(mesh) = get(doc.get_ref(), "mesh")? else {
        return None;
    };
    let DeValue::Array(tris) = get(&mesh, "triangles")? else {
        return None;
    };
    Some(tris.iter().map(|v| v.span().start).collect())
}

/// Most bytes a scene file may have: far more than 65536 inline vertices take.
pub const MAX_SCENE_BYTES: u64 = 16 << 20;

/// A text file of at most `max` bytes (read no further, whatever the path leads to), UTF-8.
/// The error starts with `:` and the position, or `: ` and the reason, to follow the path.
pub(super) fn read_text(path: &Path, max: u64) -> Result<String, String> {
    use std::io::Read as _;
    let file = std::fs::File::open(path).map_err(|e| format!(": cannot read scene file: {e}"))?;
    let mut bytes = Vec::new();
    file.take(max + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| format!(": cannot read scene file: {e}"))?;
    if bytes.len() as u64 > max {
        return Err(format!(
            ": the scene file is longer than {max} bytes (is it a scene file?)"
        ));
    }
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let bytes = e.as_bytes();
        let before = &bytes[..at];
        let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
        let col = at
            - before
                .iter()
                .rposition(|&b| b == b'\n')
                .map_or(0, |i| i + 1)
            + 1;
        format!(
            ":{line}:{col}: byte 0x{:02x} is not UTF-8 (TOML files are UTF-8 text, \
             comments too)",
            bytes[at]
        )
    })
}
