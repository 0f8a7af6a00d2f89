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
//! `d' = 2 g - u'`, the free head `u' = d'`, the head mass solves its `q'` again.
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
//! At most [`FRONTS`] fronts are tracked: a new jump replaces the smallest tracked front when it
//! is larger, else it is left to the plain scheme (first order, as without this module). A front
//! whose amplitude has decayed below `exp(-39.1)` (1e-17) of its jump is dropped: its
//! corrections no longer change any value. The work is a few operations per front and internal
//! step, none per node. The rate-dependent (Cross-law) dashpot is nonlinear and is left out,
//! and the elastic rod (`alpha = 0`) needs nothing: it is exact.

use super::closure::Head;
use super::kernel::Pair;
use super::law::Coeffs;

/// Most fronts tracked at once.
pub(crate) const FRONTS: usize = 16;

/// A front is dropped once its amplitude is below `exp(-FORGET)` of its jump.
const FORGET: f64 = 39.1;

/// One tracked front: where and how it was launched, its weights, and its phase.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Front {
    /// Grid step at or before the jump, and the jump's fraction of the step after it.
    pub m: u64,
    pub f: f64,
    /// The input's jump.
    pub jump: f64,
    /// The signed `[a]` of the current leg at the committed grid time (0: dropped).
    pub amp: f64,
    /// The current leg (even: upward) and the steps taken in it (`< N`).
    pub leg: u64,
    pub j: u64,
    w: Weights,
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
    pub len: usize,
    law: Law,
    /// Whether jumps are tracked (the law has decaying fronts, and the switch is on).
    pub on: bool,
    /// The switch (benchmarks and tests compare against the plain scheme).
    pub wanted: bool,
}

impl Fronts {
    /// No fronts, for the law `c` on a grid of `cells` cells and step `dt`, impedance `z`.
    pub fn new(c: &Coeffs, head: Head, cells: u64, dt: f64, z: f64) -> Fronts {
        let mut fr = Fronts {
            list: [Front::default(); FRONTS],
            len: 0,
            law: Law::new(c, head, cells, dt, z),
            on: false,
            wanted: true,
        };
        fr.on = fr.law.alpha_dt > 0.0 && c.cross.is_none();
        fr
    }

    pub fn clear(&mut self) {
        self.len = 0;
    }

    /// The same fronts under new coefficients (a changed viscosity): the amplitudes decay at
    /// the new rate from now on.
    pub fn retune(&mut self, c: &Coeffs, head: Head, dt: f64, z: f64) {
        let wanted = self.wanted;
        let list = self.list;
        let len = self.len;
        *self = Fronts::new(c, head, self.law.cells, dt, z);
        self.wanted = wanted;
        self.len = len;
        for (k, f) in list.iter().enumerate().take(len) {
            self.list[k] = Front {
                w: self.law.weights(f.f, f.jump),
                ..*f
            };
        }
    }

    /// Whether any front needs a correction.
    #[inline(always)]
    pub fn active(&self) -> bool {
        self.len > 0
    }

    /// Tracks a jump `jump` of the input at `(m + f) dt`: merged with a front launched at the
    /// same time, else in a free slot, else in place of the smallest front if it is larger.
    pub fn launch(&mut self, m: u64, f: f64, jump: f64) {
        if !(self.on && self.wanted) || jump == 0.0 || !jump.is_finite() {
            return;
        }
        let f = f.clamp(0.0, 1.0 - f64::EPSILON);
        if let Some(same) = self.list[..self.len]
            .iter_mut()
            .find(|x| x.m == m && x.f == f && x.leg == 0 && x.j == 0)
        {
            // A second change at the same instant (no step between): one jump.
            same.jump += jump;
            same.amp = same.jump * (self.law.alpha_dt * f).exp();
            same.w = self.law.weights(f, same.jump);
            return;
        }
        self.compact();
        let front = Front {
            m,
            f,
            jump,
            amp: jump * (self.law.alpha_dt * f).exp(),
            leg: 0,
            j: 0,
            w: self.law.weights(f, jump),
        };
        if self.len < FRONTS {
            self.list[self.len] = front;
            self.len += 1;
            return;
        }
        let (k, smallest) = self
            .list
            .iter()
            .enumerate()
            .fold((0, f64::INFINITY), |b, (k, x)| {
                if x.amp.abs() < b.1 {
                    (k, x.amp.abs())
                } else {
                    b
                }
            });
        if front.amp.abs() > smallest {
            self.list[k] = front;
        }
    }

