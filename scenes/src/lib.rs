//! Host-only scenes for microshade: the demo and test meshes, cameras and lights; rendering a
//! scene with the library and with the f64 reference; comparing the two; writing PNG files.
//!
//! The reference image is rendered from the scene's inputs alone ([`render_reference`],
//! [`render_reference_independent`]: `microshade_ref::pipeline` transforms, clips, snaps and
//! culls in f64). [`render_reference_from`] still renders from the triangles the library's
//! rasterizer receives (`Renderer::capture`) for the comparisons that need its exact
//! coverage.

use microshade::geometry::Mesh;
use microshade::light::{Attenuation, Light, LightModel, LightPosition, Lighting, Material, Spot};
use microshade::math::{Rgb, Vec3};
use microshade::pipeline::{
    CachedVertex, Cull, FlatNormal, FrontFace, Interpolation, PhongEval, Renderer, Shading,
};
use microshade::target::{DepthBuffer, Framebuffer};
use microshade::transform::Mat4;
use microshade_ref as reference;
use microshade_ref::mesh::Mesh as RefMesh;
use microshade_ref::raster as rr;

pub use embedded_graphics_core;
use embedded_graphics_core::pixelcolor::{Rgb888, RgbColor};

/// A mesh in the library's formats, owning its data, with the f64 original beside it.
pub struct OwnedMesh {
    /// Positions.
    pub positions: Vec<Vec3>,
    /// Normals.
    pub normals: Vec<Vec3>,
    /// Triangles.
    pub triangles: Vec<[u16; 3]>,
    /// The f64 mesh it was made from.
    pub source: RefMesh,
}

impl OwnedMesh {
    /// Converts an f64 mesh (at most 65536 vertices, coordinates within ±32767).
    pub fn from_ref(m: RefMesh) -> OwnedMesh {
        let v = |p: [f64; 3]| {
            Vec3::from_f32(p[0] as f32, p[1] as f32, p[2] as f32).expect("coordinates in range")
        };
        OwnedMesh {
            positions: m.positions.iter().map(|&p| v(p)).collect(),
            normals: m.normals.iter().map(|&p| v(p)).collect(),
            triangles: m
                .triangles
                .iter()
                .map(|t| t.map(|i| u16::try_from(i).expect("at most 65536 vertices")))
                .collect(),
            source: m,
        }
    }

    /// The library's view of it.
    pub fn mesh(&self) -> Mesh<'_> {
        Mesh::new(&self.positions, &self.normals, &self.triangles).expect("valid mesh")
    }
}

/// The f64 value of a 16.16 vector.
pub fn f(v: Vec3) -> [f64; 3] {
    [v.x.to_num(), v.y.to_num(), v.z.to_num()]
}

/// A scene: one mesh under a camera, lit.
pub struct Scene {
    /// Name (file stem of its images).
    pub name: &'static str,
    /// The mesh.
    pub mesh: OwnedMesh,
    /// Model-view matrix.
    pub modelview: Mat4,
    /// Projection matrix.
    pub projection: Mat4,
    /// Lights, in eye space.
    pub lights: Vec<Light>,
    /// Material.
    pub material: Material,
    /// Light model.
    pub model: LightModel,
    /// Which faces to cull.
    pub cull: Cull,
}

fn rgb(r: f32, g: f32, b: f32) -> Rgb {
    Rgb::from_f32(r, g, b).expect("colour")
}

fn v3(x: f32, y: f32, z: f32) -> Vec3 {
    Vec3::from_f32(x, y, z).expect("vector")
}

/// A material with the given diffuse colour, a white-ish highlight and shininess.
pub fn plastic(r: f32, g: f32, b: f32, shininess: u8) -> Material {
    Material {
        emission: Rgb::BLACK,
        ambient: rgb(r, g, b),
        diffuse: rgb(r, g, b),
        specular: rgb(0.6, 0.6, 0.6),
        shininess,
    }
}

/// A directional key light from the upper left front.
pub fn key_light() -> Light {
    let mut l = Light::directional(v3(-1.0, 1.0, 1.0));
    l.diffuse = rgb(0.9, 0.9, 0.85);
    l.specular = rgb(1.0, 1.0, 1.0);
    l
}

