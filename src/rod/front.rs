//! Input jumps at second order: the fronts of the acceleration pair, carried analytically.
//!
//! # Why a jump costs an order
//!
//! A jump `J` of the base acceleration at `t_j` launches a front along the characteristic
//! `x = c (t - t_j)`: the acceleration pair `(a, S)` jumps across it, `[a] = J`, `[S] = -Z J`
//! (the invariant `a + S / Z` of the other family is continuous across it). Each update relation
//! integrates its source `c nu q` (Maxwell: `q = S`; the standard linear solid: `q = m + (1 -
//! theta) S` with a continuous memory `m`, so `[q] = (1 - theta) [S]`) by the trapezoidal rule
//! over one step. Where a characteristic segment of the other family, or a node's particle path,
//! crosses the front at the fraction `s` of the step, the integrand jumps there by `[q]`
//! (later minus earlier) and the rule errs by
//!
//! ```text
//!   int q dt - dt (q0 + q1) / 2 = dt [q] (1/2 - s)
//! ```
//!
//! a local error of order `dt`, made once per segment the front crosses: the solution after
//! the front is first order. (The velocity pair `(v, sigma)` has no jump: its kinks cost
//! `dt^2`.)
//!
//! # The treatment
//!
//! The jump's amplitude along the front is known exactly: behind and ahead of it the relations
//! hold, and their difference along the front's own characteristic gives `d[a]/dt = -alpha [a]`
//! (`alpha = c nu (1 - theta) Z / 2`, [`super::law::Front`]), so `[a] = J exp(-alpha (t - t_j))`.
//! At the free head (`S = 0`) the front reflects with `[a]` kept (the head jumps by `2 [a]`), at
//! a head mass (continuous `a`) and at the base (`a` prescribed) with `[a]` negated. After every
//! internal step of the acceleration pair this module adds `dt [q] (1/2 - s)` times each
//! relation's coefficient to the node the segment arrives at, so that the rule integrates only
//! the remainder without the jump (continuous, with a kink at the front: second order). In the
//! node variables (`law::maxwell`, `law::sls`; `a` the front's signed `[a]` at the crossing,
//! `+` for a front moving up, `-` down, `2 alpha dt = c nu (1 - theta) Z dt`):
//!
//! ```text
//!   leftward segment into node i crossing an upward front:    u'[i] += 2 alpha dt a (1/2 - s)
//!   rightward segment into node i crossing a downward front:  d'[i] += 2 alpha dt a (1/2 - s)
//!   particle path of node i (memory, m' = mu - h (q + q')):   r mu[i] += 4 r Z psi (+-a) (1/2 - s)
//!   head mass (p' = p - kappa (q + q')):                      p'[N] += 2 kappa Z (+-a) (1/2 - s)
//! ```
//!
//! (`psi = (1 - theta) h / (2 (1 + h))` as in `law::sls`, `kappa = A dt / (2 M)` as in
//! `closure::Head`), and the rest of the step follows by linearity: the kept memory enters `u'`
//! and `d'` with `-g`, `+g`, the new memory is `kept - psi (u' - d')`, the base closes
//! `d' = 2 g - u'`, the free head `u' = d'`, the head mass solves its `q'` again. The
//! provisional next head value, towards which the outputs interpolate between grid times,
//! includes the next step's corrections at the head.
//!
//! # Where the crossings are
//!
//! In grid units a front launched at `t_j = (m + f) dt` (`0 <= f < 1`) lies at the node
//! coordinate `xi = n - m - f` at grid time `n` on its first leg, and every leg takes exactly
//! `N` steps, so every leg has the same `f`. In the step from `n` to `n + 1` an upward front at
//! `xi = j - f` (`j` steps into its leg) crosses the leftward segments into nodes `j - 1`
//! (`s = f/2`) and `j` (`s = (1 + f)/2`) and the particle path of node `j` (`s = f`); a downward
//! one at `xi = N - j + f` the rightward segments into nodes `N - j + 1` (`s = f/2`) and `N - j`
//! (`s = (1 + f)/2`) and the particle path of node `N - j`. In the step where a leg begins
//! (`j = 0`), the leg that ended at that boundary makes its last crossings (into node `N - 1` or
//! `1` at `s = f/2`, the end node's particle path at `s = f`). A jump on a grid time (`f = 0`)
//! leaves the nodes on the front at their value ahead of it (the grid value at the jump is the
//! left limit), which the same formulas describe. The amplitude is kept per front as its value at
//! the committed grid time and multiplied by `exp(-alpha dt)` per step (`exp(-alpha s dt)`
//! more at the crossing, folded into the per-front weights).
//!
//! # Bounds
//!
//! A change of the input is treated as a jump when it is at least three quarters of the input's
//! level
//! (the larger magnitude of the values before and after, or of what the slopes add in a step):
//! a step, the ends of a pulse or of a
//! train of pulses. The many small changes of a held smooth input (a staircase, changed at
//! every communication point, as every FMI 3.0 host feeds) are left to the plain scheme, at no
//! cost: their errors, about `alpha dt |[a]|` each with signs that vary with where each change
//! fell in its step, partly cancel, and correcting some of them would not make the total
//! smaller (see [`jump_like`]). At most [`FRONTS`] = 8 fronts are tracked (a new jump replaces
//! the smallest when it is larger). A front whose amplitude has decayed below `exp(-39.1)`
//! (1e-17) of its jump is dropped: its corrections no longer change any value. The work is a
//! few operations per tracked front and internal step, none per node. The rate-dependent
//! (Cross-law) dashpot is nonlinear and is left out, and the elastic rod (`alpha = 0`) needs
//! nothing: it is exact.

