//! Scalar and vector types used throughout the tank.

/// The floating-point type of every physical quantity (double precision).
pub type Real = f64;
/// A 2D vector (x along the tank, y up).
pub type Vec2 = nalgebra::Vector2<Real>;
/// A 2x2 matrix.
pub type Mat2 = nalgebra::Matrix2<Real>;

/// pi.
pub const PI: Real = std::f64::consts::PI;
