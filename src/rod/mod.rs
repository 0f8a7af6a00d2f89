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
use std::cell::OnceCell;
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

/// Running extremes since the last reset. The stress extremes are those of the grid solution
/// (every node at every grid time; between grid times and nodes the outputs interpolate it, so
/// they cannot go beyond); the head acceleration's also include the communication points,
/// where its kink correction can go beyond the grid values.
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
    /// Where each stress station sits: node `i0` and the weight `w` of node `i0 + 1` (0 when
    /// the station is a node).
    stations: [(usize, f64); STATIONS],
}

impl Grid {
    fn new(p: &RodParams) -> Grid {
        let c = p.wave_speed();
        let dx = p.length / f64::from(p.cells);
        let n = p.cells as usize;
        let mut stations = [(0, 0.0); STATIONS];
        for (j, st) in stations.iter_mut().enumerate() {
            // Station x = j L / 10 sits at node coordinate j N / 10, in exact integer arithmetic.
            let num = j * n;
            let (i0, rem) = (num / (STATIONS - 1), num % (STATIONS - 1));
            *st = (i0, rem as f64 / (STATIONS - 1) as f64);
        }
        Grid {
            nodes: n + 1,
            dx,
            dt: dx / c,
            coeffs: Coeffs::maxwell(p.density * c, p.fluidity(), dx),
            stations,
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

    /// Exact increment `V(t) - V(tg)` of the base velocity for `t` in `[tg, tg + dt]` from the
    /// grid time `tg` of the committed state or later, integrating the linear input of the
    /// current segment (which may start inside the interval, after `seg_dv0` of it).
    fn increment(&self, tg: f64, t: f64) -> f64 {
        let (start, dv0) = if self.seg_t0 > tg {
            (self.seg_t0, self.seg_dv0)
        } else {
            (tg, 0.0)
        };
        if t <= start {
            return dv0;
        }
        dv0 + (t - start) * 0.5 * (self.input_at(start) + self.input_at(t))
    }

    /// Adds `dv` to the base velocity (Knuth's two-sum, then renormalised).
    fn accumulate_base_velocity(&mut self, dv: f64) {
        let (hi, lo) = (self.base_v, self.base_v_lo);
        let s = hi + dv;
        let bb = s - hi;
        let lo = lo + ((hi - (s - bb)) + (dv - bb));
        let hi2 = s + lo;
        self.base_v = hi2;
        self.base_v_lo = lo - (hi2 - s);
    }
}

/// The rod: parameters, committed grid state and the outputs at the communication time.
#[derive(Clone, Debug)]
pub struct Rod {
    params: RodParams,
    grid: Grid,
    kernel: Kernel,
    /// Three lattices: the committed one (`lats[cur]`) and two that the out-of-place update
    /// alternates between within a communication step, so that the lattice at its start stays
    /// intact for a rollback without being copied.
    lats: [Lattice; 3],
    cur: usize,
    st: Scalars,
    /// Recent corners of the input, for the kink correction of the head acceleration.
    kinks: Corners,
    /// Head acceleration and its rate at the communication time (with the kink correction).
    head: (f64, f64),
    /// Fraction of a grid step from the committed grid time to the communication time.
    theta: f64,
    /// The base velocity's increment to the next grid time under the input at the communication
    /// time (a later `set_input` does not change the outputs there).
    prov_dv: f64,
    /// The other outputs and all rates, computed when first asked for after a step.
    lazy: OnceCell<(Outputs, Outputs)>,
}

/// Most input corners remembered for the kink correction: enough for the few corners of a ramp
/// or a pulse, bounded so that the per-step work stays small.
const KINKS: usize = 64;

/// A corner's front is forgotten once its weight `exp(-alpha (2k + 1) L / c)` is below
/// `exp(-FORGET)`, about 1e-17: it can no longer change the head acceleration.
const FORGET: f64 = 39.1;

/// The remembered input corners in the order of their next arrival at the head, so that a
/// step looks only at the ones that arrive in it (ties keep the order in which they came).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Corners {
    pub list: VecDeque<Kink>,
}

impl Corners {
    fn new() -> Corners {
        Corners {
            list: VecDeque::with_capacity(KINKS),
        }
    }