use super::closure::Head;
use super::kernel::Pair;
use super::law::Coeffs;

/// Most fronts tracked at once.
pub(crate) const FRONTS: usize = 8;

/// A front is dropped once its amplitude is below `exp(-FORGET)` of its jump.
const FORGET: f64 = 39.1;

/// One tracked front: where and how it was launched, and its weights.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Front {
    /// Grid step at or before the jump, and the jump's fraction of the step after it.
    pub m: u64,
    pub f: f64,
    /// The input's jump.
    pub jump: f64,
    w: Weights,
}

/// Where the tracked fronts are, at the committed grid time: what an internal step changes,
/// kept apart so that a step that fails restores it by a copy.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Phase {
    /// The signed `[a]` of each front's current leg (0: dropped).
    pub amp: [f64; FRONTS],
    /// The current leg (even: upward) and the steps taken in it (`< N`).
    pub leg: [u64; FRONTS],
    pub j: [u64; FRONTS],
}

/// Per-front factors of the amplitude at the start of a step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Weights {
    /// Transport at `s = f/2` and at `s = (1 + f)/2`.
    a: f64,
    b: f64,
    /// Particle path at `s = f`: the memory's and the head mass's.
    mem: f64,
    mass: f64,
    /// Below this amplitude the front is dropped.
    floor: f64,
}

/// The rod's constants that the corrections need.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Law {
    cells: u64,
    alpha_dt: f64,
    /// `exp(-alpha dt)`.
    decay: f64,
    /// `4 r Z psi` (0 without a memory), `g`, `psi`.
    mem: f64,
    g: f64,
    psi: f64,
    r: f64,
    /// `2 kappa Z` and `1 / (r + kappa)` of a head mass (0 for a free head).
    mass: f64,
    inv: f64,
    /// `[a]`'s factor at a head reflection: 1 free, -1 with a head mass.
    head: f64,
}

/// The tracked fronts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Fronts {
    pub list: [Front; FRONTS],
    pub phase: Phase,
    pub len: usize,
    law: Law,
    /// Whether jumps are tracked (the law has decaying fronts, and the switch is on).
    pub on: bool,
    /// The switch (benchmarks and tests compare against the plain scheme).
    pub wanted: bool,
    /// An upper bound of the sum of the tracked amplitudes.
    total: f64,
}

