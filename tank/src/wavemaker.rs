//! Wave-maker laws (Appendix A of Antuono et al. 2011) and the rigid motion of
//! the paddle that both solvers follow.

use crate::beach::GoringPiston;
use crate::case::{PaddleKind, WavemakerSpec};
use crate::math::{Real, Vec2, PI};
use crate::packet::Packet;
use crate::sea::Sea;
use crate::theory;

/// The ramp of eq. (A.3): R(t) = (1 - cos(pi t / tau))/2 for t < tau, 1 after.
/// Returns (R, dR/dt, d2R/dt2). `tau = 0` means no ramp.
pub fn ramp(t: Real, tau: Real) -> (Real, Real, Real) {
    if tau <= 0.0 || t >= tau {
        return (1.0, 0.0, 0.0);
    }
    if t <= 0.0 {
        return (0.0, 0.0, 0.0);
    }
    let a = PI * t / tau;
    (
        0.5 * (1.0 - a.cos()),
        0.5 * PI / tau * a.sin(),
        0.5 * (PI / tau).powi(2) * a.cos(),
    )
}

/// The motion of a rigid body at one instant: a rotation `angle` (rad, counter-
/// clockwise positive) about the moving `pivot`, with the pivot's velocity and
/// acceleration and the angular velocity and acceleration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidMotion {
    /// Position of the pivot in the tank frame (m).
    pub pivot: Vec2,
    /// Position of the pivot at rest (m); body-frame coordinates are taken relative to it.
    pub pivot_rest: Vec2,
    /// Velocity of the pivot (m/s).
    pub velocity: Vec2,
    /// Acceleration of the pivot (m/s^2).
    pub acceleration: Vec2,
    /// Rotation angle (rad), counter-clockwise positive.
    pub angle: Real,
    /// Angular velocity (rad/s), counter-clockwise positive.
    pub omega: Real,
    /// Angular acceleration (rad/s^2).
    pub alpha: Real,
}

impl RigidMotion {
    /// A body at rest at its rest position.
    pub fn fixed() -> Self {
        Self {
            pivot: Vec2::zeros(),
            pivot_rest: Vec2::zeros(),
            velocity: Vec2::zeros(),
            acceleration: Vec2::zeros(),
            angle: 0.0,
            omega: 0.0,
            alpha: 0.0,
        }
    }

    /// Maps a point given in the body's rest configuration to the tank frame.
    pub fn place(&self, rest: Vec2) -> Vec2 {
        let (s, c) = self.angle.sin_cos();
        let d = rest - self.pivot_rest;
        self.pivot + Vec2::new(c * d.x - s * d.y, s * d.x + c * d.y)
    }

    /// Rotates a direction given in the rest configuration.
    pub fn rotate(&self, v: Vec2) -> Vec2 {
        let (s, c) = self.angle.sin_cos();
        Vec2::new(c * v.x - s * v.y, s * v.x + c * v.y)
    }

    /// Velocity of the body point currently at `r` (m/s): v + omega x (r - pivot).
    pub fn point_velocity(&self, r: Vec2) -> Vec2 {
        let d = r - self.pivot;
        self.velocity + self.omega * Vec2::new(-d.y, d.x)
    }

    /// Acceleration of the body point currently at `r` (m/s^2):
    /// a + alpha x (r - pivot) - omega^2 (r - pivot).
    pub fn point_acceleration(&self, r: Vec2) -> Vec2 {
        let d = r - self.pivot;
        self.acceleration + self.alpha * Vec2::new(-d.y, d.x) - self.omega * self.omega * d
    }
}

