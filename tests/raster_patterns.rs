//! Pixel patterns of tiny triangles, checked against `MockDisplay` patterns derived by hand
//! from the coverage rule of `docs/raster-model.md`.
//!
//! The window is 16 × 16 with an orthographic projection that puts eye-space `(x, y, 0)` at
//! window pixel coordinate `(x, y)` (y down), so every corner below, a multiple of 1/16, is
//! an exact subpixel. The centre of pixel `(px, py)` is the point `(px + ½, py + ½)`.
//!
//! The rule in brief: put the corners in the order with `A > 0` (clockwise on the y-down
//! screen); a centre is covered if it lies strictly inside every edge, or exactly on an edge
//! that is a *left* edge (running up, `dy < 0`) or a *top* edge (horizontal, running right).
//! So centres exactly on a right edge (running down) or a bottom edge (horizontal, running
//! left) are not covered.
//!
//! Every pattern is checked for all six orders of the three corners: both windings (and every
//! rotation) must give the same pixels. White emission with no lights makes every fragment
//! white: `#` for `BinaryColor` (white dithers to all on), `W` for `Rgb565`; ` ` is a pixel
//! never drawn. `MockDisplay` also panics on any pixel drawn twice.

mod support;

use embedded_graphics::mock_display::MockDisplay;
use embedded_graphics::pixelcolor::{BinaryColor, Rgb565};
use microshade::pipeline::{CachedVertex, DrawStats};
use microshade::target::{DepthBuffer, DrawTargetSpans, FlushStats, Pixel};
use support::{depth_storage, pixel_renderer, white_lighting, Owned};

const W: u16 = 16;
const H: u16 = 16;

type Tri = [[f32; 2]; 3];

/// The six orders of three corners: three rotations of each winding.
const ORDERS: [[usize; 3]; 6] = [
    [0, 1, 2],
    [1, 2, 0],
    [2, 0, 1],
    [0, 2, 1],
    [2, 1, 0],
    [1, 0, 2],
];

/// Draws triangles (flat, white, no culling) into `display`.
fn draw_into<C>(display: &mut MockDisplay<C>, tris: &[Tri]) -> (DrawStats, FlushStats)
where
    C: Pixel + embedded_graphics::pixelcolor::PixelColor,
{
    let lighting = white_lighting();
    let r = pixel_renderer(&lighting, W, H);
    let owned = Owned::triangles(
        &tris
            .iter()
            .map(|t| t.map(|p| [p[0], p[1], 0.0]))
            .collect::<Vec<_>>(),
    );
    let mesh = owned.mesh();
    let mut zs = depth_storage(W, H);
    let mut depth = DepthBuffer::new(&mut zs, W, 0..H).expect("depth");
    depth.clear();
    let mut cache = vec![CachedVertex::default(); mesh.positions().len()];
    let mut target = DrawTargetSpans::new(display, W, 0..H);
    let stats = r
        .draw_mesh(&mesh, &mut cache, &mut target, &mut depth)
        .expect("draw");
    assert_eq!(target.error, None);
    (stats, target.stats)
}

fn draw<C>(tri: Tri) -> MockDisplay<C>
where
    C: Pixel + embedded_graphics::pixelcolor::PixelColor,
{
    let mut display = MockDisplay::new();
    draw_into(&mut display, &[tri]);
    display
}

/// Asserts `pattern` for every order of the corners of `tri`.
#[track_caller]
fn assert_triangle(tri: Tri, pattern: &[&str]) {
    for order in ORDERS {
        let t = order.map(|i| tri[i]);
        let display: MockDisplay<BinaryColor> = draw(t);
        display.assert_pattern_with_message(pattern, |f| write!(f, "corners {t:?}"));
    }
}

#[test]
fn right_triangle() {
    // Legs on x = 0 and y = 0, hypotenuse x + y = 8. No centre lies on a leg (centres are at
    // half-integers). The hypotenuse runs from (8, 0) down to (0, 8): a right edge, so the
    // centres on it (px + py = 7) are excluded and each row ends one pixel short of it.
    assert_triangle(
        [[0.0, 0.0], [8.0, 0.0], [0.0, 8.0]],
        &[
            "#######", //
            "###### ", "#####  ", "####   ", "###    ", "##     ", "#      ",
        ],
    );
}