impl Fronts {
    /// No fronts, for the law `c` on a grid of `cells` cells and step `dt`, impedance `z`.
    pub fn new(c: &Coeffs, head: Head, cells: u64, dt: f64, z: f64) -> Fronts {
        let law = Law::new(c, head, cells, dt, z);
        Fronts {
            list: [Front::default(); FRONTS],
            phase: Phase {
                amp: [0.0; FRONTS],
                leg: [0; FRONTS],
                j: [0; FRONTS],
            },
            len: 0,
            law,
            on: law.alpha_dt > 0.0 && c.cross.is_none(),
            wanted: true,
            total: 0.0,
        }
    }

    pub fn clear(&mut self) {
        self.len = 0;
        self.total = 0.0;
    }

    /// The same fronts under new coefficients (a changed viscosity): the amplitudes decay at
    /// the new rate from now on.
    pub fn retune(&mut self, c: &Coeffs, head: Head, dt: f64, z: f64) {
        let old = *self;
        *self = Fronts::new(c, head, old.law.cells, dt, z);
        (self.wanted, self.len, self.phase, self.total) =
            (old.wanted, old.len, old.phase, old.total);
        for k in 0..old.len {
            let f = old.list[k];
            self.list[k] = Front {
                w: self.law.weights(f.f, f.jump),
                ..f
            };
        }
    }

    /// Whether any front needs a correction.
    #[inline(always)]
    pub fn active(&self) -> bool {
        self.len > 0
    }

    /// Tracks a jump `jump` of the input at `(m + f) dt` when it is a jump of the input's level
    /// `level` (the larger magnitude of the values before and after; see [`jump_like`]):
    /// merged with a front launched at the same time, else in a free slot, else in place of
    /// the smallest front if it is larger.
    pub fn launch(&mut self, m: u64, f: f64, jump: f64, level: f64) {
        if !(self.on && self.wanted) || jump == 0.0 || !jump.is_finite() {
            return;
        }
        let f = f.clamp(0.0, 1.0 - f64::EPSILON);
        let fresh = |k: usize| self.phase.leg[k] == 0 && self.phase.j[k] == 0;
        let same = (0..self.len).find(|&k| self.list[k].m == m && self.list[k].f == f && fresh(k));
        if same.is_none() && !jump_like(jump, level) {
            return;
        }
        // The amplitude at the committed grid time, before the jump.
        let lift = (self.law.alpha_dt * f).exp();
        if let Some(k) = same {
            // A second change at the same instant (no step between): one jump.
            let jump = self.list[k].jump + jump;
            let w = self.law.weights(f, jump);
            self.set(k, Front { m, f, jump, w }, jump * lift);
            return;
        }
        self.compact();
        let front = Front {
            m,
            f,
            jump,
            w: self.law.weights(f, jump),
        };
        let amp = jump * lift;
        if self.len < FRONTS {
            self.len += 1;
            self.set(self.len - 1, front, amp);
            return;
        }
        let amps = &self.phase.amp;
        let k = (1..FRONTS).fold(0, |b, k| if amps[k].abs() < amps[b].abs() { k } else { b });
        if amp.abs() > amps[k].abs() {
            self.set(k, front, amp);
        }
    }

    /// The tracked fronts' `|[a]|` summed.
    fn total_now(&self) -> f64 {
        self.phase.amp[..self.len].iter().map(|a| a.abs()).sum()
    }

    /// Puts a new front into slot `k`, at the start of its first leg.
    fn set(&mut self, k: usize, front: Front, amp: f64) {
        self.list[k] = front;
        (self.phase.amp[k], self.phase.leg[k], self.phase.j[k]) = (amp, 0, 0);
        self.total = self.total_now();
    }

    /// Removes the dropped fronts (amplitude 0), keeping the order of the others: once every
    /// front has decayed below its floor, [`Fronts::active`] is false and the internal steps
    /// skip the corrections altogether.
    pub fn compact(&mut self) {
        let mut kept = 0;
        for k in 0..self.len {
            if self.phase.amp[k] != 0.0 {
                self.list[kept] = self.list[k];
                self.phase.amp[kept] = self.phase.amp[k];
                self.phase.leg[kept] = self.phase.leg[k];
                self.phase.j[kept] = self.phase.j[k];
                kept += 1;
            }
        }
        self.len = kept;
        // Still an upper bound of the amplitudes to come (they never grow), and a tighter one.
        self.total = self.total_now();
    }