    /// Removes the dropped fronts (amplitude 0), keeping the order of the others.
    fn compact(&mut self) {
        let mut kept = 0;
        for k in 0..self.len {
            if self.list[k].amp != 0.0 {
                self.list[kept] = self.list[k];
                kept += 1;
            }
        }
        self.len = kept;
    }

    /// The corrections of the internal step from the committed grid time to the next, applied
    /// to its new lattice `new`; every front moves on by the step.
    pub fn step(&mut self, new: &mut Pair) {
        let law = self.law;
        for fr in self.list[..self.len].iter_mut() {
            if fr.amp == 0.0 {
                continue;
            }
            law.crossings(fr, |c| law.apply(new, c));
            law.advance(fr);
        }
    }

    /// The correction of the head's `p` that the next internal step will make (for the
    /// provisional value that the outputs interpolate towards).
    pub fn head_correction(&self) -> f64 {
        let law = self.law;
        let n = law.cells as usize;
        let mut head = HeadDelta::default();
        for fr in self.list[..self.len].iter() {
            if fr.amp == 0.0 {
                continue;
            }
            law.crossings(fr, |c| {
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
        self.list[..self.len]
            .iter()
            .map(|f| f.amp.abs() * (1.0 + l.alpha_dt))
            .sum::<f64>()
            * per
    }

    /// A front of a decoded state, its weights from this rod's law; whether it fits the grid.
    pub fn restore(&mut self, f: Front) -> bool {
        let ok = self.len < FRONTS
            && (0.0..1.0).contains(&f.f)
            && f.j < self.law.cells
            && [f.jump, f.amp].iter().all(|x| x.is_finite());
        if ok {
            self.list[self.len] = Front {
                w: self.law.weights(f.f, f.jump),
                ..f
            };
            self.len += 1;
        }
        ok
    }
}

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

    /// Every correction of front `fr` in the step from its phase on.
    #[inline(always)]
    fn crossings(&self, fr: &Front, mut visit: impl FnMut(Crossing)) {
        let n = self.cells as usize;
        let (amp, j) = (fr.amp, fr.j as usize);
        let w = fr.w;
        let mut transport = |node: usize, kind: Kind, value: f64| {
            visit(Crossing {
                node,
                kind,
                value,
                closure: 0.0,
            })
        };
        let mut deferred: [Option<Crossing>; 2] = [None, None];
        // A particle path crossed by a leg of signed amplitude `a` (+ up, - down).
        let path = |node: usize, a: f64| Crossing {
            node,
            kind: Kind::Path,
            value: a * w.mem,
            closure: a * w.mass,
        };
        if fr.leg % 2 == 0 {
            if j >= 1 {
                transport(j - 1, Kind::U, amp * w.a);
            }
            transport(j, Kind::U, amp * w.b);
            deferred[0] = Some(path(j, amp));
        } else {
            let i = n - j;
            transport(i, Kind::D, amp * w.b);
            if j >= 1 {
                transport(i + 1, Kind::D, amp * w.a);
            }
            deferred[0] = Some(path(i, -amp));
        }
        if j == 0 && fr.leg >= 1 {
            // The leg that ended in this step at a boundary: its amplitude before the
            // reflection (the factor is +-1, its own inverse).
            if (fr.leg - 1) % 2 == 0 {
                let prev = amp * self.head;
                transport(n - 1, Kind::U, prev * w.a);
                deferred[1] = Some(path(n, prev));
            } else {
                let prev = -amp;
                transport(1, Kind::D, prev * w.a);
                deferred[1] = Some(path(0, -prev));
            }
        }
        if self.mem != 0.0 || self.mass != 0.0 {
            for c in deferred.into_iter().flatten() {
                visit(c);
            }
        }
    }

    /// Moves a front on by one step.
    #[inline(always)]
    fn advance(&self, fr: &mut Front) {
        let mut amp = fr.amp * self.decay;
        fr.j += 1;
        if fr.j == self.cells {
            fr.j = 0;
            amp *= if fr.leg % 2 == 0 { self.head } else { -1.0 };
            fr.leg += 1;
        }
        fr.amp = if amp.abs() < fr.w.floor { 0.0 } else { amp };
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
