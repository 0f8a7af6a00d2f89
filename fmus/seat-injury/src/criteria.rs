//! The three axes together and the Brinkley index: safe Rust, no FMI types.
//!
//! Each axis `i` (x forward, y to the occupant's right, z upward along the spine) is the
//! oscillator of [`crate::response`] with its own `omega_i`, `zeta_i`; its dynamic response
//! `DR_i(t)` is signed. The Brinkley dynamic response criterion combines them,
//!
//! ```text
//!   beta(t) = sqrt( sum_i (DR_i(t) / L_i(t))^2 ),    L_i(t) = limitPositive_i if DR_i(t) >= 0,
//!                                                             limitNegative_i otherwise,
//! ```
//!
//! so that `beta = 1` on the limit surface of the chosen risk level.
//!
//! # The peak of beta within a step
//!
//! `beta` is not linear between samples, nor a sinusoid: it is the square root of a sum of squares
//! of three damped oscillations of different frequencies with a weight that switches with each
//! sign. Its square `f = beta^2` is, however, continuously differentiable (each term
//! `DR_i^2 / L_i^2` has the derivative `2 DR_i DR_i' / L_i^2`, which is 0 on both sides of a sign
//! change), and its derivative is Lipschitz on any interval with the constant
//!
//! ```text
//!   M2 = sum_i 2 (max|DR_i'|^2 + max|DR_i| max|DR_i''|) / min(limitPositive_i, limitNegative_i)^2
//! ```
//!
//! (the maxima bounded per axis by [`crate::response::Segment::bounds`]). On an interval of
//! width `w` around its midpoint `m` Taylor's theorem then bounds `f` from above,
//!
//! ```text
//!   f(t) <= f(m) + |f'(m)| w / 2 + M2 w^2 / 8,
//! ```
//!
//! and `f' >= f'(m) - M2 w / 2` there, which proves `f` monotone when that is positive (the
//! largest value is at the right end; likewise at the left end when `f'(m) + M2 w / 2 < 0`).
//! [`Criteria::advance`] searches the step by branch and bound: an interval is dropped when it is
//! monotone (its end is taken as a candidate) or when its bound does not exceed the largest `f`
//! found so far (the running peak, the step's end, every midpoint) by more than
//! [`PEAK_TOLERANCE`] of it; otherwise it is halved. Near a smooth maximum `f'(m)` is itself
//! `O(w)`, so the bound's excess is `O(w^2)` and the search ends after a few dozen intervals.
//! The peak is therefore found to `PEAK_TOLERANCE` relative in `beta^2` (half that in `beta`)
//! wherever it lies within the step, and its time to the width of the last interval
//! (about `sqrt(8 PEAK_TOLERANCE f / M2)`, some 1e-8 s for the seat models).

use std::fmt;

use crate::response::{AxisState, Oscillator, Segment, G};

/// The largest relative excess of `beta^2` that the peak search may leave unexamined.
pub const PEAK_TOLERANCE: f64 = 1e-13;
/// Safety cap on the intervals examined in one step (never reached by a finite solution).
const MAX_INTERVALS: usize = 1 << 20;

/// The axes' names, for messages and variable names.
pub const AXES: [&str; 3] = ["X", "Y", "Z"];

/// Parameters of the three axes (index 0 = x, 1 = y, 2 = z).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params {
    /// Natural frequencies `omega_i`, rad/s.
    pub natural_frequency: [f64; 3],
    /// Damping ratios `zeta_i`.
    pub damping_ratio: [f64; 3],
    /// Limits of positive `DR_i` (positive magnitudes).
    pub limit_positive: [f64; 3],
    /// Limits of negative `DR_i` (positive magnitudes).
    pub limit_negative: [f64; 3],
}

impl Default for Params {
    /// Brinkley et al. (1990), as tabulated in NASA-STD-3001: the low-risk limits (docs/
    /// injury-criteria.md gives the source and where tables disagree).
    fn default() -> Self {
        Params {
            natural_frequency: [62.8, 58.0, 52.9],
            damping_ratio: [0.20, 0.09, 0.224],
            limit_positive: [35.0, 14.0, 15.2],
            limit_negative: [28.0, 14.0, 13.4],
        }
    }
}

/// A parameter out of its range; the message names it and the range.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamError(pub String);

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ParamError {}

