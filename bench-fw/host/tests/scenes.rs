//! The benchmark's scenes on the host: the sphere is the normative one, and the banded frame is
//! the whole frame; the configuration variants render what they say.

use embedded_graphics_core::pixelcolor::{Rgb565, RgbColor};
use microshade::geometry::shapes::{uv_sphere, uv_sphere_size};
use microshade::math::Vec3;
use microshade::pipeline::{ActiveTriangle, CachedVertex, GouraudVertex, GouraudVertexNoDepth};
use microshade::pipeline::{Interpolation, PhongEval};
use microshade_bench::{
    run, run_variant, spheres, Buffers, Clock, Config, Measure, Scene, Skip, Variant, PIXELS,
    POW_TABLE_SIZES, VARIANTS, VERTICES,
};
use microshade_bench_host::{
    compare, decode_565_png, MESA_S1_PNG, S1_MAX_COVERAGE_DIFFERENCE, S1_MAX_STEPS,
    S1_MIN_EXACT_BASIS_POINTS,
};

struct Zero;
impl Clock for Zero {
    fn now(&mut self) -> u64 {
        0
    }
}

fn sphere() -> (Vec<Vec3>, Vec<[u16; 3]>) {
    (
        spheres::S1_POSITIONS.to_vec(),
        spheres::S1_TRIANGLES.to_vec(),
    )
}