    /// The corrections of the internal step from the committed grid time to the next, applied
    /// to its new lattice `new`; every front moves on by the step.
    pub fn step(&mut self, new: &mut Pair) {
        let law = self.law;
        let plain = law.mem == 0.0 && law.free();
        let n = law.cells as usize;
        if new.u.len() != n + 1 || new.d.len() != n + 1 {
            return;
        }
        for k in 0..self.len {
            let amp = self.phase.amp[k];
            if amp == 0.0 {
                continue;
            }
            let (leg, j, w) = (self.phase.leg[k], self.phase.j[k], self.list[k].w);
            if plain {
                law.transport_free(new, amp, leg, j as usize, &w);
            } else {
                law.crossings(amp, leg, j as usize, &w, |c| law.apply(new, c));
            }
            let (amp, leg, j) = law.advance(amp, leg, j, w.floor);
            (self.phase.amp[k], self.phase.leg[k], self.phase.j[k]) = (amp, leg, j);
        }
    }

    /// The correction of the head's `p` that the next internal step will make (for the
    /// provisional value that the outputs interpolate towards).
    pub fn head_correction(&self) -> f64 {
        let law = self.law;
        let n = law.cells as usize;
        let mut head = HeadDelta::default();
        for k in 0..self.len {
            let (amp, leg, j) = (self.phase.amp[k], self.phase.leg[k], self.phase.j[k]);
            // Only a leg that starts, or a downward one in its first two steps, reaches it.
            if amp == 0.0 || j > 1 || (j == 1 && leg % 2 == 0) {
                continue;
            }
            law.crossings(amp, leg, j as usize, &self.list[k].w, |c| {
                if c.node == n {
                    law.head_delta(&mut head, c);
                }
            });
        }
        if law.free() {
            head.d
        } else {
            0.5 * (head.u + head.d)
        }
    }

    /// An upper bound of what the corrections add to the largest `|u|`, `|d|`, `|w|` per
    /// internal step.
    pub fn injection(&self) -> f64 {
        let l = &self.law;
        let per = 4.0 * (l.alpha_dt + l.mem.abs() + l.mass.abs()) * (1.0 + l.g + l.psi) * 3.0;
        self.total * (1.0 + l.alpha_dt) * per
    }

    /// A front of a decoded state and its phase (amplitude, leg, step), its weights from this
    /// rod's law; whether it fits the grid.
    pub fn restore(&mut self, f: Front, (amp, leg, j): (f64, u64, u64)) -> bool {
        let ok = self.len < FRONTS
            && (0.0..1.0).contains(&f.f)
            && j < self.law.cells
            && [f.jump, amp].iter().all(|x| x.is_finite());
        if ok {
            self.len += 1;
            let k = self.len - 1;
            self.list[k] = Front {
                w: self.law.weights(f.f, f.jump),
                ..f
            };
            (self.phase.amp[k], self.phase.leg[k], self.phase.j[k]) = (amp, leg, j);
            self.total = self.total_now();
        }
        ok
    }
}

/// Whether a change `jump` of the input is a jump of its level `level` (the larger magnitude
/// of the values before and after), at least [`JUMP_SHARE`] of it: a step, the ends of a pulse. The
/// plain scheme errs by about `alpha dt |[a]|` per front, with signs that vary with where the
/// jump fell in its step, so the many small changes of a held smooth input (a staircase, as
/// every FMI 3.0 host feeds) make errors that partly cancel; correcting a few of them would
/// change the total little and could make it larger, and correcting all would cost a front per
/// communication point. They are left to the plain scheme.
#[inline(always)]
fn jump_like(jump: f64, level: f64) -> bool {
    jump.abs() >= JUMP_SHARE * level
}

/// The share of the input's level from which a change is a jump. Not a simple ratio: a ramp
/// sampled from rest changes by `1 / k` of its level at its `k`-th sample, and a share of 1/2
/// would sit on the second sample, where the rounding of the host's table decides (hosts that
/// feed the same ramp would then get different answers). Three quarters takes the first sample
/// (a jump from rest) and none after it.
const JUMP_SHARE: f64 = 0.75;

