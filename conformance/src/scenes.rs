//! The conformance scenes: each exercises a part of GL 1.x fixed-function state.

use crate::Scene;
use microshade::light::{Attenuation, Light, LightModel, Material, Spot, Viewer};
use microshade::math::{Rgb, Vec3};
use microshade::pipeline::{Cull, FrontFace, Shading};
use microshade::transform::Mat4;
use microshade_ref::mesh::{self, Mesh as RefMesh};
use std::f64::consts::PI;

fn v3(x: f32, y: f32, z: f32) -> Vec3 {
    Vec3::from_f32(x, y, z).expect("vector in range")
}

fn rgb(r: f32, g: f32, b: f32) -> Rgb {
    Rgb::from_f32(r, g, b).expect("colour")
}

/// The normative S1 sphere (`../shared/bench/S1.md`, `s1_mesh.py`): 32 segments × 16 rings,
/// in its triangle order, in f64.
pub fn s1_mesh() -> RefMesh {
    const SEG: usize = 32;
    const RINGS: usize = 16;
    let mut m = RefMesh::default();
    m.positions.push([0.0, 1.0, 0.0]);
    for i in 1..RINGS {
        let th = PI * i as f64 / RINGS as f64;
        for j in 0..SEG {
            let ph = 2.0 * PI * j as f64 / SEG as f64;
            m.positions
                .push([th.sin() * ph.cos(), th.cos(), -th.sin() * ph.sin()]);
        }
    }
    m.positions.push([0.0, -1.0, 0.0]);
    let s = m.positions.len() - 1;
    let v = |i: usize, j: usize| 1 + (i - 1) * SEG + j % SEG;
    for j in 0..SEG {
        m.triangles.push([0, v(1, j), v(1, j + 1)]);
    }
    for i in 1..RINGS - 1 {
        for j in 0..SEG {
            let (a, b, c, d) = (v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1));
            m.triangles.push([a, b, c]);
            m.triangles.push([a, c, d]);
        }
    }
    for j in 0..SEG {
        m.triangles.push([v(RINGS - 1, j), s, v(RINGS - 1, j + 1)]);
    }
    m.normals = m
        .positions
        .iter()
        .map(|p| {
            let l = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
            p.map(|c| c / l)
        })
        .collect();
    m
}

/// `gluPerspective` in f64, as GL would build it from the same call.
pub fn perspective_f64(fovy: f64, aspect: f64, near: f64, far: f64) -> [[f64; 4]; 4] {
    let f = 1.0 / (fovy.to_radians() / 2.0).tan();
    [
        [f / aspect, 0.0, 0.0, 0.0],
        [0.0, f, 0.0, 0.0],
        [
            0.0,
            0.0,
            (far + near) / (near - far),
            2.0 * far * near / (near - far),
        ],
        [0.0, 0.0, -1.0, 0.0],
    ]
}

fn mat(m: [[f64; 4]; 4]) -> Mat4 {
    Mat4::from_f32(m.map(|r| r.map(|v| v as f32)))
}

