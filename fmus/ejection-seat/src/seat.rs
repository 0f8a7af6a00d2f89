//! The ejection seat's physics: safe Rust, no FMI types.
//!
//! Two bodies move along the rails (positive upward): the seat (mass `m_s`) and the occupant's
//! pelvis (mass `m_o`: what of the occupant moves with the pelvis, *without* the spine, whose
//! mass `rho A L` the spine model carries and whose load reaches the pelvis as `hipForce`). The
//! seat cushion between seat pan and pelvis is a spring `k` and a damper `c`.
//!
//! Everything is measured from the 1 g rest state, as in the spine model (which has no gravity
//! either): displacements and velocities from rest, accelerations kinematic (0 at rest), forces
//! beyond their rest values. At rest the rails' stop carries the weight `W = (m_s + m_o + m_spine)
//! g`, the cushion carries `(m_o + m_spine) g` and the spine `m_spine g`; those rest loads cancel
//! out of the equations, so the propulsive force enters as `thrust - W`:
//!
//! ```text
//!   m_s x_s'' = T(t) - W - F_c,           F_c = k (x_s - x_p) + c (x_s' - x_p')
//!   m_o x_p'' = F_c - H                   H = hipForce (spine load beyond rest, compression > 0)
//! ```
//!
//! Phases: `Held` on the stop until the catapult thrust exceeds the weight and the cushion
//! load (`T - W - F_c > 0`); `Catapult` until the seat has travelled the stroke; `Rocket`
//! (sustainer thrust for the burn time, if any); `Ballistic` (no thrust: the net force is `-W`,
//! the occupant falls freely with the seat). The catapult thrust is prescribed in time:
//!
//! ```text
//!   T(t) = T_c (1 - cos(pi t / t_r)) / 2   for t < t_r,    T_c afterwards (until the stroke ends),
//! ```
//!
//! smooth (C1) from 0 at the firing time t = 0. While the bodies are at rest the seat lifts off
//! at `t_0 = (t_r / pi) acos(1 - 2 W / T_c)`, and from then on the total momentum is the pulse
//! integral: `m_s x_s' + m_o x_p' = int_{t_0}^t (T - W - H) dt`. The exit velocity (the seat's
//! velocity at the end of the stroke) is not a parameter: it follows from the thrust, the
//! masses and the stroke.
//!
//! The integrator is the classical fourth-order Runge-Kutta method on sub-steps of at most
//! [`SeatParams::internal_step_size`] (a few thousandths of the cushion's period and damping time),
//! each communication step split into equal sub-steps; the phase changes are located inside a
//! sub-step by bisection on the sub-step length (to rounding), the rocket's burn-out exactly. The
//! spine's load `H` is held over each communication step at the value set before it.

use std::f64::consts::PI;
use std::fmt;

/// Standard gravity in m/s2.
pub const G: f64 = 9.80665;

/// Upper bound of the sub-step in s, whatever the cushion.
pub const MAX_SUB_STEP: f64 = 1e-5;
/// Sub-step bound as a fraction of the cushion's time scales `1/omega` and `mu/c`.
const SUB_STEP_FRACTION: f64 = 0.02;

/// Parameters of the seat, its occupant and the propulsion (SI units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SeatParams {
    /// Mass of the seat (structure, survival kit, catapult's moving tube), kg.
    pub seat_mass: f64,
    /// Mass of the occupant moving with the pelvis, without the spine (legs, pelvis, arms), kg.
    pub occupant_mass: f64,
    /// Mass of the spine model (`rho A L` of the spine FMU), kg: only its weight enters here.
    pub spine_mass: f64,
    /// Seat cushion stiffness, N/m.
    pub cushion_stiffness: f64,
    /// Seat cushion damping, N s/m.
    pub cushion_damping: f64,
    /// Catapult thrust at the end of its rise (absolute, not net of weight), N.
    pub catapult_thrust: f64,
    /// Rise time of the catapult thrust, s.
    pub catapult_rise_time: f64,
    /// Stroke of the catapult: seat travel until separation, m.
    pub catapult_stroke: f64,
    /// Rocket sustainer thrust (absolute), N.
    pub rocket_thrust: f64,
    /// Rocket burn time from the end of the stroke, s (0: no rocket).
    pub rocket_burn_time: f64,
}

