"""The spine's method of characteristics written in numpy, as a Python engineer would write it.

The same scheme as the Rust core (src/rod/kernel.rs): both characteristic pairs, acceleration
and stress rate ``(a, S)`` and velocity relative to the base and stress ``(w, sigma)``, advanced on
the grid ``dx = L/N``, ``dt = dx/c`` by the trapezoidal compatibility relations; the base takes the
input at grid times and its velocity increment exactly, the head is stress-free. Communication
steps of any length; outputs between grid times are interpolated linearly in time against the
provisional next head value, as the core does. Vectorised over the nodes (no Python loop over
nodes); one Python-level update per internal step. The running peaks (head acceleration, most
compressive stress) are tracked as the core tracks them, so that the work per step is the same.

Paper constants: L = 0.762 m, rho = 1855.4 kg/m3, E = 1.197e6 Pa, viscosity 1e5 Pa s.
"""

import math

import numpy as np

LENGTH = 0.762
DENSITY = 1855.4
YOUNGS_MODULUS = 1.197e6
VISCOSITY = 1e5

# Communication times within this many grid steps of a grid time count as on it (as the core).
SNAP = 1e-9
EPS = np.finfo(float).eps


class NumpyRod:
    """A Maxwell rod at rest at t = 0 (``viscosity=None`` gives the elastic rod)."""

    def __init__(self, cells=100, length=LENGTH, density=DENSITY,
                 youngs_modulus=YOUNGS_MODULUS, viscosity=VISCOSITY):
        if cells < 2:
            raise ValueError(f"cells must be >= 2, got {cells}")
        self.cells = int(cells)
        c = math.sqrt(youngs_modulus / density)
        self.dx = length / self.cells
        self.dt = self.dx / c
        mu = 0.0 if viscosity is None else 1.0 / viscosity
        inv_z = 1.0 / (density * c)
        k = 0.5 * mu * self.dx
        self.beta = 1.0 / (2.0 * (inv_z + k))
        self.alpha = 0.5 * (inv_z - k)
        self.gamma = (inv_z - k) * self.beta
        n = self.cells + 1
        self.a = np.zeros(n)
        self.s = np.zeros(n)
        self.w = np.zeros(n)
        self.sig = np.zeros(n)
        self.step_count = 0
        self.time = 0.0
        # Input segment: value g0 at t0 and slope; dv0 is its integral from the grid time to t0.
        self.seg_t0 = 0.0
        self.seg_dv0 = 0.0
        self.g0 = 0.0
        self.slope = 0.0
        self.peak_head = 0.0
        self.peak_head_time = 0.0
        self.peak_stress = 0.0
        self.peak_stress_position = 0.0
        self.peak_stress_time = 0.0
        self.head_acceleration = 0.0

    # -- time bookkeeping, as the core's ------------------------------------------------------
    def grid_time(self):
        return self.step_count * self.dt

    def _position(self, t):
        r = t / self.dt
        tol = SNAP + 8.0 * abs(r) * EPS
        m = max(math.floor(r + tol), 0.0)
        theta = r - m
        if abs(theta) <= tol or theta <= 0.0:
            return int(m), 0.0
        return int(m), min(theta, 1.0)

    def _input_at(self, t):
        return self.g0 + self.slope * (t - self.seg_t0)

    def _base_increment(self, t):
        tg = self.grid_time()
        start, dv0 = (self.seg_t0, self.seg_dv0) if self.seg_t0 > tg else (tg, 0.0)
        if t <= start:
            return dv0
        return dv0 + (t - start) * 0.5 * (self._input_at(start) + self._input_at(t))

    def set_input(self, value, derivative=0.0):
        """Base acceleration from now on: ``value + derivative (t - now)``."""
        _, theta = self._position(self.time)
        if theta == 0.0:
            self.seg_t0, self.seg_dv0 = self.grid_time(), 0.0
        else:
            self.seg_t0, self.seg_dv0 = self.time, self._base_increment(self.time)
        self.g0 = float(value)
        self.slope = float(derivative)

    # -- the lattice update ---------------------------------------------------------------------
    def grid_step(self):
        """One internal step of both pairs, with the peaks."""
        t_new = (self.step_count + 1) * self.dt
        base_a = self._input_at(t_new)
        dv = self._base_increment(t_new)
        al, be, ga = self.alpha, self.beta, self.gamma
        a, s, w, sig = self.a, self.s, self.w, self.sig
        a_new = np.empty_like(a)
        s_new = np.empty_like(s)
        w_new = np.empty_like(w)
        sig_new = np.empty_like(sig)
        # Interior nodes from their neighbours at the previous grid time.
        a_new[1:-1] = 0.5 * (a[2:] + a[:-2]) + al * (s[2:] - s[:-2])
        s_new[1:-1] = be * (a[2:] - a[:-2]) + ga * (s[2:] + s[:-2])
        w_new[1:-1] = 0.5 * (w[2:] + w[:-2]) + al * (sig[2:] - sig[:-2]) - dv
        sig_new[1:-1] = be * (w[2:] - w[:-2]) + ga * (sig[2:] + sig[:-2])
        # Base: prescribed acceleration (and velocity: w = 0 relative to the base).
        a_new[0] = base_a
        s_new[0] = 2.0 * be * (a[1] - base_a) + 2.0 * ga * s[1]
        w_new[0] = 0.0
        sig_new[0] = 2.0 * be * (w[1] - dv) + 2.0 * ga * sig[1]
        # Free head: zero stress.
        a_new[-1] = a[-2] - 2.0 * al * s[-2]
        s_new[-1] = 0.0
        w_new[-1] = w[-2] - 2.0 * al * sig[-2] - dv
        sig_new[-1] = 0.0
        self.a, self.s, self.w, self.sig = a_new, s_new, w_new, sig_new
        self.step_count += 1
        head = a_new[-1]
        if head > self.peak_head:
            self.peak_head, self.peak_head_time = head, t_new
        i = int(np.argmin(sig_new))
        if sig_new[i] < self.peak_stress:
            self.peak_stress = sig_new[i]
            self.peak_stress_position = i * self.dx
            self.peak_stress_time = t_new

    def advance(self, h):
        """Advances the communication time by ``h`` > 0 s; updates the head acceleration."""
        target = self.time + h
        last, _ = self._position(target)
        while self.step_count < last:
            self.grid_step()
        self.time = target
        _, theta = self._position(target)
        grid = float(self.a[-1])
        if theta == 0.0:
            self.head_acceleration = grid
        else:
            provisional = float(self.a[-2] - 2.0 * self.alpha * self.s[-2])
            self.head_acceleration = (1.0 - theta) * grid + theta * provisional
        return self.head_acceleration

    def hip_stress(self):
        """Stress at x = 0 at the last grid time."""
        return float(self.sig[0])


def ramp_heads(cells, plateau, rise, times):
    """Head acceleration at ``times`` (increasing, > 0) for the exact ramp input (the corner at
    ``rise`` is a communication point, the slope is given: the input is exact)."""
    rod = NumpyRod(cells)
    points = sorted(set(float(t) for t in times) | {float(rise)})
    wanted = set(float(t) for t in times)
    out = {}
    t_prev = 0.0
    rod.set_input(0.0, plateau / rise)
    for t in points:
        rod.advance(t - t_prev)
        t_prev = t
        if t < rise:
            rod.set_input(plateau * t / rise, plateau / rise)
        else:
            rod.set_input(plateau, 0.0)
        if t in wanted:
            out[t] = rod.head_acceleration
    return np.array([out[float(t)] for t in times])
