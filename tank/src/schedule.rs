//! The output times of a run and the step lengths that land on them: a row of
//! probes.csv and energy.csv at every k x `output.interval`, the free-surface and
//! particle snapshots at their requested times, the ParaView snapshots at every
//! k x `vtk_every`, and the end at `t_end`. The step before such a time is
//! shortened to end on it exactly (docs/design.md, "Output times"), so every row
//! and snapshot holds the state at the time it names, whatever the solver's step.

use crate::math::Real;

/// A relative slack on the step: a step that would end within `STRETCH` dt
/// after an output time ends on it instead (so that rounding in t + dt never
/// leaves a step of a few ulps to take).
const STRETCH: Real = 1e-6;

/// The times a run must land on.
#[derive(Debug, Clone, PartialEq)]
pub struct Schedule {
    /// Interval of the output rows (s), `output.interval`.
    pub interval: Real,
    /// Snapshot times (s), free surface and particles together, sorted.
    pub snapshots: Vec<Real>,
    /// Interval of the ParaView snapshots (s), if any.
    pub vtk_every: Option<Real>,
    /// End time (s).
    pub t_end: Real,
}

impl Schedule {
    /// The schedule of `interval`, the snapshot times of both kinds, `vtk_every`
    /// (ignored unless positive) and `t_end`.
    pub fn new(
        interval: Real,
        snapshots: &[Real],
        particle_snapshots: &[Real],
        vtk_every: Option<Real>,
        t_end: Real,
    ) -> Self {
        let mut s: Vec<Real> = snapshots
            .iter()
            .chain(particle_snapshots)
            .copied()
            .filter(|&t| t.is_finite() && t > 0.0 && t < t_end)
            .collect();
        s.sort_by(Real::total_cmp);
        s.dedup();
        Self {
            interval,
            snapshots: s,
            vtk_every: vtk_every.filter(|&e| e > 0.0),
            t_end,
        }
    }

    /// The output time k x interval (s), a product, not a running sum, so that the
    /// k-th row is at k x interval to the rounding of one multiplication.
    pub fn output_time(&self, k: u64) -> Real {
        k as Real * self.interval
    }

    /// The output time after the output time `t` (s).
    pub fn next_output(&self, t: Real) -> Real {
        next_multiple(t, self.interval)
    }

    /// Whether `t` is an output time (to `eps` s).
    pub fn output_due(&self, t: Real, eps: Real) -> bool {
        is_multiple(t, self.interval, eps)
    }

    /// The first time after `t` (by more than `eps` s) that a step must end on,
    /// at most `t_end`.
    pub fn next_event(&self, t: Real, eps: Real) -> Real {
        let mut e = self.t_end;
        let after = |every: Real| {
            let k = ((t + eps) / every).floor() + 1.0;
            k * every
        };
        e = e.min(after(self.interval));
        if let Some(v) = self.vtk_every {
            e = e.min(after(v));
        }
        if let Some(&s) = self.snapshots.iter().find(|&&s| s > t + eps) {
            e = e.min(s);
        }
        e
    }

    /// The end of the step from `t` with the solver's step `dt` (s): t + dt, or
    /// the next output time if it comes sooner (or within a millionth of dt
    /// after t + dt).
    pub fn step_end(&self, t: Real, dt: Real) -> Real {
        let e = self.next_event(t, 1e-9 * dt);
        if e - t <= dt * (1.0 + STRETCH) {
            e
        } else {
            t + dt
        }
    }
}

/// The multiple of `every` after the multiple `t` (s).
pub fn next_multiple(t: Real, every: Real) -> Real {
    ((t / every).round() + 1.0) * every
}

/// Whether `t` is a multiple of `every` to `eps` (s).
pub fn is_multiple(t: Real, every: Real, eps: Real) -> bool {
    (t - (t / every).round() * every).abs() <= eps
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Stepping with dt = 0.0007 s and an interval of 0.005 s (not a multiple of
    /// dt) lands on every k x 0.005 exactly, on the snapshot and on t_end, and no
    /// step is longer than dt (with the stretch) or shorter than the remainder.
    #[test]
    fn steps_land_on_every_output_time() {
        let s = Schedule::new(0.005, &[0.0123], &[], Some(0.02), 0.1);
        let dt = 0.0007;
        let (mut t, mut outputs, mut snap) = (0.0, vec![0.0], false);
        while t < s.t_end {
            let t1 = s.step_end(t, dt);
            assert!(t1 > t && t1 - t <= dt * (1.0 + STRETCH), "step {t} -> {t1}");
            t = t1;
            if s.output_due(t, 1e-12) {
                outputs.push(t);
            }
            snap |= t == 0.0123;
        }
        assert_eq!(t, 0.1);
        assert!(snap, "the snapshot time was stepped over");
        assert_eq!(outputs.len(), 21);
        for (k, &t) in outputs.iter().enumerate() {
            assert!((t - k as Real * 0.005).abs() <= 1e-12, "row {k} at {t}");
        }
    }

    /// A step that is an exact divisor of the interval is never shortened
    /// (the BEM's dt = interval/n): n steps of dt, then the output time.
    #[test]
    fn a_divisor_step_is_kept() {
        let s = Schedule::new(0.01, &[], &[], None, 1.0);
        let dt = 0.01 / 7.0;
        let mut t = 0.0;
        for i in 1..=700 {
            let t1 = s.step_end(t, dt);
            assert!((t1 - t - dt).abs() < 1e-15, "step {i}: {}", t1 - t);
            t = t1;
            if i % 7 == 0 {
                assert_eq!(t, s.output_time(i / 7), "step {i}");
            }
        }
    }
}
