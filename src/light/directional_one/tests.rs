//! The per-pixel path of one directional light ([`DirectionalOne`]) against OpenGL's
//! equation in f64, written from docs/lighting-model.md: `ke + ga·ka + la·ka +
//! ld·kd·max(N·L, 0) + ls·ks·max(N·H, 0)^n` (the last term only where `N·L > 0`), each
//! channel clamped to 1, times the format's scale, rounded to the nearest level.
extern crate std;
use super::*;
use crate::light::{Light, LightModel, LightPosition, Material, Specular, Viewer};
use crate::math::{Rgb, Vec3};

/// A seeded generator (SplitMix64), so that every run samples the same normals.
struct Rng(u64);

impl Rng {
    fn f(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn norm(v: [f64; 3]) -> [f64; 3] {
    let l = dot(v, v).sqrt();
    v.map(|c| c / l)
}

/// The colours of one case, each channel different so that no channel stands in for
/// another: emission, global ambient, and light × material for ambient, diffuse, specular.
struct Colours {
    ke: [f32; 3],
    ga: [f32; 3],
    ka: [f32; 3],
    la: [f32; 3],
    kd: [f32; 3],
    ld: [f32; 3],
    ks: [f32; 3],
    ls: [f32; 3],
}

const DIM: Colours = Colours {
    ke: [0.02, 0.0, 0.05],
    ga: [0.2, 0.3, 0.1],
    ka: [0.3, 0.2, 0.4],
    la: [0.1, 0.25, 0.0],
    kd: [0.5, 0.3, 0.6],
    ld: [0.9, 0.7, 0.5],
    ks: [0.6, 0.9, 0.3],
    ls: [0.8, 0.5, 1.0],
};

/// Bright enough that channels clamp at the highlight.
const BRIGHT: Colours = Colours {
    ke: [0.1, 0.2, 0.0],
    ga: [0.5, 0.5, 0.5],
    ka: [0.6, 0.3, 0.9],
    la: [0.3, 0.6, 0.2],
    kd: [0.9, 0.8, 1.0],
    ld: [1.0, 0.9, 0.8],
    ks: [1.0, 1.0, 0.9],
    ls: [1.0, 0.8, 1.0],
};

fn rgb(c: [f32; 3]) -> Rgb {
    Rgb::from_f32(c[0], c[1], c[2]).expect("colour")
}

fn lighting(l: [f64; 3], c: &Colours, n: u8) -> Lighting<1> {
    let dir = Vec3::from_f32(l[0] as f32, l[1] as f32, l[2] as f32).expect("direction");
    let mut light = Light::directional(dir);
    light.ambient = rgb(c.la);
    light.diffuse = rgb(c.ld);
    light.specular = rgb(c.ls);
    let model = LightModel {
        global_ambient: rgb(c.ga),
        viewer: Viewer::Infinite,
        specular: Specular::HalfVector,
        ..LightModel::opengl()
    };
    let material = Material {
        emission: rgb(c.ke),
        ambient: rgb(c.ka),
        diffuse: rgb(c.kd),
        specular: rgb(c.ks),
        shininess: n,
    };
    Lighting::new(&model, &[light], &material).expect("lighting")
}

/// The level, unrounded, of channel `i` at unit normal `nv`.
fn want(l: [f64; 3], c: &Colours, n: u8, nv: [f64; 3], i: usize, scale: u32) -> f64 {
    let f = |a: [f32; 3]| f64::from(a[i]);
    let l = norm(l);
    let nl = dot(nv, l);
    let hv = [l[0], l[1], l[2] + 1.0];
    let spec = if nl <= 0.0 {
        0.0
    } else if dot(hv, hv) == 0.0 {
        // L + V = 0: GL's N·H is 0, and 0^0 = 1.
        if n == 0 {
            1.0
        } else {
            0.0
        }
    } else {
        dot(nv, norm(hv)).max(0.0).powi(i32::from(n))
    };
    let v = f(c.ke)
        + f(c.ga) * f(c.ka)
        + f(c.la) * f(c.ka)
        + f(c.ld) * f(c.kd) * nl.max(0.0)
        + f(c.ls) * f(c.ks) * spec;
    v.min(1.0) * f64::from(scale)
}

fn q15(v: f64) -> i32 {
    (v * 32768.0).round() as i32
}

/// Per-channel error statistics over one sweep.
#[derive(Default)]
struct Stats {
    max: f64,
    signed: f64,
    count: u64,
    clamped: u64,
    lit: u64,
}

/// Normals around the half vector (half of them within the highlight's width) and
/// anywhere; each through `turn` and `levels` at lengths and fractional bits the
/// interpolation produces: exactly unit at frac 0, then shorter and longer (the fast
/// path's range, up to 1.03, and both sides off it: 0.4, 1.1, 1.3) at frac 3 to 6, and
/// 1.9 at frac 0, whose components reach [2¹⁵, 2¹⁶): beyond the fast path, whose squares
/// would overflow.
fn sweep(l: [f64; 3], c: &Colours, n: u8, scale: [u32; 3], st: &mut Stats) {
    let lt = lighting(l, c, n);
    let one = lt.directional_one(scale).expect("one directional light");
    let ln = norm(l);
    // With no half vector (`L + V = 0`), around `L`, where the gate is open.
    let h = match [ln[0], ln[1], ln[2] + 1.0] {
        [0.0, 0.0, 0.0] => ln,
        hv => norm(hv),
    };
    let width = 1.5 / f64::from(n.max(1)).sqrt();
    let mut rng = Rng(u64::from(n) * 7 + u64::from(scale[1]));
    for k in 0..300 {
        let spread = if k % 2 == 0 { width } else { 1.5 };
        let d = [0, 1, 2].map(|_| (rng.f() * 2.0 - 1.0) * spread);
        let nv = norm([h[0] + d[0], h[1] + d[1], h[2] + d[2]]);
        // The gate's Q15 rounding decides ties: checked elsewhere.
        if dot(nv, ln).abs() < 2e-3 {
            continue;
        }
        let t = one.turn(nv.map(q15));
        for (len, frac) in [
            (1.0, 0),
            (0.97, 3),
            (1.02, 6),
            (0.4, 3),
            (1.1, 4),
            (1.3, 6),
            (1.9, 0),
            (3.0, 2),
        ] {
            let a = t.map(|x| (f64::from(x) * len * f64::from(1u32 << frac)).round() as i32);
            let got = if one.is_cross() {
                let g = one.levels::<SPEC_CROSS>(&a, frac, scale);
                assert_eq!(g, one.levels::<SPEC_ANY>(&a, frac, scale));
                g
            } else {
                one.levels::<SPEC_ANY>(&a, frac, scale)
            };
            for i in 0..3 {
                let w = want(l, c, n, nv, i, scale[i]);
                let e = f64::from(got[i]) - w;
                st.max = st.max.max(e.abs());
                st.signed += e;
                st.count += 1;
                st.clamped += u64::from(w >= f64::from(scale[i]));
                st.lit += u64::from(dot(nv, ln) > 0.0 && dot(nv, h) > 0.9);
            }
        }
    }
}

/// Every kind of power table (exponents 0, 1, 2–16, above 16), two light directions,
/// dim and clamping colours, 8-bit and 5/6-bit scales: each channel within 0.6 of a level
/// of the f64 value (rounding alone is 0.5), and the signed mean within 0.05 level (a
/// bias of half a level, truncation for rounding, fails it by tenfold).
#[test]
fn directional_one_levels_follow_the_f64_equation() {
    let mut st = Stats::default();
    for l in [[0.3, 0.4, 0.866], [-0.6, 0.2, 0.5]] {
        for c in [&DIM, &BRIGHT] {
            for n in [0u8, 1, 2, 5, 16, 17, 40, 128] {
                for scale in [[255, 255, 255], [31, 63, 31], [15, 255, 1]] {
                    sweep(l, c, n, scale, &mut st);
                }
            }
        }
    }
    let mean = st.signed / st.count as f64;
    std::println!(
        "max {:.3} level, signed mean {mean:.4}, {} values, {} clamped, {} near the highlight",
        st.max,
        st.count,
        st.clamped,
        st.lit
    );
    assert!(st.clamped > st.count / 50, "{} clamped", st.clamped);
    assert!(st.lit > st.count / 10, "{} lit", st.lit);
    assert!(st.max <= 0.6, "max {:.3}", st.max);
    assert!(mean.abs() <= 0.05, "signed mean {mean:.4}");
}

/// Turned normals whose squared length is exactly the fast path's bound 2³⁰ + 2²⁶
/// (2²⁶·17 = (3·2¹³)² + (2·2¹³)² + (2·2¹³)², every sign and order): the bound is
/// excluded, and they must be normalized like any other. The eye-frame normal is `R·a`,
/// `R = I − 2wwᵀ` with `w` along `H + V`, in f64.
#[test]
fn normals_at_the_fast_paths_bound_are_normalized() {
    let (l, n) = ([0.3, 0.4, 0.866], 40);
    let lt = lighting(l, &DIM, n);
    let one = lt.directional_one([255; 3]).expect("one directional light");
    let ln = norm(l);
    let h = norm([ln[0], ln[1], ln[2] + 1.0]);
    let w = norm([h[0], h[1], h[2] + 1.0]);
    for perm in [[0, 1, 2], [1, 0, 2], [1, 2, 0]] {
        for signs in 0..8 {
            let base = [3 << 13, 2 << 13, 2 << 13];
            let a: [i32; 3] = [0, 1, 2].map(|i| {
                let v = base[perm[i]];
                if signs >> i & 1 == 1 {
                    -v
                } else {
                    v
                }
            });
            let sq: i64 = a.iter().map(|&c| i64::from(c) * i64::from(c)).sum();
            assert_eq!(sq, (1 << 30) + (1 << 26));
            let t = norm(a.map(f64::from));
            let wt = dot(w, t);
            let nv = [0, 1, 2].map(|i| t[i] - 2.0 * w[i] * wt);
            let got = one.levels::<SPEC_CROSS>(&a, 0, [255; 3]);
            for i in 0..3 {
                let e = (f64::from(got[i]) - want(l, &DIM, n, nv, i, 255)).abs();
                assert!(e <= 0.6, "{a:?} channel {i}: {got:?}, error {e:.3}");
            }
        }
    }
}

/// Light straight from behind the eye: `L + V = 0`, no half vector. GL's `N·H` is then 0:
/// no specular term for `n > 0`, the whole of `ls·ks` for `n = 0` wherever `N·L > 0`.
#[test]
fn light_behind_the_eye_adds_no_highlight() {
    let mut st = Stats::default();
    for n in [0u8, 1, 5, 40] {
        sweep([0.0, 0.0, -1.0], &DIM, n, [255, 255, 255], &mut st);
    }
    let mean = st.signed / st.count as f64;
    assert!(st.max <= 0.6, "max {:.3}", st.max);
    assert!(mean.abs() <= 0.05, "signed mean {mean:.4}");
}

/// Only one directional light, seen by an infinite viewer with Blinn's term, at scales
/// up to 255 takes this path; any other lighting is the general evaluation's.
#[test]
fn directional_one_only_for_one_directional_light() {
    let lt = lighting([0.3, 0.4, 0.866], &DIM, 20);
    assert!(lt.directional_one([255, 255, 255]).is_some());
    assert!(lt.directional_one([255, 256, 255]).is_none());
    assert!(lt.directional_one([255, 255, 300]).is_none());
    let light = Light::directional(Vec3::from_f32(0.0, 0.0, 1.0).expect("direction"));
    let material = Material::DEFAULT;
    let two: Lighting<2> =
        Lighting::new(&LightModel::opengl(), &[light, light], &material).expect("two");
    assert!(two.directional_one([255; 3]).is_none());
    let local = LightModel {
        viewer: Viewer::Local,
        ..LightModel::opengl()
    };
    let l1: Lighting<1> = Lighting::new(&local, &[light], &material).expect("local");
    assert!(l1.directional_one([255; 3]).is_none());
    let reflect = LightModel {
        specular: Specular::Reflection,
        ..LightModel::opengl()
    };
    let l1: Lighting<1> = Lighting::new(&reflect, &[light], &material).expect("reflect");
    assert!(l1.directional_one([255; 3]).is_none());
    // A positional light that adds nothing is dropped: one light is left, directional,
    // but the pixels must be the unskipped evaluation's bit for bit, which rounds twice.
    let mut dark = Light::directional(Vec3::from_f32(0.0, 1.0, 0.0).expect("direction"));
    dark.position = LightPosition::Positional(Vec3::from_f32(1.0, 2.0, 3.0).expect("p"));
    dark.diffuse = Rgb::BLACK;
    dark.specular = Rgb::BLACK;
    let l2: Lighting<2> =
        Lighting::new(&LightModel::opengl(), &[light, dark], &material).expect("dropped");
    assert!(l2.is_directional() && l2.active_lights() == 1);
    assert!(l2.directional_one([255; 3]).is_none());
}
