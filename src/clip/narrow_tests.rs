//! The narrow guard band: its width against its definition, and every corner the rasterizer
//! receives from it (inside the band, or made by the clipper) inside the 32-bit set-up's
//! domain, [−2^13, 2^13) subpixels, which a configuration of small images relies on.

use super::*;

use crate::math::test_rng::Rng;

/// Whether a screen vertex lies in the 32-bit set-up's domain.
fn in_domain<const N: usize>(s: &ScreenVertex<N>) -> bool {
    let d = -NARROW..NARROW;
    d.contains(&s.x) && d.contains(&s.y)
}

/// Sizes on both sides of every subpixel precision's limit, square and not.
fn sizes() -> impl Iterator<Item = (u16, u16, u32)> {
    (1..=8u32).flat_map(|sb| {
        let limit = (NARROW_SIDE >> sb) as u16;
        [
            1u16, 2, 3, 48, 160, 239, 240, 320, 480, 511, 512, 1023, 2047, 4095,
        ]
        .into_iter()
        .chain([limit - 1, limit, limit + 1])
        .flat_map(move |s| [(s, s, sb), (s, 1, sb), (3, s, sb)])
    })
}

/// The narrow band is taken exactly where the image's larger side is at most 8 190
/// subpixels, and is then the widest integer band whose points project at most 2^13 − 2
/// subpixels away.
#[test]
fn narrow_band_is_the_widest_inside_the_domain() {
    let mut narrow = 0;
    for (w, h, sb) in sizes() {
        let vp = Viewport::new(w, h, sb);
        let side = i64::from(w.max(h)) << sb;
        assert_eq!(vp.narrow, side <= 8190, "{w}×{h} at {sb}");
        assert_eq!(fits_narrow(w, h, sb), vp.narrow);
        if !vp.narrow {
            // The wide band as before.
            assert_eq!(vp.guard, ((1i64 << 15) / (side / 2)).max(1));
            continue;
        }
        narrow += 1;
        // A band of `g` reaches floor((g + 1)·side/2 + 1/2) subpixels: at most 2^13 − 2 for
        // this one, beyond it for one wider.
        let fits = |g: i64| (g + 1) * side <= 2 * (i64::from(NARROW) - 2);
        assert!(vp.guard >= 1, "{w}×{h} at {sb}");
        assert!(
            fits(vp.guard) && !fits(vp.guard + 1),
            "{w}×{h} at {sb}: {}",
            vp.guard
        );
    }
    assert!(narrow > 100, "{narrow}");
    // S1's image: one image width beyond each side of the screen.
    assert_eq!(Viewport::new(240, 240, 4).guard, 3);
    assert_eq!(Viewport::new(480, 272, 4).guard, 1);
}

/// Every point of a narrow band (its corners and edges at every scale of `w`, and random
/// points inside it) projects into the domain; one unit beyond an edge is beyond the band.
#[test]
fn points_of_the_narrow_band_project_into_the_domain() {
    let mut rng = Rng(0x6e61_7272_6f77);
    for (w, h, sb) in sizes() {
        let vp = Viewport::new(w, h, sb);
        if !vp.narrow {
            continue;
        }
        let scales = (0..48)
            .map(|k| 1i64 << k)
            .chain([3, 5, 7, 1000, 65535, 65537]);
        for cw in scales {
            let g = vp.guard * cw;
            for (x, y) in [(g, g), (-g, -g), (g, -g), (-g, g), (g, 0), (0, -g)] {
                for z in [-cw, 0, cw] {
                    let c = [x, y, z, cw];
                    let (code, s) = vp.code_and_screen(&c);
                    assert_eq!(code & CLIP_PLANES, 0, "{c:?} {vp:?}");
                    assert!(in_domain(&s), "{c:?} {vp:?}: {s:?}");
                    // Just beyond: a guard plane's bit.
                    let out = [x + x.signum(), y, z, cw];
                    if x != 0 {
                        assert_ne!(vp.outcode(&out) & CLIP_PLANES, 0, "{out:?}");
                    }
                }
            }
            for _ in 0..8 {
                let mut r = || rng.range(-g, g + 1);
                let c = [r(), r(), rng.range(-cw, cw + 1), cw];
                let (code, s) = vp.code_and_screen(&c);
                assert_eq!(code & CLIP_PLANES, 0);
                assert!(in_domain(&s), "{c:?} {vp:?}: {s:?}");
            }
        }
    }
}

