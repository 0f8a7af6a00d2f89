//! The physics core: a uniform Maxwell rod (the spine) solved by the method of characteristics.
//!
//! # Model
//!
//! A rod `0 <= x <= L`, hip at `x = 0`, head at `x = L`, of Maxwell material:
//!
//! ```text
//!   sigma_x = rho U_tt,   eps = U_x,   eps_t = sigma_t / E + mu sigma      (mu = 1 / viscosity)
//! ```
//!
//! With velocity `v = U_t` this is the hyperbolic system `v_t = sigma_x / rho`,
//! `v_x = sigma_t / E + mu sigma`; differentiated once more in time, acceleration `a = v_t` and
//! stress rate `S = sigma_t` obey the same system (the paper's equations 4 and 5). Wave speed
//! `c = sqrt(E / rho)`, impedance `Z = rho c`. Along the characteristics
//!
//! ```text
//!   dx/dt = +c:  d(v - sigma/Z) = +c mu sigma dt        (same for a, S)
//!   dx/dt = -c:  d(v + sigma/Z) = -c mu sigma dt
//! ```
//!
//! Boundaries: base acceleration `a(0, t) = g(t)` prescribed (so `v(0, t) = integral of g`), free
//! head `sigma(L, t) = 0`; rest at `t = 0`. Stress is negative in compression. For a constant
//! input `A` the Maxwell rod settles to `a = A`, `sigma(x) = -rho A (L - x)` while it creeps: the
//! compression `u(0) - u(L)` then grows at the rate `mu rho A L^2 / 2` (no static stiffness).
//!
//! # Grid
//!
//! `N` cells, `dx = L / N`, `dt = dx / c`, so the characteristics through the nodes of one grid
//! time meet exactly at the nodes of the next (`kernel` has the update):
//!
//! ```text
//!   t_{n+1}  o-------o-------o-------o-------o       o new node
//!            |\     /|\     /|\     /|\     /|
//!            | \   / | \   / | \   / | \   / |       \ dx/dt = +c  (from i-1)
//!            |  \ /  |  \ /  |  \ /  |  \ /  |       / dx/dt = -c  (from i+1)
//!            |   X   |   X   |   X   |   X   |
//!            |  / \  |  / \  |  / \  |  / \  |
//!   t_n      o-------o-------o-------o-------o
//!           x=0 (hip, g given)          x=L (head, sigma=0)
//! ```
//!
//! The method is exact on the grid for `mu = 0` and second order otherwise. Both pairs are
//! carried: `(a, S)` gives the head acceleration with the input sampled at grid times, and
//! `(v, sigma)` gives the stresses with the exact time integral of the input at the base, which
//! makes elastic stresses exact on the grid for any input and the Maxwell steady state exact
//! (integrating `S` in time instead would leave an O(dt^2) stress offset that never decays).
//!
//! # Communication steps
//!
//! The host advances the rod by any `h > 0`. Between communication points the input is
//! `g(t) = value + derivative (t - t_c)` (held when the derivative is 0). The committed state
//! always sits on the grid: [`Rod::advance`] takes every grid time up to `t + h`. Outputs at a
//! time between grid times are interpolated linearly in time between the last grid time and a
//! provisional next one, computed only at the nodes the outputs need and never committed. So any
//! sequence of communication steps gives the same grid values for the same input function. The
//! head acceleration's interpolation is corrected where a remembered corner of the input reaches
//! the head inside the interval (see `Rod::kink_correction`), since a straight line cannot follow
//! the exact solution's kink there.
//!
//! Stress outputs at the stations `x = j L / 10` are interpolated linearly in `x` between the two
//! nearest nodes when the station is not a node (when `N` is not a multiple of 10).

mod kernel;
mod params;
mod state;

pub use kernel::Kernel;
pub use params::{Material, ParamError, RodParams, CELLS_MAX, CELLS_MIN};
pub use state::StateError;

use kernel::{Coeffs, Lattice};
use std::collections::VecDeque;
use std::fmt;

/// Number of stress stations along the rod: `x = 0, L/10, ..., L`.
pub const STATIONS: usize = 11;

