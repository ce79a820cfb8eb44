//! The preparation's decisions, each against a value worked by hand or in f64 from
//! docs/lighting-model.md: positions beyond ±2¹⁴, the dropping of lights that add nothing
//! (and only those), the error bounds, the cone's two forms at both ends of their ranges, the
//! rounding of the folded products, the stored shininess.
extern crate std;
use super::*;
use crate::light::{Attenuation, Facing, Light, LightModel, Material, Spot, Viewer};
use crate::math::test_rng::next;
use crate::math::{Unit, Vec3};
use std::format;

fn v(x: f32, y: f32, z: f32) -> Vec3 {
    Vec3::from_f32(x, y, z).unwrap()
}

/// Emission and global ambient black, every reflectance white: a light's colours are its terms.
fn white() -> (LightModel, Material) {
    let m = LightModel {
        global_ambient: Rgb::BLACK,
        ..LightModel::opengl()
    };
    let k = Material {
        emission: Rgb::BLACK,
        ambient: Rgb::WHITE,
        diffuse: Rgb::WHITE,
        specular: Rgb::WHITE,
        shininess: 0,
    };
    (m, k)
}

fn dark(l: Light) -> Light {
    Light {
        ambient: Rgb::BLACK,
        diffuse: Rgb::BLACK,
        specular: Rgb::BLACK,
        ..l
    }
}

/// Positions beyond ±2¹⁴ are clamped to that range (`Lighting::shade`'s contract), light and
/// point alike, on each axis and side: a light at +20 000 and a point at −20 000 are then
/// 2·16 384 apart along the axis, whose difference must still fit 32 bits. The normal along
/// the axis: the diffuse term is 1 unattenuated, `1/(1 + 32 768/1024) = 1/33` with `kl = 2⁻¹⁰`.
#[test]
fn positions_beyond_the_limit_are_clamped() {
    let (m, k) = white();
    for axis in 0..3 {
        for s in [1.0f32, -1.0] {
            let e = |x: f32| {
                let mut c = [0.0f32; 3];
                c[axis] = x;
                v(c[0], c[1], c[2])
            };
            for (kl, want) in [(0.0, 1.0), (1.0 / 1024.0, 1.0 / 33.0)] {
                let mut lt = Light::point(e(s * 20000.0));
                lt.specular = Rgb::BLACK;
                lt.attenuation = Attenuation::from_f32(1.0, kl, 0.0).unwrap();
                let l: Lighting<1> = Lighting::new(&m, &[lt], &k).unwrap();
                for p in [-s * 20000.0, -s * 30000.0, 0.0, s * 16000.0] {
                    // The clamped distance, in f64.
                    let d = 16384.0 - f64::from(p.abs().min(16384.0) * p.signum() * s);
                    let want = if kl == 0.0 {
                        want
                    } else {
                        1.0 / (1.0 + d / 1024.0)
                    };
                    let got = l.shade(e(p), e(s), Facing::Front).to_f32();
                    for c in got {
                        let err = (f64::from(c) - want).abs() * 255.0;
                        assert!(err < 0.35, "axis {axis} side {s} kl {kl} p {p}: {got:?}");
                    }
                }
            }
        }
    }
}

