//! The geometry of a B-rep's faces and edges: the curves of edges ([`curves`]), the surfaces
//! of faces ([`surfaces`], with sweeps and offsets), the pcurves of edges on a face's surface
//! and the map of the file's (u, v) to this crate's ([`pcurve`], [`placed`]), the parameters
//! of a point of a surface ([`parameters`]).

pub(crate) mod curves;
pub(crate) mod parameters;
pub(crate) mod pcurve;
pub(crate) mod placed;
pub(crate) mod surfaces;
pub(crate) mod sweeps;
