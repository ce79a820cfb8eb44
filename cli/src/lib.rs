//! The host command-line tool for microshade, as a library: scene files (TOML keys mapping to
//! OpenGL 1.x fixed-function state), an OBJ reader, mesh building with the library's crease
//! normals and procedural shapes, rendering through the library's immediate-mode
//! [`Context`](microshade::gl::Context), PNG output, and `bake` (an OBJ mesh as `const` Rust
//! data). The `microshade` binary is [`cli::run`].

pub mod bake;
pub mod cli;
pub mod convex;
pub mod image;
pub mod meshdata;
pub mod obj;
pub mod render;
pub mod scene;

use std::fmt;

/// What went wrong, and which exit code it gives.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Error {
    /// Bad command-line arguments (exit code 2).
    Usage(String),
    /// A scene, mesh or file problem (exit code 1).
    Input(String),
}

impl Error {
    /// A usage error.
    pub fn usage(m: impl Into<String>) -> Self {
        Error::Usage(m.into())
    }

    /// An input error.
    pub fn input(m: impl Into<String>) -> Self {
        Error::Input(m.into())
    }

    /// The process exit code: 2 for usage errors, 1 for the others.
    pub fn exit_code(&self) -> i32 {
        match self {
            Error::Usage(_) => 2,
            Error::Input(_) => 1,
        }
    }

    /// The message.
    pub fn message(&self) -> &str {
        match self {
            Error::Usage(m) | Error::Input(m) => m,
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.message())
    }
}

impl std::error::Error for Error {}

/// Reads a scene file and builds its mesh: everything `render` needs.
pub fn load_scene(path: &std::path::Path) -> Result<(scene::Scene, meshdata::MeshData), Error> {
    let s = scene::Scene::load(path)?;
    let m = meshdata::build(&s.mesh, &s.base_dir)
        .map_err(|e| Error::input(format!("{}: {e}", path.display())))?;
    Ok((s, m))
}