/// The folded products `la·ka`, `ld·kd`, `ls·ks`, `ga·ka` are rounded to the nearest Q15
/// step: with `N = L` each term is its product alone, so the result is within half a step of
/// the exact product (pairs whose products end in .75, .5 + 2⁻¹⁵·…, .76 and .00003 steps).
#[test]
fn products_are_rounded_to_the_nearest_step() {
    let pairs: [(u16, u16); 5] = [
        (7, 8192),
        (3, 16385),
        (12345, 23456),
        (32767, 32767),
        (5, 29491),
    ];
    for (a, b) in pairs {
        let exact = f64::from(a) * f64::from(b) / 32768.0;
        let c = Rgb::from_bits(a, a, a);
        let kc = Rgb::from_bits(b, b, b);
        let (mut m, _) = white();
        let k = Material {
            emission: Rgb::BLACK,
            ambient: Rgb::BLACK,
            diffuse: kc,
            specular: Rgb::BLACK,
            shininess: 0,
        };
        let sun = Light {
            diffuse: c,
            ..dark(Light::directional(v(0.0, 0.0, 1.0)))
        };
        let l: Lighting<1> = Lighting::new(&m, &[sun], &k).unwrap();
        let got = l.shade(v(0.0, 0.0, -1.0), v(0.0, 0.0, 1.0), Facing::Front);
        let got = got.to_f32().map(|x| f64::from(x) * 32768.0);
        assert!(
            got.iter().all(|g| (g - exact).abs() <= 0.5),
            "ld·kd {a}·{b}: {got:?}"
        );
        // The ambient products: the light's and the global one, each alone.
        let k = Material {
            ambient: kc,
            diffuse: Rgb::BLACK,
            ..k
        };
        let amb = Light {
            ambient: c,
            ..dark(Light::directional(v(0.0, 0.0, 1.0)))
        };
        for (ga, lt) in [(Rgb::BLACK, amb), (c, dark(amb))] {
            m.global_ambient = ga;
            let l: Lighting<1> = Lighting::new(&m, &[lt], &k).unwrap();
            let got = l.shade(v(0.0, 0.0, -1.0), v(0.0, 0.0, 1.0), Facing::Front);
            let got = got.to_f32().map(|x| f64::from(x) * 32768.0);
            assert!(
                got.iter().all(|g| (g - exact).abs() <= 0.5),
                "ambient {a}·{b}: {got:?}"
            );
        }
        m.global_ambient = Rgb::BLACK;
        let k = Material {
            ambient: Rgb::BLACK,
            specular: kc,
            ..k
        };
        let spe = Light {
            specular: c,
            ..dark(Light::directional(v(0.0, 0.0, 1.0)))
        };
        let l: Lighting<1> = Lighting::new(&m, &[spe], &k).unwrap();
        let got = l.shade(v(0.0, 0.0, -1.0), v(0.0, 0.0, 1.0), Facing::Front);
        let got = got.to_f32().map(|x| f64::from(x) * 32768.0);
        assert!(
            got.iter().all(|g| (g - exact).abs() <= 0.5),
            "ls·ks {a}·{b}: {got:?}"
        );
    }
}

/// A spot seen along its axis has the factor 1 (exponent 0, or any exponent: `cs = 1`), so a
/// diffuse colour of 0.75 with `N = L` comes out as 0.75 exactly, through the general path's
/// weight: directional with the spot (OpenGL's), and positional unattenuated.
#[test]
fn spot_on_its_axis_weighs_one() {
    let (m, k) = white();
    let s = Spot::from_degrees(v(0.0, 0.0, -1.0), 0, 10.0).unwrap();
    for e in [0u8, 1, 5, 40] {
        let s = Spot { exponent: e, ..s };
        let sun = Light {
            spot: Some(s),
            diffuse: Rgb::from_bits(24576, 24576, 24576),
            ..dark(Light::directional(v(0.0, 0.0, 1.0)))
        };
        let lamp = Light {
            position: crate::light::LightPosition::Positional(v(0.0, 0.0, 3.0)),
            ..sun
        };
        for lt in [sun, lamp] {
            let l: Lighting<1> = Lighting::new(&m, &[lt], &k).unwrap();
            assert!(!l.is_directional());
            let got = l.shade(v(0.0, 0.0, -1.0), v(0.0, 0.0, 2.0), Facing::Front);
            assert_eq!(got.to_f32(), [0.75; 3], "exponent {e}");
        }
    }
}

