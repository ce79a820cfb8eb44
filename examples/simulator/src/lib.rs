//! The simulator demo: a turning mesh drawn by microshade into any embedded-graphics
//! `DrawTarget` through [`DrawTargetSpans`], the adapter a display driver uses, with keys for
//! the shading mode, the light, culling, depth test and banded rendering, and a small overlay.
//!
//! The window (`--features window`) and the headless PNG writer share everything here; the
//! tests check that what reaches the simulator equals the library's own framebuffer render.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use embedded_graphics::mono_font::{ascii::FONT_6X10, MonoTextStyleBuilder};
use embedded_graphics::pixelcolor::{Rgb565, RgbColor};
use embedded_graphics::prelude::*;
use embedded_graphics::text::{Baseline, Text};
use embedded_graphics_simulator::{OutputSettings, SimulatorDisplay};
use microshade::geometry::shapes::{torus, torus_size, uv_sphere, uv_sphere_size};
use microshade::geometry::{Mesh, MeshError};
use microshade::light::{Light, LightError, LightModel, LightPosition, Lighting, Material};
use microshade::math::Vec3;
use microshade::pipeline::{CachedVertex, Cull, RenderError, Renderer, Shading};
use microshade::target::{BufferError, DepthBuffer, DrawTargetSpans, Framebuffer};
use microshade::transform::Mat4;
use microshade_scenes::{key_light, plastic, scene};

/// Image width and height (the firmware's 240 × 240 panel).
pub const SIZE: u16 = 240;
/// Rows per band when bands are on.
pub const BAND_ROWS: u16 = 40;
/// The clear colour.
pub const BACKGROUND: Rgb565 = Rgb565::new(2, 4, 6);
/// Degrees the model turns per frame.
pub const TURN_PER_FRAME: f32 = 4.0;

/// Why a frame could not be drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DemoError {
    /// The mesh was rejected.
    Mesh(MeshError),
    /// The lights or material were rejected.
    Light(LightError),
    /// The pipeline failed.
    Render(RenderError),
    /// A buffer was rejected.
    Buffer(BufferError),
}

impl From<MeshError> for DemoError {
    fn from(e: MeshError) -> Self {
        DemoError::Mesh(e)
    }
}
impl From<LightError> for DemoError {
    fn from(e: LightError) -> Self {
        DemoError::Light(e)
    }
}
impl From<RenderError> for DemoError {
    fn from(e: RenderError) -> Self {
        DemoError::Render(e)
    }
}
impl From<BufferError> for DemoError {
    fn from(e: BufferError) -> Self {
        DemoError::Buffer(e)
    }
}

/// A model ready to draw: its mesh, camera placement and lighting.
pub struct Model {
    /// Shown in the overlay.
    pub name: &'static str,
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    triangles: Vec<[u16; 3]>,
    base: Mat4,
    projection: Mat4,
    lights: Vec<Light>,
    material: Material,
    light_model: LightModel,
    cull: Cull,
}

