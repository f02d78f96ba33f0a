//! The nearest face of a model to a point: a bounding-volume hierarchy over the faces' boxes,
//! searched branch and bound (a subtree is skipped when the distance to its box already exceeds
//! the best distance found), for points that do not name their face.
//!
//! A face's box: its trimmed parameter box sampled on a 17 × 17 grid and evaluated on the exact
//! surface, widened by the largest distance between neighbouring samples (the patch between
//! samples of a smooth surface lies within one grid cell of them); a direction in which the face
//! is unbounded gives an unbounded box (distance bound 0). The tree splits the boxes at the
//! median of their centres along the widest axis, down to leaves of 2 faces.

use crate::error::Result;
use crate::foot::FootPoint;
use crate::home_surface::HomeSurface;
use nalgebra::Vector3;

/// An axis-aligned box.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    /// The lower corner.
    pub lo: Vector3<f64>,
    /// The upper corner.
    pub hi: Vector3<f64>,
}

impl Aabb {
    fn empty() -> Self {
        Self {
            lo: Vector3::repeat(f64::INFINITY),
            hi: Vector3::repeat(f64::NEG_INFINITY),
        }
    }
    fn grow(&mut self, b: &Aabb) {
        self.lo = self.lo.inf(&b.lo);
        self.hi = self.hi.sup(&b.hi);
    }
    /// The distance from `q` to the box (0 inside).
    pub fn distance(&self, q: &Vector3<f64>) -> f64 {
        let mut s = 0.0;
        for k in 0..3 {
            let d = (self.lo[k] - q[k]).max(q[k] - self.hi[k]).max(0.0);
            if d.is_finite() {
                s += d * d;
            }
        }
        s.sqrt()
    }
    fn centre(&self, k: usize) -> f64 {
        let c = 0.5 * (self.lo[k] + self.hi[k]);
        if c.is_finite() {
            c
        } else {
            0.0
        }
    }
}

/// The box of a face (model frame).
pub fn face_box(face: &surfaces::Face) -> Aabb {
    let d = face.domain();
    let finite = |i: &surfaces::Interval| i.min.is_finite() && i.max.is_finite();
    if !finite(&d.u) || !finite(&d.v) {
        return Aabb {
            lo: Vector3::repeat(f64::NEG_INFINITY),
            hi: Vector3::repeat(f64::INFINITY),
        };
    }
    let n = 17;
    let mut pts = Vec::with_capacity(n * n);
    for i in 0..n {
        for j in 0..n {
            let u = d.u.min + d.u.length() * i as f64 / (n - 1) as f64;
            let v = d.v.min + d.v.length() * j as f64 / (n - 1) as f64;
            pts.push(face.point(u, v));
        }
    }
    let mut pad: f64 = 0.0;
    for i in 0..n {
        for j in 0..n {
            let p = pts[i * n + j];
            if i + 1 < n {
                pad = pad.max((pts[(i + 1) * n + j] - p).norm());
            }
            if j + 1 < n {
                pad = pad.max((pts[i * n + j + 1] - p).norm());
            }
        }
    }
    let mut b = Aabb::empty();
    for p in &pts {
        if p.iter().all(|x| x.is_finite()) {
            b.lo = b.lo.inf(p);
            b.hi = b.hi.sup(p);
        }
    }
    if !(b.lo.x <= b.hi.x) {
        return Aabb {
            lo: Vector3::repeat(f64::NEG_INFINITY),
            hi: Vector3::repeat(f64::INFINITY),
        };
    }
    let pad = Vector3::repeat(pad.max(1e-9 * (b.hi - b.lo).norm()));
    Aabb {
        lo: b.lo - pad,
        hi: b.hi + pad,
    }
}

#[derive(Debug, Clone)]
enum Node {
    Leaf(Aabb, Vec<usize>),
    Split(Aabb, Box<Node>, Box<Node>),
}

impl Node {
    fn aabb(&self) -> &Aabb {
        match self {
            Node::Leaf(b, _) | Node::Split(b, _, _) => b,
        }
    }
}

