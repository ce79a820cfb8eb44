//! Immediate mode over its whole domain: any sequence of `gl::Context` calls with any
//! arguments (NaN and infinities, any matrices, any `Vec3` vertices and normals, any lights),
//! in and out of `begin`/`end`. Every call returns `Ok` or a `GlError`; nothing panics (this
//! debug profile checks overflow) and nothing is written outside the target.

mod domain_support;
mod support;

use domain_support::{exact_transform, Rng};
use embedded_graphics_core::pixelcolor::Rgb565;
use microshade::gl::{Context, GlError, MatrixMode, Primitive, ShadeModel};
use microshade::light::{Light, LightModel, Material};
use microshade::math::Vec3;
use microshade::pipeline::{Cull, FrontFace, Interpolation};
use microshade::target::DepthBuffer;
use microshade::transform::Mat4;
use support::Counting;

fn v(x: f32, y: f32, z: f32) -> Vec3 {
    Vec3::from_f32(x, y, z).expect("in range")
}

/// `glLight` under a model-view of scales by 32767 and a rotation, with light vectors near
/// ±32767: the transform's sums of 2⁶² products overflowed. Now they saturate, and the lit
/// triangle drawn after it stays inside the target.
#[test]
fn lights_under_a_large_modelview() {
    let (w, h) = (32u16, 32u16);
    let mut target = Counting::<Rgb565>::new(w, 0..h);
    let mut zs = vec![DepthBuffer::FAR; 32 * 32];
    let mut depth = DepthBuffer::new(&mut zs, w, 0..h).expect("depth");
    let mut gl: Context<'_, '_, _> = Context::new(&mut target, &mut depth, w, h);
    gl.scale(32767.0, 32767.0, 32767.0).unwrap();
    gl.rotate(45.0, 1.0, 1.0, 1.0).unwrap();
    gl.scale(32767.0, -32767.0, 32767.0).unwrap();
    gl.light(0, Some(Light::directional(v(32767.0, 32767.0, 32767.0))))
        .unwrap();
    let spot = microshade::light::Spot::from_degrees(v(-32767.0, 32767.0, 1.0), 3, 30.0).unwrap();
    gl.light(1, Some(Light::spot(v(-32767.0, -32767.0, 32767.0), spot)))
        .unwrap();
    gl.load_identity().unwrap();
    gl.set_lighting(true).unwrap();
    gl.begin(Primitive::Triangles).unwrap();
    for (x, y) in [(-0.9, -0.9), (0.9, -0.9), (0.0, 0.9)] {
        gl.vertex(x, y, 0.0).unwrap();
    }
    gl.end().unwrap();
    assert_eq!(gl.get_error(), None);
    assert_eq!(gl.stats().rasterized, 1);
    drop(gl);
    assert!(target.total() > 100);
    target.assert_nothing_outside("lit triangle");
}

/// Draws one unlit triangle through model-view `mv` and a projection that maps ±32768 to the
/// screen (a scale by 2⁻¹⁵: not of the perspective shape, so the general product), and
/// returns the writes per pixel.
fn draw_unlit(mv: Mat4, corners: [Vec3; 3]) -> Vec<u32> {
    let (w, h) = (48u16, 48u16);
    let mut target = Counting::<Rgb565>::new(w, 0..h);
    let mut zs = vec![DepthBuffer::FAR; 48 * 48];
    let mut depth = DepthBuffer::new(&mut zs, w, 0..h).expect("depth");
    let mut gl: Context<'_, '_, _> = Context::new(&mut target, &mut depth, w, h);
    gl.matrix_mode(MatrixMode::Projection).unwrap();
    gl.load_matrix(Mat4::scale(Vec3::from_bits(2, 2, 2)))
        .unwrap();
    gl.matrix_mode(MatrixMode::ModelView).unwrap();
    gl.load_matrix(mv).unwrap();
    gl.begin(Primitive::Triangles).unwrap();
    for c in corners {
        gl.vertex_v(c).unwrap();
    }
    gl.end().unwrap();
    assert_eq!(gl.get_error(), None);
    drop(gl);
    target.assert_nothing_outside("unlit triangle");
    target.counts
}