impl Params {
    /// `0 < naturalFrequency` (rad/s), `0 <= dampingRatio < 1`, `0 < limit`, all finite.
    pub fn validate(&self) -> Result<(), ParamError> {
        for (i, axis) in AXES.iter().enumerate() {
            let omega = self.natural_frequency[i];
            if !(omega.is_finite() && omega > 0.0) {
                return Err(ParamError(format!(
                    "naturalFrequency{axis} must be > 0 rad/s, got {omega}"
                )));
            }
            let zeta = self.damping_ratio[i];
            if !(zeta.is_finite() && (0.0..1.0).contains(&zeta)) {
                return Err(ParamError(format!(
                    "dampingRatio{axis} must be >= 0 and < 1 (under-damped), got {zeta}"
                )));
            }
            for (name, l) in [
                ("limitPositive", self.limit_positive[i]),
                ("limitNegative", self.limit_negative[i]),
            ] {
                if !(l.is_finite() && l > 0.0) {
                    return Err(ParamError(format!(
                        "{name}{axis} must be > 0 (a magnitude), got {l}"
                    )));
                }
            }
        }
        Ok(())
    }

    /// The limit that applies to a `DR` of this sign on axis `i`.
    pub fn limit(&self, i: usize, dr: f64) -> f64 {
        if dr >= 0.0 {
            self.limit_positive[i]
        } else {
            self.limit_negative[i]
        }
    }

    /// `beta^2` for the responses `dr`.
    pub fn beta_squared(&self, dr: [f64; 3]) -> f64 {
        (0..3).map(|i| (dr[i] / self.limit(i, dr[i])).powi(2)).sum()
    }
}

/// A step that could not be taken; the criteria are is unchanged.
pub use fmu_shell::kit::StepError;

/// The three axes from rest, their running extremes and the running peak of beta.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Criteria {
    params: Params,
    osc: [Oscillator; 3],
    /// Time since the start, s.
    time: f64,
    axes: [AxisState; 3],
    max_dr: [f64; 3],
    min_dr: [f64; 3],
    /// The running peak of `beta^2` and its time (s since the start).
    peak_f: f64,
    peak_time: f64,
}

impl Default for Criteria {
    fn default() -> Self {
        Criteria::at_rest(Params::default())
    }
}

impl Criteria {
    /// At rest at time 0 (every `DR` 0, the extremes 0).
    pub fn new(params: Params) -> Result<Criteria, ParamError> {
        params.validate()?;
        Ok(Criteria::at_rest(params))
    }

    fn at_rest(params: Params) -> Criteria {
        let osc = [0, 1, 2]
            .map(|i| Oscillator::new(params.natural_frequency[i], params.damping_ratio[i]));
        Criteria {
            params,
            osc,
            time: 0.0,
            axes: [AxisState::default(); 3],
            max_dr: [0.0; 3],
            min_dr: [0.0; 3],
            peak_f: 0.0,
            peak_time: 0.0,
        }
    }

