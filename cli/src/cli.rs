//! Command-line parsing (clap) and the two commands.

use std::ffi::OsString;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::{Args, Parser, Subcommand, ValueEnum};

use crate::bake::{self, BakeOptions};
use crate::render::{Format, Frame};
use crate::scene::WeightingSpec;
use crate::Error;

const EXIT_CODES: &str = "Exit codes: 0 success, 1 scene, mesh or file error, 2 usage error.";

/// microshade: render scene files with the microshade fixed-point rasterizer, bake meshes.
#[derive(Parser, Debug)]
#[command(name = "microshade", version, after_help = EXIT_CODES, subcommand_required = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Render a scene file (TOML keys mapping to OpenGL 1.x fixed-function state, see
    /// cli/README.md) to a PNG.
    #[command(after_help = EXIT_CODES)]
    Render(RenderArgs),
    /// Write an OBJ mesh as `const` Rust data (positions, crease-angle normals, triangles) in
    /// the library's formats, ready to `include!` in firmware.
    #[command(after_help = EXIT_CODES)]
    Bake(BakeArgs),
}

#[derive(Args, Debug)]
struct RenderArgs {
    /// The scene file.
    #[arg(value_name = "SCENE.toml")]
    scene: PathBuf,
    /// The PNG to write [default: SCENE with the extension .png].
    #[arg(short = 'o', long = "output", value_name = "OUT.png")]
    output: Option<PathBuf>,
    /// The framebuffer format: rgb888, or rgb565 as a display receives it (the PNG expanded
    /// by bit replication, and OUT with the extension .bin: the raw pixels, 16-bit
    /// little-endian, row-major from the top).
    #[arg(long, value_enum, default_value_t = Format::Rgb888)]
    format: Format,
    /// Write an animated PNG of N frames turning the model once about its y axis
    /// (360°/N per frame, after the scene's own transforms).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..=720))]
    turntable: Option<u16>,
    /// Print triangles drawn, covered pixels (pixels that differ from the clear colour) and
    /// the render time.
    #[arg(long)]
    stats: bool,
}

#[derive(Args, Debug)]
struct BakeArgs {
    /// The OBJ file.
    #[arg(value_name = "MESH.obj")]
    mesh: PathBuf,
    /// The crease angle in degrees, 0..=180 (0 = faceted, 180 = all smooth), for normals
    /// computed by the library.
    #[arg(long, value_name = "DEG", value_parser = crease_angle,
          required_unless_present = "normals", conflicts_with = "normals")]
    crease: Option<f32>,
    /// `file`: take the file's own `vn` normals (every face corner needs one) instead of
    /// computing them with --crease.
    #[arg(long, value_enum, value_name = "file")]
    normals: Option<NormalsSource>,
    /// The constants' prefix, an upper-case Rust identifier [default: the file stem in upper
    /// case].
    #[arg(long, value_name = "NAME", value_parser = constant_name)]
    name: Option<String>,
    /// The Rust file to write [default: standard output].
    #[arg(short = 'o', long = "output", value_name = "OUT.rs")]
    output: Option<PathBuf>,
    /// How face normals are weighted in a vertex normal (with --crease).
    #[arg(long, value_enum, default_value_t = Weighting::Angle, conflicts_with = "normals")]
    weighting: Weighting,
    /// Centre the bounding box and scale it into [-1, 1]³ first.
    #[arg(long)]
    normalize: bool,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum NormalsSource {
    /// The file's `vn` normals.
    File,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum Weighting {
    Unit,
    Area,
    Angle,
}

fn crease_angle(s: &str) -> Result<f32, String> {
    s.parse()
        .ok()
        .filter(|c: &f32| (0.0..=180.0).contains(c))
        .ok_or_else(|| format!("takes an angle in 0..=180 degrees, got `{s}`"))
}

fn constant_name(s: &str) -> Result<String, String> {
    if bake::valid_name(s) {
        Ok(s.to_string())
    } else {
        Err(format!(
            "`{s}` is not an upper-case Rust identifier (A-Z, 0-9, _)"
        ))
    }
}

/// Runs the tool with `args` (without the program name).
pub fn run<I, T>(args: I) -> Result<(), Error>
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let argv =
        std::iter::once(OsString::from("microshade")).chain(args.into_iter().map(Into::into));
    let cli = match Cli::try_parse_from(argv) {
        Ok(c) => c,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
                print!("{e}");
                return Ok(());
            }
            if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
                return Err(Error::usage(
                    "missing command: `render` or `bake` (see `microshade --help`)",
                ));
            }
            let text = e.to_string();
            let text = text.strip_prefix("error: ").unwrap_or(&text);
            return Err(Error::usage(text.trim_end()));
        }
    };
    match cli.command {
        Command::Render(a) => render(a),
        Command::Bake(a) => bake_cmd(a),
    }
}

/// Totals over the frames rendered, for `--stats`.
#[derive(Default)]
struct Totals {
    frames: u64,
    submitted: u64,
    culled: u64,
    outside: u64,
    clipped: u64,
    rasterized: u64,
    covered: u64,
    pixels: u64,
    rendering: std::time::Duration,
}