/// The hierarchy over a model's faces.
#[derive(Debug, Clone)]
pub struct FaceTree {
    root: Option<Node>,
    boxes: Vec<Aabb>,
}

fn build(ids: Vec<usize>, boxes: &[Aabb]) -> Node {
    let mut all = Aabb::empty();
    for &i in &ids {
        all.grow(&boxes[i]);
    }
    if ids.len() <= 2 {
        return Node::Leaf(all, ids);
    }
    let spread = |k: usize| {
        let c: Vec<f64> = ids.iter().map(|&i| boxes[i].centre(k)).collect();
        c.iter().copied().fold(f64::NEG_INFINITY, f64::max)
            - c.iter().copied().fold(f64::INFINITY, f64::min)
    };
    let k = (0..3)
        .max_by(|&a, &b| spread(a).total_cmp(&spread(b)))
        .unwrap_or(0);
    let mut ids = ids;
    ids.sort_by(|&a, &b| boxes[a].centre(k).total_cmp(&boxes[b].centre(k)));
    let right = ids.split_off(ids.len() / 2);
    Node::Split(
        all,
        Box::new(build(ids, boxes)),
        Box::new(build(right, boxes)),
    )
}

impl FaceTree {
    /// The hierarchy of `faces`.
    pub fn new(faces: &[HomeSurface]) -> Self {
        let boxes: Vec<Aabb> = faces.iter().map(|f| face_box(f.face())).collect();
        let root = (!boxes.is_empty()).then(|| build((0..boxes.len()).collect(), &boxes));
        Self { root, boxes }
    }

    /// The faces' boxes.
    pub fn boxes(&self) -> &[Aabb] {
        &self.boxes
    }

    /// The nearest face to `q` and the foot point on it, with the number of faces whose foot
    /// point was computed (the rest were pruned by their boxes). `None` for a model without
    /// faces.
    pub fn nearest(
        &self,
        faces: &[HomeSurface],
        q: &Vector3<f64>,
    ) -> Result<Option<(usize, FootPoint, usize)>> {
        self.nearest_hinted(faces, q, None)
    }

    /// [`Self::nearest`], evaluating face `hint` first (the face of the point at the previous
    /// pose, say): its distance then prunes every face whose box is farther, so a point that
    /// stays near its face costs about one foot point. The answer does not depend on the hint.
    pub fn nearest_hinted(
        &self,
        faces: &[HomeSurface],
        q: &Vector3<f64>,
        hint: Option<usize>,
    ) -> Result<Option<(usize, FootPoint, usize)>> {
        let Some(root) = &self.root else {
            return Ok(None);
        };
        let mut best: Option<(usize, FootPoint)> = None;
        let mut best_d = f64::INFINITY;
        let mut evaluated = 0;
        let hint = hint.filter(|&h| h < faces.len() && h < self.boxes.len());
        if let Some(h) = hint {
            let f = faces[h].foot_point(q, None)?;
            evaluated += 1;
            best_d = f.signed_distance.abs();
            best = Some((h, f));
        }
        let mut stack: Vec<&Node> = vec![root];
        while let Some(node) = stack.pop() {
            if node.aabb().distance(q) > best_d {
                continue;
            }
            match node {
                Node::Leaf(_, ids) => {
                    for &i in ids {
                        if Some(i) == hint || self.boxes[i].distance(q) > best_d {
                            continue;
                        }
                        let f = faces[i].foot_point(q, None)?;
                        evaluated += 1;
                        if f.signed_distance.abs() < best_d {
                            best_d = f.signed_distance.abs();
                            best = Some((i, f));
                        }
                    }
                }
                Node::Split(_, a, b) => {
                    // The nearer child last, so it is searched first.
                    let (da, db) = (a.aabb().distance(q), b.aabb().distance(q));
                    if da < db {
                        stack.push(b);
                        stack.push(a);
                    } else {
                        stack.push(a);
                        stack.push(b);
                    }
                }
            }
        }
        Ok(best.map(|(i, f)| (i, f, evaluated)))
    }
}
