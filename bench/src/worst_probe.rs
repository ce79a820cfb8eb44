//! One case of the worst-case suite looked at closely: where a mode's largest error is, and
//! what the library and the reference have there (the fragments of the independent
//! reference, the polygon each comes from and whether clipping made it, the reference
//! rendered from the library's own captured triangles, and those triangles). For finding the
//! cause of a worst case (`worst --case N --mode NAME`).

use std::fmt::Write;

use microshade::light::Lighting;
use microshade::pipeline::FrontFace;
use microshade_ref::raster as rr;
use microshade_scenes::{ref_polygons, ref_view};

use crate::render::{self, BACKGROUND, DEFAULT_SUBPIXEL_BITS, LIGHTS};
use crate::worst::{self, Meshes, SIZE};

/// The report of case `index` (suite `seed`) in the mode named `mode`: its errors, the
/// `top` worst pixels away from the discontinuities and, at each, the values that explain it.
pub fn probe(seed: u64, index: usize, mode: &str, top: usize) -> Result<String, String> {
    let meshes = Meshes::load()?;
    let c = worst::case(seed, index, &meshes);
    let m = worst::modes()
        .into_iter()
        .find(|m| m.name == mode)
        .ok_or(format!("no mode {mode}"))?;
    let sc = &c.scene;
    let refs = worst::references(sc, m.config.shading, m.perspective());
    let frame = render::render(sc, &m.config, SIZE, SIZE, BACKGROUND, 0)?;
    let img = render::image(&frame.pixels, &frame.depth, SIZE, SIZE);
    let e = worst::measure(&img, &refs);
    let captured = render::reference(
        sc,
        m.config.shading,
        DEFAULT_SUBPIXEL_BITS,
        m.perspective(),
        SIZE,
        SIZE,
    )?;
    let view = ref_view(
        &sc.modelview,
        &sc.projection,
        sc.cull,
        FrontFace::Ccw,
        (SIZE, SIZE, DEFAULT_SUBPIXEL_BITS),
    );
    let (polys, _) =
        crate::worst_snap::adopt_library_snapping(sc, &view, ref_polygons(&view, &sc.mesh.mesh()));
    let kept: Vec<usize> = (0..polys.len()).filter(|&k| !polys[k].culled).collect();
    let poly_of_tri: Vec<usize> = kept
        .iter()
        .flat_map(|&k| std::iter::repeat_n(k, polys[k].triangles.len()))
        .collect();

    let mut s = String::new();
    let _ = writeln!(
        s,
        "case #{index}: {}\nmode {mode}: {e:?}\nsnapping: {:?}",
        c.what, refs.snapping
    );
    // The pixels by error away from the discontinuities (the per-pixel measure of `measure`
    // on a one-pixel image is not exposed; rank by the raw error against the bias-0 image and
    // report both).
    let mut ranked: Vec<(u8, (usize, usize))> = Vec::new();
    for y in 0..img.height {
        for x in 0..img.width {
            let i = y * img.width + x;
            if img.depth[i] == u16::MAX {
                continue;
            }
            if let Some(f) = refs.images[0].visible(x, y) {
                let r = microshade_ref::to_u8(f.color);
                let d = (0..3)
                    .map(|k| img.rgb[i][k].abs_diff(r[k]))
                    .max()
                    .unwrap_or(0);
                if d > 1 {
                    ranked.push((d, (x, y)));
                }
            }
        }
    }
    ranked.sort_by_key(|r| std::cmp::Reverse(r.0));
    let mut at: Vec<(usize, usize)> = vec![e.worst_at];
    at.extend(ranked.iter().map(|r| r.1).filter(|p| *p != e.worst_at));
    at.truncate(top.max(1));

    let lighting = Lighting::<LIGHTS>::prepare(&sc.model, &sc.lights, &sc.material)
        .map_err(|e| format!("lighting: {e:?}"))?;
    let r = render::renderer(sc, &lighting, &m.config, SIZE, SIZE)?;
    let refs_tris: Vec<rr::RefTriangle> = kept
        .iter()
        .flat_map(|&k| polys[k].triangles.iter().copied())
        .collect();
    let mut lib_tris = Vec::new();
    r.capture(&sc.mesh.mesh(), |t| lib_tris.push(*t));

    for &(x, y) in &at {
        let i = y * img.width + x;
        let _ = writeln!(
            s,
            "\npixel ({x}, {y}): library {:?} depth {}",
            img.rgb[i], img.depth[i]
        );
        for (b, im) in refs.images.iter().enumerate() {
            for f in im.pixel(x, y) {
                let k = poly_of_tri[f.tri];
                let p = &polys[k];
                let _ = writeln!(
                    s,
                    "  ref[bias {}] tri {} (mesh {} , {} corners{}) z {:.6} colour {:?} {:?}",
                    ["0", "+", "-"][b],
                    f.tri,
                    p.source,
                    p.snapped.len(),
                    if p.back_facing { ", back" } else { "" },
                    f.z,
                    microshade_ref::to_u8(f.color),
                    f.color.map(|c| (c * 255.0 * 100.0).round() / 100.0),
                );
            }
        }
        // The visible reference triangle's corners lit by both (Gouraud's inputs): the
        // reference at each bias, the library's lighting at the same eye point and normal.
        if let Some(f) = refs.images[0].visible(x, y) {
            let (model, lights, material) = &refs.lighting;
            let t = &refs_tris[f.tri];
            let corners: Vec<(microshade_ref::Vec3, microshade_ref::Vec3)> = match t.gouraud {
                Some(g) => (0..3)
                    .map(|k| {
                        let mix = |sel: fn(
                            &(microshade_ref::Vec3, microshade_ref::Vec3),
                        ) -> microshade_ref::Vec3| {
                            let mut o = [0.0; 3];
                            for (c, w) in g.corners.iter().zip(g.weights[k]) {
                                for (oi, v) in o.iter_mut().zip(sel(c)) {
                                    *oi += v * w;
                                }
                            }
                            o
                        };
                        (mix(|c| c.0), mix(|c| c.1))
                    })
                    .collect(),
                None => t.v.iter().map(|v| (v.eye, v.normal)).collect(),
            };
            for (k, (eye, n)) in corners.iter().enumerate() {
                let lit = |b: f64| {
                    microshade_ref::shade(model, lights, material, *eye, *n, t.back_facing, b)
                        .map(|c| (c.clamp(0.0, 1.0) * 25500.0).round() / 100.0)
                };
                let v = |a: [f64; 3]| {
                    microshade::math::Vec3::from_f32(a[0] as f32, a[1] as f32, a[2] as f32)
                        .unwrap_or(microshade::math::Vec3::ZERO)
                };
                let facing = if t.back_facing {
                    microshade::light::Facing::Back
                } else {
                    microshade::light::Facing::Front
                };
                let lib = lighting.shade(v(*eye), v(*n), facing).to_f32();
                let _ = writeln!(
                    s,
                    "  corner {k} of ref tri {}: ref {:?} / + {:?} / - {:?}; library {:?}",
                    f.tri,
                    lit(0.0),
                    lit(worst::GATE_BIAS),
                    lit(-worst::GATE_BIAS),
                    lib.map(|c| (f64::from(c) * 25500.0).round() / 100.0)
                );
            }
        }
        for f in captured.pixel(x, y) {
            let _ = writeln!(
                s,
                "  captured-ref z {:.6} colour {:?}",
                f.z,
                microshade_ref::to_u8(f.color)
            );
        }
        let _ = writeln!(s, "  near edges of polygons {:?}", refs.near[i]);
        let s16 = 1i64 << DEFAULT_SUBPIXEL_BITS;
        for t in &lib_tris {
            let v = t.corners.map(|c| (i64::from(c.x), i64::from(c.y)));
            if rr::covers(&v, x as i64, y as i64, s16) {
                let _ = writeln!(s, "  library tri from mesh {}: {:?}", t.source, t.corners);
            }
        }
        for (k, p) in polys.iter().enumerate() {
            let covering = p
                .triangles
                .iter()
                .any(|t| rr::covers(&t.v.map(|v| (v.sx, v.sy)), x as i64, y as i64, s16));
            if covering {
                let _ = writeln!(
                    s,
                    "  ref polygon {k} (mesh {}{}): ideal {:?} snapped {:?} weights {:?}",
                    p.source,
                    if p.culled { ", culled" } else { "" },
                    p.ideal,
                    p.snapped,
                    p.triangles
                        .iter()
                        .filter_map(|t| t.gouraud.map(|g| g.weights))
                        .collect::<Vec<_>>()
                );
            }
        }
    }
    Ok(s)
}