/// One correction: at `node`, of the kind, by `value` (and `closure` for a head mass).
#[derive(Clone, Copy, Debug)]
struct Crossing {
    node: usize,
    kind: Kind,
    value: f64,
    closure: f64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    /// To the arriving `u'` (leftward segment).
    U,
    /// To the arriving `d'` (rightward segment).
    D,
    /// The particle path: `value` to the kept memory `r mu`, `closure` to a head mass's `p'`.
    Path,
}

/// The head node's corrections of `u'` and `d'`.
#[derive(Clone, Copy, Debug, Default)]
struct HeadDelta {
    u: f64,
    d: f64,
}

impl Law {
    fn new(c: &Coeffs, head: Head, cells: u64, dt: f64, z: f64) -> Law {
        let alpha_dt = c.front.alpha * dt;
        let (mem, g, psi) = match &c.mem {
            Some(m) => (4.0 * c.r * z * m.psi, m.g, m.psi),
            None => (0.0, 0.0, 0.0),
        };
        let (mass, inv, head) = match head {
            Head::Free => (0.0, 0.0, 1.0),
            Head::Mass { kappa, inv } => (2.0 * kappa * z, inv, -1.0),
        };
        Law {
            cells,
            alpha_dt,
            decay: (-alpha_dt).exp(),
            mem,
            g,
            psi,
            r: c.r,
            mass,
            inv,
            head,
        }
    }

    fn free(&self) -> bool {
        self.inv == 0.0
    }

    fn weights(&self, f: f64, jump: f64) -> Weights {
        let ad = self.alpha_dt;
        let at = |s: f64| (-ad * s).exp();
        let p = (0.5 - f) * at(f);
        Weights {
            a: ad * (1.0 - f) * at(0.5 * f),
            b: -ad * f * at(0.5 * (1.0 + f)),
            mem: self.mem * p,
            mass: self.mass * p,
            floor: jump.abs() * (-FORGET).exp(),
        }
    }

    /// Every correction of a front of amplitude `amp`, `j` steps into its leg `leg`, in the
    /// next step.
    #[inline(always)]
    fn crossings(
        &self,
        amp: f64,
        leg: u64,
        j: usize,
        w: &Weights,
        mut visit: impl FnMut(Crossing),
    ) {
        let n = self.cells as usize;
        let paths = self.mem != 0.0 || self.mass != 0.0;
        let mut at = |node: usize, kind: Kind, value: f64, closure: f64| {
            visit(Crossing {
                node,
                kind,
                value,
                closure,
            })
        };
        // A particle path crossed by a leg of signed amplitude `a` (+ up, - down).
        let path = |a: f64| (a * w.mem, a * w.mass);
        if leg % 2 == 0 {
            if j >= 1 {
                at(j - 1, Kind::U, amp * w.a, 0.0);
            }
            at(j, Kind::U, amp * w.b, 0.0);
            if paths {
                let (v, c) = path(amp);
                at(j, Kind::Path, v, c);
            }
        } else {
            let i = n - j;
            at(i, Kind::D, amp * w.b, 0.0);
            if j >= 1 {
                at(i + 1, Kind::D, amp * w.a, 0.0);
            }
            if paths {
                let (v, c) = path(-amp);
                at(i, Kind::Path, v, c);
            }
        }
        if j == 0 && leg >= 1 {
            // The leg that ended in this step at a boundary: its amplitude before the
            // reflection (the factor is +-1, its own inverse).
            if (leg - 1) % 2 == 0 {
                let prev = amp * self.head;
                at(n - 1, Kind::U, prev * w.a, 0.0);
                if paths {
                    let (v, c) = path(prev);
                    at(n, Kind::Path, v, c);
                }
            } else {
                let prev = -amp;
                at(1, Kind::D, prev * w.a, 0.0);
                if paths {
                    let (v, c) = path(-prev);
                    at(0, Kind::Path, v, c);
                }
            }
        }
    }

