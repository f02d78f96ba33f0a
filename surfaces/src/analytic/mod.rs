//! Analytic surfaces in canonical local frames (the placement of a face moves them).
//!
//! | surface | local frame | ψ(u, v) | natural normal |
//! |---|---|---|---|
//! | [`Plane`] | z = 0 | (u, v, 0) | +z |
//! | [`Sphere`] | center at 0 | r (cos v cos u, cos v sin u, sin v) | away from the center |
//! | [`Cylinder`] | axis = z | (r cos u, r sin u, v) | away from the axis |
//! | [`Cone`] | apex at 0, axis +z into the cone | v (sin α cos u, sin α sin u, cos α) | away from the axis |
//! | [`Torus`] | center 0, axis z | ((R + r cos v) cos u, (R + r cos v) sin u, r sin v) | away from the tube's center circle |
//! | [`Paraboloid`] | vertex 0, axis +z | (u, v, (u² + v²)/(2p)) | convex side, (x/p, y/p, −1) normalized |
//! | [`EvenAsphere`] | vertex 0, axis +z | (u, v, z(√(u² + v²))) | convex side, (z_x, z_y, −1) normalized |
//! | [`Helicoid`] | axis z | (v cos u, v sin u, h u) | ψ_u × ψ_v |

mod asphere;
mod cone;
mod cylinder;
mod helicoid;
mod paraboloid;
mod plane;
mod sphere;
mod torus;

pub use asphere::EvenAsphere;
pub use cone::Cone;
pub use cylinder::Cylinder;
pub use helicoid::Helicoid;
pub use paraboloid::Paraboloid;
pub use plane::Plane;
pub use sphere::Sphere;
pub use torus::Torus;
