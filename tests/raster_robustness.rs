//! Robustness of the whole pipeline (run in debug, with overflow checks): triangles far off
//! screen, enormous, degenerate, sub-pixel, crossing the near plane, behind the eye, and at the
//! extremes of the coordinate range. For each: no panic, no write outside the target, and the
//! pixels written are exactly the reference coverage of the captured (clipped, snapped)
//! triangles.

mod common;
mod support;

use common::Rng;
use core::ops::Range;
use embedded_graphics::pixelcolor::Rgb565;
use microshade::light::Lighting;
use microshade::pipeline::{CachedVertex, Cull, DrawStats, PhongEval, Renderer, Shading};
use microshade::target::DepthBuffer;
use microshade::transform::Mat4;
use support::{
    assert_counts_equal, captured, directional_lighting, pixel_renderer, reference_counts, v3,
    white_lighting, Counting, Owned, S,
};

const W: u16 = 64;
const H: u16 = 64;

type Tri = [[f32; 3]; 3];

/// Draws `owned` into a counting target holding rows `rows` of the `W × H` image, checks that
/// nothing was written outside it and that the writes equal the reference coverage of the
/// captured triangles there. Returns the writes (rows `rows`) and the stats.
///
/// With the depth test on, fragments at the far value (depth 1, e.g. where the far plane cut
/// the triangle) are rightly not written, so there the writes need only be a subset of the
/// coverage, each pixel at most once.
fn check_rows(
    r: &Renderer<'_>,
    owned: &Owned,
    rows: Range<u16>,
    what: &str,
) -> (Vec<u32>, DrawStats) {
    let mesh = owned.mesh();
    let mut target = Counting::<Rgb565>::new(W, rows.clone());
    let n = usize::from(W) * usize::from(rows.end - rows.start);
    let mut zs = vec![0u16; n];
    let mut depth = DepthBuffer::new(&mut zs, W, rows.clone()).expect("depth");
    depth.clear();
    let mut cache = vec![CachedVertex::default(); mesh.positions().len()];
    let stats = r
        .draw_mesh(&mesh, &mut cache, &mut target, &mut depth)
        .expect("draw");
    target.assert_nothing_outside(what);
    let tris = captured(r, &mesh);
    assert_eq!(
        stats.rasterized as usize,
        tris.len(),
        "{what}: rasterized and captured pieces differ ({stats:?})"
    );
    let full = reference_counts(&tris, W, H, S);
    let lo = usize::from(rows.start) * usize::from(W);
    let want = &full[lo..lo + n];
    if r.depth_test {
        let extra: Vec<usize> = (0..n).filter(|&i| target.counts[i] > want[i]).collect();
        assert!(
            extra.is_empty(),
            "{what}: {} pixels written beyond the coverage, first at {:?}",
            extra.len(),
            extra
                .first()
                .map(|&i| (i % usize::from(W), i / usize::from(W)))
        );
    } else {
        assert_counts_equal(what, &target.counts, want, W);
    }
    (target.counts, stats)
}

fn check(r: &Renderer<'_>, owned: &Owned, what: &str) -> (Vec<u32>, DrawStats) {
    check_rows(r, owned, 0..H, what)
}

/// Checks each triangle alone, in every shading mode, with and without the depth test, on
/// the full target and on a band of rows 20..36. Corners are in eye space for the renderer's
/// model-view (corners beyond the mesh limit of ±16384 are reached through a scale by 2).
fn check_all(r: &mut Renderer<'_>, tris: &[Tri], what: &str) -> Vec<(Vec<u32>, DrawStats)> {
    let mut out = Vec::new();
    let base = *r.modelview();
    for (i, t) in tris.iter().enumerate() {
        let (owned, scale) = Owned::eye_triangles(&[*t]);
        r.set_modelview(base.mul(&scale));
        for shading in [Shading::Flat, Shading::Gouraud, Shading::Phong] {
            r.shading = shading;
            for depth_test in [false, true] {
                r.depth_test = depth_test;
                let what = format!("{what} #{i} {t:?} {shading:?} depth {depth_test}");
                let full = check(r, &owned, &what);
                check_rows(r, &owned, 20..36, &format!("{what} band 20..36"));
                if shading == Shading::Flat && !depth_test {
                    out.push(full);
                }
            }
        }
    }
    r.set_modelview(base);
    r.shading = Shading::Flat;
    r.depth_test = false;
    out
}