#[test]
fn right_triangle_rgb565_is_white() {
    let display: MockDisplay<Rgb565> = draw([[0.0, 0.0], [8.0, 0.0], [0.0, 8.0]]);
    display.assert_pattern(&[
        "WWWWWWW", //
        "WWWWWW ", "WWWWW  ", "WWWW   ", "WWW    ", "WW     ", "W      ",
    ]);
}

#[test]
fn thin_sliver() {
    // From (0, 0) two long edges fan out: y = x/4 (to (16, 4)) and y = 5x/16 (to (16, 5)),
    // closed by x = 16. On the row with centre y the covered centres lie strictly between
    // x = 3.2·y and x = 4·y (and x < 16):
    //   y = 0.5: 1.6 < x < 2.0   -> no centre (row 0 is empty although the sliver crosses it)
    //   y = 1.5: 4.8 < x < 6.0   -> 5.5
    //   y = 2.5: 8.0 < x < 10.0  -> 8.5, 9.5
    //   y = 3.5: 11.2 < x < 14.0 -> 11.5, 12.5, 13.5
    //   y = 4.5: 14.4 < x < 16   -> 14.5, 15.5
    // No centre lies exactly on an edge (8.0, 10.0, 14.0 are not half-integers).
    assert_triangle(
        [[0.0, 0.0], [16.0, 4.0], [16.0, 5.0]],
        &[
            "                ",
            "     #          ",
            "        ##      ",
            "           ###  ",
            "              ##",
        ],
    );
}

#[test]
fn horizontal_top_edge_is_included() {
    // Top edge y = 1.5 through the centres of row 1, from x = 1.5 to 9.5; apex (5.5, 5.5).
    // - The top edge is a top edge: its centres are covered (row 1 is drawn).
    // - The left edge x = y (from the apex up to (1.5, 1.5)) is a left edge: centres on it,
    //   (k + ½, k + ½), are covered, so row k starts at px = k.
    // - The right edge x + y = 11 (from (9.5, 1.5) down to the apex) is a right edge: its
    //   centres are not covered, so row k ends before px = 10 − k.
    // - The apex is a centre on both slanted edges: the right edge excludes it, row 5 is empty.
    assert_triangle(
        [[1.5, 1.5], [9.5, 1.5], [5.5, 5.5]],
        &[
            "         ",
            " ########",
            "  ###### ",
            "   ####  ",
            "    ##   ",
        ],
    );
}

#[test]
fn horizontal_bottom_edge_is_excluded() {
    // The mirror image: apex (5.5, 1.5), bottom edge y = 5.5 from x = 1.5 to 9.5.
    // - The bottom edge (running left in coverage order) is neither top nor left: row 5,
    //   whose centres lie on it, is empty.
    // - Left edge x + y = 7 (from (1.5, 5.5) up to the apex): centres on it covered.
    // - Right edge x − y = 4 (from the apex down to (9.5, 5.5)): centres on it not covered.
    // - The apex, on both, is excluded by the right edge: row 1 is empty.
    assert_triangle(
        [[5.5, 1.5], [9.5, 5.5], [1.5, 5.5]],
        &[
            "        ", //
            "        ", "    ##  ", "   #### ", "  ######",
        ],
    );
}

/// The square with corners at the centres of pixels (1, 1) and (7, 7), split along its
/// diagonal x = y, which also runs through centres.
const UPPER_RIGHT: Tri = [[1.5, 1.5], [7.5, 1.5], [7.5, 7.5]];
const LOWER_LEFT: Tri = [[1.5, 1.5], [7.5, 7.5], [1.5, 7.5]];

#[test]
fn edges_through_pixel_centres_upper_right_half() {
    // Top edge y = 1.5: included. Right edge x = 7.5 (running down): excluded, column 7 is
    // empty. The diagonal, from (7.5, 7.5) up to (1.5, 1.5), is a left edge here: its
    // centres (k, k) are covered. Rows 1..=6, px from py to 6.
    assert_triangle(
        UPPER_RIGHT,
        &[
            "       ", " ######", "  #####", "   ####", "    ###", "     ##", "      #",
        ],
    );
}

