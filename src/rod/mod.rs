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
//!
//! # Two pairs, two paces
//!
//! The pairs are independent, and a host loop usually reads the head acceleration only. So a
//! step advances the acceleration pair, and the velocity pair lags behind by at most
//! [`CATCH_UP`] internal steps: it catches up, with the same operations in the same order (the
//! same bits), when an output that depends on it, the peaks or the state are read, or when the
//! queue is full. Nothing is checked for non-finite values after a step: a bound on the node
//! variables, kept before every step, proves that they stay far below overflow; only when it
//! gets near does the step check the lattices (and roll back if they are not finite).

mod closure;
mod front;
mod kernel;
mod law;
mod params;
mod state;

pub use kernel::Kernel;
pub use params::{Material, ParamError, RodParams, CELLS_MAX, CELLS_MIN};
pub use state::StateError;

use closure::Head;
use kernel::Pair;
use law::Coeffs;
use std::cell::{OnceCell, Ref, RefCell};
use std::collections::VecDeque;
use std::fmt;

/// Standard gravity in m/s2, for the preload (`RodParams::gravity_preload`).
pub const GRAVITY: f64 = 9.80665;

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
    /// Largest total compressive strain `-U_x` anywhere in the rod (positive in compression;
    /// elastic and viscous parts together).
    pub strain: f64,
    /// Where it occurred, in m from the hip.
    pub strain_position: f64,
    /// When it occurred, in s.
    pub strain_time: f64,
    /// Most compressive (most negative) stress at the hip, in Pa.
    pub hip_stress: f64,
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
    head: Head,
    /// `g dt` when gravity acts on the rod (the preload), else 0.
    gravity_dt: f64,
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
        let coeffs = Coeffs::new(p, dx);
        Grid {
            nodes: n + 1,
            dx,
            dt: dx / c,
            coeffs,
            head: Head::new(p.head_mass, p.cross_section_area, dx / c, coeffs.r),
            gravity_dt: if p.gravity_preload {
                GRAVITY * (dx / c)
            } else {
                0.0
            },
            stations,
        }
    }

    /// Whether the lattices carry a memory field (both pairs) and a viscous-strain field (the
    /// velocity pair).
    fn fields(&self) -> (bool, bool) {
        (
            self.coeffs.mem.is_some() || self.coeffs.cross.is_some(),
            matches!(self.coeffs.strain, law::Strain::Viscous { .. }) || self.arm(),
        )
    }

    /// Whether the rate-dependent dashpot sits in the standard linear solid's arm: then the
    /// acceleration pair carries a memory field `f` too (see `law::cross`).
    fn arm(&self) -> bool {
        self.coeffs.cross.is_some_and(|x| x.arm.is_some())
    }

    /// The velocity pair's shift over one internal step for the base's increment `dv`.
    #[inline(always)]
    fn shift(&self, dv: f64) -> f64 {
        if self.gravity_dt == 0.0 {
            dv
        } else {
            dv + self.gravity_dt
        }
    }

    /// No fronts, for this grid's law and head.
    fn fronts(&self, p: &RodParams) -> front::Fronts {
        let z = p.density * p.wave_speed();
        front::Fronts::new(&self.coeffs, self.head, p.cells.into(), self.dt, z)
    }

    fn grid_time(&self, step: u64) -> f64 {
        // Through i64, one instruction on x86-64 (u64 needs several); the same value for every
        // step count below 2^63.
        (step as i64) as f64 * self.dt
    }
}

/// The input function of the current communication step: `g(t) = g0 + slope (t - t0)` from
/// `t0` (a communication point, or the grid time it snaps to) on.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Segment {
    t0: f64,
    /// Integral of the input from the grid time to `t0` (0 when the segment starts on or before
    /// the grid time).
    dv0: f64,
    g0: f64,
    slope: f64,
}

impl Segment {
    const REST: Segment = Segment {
        t0: 0.0,
        dv0: 0.0,
        g0: 0.0,
        slope: 0.0,
    };

    /// Input at time `t` of the segment.
    fn input_at(&self, t: f64) -> f64 {
        self.g0 + self.slope * (t - self.t0)
    }

    /// Exact increment `V(t) - V(tg)` of the base velocity for `t` in `[tg, tg + dt]` from the
    /// grid time `tg` of the committed state or later, integrating the linear input of the
    /// segment (which may start inside the interval, after `dv0` of it).
    fn increment(&self, tg: f64, t: f64) -> f64 {
        let (start, dv0) = if self.t0 > tg {
            (self.t0, self.dv0)
        } else {
            (tg, 0.0)
        };
        if t <= start {
            return dv0;
        }
        dv0 + (t - start) * 0.5 * (self.input_at(start) + self.input_at(t))
    }
}

/// The scalar state of the acceleration pair and the input, kept together so that a rollback is
/// a plain copy.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Scalars {
    /// Grid steps committed; the acceleration lattice holds grid time `step * dt`.
    step: u64,
    /// Communication time.
    time: f64,
    seg: Segment,
    /// Largest head acceleration so far and when.
    peak_head: f64,
    peak_head_time: f64,
    /// An upper bound of every `|u|`, `|d|` of both pairs and of the base velocity, the velocity
    /// pair's pending internal steps included (see `Rod::grow_bound`).
    bound: f64,
    /// An upper bound of `|compression|`, likewise.
    bound_compression: f64,
}

impl Scalars {
    const REST: Scalars = Scalars {
        step: 0,
        time: 0.0,
        seg: Segment::REST,
        peak_head: 0.0,
        peak_head_time: 0.0,
        bound: 0.0,
        bound_compression: 0.0,
    };
}

/// The scalar state of the velocity pair.
#[derive(Clone, Copy, Debug, PartialEq)]
struct VelScalars {
    /// Grid steps the velocity lattice has taken (`<= Scalars::step`).
    step: u64,
    /// Base velocity `V` at that grid time, as the unevaluated sum `base_v + base_v_lo`: a running
    /// integral over many steps, kept by compensated summation so that it stays correctly
    /// rounded however the communication steps split it.
    base_v: f64,
    base_v_lo: f64,
    /// `u(0) - u(L)` at that grid time, by the trapezoidal rule on `v(0) - v(L)`.
    compression: f64,
    /// Most compressive stress so far, where and when.
    peak: f64,
    peak_position: f64,
    peak_time: f64,
    /// Most compressive total strain so far (negative), where and when.
    peak_strain: f64,
    peak_strain_position: f64,
    peak_strain_time: f64,
    /// The node of the strain peak.
    peak_strain_node: u64,
    /// Most compressive stress at the hip so far.
    peak_hip: f64,
    /// The rate-dependent dashpot's largest `p = (|r| / r_h)^n` so far (0 for the other laws):
    /// where its effective relaxation time was smallest.
    peak_rate_power: f64,
    /// Whether the current lattice's extremes are in the peaks (every earlier one's are).
    folded: bool,
}