    /// [`Law::crossings`] and [`Law::apply`] for the Maxwell rod with a free head: transport
    /// only, the base closing `d'[0] = 2 g - u'[0]`, the head `u'[N] = d'[N]`.
    #[inline(always)]
    fn transport_free(&self, new: &mut Pair, amp: f64, leg: u64, j: usize, w: &Weights) {
        let n = self.cells as usize;
        let (u, d) = (&mut new.u[..=n], &mut new.d[..=n]);
        // To u'[i] (the base closes d'[0] = 2 g - u'[0]) or to d'[i] (the head u'[N] = d'[N]).
        let to_u = |u: &mut [f64], d: &mut [f64], i: usize, v: f64| {
            u[i] += v;
            if i == 0 {
                d[0] -= v;
            }
        };
        let to_d = |u: &mut [f64], d: &mut [f64], i: usize, v: f64| {
            d[i] += v;
            if i == n {
                u[n] += v;
            }
        };
        if leg % 2 == 0 {
            if j >= 1 {
                to_u(u, d, j - 1, amp * w.a);
            }
            to_u(u, d, j, amp * w.b);
            if j == 0 && leg >= 1 {
                // The downward leg that reached the base.
                to_d(u, d, 1, -amp * w.a);
            }
        } else {
            let i = n - j;
            to_d(u, d, i, amp * w.b);
            if j >= 1 {
                to_d(u, d, i + 1, amp * w.a);
            } else {
                // The upward leg that reached the head.
                to_u(u, d, n - 1, amp * self.head * w.a);
            }
        }
    }

    /// A front's phase one step on.
    #[inline(always)]
    fn advance(&self, amp: f64, leg: u64, j: u64, floor: f64) -> (f64, u64, u64) {
        let (mut amp, mut leg, mut j) = (amp * self.decay, leg, j + 1);
        if j == self.cells {
            j = 0;
            amp *= if leg % 2 == 0 { self.head } else { -1.0 };
            leg += 1;
        }
        (if amp.abs() < floor { 0.0 } else { amp }, leg, j)
    }

    /// Adds one correction to the new lattice, with what follows from it by linearity.
    #[inline(always)]
    fn apply(&self, new: &mut Pair, c: Crossing) {
        let n = self.cells as usize;
        let i = c.node;
        let memory = !new.w.is_empty();
        match c.kind {
            Kind::U if i == 0 => {
                // The base closes d' = 2 g - u'.
                new.u[0] += c.value;
                new.d[0] -= c.value;
                if memory {
                    new.w[0] -= 2.0 * self.psi * c.value;
                }
            }
            Kind::U => {
                new.u[i] += c.value;
                if memory {
                    new.w[i] -= self.psi * c.value;
                }
            }
            Kind::D | Kind::Path if i == n => {
                if c.kind == Kind::Path && self.free() {
                    // The arriving and the reflected leg cancel at a free head (S = 0 there).
                    return;
                }
                let mut h = HeadDelta::default();
                self.head_delta(&mut h, c);
                new.u[n] += h.u;
                new.d[n] += h.d;
                if memory {
                    let kept = if c.kind == Kind::Path { c.value } else { 0.0 };
                    new.w[n] += kept - self.psi * (h.u - h.d);
                }
            }
            Kind::D => {
                new.d[i] += c.value;
                if memory {
                    new.w[i] += self.psi * c.value;
                }
            }
            Kind::Path => {
                // The kept memory enters u' with -g and d' with +g (the base's closure gives
                // the same), then the renewal.
                let gd = self.g * c.value;
                new.u[i] -= gd;
                new.d[i] += gd;
                if memory {
                    new.w[i] += c.value + 2.0 * self.psi * gd;
                }
            }
        }
    }

    /// The head node's `u'`, `d'` corrections of one crossing at the head.
    #[inline(always)]
    fn head_delta(&self, h: &mut HeadDelta, c: Crossing) {
        let (dd, closure) = match c.kind {
            Kind::D => (c.value, 0.0),
            Kind::Path if !self.free() => (self.g * c.value, c.closure),
            _ => return,
        };
        if self.free() {
            h.d += dd;
            h.u += dd;
        } else {
            // q' = (p - kappa q - dv - d' + C) / (r + kappa), u' = d' + 2 r q'.
            let dq = (closure - dd) * self.inv;
            h.d += dd;
            h.u += dd + 2.0 * self.r * dq;
        }
    }
}