fn ortho(lighting: &Lighting) -> Renderer<'_> {
    pixel_renderer(lighting, W, H)
}

fn perspective(lighting: &Lighting) -> Renderer<'_> {
    let mut r = pixel_renderer(lighting, W, H);
    r.projection = Mat4::perspective(90.0, 1.0, 1.0, 100.0);
    r
}

fn written(counts: &[u32]) -> u32 {
    counts.iter().sum()
}

#[test]
fn far_off_screen_triangles_draw_nothing() {
    let lighting = white_lighting();
    let tris: [Tri; 6] = [
        [
            [1e4, 1e4, 0.0],
            [1e4 + 5.0, 1e4, 0.0],
            [1e4, 1e4 + 5.0, 0.0],
        ],
        [
            [-1e4, -1e4, 0.0],
            [-1e4 + 5.0, -1e4, 0.0],
            [-1e4, -1e4 + 5.0, 0.0],
        ],
        [
            [-1e4, 30.0, 0.0],
            [-1e4 + 900.0, 10.0, 0.0],
            [-1e4, 50.0, 0.0],
        ],
        [[30.0, 1e4, 0.0], [10.0, 1e4, 0.0], [20.0, 2e4, 0.0]],
        // Beside the screen but spanning its height: rejected as off-screen.
        [
            [1e4, -1e4, 0.0],
            [1e4 + 1.0, 1e4, 0.0],
            [1e4 + 2.0, 0.0, 0.0],
        ],
        [[-20.0, -1e4, 0.0], [-10.0, 1e4, 0.0], [-1e4, 0.0, 0.0]],
    ];
    for (counts, stats) in check_all(&mut ortho(&lighting), &tris, "ortho off-screen") {
        assert_eq!(written(&counts), 0, "{stats:?}");
    }
    let far: [Tri; 3] = [
        [[1e4, 0.0, -5.0], [1e4, 5.0, -5.0], [1e4 + 5.0, 0.0, -5.0]],
        [[0.0, -1e4, -3.0], [5.0, -1e4, -3.0], [0.0, -1e4, -8.0]],
        [
            [-1e4, 1e4, -50.0],
            [-1e4, 1e4 + 1.0, -50.0],
            [-1e4 + 1.0, 1e4, -50.0],
        ],
    ];
    for (counts, stats) in check_all(&mut perspective(&lighting), &far, "perspective off-screen") {
        assert_eq!(written(&counts), 0, "{stats:?}");
    }
}

#[test]
fn enormous_triangles_cover_the_screen_once() {
    let lighting = white_lighting();
    let tris: [Tri; 4] = [
        [
            [-30000.0, -30000.0, 0.0],
            [30000.0, -30000.0, 0.0],
            [0.0, 30000.0, 0.0],
        ],
        [
            [-32767.0, 32767.0, 0.0],
            [-32767.0, -32767.0, 0.0],
            [32767.0, 0.0, 0.0],
        ],
        [
            [30000.0, 30000.0, 0.0],
            [-30000.0, 30000.0, 0.0],
            [30.5, -30000.0, 0.0],
        ],
        // One corner on screen, two very far.
        [
            [32.3, 31.7, 0.0],
            [-30000.0, 29000.0, 0.0],
            [29000.0, 30000.0, 0.0],
        ],
    ];
    let res = check_all(&mut ortho(&lighting), &tris, "ortho enormous");
    for (counts, _) in &res[..3] {
        assert!(counts.iter().all(|&c| c == 1), "not every pixel once");
    }
    assert!(written(&res[3].0) > 500);

    // Under a perspective camera, at moderate depth.
    let tris: [Tri; 2] = [
        [
            [-30000.0, -30000.0, -5.0],
            [30000.0, -30000.0, -5.0],
            [0.0, 30000.0, -5.0],
        ],
        [
            [-30000.0, -30000.0, -30.0],
            [30000.0, 0.0, -2.0],
            [0.0, 30000.0, -60.0],
        ],
    ];
    for (counts, _) in check_all(&mut perspective(&lighting), &tris, "perspective enormous") {
        assert!(counts.iter().all(|&c| c == 1), "not every pixel once");
    }
}

