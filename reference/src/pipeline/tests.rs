use super::*;
use crate::transform::{identity, ortho, perspective, translate};

/// A window of `w × h` pixels where eye-space `(x, y)` is window pixel `(x, y)`, y down.
fn pixel_view(w: usize, h: usize, cull: Cull) -> View {
    View {
        modelview: identity(),
        projection: ortho(0.0, w as f64, h as f64, 0.0, -1.0, 1.0),
        width: w,
        height: h,
        subpixel_bits: 4,
        cull,
        front_face: FrontFace::Ccw,
    }
}

/// The polygons of one triangle that are not culled.
fn one(view: &View, tri: [Vec3; 3]) -> Vec<Polygon> {
    let mut p = polygons(view, &tri, &[[0.0, 0.0, 1.0]; 3], &[[0, 1, 2]]);
    p.retain(|p| !p.culled);
    p
}

#[test]
fn snaps_window_corners_to_the_subpixel_grid() {
    let v = pixel_view(8, 8, Cull::None);
    let p = one(&v, [[1.0, 1.0, 0.0], [5.03, 1.0, 0.0], [1.0, 6.49, 0.0]]);
    assert_eq!(p.len(), 1);
    // 5.03·16 = 80.48 → 80; 6.49·16 = 103.84 → 104.
    assert_eq!(p[0].snapped, vec![(16, 16), (80, 16), (16, 104)]);
    assert!(!p[0].tie);
    let t = one(&v, [[1.0, 1.0, 0.0], [5.03125, 1.0, 0.0], [1.0, 6.0, 0.0]]);
    // 5.03125·16 = 80.5 exactly: a tie, rounded up.
    assert_eq!(t[0].snapped[1], (81, 16));
    assert!(t[0].tie);
}

#[test]
fn facing_follows_the_winding_with_y_up() {
    // (0,0) → (4,0) → (0,4) in window pixels (y down) runs clockwise on the screen as seen:
    // the back face under the default counter-clockwise front.
    let mut v = pixel_view(8, 8, Cull::Back);
    let cw = [[0.0, 0.0, 0.0], [4.0, 0.0, 0.0], [0.0, 4.0, 0.0]];
    let ccw = [cw[0], cw[2], cw[1]];
    assert!(one(&v, cw).is_empty());
    assert_eq!(one(&v, ccw).len(), 1);
    assert!(!one(&v, ccw)[0].back_facing);
    v.cull = Cull::None;
    assert!(one(&v, cw)[0].back_facing);
    v.cull = Cull::Back;
    v.front_face = FrontFace::Cw;
    assert!(one(&v, ccw).is_empty());
    assert_eq!(one(&v, cw).len(), 1);
    v.cull = Cull::Front;
    assert!(one(&v, cw).is_empty());
}

#[test]
fn clips_to_the_near_and_far_planes() {
    let v = View {
        modelview: identity(),
        projection: perspective(90.0, 1.0, 1.0, 10.0),
        width: 16,
        height: 16,
        subpixel_bits: 4,
        cull: Cull::None,
        front_face: FrontFace::Ccw,
    };
    // Crosses the near plane (one corner behind the eye): a quadrilateral, with two corners
    // at window depth 0.
    let p = one(&v, [[-0.5, -0.5, -3.0], [0.5, -0.5, -3.0], [0.0, 0.5, 2.0]]);
    assert_eq!(p.len(), 1);
    assert_eq!(p[0].snapped.len(), 4);
    assert_eq!(p[0].triangles.len(), 2);
    let zs: Vec<f64> = p[0]
        .triangles
        .iter()
        .flat_map(|t| t.v.map(|v| v.z))
        .collect();
    assert!(zs.iter().any(|z| z.abs() < 1e-12), "{zs:?}");
    assert!(zs.iter().all(|&z| (-1e-12..=1.0).contains(&z)));
    // Wholly behind the far plane, wholly behind the eye: nothing.
    assert!(one(
        &v,
        [[0.0, 0.0, -11.0], [1.0, 0.0, -12.0], [0.0, 1.0, -11.0]]
    )
    .is_empty());
    assert!(one(&v, [[0.0, 0.0, 1.0], [1.0, 0.0, 2.0], [0.0, 1.0, 1.0]]).is_empty());
    // Crossing both planes: cut twice.
    let both = one(
        &v,
        [[0.0, -0.2, -0.5], [0.2, 0.0, -20.0], [-0.2, 0.2, -20.0]],
    );
    assert_eq!(both[0].snapped.len(), 4);
    let zs: Vec<f64> = both[0]
        .triangles
        .iter()
        .flat_map(|t| t.v.map(|v| v.z))
        .collect();
    assert!(zs.iter().any(|z| (z - 1.0).abs() < 1e-12), "{zs:?}");
}

