//! The float type and the linear algebra every PERFORM crate shares (as parry's `math`
//! module does): [`Real`], [`Point`], [`Vector`], and the parry2d and nalgebra they come
//! from. The frame they live in is defined in the [crate docs](crate#frame-and-conventions).

/// The one float type of the workspace.
pub type Real = f64;
/// parry2d (f64 build), re-exported so downstream crates share one version.
pub use parry2d_f64 as parry;
/// The nalgebra that parry2d re-exports; use this one, never a separate nalgebra.
pub use parry2d_f64::na;
/// A point in the world frame, metres.
pub type Point = na::Point2<Real>;
/// A vector in the world frame (metres, or a force or velocity in world axes).
pub type Vector = na::Vector2<Real>;