#[test]
fn degenerate_triangles_draw_nothing() {
    let lighting = white_lighting();
    let tris: [Tri; 6] = [
        // All three corners equal.
        [[10.0, 10.0, 0.0]; 3],
        // Two corners equal.
        [[10.0, 10.0, 0.0], [10.0, 10.0, 0.0], [40.0, 20.0, 0.0]],
        // Collinear, on a diagonal through pixel centres.
        [[1.5, 1.5, 0.0], [30.5, 30.5, 0.0], [60.5, 60.5, 0.0]],
        // Collinear, horizontal and vertical, through centres.
        [[0.5, 7.5, 0.0], [63.5, 7.5, 0.0], [20.5, 7.5, 0.0]],
        [[9.5, 0.0, 0.0], [9.5, 64.0, 0.0], [9.5, 30.0, 0.0]],
        // Collinear and enormous.
        [
            [-30000.0, -30000.0, 0.0],
            [30000.0, 30000.0, 0.0],
            [0.0, 0.0, 0.0],
        ],
    ];
    let mut r = ortho(&lighting);
    for cull in [Cull::None, Cull::Back, Cull::Front] {
        r.cull = cull;
        for (counts, stats) in check_all(&mut r, &tris, &format!("degenerate {cull:?}")) {
            assert_eq!(written(&counts), 0, "{stats:?}");
            assert_eq!(stats.rasterized, 0, "{stats:?}");
        }
    }
    // Degenerate in eye space, seen edge-on by a perspective camera.
    let edge_on: [Tri; 3] = [
        // A corner exactly at the eye: every point of the edges from it is on a ray through
        // the eye, so the visible part projects to a segment.
        [[-2.0, -1.0, -3.0], [2.0, -1.0, -3.0], [0.0, 0.0, 0.0]],
        [[0.0, -1.0, -3.0], [0.0, 1.0, -3.0], [0.0, 0.0, -6.0]],
        [[-1.0, 0.0, -3.0], [1.0, 0.0, -3.0], [0.0, 0.0, -9.0]],
    ];
    for (counts, _) in check_all(&mut perspective(&lighting), &edge_on, "edge-on") {
        assert_eq!(written(&counts), 0);
    }
}

#[test]
fn sub_pixel_triangles_draw_at_most_their_centre() {
    let lighting = white_lighting();
    let tris: [Tri; 5] = [
        [[10.1, 10.1, 0.0], [10.3, 10.1, 0.0], [10.1, 10.3, 0.0]],
        [[10.4, 10.4, 0.0], [10.6, 10.45, 0.0], [10.45, 10.6, 0.0]],
        // Smaller than a subpixel: snaps to a point.
        [
            [20.501, 20.5, 0.0],
            [20.502, 20.5, 0.0],
            [20.501, 20.502, 0.0],
        ],
        // One subpixel on each side.
        [
            [30.5, 30.4375, 0.0],
            [30.5625, 30.5625, 0.0],
            [30.4375, 30.5625, 0.0],
        ],
        // Over the screen's corner, around the centre of pixel (0, 0) only (x + y < 1.1).
        [[-0.3, -0.3, 0.0], [1.3, -0.2, 0.0], [-0.2, 1.3, 0.0]],
    ];
    let res = check_all(&mut ortho(&lighting), &tris, "sub-pixel");
    for (counts, _) in &res {
        assert!(written(counts) <= 1);
    }
    assert_eq!(written(&res[0].0), 0);
    assert_eq!(written(&res[1].0), 1);
    assert_eq!(written(&res[2].0), 0);
    assert_eq!(written(&res[3].0), 1);
    assert_eq!(written(&res[4].0), 1);
}

