//! The seat's catapult pulse against its closed forms: lift-off time, the total momentum as the
//! pulse integral, the exit velocity of a stiff cushion from the rigid-body kinematics, the
//! phase times; independence of the communication steps; the state round trip.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use ejection_seat::seat::{Phase, Seat, SeatParams, G};
use ejection_seat::{start_params, SeatModel};
use fmu_shell::Model;
use std::f64::consts::PI;

/// Pulse integral of the net propulsive force from lift-off to `t` (no spine load), while the
/// catapult pushes: `int_{t0}^{t} (T(s) - W) ds` with `T = Tc (1 - cos(pi s / tr)) / 2` up to
/// `tr` and `Tc` after.
fn catapult_impulse(p: &SeatParams, t0: f64, t: f64) -> f64 {
    let (tc, tr, w) = (p.catapult_thrust, p.catapult_rise_time, p.system_weight());
    let om = PI / tr;
    // Antiderivative of T - W.
    let prim = |s: f64| {
        if s <= tr {
            0.5 * tc * (s - (om * s).sin() / om) - w * s
        } else {
            0.5 * tc * tr + tc * (s - tr) - w * s
        }
    };
    prim(t) - prim(t0)
}

/// Centre-of-mass position and velocity of seat and pelvis from lift-off, closed form.
fn rigid_kinematics(p: &SeatParams, t0: f64, t: f64) -> (f64, f64) {
    let m = p.seat_mass + p.occupant_mass;
    let (tc, tr, w) = (p.catapult_thrust, p.catapult_rise_time, p.system_weight());
    let om = PI / tr;
    let during_rise = |s: f64| {
        let d = s - t0;
        let v = (0.5 * tc - w) * d - 0.5 * tc / om * ((om * s).sin() - (om * t0).sin());
        let x = (0.5 * tc - w) * d * d / 2.0
            + 0.5 * tc / (om * om) * ((om * s).cos() - (om * t0).cos())
            + 0.5 * tc / om * (om * t0).sin() * d;
        (x / m, v / m)
    };
    if t <= tr {
        return during_rise(t);
    }
    let (xr, vr) = during_rise(tr);
    let a = (tc - w) / m;
    let d = t - tr;
    (xr + vr * d + 0.5 * a * d * d, vr + a * d)
}

fn run_to(seat: &mut Seat, t_end: f64, h: f64, hip_force: f64) {
    let n = (t_end / h).round() as usize;
    for _ in 0..n {
        seat.advance(h, hip_force).unwrap();
    }
}

/// A cheap deterministic sequence of numbers in [0, 1).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[test]
fn defaults_are_valid_and_are_the_model_descriptions_start_values() {
    let p = SeatParams::default();
    p.validate().unwrap();
    assert_eq!(start_params(), p);
    // The weight that the rails carry, and a lift-off before the end of the rise.
    assert!((p.system_weight() - (80.0 + 45.0 + 29.972_873_76) * G).abs() < 1e-9);
    assert!(p.lift_off_time().unwrap() < p.catapult_rise_time);
}

#[test]
fn thrust_profile_is_the_raised_cosine_then_the_plateau() {
    let p = SeatParams::default();
    let mut seat = Seat::new(p).unwrap();
    let h = 1e-3;
    let mut checked = 0;
    while seat.phase() != Phase::Rocket {
        let t = seat.time();
        let expected = if t < p.catapult_rise_time {
            0.5 * p.catapult_thrust * (1.0 - (PI * t / p.catapult_rise_time).cos())
        } else {
            p.catapult_thrust
        };
        assert!((seat.outputs().thrust - expected).abs() <= 1e-9 * p.catapult_thrust);
        seat.advance(h, 0.0).unwrap();
        checked += 1;
        assert!(checked < 10_000, "the stroke never ends");
    }
    assert!(checked > 100);
    assert_eq!(seat.outputs().thrust, p.rocket_thrust);
}

#[test]
fn lift_off_happens_when_the_thrust_reaches_the_weight() {
    let p = SeatParams::default();
    let t0 = p.lift_off_time().unwrap();
    let analytic =
        p.catapult_rise_time / PI * (1.0 - 2.0 * p.system_weight() / p.catapult_thrust).acos();
    assert_eq!(t0, analytic);
    for h in [1e-4, 7.3e-4, 5e-3] {
        let mut seat = Seat::new(p).unwrap();
        while seat.time() < t0 - h {
            seat.advance(h, 0.0).unwrap();
            assert_eq!(seat.phase(), Phase::Held);
            let o = seat.outputs();
            assert_eq!(
                (o.seat_velocity, o.seat_acceleration, o.hip_acceleration),
                (0.0, 0.0, 0.0)
            );
        }
        seat.advance(2.0 * h, 0.0).unwrap();
        assert_eq!(seat.phase(), Phase::Catapult);
        let found = seat.lift_off_time().unwrap();
        assert!(
            (found - t0).abs() < 1e-12,
            "h = {h}: lift-off at {found}, expected {t0}"
        );
    }
}