impl Totals {
    fn add(&mut self, f: &Frame, took: std::time::Duration) {
        let s = f.stats;
        self.frames += 1;
        self.submitted += u64::from(s.triangles);
        self.culled += u64::from(s.culled);
        self.outside += u64::from(s.rejected);
        self.clipped += u64::from(s.clipped);
        self.rasterized += u64::from(s.rasterized);
        self.covered += f.covered as u64;
        self.pixels += u64::from(f.image.width) * u64::from(f.image.height);
        self.rendering += took;
    }

    /// What `--stats` prints.
    fn text(&self) -> String {
        let all = if self.frames > 1 { " (all frames)" } else { "" };
        let ms = self.rendering.as_secs_f64() * 1e3;
        format!(
            "triangles drawn: {}{all} of {} submitted ({} culled, {} outside the view, {} \
             clipped, {} pieces rasterized)\n\
             covered pixels: {}{all} of {} (pixels that differ from the clear colour)\n\
             time: {ms:.1} ms{all}, {:.2} ms per frame (host, {} build, rendering only)\n",
            self.submitted.saturating_sub(self.culled + self.outside),
            self.submitted,
            self.culled,
            self.outside,
            self.clipped,
            self.rasterized,
            self.covered,
            self.pixels,
            ms / self.frames.max(1) as f64,
            if cfg!(debug_assertions) {
                "debug"
            } else {
                "release"
            }
        )
    }
}

fn render(a: RenderArgs) -> Result<(), Error> {
    let out = a
        .output
        .clone()
        .unwrap_or_else(|| a.scene.with_extension("png"));
    let (scene, mesh) = crate::load_scene(&a.scene)?;
    let (w, h) = (scene.image.width, scene.image.height);
    let bin_path = out.with_extension("bin");
    let cannot =
        |p: &Path, e: std::io::Error| Error::input(format!("cannot write `{}`: {e}", p.display()));
    let mut bin = match a.format {
        Format::Rgb565 => Some(std::io::BufWriter::new(
            std::fs::File::create(&bin_path).map_err(|e| cannot(&bin_path, e))?,
        )),
        Format::Rgb888 => None,
    };
    let frames = a.turntable.unwrap_or(1);
    let mut anim = match a.turntable {
        Some(n) => Some(crate::image::Apng::create(&out, w, h, u32::from(n))?),
        None => None,
    };
    let mut totals = Totals::default();
    // One frame at a time: a long turntable of a large image holds one frame in memory.
    for k in 0..frames {
        let degrees = 360.0 * f32::from(k) / f32::from(frames);
        let started = Instant::now();
        let frame = crate::render::render_frame(&scene, &mesh, a.format, degrees)
            .map_err(|e| Error::input(format!("{}: {e}", a.scene.display())))?;
        totals.add(&frame, started.elapsed());
        match anim.as_mut() {
            Some(anim) => anim.add(&frame.image)?,
            None => frame.image.save_png(&out)?,
        }
        if let Some(bin) = bin.as_mut() {
            let bytes: Vec<u8> = frame.raw565.iter().flat_map(|p| p.to_le_bytes()).collect();
            bin.write_all(&bytes).map_err(|e| cannot(&bin_path, e))?;
        }
    }
    if let Some(anim) = anim {
        anim.finish()?;
    }
    if let Some(mut bin) = bin {
        bin.flush().map_err(|e| cannot(&bin_path, e))?;
    }
    println!(
        "{}: {w}×{h}{}, {} triangles",
        out.display(),
        match a.turntable {
            Some(n) => format!(", {n} frames"),
            None => String::new(),
        },
        totals.submitted / totals.frames.max(1),
    );
    if a.stats {
        print!("{}", totals.text());
    }
    Ok(())
}

fn bake_cmd(a: BakeArgs) -> Result<(), Error> {
    let file_name = a.mesh.file_name().unwrap_or_default();
    let stem = Path::new(file_name)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let opts = BakeOptions {
        crease: a.crease,
        name: a.name.unwrap_or_else(|| bake::default_name(&stem)),
        weighting: match a.weighting {
            Weighting::Unit => WeightingSpec::Unit,
            Weighting::Area => WeightingSpec::Area,
            Weighting::Angle => WeightingSpec::Angle,
        },
        normalize: a.normalize,
    };
    let obj = crate::meshdata::read_obj(&a.mesh).map_err(Error::input)?;
    let text = bake::bake(&obj, file_name.as_encoded_bytes(), &opts)
        .map_err(|e| Error::input(format!("{}: {e}", a.mesh.display())))?;
    match &a.output {
        Some(o) => std::fs::write(o, text)
            .map_err(|e| Error::input(format!("cannot write `{}`: {e}", o.display())))?,
        None => std::io::stdout()
            .write_all(text.as_bytes())
            .map_err(|e| Error::input(format!("cannot write to standard output: {e}")))?,
    }
    Ok(())
}