/// An attenuated point light at `at` (eye space).
pub fn point_light(at: [f32; 3], colour: [f32; 3]) -> Light {
    let mut l = Light::point(v3(at[0], at[1], at[2]));
    l.diffuse = rgb(colour[0], colour[1], colour[2]);
    l.specular = rgb(colour[0], colour[1], colour[2]);
    l.attenuation = Attenuation::from_f32(0.3, 0.15, 0.1).expect("coefficients");
    l
}

/// A spot light at `at` aimed at `towards` (eye space).
pub fn spot_light(at: [f32; 3], towards: [f32; 3], cutoff_deg: f32, exponent: u8) -> Light {
    let d = [towards[0] - at[0], towards[1] - at[1], towards[2] - at[2]];
    let spot = Spot::from_degrees(v3(d[0], d[1], d[2]), exponent, cutoff_deg).expect("spot");
    let mut l = Light::spot(v3(at[0], at[1], at[2]), spot);
    l.diffuse = rgb(1.0, 0.95, 0.8);
    l.specular = rgb(1.0, 1.0, 1.0);
    l
}

/// Names of the demo scenes, in order.
pub const SCENE_NAMES: [&str; 5] = ["sphere", "torus", "cube", "teapot", "bunny"];

/// A square grid of `n × n` quads in the plane y = 0 over [−1, 1]², normal +y,
/// counter-clockwise seen from above: a floor for perspective tests.
pub fn floor_grid(n: usize) -> RefMesh {
    let mut m = RefMesh::default();
    for j in 0..=n {
        for i in 0..=n {
            let (x, z) = (
                -1.0 + 2.0 * i as f64 / n as f64,
                -1.0 + 2.0 * j as f64 / n as f64,
            );
            m.positions.push([x, 0.0, z]);
            m.normals.push([0.0, 1.0, 0.0]);
        }
    }
    let at = |i: usize, j: usize| j * (n + 1) + i;
    for j in 0..n {
        for i in 0..n {
            // Seen from +y, (i, j+1) → (i+1, j+1) → (i+1, j) runs counter-clockwise.
            m.triangles.push([at(i, j), at(i, j + 1), at(i + 1, j + 1)]);
            m.triangles.push([at(i, j), at(i + 1, j + 1), at(i + 1, j)]);
        }
    }
    m
}

fn assets() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets")
}