/// Random triangles across a narrow band, from every scale of `w` (near 0 too) and out to
/// the clipper's 2^47, clipped by their corners' planes: every corner of the polygon projects
/// into the domain. The clamp that ensures it moves only corners at `w` below 1 (a clipped
/// corner at `w ≥ 1` lies within 2 subpixels of the band), and it does move some.
#[test]
fn clipped_corners_stay_in_the_narrow_domain() {
    let mut rng = Rng(0xc11b_ba4d);
    let (mut clipped, mut clamped, mut corners) = (0, 0, 0);
    for (i, vp) in [
        Viewport::new(240, 240, 4),
        Viewport::new(320, 240, 4),
        Viewport::new(480, 272, 4),
        Viewport::new(511, 511, 4),
        Viewport::new(64, 64, 4),
        Viewport::new(1023, 20, 3),
        Viewport::new(7, 3, 8),
    ]
    .into_iter()
    .cycle()
    .take(7 * 20_000)
    .enumerate()
    {
        let one = 1i64 << 16;
        let w_of = |rng: &mut Rng| match rng.range(0, 4) {
            0 => rng.range(-100, 100),
            1 => rng.range(1, one),
            2 => rng.range(one, 1000 * one),
            _ => rng.range(-(1 << 47), 1 << 47) >> rng.range(0, 47),
        };
        let vertex = |rng: &mut Rng| {
            let w = w_of(rng);
            // Within a few bands of the origin, or anywhere in the clipper's domain.
            let reach = if rng.range(0, 2) == 0 {
                (vp.guard + 3) * w.abs().max(1)
            } else {
                1 << rng.range(1, 47)
            };
            let mut c = || rng.range(-reach, reach + 1).clamp(-(1 << 47), 1 << 47);
            ClipVertex {
                clip: [c(), c(), c().clamp(-w.abs(), w.abs()), w],
                attrs: [i as i32],
            }
        };
        let tri = [vertex(&mut rng), vertex(&mut rng), vertex(&mut rng)];
        let codes = tri.iter().fold(0, |o, v| o | vp.outcode(&v.clip));
        // As the pipeline clips: triangles wholly beyond one plane are rejected first.
        let common = tri.iter().fold(0xFF, |o, v| o & vp.outcode(&v.clip));
        if codes & CLIP_PLANES == 0 || common != 0 {
            continue;
        }
        clipped += 1;
        let mut bufs = clip_buffers();
        let poly = clip_polygon(&vp, tri, codes & CLIP_PLANES, i % 2 == 0, true, &mut bufs);
        let (hw, hh) = (
            i64::from(vp.width) << (vp.sub_bits - 1),
            i64::from(vp.height) << (vp.sub_bits - 1),
        );
        for v in poly {
            let Some(s) = vp.project(v) else { continue };
            corners += 1;
            assert!(in_domain(&s), "{v:?} {vp:?}: {s:?}");
            let raw = vp.project_clip(&v.clip).expect("projected");
            if (raw.x, raw.y) != (s.x, s.y) {
                clamped += 1;
                assert!(v.clip[3] < one, "{v:?} {vp:?}: {raw:?}");
            }
            if v.clip[3] >= one {
                let g = vp.guard;
                let near = |p: i32, h: i64| {
                    let p = i64::from(p);
                    (1 - g) * h - 2 <= p && p <= (1 + g) * h + 2
                };
                assert!(near(raw.x, hw) && near(raw.y, hh), "{v:?} {vp:?}: {raw:?}");
            }
        }
    }
    assert!(clipped > 50_000 && corners > 100_000, "{clipped} {corners}");
    assert!(clamped > 20, "{clamped} of {corners} corners clamped");
}