impl Model {
    fn mesh(&self) -> Result<Mesh<'_>, DemoError> {
        Ok(Mesh::new(&self.positions, &self.normals, &self.triangles)?)
    }

    fn from_scene(name: &'static str) -> Option<Model> {
        let s = scene(name)?;
        Some(Model {
            name,
            positions: s.mesh.positions,
            normals: s.mesh.normals,
            triangles: s.mesh.triangles,
            base: s.modelview,
            projection: s.projection,
            lights: s.lights,
            material: s.material,
            light_model: s.model,
            cull: s.cull,
        })
    }

    /// The S1 sphere (32 × 16 UV sphere at z = −3, 45° field of view) with its material.
    fn s1() -> Model {
        let size = uv_sphere_size(32, 16).expect("valid sphere parameters");
        let (n, t) = (size.vertices, size.triangles);
        let (mut p, mut nr, mut tr) = (vec![Vec3::ZERO; n], vec![Vec3::ZERO; n], vec![[0; 3]; t]);
        uv_sphere(1.0, 32, 16, &mut p, &mut nr, &mut tr).expect("buffers of the stated size");
        Model {
            name: "S1 sphere",
            positions: p,
            normals: nr,
            triangles: tr,
            base: Mat4::translate(Vec3::from_bits(0, 0, -3 << 16)),
            projection: Mat4::perspective(45.0, 1.0, 1.0, 10.0),
            lights: vec![key_light()],
            material: plastic(0.8, 0.3, 0.2, 32),
            light_model: LightModel::opengl(),
            cull: Cull::Back,
        }
    }

    /// A library-generated torus (the `shapes` module), tilted.
    fn torus() -> Model {
        let (segments, sides) = (40, 20);
        let size = torus_size(segments, sides).expect("valid torus parameters");
        let (n, t) = (size.vertices, size.triangles);
        let (mut p, mut nr, mut tr) = (vec![Vec3::ZERO; n], vec![Vec3::ZERO; n], vec![[0; 3]; t]);
        torus(0.75, 0.3, segments, sides, &mut p, &mut nr, &mut tr)
            .expect("buffers of the stated size");
        Model {
            name: "torus",
            positions: p,
            normals: nr,
            triangles: tr,
            base: Mat4::translate(Vec3::from_bits(0, 0, -3 << 16))
                .mul(&Mat4::rotate(60.0, [1.0, 0.0, 0.0])),
            projection: Mat4::perspective(40.0, 1.0, 1.0, 10.0),
            lights: vec![key_light()],
            material: plastic(0.2, 0.6, 0.8, 48),
            light_model: LightModel::opengl(),
            cull: Cull::Back,
        }
    }
}

/// The models the demo cycles through: the teapot and bunny from `assets/` (skipped if
/// missing), the S1 sphere and a torus.
pub fn models() -> Vec<Model> {
    let mut m: Vec<Model> = ["teapot", "bunny"]
        .into_iter()
        .filter_map(Model::from_scene)
        .collect();
    m.push(Model::s1());
    m.push(Model::torus());
    m
}

/// What a key asks for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Action {
    /// The next model.
    NextModel,
    /// Flat, Gouraud or Phong shading.
    Shade(Shading),
    /// Turn the key light about the vertical axis by this many degrees.
    LightAzimuth(i16),
    /// Raise or lower the key light by this many degrees.
    LightElevation(i16),
    /// Back-face culling on or off.
    ToggleCull,
    /// Depth test on or off.
    ToggleDepth,
    /// Bands of [`BAND_ROWS`] rows on or off.
    ToggleBands,
    /// The overlay on or off.
    ToggleOverlay,
    /// Stop or restart the turning.
    TogglePause,
}

/// The keys, as the window maps them (and the overlay's help line names them).
pub const KEYS: &str =
    "M model  F/G/P shade  arrows light  C cull  D depth  B bands  O overlay  space pause";

/// The demo's state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State {
    /// Index into [`models`].
    pub model: usize,
    /// The shading mode.
    pub shading: Shading,
    /// The key light's azimuth (degrees, 0 = from the viewer, positive to the right).
    pub azimuth: i16,
    /// The key light's elevation (degrees, clamped to ±85).
    pub elevation: i16,
    /// Culling as the model wants it (true), or the other way (back faces culled for a model
    /// that shows them, none for one that culls them).
    pub cull: bool,
    /// Depth test and writes.
    pub depth: bool,
    /// Banded rendering.
    pub bands: bool,
    /// Overlay shown.
    pub overlay: bool,
    /// Turning paused.
    pub paused: bool,
    /// Frames drawn so far (turns the model unless paused).
    pub frame: u32,
    /// The model's turn in degrees.
    pub turn: f32,
}

impl Default for State {
    fn default() -> Self {
        State {
            model: 0,
            shading: Shading::Gouraud,
            azimuth: -45,
            elevation: 35,
            cull: true,
            depth: true,
            bands: false,
            overlay: true,
            paused: false,
            frame: 0,
            turn: 0.0,
        }
    }
}

