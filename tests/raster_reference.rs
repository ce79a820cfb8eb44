//! Coverage against the reference rule, triangle by triangle: for 2000 seeded random
//! triangles, small and large, the pixels written are exactly the pixels that
//! `microshade_ref::raster::covers` says the captured (snapped, possibly clipped) triangles
//! cover, each written once.

mod common;
mod support;

use common::Rng;
use embedded_graphics::pixelcolor::Rgb565;
use microshade::pipeline::{Renderer, Shading};
use microshade::transform::Mat4;
use support::{
    assert_counts_equal, captured, draw_counting, pixel_renderer, reference_counts, white_lighting,
    Owned,
};

const W: u16 = 64;
const H: u16 = 64;

/// The kinds of random triangle.
#[derive(Clone, Copy, Debug)]
enum Kind {
    /// Within a few pixels, anywhere on or near the screen.
    Small,
    /// Corners on the half-pixel grid: edges and corners often pass exactly through centres.
    Ties,
    /// Two corners close together: long slivers.
    Sliver,
    /// Corners anywhere on or around the screen.
    Medium,
    /// Corners up to 1000 pixels away (inside the guard band).
    Large,
    /// Corners up to 30000 pixels away (clipped against the guard band).
    Huge,
}

const KINDS: [Kind; 6] = [
    Kind::Small,
    Kind::Ties,
    Kind::Sliver,
    Kind::Medium,
    Kind::Large,
    Kind::Huge,
];

fn random_triangle(rng: &mut Rng, kind: Kind) -> [[f32; 2]; 3] {
    let (w, h) = (f64::from(W), f64::from(H));
    let around = |rng: &mut Rng, c: [f64; 2], r: f64| {
        [
            (c[0] + rng.range(-r, r)) as f32,
            (c[1] + rng.range(-r, r)) as f32,
        ]
    };
    match kind {
        Kind::Small => {
            let c = [rng.range(-3.0, w + 3.0), rng.range(-3.0, h + 3.0)];
            let r = rng.range(0.05, 3.0);
            [around(rng, c, r), around(rng, c, r), around(rng, c, r)]
        }
        Kind::Ties => {
            let c = [
                (rng.range(0.0, w) * 2.0).round() / 2.0,
                (rng.range(0.0, h) * 2.0).round() / 2.0,
            ];
            let mut p = || {
                [
                    (c[0] + rng.below(13) as f64 * 0.5 - 3.0) as f32,
                    (c[1] + rng.below(13) as f64 * 0.5 - 3.0) as f32,
                ]
            };
            [p(), p(), p()]
        }
        Kind::Sliver => {
            let a = [rng.range(-10.0, w + 10.0), rng.range(-10.0, h + 10.0)];
            let b = [rng.range(-10.0, w + 10.0), rng.range(-10.0, h + 10.0)];
            let t = rng.f();
            let mid = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
            let off = rng.range(-0.6, 0.6);
            [
                [a[0] as f32, a[1] as f32],
                [b[0] as f32, b[1] as f32],
                [(mid[0] + off) as f32, (mid[1] - off) as f32],
            ]
        }
        Kind::Medium => {
            let mut p = || {
                [
                    rng.range(-8.0, w + 8.0) as f32,
                    rng.range(-8.0, h + 8.0) as f32,
                ]
            };
            [p(), p(), p()]
        }
        Kind::Large => {
            let mut p = || {
                [
                    rng.range(-1000.0, w + 1000.0) as f32,
                    rng.range(-1000.0, h + 1000.0) as f32,
                ]
            };
            [p(), p(), p()]
        }
        Kind::Huge => {
            // One corner near the screen so that most of them cross it.
            let near = [
                rng.range(0.0, w) as f32 + 0.37,
                rng.range(0.0, h) as f32 - 0.21,
            ];
            let mut p = || {
                [
                    rng.range(-30000.0, 30000.0) as f32,
                    rng.range(-30000.0, 30000.0) as f32,
                ]
            };
            [near, p(), p()]
        }
    }
}

