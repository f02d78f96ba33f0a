//! 2.5D localization on SE(2) (thesis Chapter 5, Algorithm 13).
//!
//! A 2.5D ("essentially 2.5D") workpiece rests with a planar contact face S0 on the machine table,
//! so its pose is g = T · lift(g₂) · C: C places the model in the *contact frame* (S0 in its
//! xy-plane, the material above it, z up), lift(g₂) is a planar motion g₂ = (R(θ), p) ∈ SE(2) of
//! the table plane, and T lifts the table to its height in the machine frame. Points probed at a
//! height h0 lie on the sections of the side faces at h0 (eq. 5.1-5.3).
//!
//! The three 2.5D updates of thesis §5.3.2 are strategies of the same driver:
//! - [`PlanarKind::Variational`]: the 2×2 SVD of W = Σ ỹ x̃ᵀ in table coordinates, R = U diag(1,
//!   det(UVᵀ)) Vᵀ, p = ȳ − R x̄ (eq. 5.6, written for our convention y = R x + p, so the
//!   printed V Uᵀ for the inverse map becomes U Vᵀ);
//! - [`PlanarKind::Tangent`] and [`PlanarKind::HongTan`]: the linearized point-to-point and
//!   point-to-tangent-line steps (eq. 5.8 and 5.9), i.e. the 3-D steps restricted to the planar
//!   motions of the contact frame, g_k = g_{k−1} exp(ξ̂) with ξ in the symmetry subalgebra of S0
//!   (the printed left update e^ξ g_k is the same set of poses).
//!
//! Faces measured in 2.5D must be *vertical* (perpendicular to the table: their symmetry contains
//! the translation along the contact normal — planes normal to the table, cylinders and extrusions
//! along it), so that the nearest point of a face to a point at height h0 lies on the section at
//! h0 and the 3-D foot points are the 2.5D ones. Other faces are rejected with an error.

use crate::error::{Error, Result};
use crate::linear::{point_to_plane_equations, point_to_point_equations};
use crate::problem::Problem;
use crate::strategy::{Correspondences, IterState, Proposal, UpdateStrategy};
use lie::{Twist, SE2, SE3, SO2, SO3};
use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};

/// The contact frame of a 2.5D setup.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarFrame {
    contact: SE3<f64>,
    table_height: f64,
    basis: Vec<Twist<f64>>,
}

/// Which 2.5D update.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum PlanarKind {
    /// 2-D SVD (eq. 5.6).
    Variational,
    /// Linearized point-to-point (eq. 5.8).
    Tangent,
    /// Linearized point-to-tangent-line (eq. 5.9).
    HongTan,
}

/// A 2.5D strategy: one of [`PlanarKind`] in a [`PlanarFrame`].
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub struct Planar {
    /// The update.
    pub kind: PlanarKind,
    /// The setup.
    pub frame: PlanarFrame,
}

impl Planar {
    /// The 2.5D update `kind` in the setup `frame`.
    pub fn new(kind: PlanarKind, frame: PlanarFrame) -> Self {
        Self { kind, frame }
    }
}

impl PlanarFrame {
    /// The setup of `problem` with the plane face `contact_face` on a table at machine height
    /// `table_height` (machine z up). Errors if the face is not a plane, or if a measured face is
    /// not vertical.
    pub fn new(problem: &Problem, contact_face: &str, table_height: f64) -> Result<Self> {
        let model = problem.model();
        let bad = |reason: String| Error::ContactFace {
            face: contact_face.to_string(),
            reason,
        };
        let face = model.face(contact_face).map_err(|e| bad(e.to_string()))?;
        if face.surface().type_name() != "plane" || !table_height.is_finite() {
            return Err(bad(
                "must be a plane face of the model, on a table at a finite height".into(),
            ));
        }
        // The contact frame: origin on S0, z opposite to S0's outward normal (into the material).
        let g = face.placement();
        let n_out = g.act_vector(&Vector3::z()) * face.orientation();
        let z = -n_out;
        let x = g.act_vector(&Vector3::x());
        let x = (x - z * z.dot(&x)).normalize();
        let frame_in_model = SE3::from_parts(
            SO3::from_matrix_unchecked(Matrix3::from_columns(&[x, z.cross(&x), z])),
            *g.translation(),
        );
        let contact = frame_in_model.inverse();
        let l = problem.length_scale();
        let g0 = face.symmetry(l).map_err(|e| bad(e.to_string()))?;
        let up = Twist::new(z, Vector3::zeros());
        let mut used: Vec<usize> = problem.faces().to_vec();
        used.sort_unstable();
        used.dedup();
        for f in used {
            let fc = &model.faces()[f];
            let s = fc.symmetry(l).map_err(|e| bad(e.to_string()))?;
            if !s.contains(&up) {
                return Err(Error::NotVertical {
                    face: fc.id().to_string(),
                    contact: contact_face.to_string(),
                });
            }
        }
        Ok(Self {
            contact,
            table_height,
            basis: g0.basis(),
        })
    }