/// A square grid of `n × n` quads over [−1, 1]² in the plane z = 0, normal +z, each quad split
/// along its diagonal; counter-clockwise seen from +z.
pub fn grid(n: usize) -> RefMesh {
    let mut m = RefMesh::default();
    for j in 0..=n {
        for i in 0..=n {
            let (x, y) = (
                -1.0 + 2.0 * i as f64 / n as f64,
                -1.0 + 2.0 * j as f64 / n as f64,
            );
            m.positions.push([x, y, 0.0]);
            m.normals.push([0.0, 0.0, 1.0]);
        }
    }
    let at = |i: usize, j: usize| j * (n + 1) + i;
    for j in 0..n {
        for i in 0..n {
            m.triangles.push([at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
            m.triangles.push([at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
        }
    }
    m
}

struct Base {
    mesh: RefMesh,
    modelview: Mat4,
    projection: Mat4,
}

fn scene(name: &'static str, b: Base, lights: Vec<Light>, material: Material) -> Scene {
    let v = |p: [f64; 3]| Vec3::from_f32(p[0] as f32, p[1] as f32, p[2] as f32).expect("range");
    Scene {
        name,
        width: 160,
        height: 160,
        positions: b.mesh.positions.iter().map(|&p| v(p)).collect(),
        normals: b.mesh.normals.iter().map(|&p| v(p)).collect(),
        triangles: b
            .mesh
            .triangles
            .iter()
            .map(|t| t.map(|i| u16::try_from(i).expect("< 65536 vertices")))
            .collect(),
        modelview: b.modelview,
        projection: b.projection,
        lights,
        material,
        model: LightModel::opengl(),
        shading: Shading::Gouraud,
        cull: Cull::Back,
        front_face: FrontFace::Ccw,
    }
}

/// S1 as `S1.md` defines it (240 × 240), in microshade's formats.
pub fn s1() -> Scene {
    let mut s = scene(
        "S1",
        Base {
            mesh: s1_mesh(),
            modelview: Mat4::translate(v3(0.0, 0.0, -3.0)),
            projection: mat(perspective_f64(45.0, 1.0, 1.0, 10.0)),
        },
        vec![Light::directional(v3(1.0, 1.0, 1.0))],
        Material {
            emission: Rgb::BLACK,
            ambient: rgb(0.8, 0.3, 0.2),
            diffuse: rgb(0.8, 0.3, 0.2),
            specular: rgb(0.5, 0.5, 0.5),
            shininess: 32,
        },
    );
    s.width = 240;
    s.height = 240;
    s
}

fn turned(z: f32, rx: f32, ry: f32) -> Mat4 {
    Mat4::translate(v3(0.0, 0.0, z))
        .mul(&Mat4::rotate(rx, [1.0, 0.0, 0.0]))
        .mul(&Mat4::rotate(ry, [0.0, 1.0, 0.0]))
}

fn persp() -> Mat4 {
    mat(perspective_f64(40.0, 1.0, 1.0, 10.0))
}

fn plastic(r: f32, g: f32, b: f32, shininess: u8) -> Material {
    Material {
        emission: Rgb::BLACK,
        ambient: rgb(r, g, b),
        diffuse: rgb(r, g, b),
        specular: rgb(0.6, 0.6, 0.6),
        shininess,
    }
}

fn point(at: [f32; 3], c: [f32; 3], att: [f32; 3]) -> Light {
    let mut l = Light::point(v3(at[0], at[1], at[2]));
    l.diffuse = rgb(c[0], c[1], c[2]);
    l.specular = rgb(c[0], c[1], c[2]);
    l.attenuation = Attenuation::from_f32(att[0], att[1], att[2]).expect("coefficients");
    l
}

fn spot(at: [f32; 3], towards: [f32; 3], cutoff: f32, exponent: u8) -> Light {
    let d = [towards[0] - at[0], towards[1] - at[1], towards[2] - at[2]];
    let s = Spot::from_degrees(v3(d[0], d[1], d[2]), exponent, cutoff).expect("spot");
    let mut l = Light::spot(v3(at[0], at[1], at[2]), s);
    l.diffuse = rgb(1.0, 0.95, 0.8);
    l.ambient = rgb(0.05, 0.05, 0.05);
    l
}

fn key() -> Light {
    let mut l = Light::directional(v3(-1.0, 1.0, 1.0));
    l.diffuse = rgb(0.9, 0.9, 0.85);
    l
}

fn torus() -> RefMesh {
    mesh::torus(0.7, 0.3, 48, 24)
}

/// Every conformance scene, S1 first.
pub fn all() -> Vec<Scene> {
    let mut out = vec![s1()];
    // One directional light, S1's sphere turned, flat shading (provoking vertex).
    let mut s = scene(
        "flat-directional",
        Base {
            mesh: s1_mesh(),
            modelview: turned(-3.2, 15.0, 20.0),
            projection: persp(),
        },
        vec![key()],
        plastic(0.8, 0.3, 0.2, 32),
    );
    s.shading = Shading::Flat;
    out.push(s);
    // Two directional lights, coloured, with light ambient.
    let mut l2 = Light::directional(v3(1.0, -0.5, 0.5));
    l2.diffuse = rgb(0.2, 0.3, 0.9);
    l2.ambient = rgb(0.1, 0.05, 0.0);
    out.push(scene(
        "two-directional",
        Base {
            mesh: s1_mesh(),
            modelview: turned(-3.2, -20.0, 35.0),
            projection: persp(),
        },
        vec![key(), l2],
        plastic(0.7, 0.6, 0.3, 16),
    ));
    // An attenuated point light close to the surface, with emission.
    let mut m = plastic(0.3, 0.4, 0.8, 24);
    m.emission = rgb(0.05, 0.0, 0.1);
    out.push(scene(
        "point-attenuated",
        Base {
            mesh: s1_mesh(),
            modelview: turned(-3.2, 10.0, 0.0),
            projection: persp(),
        },
        vec![point([0.8, 0.8, -1.8], [1.0, 0.8, 0.5], [0.3, 0.15, 0.1])],
        m,
    ));
    // The torus with a spot light and a local viewer (issue 10's case).
    let mut s = scene(
        "torus-spot-local",
        Base {
            mesh: torus(),
            modelview: turned(-3.0, 55.0, 10.0),
            projection: persp(),
        },
        vec![key(), spot([0.0, 2.0, -1.5], [0.0, 0.0, -3.0], 30.0, 8)],
        plastic(0.2, 0.7, 0.3, 64),
    );
    s.model.viewer = Viewer::Local;
    out.push(s);
    // A spot on a flat grid, seen head-on: the cone's edge crosses many pixels.
    let mut s = scene(
        "grid-spot-edge",
        Base {
            mesh: grid(24),
            modelview: Mat4::translate(v3(0.0, 0.0, -2.6)),
            projection: persp(),
        },
        vec![spot([0.3, 0.2, -1.0], [0.0, 0.0, -2.6], 25.0, 2)],
        plastic(0.8, 0.8, 0.8, 10),
    );
    s.model.viewer = Viewer::Local;
    out.push(s);
    // Two-sided lighting on the torus without culling, cut by the near plane (clipping).
    let mut s = scene(
        "torus-two-sided-clipped",
        Base {
            mesh: torus(),
            modelview: turned(-1.6, 70.0, 0.0),
            projection: mat(perspective_f64(50.0, 1.0, 1.3, 10.0)),
        },
        vec![
            key(),
            point([0.0, 0.0, 0.0], [0.6, 0.6, 0.9], [1.0, 0.0, 0.0]),
        ],
        plastic(0.75, 0.7, 0.65, 20),
    );
    s.model.two_sided = true;
    s.cull = Cull::None;
    out.push(s);
    // Front-face culling of the sphere (its inside shows, lit one-sided) with CW front faces:
    // together the outside is drawn again, from the other winding.
    let mut s = scene(
        "cull-front-cw",
        Base {
            mesh: s1_mesh(),
            modelview: turned(-3.2, 30.0, 60.0),
            projection: persp(),
        },
        vec![key()],
        plastic(0.4, 0.8, 0.6, 48),
    );
    s.cull = Cull::Front;
    s.front_face = FrontFace::Cw;
    out.push(s);
    // Culling front faces only (CCW): the sphere's inside, lit with the outward normals.
    let mut s = scene(
        "cull-front-ccw",
        Base {
            mesh: s1_mesh(),
            modelview: turned(-3.2, 30.0, 60.0),
            projection: persp(),
        },
        vec![
            key(),
            point([0.0, 0.0, -3.2], [0.9, 0.9, 0.9], [1.0, 0.0, 0.5]),
        ],
        plastic(0.4, 0.8, 0.6, 48),
    );
    s.cull = Cull::Front;
    s.model.two_sided = true;
    out.push(s);
    // A floor at a grazing angle (perspective interpolation matters) under a point light and a
    // spot, local viewer, flat shading.
    let mut s = scene(
        "floor-flat-local",
        Base {
            mesh: grid(8),
            modelview: Mat4::translate(v3(0.0, -0.6, -4.0))
                .mul(&Mat4::rotate(-80.0, [1.0, 0.0, 0.0]))
                .mul(&Mat4::scale(v3(3.0, 3.0, 1.0))),
            projection: mat(perspective_f64(60.0, 1.0, 0.5, 20.0)),
        },
        vec![
            point([0.0, 0.2, -2.0], [1.0, 0.9, 0.7], [0.3, 0.15, 0.1]),
            spot([1.0, 1.0, -4.0], [0.0, -0.6, -4.0], 40.0, 4),
        ],
        plastic(0.7, 0.7, 0.7, 8),
    );
    s.model.viewer = Viewer::Local;
    s.shading = Shading::Flat;
    out.push(s.clone());
    // The same floor, smooth.
    let mut s2 = s;
    s2.name = "floor-smooth-local";
    s2.shading = Shading::Gouraud;
    out.push(s2);
    // Shininess 0 with a specular colour: GL adds the full specular colour wherever N·L > 0.
    let mut m = plastic(0.3, 0.3, 0.5, 0);
    m.specular = rgb(0.3, 0.3, 0.2);
    out.push(scene(
        "shininess-zero",
        Base {
            mesh: s1_mesh(),
            modelview: turned(-3.2, 0.0, 0.0),
            projection: persp(),
        },
        vec![Light::directional(v3(1.0, 0.0, 0.0))],
        m,
    ));
    // Eight lights of every kind at once, with a spot on a directional light.
    let mut lights = vec![key()];
    for k in 0..4 {
        let a = k as f32 * 1.57;
        lights.push(point(
            [1.5 * a.cos(), 1.5 * a.sin(), -2.0],
            [0.3, 0.2 + 0.1 * k as f32, 0.4],
            [0.5, 0.2, 0.05],
        ));
    }
    lights.push(spot([0.0, 0.0, 0.0], [0.0, 0.0, -3.0], 15.0, 16));
    lights.push(spot([2.0, 2.0, -1.0], [0.0, 0.0, -3.0], 35.0, 0));
    let mut dspot = Light::directional(v3(0.0, 1.0, 0.2));
    dspot.spot = Some(Spot::from_degrees(v3(0.0, -1.0, 0.0), 2, 70.0).expect("spot"));
    dspot.diffuse = rgb(0.3, 0.3, 0.3);
    lights.push(dspot);
    let mut s = scene(
        "eight-lights",
        Base {
            mesh: torus(),
            modelview: turned(-3.0, 40.0, -25.0),
            projection: persp(),
        },
        lights,
        plastic(0.5, 0.5, 0.5, 40),
    );
    s.model.viewer = Viewer::Local;
    s.model.global_ambient = rgb(0.1, 0.1, 0.15);
    out.push(s);
    out
}

/// S1 as GL state straight from `S1.md`'s numbers (f64 mesh and matrices rounded to `f32`
/// once, colours as written), not through microshade's formats: what rendered
/// `../shared/bench/S1_mesa.png`, to check this harness against that image.
pub fn s1_gl_exact() -> crate::mesa::GlScene {
    use crate::mesa::{GlLight, GlMaterial, GlScene};
    let m = s1_mesh();
    // glFrustum(-t, t, -t, t, 1, 10) as Mesa's _math_matrix_frustum computes it, in f32.
    let t = (22.5f64.to_radians().tan()) as f32;
    let (l, r, b, tp, n, fa) = (-t, t, -t, t, 1.0f32, 10.0f32);
    let p = [
        [2.0 * n / (r - l), 0.0, (r + l) / (r - l), 0.0],
        [0.0, 2.0 * n / (tp - b), (tp + b) / (tp - b), 0.0],
        [0.0, 0.0, -(fa + n) / (fa - n), -(2.0 * fa * n) / (fa - n)],
        [0.0, 0.0, -1.0, 0.0],
    ];
    let mut mv = [0f32; 16];
    for i in 0..4 {
        mv[i * 5] = 1.0;
    }
    mv[14] = -3.0;
    let f = |v: [f64; 3]| v.map(|c| c as f32);
    GlScene {
        width: 240,
        height: 240,
        projection: core::array::from_fn(|i| p[i % 4][i / 4]),
        modelview: mv,
        lights: vec![GlLight {
            position: [0.577_350_3, 0.577_350_3, 0.577_350_3, 0.0],
            ambient: [0.0, 0.0, 0.0, 1.0],
            diffuse: [1.0; 4],
            specular: [1.0; 4],
            spot_direction: [0.0, 0.0, -1.0],
            spot_exponent: 0.0,
            spot_cutoff: 180.0,
            attenuation: [1.0, 0.0, 0.0],
        }],
        global_ambient: [0.2, 0.2, 0.2, 1.0],
        local_viewer: false,
        two_side: false,
        material: GlMaterial {
            emission: [0.0, 0.0, 0.0, 1.0],
            ambient: [0.8, 0.3, 0.2, 1.0],
            diffuse: [0.8, 0.3, 0.2, 1.0],
            specular: [0.5, 0.5, 0.5, 1.0],
            shininess: 32.0,
        },
        smooth: true,
        normalize: false,
        cull: Some(crate::mesa::face::BACK),
        front_ccw: true,
        triangles: m
            .triangles
            .iter()
            .map(|t| t.map(|i| (f(m.positions[i]), f(m.normals[i]))))
            .collect(),
    }
}