impl Default for SeatParams {
    /// The defaults of the model description: an ACES-II-like seat; about 16 g of net
    /// catapult acceleration and 18 m/s at the end of a 1.07 m stroke with the spine's mass.
    fn default() -> Self {
        SeatParams {
            seat_mass: 80.0,
            occupant_mass: 45.0,
            spine_mass: 29.972_873_76,
            cushion_stiffness: 4.0e5,
            cushion_damping: 2.0e3,
            catapult_thrust: 26_300.0,
            catapult_rise_time: 0.1,
            catapult_stroke: 1.07,
            rocket_thrust: 20_000.0,
            rocket_burn_time: 0.25,
        }
    }
}

/// A parameter out of its range; the message names it and the range.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamError {
    pub parameter: &'static str,
    message: String,
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for ParamError {}

fn check(
    parameter: &'static str,
    value: f64,
    positive: bool,
    unit: &str,
) -> Result<(), ParamError> {
    let ok = value.is_finite() && if positive { value > 0.0 } else { value >= 0.0 };
    if ok {
        return Ok(());
    }
    let rel = if positive { ">" } else { ">=" };
    Err(ParamError {
        parameter,
        message: format!("{parameter} must be {rel} 0 {unit}, got {value}"),
    })
}

impl SeatParams {
    /// Every parameter finite and in its range (masses, stiffness, catapult > 0; the
    /// spine's mass, damping and rocket >= 0).
    pub fn validate(&self) -> Result<(), ParamError> {
        check("seatMass", self.seat_mass, true, "kg")?;
        check("occupantMass", self.occupant_mass, true, "kg")?;
        check("spineMass", self.spine_mass, false, "kg")?;
        check("cushionStiffness", self.cushion_stiffness, true, "N/m")?;
        check("cushionDamping", self.cushion_damping, false, "N.s/m")?;
        check("catapultThrust", self.catapult_thrust, true, "N")?;
        check("catapultRiseTime", self.catapult_rise_time, true, "s")?;
        check("catapultStroke", self.catapult_stroke, true, "m")?;
        check("rocketThrust", self.rocket_thrust, false, "N")?;
        check("rocketBurnTime", self.rocket_burn_time, false, "s")?;
        Ok(())
    }

    /// Weight carried by the rails' stop at rest, N.
    pub fn system_weight(&self) -> f64 {
        (self.seat_mass + self.occupant_mass + self.spine_mass) * G
    }

    /// Reduced mass of seat and pelvis on the cushion, kg.
    pub fn reduced_mass(&self) -> f64 {
        self.seat_mass * self.occupant_mass / (self.seat_mass + self.occupant_mass)
    }

    /// Natural frequency of seat and pelvis on the cushion, rad/s.
    pub fn cushion_frequency(&self) -> f64 {
        (self.cushion_stiffness / self.reduced_mass()).sqrt()
    }

    /// Catapult thrust at time `t` after firing (ignoring the end of the stroke), N.
    pub fn catapult_thrust_at(&self, t: f64) -> f64 {
        if t <= 0.0 {
            0.0
        } else if t < self.catapult_rise_time {
            0.5 * self.catapult_thrust * (1.0 - (PI * t / self.catapult_rise_time).cos())
        } else {
            self.catapult_thrust
        }
    }

    /// Lift-off time from rest with no spine load: where the thrust reaches the weight (None
    /// if it never does).
    pub fn lift_off_time(&self) -> Option<f64> {
        let ratio = self.system_weight() / self.catapult_thrust;
        (ratio < 1.0).then(|| self.catapult_rise_time / PI * (1.0 - 2.0 * ratio).acos())
    }

    /// The largest sub-step the integrator takes, s.
    pub fn internal_step_size(&self) -> f64 {
        let mu = self.reduced_mass();
        let mut h = MAX_SUB_STEP.min(SUB_STEP_FRACTION / self.cushion_frequency());
        if self.cushion_damping > 0.0 {
            h = h.min(SUB_STEP_FRACTION * mu / self.cushion_damping);
        }
        h
    }
}

