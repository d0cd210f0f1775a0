//! A focused wave packet made by a piston (Antuono et al. 2011, Section 3.3,
//! after Dommermuth et al. 1988): N linear components with frequencies evenly
//! spread over a band, amplitudes of a stated spectrum, phases chosen so that
//! all crests meet at the focus (x_b, t_b) by linear theory, and paddle
//! amplitudes from the inverse of Biesel's piston transfer function.
//!
//! Component n makes, far from the paddle, the linear wave
//! eta_n(x, t) = a_n cos(k_n (x - x_b) - omega_n (t - t_b)),
//! so that eta(x_b, t_b) = sum a_n, the largest value the sum can take. A piston
//! moving as X(t) = (S/2) sin(omega t) makes eta = (H_w/2) cos(k x - omega t) with
//! H_w/S = Biesel's transfer function T(kH) (the progressive wave's velocity is in
//! phase with the paddle's); so component n needs the paddle displacement
//! X_n(t) = (a_n / T_n) sin(omega_n (t - t_b) + k_n x_b).

use serde::{Deserialize, Serialize};

use crate::math::{Real, PI};
use crate::theory;

/// How the component amplitudes a_n are spread over the band.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Spectrum {
    /// a_n the same for all components.
    #[default]
    ConstantAmplitude,
    /// a_n k_n the same for all components (the short waves are smaller).
    ConstantSteepness,
}

/// The packet of a case, `[wavemaker.packet]` (a piston).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PacketSpec {
    /// Number of components N (at least 32 for the paper's packet).
    #[serde(default = "default_components")]
    pub components: usize,
    /// Lowest frequency, dimensionless: f sqrt(H/g) (f in Hz).
    #[serde(default = "default_f_min")]
    pub f_min: Real,
    /// Highest frequency, dimensionless: f sqrt(H/g).
    #[serde(default = "default_f_max")]
    pub f_max: Real,
    /// Focus position x_b (m) from the paddle's rest position.
    pub focus_x: Real,
    /// Focus time t_b (s).
    pub focus_t: Real,
    /// Linear crest elevation at the focus, sum of a_n (m).
    pub focus_amplitude: Real,
    /// The amplitude spectrum.
    #[serde(default)]
    pub spectrum: Spectrum,
    /// Ramp duration tau (s) of eq. (A.3) applied to the whole paddle signal; 0 for none.
    #[serde(default)]
    pub ramp: Real,
    /// Where the packet is expected to overturn (m), if measured (a BEM run of the
    /// case): a steep packet overturns downstream of its linear focus (amplitude
    /// dispersion), so the adviser checks this point against the coupled SPH domain.
    /// Default: the linear focus, focus_x. Only the adviser reads it.
    #[serde(default)]
    pub break_x: Option<Real>,
}

impl PacketSpec {
    /// Where the packet is expected to overturn (m): `break_x`, or the linear focus.
    pub fn expected_break_x(&self) -> Real {
        self.break_x.unwrap_or(self.focus_x)
    }
}

fn default_components() -> usize {
    32
}
fn default_f_min() -> Real {
    0.15
}
fn default_f_max() -> Real {
    0.30
}

/// One linear component of the packet.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Component {
    /// Angular frequency omega_n (rad/s).
    pub omega: Real,
    /// Wave number k_n (1/m), from omega^2 = g k tanh(kH).
    pub k: Real,
    /// Wave amplitude a_n (m) far from the paddle.
    pub amplitude: Real,
    /// Paddle displacement amplitude a_n / T(k_n H) (m), T Biesel's piston H_w/S.
    pub paddle_amplitude: Real,
    /// Phase of the paddle displacement (rad): X_n = paddle_amplitude sin(omega_n t + phase).
    pub phase: Real,
}

/// A resolved packet: its components.
#[derive(Debug, Clone, PartialEq)]
pub struct Packet {
    /// The components, by increasing frequency.
    pub components: Vec<Component>,
    /// Focus position x_b (m).
    pub focus_x: Real,
    /// Focus time t_b (s).
    pub focus_t: Real,
}

