//! The worst-case suite's reference takes the library's rounding of a corner wherever the
//! 16.16 precision explains it ([`adopt_library_snapping`]).
//!
//! A corner whose ideal window position lies within a fraction of a subpixel of a rounding
//! tie may round either way in the library's fixed-point transform, and on a sliver triangle
//! (the teapot has many) a one-subpixel move of a corner changes the colour interpolated
//! across the sliver by tens of levels. Without this the suite measured the two roundings,
//! not the shading: cases #225 (Gouraud, 27 levels) and #481 (exact Phong, 61; 66
//! perspective-correct) at de1cd50, each on a corner 0.004 and 0.001 subpixel from a tie
//! that the library rounded the other way. Everything but the corners' snapped positions
//! (depth, `w`, attributes, clipping, the ideal edges the coverage comparison uses) stays the
//! reference's own, and every adopted corner is checked against the precision bound.

use microshade_ref::pipeline::{resnap, Polygon, View};
use microshade_scenes::Scene;

use crate::render::{self, Config, DEFAULT_SUBPIXEL_BITS, LIGHTS};
use crate::worst::SIZE;
use microshade::pipeline::Shading;

/// How far beyond half a subpixel the library's snapped corner may lie from the ideal one,
/// per axis, and still be a legitimate rounding, in units of one 2⁻¹⁶ step of the 16.16 eye
/// and clip coordinates carried through the projection ([`snap_unit`]).
///
/// A window coordinate is `(max(W, H)·S/2)·(x_c/w + 1)`; an error `δ` in the eye coordinates
/// moves `x_c` by about `|P₀₀|·δ` and `w` by `δ`, so `x_c/w` by `(|P₀₀| + |x_c/w|)·δ/w`.
/// With `δ = 2⁻¹⁶` that is one unit: 0.03 subpixel at `w` = 3 under a 25° field of view,
/// over a subpixel at the near plane's `w` = 0.1 and at clip points far beside the window.
/// The largest distance measured is in `docs/worst-cases.md`: 2.48 units on the 1 000 scenes,
/// with 4 of their 1.5 million corners beyond two units (kept as the reference's own; no
/// pixel of those scenes is then more than one level off in an exact mode).
pub const SNAP_UNITS: f64 = 2.0;

/// One [`SNAP_UNITS`] unit in subpixels for a corner at clip-space `w` whose ideal window
/// position (subpixels) is `ideal`, under `scene`'s projection.
pub fn snap_unit(scene: &Scene, w: f64, ideal: [f64; 2]) -> f64 {
    let p = &scene.projection.m;
    let scale = f64::from(p[0][0].unsigned_abs().max(p[1][1].unsigned_abs())) / 65536.0;
    let half = f64::from(SIZE) * f64::from(1u32 << DEFAULT_SUBPIXEL_BITS) / 2.0;
    let ndc = ideal.map(|v| (v / half - 1.0).abs());
    half * (scale + ndc[0].max(ndc[1])) / 65536.0 / w.max(1e-6)
}

/// A library corner: its weights of the mesh triangle's corners (of 1) and its subpixel
/// position.
type LibraryCorner = ([f64; 3], (i64, i64));

/// What [`adopt_library_snapping`] did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SnapStats {
    /// Corners matched with one of the library's.
    pub matched: u64,
    /// Corners the library snapped elsewhere than the reference, within the bound, and taken.
    pub adopted: u64,
    /// Corners the library snapped farther than the bound from the ideal (kept as the
    /// reference's, so that their pixels count against the library).
    pub beyond: u64,
    /// The largest distance of a matched library corner from the ideal beyond half a
    /// subpixel, in [`snap_unit`]s.
    pub max_units: f64,
}

impl SnapStats {
    /// Both tallies together.
    pub fn add(&mut self, o: &SnapStats) {
        self.matched += o.matched;
        self.adopted += o.adopted;
        self.beyond += o.beyond;
        self.max_units = self.max_units.max(o.max_units);
    }
}

/// `polys` with each corner snapped where the library snapped it, wherever that lies within
/// `½ + SNAP_UNITS` [`snap_unit`]s of the ideal corner on both axes, and the tallies.
///
/// The library's corners come from `Renderer::capture` (its triangles after clipping and
/// projection); a corner is matched to the reference's by the source triangle and the
/// weights of its corners (within 10⁻³, so that clip points match too).
pub fn adopt_library_snapping(
    scene: &Scene,
    view: &View,
    polys: Vec<Polygon>,
) -> (Vec<Polygon>, SnapStats) {
    let mut st = SnapStats::default();
    let Ok(lighting) = microshade::light::Lighting::<LIGHTS>::prepare(
        &scene.model,
        &scene.lights,
        &scene.material,
    ) else {
        return (polys, st);
    };
    let cfg = Config {
        subpixel_bits: view.subpixel_bits,
        ..Config::defaults(Shading::Gouraud)
    };
    let Ok(r) = render::renderer(scene, &lighting, &cfg, SIZE, SIZE) else {
        return (polys, st);
    };
    // Per mesh triangle, its library corners: weights (of 1) and subpixel position.
    let mut corners: Vec<Vec<LibraryCorner>> = vec![Vec::new(); scene.mesh.triangles.len()];
    r.capture(&scene.mesh.mesh(), |t| {
        if let Some(list) = corners.get_mut(t.source) {
            for c in &t.corners {
                list.push((
                    c.weights.map(|w| f64::from(w) / 65536.0),
                    (i64::from(c.x), i64::from(c.y)),
                ));
            }
        }
    });
    let out = polys
        .iter()
        .map(|p| {
            let lib = corners.get(p.source).map(Vec::as_slice).unwrap_or(&[]);
            resnap(view, p, |i| {
                let wr = p.weights[i];
                let (_, at) = lib
                    .iter()
                    .map(|(w, at)| {
                        let d = (0..3).map(|k| (w[k] - wr[k]).abs()).fold(0.0, f64::max);
                        (d, *at)
                    })
                    .filter(|(d, _)| *d <= 1e-3)
                    .min_by(|a, b| a.0.total_cmp(&b.0))?;
                let ideal = p.ideal[i];
                let w = p.corner(i).map_or(0.0, |v| 1.0 / v.inv_w);
                let unit = snap_unit(scene, w, ideal);
                let excess = [at.0 as f64 - ideal[0], at.1 as f64 - ideal[1]]
                    .map(|d| d.abs() - 0.5)
                    .iter()
                    .fold(0.0f64, |a, &b| a.max(b));
                st.matched += 1;
                st.max_units = st.max_units.max(excess / unit);
                if excess > SNAP_UNITS * unit {
                    st.beyond += 1;
                    None
                } else if at != p.snapped[i] {
                    st.adopted += 1;
                    Some(at)
                } else {
                    None
                }
            })
        })
        .collect();
    (out, st)
}
