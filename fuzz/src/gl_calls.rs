//! Random `gl::Context` call sequences, against a model of OpenGL's error rules.
//!
//! Each call's result is compared with what the model expects: `InvalidOperation` for state
//! changes between `begin` and `end`, for `vertex` outside them, a nested `begin` or a lone
//! `end`; `InvalidValue` for values the fixed-point types cannot hold, a light index beyond the
//! capacity and a bad viewport; `StackOverflow` and `StackUnderflow` at the stacks' ends; and
//! `get_error` returns the first error since the previous `get_error`. The matrix stacks are
//! followed through every push, pop, load and multiply, and the number of triangles drawn
//! through every primitive. The sequence is run twice into colour buffers cleared to two values
//! (see [`crate::pipeline`]): nothing may be written outside the band, and depth is written
//! exactly where colour is when every triangle was drawn with the depth test on, never when
//! none was, and only with colour otherwise.

use crate::input::Input;
use crate::pipeline::{band, Clears, Levels};
use embedded_graphics_core::pixelcolor::{BinaryColor, Gray8, Rgb565, Rgb888};
use microshade::gl::{
    Context, GlError, MatrixMode, Primitive, ShadeModel, MODELVIEW_DEPTH, PROJECTION_DEPTH,
};
use microshade::light::{Light, LightModel, Material};
use microshade::math::{Rgb, Vec3};
use microshade::pipeline::{Cull, FrontFace, Interpolation};
use microshade::target::{DepthBuffer, Framebuffer};
use microshade::transform::Mat4;

/// Light capacity of the fuzzed context (small, so that indices beyond it come up).
const L: usize = 4;

/// What the sequences did, summed.
#[derive(Clone, Copy, Debug, Default)]
pub struct Report {
    /// Calls made.
    pub calls: u64,
    /// Calls that returned an error.
    pub errors: u64,
    /// Of those, stack overflows and underflows.
    pub stack_errors: u64,
    /// Triangles drawn (as counted by the context).
    pub triangles: u64,
    /// Pixels written.
    pub pixels: u64,
    /// Sequences that wrote pixels.
    pub cases_writing: u32,
    /// Sequences that wrote pixels with the depth test on for every triangle.
    pub cases_depth_writing: u32,
}

impl Report {
    /// Adds another report.
    pub fn add(&mut self, o: &Report) {
        self.calls += o.calls;
        self.errors += o.errors;
        self.stack_errors += o.stack_errors;
        self.triangles += o.triangles;
        self.pixels += o.pixels;
        self.cases_writing += o.cases_writing;
        self.cases_depth_writing += o.cases_depth_writing;
    }
}

#[derive(Clone, Debug)]
enum Call {
    MatrixMode(MatrixMode),
    LoadIdentity,
    LoadMatrix(Mat4),
    MultMatrix(Mat4),
    Push,
    Pop,
    Translate([f32; 3]),
    Scale([f32; 3]),
    Rotate(f32, [f32; 3]),
    Frustum([f32; 6]),
    Perspective([f32; 4]),
    Ortho([f32; 6]),
    LookAt([[f32; 3]; 3]),
    Viewport(u16, u16),
    ShadeModel(ShadeModel),
    Lighting(bool),
    DepthTest(bool),
    CullFace(Cull),
    FrontFace(FrontFace),
    Interpolation(Interpolation),
    LightModel(LightModel),
    Material(Material),
    Light(usize, Option<Light>),
    Normal([f32; 3]),
    NormalV(Vec3),
    Color([f32; 3]),
    ColorV(Rgb),
    Begin(Primitive),
    End,
    Vertex([f32; 3]),
    VertexV(Vec3),
    GetError,
}

/// The next call; `inside` is whether the calls so far opened a primitive, so that most
/// calls are the ones allowed there (the others still come up).
fn call(inp: &mut Input, inside: bool) -> Call {
    if inside {
        match inp.byte() % 16 {
            0..=8 => return Call::VertexV(inp.small_vec3()),
            9 => return Call::Vertex(inp.f32x3()),
            10 => return Call::NormalV(inp.small_vec3()),
            11 => return Call::Normal(inp.f32x3()),
            12 => return Call::ColorV(inp.rgb()),
            13 | 14 => return Call::End,
            _ => {}
        }
    } else if inp.byte().is_multiple_of(6) {
        return begin(inp);
    }
    any_call(inp)
}

fn begin(inp: &mut Input) -> Call {
    Call::Begin(
        [
            Primitive::Triangles,
            Primitive::TriangleStrip,
            Primitive::TriangleFan,
            Primitive::Quads,
        ][inp.below(4) as usize],
    )
}