/// The window coordinates of eye-space point `p` under `perspective(90°, 1, near, far)`.
fn project90(p: [f64; 3]) -> [f64; 2] {
    let (w, h) = (f64::from(W), f64::from(H));
    let xn = p[0] / -p[2];
    let yn = p[1] / -p[2];
    [(xn + 1.0) * w / 2.0, (1.0 - yn) * h / 2.0]
}

/// The part of an eye-space triangle with `z ≤ −near`, projected to window coordinates (f64).
fn near_clipped_window_polygon(t: Tri, near: f64) -> Vec<[f64; 2]> {
    let p: Vec<[f64; 3]> = t.iter().map(|v| v.map(f64::from)).collect();
    let d = |v: &[f64; 3]| -v[2] - near; // ≥ 0 inside
    let mut out = Vec::new();
    for i in 0..3 {
        let (a, b) = (p[i], p[(i + 1) % 3]);
        let (da, db) = (d(&a), d(&b));
        if da >= 0.0 {
            out.push(a);
        }
        if (da >= 0.0) != (db >= 0.0) {
            let s = da / (da - db);
            out.push([0, 1, 2].map(|k| a[k] + s * (b[k] - a[k])));
        }
    }
    out.iter().map(|&v| project90(v)).collect()
}

/// Signed distance (pixels) of `q` inside the convex polygon `poly`: positive inside.
fn inside_distance(poly: &[[f64; 2]], q: [f64; 2]) -> f64 {
    let mut area = 0.0;
    for i in 0..poly.len() {
        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
        area += a[0] * b[1] - b[0] * a[1];
    }
    let sign = area.signum();
    let mut best = f64::INFINITY;
    for i in 0..poly.len() {
        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
        let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
        let len = (ex * ex + ey * ey).sqrt();
        let c = (ex * (q[1] - a[1]) - ey * (q[0] - a[0])) / len;
        best = best.min(sign * c);
    }
    best
}

#[test]
fn triangles_crossing_the_near_plane_draw_their_visible_part() {
    let lighting = white_lighting();
    let tris: [Tri; 5] = [
        // One corner behind the eye.
        [[-2.0, -1.5, -3.0], [2.0, -1.5, -3.0], [0.0, 2.0, 2.0]],
        // Two corners behind the eye.
        [[-1.0, -1.0, -4.0], [3.0, 0.0, 5.0], [-3.0, 2.0, 5.0]],
        // One corner between the eye and the near plane.
        [[-2.0, 1.0, -5.0], [1.5, 1.5, -5.0], [0.3, -0.5, -0.5]],
        // One corner on the eye plane z = 0 (clip w = 0), beside the eye.
        [[-2.0, -1.0, -3.0], [2.0, -1.0, -3.0], [0.0, 0.5, 0.0]],
        // A floor plane reaching from far away to behind the viewer.
        [[-20.0, -1.0, -60.0], [20.0, -1.0, -60.0], [0.0, -1.0, 30.0]],
    ];
    let mut r = perspective(&lighting);
    let res = check_all(&mut r, &tris, "near plane");
    for (i, ((counts, stats), t)) in res.iter().zip(tris).enumerate() {
        assert!(stats.clipped == 1, "#{i}: {stats:?}");
        let poly = near_clipped_window_polygon(t, 1.0);
        let mut inside = 0;
        for py in 0..H {
            for px in 0..W {
                let c = [f64::from(px) + 0.5, f64::from(py) + 0.5];
                let d = inside_distance(&poly, c);
                let n = counts[usize::from(py) * usize::from(W) + usize::from(px)];
                if d > 0.5 {
                    inside += 1;
                    assert_eq!(n, 1, "#{i}: pixel ({px}, {py}) {d:.2} px inside not drawn");
                } else if d < -0.5 {
                    assert_eq!(n, 0, "#{i}: pixel ({px}, {py}) {:.2} px outside drawn", -d);
                }
            }
        }
        println!("near plane #{i}: {inside} pixels surely inside");
        assert!(inside > 50, "#{i}: the visible part is larger ({inside})");
    }
}

