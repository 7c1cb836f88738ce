//! The steady model's first-order shapes over one period, as a strobe:
//! the same frames ([`StrobeFrame`]) and the same picture as the
//! time-domain model's ([`crate::plot::swim_strobe`]), for a point of a
//! steady map.
//!
//! With every first-order field `X(x, t) = Re(X^ e^(i w t))`
//! ([`crate::beam::harmonic`]), at time `t` the head centre is at
//! `(U t, Re(Y_h e^(i w t)))` with angle `Re(theta e^(i w t))`, and a tail's
//! centreline at body coordinate `x` (on `[a_h, a_h + l_A]` for tail A,
//! `[-a_h - l_B, -a_h]` for tail B) is at `(x + U t, Re(Y^(x) e^(i w t)))`,
//! `Y^` the lateral deflection of [`crate::beam::BeamSolution::state`] (the
//! head's motion included, the tail clamped to it). The mean drift `U t` is
//! the second-order velocity of [`crate::swim::steady`]; the lengths along
//! the tails are those of the straight robot (first order: no
//! foreshortening). Body frame: x along the axis, y in the beat plane.

use super::StrobeFrame;
use crate::beam::BeamSolution;
use crate::error::{Error, Result};
use crate::robot::Robot;
use crate::swim::{SteadyModel, SteadyParams, SteadySolution};
use nalgebra::Vector2;
use num_complex::Complex64 as C;

/// Nodes drawn along each tail.
pub const STEADY_STROBE_NODES: usize = 41;

/// The steady model's solution at one frequency and its shapes over one
/// period.
#[derive(Debug, Clone)]
pub struct SteadyStrobe {
    /// The solution (with the tails' shapes).
    pub solution: SteadySolution,
    /// The instants `t_k = k / (n f)`, `k = 0 .. n - 1`, of one period.
    pub frames: Vec<StrobeFrame>,
    /// The head centre at each frame `(t, position)` (m).
    pub path: Vec<(f64, Vector2<f64>)>,
    /// The head's semi-axes (m), for the picture.
    pub head_semi_axes_m: (f64, f64),
}