/// Relative tolerance (of `dt`) within which a communication time counts as a grid time. Hosts
/// accumulate time in floating point (or integer nanoseconds), so `k` steps of `dt` rarely land
/// exactly on `k dt`.
const SNAP: f64 = 1e-9;

/// Outputs at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Outputs {
    /// Head acceleration `a(L)` in m/s2.
    pub head_acceleration: f64,
    /// Head velocity `v(L)` in m/s.
    pub head_velocity: f64,
    /// Stress at `x = j L / 10`, `j = 0 ..= 10`, in Pa (negative in compression).
    pub stress: [f64; STATIONS],
    /// Spinal compression `u(0) - u(L)` in m, positive when the spine shortens.
    pub compression: f64,
}

/// Running extremes since the last reset, over grid times and communication points.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Peaks {
    /// Largest (signed) head acceleration in m/s2.
    pub head_acceleration: f64,
    /// When it occurred, in s.
    pub head_acceleration_time: f64,
    /// Most compressive (most negative) stress anywhere in the rod, in Pa.
    pub compressive_stress: f64,
    /// Where it occurred, in m from the hip.
    pub compressive_stress_position: f64,
    /// When it occurred, in s.
    pub compressive_stress_time: f64,
}

impl Peaks {
    const REST: Peaks = Peaks {
        head_acceleration: 0.0,
        head_acceleration_time: 0.0,
        compressive_stress: 0.0,
        compressive_stress_position: 0.0,
        compressive_stress_time: 0.0,
    };
}

/// A communication step that cannot be taken. The rod's state is unchanged.
#[derive(Clone, Debug, PartialEq)]
pub enum StepError {
    /// The step size or the time it leads to is not a finite positive number.
    InvalidStep(String),
    /// The step would make the solution non-finite.
    NonFinite(String),
}

impl fmt::Display for StepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StepError::InvalidStep(m) | StepError::NonFinite(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for StepError {}

/// An input value that cannot be taken. The previous input is kept.
#[derive(Clone, Debug, PartialEq)]
pub struct InputError(String);

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for InputError {}

/// Everything derived from the parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Grid {
    nodes: usize,
    dx: f64,
    dt: f64,
    coeffs: Coeffs,
}

impl Grid {
    fn new(p: &RodParams) -> Grid {
        let c = p.wave_speed();
        let dx = p.length / f64::from(p.cells);
        Grid {
            nodes: p.cells as usize + 1,
            dx,
            dt: dx / c,
            coeffs: Coeffs::maxwell(p.density * c, p.fluidity(), dx),
        }
    }

    fn grid_time(&self, step: u64) -> f64 {
        step as f64 * self.dt
    }
}

/// The scalar part of the state (everything but the nodal arrays), kept together so that a
/// rollback or an FMU state is a plain copy.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Scalars {
    /// Grid steps committed; the lattice holds grid time `step * dt`.
    step: u64,
    /// Communication time.
    time: f64,
    /// Start of the current input segment (a communication point, or the grid time it snaps to).
    seg_t0: f64,
    /// Integral of the input from the grid time to `seg_t0` (0 when the segment starts on or
    /// before the grid time).
    seg_dv0: f64,
    /// Base velocity `V` at the grid time, as the unevaluated sum `base_v + base_v_lo`: a running
    /// integral over many steps, kept by compensated summation so that it stays correctly
    /// rounded however the communication steps split it.
    base_v: f64,
    base_v_lo: f64,
    /// Input value at `seg_t0`.
    seg_g0: f64,
    /// Input slope over the segment.
    slope: f64,
    /// `u(0) - u(L)` at the grid time, by the trapezoidal rule on `v(0) - v(L)`.
    compression: f64,
    peaks: Peaks,
    /// Largest `|sigma|` seen, for the validity check.
    max_abs_stress: f64,
}

