//! Criterion benches of the pipeline on the host, per stage and per scene.
//!
//! The S1-based scenes are the emulator benchmark's (`bench-fw`): the S1 sphere, 240 × 240,
//! RGB565, one directional light (`Lighting<1>`, as the firmware), Gouraud (S1), Phong (S2)
//! and flat (S3). Groups:
//!
//! - `stage`: `Lighting::prepare`; one `Lighting::shade` per point (S1's light, and the
//!   teapot scene's key light plus spot, a positional light with a cone); the vertex stage
//!   `Renderer::process`; the rasterization `Renderer::draw_processed` (from a processed
//!   cache into a cleared depth buffer: the clearing is set up outside the measurement);
//!   clearing the colour and depth buffers.
//! - `setup`: triangle set-up, as far as the public API isolates it: S1 drawn into a band of
//!   one row, so that every visible triangle is set up and clipped while spans cover only
//!   that row (about 240 pixels against S1's 32 712).
//! - `spans`: the span loops per mode: the emulator's `fill` quad (two triangles covering all
//!   57 600 pixels, so set-up is negligible) in flat, Gouraud, exact Phong and quadratic
//!   (unchecked) Phong.
//! - `frame`: S1, S2 and S3 whole frames as the firmware measures them: clear, `process`,
//!   `draw_processed`.
//! - `scene`: the demo scenes (`microshade-scenes`: sphere, torus, cube, teapot, bunny; their
//!   lights and materials) in flat, Gouraud and Phong, whole frames at 240 × 240.
//!
//! `cargo bench` at the repository root (the `bench` profile inherits the release profile:
//! LTO, one codegen unit); `cargo bench -- spans` runs one group. Each bench warms up for
//! 0.5 s and measures for 2 s. Host times are indicative: the instruction counts on the
//! targets are `bench-fw`'s.

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use embedded_graphics_core::pixelcolor::{Rgb565, RgbColor};
use microshade::geometry::Mesh;
use microshade::light::{Facing, Lighting};
use microshade::math::Vec3;
use microshade::pipeline::{CachedVertex, Cull, PhongEval, Renderer, Shading};
use microshade::target::{DepthBuffer, Framebuffer};
use microshade::transform::Mat4;
use microshade_bench::fw;

const W: u16 = fw::WIDTH;
const H: u16 = fw::HEIGHT;
const N: usize = fw::PIXELS;

struct Sphere {
    positions: Vec<Vec3>,
    triangles: Vec<[u16; 3]>,
}

impl Sphere {
    fn new() -> Sphere {
        let (p, t) = (&fw::spheres::S1_POSITIONS, &fw::spheres::S1_TRIANGLES);
        Sphere {
            positions: p.to_vec(),
            triangles: t.to_vec(),
        }
    }

    fn mesh(&self) -> Mesh<'_> {
        Mesh::new(&self.positions, &self.positions, &self.triangles).expect("mesh")
    }
}

fn lighting() -> Lighting<{ fw::LIGHTS }> {
    Lighting::prepare(&fw::light_model(), &[fw::light()], &fw::material()).expect("lighting")
}

fn renderer(lighting: &Lighting<{ fw::LIGHTS }>, shading: Shading) -> Renderer<'_, { fw::LIGHTS }> {
    let mut r = Renderer::new(lighting, W, H).expect("renderer");
    r.set_modelview(Mat4::translate(Vec3::from_bits(0, 0, -3 << 16)));
    r.projection = Mat4::perspective(45.0, 1.0, 1.0, 10.0);
    r.shading = shading;
    r
}

const MODES: [(&str, Shading); 3] = [
    ("S1 Gouraud", Shading::Gouraud),
    ("S2 Phong", Shading::Phong),
    ("S3 flat", Shading::Flat),
];