/// Phase of the ejection.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// On the rails' stop: the catapult thrust has not yet exceeded the weight.
    Held = 0,
    /// Pushed by the catapult, within its stroke.
    Catapult = 1,
    /// Off the rails, rocket sustainer burning.
    Rocket = 2,
    /// Off the rails, no thrust.
    Ballistic = 3,
}

impl Phase {
    pub fn from_index(i: i64) -> Option<Phase> {
        match i {
            0 => Some(Phase::Held),
            1 => Some(Phase::Catapult),
            2 => Some(Phase::Rocket),
            3 => Some(Phase::Ballistic),
            _ => None,
        }
    }
}

/// A step that could not be taken; the seat is unchanged.
pub use fmu_shell::kit::StepError;

/// Positions and velocities from rest: `[x_s, x_s', x_p, x_p']`.
type State = [f64; 4];

/// The seat, its occupant's pelvis and the propulsion, from the 1 g rest state on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Seat {
    p: SeatParams,
    /// Time since firing, s.
    t: f64,
    y: State,
    phase: Phase,
    /// Spine load held over the last (or current) step, N.
    hip_force: f64,
    lift_off_time: Option<f64>,
    exit_time: Option<f64>,
    exit_velocity: f64,
    max_sub_step: f64,
}

/// Outputs at the current time (SI units).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SeatOutputs {
    pub seat_acceleration: f64,
    pub seat_velocity: f64,
    pub seat_displacement: f64,
    /// Catapult stroke travelled: the seat's displacement, at most the stroke.
    pub stroke: f64,
    pub hip_acceleration: f64,
    pub hip_velocity: f64,
    pub hip_displacement: f64,
    /// Cushion compression beyond rest, `x_s - x_p`, m.
    pub cushion_compression: f64,
    /// Cushion force beyond rest (compression > 0), N.
    pub cushion_force: f64,
    /// Propulsive force acting now (catapult or rocket; absolute), N.
    pub thrust: f64,
}

impl Default for Seat {
    /// At rest with the default parameters.
    fn default() -> Self {
        Seat::at_rest(SeatParams::default())
    }
}

impl Seat {
    /// At rest at the firing time, no spine load.
    pub fn new(params: SeatParams) -> Result<Seat, ParamError> {
        params.validate()?;
        Ok(Seat::at_rest(params))
    }

    fn at_rest(params: SeatParams) -> Seat {
        Seat {
            p: params,
            t: 0.0,
            y: [0.0; 4],
            phase: Phase::Held,
            hip_force: 0.0,
            lift_off_time: None,
            exit_time: None,
            exit_velocity: 0.0,
            max_sub_step: params.internal_step_size(),
        }
    }

    pub fn params(&self) -> &SeatParams {
        &self.p
    }

    pub fn time(&self) -> f64 {
        self.t
    }

    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// The spine load held over the last step, N.
    pub fn hip_force(&self) -> f64 {
        self.hip_force
    }

    pub fn lift_off_time(&self) -> Option<f64> {
        self.lift_off_time
    }

    /// Time at which the seat reached the end of the stroke.
    pub fn exit_time(&self) -> Option<f64> {
        self.exit_time
    }

    /// Seat velocity at the end of the stroke (0 before), m/s.
    pub fn exit_velocity(&self) -> f64 {
        self.exit_velocity
    }

    /// Total momentum of seat and pelvis, kg m/s.
    pub fn momentum(&self) -> f64 {
        self.p.seat_mass * self.y[1] + self.p.occupant_mass * self.y[3]
    }

    fn thrust_in(&self, phase: Phase, t: f64) -> f64 {
        match phase {
            Phase::Held | Phase::Catapult => self.p.catapult_thrust_at(t),
            Phase::Rocket => self.p.rocket_thrust,
            Phase::Ballistic => 0.0,
        }
    }

    fn cushion_force_of(&self, y: &State) -> f64 {
        self.p.cushion_stiffness * (y[0] - y[2]) + self.p.cushion_damping * (y[1] - y[3])
    }

    /// `(x_s'', x_p'')` in a phase, with the spine load `h`.
    fn accelerations(&self, phase: Phase, t: f64, y: &State, h: f64) -> (f64, f64) {
        let fc = self.cushion_force_of(y);
        let seat = match phase {
            Phase::Held => 0.0,
            _ => (self.thrust_in(phase, t) - self.p.system_weight() - fc) / self.p.seat_mass,
        };
        (seat, (fc - h) / self.p.occupant_mass)
    }

