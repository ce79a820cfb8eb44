//! The microshade simulator demo.
//!
//! - Headless (default, no SDL): `microshade-simulator [--frames N] [--out DIR]` renders N
//!   frames (default 12: every model in every shading mode, bands on every other frame) into a
//!   `SimulatorDisplay` and writes them with the simulator's output-image API as
//!   `DIR/frame-NN.png` (default `out/simulator`).
//! - Window (`--features window`, needs libsdl2-dev): `microshade-simulator --window`; the keys
//!   are in `microshade_simulator::KEYS`.

use std::path::PathBuf;

use microshade_simulator::headless;

#[cfg(feature = "window")]
fn window() -> Result<(), String> {
    use embedded_graphics::geometry::Size;
    use embedded_graphics::pixelcolor::Rgb565;
    use embedded_graphics_simulator::sdl2::Keycode;
    use embedded_graphics_simulator::{
        OutputSettingsBuilder, SimulatorDisplay, SimulatorEvent, Window,
    };
    use microshade::pipeline::Shading;
    use microshade_simulator::{models, overlay, render, Action, State, SIZE};
    use std::time::{Duration, Instant};

    let models = models();
    let mut state = State::default();
    let mut display = SimulatorDisplay::<Rgb565>::new(Size::new(SIZE.into(), SIZE.into()));
    let settings = OutputSettingsBuilder::new().scale(2).build();
    let mut window = Window::new("microshade", &settings);
    println!("{}", microshade_simulator::KEYS);
    loop {
        let start = Instant::now();
        let model = &models[state.model];
        let stats = render(model, &state, &mut display).map_err(|e| format!("{e:?}"))?;
        if state.overlay {
            overlay(&mut display, model, &state, &stats);
        }
        window.update(&display);
        for event in window.events() {
            let action = match event {
                SimulatorEvent::Quit => return Ok(()),
                SimulatorEvent::KeyDown { keycode, .. } => match keycode {
                    Keycode::Escape | Keycode::Q => return Ok(()),
                    Keycode::M => Some(Action::NextModel),
                    Keycode::F => Some(Action::Shade(Shading::Flat)),
                    Keycode::G => Some(Action::Shade(Shading::Gouraud)),
                    Keycode::P => Some(Action::Shade(Shading::Phong)),
                    Keycode::Left => Some(Action::LightAzimuth(-10)),
                    Keycode::Right => Some(Action::LightAzimuth(10)),
                    Keycode::Up => Some(Action::LightElevation(10)),
                    Keycode::Down => Some(Action::LightElevation(-10)),
                    Keycode::C => Some(Action::ToggleCull),
                    Keycode::D => Some(Action::ToggleDepth),
                    Keycode::B => Some(Action::ToggleBands),
                    Keycode::O => Some(Action::ToggleOverlay),
                    Keycode::Space => Some(Action::TogglePause),
                    _ => None,
                },
                _ => None,
            };
            if let Some(a) = action {
                state.apply(a, models.len());
            }
        }
        state.advance();
        // About 30 frames a second at most.
        if let Some(rest) = Duration::from_millis(33).checked_sub(start.elapsed()) {
            std::thread::sleep(rest);
        }
    }
}

#[cfg(not(feature = "window"))]
fn window() -> Result<(), String> {
    Err(
        "built without the window: cargo run -p microshade-simulator --features window -- --window"
            .into(),
    )
}

fn main() {
    let mut args = std::env::args().skip(1);
    let (mut frames, mut out, mut win) = (12usize, PathBuf::from("out/simulator"), false);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--frames" => match args.next().and_then(|n| n.parse().ok()) {
                Some(n) => frames = n,
                None => fail("--frames needs a number"),
            },
            "--out" => match args.next() {
                Some(d) => out = PathBuf::from(d),
                None => fail("--out needs a folder"),
            },
            "--window" => win = true,
            "-h" | "--help" => {
                println!(
                    "microshade-simulator [--frames N] [--out DIR] | --window\n{}",
                    microshade_simulator::KEYS
                );
                return;
            }
            other => fail(&format!("unknown argument {other}")),
        }
    }
    let r = if win {
        window()
    } else {
        headless(frames, &out).map(|paths| {
            for p in paths {
                println!("{}", p.display());
            }
        })
    };
    if let Err(e) = r {
        fail(&e);
    }
}

fn fail(msg: &str) -> ! {
    eprintln!("microshade-simulator: {msg}");
    std::process::exit(1);
}