    fn clear(&mut self) {
        self.list.clear();
    }

    /// The earliest next arrival.
    fn due(&self) -> f64 {
        self.list.front().map_or(f64::INFINITY, |k| k.next)
    }

    fn insert(&mut self, k: Kink) {
        let at = self.list.partition_point(|x| x.next <= k.next);
        self.list.insert(at, k);
    }

    /// Remembers a corner; the oldest goes when `KINKS` are remembered.
    fn push(&mut self, k: Kink) {
        if self.list.len() == KINKS {
            let oldest = (0..self.list.len())
                .min_by(|&a, &b| self.list[a].t.total_cmp(&self.list[b].t))
                .unwrap_or(0);
            self.list.remove(oldest);
        }
        self.insert(k);
    }

    /// Takes back the corner recorded at `t` (whose first arrival is `t + travel`).
    fn take(&mut self, t: f64, travel: f64) -> Option<Kink> {
        let first = t + travel;
        let from = self.list.partition_point(|x| x.next < first);
        let at = (from..self.list.len())
            .take_while(|&i| self.list[i].next == first)
            .find(|&i| self.list[i].t == t)?;
        self.list.remove(at)
    }
}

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
            lats: [
                Lattice::at_rest(grid.nodes),
                Lattice::at_rest(grid.nodes),
                Lattice::at_rest(grid.nodes),
            ],
            cur: 0,
            st: Scalars::REST,
            kinks: Corners::new(),
            head: (0.0, 0.0),
            theta: 0.0,
            prov_dv: 0.0,
            lazy: OnceCell::new(),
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
        let old = self.grid.coeffs;
        self.grid = Grid::new(&self.params);
        if self.grid.coeffs != old {
            // The node variables depend on the coefficients; the physical state does not.
            self.lats[self.cur].convert(&old, &self.grid.coeffs);
        }
        Ok(())
    }

    /// Selects the compiled variant of the update (for tests and benchmarks). Asking for one
    /// this CPU does not run gives the fastest that it runs below it.
    pub fn set_kernel(&mut self, kernel: Kernel) {
        self.kernel = kernel.supported();
    }

    /// The compiled variant in use.
    pub fn kernel(&self) -> Kernel {
        self.kernel
    }

    /// Back to rest at `t = 0`, input 0, peaks cleared.
    pub fn reset(&mut self) {
        self.lats[self.cur].fill_rest();
        self.st = Scalars::REST;
        self.kinks.clear();
        self.update_outputs();
    }

    /// The internal step `dt = dx / c` in s.
    pub fn internal_step_size(&self) -> f64 {
        self.grid.dt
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
        // The same input function again (a host that sets a held input at every step): nothing
        // to do, and nothing to look at.
        if derivative == self.st.slope && value == self.st.input_at(self.st.time) {
            return Ok(());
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
        let target = self.st.time + h;
        if !(h.is_finite() && h > 0.0 && target.is_finite()) {
            return Err(self.invalid_step(h));
        }
        let (last, _) = self.position(target);
        let saved_scalars = self.st;
        let saved_outputs = (self.head, self.theta, self.prov_dv);
        let start = self.cur;
        let stepping = last > self.st.step;
        if stepping {
            let finite;
            (self.cur, finite) = self.grid_steps_to(last);
            if !finite {
                return Err(self.roll_back(start, saved_scalars, saved_outputs, h));
            }
        }
        self.st.time = target;
        self.update_outputs();
        if !self.outputs_finite() {
            return Err(self.roll_back(start, saved_scalars, saved_outputs, h));
        }
        Ok(())
    }

    // Error paths out of line: the step that runs stays short.
    #[cold]
    #[inline(never)]
    fn invalid_step(&self, h: f64) -> StepError {
        StepError::InvalidStep(if h.is_finite() && h > 0.0 {
            format!("time {} + {h} s is not finite", self.st.time)
        } else {
            format!("communication step size must be a finite number > 0 s, got {h}")
        })
    }

    /// Restores the state at the start of a communication step that failed.
    #[cold]
    #[inline(never)]
    fn roll_back(
        &mut self,
        start: usize,
        saved: Scalars,
        outputs: ((f64, f64), f64, f64),
        h: f64,
    ) -> StepError {
        self.cur = start;
        self.st = saved;
        (self.head, self.theta, self.prov_dv) = outputs;
        self.lazy = OnceCell::new();
        StepError::NonFinite(format!(
            "the step from t = {} s by {h} s would make the solution non-finite; \
             the state is kept at t = {} s",
            saved.time, saved.time
        ))
    }

    /// Head acceleration at the current time, in m/s2 (the same as in [`Rod::outputs`], without
    /// computing the others).
    pub fn head_acceleration(&self) -> f64 {
        self.head.0
    }

    /// Outputs at the current time.
    pub fn outputs(&self) -> &Outputs {
        &self.lazy_outputs().0
    }

    /// First time derivatives of the outputs at the current time (the slope of the
    /// interpolation between grid times).
    pub fn output_rates(&self) -> &Outputs {
        &self.lazy_outputs().1
    }

    /// Running extremes since the last reset.
    pub fn peaks(&self) -> &Peaks {
        &self.st.peaks
    }

    /// Largest elastic strain `|sigma| / E` seen so far; the model assumes small strains.
    pub fn max_strain(&self) -> f64 {
        self.st.max_abs_stress / self.params.youngs_modulus
    }

    /// The committed lattice.
    fn lat(&self) -> &Lattice {
        &self.lats[self.cur]
    }

    /// `p` of one pair at every node.
    fn p_profile(&self, u: &[f64], d: &[f64]) -> Vec<f64> {
        let c = &self.grid.coeffs;
        u.iter().zip(d).map(|(&u, &d)| c.p(u, d)).collect()
    }

    /// `q` of one pair at every node.
    fn q_profile(&self, u: &[f64], d: &[f64]) -> Vec<f64> {
        let c = &self.grid.coeffs;
        u.iter().zip(d).map(|(&u, &d)| c.q(u, d)).collect()
    }

    /// Nodal stresses `sigma(i dx)` at the last grid time, in Pa.
    pub fn stress_profile(&self) -> Vec<f64> {
        self.q_profile(&self.lat().u2, &self.lat().d2)
    }

    /// Nodal accelerations at the last grid time, in m/s2.
    pub fn acceleration_profile(&self) -> Vec<f64> {
        self.p_profile(&self.lat().u1, &self.lat().d1)
    }

    /// Nodal stress rates at the last grid time, in Pa/s.
    pub fn stress_rate_profile(&self) -> Vec<f64> {
        self.q_profile(&self.lat().u1, &self.lat().d1)
    }

    /// Copies the whole state (and the parameters) of `other`; no allocation when both have the
    /// same number of cells.
    pub fn copy_state_from(&mut self, other: &Rod) {
        self.params = other.params;
        self.grid = other.grid;
        let (cur, nodes) = (self.cur, self.grid.nodes);
        for (i, lat) in self.lats.iter_mut().enumerate() {
            if i == cur || lat.u1.len() != nodes {
                lat.copy_from(other.lat());
            }
        }
        self.st = other.st;
        self.kinks.clone_from(&other.kinks);
        self.head = other.head;
        self.theta = other.theta;
        self.prov_dv = other.prov_dv;
        self.lazy = other.lazy.clone();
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
        if let Some(last) = self.kinks.take(t, self.params.wave_travel_time()) {
            jump += last.jump;
            slope += last.slope;
        }
        let scale = value.abs().max(self.st.input_at(self.st.time).abs());
        if jump.abs() + slope.abs() * self.grid.dt <= 1e-12 * scale {
            return;
        }
        self.kinks
            .push(Kink::new(t, jump, slope, self.params.wave_travel_time()));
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
        let dt = self.grid.dt;
        let (tm, tn) = (self.grid_time(), self.grid.grid_time(self.st.step + 1));
        let eps = SNAP * dt;
        // No arrival is due before the next grid time (and none has passed unnoticed).
        if theta == 0.0 || self.kinks.due() >= tn - eps {
            return (0.0, 0.0);
        }
        self.arrivals(theta, (tm, tn))
    }

    /// The corrections of [`Rod::kink_correction`] when an arrival may be due.
    #[inline(never)]
    fn arrivals(&mut self, theta: f64, (tm, tn): (f64, f64)) -> (f64, f64) {
        let dt = self.grid.dt;
        let eps = SNAP * dt;
        let t = self.st.time;
        let tau = self.params.wave_travel_time();
        let alpha = 0.5 * self.params.youngs_modulus * self.params.fluidity();
        let (mut value, mut rate) = (0.0, 0.0);
        // The corners the grid has passed are at the front: on to their next arrival, or
        // forgotten once their front has decayed below any effect on the head.
        while let Some(k) = self.kinks.list.front() {
            if k.next >= tm - eps {
                break;
            }
            if let Some(mut k) = self.kinks.list.pop_front() {
                (k.j, k.next) = first_arrival(k.t, tm - eps, tau);
                if alpha * (2.0 * k.j + 1.0) * tau < FORGET {
                    self.kinks.insert(k);
                }
            }
        }
        // The first arrival at or after tm. One exactly at tm counts: the grid value there is
        // the left limit of a jump (the lattice carries a front at its old value), so the
        // interval after it still needs the jump.
        let at = Arrival {
            t,
            theta,
            tn,
            dt,
            tau,
            alpha,
        };
        for k in self.kinks.list.iter() {
            if k.next >= tn - eps {
                break;
            }
            let (v, r) = at.correction(k, k.j, k.next);
            value += v;
            rate += r;
        }
        (value, rate)
    }

    /// Grid index of the last grid time at or before `t`, and the fraction of a step beyond it
    /// (exactly 0 when `t` is within the snapping tolerance of a grid time).
    fn position(&self, t: f64) -> (u64, f64) {
        let r = t / self.grid.dt;
        let tol = SNAP + 8.0 * r.abs() * f64::EPSILON;
        // Truncation is the floor for the non-negative values that matter (and 0 below), and
        // needs no call into the maths library on baseline x86-64.
        let m = ((r + tol) as u64) as f64;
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
        self.st.increment(self.grid_time(), t)
    }

    /// Base velocity `v(0)` at the last grid time, in m/s.
    pub fn base_velocity(&self) -> f64 {
        self.st.base_v
    }

    /// Nodal velocities relative to the base, `v(x) - v(0)`, at the last grid time, in m/s.
    pub fn relative_velocity_profile(&self) -> Vec<f64> {
        self.p_profile(&self.lat().u2, &self.lat().d2)
    }

    /// Runs the internal steps up to grid step `last` from the committed lattice into the two
    /// others (the committed one stays intact for a rollback), with the peaks over every lattice;
    /// returns the lattice reached and whether it is finite.
    fn grid_steps_to(&mut self, last: u64) -> (usize, bool) {
        let Rod {
            lats,
            st,
            grid,
            kernel,
            cur,
            params,
            ..
        } = self;
        let s0 = st.step;
        let order = kernel::Order::new(*cur, last - s0);
        let seg = *st;
        let grid = *grid;
        let t = |k: u64| grid.grid_time(s0 + k);
        let mut tracking = kernel::Tracking {
            beta: grid.coeffs.beta,
            peak: st.peaks.compressive_stress,
            max_abs: st.max_abs_stress,
            found: None,
        };
        let mut hooks = StepHooks {
            seg,
            grid,
            s0,
            half_dt: 0.5 * grid.dt,
            st,
        };
        kernel::run(
            *kernel,
            &grid.coeffs,
            lats,
            order,
            &mut hooks,
            &mut tracking,
        );
        let st = hooks.st;
        let reached = order.last();
        let ext = kernel::finish(*kernel, &lats[reached]);
        tracking.fold((ext.min, ext.max), &lats[reached], order.steps);
        if let Some((node, k)) = tracking.found {
            let pk = &mut st.peaks;
            pk.compressive_stress = tracking.peak;
            pk.compressive_stress_position = node_position(&grid, params, node);
            pk.compressive_stress_time = t(k);
        }
        st.max_abs_stress = tracking.max_abs;
        (reached, ext.finite)
    }

    /// Stress at node `i` one grid step after the committed state, from the committed state and
    /// the base velocity's provisional increment `dv` (the kernel's formulas, for one node).
    fn provisional_stress(&self, i: usize, dv: f64) -> f64 {
        let n = self.grid.nodes - 1;
        let (c, lat) = (&self.grid.coeffs, self.lat());
        let (u, d) = (&lat.u2, &lat.d2);
        if i == 0 {
            // The incoming u'[0] (before the shift) against the base's p = dv.
            2.0 * c.beta * (c.leftward(u[1], d[1]) - dv)
        } else if i == n {
            0.0
        } else {
            c.beta * (c.leftward(u[i + 1], d[i + 1]) - c.rightward(u[i - 1], d[i - 1]))
        }
    }

    /// The head acceleration and its rate at the communication time (every step: hosts read it,
    /// and its peak is tracked between grid times too); the other outputs wait until asked for.
    fn update_outputs(&mut self) {
        let n = self.grid.nodes - 1;
        let (_, theta) = self.position(self.st.time);
        let (kink, kink_rate) = self.kink_correction(theta);
        let c = self.grid.coeffs;
        let lat = &self.lats[self.cur];
        let grid = lat.d1[n];
        let prov = c.rightward(lat.u1[n - 1], lat.d1[n - 1]);
        let value = if theta == 0.0 {
            grid
        } else {
            (1.0 - theta) * grid + theta * prov + kink
        };
        let rate = (prov - grid) / self.grid.dt + kink_rate;
        self.theta = theta;
        self.prov_dv = self.base_increment(self.grid.grid_time(self.st.step + 1));
        self.head = (value, rate);
        self.lazy = OnceCell::new();
        if theta > 0.0 && value > self.st.peaks.head_acceleration {
            self.st.peaks.head_acceleration = value;
            self.st.peaks.head_acceleration_time = self.st.time;
        }
    }

    /// All outputs and their rates at the communication time: linear in time between the
    /// committed grid time and a provisional next one (the head acceleration from
    /// `update_outputs`, with its kink correction).
    fn compute_outputs(&self) -> (Outputs, Outputs) {
        let n = self.grid.nodes - 1;
        let theta = self.theta;
        let c = self.grid.coeffs;
        let lat = self.lat();
        let head_w = lat.d2[n];
        // Values at the committed grid time.
        let mut grid = Outputs {
            head_acceleration: self.head.0,
            head_velocity: self.st.base_v + head_w,
            stress: [0.0; STATIONS],
            compression: self.st.compression,
        };
        // Provisional values one grid step later, from the input at the communication time
        // extrapolated.
        let dv = self.prov_dv;
        let next_w = c.rightward(lat.u2[n - 1], lat.d2[n - 1]) - dv;
        let mut prov = Outputs {
            head_acceleration: self.head.0,
            head_velocity: (self.st.base_v + dv) + next_w,
            stress: [0.0; STATIONS],
            compression: self.st.compression + 0.5 * self.grid.dt * (-head_w - next_w),
        };
        for (j, &(i0, w)) in self.grid.stations.iter().enumerate() {
            if w == 0.0 {
                grid.stress[j] = c.q(lat.u2[i0], lat.d2[i0]);
                prov.stress[j] = self.provisional_stress(i0, dv);
            } else {
                grid.stress[j] = (1.0 - w) * c.q(lat.u2[i0], lat.d2[i0])
                    + w * c.q(lat.u2[i0 + 1], lat.d2[i0 + 1]);
                prov.stress[j] = (1.0 - w) * self.provisional_stress(i0, dv)
                    + w * self.provisional_stress(i0 + 1, dv);
            }
        }

        let inv_dt = 1.0 / self.grid.dt;
        let lerp = |g: f64, p: f64| (1.0 - theta) * g + theta * p;
        let rate = |g: f64, p: f64| (p - g) * inv_dt;
        let mut out = grid;
        let mut rates = Outputs {
            head_acceleration: self.head.1,
            ..Outputs::default()
        };
        if theta > 0.0 {
            out.head_velocity = lerp(grid.head_velocity, prov.head_velocity);
            out.compression = lerp(grid.compression, prov.compression);
            for j in 0..STATIONS {
                out.stress[j] = lerp(grid.stress[j], prov.stress[j]);
            }
        }
        rates.head_velocity = rate(grid.head_velocity, prov.head_velocity);
        rates.compression = rate(grid.compression, prov.compression);
        for j in 0..STATIONS {
            rates.stress[j] = rate(grid.stress[j], prov.stress[j]);
        }
        (out, rates)
    }

    /// The outputs and rates, computed on first use after a change.
    fn lazy_outputs(&self) -> &(Outputs, Outputs) {
        self.lazy.get_or_init(|| self.compute_outputs())
    }

    /// Whether the outputs computed every step, and the scalars the others come from, are
    /// finite (the lattice is checked by `kernel::finish`).
    fn outputs_finite(&self) -> bool {
        [
            self.head.0,
            self.head.1,
            self.st.base_v,
            self.st.compression,
        ]
        .iter()
        .all(|x| x.is_finite())
    }
}