impl Scalars {
    const REST: Scalars = Scalars {
        step: 0,
        time: 0.0,
        seg_t0: 0.0,
        seg_dv0: 0.0,
        base_v: 0.0,
        base_v_lo: 0.0,
        seg_g0: 0.0,
        slope: 0.0,
        compression: 0.0,
        peaks: Peaks::REST,
        max_abs_stress: 0.0,
    };

    /// Input at time `t` of the current segment.
    fn input_at(&self, t: f64) -> f64 {
        self.seg_g0 + self.slope * (t - self.seg_t0)
    }
}

/// The rod: parameters, committed grid state and the outputs at the communication time.
#[derive(Clone, Debug)]
pub struct Rod {
    params: RodParams,
    grid: Grid,
    kernel: Kernel,
    cur: Lattice,
    /// The lattice at the start of the current communication step, for a rollback.
    backup: Lattice,
    st: Scalars,
    /// Recent corners of the input, for the kink correction of the head acceleration.
    kinks: VecDeque<Kink>,
    outputs: Outputs,
    rates: Outputs,
}

/// Most input corners remembered for the kink correction: enough for the few corners of a ramp
/// or a pulse, bounded so that the per-step work stays small.
const KINKS: usize = 64;

/// A corner of the input at time `t`: a jump of the value and a change of the slope.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Kink {
    pub t: f64,
    pub jump: f64,
    pub slope: f64,
    /// Cached: the arrival at the head that is next due, `t + (2 j + 1) L / c`, and its `j`
    /// (derived from `t`, advanced only when the grid passes it).
    pub next: f64,
    pub j: f64,
}

/// The first arrival at or after `from` of a corner at `t`: `(j, t + (2 j + 1) tau)`.
fn first_arrival(t: f64, from: f64, tau: f64) -> (f64, f64) {
    let r = (from - t) / tau;
    let mut j = if r <= 1.0 {
        0.0
    } else {
        ((r - 1.0) * 0.5).ceil()
    };
    let mut ta = t + (2.0 * j + 1.0) * tau;
    if ta < from {
        j += 1.0;
        ta = t + (2.0 * j + 1.0) * tau;
    }
    (j, ta)
}

impl Kink {
    pub fn new(t: f64, jump: f64, slope: f64, travel: f64) -> Kink {
        Kink {
            t,
            jump,
            slope,
            next: t + travel,
            j: 0.0,
        }
    }
}

impl Rod {
    /// A rod at rest at `t = 0`. Allocates the lattice; nothing allocates afterwards.
    pub fn new(params: RodParams) -> Result<Rod, ParamError> {
        params.validate()?;
        let grid = Grid::new(&params);
        let mut rod = Rod {
            params,
            grid,
            kernel: Kernel::detect(),
            cur: Lattice::at_rest(grid.nodes),
            backup: Lattice::at_rest(grid.nodes),
            st: Scalars::REST,
            kinks: VecDeque::with_capacity(KINKS),
            outputs: Outputs::default(),
            rates: Outputs::default(),
        };
        rod.update_outputs();
        Ok(rod)
    }

    /// The parameters in use.
    pub fn params(&self) -> &RodParams {
        &self.params
    }

    /// Changes the viscosity (a tunable parameter) from the current time on.
    pub fn set_viscosity(&mut self, viscosity: f64) -> Result<(), ParamError> {
        params::check_positive("viscosity", "Pa s", viscosity)?;
        self.params.viscosity = viscosity;
        self.grid = Grid::new(&self.params);
        Ok(())
    }

    /// Selects the compiled variant of the update (for tests and benchmarks). Asking for AVX2 on
    /// a CPU without it keeps the portable variant.
    pub fn set_kernel(&mut self, kernel: Kernel) {
        self.kernel = if kernel == Kernel::Avx2 && Kernel::detect() != Kernel::Avx2 {
            Kernel::Portable
        } else {
            kernel
        };
    }

    /// The compiled variant in use.
    pub fn kernel(&self) -> Kernel {
        self.kernel
    }

    /// Back to rest at `t = 0`, input 0, peaks cleared.
    pub fn reset(&mut self) {
        self.cur.fill_rest();
        self.st = Scalars::REST;
        self.kinks.clear();
        self.update_outputs();
    }

