//! Quadratic Phong's terms and per-pixel evaluation against docs/lighting-model.md in f64:
//! the terms taken at a normal and evaluated there (no interpolation) must give the lighting
//! at that normal; the gap, the axis, the gain and `pow_up` against their documented formulas.
extern crate std;
use super::*;
use crate::light::{Light, LightModel, Material, Specular, Viewer};
use crate::math::test_rng::next;
use crate::math::{Rgb, Vec3};

type D3 = [f64; 3];

fn dot(a: D3, b: D3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn unit(v: D3) -> D3 {
    let l = dot(v, v).sqrt();
    if l > 0.0 {
        v.map(|c| c / l)
    } else {
        [0.0; 3]
    }
}
fn rgb(c: [f32; 3]) -> Rgb {
    Rgb::from_f32(c[0], c[1], c[2]).unwrap()
}
fn ch(c: Rgb) -> D3 {
    c.to_f32().map(f64::from)
}
fn q15(v: V3) -> D3 {
    [v.x, v.y, v.z].map(|c| f64::from(c) / 32768.0)
}
fn dir(l: &Light) -> D3 {
    match l.position {
        crate::light::LightPosition::Directional(d) => unit(d.to_f32().map(f64::from)),
        _ => unreachable!(),
    }
}

/// GL's `max(N·L, 0)` and specular factor of one directional light at unit normal `n`
/// (infinite viewer), or `None` within 2·10⁻³ of the gate.
fn terms(l: D3, n: D3, half: bool, shin: u8) -> Option<(f64, f64)> {
    let ndl = dot(n, l);
    if ndl.abs() < 2e-3 {
        return None;
    }
    let c = if half {
        dot(n, unit([l[0], l[1], l[2] + 1.0]))
    } else {
        2.0 * n[2] * ndl - l[2]
    };
    let s = if ndl > 0.0 {
        c.max(0.0).powi(i32::from(shin))
    } else {
        0.0
    };
    Some((ndl.max(0.0), s))
}

/// The lighting at `n` in f64, each channel clamped to 1.
fn want(m: &LightModel, lights: &[Light], k: &Material, n: D3) -> Option<D3> {
    let (ke, ka, kd, ks) = (ch(k.emission), ch(k.ambient), ch(k.diffuse), ch(k.specular));
    let ga = ch(m.global_ambient);
    let mut sum: D3 = core::array::from_fn(|i| ke[i] + ga[i] * ka[i]);
    for lt in lights {
        let half = matches!(m.specular, Specular::HalfVector);
        let (d, s) = terms(dir(lt), n, half, k.shininess)?;
        let (la, ld, ls) = (ch(lt.ambient), ch(lt.diffuse), ch(lt.specular));
        for i in 0..3 {
            sum[i] += la[i] * ka[i] + ld[i] * kd[i] * d + ls[i] * ks[i] * s;
        }
    }
    Some(sum.map(|c| c.min(1.0)))
}

fn lights() -> [Light; 3] {
    let mut a = Light::directional(Vec3::from_f32(0.3, 0.5, 1.0).unwrap());
    a.ambient = rgb([0.05, 0.1, 0.0]);
    a.diffuse = rgb([0.7, 0.5, 0.3]);
    a.specular = rgb([0.6, 0.9, 0.4]);
    let mut b = Light::directional(Vec3::from_f32(-0.8, 0.1, 0.4).unwrap());
    b.diffuse = rgb([0.3, 0.6, 0.5]);
    b.specular = rgb([0.5, 0.2, 0.7]);
    // From behind the surface's usual side: L·V < 0.
    let mut c = Light::directional(Vec3::from_f32(0.2, -0.6, -0.3).unwrap());
    c.ambient = rgb([0.0, 0.05, 0.1]);
    c.diffuse = rgb([0.4, 0.2, 0.6]);
    c.specular = rgb([0.3, 0.3, 0.1]);
    [a, b, c]
}

fn material(n: u8) -> Material {
    Material {
        emission: rgb([0.0, 0.0, 0.03125]),
        ambient: rgb([0.3125, 0.5, 0.1875]),
        diffuse: rgb([0.8125, 0.625, 0.6875]),
        specular: rgb([0.6875, 0.5, 0.875]),
        shininess: n,
    }
}

fn models() -> [LightModel; 2] {
    let g = LightModel {
        global_ambient: rgb([0.1, 0.2, 0.05]),
        viewer: Viewer::Infinite,
        ..LightModel::opengl()
    };
    let c = LightModel {
        specular: Specular::Reflection,
        ..g
    };
    [g, c]
}

/// A random unit normal in Q15 (the form quadratic Phong takes it in), and it in f64.
fn normal(st: &mut u64) -> (V3, D3) {
    let mut r = || (next(st) as f64 / u64::MAX as f64) * 2.0 - 1.0;
    let d = unit([r(), r(), r() + 0.4]);
    let q = normalize(V3::new(
        (d[0] * 16384.0) as i32,
        (d[1] * 16384.0) as i32,
        (d[2] * 16384.0) as i32,
    ));
    (q, unit(q15(q)))
}

const SCALES: [[u32; 3]; 3] = [[255; 3], [31, 63, 31], [15, 255, 1]];
const EXPONENTS: [u8; 8] = [0, 1, 2, 5, 16, 17, 40, 128];

/// The terms at a normal, evaluated at that normal, are the lighting there: every kind of
/// specular table, both specular forms, one light (`M = 1`) and three in four slots, every
/// scale. Limits: max 0.65 of a level (measured 0.584; rounding alone is 0.5), signed mean
/// within 0.06 (measured −0.047: the terms are truncated).
#[test]
fn terms_evaluated_where_taken_follow_the_f64_equation() {
    let all = lights();
    let mut st = 777u64;
    let (mut worst, mut signed, mut count) = (0f64, 0f64, 0u64);
    for m in models() {
        for set in [&all[..1], &all[..]] {
            for shin in EXPONENTS {
                let k = material(shin);
                let lt: Lighting<3> = Lighting::new(&m, set, &k).unwrap();
                assert_eq!(lt.quadratic_lights(), Some(set.len()));
                for scale in SCALES {
                    for _ in 0..150 {
                        let (nq, n) = normal(&mut st);
                        let Some(w) = want(&m, set, &k, n) else {
                            continue;
                        };
                        let got = if set.len() == 1 {
                            let a = lt.quadratic_terms(0, nq);
                            lt.quadratic_shade::<1>(scale).levels(&a, scale)
                        } else {
                            let mut a = [0i32; 8];
                            for j in 0..3 {
                                let t = lt.quadratic_terms(j, nq);
                                a[2 * j] = t[0];
                                a[2 * j + 1] = t[1];
                            }
                            lt.quadratic_shade::<4>(scale).levels(&a, scale)
                        };
                        for i in 0..3 {
                            let e = f64::from(got[i]) - w[i] * f64::from(scale[i]);
                            worst = worst.max(e.abs());
                            signed += e;
                            count += 1;
                            assert!(
                                e.abs() < 0.65,
                                "{:?} lights {} n {shin} scale {scale:?} N {n:?}: {got:?} against {w:?}",
                                m.specular,
                                set.len()
                            );
                        }
                    }
                }
            }
        }
    }
    let mean = signed / count as f64;
    std::println!("worst {worst} signed mean {mean} over {count}");
    assert!(mean.abs() < 0.06, "mean {mean} worst {worst}");
}

/// Terms for lights the lighting does not have, or not directional, are zero; the count is
/// `None` where the lighting depends on more than the normal.
#[test]
fn terms_only_for_directional_lights_seen_from_infinity() {
    let [a, ..] = lights();
    let k = material(5);
    let [g, _] = models();
    let lt: Lighting<3> = Lighting::new(&g, &[a], &k).unwrap();
    let (nq, _) = normal(&mut 3);
    assert_eq!(lt.quadratic_terms(1, nq), [0, 0]);
    assert_eq!(lt.quadratic_gap(1, [1 << 28, 5], [0, 0]), 0);
    assert!(lt.quadratic_axis(1).is_none());
    let local = LightModel {
        viewer: Viewer::Local,
        ..g
    };
    let lt: Lighting<3> = Lighting::new(&local, &[a], &k).unwrap();
    assert_eq!(lt.quadratic_lights(), None);
    let p = Light::point(Vec3::from_f32(0.0, 1.0, 2.0).unwrap());
    let lt: Lighting<3> = Lighting::new(&g, &[a, p], &k).unwrap();
    assert_eq!(lt.quadratic_lights(), None);
    assert_eq!(lt.quadratic_terms(1, nq), [0, 0]);
    assert!(lt.quadratic_axis(1).is_none());
}

/// `quadratic_arg` at cosine `c`: the cosine itself in Q29 for exponent 1, 0 for exponent 0,
/// and for the tables a position whose power is `max(c, 0)^n` (within the tables' error and
/// the position's truncation) and which grows continuously as `c` falls, through 0 (where
/// for `n = 17` the table's clamp `2·end` is still above sin² = 1) and on to −1.
#[test]
fn specular_argument_is_a_table_position_of_the_power() {
    let [g, _] = models();
    let sun = [lights()[0]];
    for shin in EXPONENTS {
        let lt: Lighting<1> = Lighting::new(&g, &sun, &material(shin)).unwrap();
        let mut last = i32::MIN;
        for c in (-33000..=33000).rev().step_by(7) {
            let (arg, table) = lt.quadratic_arg(c);
            let cc = f64::from(c.clamp(-32768, 32768)) / 32768.0;
            assert_eq!(table, shin >= 2, "n {shin}");
            match shin {
                0 => assert_eq!(arg, 0),
                1 => assert_eq!(arg, c.clamp(-32768, 32768) << 14),
                _ => {
                    assert!(arg >= last, "n {shin} c {c}: {arg} after {last}");
                    // Continuous: a step of 7 in `c` moves the position by at most 422 000
                    // (sin² at c = 1, n = 128), through c = 0 too, where sin² meets 2 − sin².
                    assert!(
                        last == i32::MIN || arg - last < (127 << 20) / 64,
                        "n {shin} c {c}"
                    );
                    last = arg;
                    let p = f64::from(lt.shine.at_index(arg)) / 32768.0;
                    let w = cc.max(0.0).powi(i32::from(shin));
                    assert!((p - w).abs() < 1.5e-3, "n {shin} c {c}: {p} against {w}");
                }
            }
        }
    }
}

/// The gap between the colours of two sets of terms: per channel `dif·|Δd| + spe·|Δs|` (Q15
/// colour, the largest channel) with `d = max(N·L, 0)` and `s` the specular factor, in f64
/// from the stored products, for pairs of normals 0.05 apart.
#[test]
fn gap_is_the_largest_channels_change() {
    let all = lights();
    let mut st = 4242u64;
    for m in models() {
        for shin in EXPONENTS {
            let k = material(shin);
            let lt: Lighting<3> = Lighting::new(&m, &all, &k).unwrap();
            let half = matches!(m.specular, Specular::HalfVector);
            for _ in 0..100 {
                let (n1, f1) = normal(&mut st);
                let (d, _) = normal(&mut st);
                let n2 = normalize(V3::new(n1.x + d.x / 20, n1.y + d.y / 20, n1.z + d.z / 20));
                let f2 = unit(q15(n2));
                for (j, light) in all.iter().enumerate() {
                    let l = dir(light);
                    let (Some((d1, s1)), Some((d2, s2))) =
                        (terms(l, f1, half, shin), terms(l, f2, half, shin))
                    else {
                        continue;
                    };
                    let p = &lt.lights[j];
                    let w = (0..3)
                        .map(|i| {
                            f64::from(p.dif[i]) * (d1 - d2).abs()
                                + f64::from(p.spe[i]) * (s1 - s2).abs()
                        })
                        .fold(0.0, f64::max);
                    let got =
                        lt.quadratic_gap(j, lt.quadratic_terms(j, n1), lt.quadratic_terms(j, n2));
                    let got = f64::from(got);
                    // The tables' error (5.4·10⁻⁴) on two values, and the Q15 roundings.
                    assert!(
                        (got - w).abs() < 48.0,
                        "n {shin} light {j}: {got} against {w}"
                    );
                }
            }
        }
    }
}

/// The axis: the half vector, or for the reflection form the bisector of `L` and `V` with
/// `L·V`; `(0, 0, 1)` for a light straight behind (`L = −V`), whose bisector is undefined.
#[test]
fn axis_bisects_the_light_and_the_viewer() {
    let all = lights();
    let back = Light::directional(Vec3::from_f32(0.0, 0.0, -2.0).unwrap());
    let set = [all[0], all[1], all[2], back];
    for m in models() {
        let k = material(5);
        let lt: Lighting<4> = Lighting::new(&m, &set, &k).unwrap();
        for (j, light) in set.iter().enumerate() {
            let l = dir(light);
            let (a, lv) = lt.quadratic_axis(j).unwrap();
            let half = matches!(m.specular, Specular::HalfVector);
            let w = if j == 3 {
                if half {
                    [0.0; 3]
                } else {
                    [0.0, 0.0, 1.0]
                }
            } else {
                unit([l[0], l[1], l[2] + 1.0])
            };
            let a = q15(a);
            assert!(
                (0..3).all(|i| (a[i] - w[i]).abs() < 3e-4),
                "{j}: {a:?} against {w:?}"
            );
            match lv {
                None => assert!(half),
                Some(lv) => {
                    assert!(!half);
                    assert!((f64::from(lv) / 32768.0 - l[2]).abs() < 1e-4, "{j}: {lv}");
                }
            }
        }
    }
}

/// `c^e` rounded up: never below the exact power, and above it by at most one step per
/// rounding (two a bit of the exponent).
#[test]
fn pow_up_is_an_upper_bound() {
    let mut st = 31u64;
    for e in 0..=128u32 {
        for _ in 0..200 {
            let c = next(&mut st) % 40000;
            let got = pow_up(c, e) as f64;
            let w = (c.min(32768) as f64 / 32768.0).powi(e as i32) * 32768.0;
            let slack = f64::from(e) + 2.0 * f64::from(32 - e.leading_zeros());
            assert!(
                got >= w - 1e-9 && got <= w + slack,
                "{c}^{e}: {got} against {w}"
            );
        }
    }
    assert_eq!(pow_up(0, 0), 32768);
    assert_eq!(pow_up(32768, 128), 32768);
}

/// The gain against its documented formula in f64 from the stored products, the stored
/// `L·V` and a constant peak: never below, and above by the roundings up only: the
/// reflection form's cosine by up to 3 steps, `pow_up` by its bound, the final shift by a
/// step a light.
#[test]
fn normal_gain_is_the_documented_slope() {
    let all = lights();
    for m in models() {
        let half = matches!(m.specular, Specular::HalfVector);
        for shin in EXPONENTS {
            let k = material(shin);
            for set in [&all[..1], &all[..]] {
                let lt: Lighting<3> = Lighting::new(&m, set, &k).unwrap();
                for peak in [-5000, 0, 1000, 16384, 30000, 32000, 32767, 32768, 40000] {
                    let got = lt.normal_gain(|_| peak) as f64;
                    let n = f64::from(shin);
                    // The exact slope, and it with the reflection form's cosine 3 steps up
                    // (its two products rounded up, then `L·V` subtracted).
                    let (mut w, mut hi) = (0.0, 0.0);
                    for j in 0..set.len() {
                        let p = &lt.lights[j];
                        let c = f64::from(peak.clamp(0, 32768)) / 32768.0;
                        let (c, up) = if half {
                            (c, c)
                        } else {
                            let Source::Directional { l, .. } = p.source else {
                                unreachable!()
                            };
                            let lv = f64::from(l.z) / 32768.0;
                            let c = (c * c * (1.0 + lv) - lv).clamp(0.0, 1.0);
                            (c, (c + 3.0 / 32768.0).min(1.0))
                        };
                        let kf = if half { 1.0 } else { 4.0 };
                        // `pow_up`'s bound (`pow_up_is_an_upper_bound`): `n − 1` plus two
                        // steps a bit of `n − 1` above the exact power.
                        let slack = (n - 1.0 + 16.0) / 32768.0;
                        let gain = |c: f64, slack: f64| {
                            let slope = if shin == 0 {
                                0.0
                            } else {
                                n * (c.powf(n - 1.0) + slack)
                            };
                            (0..3)
                                .map(|i| f64::from(p.dif[i]) + f64::from(p.spe[i]) * slope * kf)
                                .fold(0.0, f64::max)
                        };
                        w += gain(c, 0.0);
                        hi += gain(up, slack);
                    }
                    let lights = set.len() as f64;
                    assert!(
                        got >= w && got <= hi + lights,
                        "{:?} n {shin} lights {lights} peak {peak}: {got} against {w}..{hi}",
                        m.specular
                    );
                }
            }
        }
    }
}

/// Checked by hand for one light: diffuse 0.5, specular 0.25, n = 4, half vector, the peak
/// 1: `0.5 + 0.25·4·1³ = 1.5`, and the final rounding up: 49 153. A light without an axis (a
/// positional one) takes the slope `n` (documented), the same here.
#[test]
fn normal_gain_by_hand() {
    let [g, _] = models();
    let mut sun = Light::directional(Vec3::from_f32(0.0, 0.0, 1.0).unwrap());
    sun.diffuse = Rgb::from_bits(16384, 16384, 16384);
    sun.specular = Rgb::from_bits(8192, 8192, 8192);
    let k = Material {
        diffuse: Rgb::WHITE,
        specular: Rgb::WHITE,
        shininess: 4,
        ..material(4)
    };
    let lt: Lighting<1> = Lighting::new(&g, &[sun], &k).unwrap();
    assert_eq!(lt.normal_gain(|_| 32768), 49153);
    let lamp = Light {
        position: crate::light::LightPosition::Positional(Vec3::from_f32(0.0, 0.0, 1.0).unwrap()),
        ..sun
    };
    let lt: Lighting<1> = Lighting::new(&g, &[lamp], &k).unwrap();
    assert!(lt.quadratic_axis(0).is_none());
    assert_eq!(lt.normal_gain(|_| 0), 49153);
}

/// The specular argument is continuous through `c = 0` at normals too: pairs of normals 10⁻³
/// apart on either side of the specular cosine's zero give positions 10⁻³ apart in sin²
/// (`n = 17`, whose table clamp lies beyond sin² = 1), for both specular forms.
#[test]
fn specular_terms_are_continuous_through_zero() {
    let sun = [Light::directional(Vec3::from_f32(0.3, 0.2, 1.0).unwrap())];
    for m in models() {
        let lt: Lighting<1> = Lighting::new(&m, &sun, &material(17)).unwrap();
        let half = matches!(m.specular, Specular::HalfVector);
        let l = dir(&sun[0]);
        // Normals in the plane of L and V, turned through the zero of the cosine: 90° from
        // the half vector, or 45° from the bisector (in that plane `R·V = cos 2φ`).
        let a = unit([l[0], l[1], l[2] + 1.0]);
        let b = unit([-a[2] * a[0], -a[2] * a[1], 1.0 - a[2] * a[2]]);
        let mut prev: Option<i32> = None;
        for i in -40..=40 {
            let theta = if half { 90.0f64 } else { 45.0 }.to_radians() + f64::from(i) * 5e-4;
            let n = [0, 1, 2].map(|k| a[k] * theta.cos() + b[k] * theta.sin());
            let nq = normalize(V3::new(
                (n[0] * 32768.0).round() as i32,
                (n[1] * 32768.0).round() as i32,
                (n[2] * 32768.0).round() as i32,
            ));
            let t = lt.quadratic_terms(0, nq)[1];
            if let Some(p) = prev {
                assert!(
                    (t - p).abs() < 1 << 20,
                    "{:?} {i}: {t} after {p}",
                    m.specular
                );
            }
            prev = Some(t);
        }
    }
}

/// The specular gate of quadratic Phong is GL's `N·L > 0` two Q15 steps up, as the exact
/// path's: shut for perpendicular integer pairs (shininess 0 would add the whole specular
/// colour), open at `N·L` = 5 steps (1.5·10⁻⁴), where GL adds it.
#[test]
fn specular_gate_is_at_two_steps() {
    let g = LightModel {
        global_ambient: Rgb::BLACK,
        ..models()[0]
    };
    let k = Material {
        emission: Rgb::BLACK,
        ambient: Rgb::BLACK,
        diffuse: Rgb::BLACK,
        specular: Rgb::WHITE,
        shininess: 0,
    };
    let level = |l: [f32; 3], n: V3| {
        let sun = [Light::directional(
            Vec3::from_f32(l[0], l[1], l[2]).unwrap(),
        )];
        let lt: Lighting<1> = Lighting::new(&g, &sun, &k).unwrap();
        let a = lt.quadratic_terms(0, n);
        lt.quadratic_shade::<1>([255; 3]).levels(&a, [255; 3])
    };
    let pairs = [
        ([1.0, 2.0, 3.0], [3.0, 0.0, -1.0]),
        ([2.0, 3.0, 6.0], [3.0, -2.0, 0.0]),
        ([1.0, 5.0, 7.0], [7.0, 0.0, -1.0]),
        ([3.0, 7.0, 2.0], [-7.0, 3.0, 0.0]),
    ];
    for (n, l) in pairs {
        for sign in [1.0f32, -1.0] {
            let nq = normalize(V3::new(
                (n[0] * sign * 4096.0) as i32,
                (n[1] * sign * 4096.0) as i32,
                (n[2] * sign * 4096.0) as i32,
            ));
            assert_eq!(level(l.map(|c| c * sign), nq), [0; 3], "{n:?} {l:?}");
        }
    }
    assert_eq!(level([0.0, 0.0, 1.0], V3::new(32768, 0, 5)), [255; 3]);
    assert_eq!(level([0.0, 0.0, 1.0], V3::new(32768, 0, 1)), [0; 3]);
}

/// Four lights at full strength in four slots: their sum exceeds `i32` in 2⁻²¹ level and
/// saturates (the result is the clamp, 1), where one light alone fits.
#[test]
fn many_lights_saturate() {
    let g = models()[0];
    let sun = Light {
        ambient: Rgb::WHITE,
        ..Light::directional(Vec3::from_f32(0.0, 0.0, 1.0).unwrap())
    };
    let k = Material {
        emission: Rgb::WHITE,
        ambient: Rgb::WHITE,
        diffuse: Rgb::WHITE,
        specular: Rgb::WHITE,
        shininess: 0,
    };
    let lt: Lighting<4> = Lighting::new(&g, &[sun; 4], &k).unwrap();
    let n = V3::new(0, 0, 32768);
    let mut a = [0i32; 8];
    for j in 0..4 {
        let t = lt.quadratic_terms(j, n);
        a[2 * j] = t[0];
        a[2 * j + 1] = t[1];
    }
    assert_eq!(
        lt.quadratic_shade::<4>([255; 3]).levels(&a, [255; 3]),
        [255; 3]
    );
    let lt: Lighting<1> = Lighting::new(&g, &[sun], &k).unwrap();
    let a = lt.quadratic_terms(0, n);
    assert_eq!(
        lt.quadratic_shade::<1>([31; 3]).levels(&a, [31; 3]),
        [31; 3]
    );
}
