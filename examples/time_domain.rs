//! The time-domain (geometrically nonlinear) model from the library: one
//! robot swum to its periodic state, next to the steady model.
//!
//! `cargo run --release --example time_domain`

use std::f64::consts::FRAC_PI_2;
use twotail::magnet::{DriveSignal, IdealField};
use twotail::swim::time_domain::{
    PeriodicParams, TimeDomainModel, TimeDomainParams, periodic_state, start_from_steady,
};
use twotail::swim::{SteadyModel, SteadyParams};
use twotail::{BeamModel, Robot};

fn main() -> twotail::Result<()> {
    // The paper's robot with a head thirty times more magnetic: the head
    // rocks by about 0.6 rad, far outside the linear regime.
    let mut robot = Robot::default();
    robot.head.magnetic_moment_a_m2 *= 30.0;
    let swimmer = robot.swimmer()?;
    let f = 2.0;
    let steady = SteadyModel::new(
        &swimmer,
        SteadyParams {
            beam: BeamModel::EulerBernoulli,
            ..SteadyParams::default()
        },
    )?
    .solve(f)?;

    // The ideal field of docs/model.md section 3, mean direction +y: the robot's
    // axis lies along it (heading pi/2 from the lab x axis).
    let field = IdealField {
        magnitude: swimmer.field,
        signal: DriveSignal {
            frequency: f,
            swing: swimmer.swing,
            heading: 0.0,
        },
    };
    let model = TimeDomainModel::new(&swimmer, TimeDomainParams::default(), &field)?;
    let q0 = start_from_steady(&model, &steady, FRAC_PI_2);
    let run = periodic_state(
        &model,
        q0,
        FRAC_PI_2,
        &PeriodicParams {
            frequency: f,
            ..PeriodicParams::default()
        },
    )?;
    println!(
        "{f} Hz: time domain {:.3} um/s (head {:.3} rad), steady model {:.3} um/s (head {:.3} rad); {} periods, {} steps",
        run.mean_velocity * 1e6,
        run.head_angle_amplitude,
        steady.velocity * 1e6,
        steady.head_angle.norm(),
        run.periods,
        run.info.steps
    );
    Ok(())
}
