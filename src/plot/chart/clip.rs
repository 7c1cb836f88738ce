//! Clipping to the plot area: segments (Liang-Barsky) and polylines, cut
//! into the runs of connected pieces inside.

use std::ops::Range;

/// The polyline through `points` clipped to `x` x `y`, as the runs of
/// connected pieces inside.
pub(super) fn clipped_runs(
    points: &[(f64, f64)],
    x: &Range<f64>,
    y: &Range<f64>,
) -> Vec<Vec<(f64, f64)>> {
    let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
    // Whether the last run ends at the previous point itself.
    let mut open = false;
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        match clip(a, b, x, y) {
            Some((t0, t1)) => {
                let at = |t: f64| (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
                if !(open && t0 == 0.0) {
                    runs.push(vec![if t0 == 0.0 { a } else { at(t0) }]);
                }
                let run = runs.last_mut().expect("a run was just pushed");
                if t1 == 1.0 {
                    run.push(b);
                } else {
                    run.push(at(t1));
                }
                open = t1 == 1.0;
            }
            None => open = false,
        }
    }
    runs
}

/// Whether `p` lies in the closed rectangle `x` x `y`.
pub(super) fn within(p: (f64, f64), x: &Range<f64>, y: &Range<f64>) -> bool {
    (x.start..=x.end).contains(&p.0) && (y.start..=y.end).contains(&p.1)
}

/// Clips the segment from `a` to `b` to the rectangle `x` x `y`
/// (Liang-Barsky): the parameters `(t0, t1)`, 0 <= t0 <= t1 <= 1, of the
/// part inside, `None` if none is. The point at t is a + t (b - a); t0 is
/// exactly 0 and t1 exactly 1 where an end is inside.
pub(super) fn clip(
    a: (f64, f64),
    b: (f64, f64),
    x: &Range<f64>,
    y: &Range<f64>,
) -> Option<(f64, f64)> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    // Inside the boundary k if p t <= q.
    for (p, q) in [
        (-dx, a.0 - x.start),
        (dx, x.end - a.0),
        (-dy, a.1 - y.start),
        (dy, y.end - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    (t0 <= t1).then_some((t0, t1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clipping_keeps_inner_segments_and_cuts_crossing_ones() {
        let (x, y) = (0.0..1.0, 0.0..1.0);
        assert_eq!(clip((0.2, 0.2), (0.8, 0.8), &x, &y), Some((0.0, 1.0)));
        assert_eq!(clip((-1.0, 0.5), (3.0, 0.5), &x, &y), Some((0.25, 0.5)));
        assert_eq!(clip((2.0, 2.0), (3.0, 3.0), &x, &y), None);
        assert_eq!(clip((-1.0, 0.5), (0.5, 2.0), &x, &y), None);
        // Up, out and back in: two runs, the inner ends kept exactly.
        let points = [(0.1, 0.1), (0.5, 2.0), (0.9, 0.1), (0.95, 0.2)];
        let runs = clipped_runs(&points, &x, &y);
        assert_eq!(runs.len(), 2);
        assert_eq!(runs[0][0], (0.1, 0.1));
        assert_eq!(runs[1].len(), 3);
        assert_eq!(runs[1][1..], [(0.9, 0.1), (0.95, 0.2)]);
    }
}
