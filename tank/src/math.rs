//! Scalar and vector types used throughout the tank.

/// The floating-point type of every physical quantity (double precision).
pub type Real = f64;
/// A 2D vector (x along the tank, y up).
pub type Vec2 = nalgebra::Vector2<Real>;
/// A 2x2 matrix.
pub type Mat2 = nalgebra::Matrix2<Real>;

/// pi.
pub const PI: Real = std::f64::consts::PI;

/// A number as a user wrote it, but short at extreme magnitudes: `0.005`, `120`,
/// `1e300`, `1e-300`, `NaN`, `inf`.
pub fn show(v: Real) -> String {
    let a = v.abs();
    if v == 0.0 || !v.is_finite() || (1e-4..1e7).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}
