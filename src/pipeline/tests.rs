//! Unit tests of the draw loop's culling arithmetic: the sign-only area (both its 32-bit
//! path, which only targets without a fast 64-bit product take, and the 64-bit one)
//! against the plain 64-bit [`area2`], at the domain's edges.

extern crate std;

use super::{area2, area_sign_with, sign_of, CachedVertex};
use crate::clip::ScreenVertex;

fn at(x: i32, y: i32) -> CachedVertex {
    CachedVertex {
        screen: ScreenVertex {
            x,
            y,
            ..ScreenVertex::default()
        },
        ..CachedVertex::default()
    }
}

#[test]
fn sign_of_keeps_the_sign_of_every_64_bit_value() {
    let edges = [
        0,
        1,
        -1,
        2,
        u32::MAX as i64,
        1 << 32,
        (1 << 32) + 1,
        -(1 << 32),
        -(1 << 32) - 1,
        -(1 << 32) + 1,
        i64::MAX,
        i64::MIN,
        i64::MIN + 1,
        i32::MAX as i64,
        i32::MIN as i64,
    ];
    let mut seed = 0x9E37_79B9_7F4A_7C15u64;
    let random = (0..10_000).map(|_| {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed as i64) >> (seed % 63)
    });
    for a in edges.into_iter().chain(random) {
        assert_eq!(sign_of(a).signum(), a.signum() as i32, "{a}");
    }
}

#[test]
fn area_sign_is_the_sign_of_the_exact_area_across_the_guard_band() {
    // Every coordinate of a vertex inside the guard band lies within ±3·2^14; the 32-bit
    // path (where 64-bit products are calls) takes those in [0, 2^15).
    let g = 3 << 14;
    let edges = [
        0,
        1,
        -1,
        (1 << 15) - 1,
        1 << 15,
        g,
        -g,
        g - 1,
        1 - g,
        12_345,
    ];
    let mut seed = 0x2545_F491_4F6C_DD1Du64;
    let mut next = move |lo: i32, hi: i32| {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        lo + (seed % (hi - lo + 1) as u64) as i32
    };
    let (mut neg, mut pos, mut zero) = (0, 0, 0);
    let mut check = |t: [i32; 6]| {
        let (a, b, c) = ((t[0], t[1]), (t[2], t[3]), (t[4], t[5]));
        let want = area2(a, b, c).signum() as i32;
        let v = [at(a.0, a.1), at(b.0, b.1), at(c.0, c.1)];
        let split = area_sign_with::<true>(&v[0], &v[1], &v[2]).signum();
        let wide = area_sign_with::<false>(&v[0], &v[1], &v[2]).signum();
        assert_eq!((split, wide), (want, want), "{t:?}");
        match want {
            -1 => neg += 1,
            1 => pos += 1,
            _ => zero += 1,
        }
    };
    for _ in 0..20_000 {
        let (lo, hi) = if next(0, 1) == 0 {
            (0, (1 << 15) - 1)
        } else {
            (-g, g)
        };
        check([0; 6].map(|_| next(lo, hi)));
    }
    // Degenerate: collinear (zero area) far apart, repeated corners, a line along an edge
    // of the domain.
    check([0, 0, 1 << 14, 1 << 14, (1 << 15) - 1, (1 << 15) - 1]);
    check([-g, -g, 0, 0, g, g]);
    check([g, -g, g, 0, g, g]);
    check([5, 7, 5, 7, 5, 7]);
    // Corners from the edge values, every combination of three of them over a spread.
    let n = edges.len();
    for i in 0..n * n * n {
        let p = |k: usize| (edges[k % n], edges[k / n % n]);
        let (a, b, c) = (p(i), p(i * 7 + 3), p(i * 13 + 5));
        check([a.0, a.1, b.0, b.1, c.0, c.1]);
    }
    assert!(neg > 1000 && pos > 1000 && zero >= 4, "{neg} {pos} {zero}");
}

/// Every vertex that needs no clipping under a narrow guard band projects within ±2^13
/// subpixels, the bound `area_sign_narrow` takes 32-bit areas within: points across the band
/// and its corners, at every scale of `w` (beyond 2^31 too, where `project_clip` shifts), for
/// the widest and the tallest images that take the narrow band and small ones; and the
/// 32-bit area of three such vertices has the exact area's sign.
#[test]
fn narrow_vertices_take_32_bit_areas() {
    use super::area_sign_narrow;
    use crate::clip::{fits_narrow, Viewport, CLIP_PLANES};
    let mut seed = 0x1234_5678_9ABC_DEF1u64;
    let mut next = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        seed
    };
    let sizes = [
        (511, 511, 4),
        (511, 1, 4),
        (1, 511, 4),
        (240, 240, 4),
        (4095, 7, 1),
        (1, 1, 8),
    ];
    for (w, h, bits) in sizes {
        assert!(fits_narrow(w, h, bits));
        let vp = Viewport::new(w, h, bits);
        assert!(vp.narrow);
        let mut kept = std::vec::Vec::new();
        for i in 0..60_000u32 {
            let cw = match i % 3 {
                0 => 1 + (next() >> (2 + next() % 62)) as i64,
                1 => (1i64 << (i % 62)) + (next() % 3) as i64 - 1,
                _ => 1 + (next() % 1000) as i64,
            }
            .clamp(1, 1 << 46);
            // The guard is below 2^14: 2g + 1 < 2^62.
            let g = vp.guard * cw;
            let c = |r: u64, g: i64| match r % 4 {
                0 => g,
                1 => -g,
                _ => (r % (2 * g as u64 + 1)) as i64 - g,
            };
            let clip = [c(next(), g), c(next(), g), c(next(), cw), cw];
            let (code, s) = vp.code_and_screen(&clip);
            if code & CLIP_PLANES != 0 {
                continue;
            }
            assert!(s.x.abs() < 1 << 13 && s.y.abs() < 1 << 13, "{clip:?} {s:?}");
            kept.push(at(s.x, s.y));
        }
        assert!(kept.len() > 50_000, "{}", kept.len());
        for t in kept.chunks_exact(3) {
            let p = |v: &CachedVertex| (v.screen.x, v.screen.y);
            let want = area2(p(&t[0]), p(&t[1]), p(&t[2])).signum() as i32;
            assert_eq!(area_sign_narrow(&t[0], &t[1], &t[2]).signum(), want);
        }
    }
}