impl VelScalars {
    const REST: VelScalars = VelScalars {
        step: 0,
        base_v: 0.0,
        base_v_lo: 0.0,
        compression: 0.0,
        peak: 0.0,
        peak_position: 0.0,
        peak_time: 0.0,
        peak_strain: 0.0,
        peak_strain_position: 0.0,
        peak_strain_time: 0.0,
        peak_strain_node: 0,
        peak_hip: 0.0,
        peak_rate_power: 0.0,
        folded: true,
    };

    /// The stress peak's tracking from here on.
    fn tracking(&self, beta: f64) -> kernel::Tracking {
        kernel::Tracking {
            beta,
            peak: self.peak,
            found: None,
            strain: self.peak_strain,
            strain_found: None,
            strain_hint: usize::try_from(self.peak_strain_node).unwrap_or(0),
            hip: self.peak_hip,
        }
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

/// The internal steps of one communication step that the velocity pair has still to take: they
/// follow each other from `VelScalars::step` on.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Run {
    seg: Segment,
    steps: u64,
    /// The communication point at the end of the run (see [`Point`]).
    point: Point,
}

/// A communication point between grid times: its fraction `theta` of the grid interval and the
/// velocity pair's provisional shift over it. The lumbar load's peak counts the hip stress
/// there (the outputs' interpolation) as well as at the grid times, computed when the velocity
/// pair reaches that grid time rather than at every step.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Point {
    theta: f64,
    shift: f64,
}

impl Point {
    /// A grid time.
    const GRID: Point = Point {
        theta: 0.0,
        shift: 0.0,
    };
}

/// The hip stress at communication point `pt` after the velocity lattice `lat` of a linear law:
/// the outputs' interpolation between `lat` and the provisional next lattice.
fn hip_stress_at(c: &Coeffs, lat: &Pair, pt: Point) -> f64 {
    at_point(c.q(lat.u[0], lat.d[0]), pt, || {
        provisional_hip_stress(c, lat, pt.shift)
    })
}

/// A value at communication point `pt` from its value `now` at the grid time and its
/// provisional `next` one grid step later: the outputs' interpolation.
#[inline]
fn at_point(now: f64, pt: Point, next: impl FnOnce() -> f64) -> f64 {
    if pt.theta == 0.0 {
        now
    } else {
        (1.0 - pt.theta) * now + pt.theta * next()
    }
}

/// The hip stress one grid step after `lat` (a linear law), with the provisional shift: the
/// incoming `u'[0]` (before the shift) against the base's `p = shift`.
fn provisional_hip_stress(c: &Coeffs, lat: &Pair, shift: f64) -> f64 {
    2.0 * c.beta * (c.next_u(lat, 0) - shift)
}

/// The velocity pair: the stresses, the head velocity and the compression. No host needs them
/// at every step of a loop that reads the head acceleration, so the pair lags behind the
/// acceleration pair and catches up, with the same operations in the same order, when an output
/// that depends on it is read, when the state is saved, or when [`CATCH_UP`] internal steps are
/// pending: the same values, computed in batches that keep the code and the data in the caches.
#[derive(Clone, Debug)]
struct Velocity {
    /// As the acceleration pair's: `lats[cur]` is current, the others are written in turn.
    lats: [Pair; 3],
    cur: usize,
    st: VelScalars,
    /// Pending communication steps (at most `RUNS`), and their internal steps in all.
    runs: Vec<Run>,
    pending: u64,
}

/// Internal steps that the stresses may lag behind the head acceleration when nothing reads
/// them ([`Rod::max_strain_so_far`]): at N = 100 and 1 ms steps about 20 communication steps,
/// 19 ms of simulated time.
pub const CATCH_UP: u64 = 64;
/// Communication steps that it may lag behind (each with at least one internal step).
const RUNS: usize = 64;

/// Magnitudes below which every value of a step, the stresses `beta (u - d)` included, stays
/// finite with room to spare.
const LIMIT: f64 = 1e300;

/// [`LIMIT`] for the rate-dependent dashpot (see `law::cross`, "Value bound").
const CROSS_LIMIT: f64 = 1e100;

impl Velocity {
    fn new(nodes: usize, memory: bool, viscous: bool) -> Velocity {
        Velocity {
            lats: [
                Pair::at_rest(nodes, memory, viscous),
                Pair::at_rest(nodes, memory, viscous),
                Pair::at_rest(nodes, memory, viscous),
            ],
            cur: 0,
            st: VelScalars::REST,
            runs: Vec::with_capacity(RUNS),
            pending: 0,
        }
    }

    fn reset(&mut self) {
        self.lats[self.cur].fill_rest();
        self.st = VelScalars::REST;
        self.runs.clear();
        self.pending = 0;
    }

    /// Queues the internal steps of a communication step; tells whether to catch up now.
    fn push(&mut self, run: Run) -> bool {
        self.runs.push(run);
        self.pending += run.steps;
        self.pending >= CATCH_UP || self.runs.len() == RUNS
    }

    /// Takes the pending internal steps, and the hip stress at each run's communication point.
    fn catch_up(&mut self, rod: &Fixed) {
        for i in 0..self.runs.len() {
            let run = self.runs[i];
            if run.steps > 0 {
                self.steps(run, rod);
            }
            self.fold_point(rod, run.point);
        }
        self.runs.clear();
        self.pending = 0;
    }

    /// The internal steps of one run, with the stress peak over every lattice but the last.
    fn steps(&mut self, run: Run, rod: &Fixed) {
        let grid = rod.grid;
        let order = kernel::Order::new(self.cur, run.steps);
        let st = &mut self.st;
        let s0 = st.step;
        let mut tracking = st.tracking(grid.coeffs.beta);
        let mut hooks = VelHooks {
            seg: run.seg,
            grid,
            s0,
            half_dt: 0.5 * grid.dt,
            st,
        };
        kernel::velocity(
            rod.kernel,
            &grid.coeffs,
            grid.head,
            &mut self.lats,
            order,
            &mut hooks,
            &mut tracking,
        );
        self.cur = order.last();
        self.st.folded = false;
        self.record(&tracking, s0, rod);
    }

