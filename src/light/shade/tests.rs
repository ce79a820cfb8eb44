//! `Lighting::shade` against docs/lighting-model.md's equation in f64: positional lights
//! with attenuation (clamped, unclamped, at the floor `1/64`: a hand-worked case), spots of both cone forms
//! on positional and directional lights, local and infinite viewers, both specular forms,
//! one- and two-sided, away from the model's two discontinuities.
extern crate std;
use super::*;
use crate::light::{
    Attenuation, Light, LightModel, LightPosition, Material, Specular, Spot, Viewer,
};
use crate::math::test_rng::next;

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
fn d3(v: Vec3) -> D3 {
    v.to_f32().map(f64::from)
}
fn rgb(c: [f32; 3]) -> Rgb {
    Rgb::from_f32(c[0], c[1], c[2]).unwrap()
}
fn ch(c: Rgb) -> D3 {
    c.to_f32().map(f64::from)
}

/// GL's colour at `p`, `n` (the stored inputs read back as f64), or `None` within `tol`
/// of a spot's edge or the specular gate.
fn want(m: &LightModel, lights: &[Light], k: &Material, p: D3, n: D3, back: bool) -> Option<D3> {
    let mut n = unit(n);
    if m.two_sided && back {
        n = n.map(|c| -c);
    }
    let v = if matches!(m.viewer, Viewer::Local) {
        unit(p.map(|c| -c))
    } else {
        [0.0, 0.0, 1.0]
    };
    let (ke, ka, kd, ks) = (ch(k.emission), ch(k.ambient), ch(k.diffuse), ch(k.specular));
    let ga = ch(m.global_ambient);
    let mut sum: D3 = core::array::from_fn(|i| ke[i] + ga[i] * ka[i]);
    let tol = 2e-3;
    for lt in lights {
        let (l, att, directional) = match lt.position {
            LightPosition::Directional(d) => (unit(d3(d)), 1.0, true),
            LightPosition::Positional(q) => {
                let q = d3(q);
                let dv = [q[0] - p[0], q[1] - p[1], q[2] - p[2]];
                let d = dot(dv, dv).sqrt();
                let a = lt.attenuation;
                let (kc, kl, kq) = (
                    a.constant.to_num::<f64>(),
                    a.linear.to_num::<f64>(),
                    a.quadratic.to_num::<f64>(),
                );
                let att = 1.0 / (kc + kl * d + kq * d * d).max(1.0 / 64.0);
                let att = if m.clamp_attenuation {
                    att.min(1.0)
                } else {
                    att
                };
                (unit(dv), att, false)
            }
        };
        let mut sp = 1.0;
        if let Some(s) = lt.spot {
            if !directional || m.spot_on_directional {
                let cs = -dot(l, unit(d3(s.direction)));
                let cc = s.cos_cutoff.to_num::<f64>();
                if (cs - cc).abs() < tol {
                    return None;
                }
                sp = if cs >= cc {
                    cs.max(0.0).powi(i32::from(s.exponent))
                } else {
                    0.0
                };
            }
        }
        let ndl = dot(n, l);
        if ndl.abs() < tol {
            return None;
        }
        let c = if matches!(m.specular, Specular::Reflection) {
            let r: D3 = core::array::from_fn(|i| 2.0 * n[i] * ndl - l[i]);
            dot(r, v)
        } else {
            dot(n, unit([l[0] + v[0], l[1] + v[1], l[2] + v[2]]))
        };
        let spec = if ndl > 0.0 {
            c.max(0.0).powi(i32::from(k.shininess))
        } else {
            0.0
        };
        let (la, ld, ls) = (ch(lt.ambient), ch(lt.diffuse), ch(lt.specular));
        for i in 0..3 {
            sum[i] +=
                att * sp * (la[i] * ka[i] + ld[i] * kd[i] * ndl.max(0.0) + ls[i] * ks[i] * spec);
        }
    }
    Some(sum.map(|c| c.min(1.0)))
}

fn v(x: f32, y: f32, z: f32) -> Vec3 {
    Vec3::from_f32(x, y, z).unwrap()
}

