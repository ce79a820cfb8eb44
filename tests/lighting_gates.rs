//! OpenGL's two discontinuities of the lighting, at the exact boundary (issue 10, §3):
//! the specular gate `N·L > 0` and the spot cutoff `cs ≥ cos(cutoff)`.

use microshade::light::{Facing, Light, LightModel, LightPosition, Lighting, Material, Spot};
use microshade::math::{Rgb, Vec3};

fn v(x: i32, y: i32, z: i32) -> Vec3 {
    Vec3::from_f32(x as f32, y as f32, z as f32).expect("small integers")
}

/// Shininess 0 with a white specular colour and nothing else: the result is the full
/// specular colour where GL's gate `N·L > 0` passes and black where it does not.
fn specular_only(n: Vec3, l: Vec3, model: &LightModel) -> [u8; 3] {
    let m = Material {
        emission: Rgb::BLACK,
        ambient: Rgb::BLACK,
        diffuse: Rgb::BLACK,
        specular: Rgb::WHITE,
        shininess: 0,
    };
    let lighting: Lighting<1> =
        Lighting::new(model, &[Light::directional(l)], &m).expect("one light");
    lighting
        .shade(Vec3::from_f32(0.0, 0.0, -3.0).unwrap(), n, Facing::Front)
        .to_rgb888()
}

#[test]
fn shininess_zero_adds_no_specular_where_n_dot_l_is_exactly_zero() {
    // Every pair of small integer vectors that are exactly perpendicular. Their Q15 unit
    // vectors are rounded, so the fixed-point dot product may come out a step above zero:
    // the gate must still see N·L = 0 (GL, in float, adds nothing there).
    let mut pairs = 0;
    let mut open = Vec::new();
    for model in [LightModel::opengl(), LightModel::classical()] {
        for a in -3..=3 {
            for b in -3..=3 {
                for c in -3..=3 {
                    for d in -3..=3 {
                        for e in -3..=3 {
                            // f from a·d + b·e + c·f = 0, when integral.
                            if c == 0 || (a * d + b * e) % c != 0 {
                                continue;
                            }
                            let f = -(a * d + b * e) / c;
                            if (a, b) == (0, 0) && c == 0 || (d, e, f) == (0, 0, 0) {
                                continue;
                            }
                            pairs += 1;
                            let got = specular_only(v(a, b, c), v(d, e, f), &model);
                            if got != [0; 3] {
                                open.push(((a, b, c), (d, e, f), got));
                            }
                        }
                    }
                }
            }
        }
    }
    assert!(pairs > 1000, "{pairs}");
    assert!(
        open.is_empty(),
        "{} of {pairs} perpendicular pairs add specular, e.g. {:?}",
        open.len(),
        &open[..open.len().min(4)]
    );
    // Just inside the gate the full colour appears: the gate is where it should be.
    let n = v(0, 0, 1);
    assert_eq!(
        specular_only(
            n,
            Vec3::from_f32(1.0, 0.0, 0.001).unwrap(),
            &LightModel::opengl()
        ),
        [255; 3]
    );
    assert_eq!(
        specular_only(
            n,
            Vec3::from_f32(1.0, 0.0, -0.001).unwrap(),
            &LightModel::opengl()
        ),
        [0; 3]
    );
}

#[test]
fn spot_cutoff_cosine_is_within_half_a_q15_step_for_every_angle() {
    // Every cutoff 0..=90° in 0.001° steps, against f64's cosine of the same f32 angle.
    let axis = v(0, 0, -1);
    let (mut worst, mut at) = (0.0f64, 0.0f32);
    for i in 0..=90_000u32 {
        let deg = i as f32 * 0.001;
        let s = Spot::from_degrees(axis, 0, deg).expect("finite");
        let exact = f64::from(deg).to_radians().cos() * 32768.0;
        let err = (f64::from(s.cos_cutoff.to_bits()) - exact).abs();
        if err > worst {
            (worst, at) = (err, deg);
        }
    }
    println!("spot cutoff cosine: max error {worst:.6} Q15 steps (at {at}°)");
    assert!(worst <= 0.5 + 1e-6, "{worst} steps at {at}°");
}

/// Whether a unit-colour spot with exponent 0 lights a point `angle` degrees off its axis
/// (the point 5 units from the light, at azimuth `azimuth` around the axis).
fn spot_lights(axis: [f64; 3], cutoff: f32, angle: f64, azimuth: f64) -> bool {
    let len = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
    let a = axis.map(|c| c / len);
    // Two unit vectors perpendicular to the axis.
    let t = if a[0].abs() < 0.9 {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 1.0, 0.0]
    };
    let cross = |p: [f64; 3], q: [f64; 3]| {
        [
            p[1] * q[2] - p[2] * q[1],
            p[2] * q[0] - p[0] * q[2],
            p[0] * q[1] - p[1] * q[0],
        ]
    };
    let u = cross(a, t);
    let ul = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
    let u = u.map(|c| c / ul);
    let w = cross(a, u);
    let (th, ph) = (angle.to_radians(), azimuth.to_radians());
    let dir: [f64; 3] =
        core::array::from_fn(|k| th.cos() * a[k] + th.sin() * (ph.cos() * u[k] + ph.sin() * w[k]));
    let light_at = [0.25, -0.5, -1.0];
    let p: [f64; 3] = core::array::from_fn(|k| light_at[k] + 5.0 * dir[k]);
    let f = |q: [f64; 3]| Vec3::from_f32(q[0] as f32, q[1] as f32, q[2] as f32).unwrap();
    let spot = Spot::from_degrees(f(axis), 0, cutoff).expect("spot");
    let mut light = Light::spot(f(light_at), spot);
    light.specular = Rgb::BLACK;
    let m = Material {
        emission: Rgb::BLACK,
        ambient: Rgb::BLACK,
        diffuse: Rgb::WHITE,
        specular: Rgb::BLACK,
        shininess: 0,
    };
    let mut model = LightModel::opengl();
    model.global_ambient = Rgb::BLACK;
    let lighting: Lighting<1> = Lighting::new(&model, &[light], &m).expect("lighting");
    // The normal faces the light: N·L = 1 wherever the cone lets light through.
    let n = f(dir.map(|c| -c));
    let c = lighting.shade(f(p), n, Facing::Front).to_rgb888();
    assert!(matches!(light.position, LightPosition::Positional(_)));
    c[0] > 0
}

#[test]
fn spot_cone_edge_is_where_gl_puts_it() {
    // Issue 10: at a 20° cutoff with exponent 0, points 0.005°…0.06° inside the cone were
    // dark (a cosine 0.002 off at set-up); GL lights them.
    let axes = [[0.0, 0.0, -1.0], [0.3, -0.2, -1.0], [1.0, 0.5, 0.2]];
    let mut wrong = Vec::new();
    for axis in axes {
        for step in 0..12 {
            let azimuth = f64::from(step) * 30.0 + 7.0;
            for delta in [0.005, 0.01, 0.02, 0.04, 0.06] {
                if !spot_lights(axis, 20.0, 20.0 - delta, azimuth) {
                    wrong.push(("inside", axis, azimuth, delta));
                }
                if spot_lights(axis, 20.0, 20.0 + delta, azimuth) {
                    wrong.push(("outside", axis, azimuth, delta));
                }
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "{} wrong, e.g. {:?}",
        wrong.len(),
        &wrong[..wrong.len().min(6)]
    );
}