    /// Takes a new stress peak found from grid step `s0` on into the scalars.
    fn record(&mut self, tracking: &kernel::Tracking, s0: u64, rod: &Fixed) {
        let st = &mut self.st;
        if let Some((node, k)) = tracking.found {
            st.peak = tracking.peak;
            st.peak_position = node_position(&rod.grid, &rod.params, node);
            st.peak_time = rod.grid.grid_time(s0 + k);
        }
        st.peak_hip = tracking.hip;
        if let Some((node, k)) = tracking.strain_found {
            st.peak_strain = tracking.strain;
            st.peak_strain_position = node_position(&rod.grid, &rod.params, node);
            st.peak_strain_time = rod.grid.grid_time(s0 + k);
            st.peak_strain_node = node as u64;
        }
    }

    /// Folds the hip stress at communication point `pt`, after the current lattice (of a linear
    /// law), into its peak.
    fn fold_point(&mut self, rod: &Fixed, pt: Point) {
        let s = hip_stress_at(&rod.grid.coeffs, &self.lats[self.cur], pt);
        if s < self.st.peak_hip {
            self.st.peak_hip = s;
        }
    }

    /// Catches up and folds the current lattice's extremes into the peaks.
    fn settle(&mut self, rod: &Fixed) {
        self.catch_up(rod);
        if !self.st.folded {
            let mut tracking = self.st.tracking(rod.grid.coeffs.beta);
            let lat = &self.lats[self.cur];
            if let Some(x) = &rod.grid.coeffs.cross {
                kernel::cross_track(x, lat, &mut tracking, 0);
            } else {
                let min = lat.min_difference();
                tracking.fold(min, lat, 0);
                tracking.fold_hip(lat);
                tracking.fold_strain(&rod.grid.coeffs.strain, lat, min, 0);
            }
            self.record(&tracking, self.st.step, rod);
            self.st.folded = true;
        }
    }
}

/// What the velocity pair's steps need of the rod.
#[derive(Clone, Copy, Debug)]
struct Fixed {
    params: RodParams,
    grid: Grid,
    kernel: Kernel,
}

/// The rod: parameters, committed grid state and the outputs at the communication time.
#[derive(Clone, Debug)]
pub struct Rod {
    params: RodParams,
    grid: Grid,
    kernel: Kernel,
    /// The acceleration pair in three lattices: the committed one (`acc[cur]`) and two that the
    /// out-of-place update alternates between within a communication step, so that the lattice
    /// at its start stays intact for a rollback without being copied.
    acc: [Pair; 3],
    cur: usize,
    st: Scalars,
    /// The velocity pair, which may lag behind (see [`Velocity`]); behind a cell because
    /// reading an output that depends on it makes it catch up.
    vel: RefCell<Velocity>,
    /// Recent corners of the input, for the kink correction of the head acceleration.
    kinks: Corners,
    /// The input jumps' fronts, carried analytically (see `front`).
    fronts: front::Fronts,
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
    /// A rod at rest at `t = 0`. Allocates the lattices; nothing allocates afterwards.
    pub fn new(params: RodParams) -> Result<Rod, ParamError> {
        params.validate()?;
        let grid = Grid::new(&params);
        let (memory, viscous) = grid.fields();
        let mut rod = Rod {
            params,
            grid,
            kernel: Kernel::detect(),
            acc: [
                Pair::at_rest(grid.nodes, memory, grid.arm()),
                Pair::at_rest(grid.nodes, memory, grid.arm()),
                Pair::at_rest(grid.nodes, memory, grid.arm()),
            ],
            cur: 0,
            st: Scalars::REST,
            vel: RefCell::new(Velocity::new(grid.nodes, memory, viscous)),
            kinks: Corners::new(),
            fronts: grid.fronts(&params),
            head: (0.0, 0.0),
            theta: 0.0,
            prov_dv: 0.0,
            lazy: OnceCell::new(),
        };
        rod.preload();
        rod.update_outputs();
        Ok(rod)
    }

    /// With the gravity preload, puts the velocity pair in the static 1 g state: at rest
    /// relative to the base, `sigma(x) = -rho g (L - x) - M g / A`, the memory of the standard
    /// linear solid at `-(1 - E_inf / E) sigma` (its arm relaxed), and the compression at
    /// `(rho g L^2 / 2 + M g L / A) / E_static`. It is an exact fixed point of the update (see
    /// `law::sls`), so a rod without input stays there.
    fn preload(&mut self) {
        let p = self.params;
        if !p.gravity_preload {
            return;
        }
        let (grid, c) = (self.grid, self.grid.coeffs);
        let head_stress = GRAVITY * p.head_mass / p.cross_section_area;
        let theta = p.equilibrium_modulus / p.youngs_modulus;
        let vel = self.vel.get_mut();
        let lat = &mut vel.lats[vel.cur];
        for i in 0..grid.nodes {
            let x = node_position(&grid, &p, i);
            let s = -p.density * GRAVITY * (p.length - x) - head_stress;
            (lat.u[i], lat.d[i]) = (c.r * s, -c.r * s);
            if grid.arm() {
                // At rest the dashpot's rate is 0 and its arm's stress m + (1 - theta) s too.
                (lat.w[i], lat.f[i]) = (0.0, -(1.0 - theta) * s);
            } else if let Some(w) = lat.w.get_mut(i) {
                *w = -c.r * (1.0 - theta) * s;
            }
        }
        let l = p.length;
        vel.st.compression =
            (0.5 * p.density * GRAVITY * l * l + head_stress * l) / p.static_modulus();
        vel.st.folded = false;
        self.st.bound = lat.max_abs();
        self.st.bound_compression = vel.st.compression.abs();
    }

    /// The parameters in use.
    pub fn params(&self) -> &RodParams {
        &self.params
    }

    fn fixed(&self) -> Fixed {
        Fixed {
            params: self.params,
            grid: self.grid,
            kernel: self.kernel,
        }
    }

