//! Writing the model JSON format: each face as the same document structs the reader reads
//! ([`super::document`]), serialized.

use super::boundary;
use super::document::*;
use crate::any::AnySurface;
use crate::face::{Face, Model};
use crate::nurbs::NurbsCurve;
use nalgebra::Vector3;

fn v3(x: &Vector3<f64>) -> V3 {
    [x.x, x.y, x.z]
}

fn curve(c: &NurbsCurve, planar: fn(&Vector3<f64>) -> [f64; 2]) -> CurveDoc {
    CurveDoc {
        degree: c.degree(),
        knots: c.knots().to_vec(),
        control_points: c.control_points().iter().map(planar).collect(),
        weights: Some(c.weights().to_vec()),
    }
}

/// The surface object of a face.
fn surface(face: &Face) -> SurfaceDoc {
    let g = face.placement();
    let r = g.rotation().matrix();
    let (o, x, z) = (
        v3(g.translation()),
        v3(&r.column(0).into_owned()),
        v3(&r.column(2).into_owned()),
    );
    let x_axis = Some(x);
    match face.surface() {
        AnySurface::Plane(_) => SurfaceDoc::Plane(PlaneDoc {
            kind: PlaneDoc::TYPE.into(),
            origin: o,
            normal: z,
            x_axis,
        }),
        AnySurface::Sphere(s) => SurfaceDoc::Sphere(SphereDoc {
            kind: SphereDoc::TYPE.into(),
            center: o,
            radius: s.radius(),
            axis: Some(z),
            x_axis,
        }),
        AnySurface::Cylinder(s) => SurfaceDoc::Cylinder(CylinderDoc {
            kind: CylinderDoc::TYPE.into(),
            origin: o,
            axis: z,
            radius: s.radius(),
            x_axis,
        }),
        AnySurface::Cone(s) => SurfaceDoc::Cone(ConeDoc {
            kind: ConeDoc::TYPE.into(),
            apex: o,
            axis: z,
            half_angle_deg: s.half_angle().to_degrees(),
            x_axis,
        }),
        AnySurface::Torus(s) => SurfaceDoc::Torus(TorusDoc {
            kind: TorusDoc::TYPE.into(),
            center: o,
            axis: z,
            major_radius: s.major_radius(),
            minor_radius: s.minor_radius(),
            x_axis,
        }),
        AnySurface::Paraboloid(s) => SurfaceDoc::Paraboloid(ParaboloidDoc {
            kind: ParaboloidDoc::TYPE.into(),
            vertex: o,
            axis: z,
            p: s.p(),
            x_axis,
        }),
        AnySurface::Asphere(s) => SurfaceDoc::Asphere(AsphereDoc {
            kind: AsphereDoc::TYPE.into(),
            vertex: o,
            axis: z,
            radius: s.vertex_radius(),
            conic: Some(s.conic()),
            coefficients: Some(s.coefficients().to_vec()),
            semi_aperture: s.semi_aperture(),
            x_axis,
        }),
        AnySurface::Helicoid(s) => SurfaceDoc::Helicoid(HelicoidDoc {
            kind: HelicoidDoc::TYPE.into(),
            origin: o,
            axis: z,
            pitch: s.pitch(),
            x_axis,
        }),
        AnySurface::Extrusion(s) => SurfaceDoc::Extrusion(ExtrusionDoc {
            kind: ExtrusionDoc::TYPE.into(),
            origin: o,
            direction: z,
            x_axis,
            curve: curve(s.curve(), |p| [p.x, p.y]),
        }),
        AnySurface::Revolution(s) => SurfaceDoc::Revolution(RevolutionDoc {
            kind: RevolutionDoc::TYPE.into(),
            origin: o,
            axis: z,
            x_axis,
            profile: curve(s.profile(), |p| [p.x, p.z]),
        }),
        AnySurface::Custom(s) => SurfaceDoc::Custom(CustomDoc {
            kind: "custom",
            name: s.name().to_string(),
        }),
        AnySurface::Nurbs(s) => {
            let (du, dv) = s.degrees();
            // Control points are written in the model frame (a rigid motion of the control
            // points moves a NURBS surface exactly).
            SurfaceDoc::Nurbs(NurbsDoc {
                kind: NurbsDoc::TYPE.into(),
                degree_u: du,
                degree_v: dv,
                knots_u: s.knots_u().to_vec(),
                knots_v: s.knots_v().to_vec(),
                control_points: s
                    .control_grid()
                    .iter()
                    .map(|r| r.iter().map(|p| v3(&g.act_point(p))).collect())
                    .collect(),
                weights: s.is_rational().then(|| s.weight_grid()),
            })
        }
    }
}

/// The document of one face.
fn face(face: &Face) -> FaceDoc<SurfaceDoc> {
    FaceDoc {
        id: face.id().to_string(),
        role: Some(face.role()),
        tolerance: face.tolerance(),
        allowance: face.allowance(),
        reversed: face.is_reversed().then_some(true),
        trim: face.trim().map(|(u, v)| TrimDoc {
            u: [u.min, u.max],
            v: [v.min, v.max],
        }),
        boundary: face.boundary().map(boundary::write),
        surface: surface(face),
    }
}

/// The document of a model.
pub(super) fn model(m: &Model) -> ModelDoc<SurfaceDoc> {
    ModelDoc {
        name: Some(m.name().to_string()),
        units: Some(m.units().to_string()),
        faces: m.faces().iter().map(face).collect(),
        gdt: None,
    }
}