fn lights() -> [Light; 5] {
    let mut a = Light::point(v(1.0, 2.0, 1.0));
    a.attenuation = Attenuation::from_f32(0.5, 0.25, 0.0625).unwrap();
    a.ambient = rgb([0.1, 0.05, 0.2]);
    a.diffuse = rgb([0.7, 0.5, 0.3]);
    a.specular = rgb([0.6, 0.9, 0.4]);
    // Narrow (the sin² form of the cone: cos cutoff ≥ ½), pointing at the scene.
    let s = Spot::from_degrees(v(0.3, -0.2, -1.0), 5, 30.0).unwrap();
    let mut b = Light::spot(v(-1.0, 1.0, 0.0), s);
    b.diffuse = rgb([0.3, 0.6, 0.5]);
    b.specular = rgb([0.5, 0.2, 0.7]);
    // Wide (the cosine form), its edge across the points sampled.
    let s = Spot::from_degrees(v(1.0, 0.6, -0.2), 2, 70.0).unwrap();
    let mut c = Light::spot(v(0.5, -2.0, 1.0), s);
    c.attenuation = Attenuation::from_f32(1.0, 0.0, 0.03125).unwrap();
    c.diffuse = rgb([0.4, 0.2, 0.6]);
    c.specular = rgb([0.3, 0.3, 0.1]);
    // Constant attenuation 1/16: unclamped a weight of 16, so dim colours, in steps of
    // 2⁻¹¹: with the material's 4-bit channels their products are exact in Q15 (a
    // product's rounding would be amplified 16 times).
    let mut d = Light::point(v(0.0, 0.0, 2.0));
    d.attenuation = Attenuation::from_f32(0.0625, 0.0, 0.0).unwrap();
    let s = |c: [f32; 3]| rgb(c.map(|x| x / 2048.0));
    d.ambient = s([4.0, 2.0, 6.0]);
    d.diffuse = s([8.0, 12.0, 4.0]);
    d.specular = s([6.0, 2.0, 10.0]);
    // Directional, with a spot that only a spot-on-directional model applies.
    let mut e = Light::directional(v(0.3, 0.5, 1.0));
    e.spot = Some(Spot::from_degrees(v(-0.35, -0.45, -1.0), 3, 20.0).unwrap());
    e.ambient = rgb([0.05, 0.1, 0.0]);
    e.diffuse = rgb([0.5, 0.4, 0.6]);
    e.specular = rgb([0.4, 0.7, 0.5]);
    [a, b, c, d, e]
}

/// Limits: 0.35 of an 8-bit level a channel (measured 0.244), signed mean within 0.03
/// (measured +0.009), over about 286 000 channel values.
#[test]
fn general_path_follows_the_f64_equation() {
    let lights = lights();
    let material = |n: u8| Material {
        emission: rgb([0.0, 0.0, 0.03125]),
        ambient: rgb([0.3125, 0.5, 0.1875]),
        diffuse: rgb([0.8125, 0.625, 0.6875]),
        specular: rgb([0.6875, 0.5, 0.875]),
        shininess: n,
    };
    let mut st = 12345u64;
    let (mut worst, mut signed, mut count) = (0f64, 0f64, 0u64);
    for model_i in 0..8 {
        let base = if model_i & 1 == 0 {
            LightModel::opengl()
        } else {
            LightModel::classical()
        };
        let model = LightModel {
            viewer: if model_i & 2 == 0 {
                Viewer::Local
            } else {
                Viewer::Infinite
            },
            two_sided: model_i & 4 != 0,
            global_ambient: rgb([0.1, 0.2, 0.05]),
            ..base
        };
        let sets = [0..1, 1..2, 2..3, 3..4, 4..5, 0..2, 2..5, 0..5];
        for (set, ls) in sets.map(|r| &lights[r]).into_iter().enumerate() {
            for shin in [0u8, 1, 7, 40, 128] {
                let k = material(shin);
                let lt: Lighting<8> = Lighting::new(&model, ls, &k).unwrap();
                assert!(!lt.is_directional());
                assert_eq!(lt.two_sided(), model.two_sided);
                assert_eq!(lt.active_lights(), ls.len());
                // Only the directional light alone, seen from infinity, reads no position.
                let local = matches!(model.viewer, Viewer::Local);
                assert_eq!(lt.needs_position(), local || set != 4);
                assert!(!lt.skips_specular());
                for _ in 0..300 {
                    let mut r = || (next(&mut st) as f64 / u64::MAX as f64) * 2.0 - 1.0;
                    let p = [2.0 * r(), 2.0 * r(), -4.0 + 2.0 * r()];
                    let len = 0.5 + 0.75 * (r() + 1.0);
                    let n = unit([r(), r(), r() + 0.3]).map(|c| c * len);
                    let back = r() > 0.0;
                    let Some(w) = want(&model, ls, &k, p, n, back) else {
                        continue;
                    };
                    let pv = v(p[0] as f32, p[1] as f32, p[2] as f32);
                    let nv = v(n[0] as f32, n[1] as f32, n[2] as f32);
                    let facing = if back { Facing::Back } else { Facing::Front };
                    let got = ch(lt.shade(pv, nv, facing));
                    for i in 0..3 {
                        let e = (got[i] - w[i]) * 255.0;
                        worst = worst.max(e.abs());
                        signed += e;
                        count += 1;
                        assert!(
                            e.abs() < 0.35,
                            "model {model_i} set {set} n {shin} p {p:?} n {n:?} ch {i}: {got:?} against {w:?}"
                        );
                    }
                }
            }
        }
    }
    let mean = signed / count as f64;
    assert!(
        mean.abs() < 0.03,
        "signed mean {mean} worst {worst} over {count}"
    );
    std::println!("worst {worst} signed mean {mean} over {count}");
}