#[test]
fn triangles_behind_the_eye_or_before_the_near_plane_draw_nothing() {
    let lighting = white_lighting();
    let tris: [Tri; 4] = [
        [[-2.0, -1.0, 3.0], [2.0, -1.0, 3.0], [0.0, 2.0, 3.0]],
        [
            [-30000.0, -30000.0, 1.0],
            [30000.0, -30000.0, 30000.0],
            [0.0, 30000.0, 2.0],
        ],
        // Between the eye and the near plane (z in (−1, 0)).
        [[-0.5, -0.5, -0.5], [0.5, -0.5, -0.9], [0.0, 0.5, -0.1]],
        // Touching the eye from behind.
        [[0.0, 0.0, 0.0], [1.0, 0.0, 5.0], [0.0, 1.0, 5.0]],
    ];
    let mut r = perspective(&lighting);
    for cull in [Cull::None, Cull::Back] {
        r.cull = cull;
        for (counts, stats) in check_all(&mut r, &tris, "behind") {
            assert_eq!(written(&counts), 0, "{stats:?}");
            assert_eq!(stats.rasterized, 0, "{stats:?}");
        }
    }
}

#[test]
fn beyond_the_depth_range_orthographic() {
    // Orthographic depth range is z in [−1, 1]: a triangle crossing it is clipped, one
    // beyond it draws nothing.
    let lighting = white_lighting();
    let tris: [Tri; 3] = [
        [[5.0, 5.0, -3.0], [60.0, 5.0, 3.0], [5.0, 60.0, 0.0]],
        [[5.0, 5.0, 2.0], [60.0, 5.0, 3.0], [5.0, 60.0, 30000.0]],
        [[5.0, 5.0, -2.0], [60.0, 5.0, -3.0], [5.0, 60.0, -30000.0]],
    ];
    let res = check_all(&mut ortho(&lighting), &tris, "depth range");
    assert!(written(&res[0].0) > 100);
    assert_eq!(written(&res[1].0), 0);
    assert_eq!(written(&res[2].0), 0);
}

#[test]
fn extreme_coordinates_and_saturating_transforms() {
    let lighting = white_lighting();
    let tris: [Tri; 5] = [
        // Huge and very close to the eye: enormous clip coordinates.
        [
            [30000.0, 30000.0, -1.001],
            [-30000.0, 30000.0, -1.001],
            [0.0, -30000.0, -1.001],
        ],
        [
            [32767.0, -32767.0, -32767.0],
            [-32767.0, -32767.0, -1.5],
            [0.0, 32767.0, -2.0],
        ],
        // Small but at the far plane.
        [
            [-60.0, -60.0, -99.9],
            [60.0, -60.0, -99.9],
            [0.0, 60.0, -99.9],
        ],
        // Crossing the far plane.
        [
            [-60.0, -60.0, -50.0],
            [60.0, -60.0, -50.0],
            [0.0, 60.0, -30000.0],
        ],
        // A thin sliver spanning the whole range.
        [
            [-32767.0, -32767.0, -5.0],
            [32767.0, 32767.0, -5.0],
            [32767.0, 32766.0, -5.0],
        ],
    ];
    let mut r = perspective(&lighting);
    check_all(&mut r, &tris, "extreme");
    // A near plane very close to the eye, a far plane very far.
    r.projection = Mat4::perspective(120.0, 1.0, 0.001, 30000.0);
    check_all(&mut r, &tris, "extreme, wide depth range");
    // A model-view that saturates eye coordinates.
    let ones: [Tri; 2] = [
        [[-2.0, -2.0, -1.0], [2.0, -2.0, -1.0], [0.0, 2.0, -1.0]],
        [[-2.0, -2.0, -1.0], [2.0, -2.0, -3.0], [0.0, 2.0, 1.0]],
    ];
    r.set_modelview(Mat4::scale(v3(30000.0, 30000.0, 20.0)));
    check_all(&mut r, &ones, "saturating model-view");
    r.set_modelview(
        Mat4::translate(v3(32000.0, -32000.0, -3.0)).mul(&Mat4::scale(v3(1000.0, 1000.0, 1.0))),
    );
    check_all(&mut r, &ones, "saturating translation");
}