/// The rod's side of a communication step's internal steps (see [`kernel::Hooks`]).
struct StepHooks<'a> {
    /// The scalars at the start (for the input segment).
    seg: Scalars,
    grid: Grid,
    /// Grid steps committed at the start.
    s0: u64,
    half_dt: f64,
    st: &'a mut Scalars,
}

impl StepHooks<'_> {
    fn t(&self, k: u64) -> f64 {
        self.grid.grid_time(self.s0 + k)
    }
}

impl kernel::Hooks for StepHooks<'_> {
    fn base_a(&self, k: u64) -> f64 {
        self.seg.input_at(self.t(k + 1))
    }

    fn dv(&self, k: u64) -> f64 {
        self.seg.increment(self.t(k), self.t(k + 1))
    }

    fn head(&mut self, k: u64, a: f64) {
        let t = self.t(k + 1);
        let pk = &mut self.st.peaks;
        if a > pk.head_acceleration {
            pk.head_acceleration = a;
            pk.head_acceleration_time = t;
        }
    }

    fn velocity(&mut self, dv: f64, before: f64, after: f64) {
        let st = &mut *self.st;
        st.step += 1;
        st.accumulate_base_velocity(dv);
        st.compression += self.half_dt * (before + after);
    }
}

/// What the correction for one arrival inside the grid interval `[tm, tn]` depends on.
struct Arrival {
    /// Communication time, its fraction `theta` of the interval, the interval's end.
    t: f64,
    theta: f64,
    tn: f64,
    dt: f64,
    tau: f64,
    alpha: f64,
}