    /// C: model frame → contact frame.
    pub fn contact(&self) -> &SE3<f64> {
        &self.contact
    }

    /// The machine pose g = T · lift(g₂) · C of a planar pose g₂ ∈ SE(2) of the table plane.
    pub fn pose(&self, g2: &SE2<f64>) -> SE3<f64> {
        let table = SE3::from_translation(Vector3::new(0.0, 0.0, self.table_height));
        table * g2.to_se3() * self.contact
    }

    /// The planar pose g₂ of a machine pose of this setup (its rotation about the table
    /// normal and its translation in the table plane; a pose off the setup is projected).
    pub fn planar(&self, g: &SE3<f64>) -> SE2<f64> {
        let lift = *g * self.contact.inverse();
        let r = lift.rotation().matrix();
        let rotation = SO2::from_cos_sin(r[(0, 0)], r[(1, 0)]).unwrap_or_else(|_| SO2::identity());
        SE2::from_parts(rotation, lift.translation().xy())
    }

    /// The default initial pose (thesis Remark 2(i) in the plane): the rotation nearest to R0 = I
    /// (θ undoing the yaw of the contact frame), and the centroid of the points matched in the
    /// table plane to the centroid of the centers of their home faces.
    pub fn initial_pose(&self, problem: &Problem) -> SE3<f64> {
        // The yaw of the contact frame, undone.
        let c = self.contact.rotation().matrix();
        let yaw = SO2::from_cos_sin(c[(0, 0)], c[(1, 0)])
            .unwrap_or_else(|_| SO2::identity())
            .inverse();
        let xbar = problem.centroid() - problem.initial_pose().translation();
        let g = self.pose(&SE2::from_parts(yaw, Vector2::zeros()));
        let p = problem.centroid().xy() - g.act_point(&xbar).xy();
        self.pose(&SE2::from_parts(yaw, p))
    }
}

impl UpdateStrategy for Planar {
    fn name(&self) -> &'static str {
        match self.kind {
            PlanarKind::Variational => "variational-2.5d",
            PlanarKind::Tangent => "tangent-2.5d",
            PlanarKind::HongTan => "hong-tan-2.5d",
        }
    }
    fn subspace(&self) -> Option<&[Twist<f64>]> {
        Some(&self.frame.basis)
    }
    fn honours_subspace(&self) -> bool {
        self.kind != PlanarKind::Variational
    }
    fn propose(
        &mut self,
        c: &Correspondences<'_>,
        state: &IterState<'_>,
    ) -> crate::error::Result<Proposal> {
        match self.kind {
            PlanarKind::Variational => {
                // Table coordinates: measured points relative to the table height; home points in
                // the contact frame.
                let ys: Vec<Vector2<f64>> = c.measured.iter().map(|y| y.xy()).collect();
                let xs: Vec<Vector2<f64>> = c
                    .feet
                    .iter()
                    .map(|x| self.frame.contact.act_point(x).xy())
                    .collect();
                let w: f64 = c.total_weight();
                let yb = ys
                    .iter()
                    .zip(c.weights)
                    .fold(Vector2::zeros(), |a, (y, wi)| a + y * *wi)
                    / w;
                let xb = xs
                    .iter()
                    .zip(c.weights)
                    .fold(Vector2::zeros(), |a, (x, wi)| a + x * *wi)
                    / w;
                let mut m = Matrix2::zeros();
                for ((y, x), wi) in ys.iter().zip(&xs).zip(c.weights) {
                    m += (y - yb) * (x - xb).transpose() * *wi;
                }
                let Some(svd) =
                    m.try_svd(true, true, 5.0 * f64::EPSILON, crate::linear::MAX_SWEEPS)
                else {
                    return Ok(Proposal::Singular);
                };
                let (Some(u), Some(vt)) = (svd.u, svd.v_t) else {
                    return Ok(Proposal::Singular);
                };
                let mut d = Matrix2::identity();
                if (u * vt).determinant() < 0.0 {
                    d[(1, 1)] = -1.0;
                }
                let r = u * d * vt;
                let Ok(rotation) = SO2::from_cos_sin(r[(0, 0)], r[(1, 0)]) else {
                    return Ok(Proposal::Singular);
                };
                Ok(Proposal::Pose(
                    self.frame.pose(&SE2::from_parts(rotation, yb - r * xb)),
                ))
            }
            PlanarKind::Tangent => {
                let step = point_to_point_equations(c).solve_in(
                    state.subspace.unwrap_or(&self.frame.basis),
                    crate::linear::DEFAULT_RANK_TOLERANCE,
                );
                Ok(Proposal::Pose(*c.pose * SE3::exp(&step.twist)))
            }
            PlanarKind::HongTan => {
                let step = point_to_plane_equations(c).solve_in(
                    state.subspace.unwrap_or(&self.frame.basis),
                    crate::linear::DEFAULT_RANK_TOLERANCE,
                );
                Ok(Proposal::Pose(*c.pose * SE3::exp(&step.twist)))
            }
        }
    }
}