    fn rate(&self, phase: Phase, t: f64, y: &State, h: f64) -> State {
        let (a_s, a_p) = self.accelerations(phase, t, y, h);
        let v_s = if phase == Phase::Held { 0.0 } else { y[1] };
        [v_s, a_s, y[3], a_p]
    }

    fn rk4(&self, phase: Phase, t: f64, y: &State, dt: f64, h: f64) -> State {
        let add = |a: &State, k: &State, s: f64| -> State {
            [
                a[0] + s * k[0],
                a[1] + s * k[1],
                a[2] + s * k[2],
                a[3] + s * k[3],
            ]
        };
        let k1 = self.rate(phase, t, y, h);
        let k2 = self.rate(phase, t + 0.5 * dt, &add(y, &k1, 0.5 * dt), h);
        let k3 = self.rate(phase, t + 0.5 * dt, &add(y, &k2, 0.5 * dt), h);
        let k4 = self.rate(phase, t + dt, &add(y, &k3, dt), h);
        let mut out = *y;
        for i in 0..4 {
            out[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        out
    }

    /// Where the current phase ends along a trajectory: >= 0 once it has ended. `None` for
    /// phases that end at a known time (or never).
    fn event(&self, phase: Phase, t: f64, y: &State) -> Option<f64> {
        match phase {
            Phase::Held => {
                Some(self.thrust_in(phase, t) - self.p.system_weight() - self.cushion_force_of(y))
            }
            Phase::Catapult => Some(y[0] - self.p.catapult_stroke),
            Phase::Rocket | Phase::Ballistic => None,
        }
    }

    fn next_phase(&self) -> Phase {
        match self.phase {
            Phase::Held => Phase::Catapult,
            Phase::Catapult if self.p.rocket_burn_time > 0.0 => Phase::Rocket,
            _ => Phase::Ballistic,
        }
    }

    fn burn_out_time(&self) -> Option<f64> {
        match (self.phase, self.exit_time) {
            (Phase::Rocket, Some(te)) => Some(te + self.p.rocket_burn_time),
            _ => None,
        }
    }

    /// Advances by `dt` from `self.t` (no event of a known time inside), locating a state
    /// event if one happens.
    fn sub_step(&mut self, dt: f64) {
        let (t, y, phase, h) = (self.t, self.y, self.phase, self.hip_force);
        let trial = self.rk4(phase, t, &y, dt, h);
        let crossed = self.event(phase, t + dt, &trial).is_some_and(|g| g >= 0.0);
        if !crossed {
            self.y = trial;
            self.t = t + dt;
            return;
        }
        // Bisection on the sub-step length: `hi` always past the event, `lo` before it.
        let (mut lo, mut hi) = (0.0, dt);
        let mut y_hi = trial;
        loop {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            let y_mid = self.rk4(phase, t, &y, mid, h);
            if self.event(phase, t + mid, &y_mid).is_some_and(|g| g >= 0.0) {
                hi = mid;
                y_hi = y_mid;
            } else {
                lo = mid;
            }
        }
        self.y = y_hi;
        self.t = t + hi;
        match phase {
            Phase::Held => self.lift_off_time = Some(self.t),
            Phase::Catapult => {
                self.exit_time = Some(self.t);
                self.exit_velocity = self.y[1];
            }
            Phase::Rocket | Phase::Ballistic => {}
        }
        self.phase = self.next_phase();
    }

    /// Advances to `target`, through every phase change on the way.
    fn advance_to(&mut self, target: f64) {
        // Each pass either reaches the target, crosses a state event or reaches the burn-out:
        // at most a few passes.
        for _ in 0..16 {
            if self.t >= target {
                break;
            }
            match self.burn_out_time() {
                Some(tb) if tb <= target => {
                    if tb > self.t {
                        self.sub_step(tb - self.t);
                    }
                    if self.phase == Phase::Rocket {
                        self.t = self.t.max(tb);
                        self.phase = Phase::Ballistic;
                    }
                }
                _ => self.sub_step(target - self.t),
            }
        }
        self.t = target;
    }

    /// Advances by `h > 0` s with the spine load `hip_force` (N, compression > 0) held over
    /// the step. On `Err` the seat is unchanged.
    pub fn advance(&mut self, h: f64, hip_force: f64) -> Result<(), StepError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(StepError::InvalidStep(format!(
                "the step size must be finite and > 0 s, got {h}"
            )));
        }
        if !hip_force.is_finite() {
            return Err(StepError::InvalidInput(format!(
                "hipForce must be finite, got {hip_force}"
            )));
        }
        let before = *self;
        self.hip_force = hip_force;
        let n = (h / self.max_sub_step).ceil().max(1.0);
        let start = self.t;
        // Equal sub-steps, with the end of each computed from the step's start so that no
        // rounding accumulates.
        let count = n as u64;
        for i in 1..=count {
            let target = if i == count {
                start + h
            } else {
                start + h * (i as f64 / n)
            };
            self.advance_to(target);
        }
        if !self.y.iter().all(|v| v.is_finite()) {
            *self = before;
            return Err(StepError::NonFinite(format!(
                "the seat's state became non-finite in the step from t = {start} s"
            )));
        }
        Ok(())
    }