/// The demo scene `name` (one of [`SCENE_NAMES`]).
pub fn scene(name: &str) -> Option<Scene> {
    let persp = Mat4::perspective(40.0, 1.0, 1.0, 10.0);
    let at = |z: f32, rx: f32, ry: f32| {
        Mat4::translate(v3(0.0, 0.0, z))
            .mul(&Mat4::rotate(rx, [1.0, 0.0, 0.0]))
            .mul(&Mat4::rotate(ry, [0.0, 1.0, 0.0]))
    };
    let s = match name {
        "sphere" => Scene {
            name: "sphere",
            mesh: OwnedMesh::from_ref(reference::mesh::uv_sphere(32, 16)),
            modelview: at(-3.2, 15.0, 20.0),
            projection: persp,
            lights: vec![key_light(), point_light([1.5, -1.0, -1.5], [0.3, 0.4, 1.0])],
            material: plastic(0.8, 0.3, 0.2, 32),
            model: LightModel::opengl(),
            cull: Cull::Back,
        },
        "torus" => Scene {
            name: "torus",
            mesh: OwnedMesh::from_ref(reference::mesh::torus(0.7, 0.3, 48, 24)),
            modelview: at(-3.0, 55.0, 10.0),
            projection: persp,
            lights: vec![
                key_light(),
                spot_light([0.0, 2.0, -1.5], [0.0, 0.0, -3.0], 30.0, 8),
            ],
            material: plastic(0.2, 0.7, 0.3, 64),
            model: LightModel::classical(),
            cull: Cull::Back,
        },
        "cube" => Scene {
            name: "cube",
            mesh: OwnedMesh::from_ref(reference::mesh::cube()),
            modelview: at(-5.6, 30.0, 40.0),
            projection: persp,
            lights: vec![key_light(), point_light([-1.0, 1.5, -2.0], [1.0, 0.8, 0.5])],
            material: plastic(0.3, 0.4, 0.8, 16),
            model: LightModel::opengl(),
            cull: Cull::Back,
        },
        "teapot" => {
            let mut m = reference::mesh::load_obj(&assets().join("teapot.obj")).ok()?;
            m.normalize_to_unit();
            Scene {
                name: "teapot",
                mesh: OwnedMesh::from_ref(m),
                modelview: at(-2.6, 20.0, -30.0),
                projection: persp,
                lights: vec![
                    key_light(),
                    spot_light([1.5, 1.5, -1.0], [0.0, 0.0, -3.0], 25.0, 4),
                ],
                material: plastic(0.85, 0.75, 0.3, 48),
                model: LightModel::opengl(),
                // The teapot's patches are open (lid, spout): back faces show.
                cull: Cull::None,
            }
        }
        "bunny" => {
            let mut m = reference::mesh::load_obj(&assets().join("bunny.obj")).ok()?;
            m.normalize_to_unit();
            Scene {
                name: "bunny",
                mesh: OwnedMesh::from_ref(m),
                modelview: at(-3.4, 0.0, 20.0),
                projection: persp,
                lights: vec![key_light(), point_light([1.0, 1.0, -1.0], [0.6, 0.6, 0.9])],
                material: plastic(0.75, 0.7, 0.65, 24),
                model: {
                    let mut m = LightModel::classical();
                    m.two_sided = true;
                    m
                },
                cull: Cull::None,
            }
        }
        "floor" => Scene {
            name: "floor",
            // A 6 × 6 floor seen at a grazing angle: strong perspective foreshortening.
            mesh: OwnedMesh::from_ref(floor_grid(4)),
            modelview: Mat4::translate(v3(0.0, -0.6, -4.0))
                .mul(&Mat4::rotate(10.0, [1.0, 0.0, 0.0]))
                .mul(&Mat4::scale(v3(3.0, 1.0, 3.0))),
            projection: Mat4::perspective(60.0, 1.0, 0.5, 20.0),
            lights: vec![point_light([0.0, 0.2, -2.0], [1.0, 0.9, 0.7])],
            material: plastic(0.7, 0.7, 0.7, 8),
            model: LightModel::opengl(),
            cull: Cull::Back,
        },
        _ => return None,
    };
    Some(s)
}

/// Scene `name` lit by directional lights only (what quadratic Phong evaluates): each
/// positional light becomes a directional one from the same direction (spot cones and
/// attenuation dropped), colours kept.
pub fn directional_scene(name: &str) -> Option<Scene> {
    let mut s = scene(name)?;
    for l in &mut s.lights {
        if let LightPosition::Positional(p) = l.position {
            l.position = LightPosition::Directional(p);
            l.spot = None;
            l.attenuation = Attenuation::default();
        }
    }
    Some(s)
}

/// An RGB image with its depth buffer.
pub struct Image {
    /// Width.
    pub width: usize,
    /// Height.
    pub height: usize,
    /// Pixels, row-major.
    pub rgb: Vec<[u8; 3]>,
    /// Depth per pixel (`u16::MAX` where nothing was drawn).
    pub depth: Vec<u16>,
}

/// The library's pipeline configured for `scene`.
pub fn renderer<'l>(
    scene: &Scene,
    lighting: &'l Lighting,
    shading: Shading,
    w: u16,
    h: u16,
) -> Renderer<'l> {
    let mut r = Renderer::new(lighting, w, h).expect("viewport");
    r.set_modelview(scene.modelview);
    r.projection = scene.projection;
    r.shading = shading;
    r.cull = scene.cull;
    r.flat_normal = FlatNormal::Face;
    r
}

/// Renders `scene` with the library into an RGB888 framebuffer.
pub fn render_fixed(scene: &Scene, shading: Shading, w: u16, h: u16, background: [u8; 3]) -> Image {
    render_fixed_with(scene, shading, Interpolation::Linear, w, h, background)
}