/// A wave maker with its law of motion resolved (omega from the dispersion relation).
#[derive(Debug, Clone, PartialEq)]
pub struct Wavemaker {
    /// Piston or flap.
    pub kind: PaddleKind,
    /// Full stroke S at the still water level, peak to peak (m).
    pub stroke: Real,
    /// Angular frequency (rad/s).
    pub omega: Real,
    /// Ramp duration tau (s); 0 for none.
    pub ramp: Real,
    /// Still water depth (m).
    pub depth: Real,
    /// The focused packet that replaces the regular sinusoid, if the law is `[wavemaker.packet]`
    /// (then `stroke` is twice the bound on |X|, `omega` the middle component's).
    pub packet: Option<Packet>,
    /// Goring's solitary-wave law that replaces the sinusoid, if `[wavemaker.solitary]`.
    pub solitary: Option<GoringPiston>,
    /// The irregular sea that replaces the sinusoid, if `[wavemaker.spectrum]`
    /// (then `stroke` is twice the bound on |X|, `omega` the peak's).
    pub sea: Option<Box<Sea>>,
}

impl Wavemaker {
    /// Resolves a case's wave-maker spec in water of `depth` under gravity `g`.
    pub fn new(spec: &WavemakerSpec, depth: Real, g: Real) -> Self {
        let omega = spec.omega(depth, g);
        let packet = match spec {
            WavemakerSpec::Packet(p) => Some(Packet::new(p, depth, g)),
            _ => None,
        };
        let solitary = match spec {
            WavemakerSpec::Solitary(s) => Some(GoringPiston::new(s.height, depth, g)),
            _ => None,
        };
        let sea = match spec {
            WavemakerSpec::Spectrum(s) => Some(Box::new(Sea::new(s, depth, g))),
            _ => None,
        };
        let stroke = match (&packet, &solitary) {
            _ if sea.is_some() => 2.0 * sea.as_ref().map_or(0.0, |s| s.displacement_bound()),
            (Some(p), _) => 2.0 * p.displacement_bound(),
            // The piston travels from 0 to S: the stroke either side of x = 0 is 2S.
            (_, Some(s)) => 2.0 * s.stroke(),
            _ => spec.stroke(),
        };
        Self {
            kind: spec.kind(),
            stroke,
            omega,
            ramp: spec.ramp(),
            depth,
            packet,
            solitary,
            sea,
        }
    }

    /// Hinge height above the bottom (m); `None` for a piston.
    pub fn hinge_height(&self) -> Option<Real> {
        match self.kind {
            PaddleKind::Piston => None,
            PaddleKind::Flap { hinge_height } => Some(hinge_height),
        }
    }

    /// Horizontal displacement of the paddle at the still water level and its
    /// first two time derivatives: x_w = R(t) (S/2) sin(omega t), eqs. (A.1)-(A.3);
    /// for a packet or a sea, x_w = R(t) X(t) with X the sum of the components.
    pub fn displacement(&self, t: Real) -> (Real, Real, Real) {
        let (r, dr, ddr) = ramp(t, self.ramp);
        if let Some(s) = &self.solitary {
            return s.displacement(t);
        }
        let series = match (&self.packet, &self.sea) {
            (Some(p), _) => Some(p.displacement(t)),
            (_, Some(s)) => Some(s.displacement(t)),
            _ => None,
        };
        if let Some((x, v, a)) = series {
            return (r * x, dr * x + r * v, ddr * x + 2.0 * dr * v + r * a);
        }
        let a = 0.5 * self.stroke;
        let (s, c) = (self.omega * t).sin_cos();
        let w = self.omega;
        (
            r * a * s,
            dr * a * s + r * a * w * c,
            ddr * a * s + 2.0 * dr * a * w * c - r * a * w * w * s,
        )
    }

    /// The paddle's rigid motion at time t. For the flap, the rotation is about
    /// the hinge at (0, -H + h_f), with tan(theta) = x_w/(H - h_f), so that the
    /// horizontal displacement at the still water level is exactly x_w(t).
    pub fn motion(&self, t: Real) -> RigidMotion {
        let (x, dx, ddx) = self.displacement(t);
        match self.kind {
            PaddleKind::Piston => RigidMotion {
                pivot: Vec2::new(x, 0.0),
                pivot_rest: Vec2::zeros(),
                velocity: Vec2::new(dx, 0.0),
                acceleration: Vec2::new(ddx, 0.0),
                angle: 0.0,
                omega: 0.0,
                alpha: 0.0,
            },
            PaddleKind::Flap { hinge_height } => {
                let d = self.depth - hinge_height;
                let hinge = Vec2::new(0.0, -self.depth + hinge_height);
                // The paddle turns clockwise (negative angle) when its top moves to +x.
                let theta = (x / d).atan();
                let q = d * d + x * x;
                let dtheta = dx * d / q;
                let ddtheta = (ddx * d * q - dx * d * 2.0 * x * dx) / (q * q);
                RigidMotion {
                    pivot: hinge,
                    pivot_rest: hinge,
                    velocity: Vec2::zeros(),
                    acceleration: Vec2::zeros(),
                    angle: -theta,
                    omega: -dtheta,
                    alpha: -ddtheta,
                }
            }
        }
    }