impl Packet {
    /// Resolves a packet in water of `depth` under gravity `g`.
    pub fn new(spec: &PacketSpec, depth: Real, g: Real) -> Self {
        let n = spec.components.max(1);
        let fs = (g / depth).sqrt(); // Hz per unit of f sqrt(H/g)
        let omegas: Vec<Real> = (0..n)
            .map(|i| {
                let s = if n > 1 {
                    i as Real / (n - 1) as Real
                } else {
                    0.5
                };
                2.0 * PI * fs * (spec.f_min + s * (spec.f_max - spec.f_min))
            })
            .collect();
        let ks: Vec<Real> = omegas
            .iter()
            .map(|&w| theory::wavenumber(w, depth, g))
            .collect();
        // Relative amplitudes, then scaled so that they sum to the focus amplitude.
        let rel: Vec<Real> = ks
            .iter()
            .map(|&k| match spec.spectrum {
                Spectrum::ConstantAmplitude => 1.0,
                Spectrum::ConstantSteepness => 1.0 / k,
            })
            .collect();
        let sum: Real = rel.iter().sum();
        let components = omegas
            .iter()
            .zip(&ks)
            .zip(&rel)
            .map(|((&omega, &k), &r)| {
                let amplitude = spec.focus_amplitude * r / sum;
                Component {
                    omega,
                    k,
                    amplitude,
                    paddle_amplitude: amplitude / theory::biesel_piston(k, depth),
                    phase: k * spec.focus_x - omega * spec.focus_t,
                }
            })
            .collect();
        Self {
            components,
            focus_x: spec.focus_x,
            focus_t: spec.focus_t,
        }
    }

    /// Paddle displacement (m) without the ramp and its first two time derivatives.
    pub fn displacement(&self, t: Real) -> (Real, Real, Real) {
        let mut out = (0.0, 0.0, 0.0);
        for c in &self.components {
            let (s, co) = (c.omega * t + c.phase).sin_cos();
            out.0 += c.paddle_amplitude * s;
            out.1 += c.paddle_amplitude * c.omega * co;
            out.2 -= c.paddle_amplitude * c.omega * c.omega * s;
        }
        out
    }

    /// The linear far-field free surface (m) of the packet, sum of eta_n, without
    /// the ramp and without the evanescent modes near the paddle.
    pub fn linear_elevation(&self, x: Real, t: Real) -> Real {
        self.components
            .iter()
            .map(|c| c.amplitude * (c.k * (x - self.focus_x) - c.omega * (t - self.focus_t)).cos())
            .sum()
    }

    /// Sum of the paddle amplitudes (m): a bound on |X(t)|.
    pub fn displacement_bound(&self) -> Real {
        self.components.iter().map(|c| c.paddle_amplitude).sum()
    }

    /// Linear crest elevation at the focus, sum a_n (m).
    pub fn focus_amplitude(&self) -> Real {
        self.components.iter().map(|c| c.amplitude).sum()
    }