/// [`render_fixed`] with a choice of interpolation.
pub fn render_fixed_with(
    scene: &Scene,
    shading: Shading,
    interpolation: Interpolation,
    w: u16,
    h: u16,
    background: [u8; 3],
) -> Image {
    render_fixed_phong(
        scene,
        shading,
        interpolation,
        PhongEval::Exact,
        w,
        h,
        background,
    )
}

/// [`render_fixed_with`] with a choice of Phong evaluation.
pub fn render_fixed_phong(
    scene: &Scene,
    shading: Shading,
    interpolation: Interpolation,
    phong: PhongEval,
    w: u16,
    h: u16,
    background: [u8; 3],
) -> Image {
    let lighting = Lighting::new(&scene.model, &scene.lights, &scene.material).expect("lighting");
    let mut r = renderer(scene, &lighting, shading, w, h);
    r.interpolation = interpolation;
    r.phong = phong;
    let n = usize::from(w) * usize::from(h);
    let mut px = vec![Rgb888::BLACK; n];
    let mut zb = vec![0u16; n];
    let mut cache = vec![CachedVertex::default(); scene.mesh.positions.len()];
    {
        let mut fb = Framebuffer::new(&mut px, w, h).expect("framebuffer");
        fb.clear(Rgb888::new(background[0], background[1], background[2]));
        let mut depth = DepthBuffer::new(&mut zb, w, 0..h).expect("depth");
        depth.clear();
        r.draw_mesh(&scene.mesh.mesh(), &mut cache, &mut fb, &mut depth)
            .expect("draw");
    }
    Image {
        width: usize::from(w),
        height: usize::from(h),
        rgb: px.iter().map(|p| [p.r(), p.g(), p.b()]).collect(),
        depth: zb,
    }
}

fn mat_f64(m: &Mat4) -> reference::transform::Mat4 {
    m.to_f32().map(|r| r.map(f64::from))
}

/// The f64 reference's view of a light model.
pub fn ref_model(m: &LightModel) -> reference::Model {
    use microshade::light::{Specular, Viewer};
    reference::Model {
        global_ambient: rgb_f64(m.global_ambient),
        local_viewer: m.viewer == Viewer::Local,
        two_sided: m.two_sided,
        specular: match m.specular {
            Specular::Reflection => reference::Specular::Reflection,
            Specular::HalfVector => reference::Specular::HalfVector,
        },
        clamp_attenuation: m.clamp_attenuation,
        spot_on_directional: m.spot_on_directional,
    }
}

fn rgb_f64(c: Rgb) -> [f64; 3] {
    c.to_f32().map(f64::from)
}

/// The f64 reference's view of a light.
pub fn ref_light(l: &Light) -> reference::Light {
    use microshade::light::LightPosition;
    reference::Light {
        position: match l.position {
            LightPosition::Directional(d) => reference::LightPosition::Directional(f(d)),
            LightPosition::Positional(q) => reference::LightPosition::Positional(f(q)),
        },
        ambient: rgb_f64(l.ambient),
        diffuse: rgb_f64(l.diffuse),
        specular: rgb_f64(l.specular),
        constant: l.attenuation.constant.to_num(),
        linear: l.attenuation.linear.to_num(),
        quadratic: l.attenuation.quadratic.to_num(),
        spot: l.spot.map(|s| reference::Spot {
            direction: f(s.direction),
            exponent: f64::from(s.exponent.min(128)),
            cos_cutoff: s.cos_cutoff.to_num::<f64>().min(1.0),
        }),
    }
}

/// The f64 reference's view of a material.
pub fn ref_material(m: &Material) -> reference::Material {
    reference::Material {
        emission: rgb_f64(m.emission),
        ambient: rgb_f64(m.ambient),
        diffuse: rgb_f64(m.diffuse),
        specular: rgb_f64(m.specular),
        shininess: f64::from(m.shininess.min(128)),
    }
}

/// The f64 reference's view of `scene`'s lighting.
pub fn ref_lighting(
    scene: &Scene,
) -> (reference::Model, Vec<reference::Light>, reference::Material) {
    let lights = scene.lights.iter().map(ref_light).collect();
    (
        ref_model(&scene.model),
        lights,
        ref_material(&scene.material),
    )
}