fn any_call(inp: &mut Input) -> Call {
    let f6 = |inp: &mut Input| [0; 6].map(|_: u8| inp.f32());
    // Vertices and the calls around them come up most often, so that primitives complete.
    match inp.byte() % 40 {
        0 => Call::MatrixMode(if inp.bool() {
            MatrixMode::ModelView
        } else {
            MatrixMode::Projection
        }),
        1 => Call::LoadIdentity,
        2 => Call::LoadMatrix(inp.matrix()),
        3 => Call::MultMatrix(inp.matrix()),
        4 | 5 => Call::Push,
        6 | 7 => Call::Pop,
        8 => Call::Translate(inp.f32x3()),
        9 => Call::Scale(inp.f32x3()),
        10 => Call::Rotate(inp.f32(), inp.f32x3()),
        // Bounded: the projections become the camera, loaded (its products with the bounded
        // factors stay far from the 64-bit limits; products of projections do not).
        11..=13 if inp.bounded => Call::LoadMatrix(inp.camera()),
        11 => Call::Frustum(f6(inp)),
        12 => Call::Perspective([inp.f32(), inp.f32(), inp.f32(), inp.f32()]),
        13 => Call::Ortho(f6(inp)),
        14 => Call::LookAt([inp.f32x3(), inp.f32x3(), inp.f32x3()]),
        15 => Call::Viewport(inp.u16() >> inp.below(16), inp.u16() >> inp.below(16)),
        16 => Call::ShadeModel(
            [ShadeModel::Flat, ShadeModel::Smooth, ShadeModel::Phong][inp.below(3) as usize],
        ),
        17 => Call::Lighting(inp.bool()),
        18 => Call::DepthTest(inp.bool()),
        19 => Call::CullFace([Cull::None, Cull::Back, Cull::Front][inp.below(3) as usize]),
        20 => Call::FrontFace(if inp.bool() {
            FrontFace::Ccw
        } else {
            FrontFace::Cw
        }),
        21 => Call::Interpolation(if inp.bool() {
            Interpolation::Linear
        } else {
            Interpolation::Perspective {
                log2_step: inp.byte(),
            }
        }),
        22 => Call::LightModel(inp.light_model()),
        23 => Call::Material(inp.material()),
        24 => Call::Light(
            inp.below(L as u32 + 2) as usize,
            inp.bool().then(|| inp.light()),
        ),
        25 => Call::Normal(inp.f32x3()),
        26 => Call::NormalV(inp.vec3()),
        27 => Call::Color(inp.f32x3()),
        28 => Call::ColorV(inp.rgb()),
        29 | 30 => begin(inp),
        31 => Call::End,
        32 => Call::Vertex(inp.f32x3()),
        33 => Call::VertexV(inp.vec3()),
        34 => Call::GetError,
        _ => Call::VertexV(inp.small_vec3()),
    }
}

/// The state the model follows.
struct Model {
    inside: Option<Primitive>,
    /// Vertices in the primitive so far.
    count: u32,
    mode: MatrixMode,
    mv: Vec<Mat4>,
    pj: Vec<Mat4>,
    pending: Option<GlError>,
    size_ok: bool,
    depth: bool,
    triangles: u64,
    /// Whether a triangle was drawn with the depth test on, with it off.
    depth_on: bool,
    depth_off: bool,
}

impl Model {
    fn top(&mut self) -> &mut Mat4 {
        let s = match self.mode {
            MatrixMode::ModelView => &mut self.mv,
            MatrixMode::Projection => &mut self.pj,
        };
        s.last_mut().expect("the model's stacks are never empty")
    }
}

/// Whether every component fits a 16.16 `Scalar` (`Vec3::from_f32`'s rule).
fn fits(v: &[f32]) -> bool {
    v.iter()
        .all(|c| c.is_finite() && (-32768.0..32768.0).contains(c))
}

/// The sizes a context draws at: a renderer takes them with at least one subpixel bit.
fn size_ok(w: u16, h: u16) -> bool {
    w > 0 && h > 0 && u32::from(w.max(h)) << 1 <= 1 << 15
}