impl State {
    /// Applies a key's action; `models` is the number of models.
    pub fn apply(&mut self, a: Action, models: usize) {
        match a {
            Action::NextModel => self.model = (self.model + 1) % models.max(1),
            Action::Shade(s) => self.shading = s,
            Action::LightAzimuth(d) => self.azimuth = (self.azimuth + d).rem_euclid(360),
            Action::LightElevation(d) => self.elevation = (self.elevation + d).clamp(-85, 85),
            Action::ToggleCull => self.cull = !self.cull,
            Action::ToggleDepth => self.depth = !self.depth,
            Action::ToggleBands => self.bands = !self.bands,
            Action::ToggleOverlay => self.overlay = !self.overlay,
            Action::TogglePause => self.paused = !self.paused,
        }
    }

    /// Moves to the next frame.
    pub fn advance(&mut self) {
        self.frame = self.frame.wrapping_add(1);
        if !self.paused {
            self.turn = (self.turn + TURN_PER_FRAME) % 360.0;
        }
    }

    /// The key light's direction (eye space, towards the light).
    fn light_direction(&self) -> [f32; 3] {
        let (a, e) = (
            f32::from(self.azimuth).to_radians(),
            f32::from(self.elevation).to_radians(),
        );
        [e.cos() * a.sin(), e.sin(), e.cos() * a.cos()]
    }
}

/// What one frame did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FrameStats {
    /// Triangles sent to the rasterizer (summed over bands).
    pub triangles: u32,
    /// Pixels written to the target (overdrawn pixels count each time).
    pub pixels: u32,
    /// Host time of the render (not of the overlay or the window update).
    pub time: Duration,
}

/// The lighting of `model` with the key light moved as `state` says.
fn lighting(model: &Model, state: &State) -> Result<Lighting, DemoError> {
    let mut lights = model.lights.clone();
    if let Some(l) = lights.first_mut() {
        let [x, y, z] = state.light_direction();
        if let Ok(d) = Vec3::from_f32(x, y, z) {
            l.position = LightPosition::Directional(d);
        }
    }
    Ok(Lighting::new(&model.light_model, &lights, &model.material)?)
}

/// The culling in effect: the model's own, or (toggled) back-face culling for a model without
/// it and none for a model with it.
fn cull_of(model: &Model, state: &State) -> Cull {
    match (state.cull, model.cull) {
        (true, c) => c,
        (false, Cull::None) => Cull::Back,
        (false, _) => Cull::None,
    }
}

fn renderer<'l>(
    model: &Model,
    state: &State,
    lighting: &'l Lighting,
) -> Result<Renderer<'l>, DemoError> {
    let mut r = Renderer::new(lighting, SIZE, SIZE)?;
    r.set_modelview(model.base.mul(&Mat4::rotate(state.turn, [0.0, 1.0, 0.0])));
    r.projection = model.projection;
    r.shading = state.shading;
    r.cull = cull_of(model, state);
    r.depth_test = state.depth;
    Ok(r)
}

/// Clears `display` and draws the frame `state` describes into it through
/// [`DrawTargetSpans`]: the whole frame at once, or band by band with a band-sized depth
/// buffer (`process` once, `draw_processed` per band).
pub fn render<D>(model: &Model, state: &State, display: &mut D) -> Result<FrameStats, DemoError>
where
    D: DrawTarget<Color = Rgb565>,
{
    let start = Instant::now();
    let lighting = lighting(model, state)?;
    let r = renderer(model, state, &lighting)?;
    let mesh = model.mesh()?;
    let _ = display.clear(BACKGROUND);
    let mut cache = vec![CachedVertex::default(); model.positions.len()];
    r.process(&mesh, &mut cache)?;
    let rows = if state.bands { BAND_ROWS } else { SIZE };
    let mut depth = vec![0u16; usize::from(SIZE) * usize::from(rows)];
    let mut stats = FrameStats::default();
    for y0 in (0..SIZE).step_by(usize::from(rows)) {
        let band = y0..(y0 + rows).min(SIZE);
        let mut zb = DepthBuffer::new(&mut depth, SIZE, band.clone())?;
        zb.clear();
        let mut spans = DrawTargetSpans::new(display, SIZE, band);
        let s = r.draw_processed(&mesh, &cache, &mut spans, &mut zb)?;
        stats.triangles += s.rasterized;
        stats.pixels += spans.stats.pixels;
    }
    stats.time = start.elapsed();
    Ok(stats)
}