/// Renders `scene` with the f64 reference from the scene's inputs alone (4 subpixel bits, the
/// library's default; [`render_reference_independent`]).
pub fn render_reference(scene: &Scene, shading: Shading, w: u16, h: u16) -> rr::Image {
    render_reference_with(scene, shading, false, w, h)
}

/// [`render_reference`], screen-linear or perspective-correct.
pub fn render_reference_with(
    scene: &Scene,
    shading: Shading,
    perspective: bool,
    w: u16,
    h: u16,
) -> rr::Image {
    render_reference_independent(scene, shading, perspective, 4, w, h)
}

/// Renders `scene` with the f64 reference from the triangles the library rasterizes (its
/// captured, clipped, snapped triangles, 4 subpixel bits). For flat shading, whose colour
/// changes across every internal edge: the independent reference's snapping may give a
/// pixel within a subpixel of such an edge to the neighbouring triangle.
pub fn render_reference_captured(
    scene: &Scene,
    shading: Shading,
    perspective: bool,
    w: u16,
    h: u16,
) -> rr::Image {
    let lighting = Lighting::new(&scene.model, &scene.lights, &scene.material).expect("lighting");
    let r = renderer(scene, &lighting, shading, w, h);
    render_reference_from(scene, &r, shading, perspective, 4, w, h)
}

/// Renders `scene` with the f64 reference from the triangles that `r` (configured for the
/// scene, with `subpixel_bits` of snapping) rasterizes: its captured, clipped, snapped
/// triangles. Everything else the reference computes itself.
pub fn render_reference_from<const L: usize, const K: usize>(
    scene: &Scene,
    r: &Renderer<'_, L, K>,
    shading: Shading,
    perspective: bool,
    subpixel_bits: u32,
    w: u16,
    h: u16,
) -> rr::Image {
    let mv = mat_f64(&scene.modelview);
    let nm = reference::transform::normal_matrix(&mv);
    let src = &scene.mesh.source;
    let eye: Vec<[f64; 3]> = scene
        .mesh
        .positions
        .iter()
        .map(|&p| {
            let p = f(p);
            let e = reference::transform::mul_vec(&mv, [p[0], p[1], p[2], 1.0]);
            [e[0], e[1], e[2]]
        })
        .collect();
    let normals: Vec<[f64; 3]> = scene
        .mesh
        .normals
        .iter()
        .map(|&n| {
            let n = f(n);
            reference::normalize([
                nm[0][0] * n[0] + nm[0][1] * n[1] + nm[0][2] * n[2],
                nm[1][0] * n[0] + nm[1][1] * n[1] + nm[1][2] * n[2],
                nm[2][0] * n[0] + nm[2][1] * n[1] + nm[2][2] * n[2],
            ])
        })
        .collect();
    let _ = src;
    let mut tris = Vec::new();
    let mesh = scene.mesh.mesh();
    r.capture(&mesh, |t| {
        let idx = scene.mesh.triangles[t.source].map(usize::from);
        let mix = |a: &[[f64; 3]], w: [i32; 3]| {
            let mut o = [0.0; 3];
            for k in 0..3 {
                for (i, oi) in o.iter_mut().enumerate() {
                    *oi += a[idx[k]][i] * f64::from(w[k]) / 65536.0;
                }
            }
            o
        };
        let corner = |c: &microshade::pipeline::CapturedCorner| rr::RefVertex {
            sx: i64::from(c.x),
            sy: i64::from(c.y),
            z: f64::from(c.z) / (64.0 * 65535.0),
            inv_w: 65536.0 / f64::from(c.w.max(1)),
            eye: mix(&eye, c.weights),
            normal: mix(&normals, c.weights),
        };
        // Flat: the face normal from the eye positions, lit at the provoking vertex.
        let (e0, e1, e2) = (eye[idx[0]], eye[idx[1]], eye[idx[2]]);
        let d1 = reference::sub(e1, e0);
        let d2 = reference::sub(e2, e0);
        let face = reference::normalize([
            d1[1] * d2[2] - d1[2] * d2[1],
            d1[2] * d2[0] - d1[0] * d2[2],
            d1[0] * d2[1] - d1[1] * d2[0],
        ]);
        tris.push(rr::RefTriangle {
            v: t.corners.map(|c| corner(&c)),
            flat: (e2, face),
            back_facing: t.back_facing,
            gouraud: Some(rr::ClippedCorners {
                corners: idx.map(|i| (eye[i], normals[i])),
                weights: t.corners.map(|c| c.weights.map(|w| f64::from(w) / 65536.0)),
            }),
        });
    });
    let (model, lights, material) = ref_lighting(scene);
    let params = rr::Params {
        width: usize::from(w),
        height: usize::from(h),
        subpixel: 1 << subpixel_bits,
        mode: match shading {
            Shading::Flat => rr::Mode::Flat,
            Shading::Gouraud => rr::Mode::Gouraud,
            Shading::Phong => rr::Mode::Phong,
        },
        perspective,
    };
    rr::render(&params, &model, &lights, &material, &tris)
}