fn stages(c: &mut Criterion) {
    let sphere = Sphere::new();
    let mesh = sphere.mesh();
    let mut g = c.benchmark_group("stage");

    let (model, lights, material) = (fw::light_model(), [fw::light()], fw::material());
    g.bench_function("prepare S1", |b| {
        b.iter(|| {
            Lighting::<{ fw::LIGHTS }>::prepare(
                black_box(&model),
                black_box(&lights),
                black_box(&material),
            )
        })
    });

    // Per-point lighting over the sphere's vertices, seen from the S1 camera.
    let l = lighting();
    let points: Vec<(Vec3, Vec3)> = sphere
        .positions
        .iter()
        .map(|&n| {
            let p = Vec3::from_bits(n.x.to_bits(), n.y.to_bits(), n.z.to_bits() - (3 << 16));
            (p, n)
        })
        .collect();
    g.throughput(Throughput::Elements(points.len() as u64));
    g.bench_function("shade per point, S1 (directional)", |b| {
        b.iter(|| {
            for &(p, n) in &points {
                black_box(l.shade(black_box(p), black_box(n), Facing::Front));
            }
        })
    });
    let teapot = microshade_scenes::scene("teapot").expect("teapot scene");
    let lt: Lighting =
        Lighting::new(&teapot.model, &teapot.lights, &teapot.material).expect("teapot lighting");
    g.bench_function("shade per point, teapot (directional + spot)", |b| {
        b.iter(|| {
            for &(p, n) in &points {
                black_box(lt.shade(black_box(p), black_box(n), Facing::Front));
            }
        })
    });

    g.throughput(Throughput::Elements(fw::VERTICES as u64));
    for (name, shading) in MODES {
        let r = renderer(&l, shading);
        let mut cache = vec![CachedVertex::default(); fw::VERTICES];
        g.bench_function(format!("process {name}"), |b| {
            b.iter(|| r.process(black_box(&mesh), &mut cache).expect("process"))
        });
    }

    g.throughput(Throughput::Elements(N as u64));
    for (name, shading) in MODES {
        let r = renderer(&l, shading);
        let mut cache = vec![CachedVertex::default(); fw::VERTICES];
        r.process(&mesh, &mut cache).expect("process");
        let mut color = vec![Rgb565::BLACK; N];
        g.bench_function(format!("draw_processed {name}"), |b| {
            b.iter_batched_ref(
                || vec![u16::MAX; N],
                |depth| {
                    let mut fb = Framebuffer::new(&mut color, W, H).expect("framebuffer");
                    let mut zb = DepthBuffer::new(depth, W, 0..H).expect("depth");
                    r.draw_processed(&mesh, &cache, &mut fb, &mut zb)
                        .expect("draw")
                },
                BatchSize::LargeInput,
            )
        });
    }

    let mut color = vec![Rgb565::BLACK; N];
    let mut depth = vec![0u16; N];
    g.bench_function("clear colour and depth", |b| {
        b.iter(|| {
            let mut fb = Framebuffer::new(&mut color, W, H).expect("framebuffer");
            let mut zb = DepthBuffer::new(&mut depth, W, 0..H).expect("depth");
            fb.clear(black_box(fw::BACKGROUND));
            zb.clear();
        })
    });
    g.finish();
}

fn frames(c: &mut Criterion) {
    let sphere = Sphere::new();
    let mesh = sphere.mesh();
    let l = lighting();
    let mut g = c.benchmark_group("frame");
    g.throughput(Throughput::Elements(N as u64));
    for (name, shading) in MODES {
        let r = renderer(&l, shading);
        let mut cache = vec![CachedVertex::default(); fw::VERTICES];
        let mut color = vec![Rgb565::BLACK; N];
        let mut depth = vec![0u16; N];
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut fb = Framebuffer::new(&mut color, W, H).expect("framebuffer");
                let mut zb = DepthBuffer::new(&mut depth, W, 0..H).expect("depth");
                fb.clear(fw::BACKGROUND);
                zb.clear();
                r.process(black_box(&mesh), &mut cache).expect("process");
                r.draw_processed(&mesh, &cache, &mut fb, &mut zb)
                    .expect("draw")
            })
        });
    }
    g.finish();
}

