//! Rendering a scene through the library's OpenGL-style immediate [`Context`]: the scene's
//! keys become the GL calls they are named after, in the order a GL program makes them.

use embedded_graphics_core::pixelcolor::{Rgb888, RgbColor};

use microshade::gl::{self, Context, MatrixMode, Primitive};
use microshade::light::{
    Attenuation, Light, LightModel, LightPosition, Material, Specular, Spot, Viewer,
};
use microshade::math::{Rgb, Vec3};
use microshade::pipeline::{Cull, DrawStats, FrontFace as LibFrontFace, Interpolation};
use microshade::target::{DepthBuffer, Framebuffer};

use crate::image::RgbImage;
use crate::meshdata::MeshData;
use crate::scene::{
    AttenuationForm, CullFace, FrontFace, InterpolationMode, LightModelSpec, LightSpec,
    MaterialSpec, Projection, Scene, ShadeModel, SpecularForm, Transform,
};
use crate::Error;

fn rgb(key: &str, c: [f32; 3]) -> Result<Rgb, Error> {
    Rgb::from_f32(c[0], c[1], c[2]).map_err(|_| Error::input(format!("{key}: bad colour {c:?}")))
}

fn vec3(key: &str, v: [f32; 3]) -> Result<Vec3, Error> {
    Vec3::from_f32(v[0], v[1], v[2])
        .map_err(|_| Error::input(format!("{key}: {v:?} is not finite or outside ±32768")))
}

/// `glLightModel` plus the library's model options.
pub fn light_model(s: &LightModelSpec) -> Result<LightModel, Error> {
    Ok(LightModel {
        global_ambient: rgb("light_model.ambient", s.ambient)?,
        viewer: if s.local_viewer {
            Viewer::Local
        } else {
            Viewer::Infinite
        },
        two_sided: s.two_side,
        specular: match s.specular {
            SpecularForm::HalfVector => Specular::HalfVector,
            SpecularForm::Reflection => Specular::Reflection,
        },
        clamp_attenuation: s.attenuation == AttenuationForm::Clamped,
        spot_on_directional: s.spot_on_directional,
    })
}

/// `glMaterial`.
pub fn material(s: &MaterialSpec) -> Result<Material, Error> {
    Ok(Material {
        emission: rgb("material.emission", s.emission)?,
        ambient: rgb("material.ambient", s.ambient)?,
        diffuse: rgb("material.diffuse", s.diffuse)?,
        specular: rgb("material.specular", s.specular)?,
        shininess: s.shininess,
    })
}

/// The light as `glLight` receives it (before the model-view transform).
pub fn light(i: usize, s: &LightSpec) -> Result<Light, Error> {
    let key = |k: &str| format!("light[{i}].{k}");
    let [x, y, z, w] = s.position;
    let position = if w == 0.0 {
        LightPosition::Directional(vec3(&key("position"), [x, y, z])?)
    } else {
        LightPosition::Positional(vec3(&key("position"), [x / w, y / w, z / w])?)
    };
    let attenuation = Attenuation::from_f32(
        s.constant_attenuation,
        s.linear_attenuation,
        s.quadratic_attenuation,
    )
    .map_err(|_| Error::input(key("*_attenuation: coefficients must be in [0, 65536)")))?;
    let spot = if s.spot_cutoff == 180.0 {
        None
    } else {
        let d = vec3(&key("spot_direction"), s.spot_direction)?;
        Some(
            Spot::from_degrees(d, s.spot_exponent, s.spot_cutoff)
                .map_err(|_| Error::input(key("spot_cutoff: not a number")))?,
        )
    };
    Ok(Light {
        position,
        ambient: rgb(&key("ambient"), s.ambient)?,
        diffuse: rgb(&key("diffuse"), s.diffuse)?,
        specular: rgb(&key("specular"), s.specular)?,
        attenuation,
        spot,
    })
}

/// The library's shade model.
pub fn shade_model(s: ShadeModel) -> gl::ShadeModel {
    match s {
        ShadeModel::Smooth => gl::ShadeModel::Smooth,
        ShadeModel::Flat => gl::ShadeModel::Flat,
        ShadeModel::Phong => gl::ShadeModel::Phong,
    }
}

/// The library's culling.
pub fn cull(c: CullFace) -> Cull {
    match c {
        CullFace::None => Cull::None,
        CullFace::Back => Cull::Back,
        CullFace::Front => Cull::Front,
    }
}

/// The library's front-face winding.
pub fn front_face(f: FrontFace) -> LibFrontFace {
    match f {
        FrontFace::Ccw => LibFrontFace::Ccw,
        FrontFace::Cw => LibFrontFace::Cw,
    }
}

/// The library's interpolation.
pub fn interpolation(scene: &Scene) -> Interpolation {
    match scene.interpolation {
        InterpolationMode::Linear => Interpolation::Linear,
        InterpolationMode::Perspective => Interpolation::Perspective {
            log2_step: scene.perspective_step,
        },
    }
}