#[test]
fn attributes_are_interpolated_linearly_in_clip_space() {
    let v = View {
        modelview: translate(0.0, 0.0, -1.0),
        projection: perspective(90.0, 1.0, 1.0, 10.0),
        width: 16,
        height: 16,
        subpixel_bits: 4,
        cull: Cull::None,
        front_face: FrontFace::Ccw,
    };
    // Corner 2 sits at eye z = −1 + 1 = 0, behind the near plane at −1: the cut points are
    // where eye z = −1, halfway from corners 0/1 (eye z = −2).
    let p = one(&v, [[-0.5, 0.0, -1.0], [0.5, 0.0, -1.0], [0.0, 1.0, 1.0]]);
    let eyes: Vec<Vec3> = p[0]
        .triangles
        .iter()
        .flat_map(|t| t.v.map(|v| v.eye))
        .collect();
    assert!(eyes
        .iter()
        .any(|e| (e[1] - 0.5).abs() < 1e-12 && (e[2] + 1.0).abs() < 1e-12));
    // Gouraud lights the mesh corners and mixes: the cut point between corners 0 and 2 has
    // the weights (½, 0, ½).
    let g: Vec<[f64; 3]> = p[0]
        .triangles
        .iter()
        .flat_map(|t| t.gouraud.expect("corners").weights)
        .collect();
    assert!(g
        .iter()
        .all(|w| (w.iter().sum::<f64>() - 1.0).abs() < 1e-12));
    let half = |w: &[f64; 3]| (w[0] - 0.5).abs() < 1e-12 && w[1].abs() < 1e-12;
    assert!(g.iter().any(half), "{g:?}");
}

#[test]
fn coverage_counts_pixels_and_marks_the_band_at_the_ideal_edges() {
    let v = pixel_view(8, 8, Cull::None);
    // A 4 × 4 square as two triangles; its edges at pixel 1.0 and 5.0 run between centres.
    let pos = [
        [1.0, 1.0, 0.0],
        [5.0, 1.0, 0.0],
        [5.0, 5.0, 0.0],
        [1.0, 5.0, 0.0],
    ];
    let polys = polygons(&v, &pos, &[[0.0, 0.0, 1.0]; 4], &[[0, 1, 2], [0, 2, 3]]);
    let (counts, dist) = coverage(&v, &polys, 1.0);
    let near: Vec<bool> = dist.iter().map(|&d| d <= 1.0).collect();
    for py in 0..8 {
        for px in 0..8 {
            let inside = (1..5).contains(&px) && (1..5).contains(&py);
            assert_eq!(counts[py * 8 + px], u32::from(inside), "({px}, {py})");
            // Centres are 8 subpixels from the outer edges: outside a band of 1 (the
            // diagonal, an ideal edge too, runs through the centres with px = py).
            assert_eq!(near[py * 8 + px], inside && px == py, "({px}, {py})");
        }
    }
    // Moved so that the right edge passes through the centres of column 4.
    let pos2 = pos.map(|p| [if p[0] > 2.0 { 4.5 } else { p[0] }, p[1], 0.0]);
    let polys = polygons(&v, &pos2, &[[0.0, 0.0, 1.0]; 4], &[[0, 1, 2], [0, 2, 3]]);
    let (_, dist) = coverage(&v, &polys, 1.0);
    let near: Vec<bool> = dist.iter().map(|&d| d <= 1.0).collect();
    assert!(near[3 * 8 + 4]);
    assert!(!near[2 * 8 + 3]);
}

#[test]
fn corners_and_their_weights_follow_the_fan() {
    let v = View {
        modelview: identity(),
        projection: perspective(90.0, 1.0, 1.0, 10.0),
        width: 16,
        height: 16,
        subpixel_bits: 4,
        cull: Cull::None,
        front_face: FrontFace::Ccw,
    };
    // A quadrilateral after the near cut: corners 0, 1 are mesh corners, 2 and 3 clip points.
    let p = one(&v, [[-0.5, -0.5, -3.0], [0.5, -0.5, -3.0], [0.0, 0.5, 2.0]]);
    let p = &p[0];
    assert_eq!(p.weights.len(), 4);
    for i in 0..4 {
        let c = p.corner(i).expect("corner");
        assert_eq!((c.sx, c.sy), p.snapped[i], "corner {i}");
        assert!((p.weights[i].iter().sum::<f64>() - 1.0).abs() < 1e-12);
    }
    assert!(p.corner(4).is_none());
    assert_eq!(p.weights[0], [1.0, 0.0, 0.0]);
    // The clip points mix corner 2 with the one their edge starts from.
    assert!(
        p.weights[2][2] > 0.0 && p.weights[2][2] < 1.0,
        "{:?}",
        p.weights
    );
}

#[test]
fn resnap_moves_corners_and_rederives_facing() {
    let mut v = pixel_view(8, 8, Cull::Back);
    // Counter-clockwise with y up: front, kept.
    let tri = [[1.0, 1.0, 0.0], [1.0, 5.0, 0.0], [5.0, 1.0, 0.0]];
    let p = polygons(&v, &tri, &[[0.0, 0.0, 1.0]; 3], &[[0, 1, 2]]);
    let p = &p[0];
    assert!(!p.culled && !p.back_facing);
    // Corner 2 moved one subpixel: every fan triangle sees it, the rest stays.
    let q = resnap(&v, p, |i| (i == 2).then_some((81, 16)));
    assert_eq!(q.snapped, vec![(16, 16), (16, 80), (81, 16)]);
    assert_eq!((q.triangles[0].v[2].sx, q.triangles[0].v[2].sy), (81, 16));
    assert_eq!(q.triangles[0].v[2].z, p.triangles[0].v[2].z);
    assert_eq!(q.ideal, p.ideal);
    assert!(!q.culled);
    // Moved across the opposite edge, it turns back-facing: culled under Cull::Back, drawn
    // back-facing without culling.
    let r = resnap(&v, p, |i| (i == 2).then_some((0, 200)));
    assert!(r.back_facing && r.culled && r.triangles[0].back_facing);
    v.cull = Cull::None;
    let r = resnap(&v, p, |i| (i == 2).then_some((0, 200)));
    assert!(r.back_facing && !r.culled);
    // Onto the line of the other two: zero area, culled.
    let z = resnap(&v, p, |i| (i == 2).then_some((16, 48)));
    assert!(z.culled);
}