/// The same frame through the library's own whole-frame [`Framebuffer`]: the pixels the
/// simulator must show.
pub fn render_framebuffer(model: &Model, state: &State) -> Result<Vec<Rgb565>, DemoError> {
    let lighting = lighting(model, state)?;
    let r = renderer(model, state, &lighting)?;
    let mesh = model.mesh()?;
    let n = usize::from(SIZE) * usize::from(SIZE);
    let mut pixels = vec![BACKGROUND; n];
    let mut depth = vec![0u16; n];
    let mut fb = Framebuffer::new(&mut pixels, SIZE, SIZE)?;
    let mut zb = DepthBuffer::new(&mut depth, SIZE, 0..SIZE)?;
    zb.clear();
    let mut cache = vec![CachedVertex::default(); model.positions.len()];
    r.draw_mesh(&mesh, &mut cache, &mut fb, &mut zb)?;
    Ok(pixels)
}

fn shading_name(s: Shading) -> &'static str {
    match s {
        Shading::Flat => "flat",
        Shading::Gouraud => "Gouraud",
        Shading::Phong => "Phong",
    }
}

/// Draws the overlay: model and mode, the toggles, and the frame's figures.
pub fn overlay<D>(display: &mut D, model: &Model, state: &State, stats: &FrameStats)
where
    D: DrawTarget<Color = Rgb565>,
{
    let style = MonoTextStyleBuilder::new()
        .font(&FONT_6X10)
        .text_color(Rgb565::WHITE)
        .background_color(Rgb565::BLACK)
        .build();
    let on = |b: bool| if b { "on" } else { "off" };
    let lines = [
        format!("{} {}", model.name, shading_name(state.shading)),
        format!(
            "cull {} depth {} bands {}",
            format!("{:?}", cull_of(model, state)).to_lowercase(),
            on(state.depth),
            on(state.bands)
        ),
        format!("light az {} el {}", state.azimuth, state.elevation),
        format!("{} tris {} px", stats.triangles, stats.pixels),
        format!("host {:.2} ms", stats.time.as_secs_f64() * 1e3),
    ];
    for (i, l) in lines.iter().enumerate() {
        let _ = Text::with_baseline(l, Point::new(2, 2 + 10 * i as i32), style, Baseline::Top)
            .draw(display);
    }
}

/// Renders `frames` frames (every model in every shading mode in turn, bands on every other
/// frame, with the overlay) into a `SimulatorDisplay` and writes each with the simulator's
/// output-image API as `out/frame-NN.png`; returns the paths.
pub fn headless(frames: usize, out: &Path) -> Result<Vec<PathBuf>, String> {
    const MODES: [Shading; 3] = [Shading::Flat, Shading::Gouraud, Shading::Phong];
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let models = models();
    let mut state = State::default();
    let mut display = SimulatorDisplay::<Rgb565>::new(Size::new(SIZE.into(), SIZE.into()));
    let mut paths = Vec::new();
    for i in 0..frames {
        state.model = i % models.len();
        state.shading = MODES[(i / models.len()) % MODES.len()];
        state.bands = i % 2 == 1;
        let model = &models[state.model];
        let stats = render(model, &state, &mut display).map_err(|e| format!("{e:?}"))?;
        if state.overlay {
            overlay(&mut display, model, &state, &stats);
        }
        let path = out.join(format!("frame-{i:02}.png"));
        display
            .to_rgb_output_image(&OutputSettings::default())
            .save_png(&path)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        paths.push(path);
        state.advance();
    }
    Ok(paths)
}