impl Arrival {
    /// Corrections of the value and the rate for corner `k` arriving for the `j`-th time at
    /// `ta`: the exact difference between the kinked and the straight line over the interval.
    fn correction(&self, k: &Kink, j: f64, ta: f64) -> (f64, f64) {
        let Arrival {
            t,
            theta,
            tn,
            dt,
            tau,
            alpha,
        } = *self;
        let delay = (2.0 * j + 1.0) * tau;
        let sign = if (j as u64) % 2 == 0 { 2.0 } else { -2.0 };
        let w = sign * (-alpha * delay).exp();
        let jump = w * k.jump;
        let slope = w * (k.slope + k.jump * alpha * alpha * delay * 0.5);
        let h = if t > ta { 1.0 } else { 0.0 };
        (
            jump * (h - theta) + slope * ((t - ta).max(0.0) - theta * (tn - ta)),
            -jump / dt + slope * (h - (tn - ta) / dt),
        )
    }
}

/// Position in m of node `node` (the head exactly at the length).
fn node_position(grid: &Grid, params: &RodParams, node: usize) -> f64 {
    if node + 1 == grid.nodes {
        params.length
    } else {
        node as f64 * grid.dx
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The corrections from scratch: every remembered corner's first arrival at or after the
    /// grid time, summed when it falls inside the interval (no cache, no order).
    fn from_scratch(rod: &Rod) -> (f64, f64) {
        let (_, theta) = rod.position(rod.st.time);
        if theta == 0.0 {
            return (0.0, 0.0);
        }
        let dt = rod.grid.dt;
        let (tm, tn) = (rod.grid_time(), rod.grid.grid_time(rod.st.step + 1));
        let eps = SNAP * dt;
        let tau = rod.params.wave_travel_time();
        let at = Arrival {
            t: rod.st.time,
            theta,
            tn,
            dt,
            tau,
            alpha: 0.5 * rod.params.youngs_modulus * rod.params.fluidity(),
        };
        let mut sum = (0.0, 0.0);
        for k in &rod.kinks.list {
            let (j, ta) = first_arrival(k.t, tm - eps, tau);
            if ta < tn - eps {
                let (v, r) = at.correction(k, j, ta);
                sum = (sum.0 + v, sum.1 + r);
            }
        }
        sum
    }

    #[test]
    fn corners_in_arrival_order_give_the_corrections_from_scratch() {
        for material in [Material::Elastic, Material::Maxwell] {
            let p = RodParams {
                material,
                cells: 40,
                ..RodParams::default()
            };
            let mut rod = Rod::new(p).unwrap();
            let h = 0.37 * p.internal_step_size() * 7.0;
            // An input that changes at every communication point, for longer than KINKS
            // corners: the oldest are dropped, the others arrive again and again.
            for step in 0..600 {
                let t = rod.time();
                let value = 40.0 * (30.0 * t).sin();
                rod.set_input(value, 0.0).unwrap();
                if step % 4 == 0 {
                    // A host that sets the derivative after the value: one corner.
                    rod.set_input(value, (step % 3) as f64).unwrap();
                }
                rod.advance(h).unwrap();
                assert!(rod.kinks.list.len() <= KINKS);
                assert!(rod
                    .kinks
                    .list
                    .iter()
                    .zip(rod.kinks.list.iter().skip(1))
                    .all(|(a, b)| a.next <= b.next));
                let (theta, mut copy) = (rod.theta, rod.clone());
                let cached = copy.kink_correction(theta);
                let scratch = from_scratch(&rod);
                let scale = 1e-12 * (1.0 + cached.0.abs() + scratch.0.abs());
                assert!(
                    (cached.0 - scratch.0).abs() <= scale,
                    "{material:?} step {step}: {cached:?} vs {scratch:?}"
                );
                let rate_scale = 1e-12 * (1.0 + cached.1.abs() + scratch.1.abs());
                assert!(
                    (cached.1 - scratch.1).abs() <= rate_scale,
                    "{material:?} {step}"
                );
            }
            // A state with a full list of corners continues bit for bit.
            let mut bytes = Vec::new();
            rod.encode_state(&mut bytes);
            let mut restored = Rod::new(p).unwrap();
            restored.decode_state(&bytes).unwrap();
            for step in 0..200 {
                for r in [&mut rod, &mut restored] {
                    let t = r.time();
                    r.set_input(40.0 * (30.0 * t).sin(), (step % 3) as f64)
                        .unwrap();
                    r.advance(h).unwrap();
                }
                assert_eq!(rod.outputs(), restored.outputs(), "{material:?} {step}");
                assert_eq!(rod.output_rates(), restored.output_rates());
            }
        }
    }
}