#[test]
fn mesh_coordinates_beyond_the_limit_are_rejected_not_drawn() {
    // Meshes hold coordinates within ±16384; beyond that `Mesh::new` returns an error (and
    // does not panic). Eye-space coordinates up to ±32767 are reached through the model-view
    // in the tests above.
    use microshade::geometry::{Mesh, MeshError};
    for c in [16384.5f32, -20000.0, 32767.0] {
        let p = [v3(0.0, 0.0, 0.0), v3(c, 0.0, 0.0), v3(0.0, 1.0, 0.0)];
        let n = [v3(0.0, 0.0, 1.0); 3];
        let m = Mesh::new(&p, &n, &[[0, 1, 2]]);
        assert_eq!(
            m.err(),
            Some(MeshError::CoordinateOutOfRange { vertex: 1 }),
            "{c}"
        );
    }
    let p = [v3(16384.0, -16384.0, 16384.0); 3];
    let n = [v3(0.0, 0.0, 1.0); 3];
    assert!(Mesh::new(&p, &n, &[[0, 1, 2]]).is_ok());
}

/// A coordinate from a heavy-tailed mixture: exact zero, tiny, small, screen-sized, large and
/// at the limit of the range.
fn wild(rng: &mut Rng) -> f32 {
    let v = match rng.below(7) {
        0 => 0.0,
        1 => rng.range(-0.01, 0.01),
        2 => rng.range(-2.0, 2.0),
        3 => rng.range(-80.0, 80.0),
        4 => rng.range(-1e4, 1e4),
        5 => rng.range(-32767.0, 32767.0),
        _ => {
            if rng.chance(0.5) {
                32767.0
            } else {
                -32767.0
            }
        }
    };
    v as f32
}

#[test]
fn random_wild_triangles() {
    let lighting = white_lighting();
    // Phong with its quadratic path (unchecked, so that it draws whatever it can fit).
    let directional = directional_lighting();
    let mut rng = Rng(0xbad_c0de);
    let projections = [
        Mat4::ortho(0.0, f32::from(W), f32::from(H), 0.0, -1.0, 1.0),
        Mat4::ortho(-100.0, 100.0, -100.0, 100.0, -1000.0, 1000.0),
        Mat4::perspective(90.0, 1.0, 1.0, 100.0),
        Mat4::perspective(30.0, 1.5, 0.01, 20000.0),
    ];
    let (mut drew, mut clipped, mut quadratic) = (0, 0, 0);
    for i in 0..3000 {
        let mode = (i / 3) % 4;
        let mut r = pixel_renderer(if mode == 3 { &directional } else { &lighting }, W, H);
        r.projection = projections[i % projections.len()];
        r.cull = [Cull::None, Cull::Back, Cull::Front][i % 3];
        r.shading = [
            Shading::Flat,
            Shading::Gouraud,
            Shading::Phong,
            Shading::Phong,
        ][mode];
        if mode == 3 {
            r.phong = PhongEval::Quadratic { tolerance: u8::MAX };
        }
        r.depth_test = i % 2 == 0;
        let mut p = || [wild(&mut rng), wild(&mut rng), wild(&mut rng)];
        let mut t = [p(), p(), p()];
        if rng.chance(0.2) {
            // Collinear or coincident corners.
            t[2] = if rng.chance(0.5) {
                t[0]
            } else {
                [2.0 * t[1][0] - t[0][0], 2.0 * t[1][1] - t[0][1], t[1][2]]
                    .map(|v| v.clamp(-32767.0, 32767.0))
            };
        }
        let (owned, mv) = Owned::eye_triangles(&[t]);
        r.set_modelview(mv);
        let what = format!("#{i} {t:?} {:?} {:?} {:?}", r.cull, r.shading, r.phong);
        let (counts, stats) = check(&r, &owned, &what);
        check_rows(&r, &owned, 17..30, &format!("{what} band 17..30"));
        drew += u32::from(written(&counts) > 0);
        clipped += u32::from(stats.clipped > 0);
        quadratic += stats.quadratic;
    }
    println!("{drew} of 3000 drew pixels, {clipped} were clipped, {quadratic} quadratic Phong");
    assert!(quadratic > 50, "quadratic Phong drew {quadratic} pieces");
    assert!(
        drew > 300 && clipped > 1000,
        "drew {drew}, clipped {clipped}"
    );
}

