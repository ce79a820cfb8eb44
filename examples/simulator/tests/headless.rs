//! The headless simulator path (`DrawTargetSpans` into a `SimulatorDisplay`, written with the
//! simulator's output-image API and read back) shows exactly the pixels of the library's own
//! whole-frame `Framebuffer` render, in every model and mode, whole or in bands, with culling
//! and the depth test toggled.

use embedded_graphics::geometry::{Point, Size};
use embedded_graphics::pixelcolor::Rgb565;
use embedded_graphics_simulator::{OutputSettings, SimulatorDisplay};
use microshade::pipeline::Shading;
use microshade_simulator::{models, render, render_framebuffer, Action, State, BACKGROUND, SIZE};

fn through_png(display: &SimulatorDisplay<Rgb565>, name: &str) -> SimulatorDisplay<Rgb565> {
    let dir = std::env::temp_dir().join(format!("microshade-simulator-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join(format!("{name}.png"));
    display
        .to_rgb_output_image(&OutputSettings::default())
        .save_png(&path)
        .expect("save png");
    let back = SimulatorDisplay::load_png(&path).expect("load png");
    let _ = std::fs::remove_file(&path);
    back
}

fn check(state: &State, label: &str) -> usize {
    let models = models();
    let model = &models[state.model];
    let mut display = SimulatorDisplay::<Rgb565>::new(Size::new(SIZE.into(), SIZE.into()));
    let stats = render(model, state, &mut display).expect("render");
    let shown = through_png(&display, label);
    let expected = render_framebuffer(model, state).expect("framebuffer render");
    let mut covered = 0;
    for y in 0..SIZE {
        for x in 0..SIZE {
            let e = expected[usize::from(y) * usize::from(SIZE) + usize::from(x)];
            let got = shown.get_pixel(Point::new(x.into(), y.into()));
            assert_eq!(got, e, "{label}: pixel ({x}, {y})");
            covered += usize::from(e != BACKGROUND);
        }
    }
    // Something was drawn, so equality is not that of two empty frames.
    assert!(covered > 1000, "{label}: only {covered} pixels covered");
    assert!(
        stats.triangles > 0 && stats.pixels as usize >= covered,
        "{label}: {stats:?}"
    );
    covered
}

#[test]
fn every_model_and_mode_whole_and_banded() {
    let n = models().len();
    assert_eq!(n, 4, "teapot, bunny, S1 sphere, torus");
    for model in 0..n {
        for shading in [Shading::Flat, Shading::Gouraud, Shading::Phong] {
            for bands in [false, true] {
                let state = State {
                    model,
                    shading,
                    bands,
                    turn: 20.0 * model as f32 + 7.0,
                    ..State::default()
                };
                check(&state, &format!("m{model}-{shading:?}-bands{bands}"));
            }
        }
    }
}

#[test]
fn toggles_and_light_moves() {
    let n = models().len();
    let mut state = State::default();
    let mut seen = Vec::new();
    for (i, a) in [
        Action::ToggleCull,
        Action::ToggleDepth,
        Action::ToggleBands,
        Action::LightAzimuth(60),
        Action::LightElevation(-50),
        Action::Shade(Shading::Phong),
        Action::ToggleCull,
        Action::NextModel,
        Action::ToggleDepth,
    ]
    .into_iter()
    .enumerate()
    {
        state.apply(a, n);
        state.advance();
        seen.push(check(&state, &format!("toggle{i}")));
    }
    // The toggles change what is drawn: not every frame covers the same pixel count.
    seen.dedup();
    assert!(seen.len() > 3, "{seen:?}");
}