/// Draws one triangle and compares its writes with the reference coverage of what was
/// captured; returns the pixels written and whether the triangle was clipped.
fn check_one(r: &Renderer<'_>, owned: &Owned, s: i64, what: &str) -> (u64, bool) {
    let mesh = owned.mesh();
    let (target, stats) = draw_counting::<Rgb565>(r, &mesh, W, H);
    target.assert_nothing_outside(what);
    let tris = captured(r, &mesh);
    assert_eq!(
        stats.rasterized as usize,
        tris.len(),
        "{what}: rasterized pieces and captured pieces differ"
    );
    let want = reference_counts(&tris, W, H, s);
    assert!(
        want.iter().all(|&c| c <= 1),
        "{what}: the captured pieces of one triangle overlap"
    );
    assert_counts_equal(what, &target.counts, &want, W);
    (target.total(), stats.clipped > 0)
}

#[test]
fn random_triangles_cover_exactly_the_reference_pixels() {
    let lighting = white_lighting();
    let mut rng = Rng(0x5eed_0001);
    let mut written = [0u64; 6];
    let mut drawn = [0u32; 6];
    let mut clipped = 0;
    for i in 0..2000 {
        let k = i % KINDS.len();
        let kind = KINDS[k];
        let tri = random_triangle(&mut rng, kind);
        let mut r = pixel_renderer(&lighting, W, H);
        // Flat shading reaches the target as fill_run, Gouraud as write_run.
        r.shading = if i % 2 == 0 {
            Shading::Flat
        } else {
            Shading::Gouraud
        };
        let (owned, mv) = Owned::eye_triangles(&[tri.map(|p| [p[0], p[1], 0.0])]);
        r.set_modelview(mv);
        let (n, c) = check_one(&r, &owned, 16, &format!("#{i} {kind:?} {tri:?}"));
        clipped += u32::from(c);
        written[k] += n;
        drawn[k] += u32::from(n > 0);
    }
    // Every kind drew something (the test is not vacuous).
    for (k, kind) in KINDS.iter().enumerate() {
        assert!(drawn[k] > 50, "{kind:?}: only {} drew pixels", drawn[k]);
        println!(
            "{kind:?}: {} triangles drew {} pixels",
            drawn[k], written[k]
        );
    }
    // The huge ones went through the guard-band clipper.
    assert!(clipped > 200, "only {clipped} triangles were clipped");
}

#[test]
fn random_perspective_triangles_cover_exactly_the_reference_pixels() {
    // 3D triangles in front of a perspective camera: depth varies, corners are wherever the
    // projection puts them.
    let lighting = white_lighting();
    let mut rng = Rng(0x5eed_0002);
    let mut r = pixel_renderer(&lighting, W, H);
    r.projection = Mat4::perspective(60.0, 1.0, 0.5, 50.0);
    let mut drew = 0;
    for i in 0..500 {
        let c = [
            rng.range(-5.0, 5.0),
            rng.range(-5.0, 5.0),
            rng.range(-40.0, -1.0),
        ];
        let size = if rng.chance(0.5) {
            rng.range(0.01, 0.5)
        } else {
            rng.range(0.5, 8.0)
        };
        let mut p = || {
            [
                (c[0] + rng.range(-size, size)) as f32,
                (c[1] + rng.range(-size, size)) as f32,
                (c[2] + rng.range(-size, size)).min(-0.6) as f32,
            ]
        };
        let tri = [p(), p(), p()];
        r.shading = if i % 2 == 0 {
            Shading::Flat
        } else {
            Shading::Gouraud
        };
        let (n, _) = check_one(&r, &Owned::triangles(&[tri]), 16, &format!("#{i} {tri:?}"));
        drew += u32::from(n > 0);
    }
    assert!(drew > 200, "only {drew} triangles drew pixels");
}

#[test]
fn other_subpixel_precisions_cover_exactly_the_reference_pixels() {
    let lighting = white_lighting();
    let mut rng = Rng(0x5eed_0003);
    for bits in [1u32, 2, 3, 5, 6, 8] {
        let mut r = pixel_renderer(&lighting, W, H);
        r.set_viewport(W, H, bits).expect("viewport");
        for i in 0..200 {
            let kind = KINDS[i % KINDS.len()];
            let tri = random_triangle(&mut rng, kind);
            let (owned, mv) = Owned::eye_triangles(&[tri.map(|p| [p[0], p[1], 0.0])]);
            r.set_modelview(mv);
            check_one(
                &r,
                &owned,
                1 << bits,
                &format!("{bits} subpixel bits #{i} {kind:?} {tri:?}"),
            );
        }
    }
}
