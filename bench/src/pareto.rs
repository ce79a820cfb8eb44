//! The Pareto front of configurations: those for which no other configuration has a lower
//! error without costing more.
//!
//! A point has one or more costs (instructions or time per frame; memory) and an error.
//! Point `a` dominates `b` when
//!
//! - `a`'s error is lower and none of `a`'s costs exceeds `b`'s by more than that cost's
//!   relative tolerance (a measured time within the noise counts as the same cost), or
//! - the errors are equal, no cost of `a` is higher and one is lower by more than its
//!   tolerance.
//!
//! With zero tolerances this is plain Pareto dominance. The relation is acyclic (along a
//! chain the error never rises, so a cycle would have equal errors throughout, where the
//! relation is a part of plain dominance, a strict order), so every non-empty set has a
//! non-empty front. With tolerances it is not transitive: `a` may dominate `b` and `b`
//! dominate `c` while `a` does not dominate `c` (costs more than the tolerance apart).

/// A configuration as the front sees it.
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    /// Costs, all to be minimized.
    pub costs: Vec<f64>,
    /// Error, to be minimized.
    pub error: f64,
}

impl Point {
    /// A point with one cost.
    pub fn new(cost: f64, error: f64) -> Point {
        Point {
            costs: vec![cost],
            error,
        }
    }
}

/// Whether `a` dominates `b`; `tolerance[i]` is the relative tolerance of cost `i` (missing
/// entries are 0).
pub fn dominates(a: &Point, b: &Point, tolerance: &[f64]) -> bool {
    let tol = |i: usize| tolerance.get(i).copied().unwrap_or(0.0);
    if a.error < b.error {
        a.costs
            .iter()
            .zip(&b.costs)
            .enumerate()
            .all(|(i, (ca, cb))| *ca <= cb * (1.0 + tol(i)))
    } else if a.error == b.error {
        let no_worse = a.costs.iter().zip(&b.costs).all(|(ca, cb)| ca <= cb);
        let better = a
            .costs
            .iter()
            .zip(&b.costs)
            .enumerate()
            .any(|(i, (ca, cb))| *ca < cb * (1.0 - tol(i)));
        no_worse && better
    } else {
        false
    }
}

/// For each point, whether it is on the front (dominated by no other point).
pub fn front(points: &[Point], tolerance: &[f64]) -> Vec<bool> {
    points
        .iter()
        .map(|p| !points.iter().any(|q| dominates(q, p, tolerance)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_made_front() {
        // cost, error:       on the front?
        let pts = [
            Point::new(1.0, 10.0), // yes: cheapest
            Point::new(2.0, 5.0),  // yes
            Point::new(2.5, 6.0),  // no: (2, 5) is cheaper and better
            Point::new(3.0, 1.0),  // yes: most accurate
            Point::new(4.0, 1.0),  // no: same error, dearer than (3, 1)
            Point::new(5.0, 0.5),  // yes: better still
            Point::new(0.5, 20.0), // yes: cheapest of all
        ];
        assert_eq!(
            front(&pts, &[]),
            vec![true, true, false, true, false, true, true]
        );
    }

    #[test]
    fn equal_points_are_both_on_the_front() {
        let pts = [Point::new(1.0, 1.0), Point::new(1.0, 1.0)];
        assert_eq!(front(&pts, &[]), vec![true, true]);
    }

    #[test]
    fn tolerance_treats_close_costs_as_equal() {
        // 1.02 is within 5 % of 1.0: the more accurate point dominates the cheaper one.
        let pts = [Point::new(1.0, 2.0), Point::new(1.02, 1.0)];
        assert_eq!(front(&pts, &[]), vec![true, true]);
        assert_eq!(front(&pts, &[0.05]), vec![false, true]);
        // 1.2 is not.
        let pts = [Point::new(1.0, 2.0), Point::new(1.2, 1.0)];
        assert_eq!(front(&pts, &[0.05]), vec![true, true]);
        // At equal error, a cost within the tolerance is no better.
        let pts = [Point::new(1.0, 1.0), Point::new(1.03, 1.0)];
        assert_eq!(front(&pts, &[]), vec![true, false]);
        assert_eq!(front(&pts, &[0.05]), vec![true, true]);
        assert_eq!(front(&pts, &[0.02]), vec![true, false]);
    }

    #[test]
    fn tolerance_is_not_transitive() {
        // Each point is within 5 % of the next dearer one and more accurate: each dominates
        // the one before it, but the last does not dominate the first.
        let (a, b, c) = (
            Point::new(1.0, 3.0),
            Point::new(1.04, 2.0),
            Point::new(1.08, 1.0),
        );
        let tol = [0.05];
        assert!(dominates(&b, &a, &tol) && dominates(&c, &b, &tol));
        assert!(!dominates(&c, &a, &tol));
        assert_eq!(front(&[a, b, c], &tol), vec![false, false, true]);
    }

    #[test]
    fn several_costs() {
        // (time, memory): the second is as fast and more accurate but needs more memory.
        let a = Point {
            costs: vec![1.0, 100.0],
            error: 2.0,
        };
        let b = Point {
            costs: vec![1.0, 200.0],
            error: 1.0,
        };
        assert_eq!(front(&[a.clone(), b.clone()], &[]), vec![true, true]);
        // On time alone, b dominates.
        let (a1, b1) = (Point::new(1.0, 2.0), Point::new(1.0, 1.0));
        assert_eq!(front(&[a1, b1], &[]), vec![false, true]);
        // With memory equal, b dominates too.
        let c = Point {
            costs: vec![1.0, 100.0],
            error: 1.0,
        };
        assert_eq!(front(&[a, c], &[]), vec![false, true]);
    }

    #[test]
    fn front_is_never_empty() {
        // Pseudo-random points with ties and a tolerance: some point always survives.
        let mut s = 12345u32;
        let mut next = || {
            s = s.wrapping_mul(1_103_515_245).wrapping_add(12345);
            f64::from((s >> 16) % 8)
        };
        for _ in 0..200 {
            let pts: Vec<Point> = (0..6)
                .map(|_| Point {
                    costs: vec![1.0 + next(), 1.0 + next()],
                    error: next(),
                })
                .collect();
            assert!(front(&pts, &[0.2, 0.0]).iter().any(|&x| x));
        }
    }
}
