"""The rod by the method of lines, integrated by scipy's adaptive ODE solvers: what a Modelica
tool would generate from a lumped model (a chain of masses joined by Maxwell elements).

Staggered second-order discretisation of ``rho v_t = sigma_x``, ``sigma_t = E (v_x - mu sigma)``:
node velocities ``v_1 .. v_N`` (``v_0`` is the base, moved by the input; the head node carries half
a cell's mass) and element stresses ``sigma_{1/2} .. sigma_{N-1/2}``. The system is linear,
``y' = J y + b(t)``, so the solvers get the exact constant Jacobian (sparse for BDF, dense for
LSODA, which takes no sparse matrix, up to N = 1600). Head acceleration ``v_N' = -2 sigma_{N-1/2} / (rho dx)``.
The base velocity is the exact integral of the ramp; the ramp's corner is a breakpoint where the
integration restarts (as a Modelica tool restarts at an event), so no solver steps across it.
"""

import math
import time

import numpy as np
import scipy.sparse as sp
from scipy.integrate import solve_ivp

from .moc_numpy import DENSITY, LENGTH, VISCOSITY, YOUNGS_MODULUS


# Above this, a dense Jacobian (2N x 2N) would cost more memory and factorisation time than
# LSODA's own finite differences, which it needs only if it switches to its stiff method.
DENSE_JACOBIAN_MAX_CELLS = 1600


class MolRod:
    def __init__(self, cells, length=LENGTH, density=DENSITY, youngs_modulus=YOUNGS_MODULUS,
                 viscosity=VISCOSITY):
        n = int(cells)
        if n < 2:
            raise ValueError(f"cells must be >= 2, got {cells}")
        self.n = n
        self.dx = length / n
        self.rho, self.e = density, youngs_modulus
        self.mu = 0.0 if viscosity is None else 1.0 / viscosity
        dx, rho, e, mu = self.dx, self.rho, self.e, self.mu
        # y = [v_1 .. v_N, sigma_1/2 .. sigma_N-1/2]; v index i-1, sigma_{j+1/2} index n + j.
        rows, cols, vals = [], [], []

        def add(r, c, v):
            rows.append(r)
            cols.append(c)
            vals.append(v)

        for i in range(1, n + 1):  # v_i' = (sigma_{i+1/2} - sigma_{i-1/2}) / (rho dx)
            m = rho * dx if i < n else 0.5 * rho * dx
            if i < n:
                add(i - 1, n + i, 1.0 / m)
            add(i - 1, n + i - 1, -1.0 / m)
        for j in range(n):  # sigma_{j+1/2}' = E (v_{j+1} - v_j) / dx - E mu sigma
            add(n + j, j, e / dx)
            if j >= 1:
                add(n + j, j - 1, -e / dx)
            add(n + j, n + j, -e * mu)
        self.jac = sp.csr_matrix((vals, (rows, cols)), shape=(2 * n, 2 * n))
        self.base_coupling = -e / dx  # sigma_{1/2}' gets -E v_0 / dx

    def head_acceleration(self, y):
        return -2.0 * y[2 * self.n - 1] / (self.rho * self.dx)

    def solve_ramp(self, plateau, rise, times, method="BDF", rtol=1e-6, atol=None,
                   deadline=None, wall_deadline=None):
        """Head accelerations at ``times`` for the ramp input; ``(values, cpu_seconds)``.
        ``deadline`` (a ``time.process_time()`` value) or ``wall_deadline`` (a
        ``time.monotonic()`` value) aborts with TimeoutError."""
        times = np.asarray(times, dtype=float)
        n = self.n
        if atol is None:
            # Per component: velocities ~ plateau * 0.3 s, stresses ~ rho plateau L. (The head
            # acceleration is -2 sigma_{N-1/2} / (rho dx), so its error bound grows like N; a
            # stress atol scaled by dx instead keeps it fixed but makes LSODA some 100 x
            # slower, 80 s at N = 400, for the same error at N <= 400.)
            atol = np.concatenate([np.full(n, rtol * plateau * 0.3),
                                   np.full(n, rtol * self.rho * plateau * self.n * self.dx)])
        jac = self.jac
        dense_jac = None
        if method == "LSODA" and n <= DENSE_JACOBIAN_MAX_CELLS:
            dense_jac = jac.toarray()
        bc = self.base_coupling

        def base_velocity(t):
            return 0.5 * plateau * t * t / rise if t <= rise else plateau * (t - 0.5 * rise)

        def rhs(t, y):
            if deadline is not None and time.process_time() > deadline:
                raise TimeoutError("CPU cap reached")
            if wall_deadline is not None and time.monotonic() > wall_deadline:
                raise TimeoutError("wall-time cap reached")
            dy = jac @ y
            dy[n] += bc * base_velocity(t)
            return dy

        start = time.process_time()
        out = np.empty(times.size)
        y0 = np.zeros(2 * n)
        t_end = float(times[-1])
        for lo, hi in ((0.0, min(rise, t_end)), (rise, t_end)):
            if hi <= lo:
                continue
            sel = (times > lo) & (times <= hi)
            # Only the solution at the evaluation times (and the interval's end, where the next
            # interval starts) is kept: a dense output of every step would hold gigabytes at
            # large N.
            t_eval = np.union1d(times[sel], [hi])
            kw = dict(method=method, rtol=rtol, atol=atol, t_eval=t_eval)
            if method != "LSODA":
                kw["jac"] = jac
            elif dense_jac is not None:
                # LSODA takes a dense Jacobian only, through a callable.
                kw["jac"] = lambda t, y: dense_jac
            res = solve_ivp(rhs, (lo, hi), y0, **kw)
            if not res.success:
                raise RuntimeError(f"{method} failed at N = {n}: {res.message}")
            heads = -2.0 * res.y[2 * n - 1] / (self.rho * self.dx)
            if np.any(sel):
                out[sel] = heads[np.searchsorted(t_eval, times[sel])]
            y0 = res.y[:, -1]
        return out, time.process_time() - start