/// Immediate-mode vertices beyond the mesh limit of ±16384, through the command-line case's
/// model-view (every upper entry saturated): a row's three products of about 2⁶² overflowed
/// `i64`. The pixels must be those of the same triangle given directly by its eye positions
/// (identity model-view), computed here exactly in `i128` and saturated as `Mat4` documents.
#[test]
fn vertices_beyond_the_mesh_limit() {
    let s = Mat4::scale(v(32767.0, 32767.0, 32767.0));
    let mv = s.mul(&Mat4::rotate(45.0, [1.0, 1.0, 1.0])).mul(&s);
    // The saturated entries have the signs [+ − +], [+ + −], [− + +] by rows: A's first row
    // sums three products of +2⁶², B's three of −2⁶²; C's cancel exactly.
    let corners = [
        v(32767.0, -32767.0, 32767.0),
        v(-32767.0, 32767.0, -32767.0),
        v(32767.0, 32767.0, 0.0),
    ];
    let eye = corners.map(|c| {
        let e = exact_transform(&mv, c, 1);
        Vec3::from_bits(e[0], e[1], e[2])
    });
    let want = draw_unlit(Mat4::IDENTITY, eye);
    assert!(want.iter().sum::<u32>() > 200, "the triangle is on screen");
    assert_eq!(draw_unlit(mv, corners), want);
}

/// A size the renderer cannot take is reported at creation (nothing could be drawn, and
/// used to be silently); sizes it can take up to 16384 draw, with fewer subpixel bits.
#[test]
fn context_sizes() {
    for (w, h, ok) in [(0u16, 8u16, false), (16385, 1, false), (3000, 4, true)] {
        let rows = 0..h;
        let mut target = Counting::<Rgb565>::new(w, rows.clone());
        let mut zs = vec![DepthBuffer::FAR; usize::from(w.max(1)) * usize::from(h)];
        let mut depth = DepthBuffer::new(&mut zs, w.max(1), rows).expect("depth");
        let mut gl: Context<'_, '_, _> = Context::new(&mut target, &mut depth, w, h);
        let want = if ok {
            None
        } else {
            Some(GlError::InvalidValue)
        };
        assert_eq!(gl.get_error(), want, "{w}×{h}");
        gl.begin(Primitive::Triangles).unwrap();
        for (x, y) in [(-1.0, -1.0), (1.0, -1.0), (0.0, 1.0)] {
            gl.vertex(x, y, 0.0).unwrap();
        }
        gl.end().unwrap();
        let expect_rasterized = u32::from(ok);
        assert_eq!(gl.stats().rasterized, expect_rasterized, "{w}×{h}");
        assert_eq!(gl.viewport(w, h).is_ok(), ok);
        drop(gl);
        assert_eq!(target.total() > 0, ok);
        target.assert_nothing_outside("sizes");
    }
}