/// No attenuation coefficients at all: the floor `den = 1/64` makes the weight 64 (and
/// with clamped attenuation 1). Worked by hand: `N = L`, diffuse `12/2048 · 0.625`, so
/// `64 · 120/32768 = 0.234375`, and `120/32768` clamped.
#[test]
fn attenuation_floor_is_64() {
    let mut d = Light::point(v(0.0, 0.0, 2.0));
    d.attenuation = Attenuation::from_f32(0.0, 0.0, 0.0).unwrap();
    d.ambient = Rgb::BLACK;
    d.specular = Rgb::BLACK;
    d.diffuse = rgb([0.0, 12.0 / 2048.0, 0.0]);
    let k = Material {
        emission: Rgb::BLACK,
        ambient: Rgb::BLACK,
        diffuse: rgb([1.0, 0.625, 1.0]),
        specular: Rgb::BLACK,
        shininess: 0,
    };
    for (model, want) in [
        (LightModel::opengl(), 0.234375),
        (LightModel::classical(), 120.0 / 32768.0),
    ] {
        let m = LightModel {
            global_ambient: Rgb::BLACK,
            viewer: Viewer::Local,
            ..model
        };
        let lt: Lighting<8> = Lighting::new(&m, &[d], &k).unwrap();
        for p in [v(0.0, 0.0, -4.0), v(0.0, 0.0, 0.0)] {
            let got = lt.shade(p, v(0.0, 0.0, 3.0), Facing::Front).to_f32();
            assert_eq!(got, [0.0, want, 0.0]);
        }
    }
}