    /// The communication time in s.
    pub fn time(&self) -> f64 {
        self.st.time
    }

    /// The grid time of the committed state in s (`<= time()`, less than one step behind).
    pub fn grid_time(&self) -> f64 {
        self.grid.grid_time(self.st.step)
    }

    /// Number of internal steps committed since the last reset.
    pub fn grid_steps(&self) -> u64 {
        self.st.step
    }

    /// Sets the base acceleration from now on to `value + derivative (t - now)` (m/s2, m/s3).
    /// The outputs at the current time do not change: no output depends directly on the input.
    pub fn set_input(&mut self, value: f64, derivative: f64) -> Result<(), InputError> {
        if !value.is_finite() {
            return Err(InputError(format!(
                "baseAcceleration must be finite, got {value}"
            )));
        }
        if !derivative.is_finite() {
            return Err(InputError(format!(
                "the derivative of baseAcceleration must be finite, got {derivative}"
            )));
        }
        let (_, theta) = self.position(self.st.time);
        self.record_kink(theta, value, derivative);
        // A segment that starts on a grid time starts exactly there, so that steps that are multiples of dt give bit-identical grid values
        // whatever their lengths.
        (self.st.seg_t0, self.st.seg_dv0) = if theta == 0.0 {
            (self.grid_time(), 0.0)
        } else {
            (self.st.time, self.base_increment(self.st.time))
        };
        self.st.seg_g0 = value;
        self.st.slope = derivative;
        Ok(())
    }

    /// The input `(value, derivative)` at the current time.
    pub fn input(&self) -> (f64, f64) {
        (self.st.input_at(self.st.time), self.st.slope)
    }