/// The cone's test in either form against GL's `cs ≥ cc` in f64 (the stored cosine, the
/// light's direction as given), at cutoffs from 0.45° to 90°: ambient-only light and
/// material, so a point is 1 inside the cone and 0 outside. Within 3·10⁻⁴ rad of the edge the
/// point is skipped: the sin² form resolves that much near the axis, where a Q15 cosine
/// (steps of 3·10⁻⁵) cannot (at 0.45°, one step of the cosine is 4·10⁻³ rad); the cosine
/// form near 90°, where sin² is flat (at 89°, the Q15 rounding of the cross product alone
/// moves the sin² edge by about 10⁻³ rad).
#[test]
fn each_cone_form_where_it_is_precise() {
    let (m, k) = white();
    let mut st = 99u64;
    let mut checked = [0u32; 2];
    for deg in [
        0.45f32, 1.0, 3.0, 10.0, 30.0, 59.5, 60.5, 75.0, 85.0, 89.0, 89.9, 90.0,
    ] {
        let s = Spot::from_degrees(v(0.0, 0.0, -1.0), 0, deg).unwrap();
        let cc = s.cos_cutoff.to_num::<f64>();
        let edge = cc.acos();
        let width = (0.2 * edge).max(0.01);
        for _ in 0..400 {
            let mut r = || next(&mut st) as f64 / u64::MAX as f64;
            let theta = edge + (2.0 * r() - 1.0) * width;
            let phi = 2.0 * core::f64::consts::PI * r();
            let d = [
                theta.sin() * phi.cos(),
                theta.sin() * phi.sin(),
                theta.cos(),
            ]
            .map(|c| c * 1000.0);
            let dv = v(d[0] as f32, d[1] as f32, d[2] as f32);
            // GL's test on the stored direction (axis (0, 0, −1) reversed: cs = L_z).
            let g = dv.to_f32().map(f64::from);
            let len = (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt();
            let angle = (g[2] / len).clamp(-1.0, 1.0).acos();
            if (angle - edge).abs() < 3e-4 {
                continue;
            }
            let inside = g[2] / len >= cc;
            let lt = Light {
                ambient: Rgb::WHITE,
                spot: Some(s),
                ..dark(Light::directional(dv))
            };
            let l: Lighting<1> = Lighting::new(&m, &[lt], &k).unwrap();
            let got = l
                .shade(v(0.0, 0.0, -1.0), v(0.0, 0.0, 1.0), Facing::Front)
                .to_f32();
            let want = if inside { 1.0 } else { 0.0 };
            assert_eq!(got, [want; 3], "cutoff {deg}° at {}°", angle.to_degrees());
            checked[inside as usize] += 1;
        }
    }
    assert!(checked.iter().all(|&c| c > 1500), "{checked:?}");
}

/// Lights whose three products with the material are zero are dropped, and only those: a
/// light with an ambient product alone (channels `x, x, 0`, or grey) or a specular one alone
/// is kept; the values match the unskipped preparation to the bit (its documented contract),
/// which keeps every light. A spot and position for each, so the general path runs.
#[test]
fn only_lights_that_add_nothing_are_dropped() {
    let (m, k) = white();
    let m = LightModel {
        viewer: Viewer::Local,
        ..m
    };
    let at = |x: f32| Light::point(v(x, 1.0, 2.0));
    let q = |a: u16, b: u16, c: u16| Rgb::from_bits(a, b, c);
    let lights = [
        dark(at(0.0)),
        Light {
            ambient: q(8192, 8192, 0),
            ..dark(at(1.0))
        },
        Light {
            ambient: q(0, 4096, 4096),
            ..dark(at(-1.0))
        },
        Light {
            ambient: q(2048, 2048, 2048),
            ..dark(at(0.5))
        },
        Light {
            specular: q(16384, 16384, 16384),
            ..dark(at(2.0))
        },
        Light {
            specular: q(12288, 12288, 0),
            ..dark(at(-2.0))
        },
        dark(at(3.0)),
    ];
    let k = Material { shininess: 3, ..k };
    // Ambient: 8192 + 0 + 2048, 8192 + 4096 + 2048, 4096 + 2048 (Q15).
    let amb = [10240.0, 14336.0, 6144.0].map(|c: f64| c / 32768.0);
    let mut unskipped: Lighting<8> = Lighting::empty();
    unskipped.prepare_into_unskipped(&m, &lights, &k).unwrap();
    assert_eq!(unskipped.active_lights(), 7);
    for set in [&lights[..], &lights[1..6], &lights[..1]] {
        let l: Lighting<8> = Lighting::new(&m, set, &k).unwrap();
        let kept = set
            .iter()
            .filter(|l| l.ambient != Rgb::BLACK || l.specular != Rgb::BLACK);
        assert_eq!(l.active_lights(), kept.count());
        assert_eq!(l.skips_specular(), set.len() == 1);
        let mut u: Lighting<8> = Lighting::empty();
        u.prepare_into_unskipped(&m, set, &k).unwrap();
        assert_eq!(u.active_lights(), set.len());
        let mut st = 5u64;
        for _ in 0..200 {
            let mut r = || (next(&mut st) as f64 / u64::MAX as f64) as f32 * 2.0 - 1.0;
            let (p, n) = (v(r(), r(), r() - 3.0), v(r(), r(), r() + 1.2));
            let got = l.shade(p, n, Facing::Front);
            assert_eq!(got, u.shade(p, n, Facing::Front));
            if set.len() == 7 {
                assert_eq!(got, unskipped.shade(p, n, Facing::Front));
            }
        }
    }
    // With no specular colour the ambient terms stand alone: in f64, the sums above.
    let flat: [Light; 7] = lights.map(|l| Light {
        specular: Rgb::BLACK,
        ..l
    });
    let l: Lighting<8> = Lighting::new(&m, &flat, &k).unwrap();
    assert_eq!(l.active_lights(), 3);
    let got = l.shade(v(0.0, 0.0, -3.0), v(0.0, 0.0, -1.0), Facing::Front);
    assert_eq!(got.to_f32().map(f64::from), amb);
}

/// Where quadratic Phong may fit the lighting (directional lights, no spot, an infinite
/// viewer) every light is kept, one that adds nothing too (`active_lights`' contract).
#[test]
fn lights_that_add_nothing_stay_where_quadratic_phong_fits() {
    let (m, k) = white();
    let sun = Light::directional(v(0.0, 1.0, 1.0));
    let lights = [sun, dark(Light::directional(v(1.0, 0.0, 1.0)))];
    let l: Lighting<2> = Lighting::new(&m, &lights, &k).unwrap();
    assert_eq!(l.active_lights(), 2);
    assert_eq!(l.quadratic_lights(), Some(2));
}

/// Preparing again in place with fewer lights keeps only the new ones: the stale entries
/// beyond them (contributing lights of the earlier preparation) are not read.
#[test]
fn preparing_again_forgets_the_earlier_lights() {
    let (m, k) = white();
    let m = LightModel {
        viewer: Viewer::Local,
        ..m
    };
    let many = [0.0, 1.0, 2.0, 3.0].map(|x| Light::point(v(x, 1.0, 1.0)));
    let one = [Light::point(v(-1.0, 0.0, 1.0))];
    let mut l: Lighting<4> = Lighting::empty();
    l.prepare_into(&m, &many, &k).unwrap();
    assert_eq!(l.active_lights(), 4);
    l.prepare_into(&m, &one, &k).unwrap();
    assert_eq!(l.active_lights(), 1);
    let fresh: Lighting<4> = Lighting::new(&m, &one, &k).unwrap();
    let (p, n) = (v(0.0, 0.0, -2.0), v(0.0, 0.3, 1.0));
    assert_eq!(
        l.shade(p, n, Facing::Front),
        fresh.shade(p, n, Facing::Front)
    );
    // Unskipped, the same.
    l.prepare_into_unskipped(&m, &many, &k).unwrap();
    l.prepare_into_unskipped(&m, &one, &k).unwrap();
    assert_eq!(l.active_lights(), 1);
}

/// The documented errors at their bounds: `L` lights fit, `L + 1` do not; tables of 2
/// entries are accepted, of 1 or 0 refused; and `self` is left as it was on `Err`.
#[test]
fn errors_at_their_bounds() {
    let (m, k) = white();
    let sun = Light::directional(v(0.0, 0.0, 1.0));
    assert!(Lighting::<2>::new(&m, &[sun; 2], &k).is_ok());
    assert_eq!(
        Lighting::<2>::new(&m, &[sun; 3], &k).unwrap_err(),
        LightError::TooManyLights { given: 3, max: 2 }
    );
    assert!(Lighting::<0>::new(&m, &[], &k).is_ok());
    assert!(Lighting::<1, 2>::new(&m, &[sun], &k).is_ok());
    assert_eq!(
        Lighting::<1, 1>::new(&m, &[sun], &k).unwrap_err(),
        LightError::TableTooSmall
    );
    assert_eq!(
        Lighting::<1, 0>::new(&m, &[sun], &k).unwrap_err(),
        LightError::TableTooSmall
    );
    let mut l: Lighting<2> = Lighting::new(&m, &[sun], &k).unwrap();
    assert!(l.prepare_into(&m, &[sun; 3], &k).is_err());
    assert_eq!(l.active_lights(), 1);
}

/// The stored shininess is the material's, at most 128.
#[test]
fn stored_shininess_is_capped_at_128() {
    let (m, k) = white();
    let sun = [Light::directional(v(0.0, 0.0, 1.0))];
    for (n, want) in [
        (0u8, 0u8),
        (1, 1),
        (5, 5),
        (127, 127),
        (128, 128),
        (129, 128),
        (255, 128),
    ] {
        let l: Lighting<1> = Lighting::new(&m, &sun, &Material { shininess: n, ..k }).unwrap();
        assert_eq!(l.shininess, want);
    }
}

/// `Debug` lists the prepared lights, one entry each.
#[test]
fn debug_lists_the_lights() {
    let (m, k) = white();
    let sun = Light::directional(v(0.0, 0.0, 1.0));
    for n in 0..3 {
        let l: Lighting<2> = Lighting::new(&m, &[sun; 2][..n.min(2)], &k).unwrap();
        let s = format!("{:?}", l.lights);
        assert_eq!(s.matches("PreparedLight").count(), n.min(2), "{s}");
        assert!(s.starts_with('[') && s.ends_with(']'), "{s}");
    }
    let _ = Unit::ZERO;
}
