//! Command-line parsing and the two commands.

use std::io::Write as _;
use std::path::{Path, PathBuf};

use crate::bake::{self, BakeOptions};
use crate::scene::WeightingSpec;
use crate::Error;

/// The usage text.
pub const USAGE: &str = "\
microshade: render scene files with the microshade fixed-point rasterizer, bake meshes

USAGE:
    microshade render SCENE.toml [-o OUT.png]
        Renders the scene (TOML keys mapping to OpenGL 1.x fixed-function state, see
        cli/README.md) to an RGB8 PNG. OUT defaults to SCENE with the extension .png.

    microshade bake MESH.obj --crease DEG [--name NAME] [-o OUT.rs]
                    [--weighting unit|area|angle] [--normalize]
        Writes the mesh as `const` Rust data (positions, normals, triangles) in the
        library's formats, normals computed with the crease angle DEG. NAME defaults to the
        file stem in upper case, OUT to standard output, the weighting to angle.

    microshade help | --help | -h

EXIT CODES:
    0 success, 1 scene or file error, 2 usage error
";

/// Parsed command-line arguments: positionals and `--flag value` options.
struct Args {
    positional: Vec<String>,
    options: Vec<(String, Option<String>)>,
}

/// Options that take a value.
const VALUED: [&str; 5] = ["-o", "--output", "--crease", "--name", "--weighting"];
/// Options that don't.
const FLAGS: [&str; 1] = ["--normalize"];

fn parse_args(args: &[String], allowed: &[&str]) -> Result<Args, Error> {
    let mut a = Args {
        positional: Vec::new(),
        options: Vec::new(),
    };
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        if arg.starts_with('-') && arg.len() > 1 {
            let (flag, inline) = match arg.split_once('=') {
                Some((f, v)) if f.starts_with("--") => (f.to_string(), Some(v.to_string())),
                _ => (arg.clone(), None),
            };
            if !allowed.contains(&flag.as_str()) {
                return Err(Error::usage(format!("unknown option `{flag}`")));
            }
            if a.options
                .iter()
                .any(|(f, _)| canonical(f) == canonical(&flag))
            {
                return Err(Error::usage(format!("option `{flag}` given twice")));
            }
            if VALUED.contains(&flag.as_str()) {
                let v = match inline {
                    Some(v) => v,
                    None => it
                        .next()
                        .cloned()
                        .ok_or_else(|| Error::usage(format!("option `{flag}` needs a value")))?,
                };
                a.options.push((flag, Some(v)));
            } else if FLAGS.contains(&flag.as_str()) {
                if inline.is_some() {
                    return Err(Error::usage(format!("option `{flag}` takes no value")));
                }
                a.options.push((flag, None));
            }
        } else {
            a.positional.push(arg.clone());
        }
    }
    Ok(a)
}

fn canonical(flag: &str) -> &str {
    if flag == "--output" {
        "-o"
    } else {
        flag
    }
}

impl Args {
    fn get(&self, flag: &str) -> Option<&str> {
        self.options
            .iter()
            .find(|(f, _)| canonical(f) == flag)
            .and_then(|(_, v)| v.as_deref())
    }

    fn has(&self, flag: &str) -> bool {
        self.options.iter().any(|(f, _)| f == flag)
    }

    fn one_input(&self, what: &str) -> Result<PathBuf, Error> {
        match self.positional.as_slice() {
            [p] => Ok(PathBuf::from(p)),
            [] => Err(Error::usage(format!("missing the {what} argument"))),
            [_, extra, ..] => Err(Error::usage(format!("unexpected argument `{extra}`"))),
        }
    }
}

/// Runs the tool with `args` (without the program name).
pub fn run(args: &[String]) -> Result<(), Error> {
    let Some((cmd, rest)) = args.split_first() else {
        return Err(Error::usage("missing command (render or bake)"));
    };
    match cmd.as_str() {
        "render" => render(rest),
        "bake" => bake_cmd(rest),
        "help" | "--help" | "-h" => {
            print!("{USAGE}");
            Ok(())
        }
        other => Err(Error::usage(format!(
            "unknown command `{other}` (expected render or bake)"
        ))),
    }
}

fn render(args: &[String]) -> Result<(), Error> {
    let a = parse_args(args, &["-o", "--output"])?;
    let scene_path = a.one_input("SCENE.toml")?;
    let out = match a.get("-o") {
        Some(o) => PathBuf::from(o),
        None => scene_path.with_extension("png"),
    };
    let (scene, mesh) = crate::load_scene(&scene_path)?;
    let (image, stats) = crate::render::render(&scene, &mesh)
        .map_err(|e| Error::input(format!("{}: {e}", scene_path.display())))?;
    image.save_png(&out)?;
    println!(
        "{}: {}×{}, {} triangles ({} rasterized, {} culled, {} clipped, {} outside)",
        out.display(),
        image.width,
        image.height,
        stats.triangles,
        stats.rasterized,
        stats.culled,
        stats.clipped,
        stats.rejected
    );
    Ok(())
}

fn bake_cmd(args: &[String]) -> Result<(), Error> {
    let a = parse_args(
        args,
        &[
            "-o",
            "--output",
            "--crease",
            "--name",
            "--weighting",
            "--normalize",
        ],
    )?;
    let path = a.one_input("MESH.obj")?;
    let crease = a
        .get("--crease")
        .ok_or_else(|| Error::usage("bake needs --crease DEG (0 = faceted, 180 = all smooth)"))?;
    let crease: f32 = crease
        .parse()
        .ok()
        .filter(|c: &f32| (0.0..=180.0).contains(c))
        .ok_or_else(|| {
            Error::usage(format!(
                "--crease takes an angle in 0..=180 degrees, got `{crease}`"
            ))
        })?;
    let weighting = match a.get("--weighting") {
        None | Some("angle") => WeightingSpec::Angle,
        Some("unit") => WeightingSpec::Unit,
        Some("area") => WeightingSpec::Area,
        Some(w) => {
            return Err(Error::usage(format!(
                "--weighting takes unit, area or angle, got `{w}`"
            )))
        }
    };
    let file_name = path
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let stem = Path::new(&file_name)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let name = match a.get("--name") {
        Some(n) if bake::valid_name(n) => n.to_string(),
        Some(n) => {
            return Err(Error::usage(format!(
                "--name `{n}` is not an upper-case Rust identifier (A-Z, 0-9, _)"
            )))
        }
        None => bake::default_name(&stem),
    };
    let opts = BakeOptions {
        crease,
        name,
        weighting,
        normalize: a.has("--normalize"),
    };
    let obj = crate::meshdata::read_obj(&path).map_err(Error::input)?;
    let text = bake::bake(&obj, &file_name, &opts)
        .map_err(|e| Error::input(format!("{}: {e}", path.display())))?;
    match a.get("-o") {
        Some(o) => {
            std::fs::write(o, text).map_err(|e| Error::input(format!("cannot write `{o}`: {e}")))?
        }
        None => std::io::stdout()
            .write_all(text.as_bytes())
            .map_err(|e| Error::input(format!("cannot write to standard output: {e}")))?,
    }
    Ok(())
}