/// What the model expects of `call`: the acceptable results.
fn expect(m: &Model, call: &Call) -> [Result<(), GlError>; 2] {
    use GlError::*;
    let inside = m.inside.is_some();
    let state = if inside {
        Err(InvalidOperation)
    } else {
        Ok(())
    };
    let one = |r| [r, r];
    match call {
        Call::Push => {
            let full = match m.mode {
                MatrixMode::ModelView => m.mv.len() == MODELVIEW_DEPTH,
                MatrixMode::Projection => m.pj.len() == PROJECTION_DEPTH,
            };
            one(if inside {
                Err(InvalidOperation)
            } else if full {
                Err(StackOverflow)
            } else {
                Ok(())
            })
        }
        Call::Pop => {
            let last = match m.mode {
                MatrixMode::ModelView => m.mv.len() == 1,
                MatrixMode::Projection => m.pj.len() == 1,
            };
            one(if inside {
                Err(InvalidOperation)
            } else if last {
                Err(StackUnderflow)
            } else {
                Ok(())
            })
        }
        Call::Translate(v) | Call::Scale(v) => match (fits(v), inside) {
            (false, true) => [Err(InvalidValue), Err(InvalidOperation)],
            (false, false) => one(Err(InvalidValue)),
            (true, _) => one(state),
        },
        Call::Viewport(w, h) => one(if inside {
            Err(InvalidOperation)
        } else if !size_ok(*w, *h) {
            Err(InvalidValue)
        } else {
            Ok(())
        }),
        Call::Light(i, _) => one(if inside {
            Err(InvalidOperation)
        } else if *i >= L {
            Err(InvalidValue)
        } else {
            Ok(())
        }),
        Call::Normal(v) => one(if fits(v) { Ok(()) } else { Err(InvalidValue) }),
        Call::Color(c) => one(if c.iter().any(|v| v.is_nan()) {
            Err(InvalidValue)
        } else {
            Ok(())
        }),
        Call::NormalV(_) | Call::ColorV(_) | Call::GetError => one(Ok(())),
        Call::End => one(if inside {
            Ok(())
        } else {
            Err(InvalidOperation)
        }),
        Call::Vertex(v) => match (fits(v), inside) {
            (false, false) => [Err(InvalidValue), Err(InvalidOperation)],
            (false, true) => one(Err(InvalidValue)),
            (true, true) => one(Ok(())),
            (true, false) => one(Err(InvalidOperation)),
        },
        Call::VertexV(_) => one(if inside {
            Ok(())
        } else {
            Err(InvalidOperation)
        }),
        _ => one(state),
    }
}