/// The strobe of `robot` at `frequency_hz` under the steady model with
/// `params`, at `instants` instants of one period (in `[2, 10000]`), each
/// tail at `nodes` nodes (in `[2, 10000]`).
///
/// # Errors
/// A robot, frequency or count the model refuses (input errors naming
/// `instants` or `nodes`), or a failed solve.
pub fn steady_strobe(
    robot: &Robot,
    params: SteadyParams,
    frequency_hz: f64,
    (instants, nodes): (usize, usize),
) -> Result<SteadyStrobe> {
    crate::error::require_count("instants", instants, 2, 10_000)?;
    crate::error::require_count("nodes", nodes, 2, 10_000)?;
    let swimmer = robot.swimmer()?;
    let model = SteadyModel::new(&swimmer, params)?;
    let solution = model.solve(frequency_hz)?;
    let omega = 2.0 * std::f64::consts::PI * frequency_hz;
    let tails: Vec<(&'static str, &BeamSolution)> =
        [("A", &solution.shape_a), ("B", &solution.shape_b)]
            .into_iter()
            .filter_map(|(name, s)| s.as_deref().map(|s| (name, s)))
            .collect();
    let samples: Vec<(&'static str, Vec<(f64, C)>)> = tails
        .iter()
        .map(|(name, s)| (*name, deflections(s, nodes)))
        .collect();
    let mut frames = Vec::with_capacity(instants);
    let mut path = Vec::with_capacity(instants);
    for k in 0..instants {
        let t = k as f64 / (instants as f64 * frequency_hz);
        let phase = C::from_polar(1.0, omega * t);
        let drift = solution.velocity * t;
        let centre = Vector2::new(drift, (solution.head_lateral * phase).re);
        let angle = (solution.head_angle * phase).re;
        let tails = samples
            .iter()
            .map(|(name, s)| {
                let line = s
                    .iter()
                    .map(|(x, y)| Vector2::new(x + drift, (y * phase).re));
                (*name, line.collect())
            })
            .collect();
        frames.push(StrobeFrame {
            time: t,
            head: (centre, angle),
            tails,
        });
        path.push((t, centre));
    }
    check_finite(&frames)?;
    let head = &swimmer.head;
    Ok(SteadyStrobe {
        solution,
        frames,
        path,
        head_semi_axes_m: (head.semi_major, head.semi_minor),
    })
}

/// The complex lateral deflection `Y^` at `nodes` equally spaced points of
/// the tail `shape`, from its joint to its tip, with their `x`.
fn deflections(shape: &BeamSolution, nodes: usize) -> Vec<(f64, C)> {
    let (x0, x1) = shape.interval();
    let (from, to) = match shape.joint() {
        crate::beam::End::Lower => (x0, x1),
        crate::beam::End::Upper => (x1, x0),
    };
    (0..nodes)
        .map(|i| {
            let x = from + (to - from) * i as f64 / (nodes - 1) as f64;
            (x, shape.state(x)[0])
        })
        .collect()
}

/// `NonFinite` if a frame holds a NaN or infinite coordinate.
fn check_finite(frames: &[StrobeFrame]) -> Result<()> {
    let finite = frames.iter().all(|f| {
        f.head.0.iter().all(|v| v.is_finite())
            && f.head.1.is_finite()
            && f.tails
                .iter()
                .all(|(_, n)| n.iter().all(|p| p.iter().all(|v| v.is_finite())))
    });
    if finite {
        Ok(())
    } else {
        Err(Error::NonFinite {
            quantity: "steady strobe".into(),
            context: "a tail shape or the head's motion".into(),
        })
    }
}

/// The strobe picture of `strobe` (`plot` feature): the shapes over one
/// period, the head and its path, titled with the frequency, the velocity
/// and the head's angle amplitude.
///
/// # Errors
/// As [`crate::plot::swim_strobe`].
#[cfg(feature = "plot")]
pub fn draw_steady_strobe<'a>(
    file: impl Into<crate::plot::PictureFile<'a>>,
    strobe: &SteadyStrobe,
) -> Result<()> {
    let s = &strobe.solution;
    let title = format!(
        "steady model (first order), {} Hz: {:.3} µm/s, head angle amplitude {:.3} rad",
        s.frequency,
        s.velocity * 1e6,
        s.head_angle.norm()
    );
    let axes = strobe.head_semi_axes_m;
    super::strobe_picture(file, &strobe.frames, axes, &strobe.path, &title)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn strobe(instants: usize, nodes: usize) -> SteadyStrobe {
        steady_strobe(
            &Robot::default(),
            SteadyParams::default(),
            3.0,
            (instants, nodes),
        )
        .unwrap()
    }

    #[test]
    fn each_tail_is_clamped_to_the_head_at_every_instant() {
        let s = strobe(16, 41);
        let a_h = Robot::default().swimmer().unwrap().head.semi_major;
        for f in &s.frames {
            let (centre, angle) = f.head;
            for (name, nodes) in &f.tails {
                let x_j = if *name == "A" { a_h } else { -a_h };
                let joint = nodes[0];
                // First order: the joint sits at Y_h + theta x_j.
                let y = centre.y + angle * x_j;
                assert!(
                    (joint.y - y).abs() < 1e-9 * a_h,
                    "{name}: {} vs {y}",
                    joint.y
                );
                assert!((joint.x - centre.x - x_j).abs() < 1e-15);
            }
        }
    }

    /// The mean thrust of each tail recomputed from the drawn shapes alone
    /// (`(zeta_n - zeta_t)` times the period and length average of
    /// `dY/dt dY/dx`, by central differences over the frames and nodes)
    /// against the model's: the frames carry the model's shapes and phases.
    #[test]
    fn the_drawn_shapes_carry_the_models_thrust() {
        let (n, m) = (128, 2001);
        let s = strobe(n, m);
        let sw = Robot::default().swimmer().unwrap();
        let period = 1.0 / s.solution.frequency;
        let dt = period / n as f64;
        for (k, thrust) in [(0, s.solution.thrust_a), (1, s.solution.thrust_b)] {
            let tail = k;
            let t = [&sw.tail_a, &sw.tail_b][k].as_ref().unwrap();
            let c = crate::hydro::RftCoefficients::new(t.length, t.radius, sw.viscosity).unwrap();
            let mut sum = 0.0;
            for i in 0..n {
                let (prev, next) = ((i + n - 1) % n, (i + 1) % n);
                let line = |f: usize| &s.frames[f].tails[tail].1;
                let here = line(i);
                for j in 1..m - 1 {
                    let dy_dt = (line(next)[j].y - line(prev)[j].y) / (2.0 * dt);
                    let dx = here[j + 1].x - here[j - 1].x;
                    let dy_dx = (here[j + 1].y - here[j - 1].y) / dx;
                    sum += dy_dt * dy_dx * dx.abs() / 2.0;
                }
            }
            let drawn = (c.normal - c.tangential) * sum / n as f64;
            let rel = (drawn - thrust).abs() / thrust.abs();
            assert!(rel < 2e-3, "tail {k}: {drawn} vs {thrust} ({rel:e})");
        }
    }

    #[test]
    fn bad_counts_are_refused_by_name() {
        let e =
            steady_strobe(&Robot::default(), SteadyParams::default(), 3.0, (1, 41)).unwrap_err();
        assert!(e.to_string().contains("instants"), "{e}");
        let e =
            steady_strobe(&Robot::default(), SteadyParams::default(), 3.0, (16, 1)).unwrap_err();
        assert!(e.to_string().contains("nodes"), "{e}");
    }
}
