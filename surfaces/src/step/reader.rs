//! The reader of a B-rep's instances: typed access to their parameters (references, numbers,
//! points in millimetres, unit directions, placements) with errors that name the instance.

use super::error::ImportError;
use super::part21::{Exchange, Instance, Value};
use lie::{SE3, SO3};
use nalgebra::{Matrix3, Vector3};

pub(crate) struct Reader<'x> {
    pub(crate) x: &'x Exchange,
    pub(crate) scale: f64,
    pub(crate) angle: f64,
    pub(crate) face: Option<u64>,
    /// Where the representation being read is placed in the file's root frame (a component
    /// of an assembly, a mapped item); points and directions are given in the root frame.
    pub(crate) frame: SE3<f64>,
    /// Whether the face being read is used reversed (an ORIENTED_CLOSED_SHELL or ORIENTED_FACE
    /// with orientation .F.): its outward normal is the other side.
    pub(crate) flip: bool,
    /// How far, mm, the file's geometry may stray from its topology (its stated uncertainty,
    /// bounded: [`super::units::tolerance`]): edges that end this close at a shared vertex close
    /// their loop, and an edge this close to the face's surface lies on it.
    pub(crate) tolerance: f64,
}

pub(crate) type R<T> = Result<T, ImportError>;

impl<'x> Reader<'x> {
    pub(crate) fn err(&self, n: Option<u64>, message: impl Into<String>) -> ImportError {
        ImportError {
            instance: n.and_then(|n| self.x.instances.get(&n).map(|i| (n, i.type_name(), i.line))),
            face: self.face,
            message: message.into(),
        }
    }
    pub(crate) fn get(&self, n: u64) -> R<&'x Instance> {
        self.x
            .instances
            .get(&n)
            .ok_or_else(|| self.err(None, format!("#{n} is referenced but not defined")))
    }
    /// The parameters of instance `n`, which must be one of `names`.
    pub(crate) fn params(&self, n: u64, names: &[&str]) -> R<(&'x str, &'x [Value])> {
        let i = self.get(n)?;
        for e in &i.parts {
            if names.contains(&e.name.as_str()) {
                return Ok((e.name.as_str(), &e.params));
            }
        }
        Err(self.err(Some(n), format!("expected {}", names.join(" or "))))
    }
    pub(crate) fn param<'p>(&self, n: u64, p: &'p [Value], k: usize) -> R<&'p Value> {
        p.get(k)
            .ok_or_else(|| self.err(Some(n), format!("parameter {} is missing", k + 1)))
    }
    pub(crate) fn reference(&self, n: u64, p: &[Value], k: usize) -> R<u64> {
        self.param(n, p, k)?.as_ref_id().ok_or_else(|| {
            self.err(
                Some(n),
                format!("parameter {} must be a reference #…", k + 1),
            )
        })
    }
    pub(crate) fn number(&self, n: u64, p: &[Value], k: usize) -> R<f64> {
        let v = match self.param(n, p, k)? {
            Value::Typed(_, v) => v.as_ref(),
            v => v,
        };
        v.as_f64()
            .filter(|x| x.is_finite())
            .ok_or_else(|| self.err(Some(n), format!("parameter {} must be a number", k + 1)))
    }
    pub(crate) fn boolean(&self, n: u64, p: &[Value], k: usize) -> R<bool> {
        match self.param(n, p, k)? {
            Value::Enum(e) if e == "T" => Ok(true),
            Value::Enum(e) if e == "F" => Ok(false),
            _ => Err(self.err(Some(n), format!("parameter {} must be .T. or .F.", k + 1))),
        }
    }
    pub(crate) fn list<'p>(&self, n: u64, p: &'p [Value], k: usize) -> R<&'p [Value]> {
        self.param(n, p, k)?
            .as_list()
            .ok_or_else(|| self.err(Some(n), format!("parameter {} must be a list (…)", k + 1)))
    }
    /// A CARTESIAN_POINT's coordinates as written (a 2-D point with z = 0): no unit, no frame.
    pub(crate) fn coordinates(&self, n: u64) -> R<Vector3<f64>> {
        let (_, p) = self.params(n, &["CARTESIAN_POINT"])?;
        let c = self.list(n, p, 1)?;
        let xs: Vec<f64> = c.iter().filter_map(Value::as_f64).collect();
        if xs.len() != c.len() || !(2..=3).contains(&xs.len()) || !xs.iter().all(|x| x.is_finite())
        {
            return Err(self.err(Some(n), "the coordinates must be 2 or 3 finite numbers"));
        }
        Ok(Vector3::new(
            xs[0],
            xs[1],
            xs.get(2).copied().unwrap_or(0.0),
        ))
    }
    /// A CARTESIAN_POINT in millimetres, in the root frame.
    pub(crate) fn point(&self, n: u64) -> R<Vector3<f64>> {
        Ok(self.frame.act_point(&self.local_point(n)?))
    }
    /// A CARTESIAN_POINT in millimetres, in its representation's own frame.
    fn local_point(&self, n: u64) -> R<Vector3<f64>> {
        let p = self.coordinates(n)? * self.scale;
        if let Some(x) = p.iter().find(|x| x.abs() > crate::limits::MAX_SIZE) {
            return Err(self.err(
                Some(n),
                format!(
                    "the coordinate {} mm is beyond the supported ±{:e} mm: the file is corrupt or in other units",
                    crate::limits::short(*x),
                    crate::limits::MAX_SIZE
                ),
            ));
        }
        Ok(p)
    }
    /// A DIRECTION, normalized, in the root frame.
    pub(crate) fn direction(&self, n: u64) -> R<Vector3<f64>> {
        Ok(self.frame.act_vector(&self.ratios(n)?))
    }
    /// A DIRECTION as written, normalized (a 2-D direction with z = 0): no frame.
    pub(crate) fn ratios(&self, n: u64) -> R<Vector3<f64>> {
        let (_, p) = self.params(n, &["DIRECTION"])?;
        let c = self.list(n, p, 1)?;
        let xs: Vec<f64> = c.iter().filter_map(Value::as_f64).collect();
        if xs.len() != c.len() || !(2..=3).contains(&xs.len()) {
            return Err(self.err(Some(n), "the direction ratios must be 2 or 3 numbers"));
        }
        let d = Vector3::new(xs[0], xs[1], xs.get(2).copied().unwrap_or(0.0));
        let l = d.norm();
        if !(l.is_finite() && l > 1e-300) {
            return Err(self.err(Some(n), "a zero-length (or non-finite) direction"));
        }
        Ok(d / l)
    }
    /// An AXIS2_PLACEMENT_3D as a rigid motion local → model (x = ref_direction made
    /// orthogonal to the axis z), in the root frame.
    pub(crate) fn placement(&self, n: u64) -> R<SE3<f64>> {
        Ok(self.frame * self.local_placement(n)?)
    }
    /// An AXIS2_PLACEMENT_3D in its representation's own frame.
    pub(crate) fn local_placement(&self, n: u64) -> R<SE3<f64>> {
        let (_, p) = self.params(n, &["AXIS2_PLACEMENT_3D"])?;
        let o = self.local_point(self.reference(n, p, 1)?)?;
        let z = match self.param(n, p, 2)? {
            Value::Unset => Vector3::z(),
            _ => self.ratios(self.reference(n, p, 2)?)?,
        };
        let x0 = match p.get(3) {
            Some(Value::Ref(r)) => self.ratios(*r)?,
            _ => {
                if z.x.abs() < 0.9 {
                    Vector3::x()
                } else {
                    Vector3::y()
                }
            }
        };
        let x = x0 - z * x0.dot(&z);
        if x.norm() < 1e-9 {
            return Err(self.err(Some(n), "the reference direction is parallel to the axis"));
        }
        let x = x.normalize();
        let y = z.cross(&x);
        let m = Matrix3::from_columns(&[x, y, z]);
        Ok(SE3::from_parts(SO3::from_matrix_unchecked(m), o))
    }
    pub(crate) fn length(&self, n: u64, p: &[Value], k: usize) -> R<f64> {
        Ok(self.number(n, p, k)? * self.scale)
    }
}