    /// Advances the communication time by `h` seconds. On error nothing changes.
    pub fn advance(&mut self, h: f64) -> Result<(), StepError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(StepError::InvalidStep(format!(
                "communication step size must be a finite number > 0 s, got {h}"
            )));
        }
        let target = self.st.time + h;
        if !target.is_finite() {
            return Err(StepError::InvalidStep(format!(
                "time {} + {h} s is not finite",
                self.st.time
            )));
        }
        let (last, _) = self.position(target);
        let saved_scalars = self.st;
        let saved_outputs = (self.outputs, self.rates);
        let stepping = last > self.st.step;
        if stepping {
            self.backup.copy_from(&self.cur);
        }
        while self.st.step < last {
            self.grid_step();
        }
        self.st.time = target;
        self.update_outputs();

        let finite = self.outputs_finite() && (!stepping || self.cur.is_finite(self.kernel));
        if !finite {
            if stepping {
                std::mem::swap(&mut self.cur, &mut self.backup);
            }
            self.st = saved_scalars;
            (self.outputs, self.rates) = saved_outputs;
            return Err(StepError::NonFinite(format!(
                "the step from t = {} s by {h} s would make the solution non-finite; \
                 the state is kept at t = {} s",
                saved_scalars.time, saved_scalars.time
            )));
        }
        Ok(())
    }

    /// Outputs at the current time.
    pub fn outputs(&self) -> &Outputs {
        &self.outputs
    }

    /// First time derivatives of the outputs at the current time (the slope of the
    /// interpolation between grid times).
    pub fn output_rates(&self) -> &Outputs {
        &self.rates
    }

    /// Running extremes since the last reset.
    pub fn peaks(&self) -> &Peaks {
        &self.st.peaks
    }

    /// Largest elastic strain `|sigma| / E` seen so far; the model assumes small strains.
    pub fn max_strain(&self) -> f64 {
        self.st.max_abs_stress / self.params.youngs_modulus
    }

    /// Nodal stresses `sigma(i dx)` at the last grid time, in Pa.
    pub fn stress_profile(&self) -> &[f64] {
        &self.cur.sig
    }

    /// Nodal accelerations at the last grid time, in m/s2.
    pub fn acceleration_profile(&self) -> &[f64] {
        &self.cur.a
    }

    /// Nodal stress rates at the last grid time, in Pa/s.
    pub fn stress_rate_profile(&self) -> &[f64] {
        &self.cur.s
    }

    /// Copies the whole state (and the parameters) of `other`; no allocation when both have the
    /// same number of cells.
    pub fn copy_state_from(&mut self, other: &Rod) {
        self.params = other.params;
        self.grid = other.grid;
        self.cur.copy_from(&other.cur);
        self.st = other.st;
        self.kinks.clear();
        self.kinks.extend(other.kinks.iter().copied());
        self.outputs = other.outputs;
        self.rates = other.rates;
    }

    /// Remembers the corner that a new input makes with the continuation of the old one, when it
    /// is large enough to show in the head acceleration between grid times.
    fn record_kink(&mut self, theta: f64, value: f64, derivative: f64) {
        let t = if theta == 0.0 {
            self.grid_time()
        } else {
            self.st.time
        };
        let mut jump = value - self.st.input_at(self.st.time);
        let mut slope = derivative - self.st.slope;
        // Hosts often set the value and then its derivative at the same communication point:
        // both changes make one corner.
        if let Some(last) = self.kinks.back() {
            if last.t == t {
                jump += last.jump;
                slope += last.slope;
                self.kinks.pop_back();
            }
        }
        let scale = value.abs().max(self.st.input_at(self.st.time).abs());
        if jump.abs() + slope.abs() * self.grid.dt <= 1e-12 * scale {
            return;
        }
        if self.kinks.len() == KINKS {
            self.kinks.pop_front();
        }
        self.kinks
            .push_back(Kink::new(t, jump, slope, self.params.wave_travel_time()));
    }

    /// The head acceleration between grid times is interpolated linearly, which would cut the
    /// corners of the exact solution: a corner of the input reaches the head after
    /// `(2k + 1) L / c` with the weight `2 (-1)^k exp(-alpha (2k + 1) L / c)` (the telegraph
    /// kernel's wave front, `alpha = E mu / 2`), a jump `J` and a slope change `dS` of the input
    /// becoming a jump `w J` and a slope change `w (dS + J alpha^2 (2k+1) L / (2c))`. When such an
    /// arrival falls inside the current grid interval, the interpolant is corrected by the exact
    /// difference between a kinked and a straight line. Returns the corrections of the value and
    /// of its rate at the communication time.
    fn kink_correction(&mut self, theta: f64) -> (f64, f64) {
        if theta == 0.0 || self.kinks.is_empty() {
            return (0.0, 0.0);
        }
        let dt = self.grid.dt;
        let (tm, tn) = (self.grid_time(), self.grid.grid_time(self.st.step + 1));
        let t = self.st.time;
        let tau = self.params.wave_travel_time();
        let alpha = 0.5 * self.params.youngs_modulus * self.params.fluidity();
        let eps = SNAP * dt;
        let (mut value, mut rate) = (0.0, 0.0);
        for k in self.kinks.iter_mut() {
            // The first arrival at or after tm. One exactly at tm counts: the grid value there is
            // the left limit of a jump (the lattice carries a front at its old value), so the
            // interval after it still needs the jump. The cached arrival stays valid until the
            // grid passes it, so most steps only compare.
            if k.next >= tm - eps {
                if k.next >= tn - eps {
                    continue;
                }
            } else {
                let (j, ta) = first_arrival(k.t, tm - eps, tau);
                (k.j, k.next) = (j, ta);
                if ta >= tn - eps {
                    continue;
                }
            }
            let (j, ta) = (k.j, k.next);
            let delay = (2.0 * j + 1.0) * tau;
            let sign = if j % 2.0 == 0.0 { 2.0 } else { -2.0 };
            let w = sign * (-alpha * delay).exp();
            let jump = w * k.jump;
            let slope = w * (k.slope + k.jump * alpha * alpha * delay * 0.5);
            let after = t > ta;
            let h = if after { 1.0 } else { 0.0 };
            value += jump * (h - theta) + slope * ((t - ta).max(0.0) - theta * (tn - ta));
            rate += -jump / dt + slope * (h - (tn - ta) / dt);
        }
        (value, rate)
    }

    /// Grid index of the last grid time at or before `t`, and the fraction of a step beyond it
    /// (exactly 0 when `t` is within the snapping tolerance of a grid time).
    fn position(&self, t: f64) -> (u64, f64) {
        let r = t / self.grid.dt;
        let tol = SNAP + 8.0 * r.abs() * f64::EPSILON;
        let m = (r + tol).floor().max(0.0);
        let theta = r - m;
        if theta.abs() <= tol || theta <= 0.0 {
            (m as u64, 0.0)
        } else {
            (m as u64, theta.min(1.0))
        }
    }

    /// Exact increment `V(t) - V(grid time)` of the base velocity for `t` in
    /// `[grid time, next grid time]`, integrating the linear input of the current segment.
    fn base_increment(&self, t: f64) -> f64 {
        let tg = self.grid_time();
        let (start, dv0) = if self.st.seg_t0 > tg {
            (self.st.seg_t0, self.st.seg_dv0)
        } else {
            (tg, 0.0)
        };
        if t <= start {
            return dv0;
        }
        dv0 + (t - start) * 0.5 * (self.st.input_at(start) + self.st.input_at(t))
    }

    /// Adds `dv` to the base velocity (Knuth's two-sum, then renormalised).
    fn accumulate_base_velocity(&mut self, dv: f64) {
        let (hi, lo) = (self.st.base_v, self.st.base_v_lo);
        let s = hi + dv;
        let bb = s - hi;
        let lo = lo + ((hi - (s - bb)) + (dv - bb));
        let hi2 = s + lo;
        self.st.base_v = hi2;
        self.st.base_v_lo = lo - (hi2 - s);
    }

    /// Base velocity `v(0)` at the last grid time, in m/s.
    pub fn base_velocity(&self) -> f64 {
        self.st.base_v
    }

    /// Nodal velocities relative to the base, `v(x) - v(0)`, at the last grid time, in m/s.
    pub fn relative_velocity_profile(&self) -> &[f64] {
        &self.cur.w
    }

    /// Commits one internal step.
    fn grid_step(&mut self) {
        let t_new = self.grid.grid_time(self.st.step + 1);
        let base_a = self.st.input_at(t_new);
        let dv = self.base_increment(t_new);
        let n = self.grid.nodes - 1;
        // v(0) - v(L) = -w(L).
        let old_rel = -self.cur.w[n];
        let ext = kernel::step(self.kernel, &self.grid.coeffs, &mut self.cur, base_a, dv);
        self.st.step += 1;
        self.accumulate_base_velocity(dv);

        let new_rel = -self.cur.w[n];
        self.st.compression += 0.5 * self.grid.dt * (old_rel + new_rel);
        let head = self.cur.a[n];
        let min_position = self.node_position(ext.min_node);
        let pk = &mut self.st.peaks;
        if head > pk.head_acceleration {
            pk.head_acceleration = head;
            pk.head_acceleration_time = t_new;
        }
        if ext.min < pk.compressive_stress {
            pk.compressive_stress = ext.min;
            pk.compressive_stress_position = min_position;
            pk.compressive_stress_time = t_new;
        }
        let abs = ext.max.max(-ext.min);
        if abs > self.st.max_abs_stress {
            self.st.max_abs_stress = abs;
        }
    }

    fn node_position(&self, node: usize) -> f64 {
        if node + 1 == self.grid.nodes {
            self.params.length
        } else {
            node as f64 * self.grid.dx
        }
    }

    /// Stress at node `i` one grid step after the committed state, from the committed state and
    /// the base velocity's provisional increment `dv` (the kernel's formulas, for one node).
    fn provisional_stress(&self, i: usize, dv: f64) -> f64 {
        let n = self.grid.nodes - 1;
        let (c, v, s) = (&self.grid.coeffs, &self.cur.w, &self.cur.sig);
        if i == 0 {
            c.base_q(dv, v[1], s[1])
        } else if i == n {
            0.0
        } else {
            c.interior_q(v[i - 1], v[i + 1], s[i - 1], s[i + 1])
        }
    }

    /// Outputs and their rates at the communication time, and the peaks there.
    fn update_outputs(&mut self) {
        let n = self.grid.nodes - 1;
        let (_, theta) = self.position(self.st.time);
        let (kink, kink_rate) = self.kink_correction(theta);
        let c = self.grid.coeffs;
        let cur = &self.cur;

        // Values at the committed grid time.
        let mut grid = Outputs {
            head_acceleration: cur.a[n],
            head_velocity: self.st.base_v + cur.w[n],
            stress: [0.0; STATIONS],
            compression: self.st.compression,
        };
        // Provisional values one grid step later, from the current input extrapolated.
        let t_next = self.grid.grid_time(self.st.step + 1);
        let dv = self.base_increment(t_next);
        let head_w = c.head_p(cur.w[n - 1], cur.sig[n - 1]) - dv;
        let mut prov = Outputs {
            head_acceleration: c.head_p(cur.a[n - 1], cur.s[n - 1]),
            head_velocity: (self.st.base_v + dv) + head_w,
            stress: [0.0; STATIONS],
            compression: self.st.compression + 0.5 * self.grid.dt * (-cur.w[n] - head_w),
        };
        for j in 0..STATIONS {
            // Station x = j L / 10 sits at node coordinate j N / 10, in exact integer arithmetic.
            let num = j * n;
            let (i0, rem) = (num / (STATIONS - 1), num % (STATIONS - 1));
            let w = rem as f64 / (STATIONS - 1) as f64;
            if rem == 0 {
                grid.stress[j] = cur.sig[i0];
                prov.stress[j] = self.provisional_stress(i0, dv);
            } else {
                grid.stress[j] = (1.0 - w) * cur.sig[i0] + w * cur.sig[i0 + 1];
                prov.stress[j] = (1.0 - w) * self.provisional_stress(i0, dv)
                    + w * self.provisional_stress(i0 + 1, dv);
            }
        }

        let inv_dt = 1.0 / self.grid.dt;
        let lerp = |g: f64, p: f64| (1.0 - theta) * g + theta * p;
        let rate = |g: f64, p: f64| (p - g) * inv_dt;
        let mut out = Outputs::default();
        let mut rates = Outputs::default();
        out.head_acceleration = lerp(grid.head_acceleration, prov.head_acceleration) + kink;
        rates.head_acceleration = rate(grid.head_acceleration, prov.head_acceleration) + kink_rate;
        out.head_velocity = lerp(grid.head_velocity, prov.head_velocity);
        rates.head_velocity = rate(grid.head_velocity, prov.head_velocity);
        out.compression = lerp(grid.compression, prov.compression);
        rates.compression = rate(grid.compression, prov.compression);
        for j in 0..STATIONS {
            out.stress[j] = lerp(grid.stress[j], prov.stress[j]);
            rates.stress[j] = rate(grid.stress[j], prov.stress[j]);
        }
        if theta == 0.0 {
            out = grid;
        }
        self.outputs = out;
        self.rates = rates;

        // Between grid times the interpolated outputs are extremes candidates too.
        if theta > 0.0 {
            let t = self.st.time;
            let pk = &mut self.st.peaks;
            if out.head_acceleration > pk.head_acceleration {
                pk.head_acceleration = out.head_acceleration;
                pk.head_acceleration_time = t;
            }
            for (j, &s) in out.stress.iter().enumerate() {
                if s < pk.compressive_stress {
                    pk.compressive_stress = s;
                    pk.compressive_stress_position =
                        self.params.length * j as f64 / (STATIONS - 1) as f64;
                    pk.compressive_stress_time = t;
                }
                if s.abs() > self.st.max_abs_stress {
                    self.st.max_abs_stress = s.abs();
                }
            }
        }
    }

    fn outputs_finite(&self) -> bool {
        let o = &self.outputs;
        let r = &self.rates;
        [o, r].iter().all(|x| {
            x.head_acceleration.is_finite()
                && x.head_velocity.is_finite()
                && x.compression.is_finite()
                && x.stress.iter().all(|s| s.is_finite())
        })
    }
}