/// Makes `call` on `c`, and on success follows it in the model.
fn apply<T: microshade::target::Target>(
    c: &mut Context<'_, '_, T, L>,
    m: &mut Model,
    call: &Call,
) -> Result<(), GlError> {
    let r = match call {
        Call::MatrixMode(x) => c.matrix_mode(*x),
        Call::LoadIdentity => c.load_identity(),
        Call::LoadMatrix(x) => c.load_matrix(*x),
        Call::MultMatrix(x) => c.mult_matrix(*x),
        Call::Push => c.push_matrix(),
        Call::Pop => c.pop_matrix(),
        Call::Translate(v) => c.translate(v[0], v[1], v[2]),
        Call::Scale(v) => c.scale(v[0], v[1], v[2]),
        Call::Rotate(a, v) => c.rotate(*a, v[0], v[1], v[2]),
        Call::Frustum(p) => c.frustum(p[0], p[1], p[2], p[3], p[4], p[5]),
        Call::Perspective(p) => c.perspective(p[0], p[1], p[2], p[3]),
        Call::Ortho(p) => c.ortho(p[0], p[1], p[2], p[3], p[4], p[5]),
        Call::LookAt(p) => c.look_at(p[0], p[1], p[2]),
        Call::Viewport(w, h) => c.viewport(*w, *h),
        Call::ShadeModel(x) => c.shade_model(*x),
        Call::Lighting(x) => c.set_lighting(*x),
        Call::DepthTest(x) => c.set_depth_test(*x),
        Call::CullFace(x) => c.cull_face(*x),
        Call::FrontFace(x) => c.front_face(*x),
        Call::Interpolation(x) => c.interpolation(*x),
        Call::LightModel(x) => c.light_model(*x),
        Call::Material(x) => c.material(*x),
        Call::Light(i, l) => c.light(*i, *l),
        Call::Normal(v) => c.normal(v[0], v[1], v[2]),
        Call::NormalV(v) => {
            c.normal_v(*v);
            Ok(())
        }
        Call::Color(v) => c.color(v[0], v[1], v[2]),
        Call::ColorV(v) => {
            c.color_v(*v);
            Ok(())
        }
        Call::Begin(p) => c.begin(*p),
        Call::End => c.end(),
        Call::Vertex(v) => c.vertex(v[0], v[1], v[2]),
        Call::VertexV(v) => c.vertex_v(*v),
        Call::GetError => {
            assert_eq!(c.get_error(), m.pending.take(), "get_error");
            Ok(())
        }
    };
    if let Err(e) = r {
        m.pending = m.pending.or(Some(e));
        return r;
    }
    match call {
        Call::MatrixMode(x) => m.mode = *x,
        Call::LoadIdentity => *m.top() = Mat4::IDENTITY,
        Call::LoadMatrix(x) => *m.top() = *x,
        Call::MultMatrix(x) => *m.top() = m.top().mul(x),
        Call::Push => {
            let t = *m.top();
            match m.mode {
                MatrixMode::ModelView => m.mv.push(t),
                MatrixMode::Projection => m.pj.push(t),
            }
        }
        Call::Pop => {
            match m.mode {
                MatrixMode::ModelView => m.mv.pop(),
                MatrixMode::Projection => m.pj.pop(),
            };
        }
        Call::Translate(v) => {
            let t = Mat4::translate(Vec3::from_f32(v[0], v[1], v[2]).expect("fits"));
            *m.top() = m.top().mul(&t);
        }
        Call::Scale(v) => {
            let t = Mat4::scale(Vec3::from_f32(v[0], v[1], v[2]).expect("fits"));
            *m.top() = m.top().mul(&t);
        }
        Call::Rotate(a, v) => *m.top() = m.top().mul(&Mat4::rotate(*a, *v)),
        Call::Frustum(p) => {
            *m.top() = m
                .top()
                .mul(&Mat4::frustum(p[0], p[1], p[2], p[3], p[4], p[5]))
        }
        Call::Perspective(p) => *m.top() = m.top().mul(&Mat4::perspective(p[0], p[1], p[2], p[3])),
        Call::Ortho(p) => {
            *m.top() = m
                .top()
                .mul(&Mat4::ortho(p[0], p[1], p[2], p[3], p[4], p[5]))
        }
        Call::LookAt(p) => *m.top() = m.top().mul(&Mat4::look_at(p[0], p[1], p[2])),
        Call::Viewport(w, h) => m.size_ok = size_ok(*w, *h),
        Call::DepthTest(x) => m.depth = *x,
        Call::Begin(p) => {
            m.inside = Some(*p);
            m.count = 0;
        }
        Call::End => m.inside = None,
        Call::Vertex(_) | Call::VertexV(_) => {
            m.count += 1;
            let n = m.count;
            let tris = match m.inside {
                Some(Primitive::Triangles) => u64::from(n.is_multiple_of(3)),
                Some(Primitive::TriangleStrip | Primitive::TriangleFan) => u64::from(n >= 3),
                Some(Primitive::Quads) => 2 * u64::from(n.is_multiple_of(4)),
                None => 0,
            };
            if m.size_ok && tris > 0 {
                m.triangles += tris;
                if m.depth {
                    m.depth_on = true;
                } else {
                    m.depth_off = true;
                }
            }
        }
        _ => {}
    }
    Ok(())
}

/// Decodes and checks one sequence over the whole domain.
pub fn run(data: &[u8]) -> Report {
    check(Input::new(data))
}

/// Decodes and checks one sequence with bounded matrices and `f32`s ([`Input::bounded`]).
pub fn run_bounded(data: &[u8]) -> Report {
    check(Input::new_bounded(data))
}

fn check(mut inp: Input) -> Report {
    let format = inp.below(5);
    let side = |inp: &mut Input| match inp.byte() % 4 {
        0 => inp.u16(),
        _ => inp.range(1, 64) as u16,
    };
    let (w, h) = (side(&mut inp), side(&mut inp));
    let target = band(&mut inp, w.max(1), h.max(1));
    let depth = if inp.byte().is_multiple_of(4) {
        band(&mut inp, w.max(1), h.max(1))
    } else {
        target.clone()
    };
    let far = inp.bool();
    let n = inp.range(1, 200) as usize;
    let mut calls = Vec::with_capacity(n);
    let mut inside = false;
    while calls.len() < n && !inp.exhausted() {
        let c = call(&mut inp, inside);
        match c {
            Call::Begin(_) => inside = true,
            Call::End => inside = false,
            _ => {}
        }
        calls.push(c);
    }
    let seq = Seq {
        w,
        h,
        target,
        depth,
        far,
        calls,
    };
    match format {
        0 => seq.check::<Rgb565>(),
        1 => seq.check::<Rgb888>(),
        2 => seq.check::<Gray8>(),
        3 => seq.check::<BinaryColor>(),
        _ => seq.check::<Levels>(),
    }
}

struct Seq {
    w: u16,
    h: u16,
    target: crate::pipeline::Band,
    depth: crate::pipeline::Band,
    far: bool,
    calls: Vec<Call>,
}