/// The exact f64 value of a 16.16 matrix (what the library holds, not the `f32` it was made
/// from).
pub fn mat_exact(m: &Mat4) -> reference::transform::Mat4 {
    m.m.map(|r| r.map(|x| f64::from(x) / 65536.0))
}

/// The f64 reference's view of a library configuration: the matrices' exact values, the
/// viewport, culling and winding.
pub fn ref_view(
    modelview: &Mat4,
    projection: &Mat4,
    cull: Cull,
    front_face: FrontFace,
    (w, h, subpixel_bits): (u16, u16, u32),
) -> reference::pipeline::View {
    use reference::pipeline as rp;
    rp::View {
        modelview: mat_exact(modelview),
        projection: mat_exact(projection),
        width: usize::from(w),
        height: usize::from(h),
        subpixel_bits,
        cull: match cull {
            Cull::None => rp::Cull::None,
            Cull::Back => rp::Cull::Back,
            Cull::Front => rp::Cull::Front,
        },
        front_face: match front_face {
            FrontFace::Ccw => rp::FrontFace::Ccw,
            FrontFace::Cw => rp::FrontFace::Cw,
        },
    }
}

/// The f64 reference's clipped, snapped, culled polygons of a library mesh under `view`,
/// from the mesh's exact 16.16 positions and normals.
pub fn ref_polygons(
    view: &reference::pipeline::View,
    mesh: &Mesh<'_>,
) -> Vec<reference::pipeline::Polygon> {
    let positions: Vec<[f64; 3]> = mesh.positions().iter().map(|&p| f(p)).collect();
    let normals: Vec<[f64; 3]> = mesh.normals().iter().map(|&n| f(n)).collect();
    let triangles: Vec<[usize; 3]> = mesh
        .triangles()
        .iter()
        .map(|t| t.map(usize::from))
        .collect();
    reference::pipeline::polygons(view, &positions, &normals, &triangles)
}

/// Renders `scene` with the f64 reference from the scene's inputs alone (its own transform,
/// clipping, projection, snapping to `subpixel_bits`, culling; `reference::pipeline`), not
/// from the library's triangles.
pub fn render_reference_independent(
    scene: &Scene,
    shading: Shading,
    perspective: bool,
    subpixel_bits: u32,
    w: u16,
    h: u16,
) -> rr::Image {
    render_reference_independent_biased(scene, shading, perspective, subpixel_bits, w, h, 0.0)
}

