//! The benchmark's scenes on the host: the sphere is the normative one, and the banded frame is
//! the whole frame; the configuration variants render what they say.

use embedded_graphics_core::pixelcolor::{Rgb565, RgbColor};
use microshade::math::Vec3;
use microshade::pipeline::CachedVertex;
use microshade::pipeline::Interpolation;
use microshade_bench::{
    generate_sphere, run, run_variant, Buffers, Clock, Config, Measure, Scene, Variant, PIXELS,
    POW_TABLE_SIZES, TRIANGLES, VARIANTS, VERTICES,
};

struct Zero;
impl Clock for Zero {
    fn now(&mut self) -> u64 {
        0
    }
}

fn sphere() -> (Vec<Vec3>, Vec<[u16; 3]>) {
    let mut p = Box::new([Vec3::ZERO; VERTICES]);
    let mut t = Box::new([[0u16; 3]; TRIANGLES]);
    generate_sphere(&mut p, &mut t);
    (p.to_vec(), t.to_vec())
}

fn render_with(f: impl FnOnce(&[Vec3], &[[u16; 3]], &mut Buffers<'_>) -> Measure) -> Measure {
    let (p, t) = sphere();
    let mut color = vec![Rgb565::BLACK; PIXELS];
    let mut depth = vec![0u16; PIXELS];
    let mut cache = vec![CachedVertex::default(); VERTICES];
    let mut buf = Buffers {
        color: &mut color,
        depth: &mut depth,
        cache: &mut cache,
    };
    f(&p, &t, &mut buf)
}

fn render(scene: Scene) -> Measure {
    render_with(|p, t, buf| run(scene, p, t, buf, &mut Zero).expect("scene renders"))
}

fn render_variant(v: &Variant) -> Measure {
    render_with(|p, t, buf| run_variant(v, p, t, buf, &mut Zero).expect("variant renders"))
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
    let bands = render(Scene::S1Bands);
    assert_eq!(bands.checksum, whole.checksum);
    assert_eq!(bands.pixels, whole.pixels);
    assert_eq!(bands.stats.triangles, 4 * whole.stats.triangles);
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
        assert_ne!(v.scene, Scene::S1Bands);
        let d = Config::DEFAULT;
        let c = v.config;
        let suffix = if c.pow_entries != d.pow_entries || c == d {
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
            + usize::from(c.interpolation != d.interpolation);
        assert!(changed <= 1, "{}", v.name);
        assert_eq!(v.name, format!("{}-{suffix}", v.scene.name()));
    }
}

#[test]
fn variants_at_the_defaults_are_the_scenes() {
    let controls: Vec<&Variant> = VARIANTS
        .iter()
        .filter(|v| v.config == Config::DEFAULT)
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
    for v in VARIANTS.iter().filter(|v| v.config != Config::DEFAULT) {
        let m = render_variant(v);
        let b = &base.iter().find(|(s, _)| *s == v.scene).expect("base").1;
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