/// One call of the API with random arguments.
fn call<T: microshade::target::Target>(
    gl: &mut Context<'_, '_, T>,
    rng: &mut Rng,
) -> Result<(), GlError> {
    let f = |rng: &mut Rng| rng.f32();
    // Half the calls draw: vertices near the origin, with a fresh primitive or a reset matrix
    // now and then, so that pixels are drawn between the hostile calls.
    if rng.chance(1, 2) {
        return match rng.below(16) {
            0 => gl.begin(Primitive::TriangleStrip),
            1 => gl.load_identity(),
            2 => gl.end(),
            _ => {
                let c = |rng: &mut Rng| (rng.below(1 << 17) as i32) - (1 << 16);
                gl.vertex_v(Vec3::from_bits(c(rng), c(rng), c(rng)))
            }
        };
    }
    match rng.below(32) {
        0 => gl.matrix_mode(rng.pick(&[MatrixMode::ModelView, MatrixMode::Projection])),
        1 => gl.load_identity(),
        2 => gl.load_matrix(rng.mat4()),
        3 => gl.mult_matrix(rng.mat4()),
        4 => gl.push_matrix(),
        5 => gl.pop_matrix(),
        6 => gl.translate(f(rng), f(rng), f(rng)),
        7 => gl.scale(f(rng), f(rng), f(rng)),
        8 => gl.rotate(f(rng), f(rng), f(rng), f(rng)),
        9 => gl.frustum(f(rng), f(rng), f(rng), f(rng), f(rng), f(rng)),
        10 => gl.perspective(f(rng), f(rng), f(rng), f(rng)),
        11 => gl.ortho(f(rng), f(rng), f(rng), f(rng), f(rng), f(rng)),
        12 => gl.look_at(
            [f(rng), f(rng), f(rng)],
            [f(rng), f(rng), f(rng)],
            [f(rng), f(rng), f(rng)],
        ),
        13 => gl.viewport(
            rng.next() as u16 >> rng.below(16),
            rng.next() as u16 >> rng.below(16),
        ),
        14 => gl.shade_model(rng.pick(&[ShadeModel::Flat, ShadeModel::Smooth, ShadeModel::Phong])),
        15 => gl.set_lighting(rng.chance(3, 4)),
        16 => gl.set_depth_test(rng.chance(1, 2)),
        17 => gl.cull_face(rng.pick(&[Cull::None, Cull::Back, Cull::Front])),
        18 => gl.front_face(rng.pick(&[FrontFace::Ccw, FrontFace::Cw])),
        19 => gl.interpolation(if rng.chance(1, 2) {
            Interpolation::Linear
        } else {
            Interpolation::Perspective {
                log2_step: rng.next() as u8,
            }
        }),
        20 => gl.light_model(if rng.chance(1, 4) {
            LightModel::opengl()
        } else {
            rng.model()
        }),
        21 => gl.material(if rng.chance(1, 4) {
            Material::DEFAULT
        } else {
            rng.material()
        }),
        22 => {
            let i = rng.below(10) as usize;
            let l = rng.chance(4, 5).then(|| rng.light());
            gl.light(i, l)
        }
        23 => gl.normal(f(rng), f(rng), f(rng)),
        24 => {
            gl.normal_v(rng.vec3());
            Ok(())
        }
        25 => gl.color(f(rng), f(rng), f(rng)),
        26 => {
            gl.color_v(rng.rgb());
            Ok(())
        }
        27 => gl.begin(rng.pick(&[
            Primitive::Triangles,
            Primitive::TriangleStrip,
            Primitive::TriangleFan,
            Primitive::Quads,
        ])),
        28 => gl.end(),
        29 => gl.vertex(f(rng), f(rng), f(rng)),
        _ => {
            // Mostly near the origin, so that triangles land on screen; any Vec3 sometimes.
            let p = if rng.chance(1, 4) {
                rng.vec3()
            } else {
                let c = |rng: &mut Rng| (rng.below(1 << 18) as i32) - (1 << 17);
                Vec3::from_bits(c(rng), c(rng), c(rng))
            };
            gl.vertex_v(p)
        }
    }
}

/// Random call sequences: no panic, nothing outside the target (a band of the image, at
/// times), and `get_error` reports the first error of each stretch.
#[test]
fn random_call_sequences() {
    let mut rng = Rng::new(20);
    let mut pixels = 0u64;
    let mut errors = 0u64;
    for case in 0..40_000 {
        let (w, h) = (1 + rng.below(24) as u16, 1 + rng.below(24) as u16);
        let rows = if rng.chance(1, 3) {
            let a = rng.below(u64::from(h)) as u16;
            a..(a + 1 + rng.below(u64::from(h - a)) as u16)
        } else {
            0..h
        };
        let mut target = Counting::<Rgb565>::new(w, rows.clone());
        let mut zs = vec![DepthBuffer::FAR; usize::from(w) * rows.len()];
        let mut depth = DepthBuffer::new(&mut zs, w, rows).expect("depth");
        let mut gl: Context<'_, '_, _> = Context::new(&mut target, &mut depth, w, h);
        let mut first: Option<GlError> = None;
        for _ in 0..rng.below(160) {
            if let Err(e) = call(&mut gl, &mut rng) {
                first.get_or_insert(e);
                errors += 1;
            }
            if rng.chance(1, 40) {
                assert_eq!(gl.get_error(), first.take(), "case {case}");
            }
        }
        drop(gl);
        pixels += target.total();
        target.assert_nothing_outside(&format!("case {case}"));
    }
    eprintln!("{pixels} pixels, {errors} errors");
    assert!(
        pixels > 10_000 && errors > 1_000,
        "{pixels} pixels, {errors} errors"
    );
}