/// The reference depth (`Σ λi·zi`, in units of the 16-bit buffer) at the centre of pixel
/// `(px, py)` if one of `tris` covers it.
fn reference_depth(
    tris: &[microshade::pipeline::CapturedTriangle],
    px: i64,
    py: i64,
) -> Option<f64> {
    for t in tris {
        let v = support::corners(t);
        if !microshade_ref::raster::covers(&v, px, py, S) {
            continue;
        }
        let c = (S * px + S / 2, S * py + S / 2);
        let e = |a: (i64, i64), b: (i64, i64)| {
            ((b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0)) as f64
        };
        let area = microshade_ref::raster::signed_area(&v) as f64;
        let l = [
            e(v[1], v[2]) / area,
            e(v[2], v[0]) / area,
            e(v[0], v[1]) / area,
        ];
        let z: f64 = (0..3).map(|k| l[k] * f64::from(t.corners[k].z)).sum();
        return Some(z / 64.0);
    }
    None
}

#[test]
fn edge_on_sliver_keeps_its_depth() {
    // A triangle seen almost edge-on: 1/8 pixel wide (two subpixels) at the top, 55 pixels
    // tall, its depth varying by `±dz` (NDC) across its width and 0 along its axis. The
    // covered centres (column 20) all have the reference depth Σλ·z ≈ 0.5, so the stored
    // depth must be near 32767, and behind a nearer square (depth 0.25) the sliver must stay
    // hidden. (The depth gradient across x is up to ~8 depth ranges per pixel: a steep plane
    // equation, not a degenerate one.)
    let lighting = white_lighting();
    let mut r = pixel_renderer(&lighting, W, H);
    r.depth_test = true;
    for dz in [0.2f32, 0.5, 0.95] {
        let sliver: Tri = [[20.45, 5.0, dz], [20.55, 5.0, -dz], [20.5, 60.0, 0.0]];
        let owned = Owned::triangles(&[sliver]);
        let mesh = owned.mesh();
        let tris = captured(&r, &mesh);
        let mut target = Counting::<Rgb565>::new(W, 0..H);
        let mut zs = support::depth_storage(W, H);
        let mut depth = DepthBuffer::new(&mut zs, W, 0..H).expect("depth");
        depth.clear();
        let mut cache = vec![CachedVertex::default(); 3];
        r.draw_mesh(&mesh, &mut cache, &mut target, &mut depth)
            .expect("draw");
        assert_eq!(target.total(), 55, "dz {dz}: the sliver covers 55 centres");
        for py in 0..H {
            if target.at(20, py) == 0 {
                continue;
            }
            let want = reference_depth(&tris, 20, i64::from(py)).expect("covered");
            let got = f64::from(depth.get(20, py).expect("in the buffer"));
            assert!(
                (got - want).abs() <= 8.0,
                "dz {dz}: pixel (20, {py}) stored depth {got}, reference {want:.1} (corners {:?})",
                tris[0].corners.map(|c| (c.x, c.y, c.z))
            );
        }
        // Behind a nearer square (eye z = 0.5: depth 0.25) drawn first, nothing shows.
        let near: [Tri; 2] = [
            [[10.0, 0.0, 0.5], [30.0, 0.0, 0.5], [30.0, 64.0, 0.5]],
            [[10.0, 0.0, 0.5], [30.0, 64.0, 0.5], [10.0, 64.0, 0.5]],
        ];
        let square = Owned::triangles(&near);
        depth.clear();
        let mut cache = vec![CachedVertex::default(); 6];
        r.draw_mesh(&square.mesh(), &mut cache, &mut target, &mut depth)
            .expect("draw");
        let before = target.total();
        let mut cache = vec![CachedVertex::default(); 3];
        r.draw_mesh(&mesh, &mut cache, &mut target, &mut depth)
            .expect("draw");
        assert_eq!(
            target.total(),
            before,
            "dz {dz}: the sliver at depth 0.5 was drawn over the square at depth 0.25"
        );
    }
}