#[test]
fn momentum_is_the_pulse_integral_at_any_communication_steps() {
    let p = SeatParams::default();
    let t0 = p.lift_off_time().unwrap();
    let mut rng = Lcg(7);
    let mut seat = Seat::new(p).unwrap();
    let (hip_force, w) = (0.0, p.system_weight());
    let scale = p.catapult_thrust * 0.2;
    let mut worst: f64 = 0.0;
    let mut phases = Vec::new();
    while seat.time() < 0.5 {
        let h = 1e-5 + 2e-3 * rng.next();
        seat.advance(h, hip_force).unwrap();
        let t = seat.time();
        let expected = match (seat.phase(), seat.exit_time()) {
            (Phase::Held, _) => 0.0,
            (Phase::Catapult, _) => catapult_impulse(&p, t0, t),
            (phase, Some(te)) => {
                let burn = (t - te).min(p.rocket_burn_time);
                let rocket = (p.rocket_thrust - w) * burn;
                let after = if phase == Phase::Ballistic {
                    -w * (t - te - burn)
                } else {
                    0.0
                };
                catapult_impulse(&p, t0, te) + rocket + after
            }
            (phase, None) => panic!("{phase:?} without an exit time"),
        };
        worst = worst.max((seat.momentum() - expected).abs() / scale);
        if phases.last() != Some(&seat.phase()) {
            phases.push(seat.phase());
        }
    }
    assert_eq!(
        phases,
        [
            Phase::Held,
            Phase::Catapult,
            Phase::Rocket,
            Phase::Ballistic
        ]
    );
    assert!(
        worst < 1e-12,
        "momentum off the pulse integral by {worst:e} of 0.2 Tc s"
    );
}

#[test]
fn exit_velocity_of_a_stiff_cushion_is_the_rigid_closed_form() {
    // A stiff, well-damped cushion: seat and pelvis move together but for the cushion's static
    // compression under the plateau thrust, z = (m_o / M) (Tc - W) / k, which moves the seat
    // ahead of the centre of mass by (m_o / M) z.
    let mut p = SeatParams {
        cushion_stiffness: 1e8,
        ..SeatParams::default()
    };
    let mu = p.reduced_mass();
    p.cushion_damping = 2.0 * 0.5 * (p.cushion_stiffness * mu).sqrt();
    let m = p.seat_mass + p.occupant_mass;
    let t0 = p.lift_off_time().unwrap();
    let z = p.occupant_mass / m * (p.catapult_thrust - p.system_weight()) / p.cushion_stiffness;
    let target = p.catapult_stroke - p.occupant_mass / m * z;
    // x_cm(t) = target on the plateau: a quadratic in t - tr.
    let tr = p.catapult_rise_time;
    let (xr, vr) = rigid_kinematics(&p, t0, tr);
    let a = (p.catapult_thrust - p.system_weight()) / m;
    let d = (-vr + (vr * vr + 2.0 * a * (target - xr)).sqrt()) / a;
    let (t_exit, v_exit) = (tr + d, vr + a * d);
    let (x_check, _) = rigid_kinematics(&p, t0, t_exit);
    assert!((x_check - target).abs() < 1e-12);

    let mut seat = Seat::new(p).unwrap();
    run_to(&mut seat, 0.3, 1e-3, 0.0);
    let te = seat.exit_time().unwrap();
    let ve = seat.exit_velocity();
    assert!(
        (te - t_exit).abs() < 1e-12,
        "exit at {te}, closed form {t_exit}"
    );
    assert!(
        (ve - v_exit).abs() < 1e-11 * v_exit,
        "exit velocity {ve}, closed form {v_exit}"
    );
}

#[test]
fn default_exit_velocity_and_pulse_are_in_the_specified_range() {
    // The spine's mass rides on the pelvis in the coupled system; here (no spine) the seat
    // carries only its own and the occupant's inertia, so the exit velocity is a bound above
    // the coupled one. The seat's pulse reaches 15 to 19 g net within about 0.1 s.
    let p = SeatParams::default();
    let mut seat = Seat::new(p).unwrap();
    let mut peak: f64 = 0.0;
    while seat.exit_time().is_none() {
        seat.advance(1e-4, 0.0).unwrap();
        peak = peak.max(seat.outputs().seat_acceleration);
    }
    let v = seat.exit_velocity();
    assert!((18.0..21.0).contains(&v), "exit velocity {v}");
    let rigid = (p.catapult_thrust - p.system_weight()) / (p.seat_mass + p.occupant_mass) / G;
    assert!((15.0..21.0).contains(&rigid), "plateau {rigid} g");
    assert!(peak > rigid, "the cushion overshoots the rigid plateau");
}