/// [`render_reference_independent`] with the spot cutoff and the specular gate shifted by
/// `bias` in cosine (`microshade_ref::shade`'s bias).
pub fn render_reference_independent_biased(
    scene: &Scene,
    shading: Shading,
    perspective: bool,
    subpixel_bits: u32,
    w: u16,
    h: u16,
    bias: f64,
) -> rr::Image {
    let view = ref_view(
        &scene.modelview,
        &scene.projection,
        scene.cull,
        FrontFace::Ccw,
        (w, h, subpixel_bits),
    );
    let tris: Vec<rr::RefTriangle> = ref_polygons(&view, &scene.mesh.mesh())
        .into_iter()
        .filter(|p| !p.culled)
        .flat_map(|p| p.triangles)
        .collect();
    let (model, lights, material) = ref_lighting(scene);
    let params = rr::Params {
        width: usize::from(w),
        height: usize::from(h),
        subpixel: 1 << subpixel_bits,
        mode: match shading {
            Shading::Flat => rr::Mode::Flat,
            Shading::Gouraud => rr::Mode::Gouraud,
            Shading::Phong => rr::Mode::Phong,
        },
        perspective,
    };
    rr::render_biased(&params, &model, &lights, &material, &tris, bias)
}

/// Per-pixel comparison of a library image with the reference.
#[derive(Clone, Copy, Debug, Default)]
pub struct Comparison {
    /// Pixels the reference covers.
    pub covered: usize,
    /// Pixels covered by one image and not the other.
    pub coverage_mismatch: usize,
    /// Largest channel difference (8-bit levels) at pixels both cover.
    pub max: u8,
    /// Mean channel difference.
    pub mean: f64,
    /// Mean squared channel difference (levels², for the PSNR).
    pub mse: f64,
    /// Share of channels exactly equal.
    pub exact: f64,
    /// Pixels where a nearly tied fragment (depth within 2/65535) other than the reference's
    /// visible one was accepted.
    pub depth_ties: usize,
    /// Position of the largest difference.
    pub worst_at: (usize, usize),
    /// Pixels with a channel more than 2 levels off.
    pub above_two: usize,
}

/// Compares `img` with `reference` pixel by pixel.
pub fn compare(img: &Image, reference: &rr::Image) -> Comparison {
    let mut c = Comparison::default();
    let mut sum = 0u64;
    let mut sq = 0u64;
    let mut exact = 0u64;
    let mut channels = 0u64;
    for py in 0..img.height {
        for px in 0..img.width {
            let i = py * img.width + px;
            let drawn = img.depth[i] != u16::MAX;
            let vis = reference.visible(px, py);
            if vis.is_some() {
                c.covered += 1;
            }
            match (drawn, vis) {
                (true, Some(v)) => {
                    let d = |col: [f64; 3]| {
                        let r = reference::to_u8(col);
                        (0..3)
                            .map(|k| img.rgb[i][k].abs_diff(r[k]))
                            .max()
                            .unwrap_or(0)
                    };
                    let mut e = d(v.color);
                    if e > 1 {
                        // A fragment at nearly the same depth may win in 16 bits.
                        for fr in reference.pixel(px, py) {
                            if (fr.z - v.z).abs() <= 2.0 / 65535.0 && d(fr.color) < e {
                                e = d(fr.color);
                                c.depth_ties += 1;
                            }
                        }
                    }
                    let r = reference::to_u8(v.color);
                    for (&fk, &rk) in img.rgb[i].iter().zip(r.iter()) {
                        let dk = u64::from(fk.abs_diff(rk).min(e));
                        sum += dk;
                        sq += dk * dk;
                        exact += u64::from(dk == 0);
                        channels += 1;
                    }
                    if e > c.max {
                        c.max = e;
                        c.worst_at = (px, py);
                    }
                    c.above_two += usize::from(e > 2);
                }
                (false, None) => {}
                _ => c.coverage_mismatch += 1,
            }
        }
    }
    c.mean = sum as f64 / channels.max(1) as f64;
    c.mse = sq as f64 / channels.max(1) as f64;
    c.exact = exact as f64 / channels.max(1) as f64;
    c
}

/// Writes an RGB image as PNG.
pub fn save_png(path: &std::path::Path, img: &Image) -> std::io::Result<()> {
    let file = std::fs::File::create(path)?;
    let mut enc = png::Encoder::new(
        std::io::BufWriter::new(file),
        img.width as u32,
        img.height as u32,
    );
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    let mut w = enc.write_header().map_err(std::io::Error::other)?;
    let data: Vec<u8> = img.rgb.iter().flatten().copied().collect();
    w.write_image_data(&data).map_err(std::io::Error::other)?;
    Ok(())
}