fn setup(c: &mut Criterion) {
    let sphere = Sphere::new();
    let mesh = sphere.mesh();
    let l = lighting();
    let mut g = c.benchmark_group("setup");
    g.throughput(Throughput::Elements(fw::TRIANGLES as u64));
    for (name, shading) in MODES {
        let r = renderer(&l, shading);
        let mut cache = vec![CachedVertex::default(); fw::VERTICES];
        r.process(&mesh, &mut cache).expect("process");
        let mut color = vec![Rgb565::BLACK; usize::from(W)];
        let mut depth = vec![u16::MAX; usize::from(W)];
        g.bench_function(format!("one-row band {name}"), |b| {
            b.iter(|| {
                let mut fb = Framebuffer::band(&mut color, W, H / 2..H / 2 + 1).expect("band");
                let mut zb = DepthBuffer::new(&mut depth, W, H / 2..H / 2 + 1).expect("depth");
                zb.clear();
                r.draw_processed(black_box(&mesh), &cache, &mut fb, &mut zb)
                    .expect("draw")
            })
        });
    }
    g.finish();
}

fn spans(c: &mut Criterion) {
    let mesh = Mesh::new(
        &fw::FILL_POSITIONS,
        &fw::FILL_POSITIONS,
        &fw::FILL_TRIANGLES,
    )
    .expect("fill quad");
    let l = lighting();
    let mut g = c.benchmark_group("spans");
    g.throughput(Throughput::Elements(N as u64));
    let modes = [
        ("flat", Shading::Flat, PhongEval::Exact),
        ("Gouraud", Shading::Gouraud, PhongEval::Exact),
        ("Phong exact", Shading::Phong, PhongEval::Exact),
        (
            "Phong quadratic unchecked",
            Shading::Phong,
            PhongEval::Quadratic { tolerance: u8::MAX },
        ),
    ];
    for (name, shading, phong) in modes {
        let mut r = renderer(&l, shading);
        r.phong = phong;
        r.cull = Cull::None;
        let mut cache = vec![CachedVertex::default(); fw::FILL_POSITIONS.len()];
        r.process(&mesh, &mut cache).expect("process");
        let mut color = vec![Rgb565::BLACK; N];
        g.bench_function(format!("fill {name}"), |b| {
            b.iter_batched_ref(
                || vec![u16::MAX; N],
                |depth| {
                    let mut fb = Framebuffer::new(&mut color, W, H).expect("framebuffer");
                    let mut zb = DepthBuffer::new(depth, W, 0..H).expect("depth");
                    let s = r
                        .draw_processed(&mesh, &cache, &mut fb, &mut zb)
                        .expect("draw");
                    assert_eq!(s.rasterized, 2, "the quad is drawn");
                    s
                },
                BatchSize::LargeInput,
            )
        });
    }
    g.finish();
}

fn scenes(c: &mut Criterion) {
    let mut g = c.benchmark_group("scene");
    g.throughput(Throughput::Elements(N as u64));
    for name in microshade_scenes::SCENE_NAMES {
        let Some(s) = microshade_scenes::scene(name) else {
            eprintln!("{name}: mesh not found, skipped");
            continue;
        };
        let lighting: Lighting =
            Lighting::new(&s.model, &s.lights, &s.material).expect("scene lighting");
        let mesh = s.mesh.mesh();
        for (tag, shading) in [
            ("flat", Shading::Flat),
            ("Gouraud", Shading::Gouraud),
            ("Phong", Shading::Phong),
        ] {
            let r = microshade_scenes::renderer(&s, &lighting, shading, W, H);
            let mut cache = vec![CachedVertex::default(); s.mesh.positions.len()];
            let mut color = vec![Rgb565::BLACK; N];
            let mut depth = vec![0u16; N];
            g.bench_function(format!("{name} {tag}"), |b| {
                b.iter(|| {
                    let mut fb = Framebuffer::new(&mut color, W, H).expect("framebuffer");
                    let mut zb = DepthBuffer::new(&mut depth, W, 0..H).expect("depth");
                    fb.clear(fw::BACKGROUND);
                    zb.clear();
                    r.process(black_box(&mesh), &mut cache).expect("process");
                    r.draw_processed(&mesh, &cache, &mut fb, &mut zb)
                        .expect("draw")
                })
            });
        }
    }
    g.finish();
}

fn config() -> Criterion {
    Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .sample_size(20)
}

criterion_group! {
    name = benches;
    config = config();
    targets = stages, setup, spans, frames, scenes
}
criterion_main!(benches);