/// Renders with buffers of `pixels` colour and depth values; the image too.
fn render_with(
    pixels: usize,
    f: impl FnOnce(&mut Buffers<'_>) -> Measure,
) -> (Measure, Vec<Rgb565>) {
    render_slots(pixels, microshade_bench::S1_ACTIVE_SLOTS, f)
}

/// [`render_with`] and `slots` band walker entries.
fn render_slots<R>(
    pixels: usize,
    slots: usize,
    f: impl FnOnce(&mut Buffers<'_>) -> R,
) -> (R, Vec<Rgb565>) {
    let mut color = vec![Rgb565::BLACK; pixels];
    let mut depth = vec![0u16; pixels];
    let mut cache = vec![CachedVertex::default(); microshade_bench::MAX_VERTICES];
    let mut frame_cache = vec![GouraudVertex::default(); microshade_bench::VERTICES];
    let mut frame_cache_nodepth = vec![GouraudVertexNoDepth::default(); microshade_bench::VERTICES];
    let mut bins = vec![0u16; microshade_bench::S1_BIN_ENTRIES];
    let mut active = vec![ActiveTriangle::EMPTY; slots];
    let mut buf = Buffers {
        color: &mut color,
        depth: &mut depth,
        cache: &mut cache,
        frame_cache: &mut frame_cache,
        frame_cache_nodepth: &mut frame_cache_nodepth,
        bins: &mut bins,
        active: &mut active,
    };
    (f(&mut buf), color)
}

fn render(scene: Scene) -> Measure {
    render_with(PIXELS, |buf| {
        run(scene, buf, &mut Zero).expect("scene renders")
    })
    .0
}

fn render_variant(v: &Variant) -> Measure {
    render_with(PIXELS, |buf| {
        run_variant(v, buf, &mut Zero).expect("variant renders")
    })
    .0
}

/// S1's definition as its generator writes it (`ref/S1_sphere.obj`): positions rounded to
/// the 16.16 grid (ties to even) and 0-based triangles.
fn s1_definition() -> (Vec<[i32; 3]>, Vec<[u16; 3]>) {
    let obj = include_str!("../../ref/S1_sphere.obj");
    let (mut v, mut f) = (Vec::new(), Vec::new());
    for line in obj.lines() {
        let w: Vec<&str> = line.split_whitespace().collect();
        match w.first() {
            Some(&"v") => v.push([1, 2, 3].map(|k| {
                (w[k].parse::<f64>().expect("number") * 65536.0).round_ties_even() as i32
            })),
            Some(&"f") => f.push([1, 2, 3].map(|k| {
                let i = w[k].split("//").next().expect("index");
                i.parse::<u16>().expect("index") - 1
            })),
            _ => {}
        }
    }
    (v, f)
}

#[test]
fn baked_sphere_is_s1_definition_and_uv_sphere() {
    let (p, t) = sphere();
    let bits: Vec<[i32; 3]> = p
        .iter()
        .map(|v| [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()])
        .collect();
    let (dv, df) = s1_definition();
    assert_eq!((dv.len(), df.len()), (VERTICES, 960));
    for (i, (a, b)) in bits.iter().zip(&dv).enumerate() {
        assert_eq!(a, b, "vertex {i}");
    }
    assert_eq!(t, df);
    // The library's generator gives the same mesh (the firmware bakes it to keep it in flash
    // and to keep the generator's code out of the firmware's size).
    let size = uv_sphere_size(32, 16).expect("size");
    let mut up = vec![Vec3::ZERO; size.vertices];
    let mut un = vec![Vec3::ZERO; size.vertices];
    let mut ut = vec![[0u16; 3]; size.triangles];
    uv_sphere(1.0, 32, 16, &mut up, &mut un, &mut ut).expect("uv_sphere");
    assert_eq!(ut, t);
    for (i, (a, b)) in up.iter().zip(&p).enumerate() {
        for (x, y) in [(a.x, b.x), (a.y, b.y), (a.z, b.z)] {
            assert!(
                (x.to_bits() - y.to_bits()).abs() <= 1,
                "vertex {i}: {a:?} {b:?}"
            );
        }
    }
}

#[test]
fn s1_agrees_with_mesa() {
    let (m, image) = render_with(PIXELS, |buf| run(Scene::S1, buf, &mut Zero).expect("S1"));
    let (reference, w, h) = decode_565_png(MESA_S1_PNG).expect("reference PNG");
    assert_eq!((w, h), (240, 240));
    let c = compare(&image, &reference).expect("same size");
    assert!(m.pixels >= c.both);
    assert!(
        c.exact_basis_points() >= S1_MIN_EXACT_BASIS_POINTS
            && c.max_steps <= S1_MAX_STEPS
            && c.coverage_difference <= S1_MAX_COVERAGE_DIFFERENCE,
        "{c:?}"
    );
    // The comparison can fail: a frame one step off everywhere is rejected.
    let off: Vec<Rgb565> = image
        .iter()
        .map(|p| {
            if *p == Rgb565::BLACK {
                *p
            } else {
                Rgb565::new(p.r() ^ 1, p.g(), p.b())
            }
        })
        .collect();
    let c = compare(&off, &reference).expect("same size");
    assert!(c.exact_basis_points() < S1_MIN_EXACT_BASIS_POINTS, "{c:?}");
}

#[test]
fn sphere_is_the_normative_mesh() {
    let (p, t) = sphere();
    assert_eq!((p.len(), t.len()), (482, 960));
    let f = |v: Vec3| v.to_f32().map(f64::from);
    assert_eq!(f(p[0]), [0.0, 1.0, 0.0]);
    assert_eq!(f(p[481]), [0.0, -1.0, 0.0]);
    for v in &p {
        let [x, y, z] = f(*v);
        assert!(((x * x + y * y + z * z).sqrt() - 1.0).abs() < 1e-4);
    }
    let mut used = vec![false; p.len()];
    for tri in &t {
        let [a, b, c] = tri.map(|i| f(p[usize::from(i)]));
        let d1 = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let d2 = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
        let n = [
            d1[1] * d2[2] - d1[2] * d2[1],
            d1[2] * d2[0] - d1[0] * d2[2],
            d1[0] * d2[1] - d1[1] * d2[0],
        ];
        let centroid = [0, 1, 2].map(|k| a[k] + b[k] + c[k]);
        // Counter-clockwise seen from outside: the normal points away from the centre.
        assert!(
            n[0] * centroid[0] + n[1] * centroid[1] + n[2] * centroid[2] > 0.0,
            "{tri:?}"
        );
        for i in tri {
            used[usize::from(*i)] = true;
        }
    }
    assert!(used.iter().all(|&u| u));
}

#[test]
fn bands_give_the_whole_frame() {
    let whole = render(Scene::S1);
    let coarse = render(Scene::Coarse);
    for (scene, base) in [
        (Scene::S1Bands, &whole),
        (Scene::S1Band8, &whole),
        (Scene::S1Band8NoDepth, &whole),
        (Scene::CoarseBand4, &coarse),
    ] {
        let rows = scene.band_rows().expect("banded");
        let pixels = 240 * usize::from(rows);
        // Band-sized buffers are enough, as on the 16 KiB firmware.
        let (bands, _) = render_with(pixels, |buf| run(scene, buf, &mut Zero).expect("bands"));
        assert_eq!(
            (bands.checksum, bands.pixels),
            (base.checksum, base.pixels),
            "{scene:?}"
        );
        if scene.prepared().is_some() {
            // Culled once: the whole frame's counts, each visible triangle binned once.
            assert_eq!(bands.stats.triangles, base.stats.triangles, "{scene:?}");
            assert_eq!(bands.stats.rasterized, base.stats.rasterized, "{scene:?}");
            assert_eq!(
                bands.stats.rasterized as usize,
                microshade_bench::S1_VISIBLE,
                "{scene:?}"
            );
            if rows == 8 {
                assert_eq!(
                    bands.active as usize,
                    microshade_bench::S1_ACTIVE,
                    "{scene:?}"
                );
            }
            assert!(bands.active > 0);
        } else {
            assert_eq!(
                bands.stats.triangles,
                u32::from(240 / rows) * base.stats.triangles,
                "{scene:?}"
            );
        }
    }
    assert_ne!(coarse.checksum, whole.checksum);
}

#[test]
fn every_mode_covers_the_same_pixels() {
    let s1 = render(Scene::S1);
    // The sphere's silhouette: radius cot(22.5°)/√8 · 120 ≈ 102.4 pixels.
    let r = (1.0 / (22.5f64.to_radians().tan() * 8f64.sqrt())) * 120.0;
    let area = std::f64::consts::PI * r * r;
    assert!(
        (f64::from(s1.pixels) - area).abs() < 0.01 * area,
        "{} vs {area}",
        s1.pixels
    );
    for scene in [Scene::S2, Scene::S3] {
        let m = render(scene);
        assert_eq!(m.pixels, s1.pixels, "{scene:?}");
        assert_ne!(m.checksum, s1.checksum, "{scene:?}");
    }
}

#[test]
fn variants_are_distinct_and_named_after_their_setting() {
    for (i, v) in VARIANTS.iter().enumerate() {
        assert!(
            VARIANTS[i + 1..]
                .iter()
                .all(|w| w.name != v.name && *w != *v),
            "{} twice",
            v.name
        );
        assert!(
            POW_TABLE_SIZES.contains(&v.config.pow_entries),
            "{}",
            v.name
        );
        assert!(v.scene.band_rows().is_none(), "{}", v.name);
        let d = Config::DEFAULT;
        let c = v.config;
        if c.skip != Skip::Off {
            // The skips: named after theirs, every other setting the default.
            assert_eq!(v.name, format!("{}-{}", v.scene.name(), c.skip.name()));
            assert_eq!(
                Config {
                    skip: Skip::Off,
                    ..c
                },
                d,
                "{}",
                v.name
            );
            continue;
        }
        let quad = match c.phong {
            PhongEval::Exact => None,
            PhongEval::Quadratic { tolerance: 4 } => Some("quad".to_string()),
            PhongEval::Quadratic { tolerance: u8::MAX } => Some("quad-unchecked".to_string()),
            PhongEval::Quadratic { tolerance } => Some(format!("quad{tolerance}")),
        };
        if !v.scene.is_s123() {
            // The further scenes are named after themselves, with "-quad" for the fitted Phong.
            let want = match &quad {
                None => v.scene.name().to_string(),
                Some(_) => format!("{}-quad", v.scene.name()),
            };
            assert_eq!(v.name, want);
            continue;
        }
        let suffix = if let Some(q) = quad {
            q
        } else if c.pow_entries != d.pow_entries || c == d {
            format!("K{}", c.pow_entries)
        } else if c.subpixel_bits != d.subpixel_bits {
            format!("sub{}", c.subpixel_bits)
        } else {
            match c.interpolation {
                Interpolation::Perspective { log2_step } => format!("persp{log2_step}"),
                Interpolation::Linear => unreachable!("{}", v.name),
            }
        };
        // One setting changed at a time.
        let changed = usize::from(c.pow_entries != d.pow_entries)
            + usize::from(c.subpixel_bits != d.subpixel_bits)
            + usize::from(c.interpolation != d.interpolation)
            + usize::from(c.phong != d.phong);
        assert!(changed <= 1, "{}", v.name);
        assert_eq!(v.name, format!("{}-{suffix}", v.scene.name()));
    }
}

#[test]
fn variants_at_the_defaults_are_the_scenes() {
    let controls: Vec<&Variant> = VARIANTS
        .iter()
        .filter(|v| v.config == Config::DEFAULT && v.scene.is_s123())
        .collect();
    assert_eq!(controls.len(), 3);
    for v in controls {
        let (a, b) = (render_variant(v), render(v.scene));
        assert_eq!((a.checksum, a.pixels), (b.checksum, b.pixels), "{}", v.name);
        assert_eq!(a.stats, b.stats, "{}", v.name);
    }
}

#[test]
fn every_variant_changes_the_frame_it_should() {
    let base = [Scene::S1, Scene::S2, Scene::S3].map(|s| (s, render(s)));
    for v in VARIANTS
        .iter()
        .filter(|v| v.config != Config::DEFAULT && v.scene.is_s123() && v.config.skip == Skip::Off)
    {
        let m = render_variant(v);
        let b = &base.iter().find(|(s, _)| *s == v.scene).expect("base").1;
        if v.config.phong == (PhongEval::Quadratic { tolerance: 0 }) {
            // At tolerance 0 every triangle whose fit is off anywhere falls back to exact
            // evaluation, so the frame may well be S2's: nothing to require.
            assert_eq!(m.pixels, b.pixels, "{}", v.name);
            continue;
        }
        assert_ne!(
            m.checksum, b.checksum,
            "{}: same frame as {:?}",
            v.name, v.scene
        );
        if v.config.subpixel_bits == Config::DEFAULT.subpixel_bits {
            // Lighting tables and interpolation do not move edges.
            assert_eq!(m.pixels, b.pixels, "{}", v.name);
        } else {
            let d = f64::from(m.pixels.abs_diff(b.pixels)) / f64::from(b.pixels);
            assert!(
                d < 0.002,
                "{}: {} pixels against {}",
                v.name,
                m.pixels,
                b.pixels
            );
        }
    }
}

/// Issue 9 §3: every skip draws its control's frame to the bit. The depth and row skips draw
/// the scene's own frame; the zero-specular frames (another material) match the general
/// evaluation's, and differ from the scene's (so the material did change).
#[test]
fn skip_variants_draw_their_controls_frames() {
    let by_name = |n: &str| {
        let v = VARIANTS
            .iter()
            .find(|v| v.name == n)
            .unwrap_or_else(|| panic!("{n}"));
        render_variant(v)
    };
    let mut seen = 0;
    for v in VARIANTS.iter().filter(|v| v.config.skip != Skip::Off) {
        let m = render_variant(v);
        let control = match v.config.skip {
            Skip::Spec0 { skipped: true } => by_name(&format!("{}-spec0-general", v.scene.name())),
            Skip::Spec0 { skipped: false } => {
                let own = render(v.scene);
                assert_ne!(m.checksum, own.checksum, "{}", v.name);
                continue;
            }
            // The wide ramp is a variant's scene only (its 320 × 180 frame is the variants'
            // path): its control is the `wide` variant.
            _ if v.scene == Scene::Wide => by_name("wide"),
            _ => render(v.scene),
        };
        assert_eq!(
            (m.checksum, m.pixels),
            (control.checksum, control.pixels),
            "{}",
            v.name
        );
        assert_eq!(m.stats, control.stats, "{}", v.name);
        seen += 1;
    }
    assert_eq!(seen, 7);
}

/// The 16 KiB firmware's scene: S1 in 8-row bands without depth through the fixed
/// configuration (`run_fixed`) is S1 to the bit, in band-sized buffers; the walker needs
/// exactly the measured `S1_ACTIVE` entries (one fewer fails, as `ActiveFull`, not with a
/// wrong image).
#[test]
fn the_microbit_scene_is_s1_and_needs_s1_active_entries() {
    let whole = render(Scene::S1);
    let scene = Scene::S1Band8NoDepth;
    let pixels = 240 * 8;
    let bands = microshade_bench::S1_ACTIVE;
    let (fixed, _) = render_slots(pixels, bands, |buf| {
        microshade_bench::run_fixed(scene, buf, &mut Zero)
    });
    let fixed = fixed.expect("S1_ACTIVE entries are enough");
    assert_eq!(
        (fixed.checksum, fixed.pixels),
        (whole.checksum, whole.pixels)
    );
    assert_eq!(fixed.active as usize, bands);
    for run in [
        microshade_bench::run::<Zero>,
        microshade_bench::run_fixed::<Zero>,
    ] {
        let (short, _) = render_slots(pixels, bands - 1, |buf| run(scene, buf, &mut Zero));
        assert_eq!(short, Err(microshade_bench::BenchError::Draw));
    }
}