fn gl_err(what: &str) -> impl Fn(gl::GlError) -> Error + '_ {
    move |e| Error::input(format!("the library refused {what}: {e:?}"))
}

/// Renders `mesh` under `scene`'s state, issuing the GL calls in a GL program's order:
/// projection; `gluLookAt`; light model, material and lights (so light positions and spot
/// directions are transformed by the view matrix only: world space); the model transforms;
/// the switches; then `glBegin(GL_TRIANGLES)`, a `glNormal` and a `glVertex` per corner, and
/// `glEnd`.
pub fn render(scene: &Scene, mesh: &MeshData) -> Result<(RgbImage, DrawStats), Error> {
    let (w, h) = (scene.image.width, scene.image.height);
    let n = usize::from(w) * usize::from(h);
    let clear = rgb("image.clear", scene.image.clear)?.to_rgb888();
    let mut px = vec![Rgb888::BLACK; n];
    let mut zb = vec![0u16; n];
    let mut fb =
        Framebuffer::new(&mut px, w, h).map_err(|e| Error::input(format!("framebuffer: {e:?}")))?;
    fb.clear(Rgb888::new(clear[0], clear[1], clear[2]));
    let mut depth = DepthBuffer::new(&mut zb, w, 0..h)
        .map_err(|e| Error::input(format!("depth buffer: {e:?}")))?;
    depth.clear();

    let stats = {
        let mut c: Context<_> = Context::new(&mut fb, &mut depth, w, h);
        c.matrix_mode(MatrixMode::Projection)
            .map_err(gl_err("glMatrixMode"))?;
        c.load_identity().map_err(gl_err("glLoadIdentity"))?;
        match &scene.camera.projection {
            Projection::Identity => {}
            Projection::Perspective(p) => c
                .perspective(
                    p.fovy,
                    p.aspect.unwrap_or(scene.image_aspect()),
                    p.near,
                    p.far,
                )
                .map_err(gl_err("gluPerspective"))?,
            Projection::Frustum(p) => c
                .frustum(p.left, p.right, p.bottom, p.top, p.near, p.far)
                .map_err(gl_err("glFrustum"))?,
            Projection::Ortho(p) => c
                .ortho(p.left, p.right, p.bottom, p.top, p.near, p.far)
                .map_err(gl_err("glOrtho"))?,
        }
        c.matrix_mode(MatrixMode::ModelView)
            .map_err(gl_err("glMatrixMode"))?;
        c.load_identity().map_err(gl_err("glLoadIdentity"))?;
        if let Some(l) = &scene.camera.look_at {
            c.look_at(l.eye, l.center, l.up)
                .map_err(gl_err("gluLookAt"))?;
        }
        c.light_model(light_model(&scene.light_model)?)
            .map_err(gl_err("glLightModel"))?;
        c.material(material(&scene.material)?)
            .map_err(gl_err("glMaterial"))?;
        for (i, l) in scene.lights.iter().enumerate() {
            c.light(i, Some(light(i, l)?)).map_err(gl_err("glLight"))?;
        }
        for (i, t) in scene.transforms.iter().enumerate() {
            let r = match *t {
                Transform::Translate([x, y, z]) => c.translate(x, y, z),
                Transform::Rotate([a, x, y, z]) => c.rotate(a, x, y, z),
                Transform::Scale([x, y, z]) => c.scale(x, y, z),
            };
            r.map_err(|e| Error::input(format!("transform[{i}]: the library refused it: {e:?}")))?;
        }
        c.shade_model(shade_model(scene.shade_model))
            .map_err(gl_err("glShadeModel"))?;
        c.cull_face(cull(scene.cull_face))
            .map_err(gl_err("glCullFace"))?;
        c.front_face(front_face(scene.front_face))
            .map_err(gl_err("glFrontFace"))?;
        c.set_depth_test(scene.image.depth)
            .map_err(gl_err("glEnable(GL_DEPTH_TEST)"))?;
        c.interpolation(interpolation(scene))
            .map_err(gl_err("glHint"))?;
        c.set_lighting(true)
            .map_err(gl_err("glEnable(GL_LIGHTING)"))?;

        c.begin(Primitive::Triangles).map_err(gl_err("glBegin"))?;
        for t in &mesh.triangles {
            for &i in t {
                let i = usize::from(i);
                c.normal_v(mesh.normals[i]);
                c.vertex_v(mesh.positions[i]).map_err(gl_err("glVertex"))?;
            }
        }
        c.end().map_err(gl_err("glEnd"))?;
        if let Some(e) = c.get_error() {
            return Err(gl_err("a call")(e));
        }
        c.stats()
    };
    Ok((
        RgbImage {
            width: w,
            height: h,
            pixels: px.iter().map(|p| [p.r(), p.g(), p.b()]).collect(),
        },
        stats,
    ))
}
