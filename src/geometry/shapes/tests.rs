//! Unit tests of the shapes' private helpers (the generators are tested from `tests/shapes.rs`).

extern crate std;
use super::*;

/// `unit` keeps the documented zero (no generator passes it one, so only this test reaches
/// that branch) and scales other vectors to length 1.
#[test]
fn unit_keeps_zero_and_normalizes_the_rest() {
    assert_eq!(unit([0.0; 3]), [0.0; 3]);
    assert_eq!(unit([-0.0, 0.0, -0.0]).map(f32::abs), [0.0; 3]);
    for p in [
        [3.0f32, 0.0, 4.0],
        [0.0, -2.5, 0.0],
        [1e-3, 2e-3, -2e-3],
        [300.0, -400.0, 1200.0],
    ] {
        let l = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        let u = unit(p);
        for k in 0..3 {
            assert!((u[k] - p[k] / l).abs() < 1e-5, "{p:?} -> {u:?}");
        }
    }
}