    /// The velocity pair, caught up with the acceleration pair.
    fn velocity(&self) -> Ref<'_, Velocity> {
        let fixed = self.fixed();
        self.vel.borrow_mut().catch_up(&fixed);
        self.vel.borrow()
    }

    /// The velocity pair caught up, with the peaks over every lattice.
    fn settled(&self) -> Ref<'_, Velocity> {
        let fixed = self.fixed();
        self.vel.borrow_mut().settle(&fixed);
        self.vel.borrow()
    }

    /// Changes the viscosity (a tunable parameter) from the current time on.
    pub fn set_viscosity(&mut self, viscosity: f64) -> Result<(), ParamError> {
        params::check_positive("viscosity", "Pa s", viscosity)?;
        if self.params.cross_law() && viscosity.to_bits() != self.params.viscosity.to_bits() {
            return Err(ParamError::new(
                "viscosity",
                "viscosity cannot be changed during a run with rateDependentViscosity (not \
                 implemented yet)"
                    .to_string(),
            ));
        }
        RodParams {
            viscosity,
            ..self.params
        }
        .validate()?;
        // The pending steps run with the old coefficients, and the current lattice's extremes
        // are those under them (as if the velocity pair had kept pace).
        let fixed = self.fixed();
        self.vel.get_mut().settle(&fixed);
        self.params.viscosity = viscosity;
        let old = self.grid.coeffs;
        self.grid = Grid::new(&self.params);
        let z = self.params.density * self.params.wave_speed();
        self.fronts
            .retune(&self.grid.coeffs, self.grid.head, self.grid.dt, z);
        if self.grid.coeffs != old {
            // The node variables depend on the coefficients; the physical state does not.
            let vel = self.vel.get_mut();
            let base_v = vel.st.base_v.abs();
            let (acc, vel) = (&mut self.acc[self.cur], &mut vel.lats[vel.cur]);
            acc.convert(&old, &self.grid.coeffs);
            vel.convert(&old, &self.grid.coeffs);
            self.st.bound = acc.max_abs().max(vel.max_abs()).max(base_v);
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

    /// Whether input jumps from now on are carried at second order (on by default; off gives
    /// the plain scheme, first order after a jump, for benchmarks and tests that compare).
    pub fn set_jump_fronts(&mut self, on: bool) {
        self.fronts.wanted = on;
    }

    /// Back to rest at `t = 0`, input 0, peaks cleared.
    pub fn reset(&mut self) {
        self.acc[self.cur].fill_rest();
        self.vel.get_mut().reset();
        self.st = Scalars::REST;
        self.kinks.clear();
        self.fronts.clear();
        self.preload();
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
        let seg = &self.st.seg;
        if derivative == seg.slope && value == seg.input_at(self.st.time) {
            return Ok(());
        }
        let (_, theta) = self.position(self.st.time);
        self.record_kink(theta, value, derivative);
        // The input's level: its magnitude before and after, and how much either slope moves it
        // in a step (so that round-off at a zero crossing is no jump).
        let before = self.st.seg.input_at(self.st.time);
        let slopes = (self.st.seg.slope.abs() + derivative.abs()) * self.grid.dt;
        let level = before.abs().max(value.abs()).max(slopes);
        self.fronts
            .launch(self.st.step, theta, value - before, level);
        // A segment that starts on a grid time starts exactly there, so that steps that are
        // multiples of dt give bit-identical grid values whatever their lengths.
        let (t0, dv0) = if theta == 0.0 {
            (self.grid_time(), 0.0)
        } else {
            (self.st.time, self.base_increment(self.st.time))
        };
        self.st.seg = Segment {
            t0,
            dv0,
            g0: value,
            slope: derivative,
        };
        Ok(())
    }

    /// The input `(value, derivative)` at the current time.
    pub fn input(&self) -> (f64, f64) {
        (self.st.seg.input_at(self.st.time), self.st.seg.slope)
    }

    /// Advances the communication time by `h` seconds. On error nothing changes.
    pub fn advance(&mut self, h: f64) -> Result<(), StepError> {
        let target = self.st.time + h;
        if !(h.is_finite() && h > 0.0 && target.is_finite()) {
            return Err(self.invalid_step(h));
        }
        let (last, _) = self.position(target);
        // Dropped fronts change nothing; without them the steps need no corrections.
        self.fronts.compact();
        let mut saved = Saved {
            cur: self.cur,
            st: self.st,
            outputs: (self.head, self.theta, self.prov_dv),
            vel: None,
            fronts: self.fronts.active().then_some(self.fronts.phase),
        };
        let steps = last.saturating_sub(self.st.step);
        let mut deferred = false;
        if steps > 0 {
            if self.grow_bound(last) {
                if self.grid.coeffs.cross.is_some() {
                    // The rate-dependent dashpot: both pairs in lockstep (the queue is empty).
                    let vel = self.vel.get_mut();
                    saved.vel = Some((vel.cur, vel.st));
                    self.cross_steps(last);
                } else {
                    // Far from overflow: nothing can become non-finite, and the velocity pair
                    // can wait.
                    self.accelerate(last);
                    deferred = true;
                }
            } else {
                self.st = saved.st;
                if !self.checked_steps(last, &mut saved) {
                    return Err(self.roll_back(saved, h));
                }
            }
        }
        self.st.time = target;
        self.update_outputs();
        if !(self.head.0.is_finite() && self.head.1.is_finite()) {
            return Err(self.roll_back(saved, h));
        }
        self.queue_point(saved.st.seg, if deferred { steps } else { 0 });
        Ok(())
    }

    /// Queues the velocity pair's `steps` deferred internal steps of the step just taken and its
    /// communication point, or folds the point's hip stress now when nothing is pending.
    fn queue_point(&mut self, seg: Segment, steps: u64) {
        let point = Point {
            theta: self.theta,
            shift: self.grid.shift(self.prov_dv),
        };
        if steps > 0 || !self.vel.get_mut().runs.is_empty() {
            let fixed = self.fixed();
            let vel = self.vel.get_mut();
            if vel.push(Run { seg, steps, point }) {
                vel.catch_up(&fixed);
            }
            return;
        }
        let s = {
            let vel = self.vel.borrow();
            let lat = &vel.lats[vel.cur];
            at_point(self.stress_at(lat, 0), point, || {
                self.provisional_stress(lat, 0, point.shift)
            })
        };
        let st = &mut self.vel.get_mut().st;
        if s < st.peak_hip {
            st.peak_hip = s;
        }
    }

    /// Raises the bound of `|u|`, `|d|`, `|w|` (and of the compression) over the internal steps
    /// up to grid step `last`, and tells whether it stays below [`LIMIT`] (the stresses
    /// included). Every internal step multiplies the bound by at most the law's `growth` and
    /// adds at most `inject |g|` to the acceleration pair's and `inject |dV|` to the velocity
    /// pair's (see `kernel`; `n` steps of a growth `G` are within `G^n` times the bound plus
    /// `n` such additions), and rounding a relative `4 eps` at most; the input is linear over
    /// the step, so its largest magnitude is at an end.
    fn grow_bound(&mut self, last: u64) -> bool {
        let st = &mut self.st;
        let n = (last - st.step) as f64;
        let (seg, dt) = (st.seg, self.grid.dt);
        let g = seg
            .g0
            .abs()
            .max(seg.input_at(self.grid.grid_time(st.step + 1)).abs())
            .max(seg.input_at(self.grid.grid_time(last)).abs());
        let rounding = 1.0 + 1e-15 * n;
        let c = &self.grid.coeffs;
        // 1 exactly for the transport laws (inject 2) with a free head, whose bound is then the
        // sum alone.
        let per_step = c.growth * self.grid.head.growth(c.r);
        let growth = per_step.powi(i32::try_from(last - st.step).unwrap_or(i32::MAX));
        let inject = 0.5 * c.inject;
        let fronts = if self.fronts.active() {
            self.fronts.injection()
        } else {
            0.0
        };
        st.bound =
            (st.bound + n * ((2.0 + dt) * g * inject + fronts) + seg.dv0.abs()) * growth * rounding;
        // The compression adds dt (v(0) - v(L)) per step, |v(0) - v(L)| <= bound.
        st.bound_compression = (st.bound_compression + n * dt * st.bound) * rounding;
        // The rate-dependent dashpot's one-division forms multiply a rate by powers of it: far
        // from overflow below CROSS_LIMIT (see `law::cross`), the checked path above.
        let limit = if c.cross.is_some() {
            CROSS_LIMIT
        } else {
            LIMIT
        };
        st.bound * (1.0 + self.grid.coeffs.beta) <= limit && st.bound_compression <= LIMIT
    }

    /// The acceleration pair's internal steps up to grid step `last`, from the committed lattice
    /// into the two others, with the head acceleration's peak.
    fn accelerate(&mut self, last: u64) {
        let order = kernel::Order::new(self.cur, last - self.st.step);
        let mut hooks = AccHooks {
            seg: self.st.seg,
            grid: self.grid,
            s0: self.st.step,
            peak: (self.st.peak_head, self.st.peak_head_time),
            fronts: self.fronts.active().then_some(&mut self.fronts),
        };
        kernel::accelerate(
            self.kernel,
            &self.grid.coeffs,
            self.grid.head,
            &mut self.acc,
            order,
            &mut hooks,
        );
        (self.st.peak_head, self.st.peak_head_time) = hooks.peak;
        self.st.step = last;
        self.cur = order.last();
    }

    /// Both pairs' internal steps up to grid step `last` in lockstep, for the rate-dependent
    /// dashpot (see `law::cross`), with the head acceleration's and the stresses' peaks.
    fn cross_steps(&mut self, last: u64) {
        let fixed = self.fixed();
        let (grid, seg) = (self.grid, self.st.seg);
        let Some(x) = grid.coeffs.cross else {
            return;
        };
        let steps = last - self.st.step;
        let vel = self.vel.get_mut();
        vel.catch_up(&fixed);
        let acc_order = kernel::Order::new(self.cur, steps);
        let vel_order = kernel::Order::new(vel.cur, steps);
        let s0 = vel.st.step;
        let mut tracking = vel.st.tracking(grid.coeffs.beta);
        let mut peak_p = vel.st.peak_rate_power;
        let mut ah = AccHooks {
            seg,
            grid,
            s0: self.st.step,
            peak: (self.st.peak_head, self.st.peak_head_time),
            fronts: None,
        };
        let mut vh = VelHooks {
            seg,
            grid,
            s0,
            half_dt: 0.5 * grid.dt,
            st: &mut vel.st,
        };
        kernel::cross_steps(
            self.kernel,
            &x,
            (&mut self.acc, acc_order),
            (&mut vel.lats, vel_order),
            &mut ah,
            &mut vh,
            &mut tracking,
            &mut peak_p,
        );
        (self.st.peak_head, self.st.peak_head_time) = ah.peak;
        self.st.step = last;
        self.cur = acc_order.last();
        vel.cur = vel_order.last();
        vel.st.folded = false;
        vel.st.peak_rate_power = peak_p;
        vel.record(&tracking, s0, &fixed);
    }

    /// The internal steps up to grid step `last` for both pairs at once, checking the final
    /// lattices for non-finite values: for a step whose bound is near overflow. Whether they
    /// are finite; `saved` gets the velocity pair's state to roll back to.
    #[cold]
    #[inline(never)]
    fn checked_steps(&mut self, last: u64, saved: &mut Saved) -> bool {
        let fixed = self.fixed();
        let seg = self.st.seg;
        let vel = self.vel.get_mut();
        vel.catch_up(&fixed);
        saved.vel = Some((vel.cur, vel.st));
        if self.grid.coeffs.cross.is_some() {
            self.cross_steps(last);
        } else {
            self.accelerate(last);
            let vel = self.vel.get_mut();
            let run = Run {
                seg,
                steps: last - vel.st.step,
                point: Point::GRID,
            };
            vel.steps(run, &fixed);
        }
        let vel = self.vel.get_mut();
        let ext = kernel::finish(&self.acc[self.cur], &vel.lats[vel.cur]);
        vel.settle(&fixed);
        let finite = ext.finite && vel.st.base_v.is_finite() && vel.st.compression.is_finite();
        self.st.bound = ext.max_abs.max(vel.st.base_v.abs());
        self.st.bound_compression = vel.st.compression.abs();
        finite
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
    fn roll_back(&mut self, saved: Saved, h: f64) -> StepError {
        self.cur = saved.cur;
        self.st = saved.st;
        (self.head, self.theta, self.prov_dv) = saved.outputs;
        if let Some((cur, st)) = saved.vel {
            let vel = self.vel.get_mut();
            (vel.cur, vel.st) = (cur, st);
        }
        if let Some(phase) = saved.fronts {
            self.fronts.phase = phase;
        }
        self.lazy = OnceCell::new();
        // The failed step moved the corners' cached arrivals on to its grid time: back to the
        // first arrival at or after the restored one, so that a retried step sees them all.
        let (from, tau) = (
            self.grid_time() - SNAP * self.grid.dt,
            self.params.wave_travel_time(),
        );
        for k in self.kinks.list.iter_mut() {
            (k.j, k.next) = first_arrival(k.t, from, tau);
        }
        self.kinks
            .list
            .make_contiguous()
            .sort_by(|a, b| a.next.total_cmp(&b.next));
        let t = saved.st.time;
        StepError::NonFinite(format!(
            "the step from t = {t} s by {h} s would make the solution non-finite; \
             the state is kept at t = {t} s"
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
    pub fn peaks(&self) -> Peaks {
        let vel = self.settled();
        Peaks {
            head_acceleration: self.st.peak_head,
            head_acceleration_time: self.st.peak_head_time,
            compressive_stress: vel.st.peak,
            compressive_stress_position: vel.st.peak_position,
            compressive_stress_time: vel.st.peak_time,
            strain: -vel.st.peak_strain,
            strain_position: vel.st.peak_strain_position,
            strain_time: vel.st.peak_strain_time,
            hip_stress: vel.st.peak_hip,
        }
    }

    /// Largest total compressive strain `-U_x` so far (every node, every grid time); the model
    /// assumes small strains.
    pub fn max_strain(&self) -> f64 {
        -self.settled().st.peak_strain
    }

    /// [`Rod::max_strain`] over the grid times that the velocity pair has reached, without
    /// making it catch up (for a check after every step that must not undo the batching): at
    /// most [`CATCH_UP`] internal steps behind.
    pub fn max_strain_so_far(&self) -> f64 {
        -self.vel.borrow().st.peak_strain
    }

    /// The largest total compressive strain at the communication time (positive in
    /// compression): the last grid lattice and the provisional next one interpolated node by
    /// node, as the stress outputs are. The validity verdict looks at it between grid times, so
    /// that it sees a crossing at the first communication point after it. 0 on a grid time (the
    /// peak has it) and for the rate-dependent dashpot (whose peak over the grid times decides).
    pub fn strain_at_communication_point(&self) -> f64 {
        let theta = self.theta;
        let c = self.grid.coeffs;
        if theta == 0.0 || c.cross.is_some() {
            return 0.0;
        }
        let vel = self.velocity();
        let lat = &vel.lats[vel.cur];
        let shift = self.grid.shift(self.prov_dv);
        let mut worst = f64::INFINITY;
        for i in 0..self.grid.nodes {
            let x = lat.u[i] - lat.d[i];
            let x_next = self.provisional_stress(lat, i, shift) / c.beta;
            let (now, next) = match (c.strain, c.mem) {
                (law::Strain::Elastic { ce }, _) => (ce * x, ce * x_next),
                (law::Strain::Viscous { ce, cf }, _) => {
                    let f = lat.f[i];
                    (f + ce * x, (f + cf * x) + ce * x_next)
                }
                (law::Strain::Memory { a1, a2 }, Some(m)) => {
                    let w = lat.w[i];
                    let w_next = law::sls::renewed(&m, law::sls::kept(&m, x, w), x_next);
                    (a1 * x - a2 * w, a1 * x_next - a2 * w_next)
                }
                (law::Strain::Memory { .. }, None) => (0.0, 0.0),
            };
            worst = worst.min((1.0 - theta) * now + theta * next);
        }
        0.0 - worst
    }

    /// `p` of one pair at every node.
    fn p_profile(&self, lat: &Pair) -> Vec<f64> {
        let c = &self.grid.coeffs;
        lat.u.iter().zip(&lat.d).map(|(&u, &d)| c.p(u, d)).collect()
    }

    /// `q` of one pair at every node.
    fn q_profile(&self, lat: &Pair) -> Vec<f64> {
        let c = &self.grid.coeffs;
        lat.u.iter().zip(&lat.d).map(|(&u, &d)| c.q(u, d)).collect()
    }

    /// The stress at node `i` of the velocity lattice `lat`.
    #[inline]
    fn stress_at(&self, lat: &Pair, i: usize) -> f64 {
        let c = &self.grid.coeffs;
        match &c.cross {
            Some(x) => match &x.arm {
                Some(arm) => arm.stress(x, lat.u[i], lat.d[i], lat.w[i]),
                None => x.stress(lat.u[i], lat.d[i], lat.w[i]),
            },
            None => c.q(lat.u[i], lat.d[i]),
        }
    }

    /// Nodal stresses `sigma(i dx)` at the last grid time, in Pa.
    pub fn stress_profile(&self) -> Vec<f64> {
        let vel = self.velocity();
        let lat = &vel.lats[vel.cur];
        (0..self.grid.nodes)
            .map(|i| self.stress_at(lat, i))
            .collect()
    }

    /// The Maxwell dashpot's strain rate at every node at the last grid time, in 1/s: the
    /// rate-dependent dashpot's carried rate, or `stress / viscosity` for the linear one (zeros
    /// for the other materials).
    pub fn dashpot_rate_profile(&self) -> Vec<f64> {
        let vel = self.velocity();
        let lat = &vel.lats[vel.cur];
        match (&self.grid.coeffs.cross, self.params.material) {
            (Some(_), _) => lat.w.clone(),
            (None, Material::Maxwell) => (0..self.grid.nodes)
                .map(|i| self.stress_at(lat, i) / self.params.viscosity)
                .collect(),
            _ => vec![0.0; self.grid.nodes],
        }
    }

    /// Nodal accelerations at the last grid time, in m/s2.
    pub fn acceleration_profile(&self) -> Vec<f64> {
        self.p_profile(&self.acc[self.cur])
    }

    /// Nodal stress rates at the last grid time, in Pa/s.
    pub fn stress_rate_profile(&self) -> Vec<f64> {
        let lat = &self.acc[self.cur];
        match &self.grid.coeffs.cross {
            Some(x) => (0..self.grid.nodes)
                .map(|i| match &x.arm {
                    Some(arm) => arm.stress_rate(x, lat.u[i], lat.d[i], lat.f[i], lat.w[i]),
                    None => x.stress_rate(lat.u[i], lat.d[i], law::cross::Cross::share(lat.w[i])),
                })
                .collect(),
            None => self.q_profile(lat),
        }
    }

    /// The smallest effective relaxation time of the dashpot reached so far, in s: the
    /// relaxation time of the linear dashpot, or, for the rate-dependent one, `sigma' / E` at
    /// the largest strain rate reached (see `law::cross`).
    pub fn smallest_relaxation_time(&self) -> f64 {
        match &self.grid.coeffs.cross {
            Some(x) => {
                // The lockstep leaves nothing pending: the current lattice's p is in.
                let q = law::cross::Cross::share(self.vel.borrow().st.peak_rate_power);
                x.slope(q) * x.inv_arm
            }
            None => self.params.relaxation_time(),
        }
    }

    /// Remembers the corner that a new input makes with the continuation of the old one, when it
    /// is large enough to show in the head acceleration between grid times.
    fn record_kink(&mut self, theta: f64, value: f64, derivative: f64) {
        let t = if theta == 0.0 {
            self.grid_time()
        } else {
            self.st.time
        };
        let mut jump = value - self.st.seg.input_at(self.st.time);
        let mut slope = derivative - self.st.seg.slope;
        // Hosts often set the value and then its derivative at the same communication point:
        // both changes make one corner.
        if let Some(last) = self.kinks.take(t, self.params.wave_travel_time()) {
            jump += last.jump;
            slope += last.slope;
        }
        let scale = value.abs().max(self.st.seg.input_at(self.st.time).abs());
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
        // No arrival is due before the next grid time (and none has passed unnoticed); a head
        // mass has no jumps to correct for (see `closure::Head`).
        if theta == 0.0 || self.kinks.due() >= tn - eps || self.grid.head != Head::Free {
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
        let front = self.grid.coeffs.front;
        let alpha = front.alpha;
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
            front,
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
        // needs no call into the maths library on baseline x86-64; through i64, one instruction
        // each way (u64 needs several).
        let mi = (r + tol).max(0.0) as i64;
        let m = mi as f64;
        let theta = r - m;
        if theta.abs() <= tol || theta <= 0.0 {
            (mi as u64, 0.0)
        } else {
            (mi as u64, theta.min(1.0))
        }
    }

    /// Exact increment `V(t) - V(grid time)` of the base velocity for `t` in
    /// `[grid time, next grid time]`, integrating the linear input of the current segment.
    fn base_increment(&self, t: f64) -> f64 {
        self.st.seg.increment(self.grid_time(), t)
    }

    /// Base velocity `v(0)` at the last grid time, in m/s.
    pub fn base_velocity(&self) -> f64 {
        self.velocity().st.base_v
    }

    /// Nodal velocities relative to the base, `v(x) - v(0)`, at the last grid time, in m/s.
    pub fn relative_velocity_profile(&self) -> Vec<f64> {
        let vel = self.velocity();
        self.p_profile(&vel.lats[vel.cur])
    }

    /// Stress at node `i` one grid step after the caught-up velocity lattice `lat`, from it and
    /// the velocity pair's provisional shift `dv` (the kernel's formulas, for one node).
    fn provisional_stress(&self, lat: &Pair, i: usize, dv: f64) -> f64 {
        let n = self.grid.nodes - 1;
        let c = &self.grid.coeffs;
        if let Some((x, arm)) = c.cross.and_then(|x| x.arm.map(|a| (x, a))) {
            return self.arm_provisional_stress(&x, &arm, lat, i, dv);
        }
        if let Some(x) = &c.cross {
            // The kernel's arrival and solve for one node (the acceleration lattice at the same
            // grid time holds the node's p).
            let acc = &self.acc[self.cur];
            let arrive_u = |j: usize| lat.u[j + 1] - x.dx * lat.w[j + 1] - dv;
            let arrive_d = |j: usize| lat.d[j - 1] + x.dx * lat.w[j - 1] - dv;
            let diff = if i == 0 {
                let u = arrive_u(0);
                u - closure::base(u, 0.0)
            } else if i == n {
                return 0.0;
            } else {
                arrive_u(i) - arrive_d(i)
            };
            let (_, inv) = x.send(acc.w[i]);
            let (r, _) = x.arrive::<false>(diff, lat.w[i], acc.w[i], inv);
            return x.half_z * diff - x.k * r;
        }
        if i == 0 {
            provisional_hip_stress(c, lat, dv)
        } else if i == n {
            self.next_head(lat, dv).1
        } else {
            c.beta * (c.next_u(lat, i) - c.next_d(lat, i))
        }
    }

    /// `(p, q)` of the head node one grid step after `lat`, with the base's velocity increment
    /// `dv` (0 for the acceleration pair): the kernel's formulas for one node.
    fn next_head(&self, lat: &Pair, dv: f64) -> (f64, f64) {
        let n = self.grid.nodes - 1;
        let (c, head) = (&self.grid.coeffs, self.grid.head);
        if let Some((x, arm)) = c.cross.and_then(|x| x.arm.map(|a| (x, a))) {
            // The acceleration lattice, or the velocity pair's (both carry a memory field).
            let of_acc = std::ptr::eq(lat, &self.acc[self.cur]);
            return (self.arm_next_head(&x, &arm, of_acc, lat, dv), 0.0);
        }
        if let Some(x) = &c.cross {
            // A free head: p' is the arrival, s' = 0. The velocity lattice carries the rate in
            // w and a viscous-strain field; the acceleration lattice carries p in w.
            let j = n - 1;
            let arriving = if lat.f.is_empty() {
                let (lambda, _) = x.send(lat.w[j]);
                lat.d[j] + lambda * (lat.u[j] - lat.d[j])
            } else {
                (lat.d[j] + x.dx * lat.w[j]) - dv
            };
            return (arriving, 0.0);
        }
        let arriving = c.next_d(lat, n) - dv;
        let (u, q) = head.close(c.r, c.beta, (lat.u[n], lat.d[n]), arriving, dv);
        (head.p(u, arriving), q)
    }

    /// `p` of the head node of `lat`: `(u + d) / 2`, which the free head's `d` is but for the
    /// dashpot in the standard linear solid's arm (its head has `u - d = (1 - theta) dx r`).
    fn head_p(&self, lat: &Pair) -> f64 {
        let n = self.grid.nodes - 1;
        if self.grid.arm() {
            0.5 * (lat.u[n] + lat.d[n])
        } else {
            self.grid.head.p(lat.u[n], lat.d[n])
        }
    }

    /// [`Rod::provisional_stress`] for the dashpot in the standard linear solid's arm: the
    /// kernel's arrival and solve for one node (`kernel::cross`, `arm_arrive`).
    fn arm_provisional_stress(
        &self,
        x: &law::cross::Cross,
        arm: &law::cross::Arm,
        lat: &Pair,
        i: usize,
        dv: f64,
    ) -> f64 {
        let n = self.grid.nodes - 1;
        if i == n {
            return 0.0;
        }
        let acc = &self.acc[self.cur];
        let u = lat.u[i + 1] - arm.sdx * lat.w[i + 1] - dv;
        let diff = if i == 0 {
            u - closure::base(u, 0.0)
        } else {
            u - (lat.d[i - 1] + arm.sdx * lat.w[i - 1] - dv)
        };
        let y = (lat.f[i] - arm.h * lat.w[i]) + arm.half_zt * diff;
        let (_, inv) = arm.factors(x, acc.w[i]);
        let (r, _) = x.arrive_y::<false>(y, (x.k, x.inv_lin), lat.w[i], acc.w[i], inv);
        arm.stress(x, u, u - diff, r)
    }

    /// `p` of the head node one grid step after `lat` (the acceleration lattice when `of_acc`,
    /// else the velocity lattice with the shift `dv`) for the dashpot in the standard linear
    /// solid's arm: the kernel's formulas for the head (`kernel::cross`, `arm_arrive`).
    fn arm_next_head(
        &self,
        x: &law::cross::Cross,
        arm: &law::cross::Arm,
        of_acc: bool,
        lat: &Pair,
        dv: f64,
    ) -> f64 {
        use law::cross::{Cross, STEPS};
        let n = self.grid.nodes - 1;
        let j = n - 1;
        let acc = &self.acc[self.cur];
        let head_lin = (arm.h, arm.head_inv_lin);
        // The velocity pair's new head rate (it needs no shift), for sigma' there.
        let vel = self.vel.borrow();
        let v = &vel.lats[vel.cur];
        let mu = v.f[n] - arm.h * v.w[n];
        let (r, p) = x.root::<STEPS, false>(mu, head_lin, v.w[n], Cross::share(acc.w[n]));
        if !of_acc {
            let d = (lat.d[j] + arm.sdx * lat.w[j]) - dv;
            let u = d + arm.sdx * r;
            return 0.5 * (u + d);
        }
        let rate = |i: usize| arm.rate(lat.u[i], lat.d[i], lat.f[i], arm.factors(x, lat.w[i]).0);
        let d = lat.d[j] + arm.sdx * rate(j);
        let mu_a = lat.f[n] - arm.h * rate(n);
        let ra = mu_a / (x.slope(Cross::share(p)) + arm.h);
        let u = d + arm.sdx * ra;
        0.5 * (u + d)
    }

    /// The head acceleration and its rate at the communication time (every step: hosts read it,
    /// and its peak is tracked between grid times too); the other outputs wait until asked for.
    fn update_outputs(&mut self) {
        let (_, theta) = self.position(self.st.time);
        let (kink, kink_rate) = self.kink_correction(theta);
        let lat = &self.acc[self.cur];
        let grid = self.head_p(lat);
        let mut prov = self.next_head(lat, 0.0).0;
        if self.fronts.active() {
            prov += self.fronts.head_correction();
        }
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
        if theta > 0.0 && value > self.st.peak_head {
            self.st.peak_head = value;
            self.st.peak_head_time = self.st.time;
        }
    }

    /// All outputs and their rates at the communication time: linear in time between the
    /// committed grid time and a provisional next one (the head acceleration from
    /// `update_outputs`, with its kink correction).
    fn compute_outputs(&self) -> (Outputs, Outputs) {
        let theta = self.theta;
        let vel = self.velocity();
        let (lat, vs) = (&vel.lats[vel.cur], &vel.st);
        let head_w = self.head_p(lat);
        // Values at the committed grid time.
        let mut grid = Outputs {
            head_acceleration: self.head.0,
            head_velocity: vs.base_v + head_w,
            stress: [0.0; STATIONS],
            compression: vs.compression,
        };
        // Provisional values one grid step later, from the input at the communication time
        // extrapolated.
        let dv = self.prov_dv;
        let shift = self.grid.shift(dv);
        let next_w = self.next_head(lat, shift).0;
        let mut prov = Outputs {
            head_acceleration: self.head.0,
            head_velocity: (vs.base_v + dv) + next_w,
            stress: [0.0; STATIONS],
            compression: vs.compression + 0.5 * self.grid.dt * (-head_w - next_w),
        };
        for (j, &(i0, w)) in self.grid.stations.iter().enumerate() {
            if w == 0.0 {
                grid.stress[j] = self.stress_at(lat, i0);
                prov.stress[j] = self.provisional_stress(lat, i0, shift);
            } else {
                grid.stress[j] =
                    (1.0 - w) * self.stress_at(lat, i0) + w * self.stress_at(lat, i0 + 1);
                prov.stress[j] = (1.0 - w) * self.provisional_stress(lat, i0, shift)
                    + w * self.provisional_stress(lat, i0 + 1, shift);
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
}

/// What a failed step rolls back to: the acceleration pair's lattice and scalars, the outputs,
/// and the velocity pair's when the step took it along.
#[derive(Clone, Copy)]
struct Saved {
    cur: usize,
    st: Scalars,
    outputs: ((f64, f64), f64, f64),
    vel: Option<(usize, VelScalars)>,
    fronts: Option<front::Phase>,
}

/// The rod's side of the acceleration pair's internal steps.
struct AccHooks<'a> {
    seg: Segment,
    grid: Grid,
    /// Grid steps committed at the start.
    s0: u64,
    /// The head acceleration's peak and its time.
    peak: (f64, f64),
    /// The input jumps' fronts, when there are any.
    fronts: Option<&'a mut front::Fronts>,
}

impl kernel::AccelerationHooks for AccHooks<'_> {
    fn base_a(&self, k: u64) -> f64 {
        self.seg.input_at(self.grid.grid_time(self.s0 + k + 1))
    }

    fn head(&mut self, k: u64, a: f64) {
        if a > self.peak.0 {
            self.peak = (a, self.grid.grid_time(self.s0 + k + 1));
        }
    }

    #[inline(always)]
    fn amend(&mut self, new: &mut Pair) {
        if let Some(fronts) = self.fronts.as_deref_mut() {
            fronts.step(new);
        }
    }
}

/// The rod's side of the velocity pair's internal steps.
struct VelHooks<'a> {
    seg: Segment,
    grid: Grid,
    /// The velocity pair's grid steps at the start.
    s0: u64,
    half_dt: f64,
    st: &'a mut VelScalars,
}

impl kernel::VelocityHooks for VelHooks<'_> {
    fn dv(&self, k: u64) -> (f64, f64) {
        let t = |k: u64| self.grid.grid_time(self.s0 + k);
        let dv = self.seg.increment(t(k), t(k + 1));
        (dv, self.grid.shift(dv))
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
    front: law::Front,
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
            front,
        } = *self;
        let alpha = front.alpha;
        let delay = (2.0 * j + 1.0) * tau;
        let sign = if (j as u64) % 2 == 0 { 2.0 } else { -2.0 };
        let w = sign * (-alpha * delay).exp();
        let jump = w * k.jump;
        let slope = w * (k.slope + k.jump * alpha * front.lambda * delay * 0.5);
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

    #[test]
    fn a_decayed_front_is_dropped_at_the_next_communication_step() {
        // A 4.5 g jump on the paper's rod: its front decays as exp(-E t / (2 eta)), 6 /s, so it
        // falls below exp(-39.1) of the jump after 6.5 s; one communication step later no front
        // is left for the internal steps to visit.
        let mut rod = Rod::new(RodParams::default()).expect("valid parameters");
        rod.set_input(9.80665 * 4.5, 0.0).expect("finite input");
        rod.advance(1e-3).expect("finite step");
        assert_eq!(rod.fronts.len, 1);
        assert!(rod.fronts.active());
        rod.advance(1.0).expect("finite step");
        assert!(rod.fronts.active(), "a live front stays");
        rod.advance(6.0).expect("finite step");
        assert!(rod.fronts.phase.amp[0] == 0.0 && rod.fronts.len == 1);
        rod.advance(1e-3).expect("finite step");
        assert_eq!((rod.fronts.len, rod.fronts.active()), (0, false));
        // The dropped front's slot is not part of the state: one state, one encoding.
        let mut bytes = Vec::new();
        rod.encode_state(&mut bytes);
        let mut twin = Rod::new(RodParams::default()).expect("valid parameters");
        twin.decode_state(&bytes).expect("its own state");
        let mut again = Vec::new();
        twin.encode_state(&mut again);
        assert!(bytes == again, "the state re-encodes to other bytes");
    }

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
            front: rod.grid.coeffs.front,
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
        for material in Material::ALL {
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