    /// The component of the middle frequency (the characteristic wave of the case).
    pub fn central(&self) -> Component {
        self.components[self.components.len() / 2]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn spec(spectrum: Spectrum) -> PacketSpec {
        PacketSpec {
            components: 32,
            f_min: 0.15,
            f_max: 0.30,
            focus_x: 12.0,
            focus_t: 52.0 / 9.81_f64.sqrt(),
            focus_amplitude: 0.2,
            spectrum,
            ramp: 0.0,
            break_x: None,
        }
    }

    #[test]
    fn frequencies_span_the_band_evenly() {
        let p = Packet::new(&spec(Spectrum::ConstantAmplitude), 1.0, 9.81);
        let f: Vec<Real> = p
            .components
            .iter()
            .map(|c| c.omega / (2.0 * PI) / 9.81_f64.sqrt())
            .collect();
        assert_eq!(f.len(), 32);
        assert_relative_eq!(f[0], 0.15, epsilon = 1e-12);
        assert_relative_eq!(f[31], 0.30, epsilon = 1e-12);
        for w in f.windows(2) {
            assert_relative_eq!(w[1] - w[0], 0.15 / 31.0, epsilon = 1e-12);
        }
        // Every k satisfies the dispersion relation.
        for c in &p.components {
            assert_relative_eq!(
                c.omega * c.omega,
                9.81 * c.k * (c.k).tanh(),
                max_relative = 1e-12
            );
        }
    }

    /// The paddle amplitudes are the inverse of Biesel's H/S = 2 (cosh 2kh - 1)/(sinh 2kh + 2kh),
    /// written out here rather than called, and the spectra are what they say.
    #[test]
    fn paddle_amplitudes_invert_biesel() {
        for sp in [Spectrum::ConstantAmplitude, Spectrum::ConstantSteepness] {
            let p = Packet::new(&spec(sp), 1.0, 9.81);
            assert_relative_eq!(p.focus_amplitude(), 0.2, max_relative = 1e-12);
            for c in &p.components {
                let kh2 = 2.0 * c.k;
                let hs = 2.0 * (kh2.cosh() - 1.0) / (kh2.sinh() + kh2);
                assert_relative_eq!(c.paddle_amplitude * hs, c.amplitude, max_relative = 1e-12);
                let expect = match sp {
                    Spectrum::ConstantAmplitude => 0.2 / 32.0,
                    Spectrum::ConstantSteepness => {
                        p.components[0].amplitude * p.components[0].k / c.k
                    }
                };
                assert_relative_eq!(c.amplitude, expect, max_relative = 1e-12);
            }
        }
    }

    /// The far-field wave made by the paddle signal focuses at (x_b, t_b): each
    /// component is read back from the paddle law (amplitude and phase of
    /// X_n = P_n sin(omega_n t + phase_n)), carried by linear theory
    /// (eta_n = T_n P_n cos(k_n x - omega_n t - phase_n)), and the sum is searched
    /// on a grid of x and t for its maximum.
    #[test]
    fn linear_sum_focuses_at_x_b_t_b() {
        let p = Packet::new(&spec(Spectrum::ConstantAmplitude), 1.0, 9.81);
        let eta = |x: Real, t: Real| -> Real {
            p.components
                .iter()
                .map(|c| {
                    theory::biesel_piston(c.k, 1.0)
                        * c.paddle_amplitude
                        * (c.k * x - c.omega * t - c.phase).cos()
                })
                .sum()
        };
        let (mut best, mut at) = (Real::NEG_INFINITY, (0.0, 0.0));
        for i in 0..=400 {
            let x = 4.0 + 16.0 * i as Real / 400.0;
            for j in 0..=400 {
                let t = 5.0 + 20.0 * j as Real / 400.0;
                let e = eta(x, t);
                if e > best {
                    best = e;
                    at = (x, t);
                }
            }
        }
        assert!((at.0 - 12.0).abs() <= 0.04 + 1e-9, "focus x = {}", at.0);
        assert!(
            (at.1 - p.focus_t).abs() <= 0.05 + 1e-9,
            "focus t = {}",
            at.1
        );
        assert_relative_eq!(best, 0.2, max_relative = 2e-3);
        assert_relative_eq!(eta(12.0, p.focus_t), 0.2, max_relative = 1e-12);
        // Away from the focus the packet is dispersed.
        assert!(eta(5.0, p.focus_t).abs() < 0.5 * 0.2);
        assert_relative_eq!(
            p.linear_elevation(12.0, p.focus_t),
            0.2,
            max_relative = 1e-12
        );
    }

    #[test]
    fn displacement_derivatives_match_finite_differences() {
        let p = Packet::new(&spec(Spectrum::ConstantSteepness), 1.0, 9.81);
        let e = 1e-5;
        for &t in &[1.0, 7.3, 15.0] {
            let (_, v, a) = p.displacement(t);
            let (xp, vp, _) = p.displacement(t + e);
            let (xm, vm, _) = p.displacement(t - e);
            assert_relative_eq!(v, (xp - xm) / (2.0 * e), epsilon = 1e-7);
            assert_relative_eq!(a, (vp - vm) / (2.0 * e), epsilon = 1e-6);
        }
        assert!(p.displacement(3.0).0.abs() <= p.displacement_bound());
    }
}