#[test]
fn results_do_not_depend_on_the_communication_steps() {
    let p = SeatParams::default();
    let run = |steps: &mut dyn FnMut() -> f64| {
        let mut seat = Seat::new(p).unwrap();
        while seat.time() < 0.4 {
            let h = steps().min(0.4 - seat.time());
            if h <= 1e-15 {
                break;
            }
            seat.advance(h, 1500.0).unwrap();
        }
        seat
    };
    let a = run(&mut || 1e-4);
    let mut rng = Lcg(3);
    let b = run(&mut || 1e-6 + 3e-3 * rng.next());
    let c = run(&mut || 0.05);
    for s in [&b, &c] {
        assert!((s.time() - a.time()).abs() < 1e-12);
        assert!((s.exit_velocity() - a.exit_velocity()).abs() < 1e-9 * a.exit_velocity());
        assert!((s.exit_time().unwrap() - a.exit_time().unwrap()).abs() < 1e-11);
        let (oa, os) = (a.outputs(), s.outputs());
        assert!((oa.hip_acceleration - os.hip_acceleration).abs() < 1e-7 * 200.0);
        assert!((oa.seat_velocity - os.seat_velocity).abs() < 1e-9 * 50.0);
    }
}

#[test]
fn the_hip_load_acts_from_the_next_step_and_decelerates_the_pelvis() {
    let p = SeatParams::default();
    let mut model = SeatModel::instantiate();
    model.exit_initialization().unwrap();
    let mut free = Seat::new(p).unwrap();
    run_to(&mut free, 0.1, 1e-3, 0.0);
    for _ in 0..100 {
        model.step(1e-3).unwrap();
    }
    assert_eq!(model.seat(), &free);
    // Setting the input changes no output before the next step (no direct feed-through).
    let before = model.seat().outputs();
    model
        .set_f64(ejection_seat::description::vr::HIP_FORCE, &[5000.0])
        .unwrap();
    assert_eq!(model.seat().outputs(), before);
    model.step(1e-3).unwrap();
    free.advance(1e-3, 0.0).unwrap();
    let (loaded, unloaded) = (model.seat().outputs(), free.outputs());
    // The load's own share of the pelvis acceleration, -H / m_o, once it acts.
    let direct = (loaded.hip_acceleration - unloaded.hip_acceleration)
        - (loaded.cushion_force - unloaded.cushion_force) / p.occupant_mass;
    assert!((direct + 5000.0 / p.occupant_mass).abs() < 1e-9);
    // Momentum: the load's impulse over the step.
    let impulse = model.seat().momentum() - free.momentum();
    assert!((impulse + 5000.0 * 1e-3).abs() < 1e-9);
}

#[test]
fn state_round_trip_and_refusals() {
    let mut model = SeatModel::instantiate();
    model.exit_initialization().unwrap();
    for _ in 0..250 {
        model.step(1e-3).unwrap();
    }
    let mut bytes = Vec::new();
    model.encode_state(&mut bytes);
    let mut other = SeatModel::instantiate();
    other.decode_state(&bytes).unwrap();
    assert_eq!(other, model);
    for _ in 0..100 {
        model.step(1e-3).unwrap();
        other.step(1e-3).unwrap();
    }
    assert_eq!(other, model);
    let kept = other.clone();
    for n in 0..bytes.len() {
        assert!(other.decode_state(&bytes[..n]).is_err(), "truncated to {n}");
    }
    // A bad phase and an invalid parameter are refused too.
    let mut bad = bytes.clone();
    bad[1 + 8 * 15..1 + 8 * 16].copy_from_slice(&7.0f64.to_le_bytes());
    assert!(other.decode_state(&bad).unwrap_err().contains("phase"));
    let mut bad = bytes.clone();
    bad[1..9].copy_from_slice(&(-1.0f64).to_le_bytes());
    assert!(other.decode_state(&bad).unwrap_err().contains("seatMass"));
    assert_eq!(other, kept, "a refused state leaves the model unchanged");
}

#[test]
fn parameter_messages_name_the_range_and_refused_values_are_not_taken() {
    let mut model = SeatModel::instantiate();
    use ejection_seat::description::vr;
    let e = model.set_f64(vr::SEAT_MASS, &[0.0]).unwrap_err();
    assert_eq!(e, "seatMass must be > 0 kg, got 0");
    let e = model.set_f64(vr::CUSHION_DAMPING, &[-1.0]).unwrap_err();
    assert_eq!(e, "cushionDamping must be >= 0 N.s/m, got -1");
    let e = model
        .set_f64(vr::ROCKET_BURN_TIME, &[f64::INFINITY])
        .unwrap_err();
    assert_eq!(e, "rocketBurnTime must be >= 0 s, got inf");
    assert_eq!(model.seat().params(), &SeatParams::default());
    model.set_f64(vr::ROCKET_BURN_TIME, &[0.0]).unwrap();
    model.exit_initialization().unwrap();
    while model.seat().exit_time().is_none() {
        model.step(1e-3).unwrap();
    }
    model.step(1e-3).unwrap();
    assert_eq!(
        model.seat().phase(),
        Phase::Ballistic,
        "no rocket: ballistic at the exit"
    );
    assert!(model.set_f64(vr::SEAT_ACCELERATION, &[1.0]).is_err());
}
