//! Watertightness: triangles that share edges write every pixel of their union exactly once.
//!
//! A write-counting target without row memory records every pixel of every run (and every
//! write outside the target); the depth test is off so that every fragment reaches it. The
//! expected count per pixel is decided independently with the reference rule
//! (`microshade_ref::raster::covers`) on the triangles the rasterizer received
//! (`Renderer::capture`).

mod common;
mod support;

use common::Rng;
use embedded_graphics::pixelcolor::Rgb565;
use microshade::pipeline::{Cull, Renderer, Shading};
use microshade_ref::mesh::uv_sphere;
use support::{
    assert_counts_equal, captured, draw_counting, lit_lighting, pixel_renderer, reference_counts,
    sphere_camera, v3, white_lighting, Owned, S,
};

/// Draws `mesh`, checks that nothing is written outside and that the writes equal the
/// reference coverage of the captured triangles; returns the writes.
fn draw_and_compare(what: &str, r: &Renderer<'_>, owned: &Owned, w: u16, h: u16) -> Vec<u32> {
    let mesh = owned.mesh();
    let (target, stats) = draw_counting::<Rgb565>(r, &mesh, w, h);
    target.assert_nothing_outside(what);
    let tris = captured(r, &mesh);
    assert_eq!(
        stats.rasterized as usize,
        tris.len(),
        "{what}: captured and rasterized triangles differ"
    );
    let want = reference_counts(&tris, w, h, S);
    assert_counts_equal(what, &target.counts, &want, w);
    target.counts
}

/// A fan of `n` triangles around `hub` with the rim at radius `rad` (angles jittered).
fn fan(hub: [f32; 2], rad: f32, n: usize, rng: &mut Rng) -> Owned {
    let mut m = Owned::default();
    m.positions.push(v3(hub[0], hub[1], 0.0));
    for k in 0..n {
        let a = (k as f64 + rng.range(-0.3, 0.3)) * core::f64::consts::TAU / n as f64;
        let r = f64::from(rad) * rng.range(0.9, 1.0);
        m.positions.push(v3(
            hub[0] + (r * a.cos()) as f32,
            hub[1] + (r * a.sin()) as f32,
            0.0,
        ));
    }
    m.normals = vec![v3(0.0, 0.0, 1.0); m.positions.len()];
    for k in 0..n {
        m.triangles
            .push([0, 1 + k as u16, 1 + ((k + 1) % n) as u16]);
    }
    m
}

/// Whether the subpixel point `p` is strictly inside the convex polygon `poly` (either
/// winding): every cross product non-zero and of one sign.
fn strictly_inside(poly: &[(i64, i64)], p: (i64, i64)) -> bool {
    let mut sign = 0i64;
    for i in 0..poly.len() {
        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
        let c = (b.0 - a.0) * (p.1 - a.1) - (b.1 - a.1) * (p.0 - a.0);
        if c == 0 || (sign != 0 && c.signum() != sign) {
            return false;
        }
        sign = c.signum();
    }
    true
}

fn fan_check(what: &str, hub: [f32; 2], seed: u64) {
    const W: u16 = 32;
    let lighting = white_lighting();
    let r = pixel_renderer(&lighting, W, W);
    let mut rng = Rng(seed);
    let owned = fan(hub, 13.0, 12, &mut rng);
    let counts = draw_and_compare(what, &r, &owned, W, W);
    // Exactly once inside the union: no pixel twice, and every centre strictly inside the
    // snapped rim polygon (including centres on the spokes and at the hub) written.
    assert!(
        counts.iter().all(|&c| c <= 1),
        "{what}: a pixel written twice"
    );
    let rim: Vec<(i64, i64)> = captured(&r, &owned.mesh())
        .iter()
        .map(|t| (i64::from(t.corners[1].x), i64::from(t.corners[1].y)))
        .collect();
    // The captured triangles keep the mesh's corner order: corner 1 is rim vertex k.
    assert_eq!(rim.len(), 12);
    let mut inside = 0;
    for py in 0..i64::from(W) {
        for px in 0..i64::from(W) {
            let c = (S * px + S / 2, S * py + S / 2);
            if strictly_inside(&rim, c) {
                inside += 1;
                assert_eq!(
                    counts[(py * i64::from(W) + px) as usize],
                    1,
                    "{what}: pixel ({px}, {py}) inside the fan not written once"
                );
            }
        }
    }
    assert!(
        inside > 300,
        "{what}: the fan must cover a good area ({inside})"
    );
}

#[test]
fn fan_of_12_around_an_arbitrary_point_writes_each_pixel_once() {
    for (i, hub) in [[15.37, 16.71], [16.03, 15.98], [14.61, 17.29]]
        .into_iter()
        .enumerate()
    {
        fan_check(&format!("fan {i} around {hub:?}"), hub, 11 + i as u64);
    }
}

#[test]
fn fan_of_12_around_a_pixel_centre_writes_the_hub_once() {
    // The hub at the centre of pixel (16, 16): twelve triangles meet at it and exactly one
    // of them covers it.
    fan_check("fan around (16.5, 16.5)", [16.5, 16.5], 5);
    let lighting = white_lighting();
    let r = pixel_renderer(&lighting, 32, 32);
    let owned = fan([16.5, 16.5], 13.0, 12, &mut Rng(5));
    let (t, _) = draw_counting::<Rgb565>(&r, &owned.mesh(), 32, 32);
    assert_eq!(t.at(16, 16), 1);
}

