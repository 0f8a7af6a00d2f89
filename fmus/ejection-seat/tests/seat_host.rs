//! The packaged EjectionSeat FMUs (FMI 2.0 and 3.0) loaded through the `fmi` crate, as a host
//! loads them, and stepped at random communication steps with a changing hip load: every output
//! at every communication point equals the physics core's, fed the same steps and loads.
//!
//! The FMUs come from `cargo xtask fmu`; without them the tests say so and return (see
//! `fmus/common/host.rs`, the helpers these host tests share).

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use ejection_seat::seat::{Seat, SeatParams};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation as _, Common as _};
use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::{Common as _, Fmi3Model as _, GetSet as _};

#[path = "../../common/host.rs"]
mod host;
use host::{do_step3, fmu, vr2, vr3, Lcg};

const REALS: [&str; 13] = [
    "hipAcceleration",
    "seatAcceleration",
    "seatVelocity",
    "seatDisplacement",
    "stroke",
    "hipVelocity",
    "hipDisplacement",
    "cushionCompression",
    "cushionForce",
    "thrust",
    "liftOffTime",
    "exitTime",
    "exitVelocity",
];

fn expected(seat: &Seat) -> [f64; 13] {
    let o = seat.outputs();
    [
        o.hip_acceleration,
        o.seat_acceleration,
        o.seat_velocity,
        o.seat_displacement,
        o.stroke,
        o.hip_velocity,
        o.hip_displacement,
        o.cushion_compression,
        o.cushion_force,
        o.thrust,
        seat.lift_off_time().unwrap_or(0.0),
        seat.exit_time().unwrap_or(0.0),
        seat.exit_velocity(),
    ]
}

/// Random communication steps and a hip load that changes at every point.
fn schedule() -> Vec<(f64, f64)> {
    let mut rng = Lcg::new(5);
    let mut t = 0.0;
    let mut out = Vec::new();
    while t < 0.5 {
        let h = 1e-5 + 4e-3 * rng.next();
        let load = if t > 0.03 { 6000.0 * rng.next() } else { 0.0 };
        out.push((h, load));
        t += h;
    }
    out
}

fn check(step: usize, got: &[f64], phase: i64, seat: &Seat) {
    let want = expected(seat);
    for ((name, g), w) in REALS.iter().zip(got).zip(want) {
        assert_eq!(
            g.to_bits(),
            w.to_bits(),
            "{name} after step {step}: {g} vs {w}"
        );
    }
    assert_eq!(phase, seat.phase() as i64, "phase after step {step}");
}

#[test]
fn fmi2_fmu_steps_as_the_core() {
    let Some(path) = fmu("2.0", "EjectionSeat") else {
        return;
    };
    let import: Fmi2Import = fmi::import::from_path(&path).unwrap();
    let vr = |name: &str| vr2(&import, name);
    let vrs: Vec<u32> = REALS.iter().map(|n| vr(n)).collect();
    let (hip, phase_vr) = (vr("hipForce"), vr("phase"));
    let mut inst = import.instantiate_cs("seat2", false, false).unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    let mut seat = Seat::new(SeatParams::default()).unwrap();
    let mut t = 0.0;
    let mut phases = std::collections::BTreeSet::new();
    for (k, (h, load)) in schedule().into_iter().enumerate() {
        inst.set_real(&[hip], &[load]).unwrap();
        inst.do_step(t, h, true).unwrap();
        seat.advance(h, load).unwrap();
        t += h;
        let mut got = vec![0.0; vrs.len()];
        inst.get_real(&vrs, &mut got).unwrap();
        let mut phase = [0];
        inst.get_integer(&[phase_vr], &mut phase).unwrap();
        check(k, &got, i64::from(phase[0]), &seat);
        phases.insert(phase[0]);
    }
    assert_eq!(phases.len(), 4, "every phase is visited: {phases:?}");
}

#[test]
fn fmi3_fmu_steps_as_the_core() {
    let Some(path) = fmu("3.0", "EjectionSeat") else {
        return;
    };
    let import: Fmi3Import = fmi::import::from_path(&path).unwrap();
    let vr = |name: &str| vr3(&import, name);
    let vrs: Vec<u32> = REALS.iter().map(|n| vr(n)).collect();
    let (hip, phase_vr) = (vr("hipForce"), vr("phase"));
    let mut inst = import
        .instantiate_cs("seat3", false, false, false, false, &[])
        .unwrap();
    inst.enter_initialization_mode(None, 0.0, None).unwrap();
    inst.exit_initialization_mode().unwrap();
    let mut seat = Seat::new(SeatParams::default()).unwrap();
    let mut t = 0.0;
    for (k, (h, load)) in schedule().into_iter().enumerate() {
        inst.set_float64(&[hip], &[load]).unwrap();
        let flags = do_step3(&mut inst, t, h).unwrap();
        assert!(!flags.terminate && !flags.early_return);
        seat.advance(h, load).unwrap();
        t += h;
        let mut got = vec![0.0; vrs.len()];
        inst.get_float64(&vrs, &mut got).unwrap();
        let mut phase = [0];
        inst.get_int32(&[phase_vr], &mut phase).unwrap();
        check(k, &got, i64::from(phase[0]), &seat);
    }
}