/// GL's specular gate at exactly `N·L = 0`: shininess 0 makes the highlight the whole
/// specular colour wherever the gate opens, and GL keeps it shut there. Perpendicular
/// pairs of integer vectors whose Q15 roundings leave a small positive dot product (for
/// `(1, 2, 3)` and `(3, 0, −1)` rounded to nearest: `+10 362` in Q30): black but for the
/// diffuse term's rounding, with no ambient or emission.
#[test]
fn perpendicular_light_adds_no_highlight() {
    let pairs = [
        ([1.0, 2.0, 3.0], [3.0, 0.0, -1.0]),
        ([1.0, 2.0, 3.0], [-3.0, 0.0, 1.0]),
        ([2.0, 3.0, 6.0], [3.0, -2.0, 0.0]),
        ([1.0, 5.0, 7.0], [7.0, 0.0, -1.0]),
        ([4.0, 1.0, 8.0], [2.0, 0.0, -1.0]),
        ([3.0, 7.0, 2.0], [-7.0, 3.0, 0.0]),
    ];
    let k = Material {
        emission: Rgb::BLACK,
        ambient: Rgb::BLACK,
        diffuse: Rgb::WHITE,
        specular: Rgb::WHITE,
        shininess: 0,
    };
    for model in [LightModel::opengl(), LightModel::classical()] {
        let m = LightModel {
            global_ambient: Rgb::BLACK,
            viewer: Viewer::Local,
            ..model
        };
        for (n, l) in pairs {
            for sign in [1.0, -1.0] {
                let n = n.map(|c: f32| c * sign);
                let l = l.map(|c: f32| c * sign);
                let lt: Lighting<8> =
                    Lighting::new(&m, &[Light::directional(v(l[0], l[1], l[2]))], &k).unwrap();
                let got = lt.shade(v(0.0, 0.0, -5.0), v(n[0], n[1], n[2]), Facing::Front);
                // The diffuse term may round to one Q15 step (`N·L` within two of 0).
                let ok = got.to_f32().iter().all(|&c| c <= 1.0 / 32768.0);
                assert!(ok, "{n:?} {l:?}: {got:?}");
            }
        }
    }
}

/// The preparation's flags, worked out from the documentation of each accessor.
#[test]
fn accessors_report_the_preparation() {
    let k = |spec: Rgb| Material {
        specular: spec,
        ..Material::default()
    };
    let sun = [Light::directional(v(0.0, 1.0, 1.0))];
    let gl = LightModel::opengl();
    let lt: Lighting<8> = Lighting::new(&gl, &sun, &k(Rgb::WHITE)).unwrap();
    assert!(lt.is_directional() && !lt.needs_position() && !lt.two_sided());
    assert!(!lt.skips_specular());
    let lt: Lighting<8> = Lighting::new(&gl, &sun, &k(Rgb::BLACK)).unwrap();
    assert!(lt.skips_specular() && lt.is_directional());
    let m = LightModel {
        two_sided: true,
        ..gl
    };
    assert!(Lighting::<8>::new(&m, &sun, &k(Rgb::WHITE))
        .unwrap()
        .two_sided());
    let m = LightModel {
        viewer: Viewer::Local,
        ..gl
    };
    let lt: Lighting<8> = Lighting::new(&m, &sun, &k(Rgb::WHITE)).unwrap();
    assert!(!lt.is_directional() && lt.needs_position());
    // The reflection form is not the short path's.
    let m = LightModel {
        specular: Specular::Reflection,
        ..gl
    };
    assert!(!Lighting::<8>::new(&m, &sun, &k(Rgb::WHITE))
        .unwrap()
        .is_directional());
}

/// `shade_specular` is `shade_directional` without its shortcut: the same colours for
/// directional lightings with and without a specular product, one to three lights, over
/// random unit normals (both sides of the gate among them).
#[test]
fn shade_specular_is_shade_directional() {
    let mut seed = 0x243f_6a88_85a3_08d3u64;
    let mut r = || (next(&mut seed) % 2001) as f32 / 1000.0 - 1.0;
    let gl = LightModel::opengl();
    let mut checked = 0;
    for i in 0..60 {
        let ls: [Light; 3] = core::array::from_fn(|_| Light::directional(v(r(), r(), r() + 0.1)));
        let spec = if i % 2 == 0 {
            Rgb::BLACK
        } else {
            rgb([0.5, 0.2, 1.0])
        };
        let k = Material {
            specular: spec,
            shininess: [1, 16, 32, 128][i % 4],
            ..Material::default()
        };
        let Ok(lt) = Lighting::<8>::new(&gl, &ls[..1 + i % 3], &k) else {
            continue;
        };
        assert!(lt.is_directional());
        assert_eq!(lt.skips_specular(), i % 2 == 0);
        for _ in 0..500 {
            let u = unit([r(), r(), r()].map(f64::from));
            let n = V3::new(
                (u[0] * 32767.0) as i32,
                (u[1] * 32767.0) as i32,
                (u[2] * 32767.0) as i32,
            );
            assert_eq!(lt.shade_specular(n), lt.shade_directional(n), "{n:?}");
            checked += 1;
        }
    }
    assert!(checked > 20_000, "{checked}");
}