    /// Outputs at the current time, with the spine load of the last step.
    pub fn outputs(&self) -> SeatOutputs {
        let (a_s, a_p) = self.accelerations(self.phase, self.t, &self.y, self.hip_force);
        let y = &self.y;
        SeatOutputs {
            seat_acceleration: a_s,
            seat_velocity: y[1],
            seat_displacement: y[0],
            stroke: y[0].clamp(0.0, self.p.catapult_stroke),
            hip_acceleration: a_p,
            hip_velocity: y[3],
            hip_displacement: y[2],
            cushion_compression: y[0] - y[2],
            cushion_force: self.cushion_force_of(y),
            thrust: self.thrust_in(self.phase, self.t),
        }
    }

    /// The complete state as numbers (parameters first), for FMU states.
    pub fn to_array(&self) -> [f64; Seat::ARRAY_LEN] {
        let p = &self.p;
        [
            p.seat_mass,
            p.occupant_mass,
            p.spine_mass,
            p.cushion_stiffness,
            p.cushion_damping,
            p.catapult_thrust,
            p.catapult_rise_time,
            p.catapult_stroke,
            p.rocket_thrust,
            p.rocket_burn_time,
            self.t,
            self.y[0],
            self.y[1],
            self.y[2],
            self.y[3],
            self.phase as i32 as f64,
            self.hip_force,
            self.lift_off_time.unwrap_or(-1.0),
            self.exit_time.unwrap_or(-1.0),
            self.exit_velocity,
        ]
    }

    pub const ARRAY_LEN: usize = 20;

    /// The inverse of [`Seat::to_array`]; refuses invalid parameters, non-finite numbers and
    /// unknown phases.
    pub fn from_array(a: &[f64; Seat::ARRAY_LEN]) -> Result<Seat, String> {
        if !a.iter().all(|x| x.is_finite()) {
            return Err("seat state has a non-finite number".into());
        }
        let p = SeatParams {
            seat_mass: a[0],
            occupant_mass: a[1],
            spine_mass: a[2],
            cushion_stiffness: a[3],
            cushion_damping: a[4],
            catapult_thrust: a[5],
            catapult_rise_time: a[6],
            catapult_stroke: a[7],
            rocket_thrust: a[8],
            rocket_burn_time: a[9],
        };
        let mut seat = Seat::new(p).map_err(|e| format!("seat state: {e}"))?;
        let phase_code = a[15];
        let phase = Some(phase_code)
            .filter(|c| c.fract() == 0.0)
            .and_then(|c| Phase::from_index(c as i64))
            .ok_or_else(|| format!("seat state has an unknown phase {phase_code}"))?;
        let opt = |x: f64| (x >= 0.0).then_some(x);
        seat.t = a[10];
        seat.y = [a[11], a[12], a[13], a[14]];
        seat.phase = phase;
        seat.hip_force = a[16];
        seat.lift_off_time = opt(a[17]);
        seat.exit_time = opt(a[18]);
        seat.exit_velocity = a[19];
        Ok(seat)
    }
}