    /// Wave height H_w (m) of the progressive wave predicted by Biesel's linear transfer function.
    /// For a packet: twice the linear crest elevation at the focus; for a sea, its Hm0.
    pub fn biesel_wave_height(&self, g: Real) -> Real {
        if let Some(p) = &self.packet {
            return 2.0 * p.focus_amplitude();
        }
        if let Some(s) = &self.solitary {
            return 2.0 * s.wave.height;
        }
        if let Some(s) = &self.sea {
            return s.hm0();
        }
        let k = theory::wavenumber(self.omega, self.depth, g);
        let tf = match self.kind {
            PaddleKind::Piston => theory::biesel_piston(k, self.depth),
            PaddleKind::Flap { hinge_height } => theory::biesel_flap(k, self.depth, hinge_height),
        };
        tf * self.stroke
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn flap() -> Wavemaker {
        Wavemaker {
            kind: PaddleKind::Flap { hinge_height: 0.5 },
            stroke: 0.2,
            omega: 2.0,
            ramp: 1.5,
            depth: 1.0,
            packet: None,
            solitary: None,
            sea: None,
        }
    }

    #[test]
    fn ramp_is_smooth_and_reaches_one() {
        assert_eq!(ramp(0.0, 2.0).0, 0.0);
        assert_relative_eq!(ramp(1.0, 2.0).0, 0.5, epsilon = 1e-15);
        assert_eq!(ramp(2.0, 2.0), (1.0, 0.0, 0.0));
        assert_eq!(ramp(0.3, 0.0), (1.0, 0.0, 0.0));
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let w = flap();
        let e = 1e-5;
        for &t in &[0.3, 1.2, 2.7] {
            let (x0, v0, a0) = w.displacement(t);
            let (xp, vp, _) = w.displacement(t + e);
            let (xm, vm, _) = w.displacement(t - e);
            assert_relative_eq!(v0, (xp - xm) / (2.0 * e), epsilon = 1e-7);
            assert_relative_eq!(a0, (vp - vm) / (2.0 * e), epsilon = 1e-6);
            let _ = x0;
            let m0 = w.motion(t);
            let mp = w.motion(t + e);
            let mm = w.motion(t - e);
            assert_relative_eq!(m0.omega, (mp.angle - mm.angle) / (2.0 * e), epsilon = 1e-7);
            assert_relative_eq!(m0.alpha, (mp.omega - mm.omega) / (2.0 * e), epsilon = 1e-6);
        }
    }

    #[test]
    fn flap_top_moves_by_the_law_at_still_water_level() {
        let w = flap();
        let t = 2.1;
        let m = w.motion(t);
        let (x, _, _) = w.displacement(t);
        // The paddle point that was at (0, 0) at rest lies on the line through the hinge;
        // where that line crosses y = 0 is x_w.
        let top = m.place(Vec2::new(0.0, 0.0));
        let hinge = m.pivot;
        let s = (0.0 - hinge.y) / (top.y - hinge.y);
        assert_relative_eq!(hinge.x + s * (top.x - hinge.x), x, epsilon = 1e-12);
        // Point velocity agrees with the time derivative of the placed point.
        let e = 1e-6;
        let r0 = Vec2::new(0.0, -0.1);
        let v_fd = (w.motion(t + e).place(r0) - w.motion(t - e).place(r0)) / (2.0 * e);
        let v = m.point_velocity(m.place(r0));
        assert_relative_eq!(v, v_fd, epsilon = 1e-7);
    }
}
