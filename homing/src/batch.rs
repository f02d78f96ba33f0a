//! Batches of foot points over a model, parallel (rayon) above a work threshold.

use crate::error::{Error, Result};
use crate::foot::FootPoint;
use crate::home_surface::HomeSurface;
use nalgebra::Vector3;
use rayon::prelude::*;
use surfaces::Model;

/// The foot-point solvers of every face of a model. Cloning shares the solvers (their sampled
/// grids and search trees are built once).
#[non_exhaustive]
#[derive(Debug, Clone)]
pub struct ModelHoming {
    faces: std::sync::Arc<[HomeSurface]>,
    tree: std::sync::Arc<crate::bvh::FaceTree>,
    /// Batches whose estimated work reaches this many units run in parallel. A query on a face
    /// with a closed form counts 1 unit (≈ 50 ns), any other 25 (≈ 1.5-3 µs); the default 1000
    /// (≈ 50-100 µs of work) is where splitting over threads starts to pay on this machine.
    pub parallel_work: usize,
}

impl ModelHoming {
    /// Prepares every face of the model.
    pub fn new(model: &Model) -> Self {
        let faces: std::sync::Arc<[HomeSurface]> = model
            .faces()
            .iter()
            .map(HomeSurface::new)
            .collect::<Vec<_>>()
            .into();
        Self {
            tree: std::sync::Arc::new(crate::bvh::FaceTree::new(&faces)),
            faces,
            parallel_work: 1000,
        }
    }

    /// The nearest face of the model to each point and the foot point on it (for points that do
    /// not name their face): a branch-and-bound search of the faces' bounding-volume hierarchy
    /// ([`crate::bvh`]), parallel as [`Self::foot_points`] is.
    pub fn nearest_faces(&self, points: &[Vector3<f64>]) -> Result<Vec<(usize, FootPoint)>> {
        self.nearest_faces_hinted(points, None)
    }

    /// [`Self::nearest_faces`] with a face to try first for each point
    /// ([`crate::bvh::FaceTree::nearest_hinted`]): the same answer, faster when the points are
    /// still near the faces of the hint (an iteration of an unlabelled fit).
    pub fn nearest_faces_hinted(
        &self,
        points: &[Vector3<f64>],
        hints: Option<&[usize]>,
    ) -> Result<Vec<(usize, FootPoint)>> {
        if let Some(index) = points.iter().position(|p| !p.iter().all(|x| x.is_finite())) {
            return Err(Error::NonFinite { index });
        }
        if let Some(h) = hints.filter(|h| h.len() != points.len()) {
            return Err(Error::LengthMismatch {
                what: "face hints",
                got: h.len(),
                expected: points.len(),
            });
        }
        let one = |(k, q): (usize, &Vector3<f64>)| -> Result<(usize, FootPoint)> {
            self.tree
                .nearest_hinted(&self.faces, q, hints.map(|h| h[k]))?
                .map(|(i, f, _)| (i, f))
                .ok_or(Error::NoSuchFace { index: 0, count: 0 })
        };
        if points.len() * 8 >= self.parallel_work {
            let all: Vec<Result<(usize, FootPoint)>> =
                points.par_iter().enumerate().map(one).collect();
            all.into_iter().collect()
        } else {
            points.iter().enumerate().map(one).collect()
        }
    }

    /// The faces' hierarchy.
    pub fn tree(&self) -> &crate::bvh::FaceTree {
        &self.tree
    }

    /// The solvers of the faces.
    pub fn faces(&self) -> &[HomeSurface] {
        &self.faces
    }

    /// The solver of face `index`.
    pub fn face(&self, index: usize) -> Result<&HomeSurface> {
        self.faces.get(index).ok_or(Error::NoSuchFace {
            index,
            count: self.faces.len(),
        })
    }

    /// The largest length scale of the faces (their sizes), for tolerances.
    pub fn scale(&self) -> f64 {
        self.faces
            .iter()
            .map(HomeSurface::scale)
            .fold(0.0, f64::max)
    }

    /// The number of faces.
    pub fn len(&self) -> usize {
        self.faces.len()
    }

    /// True when there are no faces.
    pub fn is_empty(&self) -> bool {
        self.faces.is_empty()
    }

    /// Foot points of `points[i]` on face `faces[i]`, warm-started from `warm[i]` when given
    /// (`warm` may be empty). Every input is checked before any work is done.
    pub fn foot_points(
        &self,
        points: &[Vector3<f64>],
        faces: &[usize],
        warm: &[Option<(f64, f64)>],
    ) -> Result<Vec<FootPoint>> {
        if faces.len() != points.len() {
            return Err(Error::LengthMismatch {
                what: "face indices",
                got: faces.len(),
                expected: points.len(),
            });
        }
        if !warm.is_empty() && warm.len() != points.len() {
            return Err(Error::LengthMismatch {
                what: "warm starts",
                got: warm.len(),
                expected: points.len(),
            });
        }
        if let Some(index) = points.iter().position(|p| !p.iter().all(|x| x.is_finite())) {
            return Err(Error::NonFinite { index });
        }
        if let Some(&index) = faces.iter().find(|&&f| f >= self.faces.len()) {
            return Err(Error::NoSuchFace {
                index,
                count: self.faces.len(),
            });
        }
        let one =
            |i: usize| self.faces[faces[i]].foot_point(&points[i], warm.get(i).copied().flatten());
        let work: usize = faces.iter().map(|&f| self.faces[f].work_units()).sum();
        if work >= self.parallel_work {
            // Indexed collection (a Result collect would make the iterator unindexed).
            let all: Vec<Result<FootPoint>> = (0..points.len()).into_par_iter().map(one).collect();
            all.into_iter().collect()
        } else {
            (0..points.len()).map(one).collect()
        }
    }
}