impl Seq {
    /// Runs the sequence into a framebuffer cleared to `clear`, checking every result.
    fn play<P: Clears>(&self, clear: P, rep: &mut Report) -> (Vec<P>, Vec<u16>, Model) {
        let (t, d) = (&self.target, &self.depth);
        let mut px = vec![clear; t.len() + t.slack];
        let mut z = self.zinit();
        let mut m = Model {
            inside: None,
            count: 0,
            mode: MatrixMode::ModelView,
            mv: vec![Mat4::IDENTITY],
            pj: vec![Mat4::IDENTITY],
            // A context made with a size it cannot draw at reports it at the first get_error.
            pending: (!size_ok(self.w, self.h)).then_some(GlError::InvalidValue),
            size_ok: size_ok(self.w, self.h),
            depth: false,
            triangles: 0,
            depth_on: false,
            depth_off: false,
        };
        {
            let mut fb = Framebuffer::band(&mut px, t.width, t.rows()).expect("framebuffer");
            let mut db = DepthBuffer::new(&mut z, d.width, d.rows()).expect("depth");
            let mut c: Context<_, L> = Context::new(&mut fb, &mut db, self.w, self.h);
            for (k, call) in self.calls.iter().enumerate() {
                let want = expect(&m, call);
                let got = apply(&mut c, &mut m, call);
                assert!(
                    want.contains(&got),
                    "call {k} {call:?}: got {got:?}, expected {:?}",
                    want[0]
                );
                rep.calls += 1;
                if let Err(e) = got {
                    rep.errors += 1;
                    if matches!(e, GlError::StackOverflow | GlError::StackUnderflow) {
                        rep.stack_errors += 1;
                    }
                }
                assert_eq!(
                    c.modelview(),
                    m.mv[m.mv.len() - 1],
                    "model-view after {call:?}"
                );
                assert_eq!(
                    c.projection(),
                    m.pj[m.pj.len() - 1],
                    "projection after {call:?}"
                );
            }
            assert_eq!(
                u64::from(c.stats().triangles),
                m.triangles,
                "triangles drawn"
            );
            assert_eq!(c.get_error(), m.pending.take(), "get_error at the end");
        }
        (px, z, m)
    }

    fn zinit(&self) -> Vec<u16> {
        let mut s = 0x9E37_79B9u32;
        (0..self.depth.len() + self.depth.slack)
            .map(|_| {
                s ^= s << 13;
                s ^= s >> 17;
                s ^= s << 5;
                if self.far {
                    DepthBuffer::FAR
                } else {
                    s as u16
                }
            })
            .collect()
    }

    fn check<P: Clears>(&self) -> Report {
        let mut rep = Report::default();
        let (a, za, m) = self.play(P::A, &mut rep);
        let mut ignored = Report::default();
        let (b, zb, _) = self.play(P::B, &mut ignored);
        let (t, d) = (&self.target, &self.depth);
        let zinit = self.zinit();
        assert_eq!(za, zb, "depth differs between identical sequences");
        assert!(
            a[t.len()..].iter().all(|p| *p == P::A),
            "wrote past the band"
        );
        assert!(
            b[t.len()..].iter().all(|p| *p == P::B),
            "wrote past the band"
        );
        assert_eq!(
            za[d.len()..],
            zinit[d.len()..],
            "depth written past the band"
        );
        let (rows, zrows) = (t.rows(), d.rows());
        let written = |x: u16, y: u16| {
            x < t.width && rows.contains(&y) && {
                let i = usize::from(y - rows.start) * usize::from(t.width) + usize::from(x);
                a[i] == b[i]
            }
        };
        let zchanged = |x: u16, y: u16| {
            x < d.width && zrows.contains(&y) && {
                let i = usize::from(y - zrows.start) * usize::from(d.width) + usize::from(x);
                za[i] != zinit[i]
            }
        };
        let mut count = 0;
        for y in rows.clone() {
            for x in 0..t.width {
                if written(x, y) {
                    count += 1;
                    if !m.depth_off {
                        assert!(zchanged(x, y), "colour without depth at ({x}, {y})");
                    }
                }
            }
        }
        for y in zrows.clone() {
            for x in 0..d.width {
                if zchanged(x, y) {
                    assert!(m.depth_on, "depth written with the test off");
                    assert!(written(x, y), "depth without colour at ({x}, {y})");
                }
            }
        }
        rep.triangles = m.triangles;
        rep.pixels = count;
        if count > 0 {
            rep.cases_writing = 1;
            if !m.depth_off {
                rep.cases_depth_writing = 1;
            }
        }
        rep
    }
}
