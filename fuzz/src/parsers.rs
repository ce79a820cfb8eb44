//! The command-line tool's readers on arbitrary text: the OBJ reader (and the mesh built from
//! what it accepts, crease normals included) and the scene parser (and, for scenes it accepts,
//! the mesh and a small render). No panic; every error names a line of the text; what is
//! accepted is consistent.
//!
//! Scenes whose mesh is an OBJ file are parsed but not built: the path is the fuzzer's, and
//! reading whatever it names (`/dev/zero`) is the tool's file handling, not its parser.

use microshade::geometry::normals::Weighting;
use microshade_cli::meshdata;
use microshade_cli::obj;
use microshade_cli::scene::{MeshSource, Scene, MAX_LIGHTS, MAX_SIDE};
use std::path::Path;

/// What the readers did, summed.
#[derive(Clone, Copy, Debug, Default)]
pub struct Report {
    /// Inputs accepted.
    pub accepted: u32,
    /// Inputs refused with an error.
    pub refused: u32,
    /// Meshes built from accepted inputs.
    pub meshes: u32,
    /// Scenes rendered.
    pub rendered: u32,
}

impl Report {
    /// Adds another report.
    pub fn add(&mut self, o: &Report) {
        self.accepted += o.accepted;
        self.refused += o.refused;
        self.meshes += o.meshes;
        self.rendered += o.rendered;
    }
}

fn lines(text: &str) -> usize {
    text.lines().count().max(1)
}

/// The OBJ reader on `data` (as UTF-8, invalid sequences replaced).
pub fn obj(data: &[u8]) -> Report {
    let mut rep = Report::default();
    let text = String::from_utf8_lossy(data);
    let n = lines(&text);
    match obj::parse(&text) {
        Err(e) => {
            assert!((1..=n).contains(&e.line), "error at line {} of {n}", e.line);
            rep.refused = 1;
        }
        Ok(o) => {
            rep.accepted = 1;
            assert_eq!(o.lines.len(), o.triangles.len());
            assert!(
                o.lines.iter().all(|l| (1..=n).contains(l)),
                "lines {:?}",
                o.lines
            );
            assert!(o.positions.iter().flatten().all(|c| c.is_finite()));
            for t in &o.triangles {
                assert!(t.iter().all(|&i| i < o.positions.len()), "triangle {t:?}");
            }
            // The options from the input's length, so that every input picks one.
            let normalize = data.len().is_multiple_of(2);
            let crease = [0.0, 30.0, 89.5, 180.0][data.len() / 2 % 4];
            let weighting = [Weighting::Unit, Weighting::Area, Weighting::Angle][data.len() % 3];
            if let Ok(m) = meshdata::from_obj(&o, normalize, crease, weighting) {
                rep.meshes = 1;
                assert_eq!(m.positions.len(), m.normals.len());
                m.mesh().expect("a built mesh is valid");
            }
        }
    }
    rep
}

/// The scene parser on `data`; for accepted scenes with a shape or inline triangles, the mesh
/// and a render at most 24 × 24 pixels.
pub fn scene(data: &[u8]) -> Report {
    let mut rep = Report::default();
    let text = String::from_utf8_lossy(data);
    let n = lines(&text);
    let base = Path::new("/nonexistent/microshade-fuzz");
    let mut s = match Scene::parse(&text, base) {
        Err(e) => {
            if let Some((l, c)) = e.position {
                assert!(
                    (1..=n + 1).contains(&l) && c >= 1,
                    "error at {l}:{c} of {n} lines"
                );
            }
            rep.refused = 1;
            return rep;
        }
        Ok(s) => s,
    };
    rep.accepted = 1;
    assert!((1..=MAX_SIDE).contains(&s.image.width));
    assert!((1..=MAX_SIDE).contains(&s.image.height));
    assert!(s.lights.len() <= MAX_LIGHTS);
    assert!(s.perspective_step <= 8);
    if matches!(s.mesh.source, MeshSource::Obj { .. }) {
        return rep;
    }
    let Ok(mesh) = meshdata::build(&s.mesh, base) else {
        return rep;
    };
    rep.meshes = 1;
    mesh.mesh().expect("a built mesh is valid");
    s.image.width = s.image.width.min(24);
    s.image.height = s.image.height.min(24);
    if let Ok((img, stats)) = microshade_cli::render::render(&s, &mesh) {
        rep.rendered = 1;
        assert_eq!(
            img.pixels.len(),
            usize::from(img.width) * usize::from(img.height)
        );
        assert_eq!(stats.triangles as usize, mesh.triangles.len());
    }
    rep
}