    pub fn params(&self) -> &Params {
        &self.params
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    /// `DR_i` now.
    pub fn dr(&self) -> [f64; 3] {
        self.axes.map(|a| a.dr)
    }

    /// `DR_i'` now, 1/s.
    pub fn dr_rate(&self) -> [f64; 3] {
        self.axes.map(|a| a.rate)
    }

    pub fn max_dr(&self) -> [f64; 3] {
        self.max_dr
    }

    pub fn min_dr(&self) -> [f64; 3] {
        self.min_dr
    }

    /// The Brinkley index now.
    pub fn beta(&self) -> f64 {
        self.params.beta_squared(self.dr()).sqrt()
    }

    /// The largest beta so far.
    pub fn peak_beta(&self) -> f64 {
        self.peak_f.sqrt()
    }

    /// The time of the largest beta, s since the start (0 while beta has been 0).
    pub fn peak_beta_time(&self) -> f64 {
        self.peak_time
    }

    /// Advances by `h > 0` s with the seat's acceleration `a0 + a1 tau` along each axis (m/s2,
    /// m/s3). On `Err` nothing changes.
    pub fn advance(&mut self, a0: [f64; 3], a1: [f64; 3], h: f64) -> Result<(), StepError> {
        if !(h.is_finite() && h > 0.0 && (self.time + h).is_finite()) {
            return Err(StepError::InvalidStep(format!(
                "the step size must be finite and > 0 s, got {h}"
            )));
        }
        for i in 0..3 {
            if !(a0[i].is_finite() && a1[i].is_finite()) {
                return Err(StepError::InvalidInput(format!(
                    "seatAcceleration{} and its derivative must be finite, got {} and {}",
                    AXES[i], a0[i], a1[i]
                )));
            }
        }
        let segs = [0, 1, 2].map(|i| self.osc[i].segment(self.axes[i], a0[i] / G, a1[i] / G));
        let mut next = *self;
        for (i, seg) in segs.iter().enumerate() {
            let (lo, hi) = seg.extremes(0.0, h);
            next.min_dr[i] = self.min_dr[i].min(lo);
            next.max_dr[i] = self.max_dr[i].max(hi);
            next.axes[i] = seg.state(h);
        }
        let (peak_f, peak_tau) = self.peak_within(&segs, h);
        if peak_f > self.peak_f {
            next.peak_f = peak_f;
            next.peak_time = self.time + peak_tau;
        }
        next.time = self.time + h;
        let finite = next
            .axes
            .iter()
            .all(|a| a.dr.is_finite() && a.rate.is_finite())
            && next.peak_f.is_finite()
            && next
                .max_dr
                .iter()
                .chain(&next.min_dr)
                .all(|x| x.is_finite());
        if !finite {
            return Err(StepError::NonFinite(format!(
                "the dynamic response became non-finite in the step from t = {} s",
                self.time
            )));
        }
        *self = next;
        Ok(())
    }

    /// `beta^2` and its time derivative at `tau` within the step.
    fn f_and_rate(&self, segs: &[Segment; 3], tau: f64) -> (f64, f64) {
        let (mut f, mut fp) = (0.0, 0.0);
        for (i, seg) in segs.iter().enumerate() {
            let (x, v) = seg.eval(tau);
            let l = self.params.limit(i, x);
            f += (x / l) * (x / l);
            fp += 2.0 * (x / l) * (v / l);
        }
        (f, fp)
    }

    /// The Lipschitz constant of `f'` over `[t0, t1]` (see the module's text), with a margin for
    /// rounding.
    fn curvature_bound(&self, segs: &[Segment; 3], t0: f64, t1: f64) -> f64 {
        let mut m2 = 0.0;
        for (i, seg) in segs.iter().enumerate() {
            let (xb, vb, ab) = seg.bounds(t0, t1);
            let l = self.params.limit_positive[i].min(self.params.limit_negative[i]);
            m2 += 2.0 * (vb * vb + xb * ab) / (l * l);
        }
        m2 * (1.0 + 1e-9)
    }

    /// The largest `beta^2` in the step (if above the running peak; else the running peak) and
    /// its time since the step's start: the branch and bound of the module's text.
    fn peak_within(&self, segs: &[Segment; 3], h: f64) -> (f64, f64) {
        let mut best = (self.peak_f, f64::NAN);
        fn consider(f: f64, tau: f64, best: &mut (f64, f64)) {
            if f > best.0 {
                *best = (f, tau);
            }
        }
        let (f_end, _) = self.f_and_rate(segs, h);
        let mut stack = vec![(0.0, h)];
        let mut examined = 0;
        while let Some((t0, t1)) = stack.pop() {
            examined += 1;
            if examined > MAX_INTERVALS {
                break;
            }
            let w = t1 - t0;
            let m = 0.5 * (t0 + t1);
            let (fm, fpm) = self.f_and_rate(segs, m);
            consider(fm, m, &mut best);
            let m2 = self.curvature_bound(segs, t0, t1);
            if fpm - 0.5 * m2 * w > 0.0 {
                // Increasing throughout: its largest value is at the right end.
                let f1 = if t1 == h {
                    f_end
                } else {
                    self.f_and_rate(segs, t1).0
                };
                consider(f1, t1, &mut best);
                continue;
            }
            if fpm + 0.5 * m2 * w < 0.0 {
                // Decreasing throughout: at the left end (the step's start is the previous end,
                // already counted).
                if t0 > 0.0 {
                    consider(self.f_and_rate(segs, t0).0, t0, &mut best);
                }
                continue;
            }
            let upper = fm + 0.5 * fpm.abs() * w + 0.125 * m2 * w * w;
            if upper <= best.0 * (1.0 + PEAK_TOLERANCE) {
                continue;
            }
            if m <= t0 || m >= t1 {
                continue;
            }
            stack.push((m, t1));
            stack.push((t0, m));
        }
        // The step's end, if nothing inside beat it (ties go to the earliest time).
        consider(f_end, h, &mut best);
        best
    }

    /// The complete state as numbers (parameters first), for FMU states.
    pub fn to_array(&self) -> [f64; Criteria::ARRAY_LEN] {
        let p = &self.params;
        let mut a = [0.0; Criteria::ARRAY_LEN];
        let mut k = 0;
        let mut push = |x: f64| {
            a[k] = x;
            k += 1;
        };
        for v in [
            p.natural_frequency,
            p.damping_ratio,
            p.limit_positive,
            p.limit_negative,
        ] {
            v.into_iter().for_each(&mut push);
        }
        push(self.time);
        for i in 0..3 {
            push(self.axes[i].dr);
            push(self.axes[i].rate);
            push(self.max_dr[i]);
            push(self.min_dr[i]);
        }
        push(self.peak_f);
        push(self.peak_time);
        a
    }

    pub const ARRAY_LEN: usize = 12 + 1 + 12 + 2;

    /// The inverse of [`Criteria::to_array`]; refuses invalid parameters and non-finite numbers.
    pub fn from_array(a: &[f64; Criteria::ARRAY_LEN]) -> Result<Criteria, String> {
        if !a.iter().all(|x| x.is_finite()) {
            return Err("injury criteria state has a non-finite number".into());
        }
        let three = |k: usize| [a[k], a[k + 1], a[k + 2]];
        let params = Params {
            natural_frequency: three(0),
            damping_ratio: three(3),
            limit_positive: three(6),
            limit_negative: three(9),
        };
        let mut c = Criteria::new(params).map_err(|e| format!("injury criteria state: {e}"))?;
        c.time = a[12];
        for i in 0..3 {
            let k = 13 + 4 * i;
            c.axes[i] = AxisState {
                dr: a[k],
                rate: a[k + 1],
            };
            c.max_dr[i] = a[k + 2];
            c.min_dr[i] = a[k + 3];
        }
        c.peak_f = a[25];
        c.peak_time = a[26];
        if c.peak_f < 0.0 || c.time < 0.0 {
            return Err("injury criteria state has a negative peak or time".into());
        }
        Ok(c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_messages_name_the_range() {
        Params::default().validate().unwrap();
        let mut p = Params::default();
        p.damping_ratio[1] = 1.0;
        assert_eq!(
            p.validate().unwrap_err().0,
            "dampingRatioY must be >= 0 and < 1 (under-damped), got 1"
        );
        let mut p = Params::default();
        p.natural_frequency[2] = 0.0;
        assert_eq!(
            p.validate().unwrap_err().0,
            "naturalFrequencyZ must be > 0 rad/s, got 0"
        );
        let mut p = Params::default();
        p.limit_negative[0] = -28.0;
        assert_eq!(
            p.validate().unwrap_err().0,
            "limitNegativeX must be > 0 (a magnitude), got -28"
        );
    }

    #[test]
    fn beta_takes_each_limit_by_its_sign() {
        let p = Params::default();
        let f = p.beta_squared([35.0, 0.0, 0.0]);
        assert_eq!(f, 1.0);
        assert_eq!(p.beta_squared([-28.0, 0.0, 0.0]), 1.0);
        assert_eq!(p.beta_squared([0.0, 0.0, -13.4]), 1.0);
        let b = p.beta_squared([17.5, -7.0, 7.6]);
        assert!((b - 0.75).abs() < 1e-15);
    }

    #[test]
    fn the_peak_of_beta_is_found_within_long_steps() {
        // One long step with all three axes ringing: the peak within the step against a dense
        // scan of the exact solution, which can only find less.
        let mut c = Criteria::default();
        let a0 = [12.0 * G, -6.0 * G, 10.0 * G];
        c.advance(a0, [0.0; 3], 0.2).unwrap();
        let mut scan = Criteria::default();
        let (mut best, mut at) = (0.0_f64, 0.0);
        let n = 50_000;
        for _ in 0..n {
            scan.advance(a0, [0.0; 3], 0.2 / n as f64).unwrap();
            let b = scan.beta();
            if b > best {
                best = b;
                at = scan.time();
            }
        }
        assert!(c.peak_beta() >= best);
        assert!(
            c.peak_beta() - best < 1e-7 * best,
            "{} vs {best}",
            c.peak_beta()
        );
        assert!((c.peak_beta_time() - at).abs() < 5e-6);
        // The per-axis extremes of the long step equal those of many short ones.
        for i in 0..3 {
            assert!((c.max_dr()[i] - scan.max_dr()[i]).abs() < 1e-12 * 20.0);
            assert!((c.min_dr()[i] - scan.min_dr()[i]).abs() < 1e-12 * 20.0);
        }
        // ... and so does the fine run's own peak search.
        assert!((scan.peak_beta() - c.peak_beta()).abs() < 1e-12 * best);
    }

    #[test]
    fn state_round_trip() {
        let mut c = Criteria::default();
        c.advance([30.0, -20.0, 90.0], [1e3, 0.0, -2e3], 0.013)
            .unwrap();
        let d = Criteria::from_array(&c.to_array()).unwrap();
        assert_eq!(c, d);
        let mut bad = c.to_array();
        bad[4] = 1.5;
        assert!(Criteria::from_array(&bad).is_err());
        bad = c.to_array();
        bad[20] = f64::NAN;
        assert!(Criteria::from_array(&bad).is_err());
    }

    #[test]
    fn refused_steps_change_nothing() {
        let mut c = Criteria::default();
        c.advance([10.0; 3], [0.0; 3], 0.01).unwrap();
        let before = c;
        assert!(c.advance([f64::NAN, 0.0, 0.0], [0.0; 3], 0.01).is_err());
        assert!(c.advance([0.0; 3], [0.0; 3], 0.0).is_err());
        assert!(c
            .advance([0.0; 3], [f64::INFINITY, 0.0, 0.0], 0.01)
            .is_err());
        assert_eq!(c, before);
    }
}