#[test]
fn edges_through_pixel_centres_lower_left_half() {
    // Left edge x = 1.5 (running up): included, column 1 is drawn. Bottom edge y = 7.5:
    // excluded, row 7 is empty. The diagonal, from (1.5, 1.5) down to (7.5, 7.5), is a right
    // edge here: its centres (k, k) are not covered. Rows 2..=6, px from 1 to py − 1.
    assert_triangle(
        LOWER_LEFT,
        &[
            "      ", "      ", " #    ", " ##   ", " ###  ", " #### ", " #####",
        ],
    );
}

#[test]
fn halves_sharing_a_diagonal_through_centres_tile_the_square_once() {
    // The two halves together: the diagonal's centres go to exactly one of them, so the union
    // is pixels 1..=6 × 1..=6 and MockDisplay (overdraw check on) sees no pixel twice.
    for (a, b) in [(UPPER_RIGHT, LOWER_LEFT), (LOWER_LEFT, UPPER_RIGHT)] {
        let mut display = MockDisplay::<BinaryColor>::new();
        let (stats, flush) = draw_into(&mut display, &[a, b]);
        assert_eq!(stats.rasterized, 2);
        assert_eq!(flush.pixels, 36);
        display.assert_pattern(&[
            "       ", " ######", " ######", " ######", " ######", " ######", " ######",
        ]);
    }
}

#[test]
fn one_pixel_triangle() {
    // Corners within pixel (2, 2), around its centre (2.5, 2.5): x + y = 5 < 5.25 and
    // x, y > 2.25. No other centre lies in the bounding box [2.25, 3]².
    assert_triangle(
        [[2.25, 2.25], [3.0, 2.25], [2.25, 3.0]],
        &["   ", "   ", "  #"],
    );
    // A pixel-sized right triangle with corners on pixel corners: (2.5, 2.5) is inside
    // (x + y = 5 < 6); (3.5, 2.5) and (2.5, 3.5) lie on the hypotenuse x + y = 6, a right
    // edge, so they are not covered: one pixel.
    assert_triangle([[2.0, 2.0], [4.0, 2.0], [2.0, 4.0]], &["   ", "   ", "  #"]);
    // A sub-pixel triangle whose left edge x = 2.5 (running up) passes through the centre
    // (2.5, 2.5), strictly inside the other two edges: covered.
    assert_triangle(
        [[2.5, 2.25], [2.75, 2.75], [2.5, 2.75]],
        &["   ", "   ", "  #"],
    );
}

#[test]
fn subpixel_triangle_covering_no_centre_draws_nothing() {
    // One subpixel (1/16) right of and below the centre (2.5, 2.5): it covers no centre.
    let tri = [[2.5625, 2.5625], [3.0, 2.5625], [2.5625, 3.0]];
    assert_triangle(tri, &[]);
    // The mirror of the last case above: the centre (2.5, 2.5) lies on the right edge x = 2.5
    // (running down), strictly inside the others: not covered.
    assert_triangle([[2.25, 2.25], [2.5, 2.25], [2.5, 2.75]], &[]);
    // Nothing is sent to the display at all.
    let mut display = MockDisplay::<BinaryColor>::new();
    let (_, flush) = draw_into(&mut display, &[tri]);
    assert_eq!(flush.pixels, 0);
    assert_eq!(flush.solid + flush.contiguous, 0);
}

#[test]
fn both_windings_give_the_same_pattern() {
    // Corners with arbitrary (non-grid) positions, once per winding: the same pixels.
    let cw = [[1.3, 0.7], [12.9, 3.1], [4.2, 11.6]];
    let ccw = [cw[0], cw[2], cw[1]];
    let a: MockDisplay<BinaryColor> = draw(cw);
    let b: MockDisplay<BinaryColor> = draw(ccw);
    a.assert_eq(&b);
    assert!(
        a.affected_area().size.width > 8,
        "the triangle must be drawn"
    );
}