/// An `n × n` grid of vertices over `[lo, hi]²`: interior vertices jittered in both
/// directions, border vertices only along the border (so the union stays the square), each
/// quad split along a random diagonal, with random triangle windings.
fn jittered_grid(n: usize, lo: f32, hi: f32, rng: &mut Rng) -> Owned {
    let step = (hi - lo) / (n - 1) as f32;
    // Up to 0.2 step per axis keeps every quad convex: a vertex moves at most 0.28 step, and
    // folding a quad needs a corner and the diagonal between its neighbours (0.71 step apart)
    // to meet. So the triangles never overlap.
    let j = f64::from(step) * 0.2;
    let mut m = Owned::default();
    for iy in 0..n {
        for ix in 0..n {
            let border_x = ix == 0 || ix == n - 1;
            let border_y = iy == 0 || iy == n - 1;
            let dx = if border_x {
                0.0
            } else {
                rng.range(-j, j) as f32
            };
            let dy = if border_y {
                0.0
            } else {
                rng.range(-j, j) as f32
            };
            m.positions.push(v3(
                lo + ix as f32 * step + dx,
                lo + iy as f32 * step + dy,
                0.0,
            ));
        }
    }
    m.normals = vec![v3(0.0, 0.0, 1.0); m.positions.len()];
    let id = |ix: usize, iy: usize| (iy * n + ix) as u16;
    for iy in 0..n - 1 {
        for ix in 0..n - 1 {
            let (a, b, c, d) = (
                id(ix, iy),
                id(ix + 1, iy),
                id(ix + 1, iy + 1),
                id(ix, iy + 1),
            );
            let (t1, t2) = if rng.chance(0.5) {
                ([a, b, c], [a, c, d])
            } else {
                ([a, b, d], [b, c, d])
            };
            for t in [t1, t2] {
                m.triangles.push(if rng.chance(0.5) {
                    t
                } else {
                    [t[0], t[2], t[1]]
                });
            }
        }
    }
    m
}

#[test]
fn jittered_grid_with_random_diagonals_writes_each_pixel_once() {
    // Border on whole pixel coordinates 4 and 60: the union is exactly pixels 4..60 in x and
    // y (no centre lies on the border).
    const W: u16 = 64;
    let lighting = white_lighting();
    let r = pixel_renderer(&lighting, W, W);
    for seed in 0..20 {
        let owned = jittered_grid(8, 4.0, 60.0, &mut Rng(1000 + seed));
        let what = format!("grid seed {seed}");
        let counts = draw_and_compare(&what, &r, &owned, W, W);
        for py in 0..W {
            for px in 0..W {
                let want = u32::from((4..60).contains(&px) && (4..60).contains(&py));
                assert_eq!(
                    counts[usize::from(py) * usize::from(W) + usize::from(px)],
                    want,
                    "{what}: pixel ({px}, {py})"
                );
            }
        }
    }
}

#[test]
fn jittered_grid_overhanging_the_screen_writes_every_pixel_once() {
    // The grid spans [-9.3, 73.1]² around a 64 × 64 window: every pixel exactly once, and
    // nothing outside the target.
    const W: u16 = 64;
    let lighting = white_lighting();
    let r = pixel_renderer(&lighting, W, W);
    for seed in 0..10 {
        let owned = jittered_grid(8, -9.3, 73.1, &mut Rng(2000 + seed));
        let what = format!("overhanging grid seed {seed}");
        let counts = draw_and_compare(&what, &r, &owned, W, W);
        assert!(
            counts.iter().all(|&c| c == 1),
            "{what}: not every pixel once"
        );
    }
}

/// The sphere under a perspective camera; writes per pixel with the given culling.
fn sphere(cull: Cull, shading: Shading, spin: f32) -> Vec<u32> {
    const W: u16 = 64;
    let lighting = lit_lighting();
    let mut r = Renderer::new(&lighting, W, W).expect("renderer");
    sphere_camera(&mut r, spin);
    r.cull = cull;
    r.shading = shading;
    r.depth_test = false;
    let owned = Owned::from_ref(&uv_sphere(24, 12));
    let what = format!("sphere {cull:?} {shading:?} spin {spin}");
    draw_and_compare(&what, &r, &owned, W, W)
}

#[test]
fn closed_sphere_back_culled_writes_each_silhouette_pixel_once() {
    for spin in [0.0, 17.0, 131.0] {
        for shading in [Shading::Flat, Shading::Gouraud] {
            let counts = sphere(Cull::Back, shading, spin);
            assert!(
                counts.iter().all(|&c| c <= 1),
                "spin {spin} {shading:?}: a pixel written twice"
            );
            let n = counts.iter().filter(|&&c| c == 1).count();
            assert!(n > 1500, "spin {spin}: the sphere must fill the view ({n})");
        }
    }
}

#[test]
fn closed_sphere_unculled_writes_each_silhouette_pixel_twice() {
    for spin in [0.0, 17.0, 131.0] {
        let back = sphere(Cull::Back, Shading::Flat, spin);
        let none = sphere(Cull::None, Shading::Flat, spin);
        let front = sphere(Cull::Front, Shading::Flat, spin);
        for (i, ((&b, &n), &f)) in back.iter().zip(&none).zip(&front).enumerate() {
            let at = (i % 64, i / 64);
            assert_eq!(
                n,
                2 * b,
                "spin {spin}: pixel {at:?} unculled {n}, front faces {b}"
            );
            assert_eq!(
                f, b,
                "spin {spin}: pixel {at:?} back faces {f}, front faces {b}"
            );
        }
    }
}
