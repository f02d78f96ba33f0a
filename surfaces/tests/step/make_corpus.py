#!/usr/bin/env python3
"""The STEP test corpus and its reference distances, by OpenCASCADE (pip install cadquery-ocp).

    python3 surfaces/tests/step/make_corpus.py           # every part
    python3 surfaces/tests/step/make_corpus.py --plate   # the probe-plan plate alone

Writes, beside this script, for each part NAME: NAME.step (AP214, millimetres unless noted) and
NAME.ref.json: for 600 random points (around the part, beyond its edges, inside its holes) the
exact distance to the whole shape (BRepExtrema_DistShapeShape) and to every face, the faces in
the order of the shell (the order in which the file lists them), with each face's surface type
and area (BRepGProp, adaptive to 1e-12). The tests read only the committed outputs.
"""
import json
import os
import random

from OCP.BRepAlgoAPI import BRepAlgoAPI_Cut
from OCP.BRepAdaptor import BRepAdaptor_Curve, BRepAdaptor_Surface
from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeVertex
from OCP.BRepExtrema import BRepExtrema_DistShapeShape
from OCP.BRepFilletAPI import BRepFilletAPI_MakeChamfer, BRepFilletAPI_MakeFillet
from OCP.BRepGProp import BRepGProp
from OCP.BRepAlgoAPI import BRepAlgoAPI_Fuse
from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeFace
from OCP.BRepPrimAPI import BRepPrimAPI_MakeBox, BRepPrimAPI_MakeCone, BRepPrimAPI_MakeCylinder, BRepPrimAPI_MakePrism, BRepPrimAPI_MakeSphere, BRepPrimAPI_MakeTorus
from OCP.Geom import Geom_BSplineSurface
from OCP.OCP.collections import Array1_double, Array1_int, Array2_gp_Pnt
from OCP.GeomAbs import GeomAbs_OffsetSurface, GeomAbs_SurfaceOfExtrusion, GeomAbs_SurfaceOfRevolution
from OCP.gp import gp_Vec
from OCP.GeomAbs import GeomAbs_Cone, GeomAbs_Cylinder, GeomAbs_Plane, GeomAbs_Sphere, GeomAbs_Torus, GeomAbs_BSplineSurface
from OCP.GProp import GProp_GProps
from OCP.IFSelect import IFSelect_RetDone
from OCP.Interface import Interface_Static
from OCP.STEPControl import STEPControl_AsIs, STEPControl_Reader, STEPControl_Writer
from OCP.TopAbs import TopAbs_EDGE, TopAbs_FACE
from OCP.TopExp import TopExp_Explorer
from OCP.TopoDS import TopoDS
from OCP.gp import gp_Ax2, gp_Dir, gp_Pnt

HERE = os.path.dirname(os.path.abspath(__file__))
TYPES = {GeomAbs_Plane: "PLANE", GeomAbs_Cylinder: "CYLINDRICAL_SURFACE", GeomAbs_Cone: "CONICAL_SURFACE",
         GeomAbs_Sphere: "SPHERICAL_SURFACE", GeomAbs_Torus: "TOROIDAL_SURFACE", GeomAbs_BSplineSurface: "B_SPLINE_SURFACE_WITH_KNOTS", GeomAbs_SurfaceOfExtrusion: "SURFACE_OF_LINEAR_EXTRUSION",
         GeomAbs_SurfaceOfRevolution: "SURFACE_OF_REVOLUTION", GeomAbs_OffsetSurface: "OFFSET_SURFACE"}


def block_with_bore():
    """60 × 40 × 20 block, a through bore ⌀12 and a counterbore ⌀20 × 5 deep."""
    box = BRepPrimAPI_MakeBox(60.0, 40.0, 20.0).Shape()
    bore = BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(30, 20, -1), gp_Dir(0, 0, 1)), 6.0, 22.0).Shape()
    cb = BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(30, 20, 15), gp_Dir(0, 0, 1)), 10.0, 6.0).Shape()
    return BRepAlgoAPI_Cut(BRepAlgoAPI_Cut(box, bore).Shape(), cb).Shape()


def block_with_blends():
    """The same block with its four vertical edges filleted (r 5: cylinders), one top edge
    chamfered (2 mm: a plane) — and the bore's top edge chamfered (a cone)."""
    box = BRepPrimAPI_MakeBox(60.0, 40.0, 20.0).Shape()
    bore = BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(30, 20, -1), gp_Dir(0, 0, 1)), 6.0, 22.0).Shape()
    shape = BRepAlgoAPI_Cut(box, bore).Shape()
    fil = BRepFilletAPI_MakeFillet(shape)
    ex = TopExp_Explorer(shape, TopAbs_EDGE)
    bore_top = None
    while ex.More():
        e = TopoDS.Edge(ex.Current())
        c = BRepAdaptor_Curve(e)
        a, b = c.FirstParameter(), c.LastParameter()
        p, q = c.Value(a), c.Value(b)
        vertical = abs(p.X() - q.X()) < 1e-9 and abs(p.Y() - q.Y()) < 1e-9 and abs(p.Z() - q.Z()) > 1
        on_corner = (abs(p.X()) < 1e-9 or abs(p.X() - 60) < 1e-9) and (abs(p.Y()) < 1e-9 or abs(p.Y() - 40) < 1e-9)
        if vertical and on_corner:
            fil.Add(5.0, e)
        if abs(p.Z() - 20) < 1e-9 and abs(q.Z() - 20) < 1e-9 and abs(((p.X() - 30) ** 2 + (p.Y() - 20) ** 2) ** 0.5 - 6) < 1e-6:
            bore_top = e
        ex.Next()
    shape = fil.Shape()
    # Chamfer the bore's top circle (a cone), found again on the filleted shape.
    ch = BRepFilletAPI_MakeChamfer(shape)
    ex = TopExp_Explorer(shape, TopAbs_EDGE)
    while ex.More():
        e = TopoDS.Edge(ex.Current())
        c = BRepAdaptor_Curve(e)
        a, b = c.FirstParameter(), c.LastParameter()
        m = c.Value(0.5 * (a + b))
        if abs(m.Z() - 20) < 1e-9 and abs(((m.X() - 30) ** 2 + (m.Y() - 20) ** 2) ** 0.5 - 6) < 1e-6:
            ch.Add(1.5, e)
        ex.Next()
    return ch.Shape()


def shaft():
    """A turned shaft along z: ⌀30 × 40, a cone to ⌀20 over 15, ⌀20 × 25, a ball end of
    radius 10, and a groove (a torus of tube radius 2) in the ⌀30 part."""
    ax = gp_Ax2(gp_Pnt(0, 0, 0), gp_Dir(0, 0, 1))
    a = BRepPrimAPI_MakeCylinder(ax, 15.0, 40.0).Shape()
    b = BRepPrimAPI_MakeCone(gp_Ax2(gp_Pnt(0, 0, 40), gp_Dir(0, 0, 1)), 15.0, 10.0, 15.0).Shape()
    c = BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(0, 0, 55), gp_Dir(0, 0, 1)), 10.0, 25.0).Shape()
    d = BRepPrimAPI_MakeSphere(gp_Pnt(0, 0, 80), 10.0).Shape()
    s = BRepAlgoAPI_Fuse(BRepAlgoAPI_Fuse(BRepAlgoAPI_Fuse(a, b).Shape(), c).Shape(), d).Shape()
    groove = BRepPrimAPI_MakeTorus(gp_Ax2(gp_Pnt(0, 0, 20), gp_Dir(0, 0, 1)), 15.0, 2.0).Shape()
    return BRepAlgoAPI_Cut(s, groove).Shape()


def flange():
    """A flange: a disc ⌀100 × 12 with a ⌀40 bore and six ⌀10 bolt holes on a ⌀75 circle."""
    import math
    ax = gp_Ax2(gp_Pnt(0, 0, 0), gp_Dir(0, 0, 1))
    s = BRepPrimAPI_MakeCylinder(ax, 50.0, 12.0).Shape()
    s = BRepAlgoAPI_Cut(s, BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(0, 0, -1), gp_Dir(0, 0, 1)), 20.0, 14.0).Shape()).Shape()
    for k in range(6):
        t = k * math.pi / 3
        h = BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(37.5 * math.cos(t), 37.5 * math.sin(t), -1), gp_Dir(0, 0, 1)), 5.0, 14.0).Shape()
        s = BRepAlgoAPI_Cut(s, h).Shape()
    return s


def bezier_knots(degree):
    """The knots 0, 1 and their multiplicities degree + 1 of a Bézier span, as OCCT arrays."""
    k = Array1_double(1, 2)
    k.SetValue(1, 0.0)
    k.SetValue(2, 1.0)
    m = Array1_int(1, 2)
    m.SetValue(1, degree + 1)
    m.SetValue(2, degree + 1)
    return k, m


def freeform():
    """A bicubic B-spline top over 60 × 40 (a wavy surface, 4 × 4 control points), swept down
    by 15: its sides are extrusions of its boundary curves, its bottom a copy of the top."""
    import math
    pts = Array2_gp_Pnt(1, 4, 1, 4)
    for i in range(4):
        for j in range(4):
            pts.SetValue(i + 1, j + 1, gp_Pnt(20.0 * i, 40.0 / 3 * j, 20 + 3 * math.sin(i + 0.7 * j)))
    uk, um = bezier_knots(3)
    surf = Geom_BSplineSurface(pts, uk, uk, um, um, 3, 3)
    face = BRepBuilderAPI_MakeFace(surf, 1e-9).Face()
    return BRepPrimAPI_MakePrism(face, gp_Vec(0, 0, -15)).Shape()


def freeform_holed():
    """The freeform part with a ⌀10 hole drilled through at (30, 20) and the corner beyond
    x = 45, y = 28 cut away: its B-spline top and bottom are trimmed inside their parameter box
    (outer loops through the box, holes), bounded by B-spline intersection edges."""
    s = freeform()
    hole = BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(30, 20, -30), gp_Dir(0, 0, 1)), 5.0, 80.0).Shape()
    s = BRepAlgoAPI_Cut(s, hole).Shape()
    corner = BRepPrimAPI_MakeBox(gp_Pnt(45, 28, -30), 30.0, 30.0, 80.0).Shape()
    return BRepAlgoAPI_Cut(s, corner).Shape()


def inclined_hole():
    """A 60 × 40 × 20 block with a ⌀10 hole drilled at 30° from the vertical through it: the
    hole meets the top and bottom faces in ellipses."""
    import math
    box = BRepPrimAPI_MakeBox(60.0, 40.0, 20.0).Shape()
    d = gp_Dir(math.sin(math.radians(30)), 0, math.cos(math.radians(30)))
    hole = BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(30 - 20 * math.tan(math.radians(30)), 20, -10), d), 5.0, 60.0).Shape()
    return BRepAlgoAPI_Cut(box, hole).Shape()


def knob():
    """A knob turned from a B-spline profile (degree 4, radius 12 at z = 0 to 11 at z = 30,
    bulging to 17 and waisted to 8): its side is a surface of revolution, with a ⌀6 cross hole
    along y at z = 12 whose edges on the side are B-spline intersection curves."""
    from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeEdge, BRepBuilderAPI_MakeWire
    from OCP.BRepPrimAPI import BRepPrimAPI_MakeRevol
    from OCP.Geom import Geom_BSplineCurve
    from OCP.OCP.collections import Array1_gp_Pnt
    from OCP.gp import gp_Ax1
    pts = [(12, 0, 0), (17, 0, 8), (8, 0, 16), (13, 0, 24), (11, 0, 30)]
    arr = Array1_gp_Pnt(1, len(pts))
    for i, p in enumerate(pts):
        arr.SetValue(i + 1, gp_Pnt(*p))
    k, m = bezier_knots(4)
    profile = BRepBuilderAPI_MakeEdge(Geom_BSplineCurve(arr, k, m, 4)).Edge()
    edge = lambda a, b: BRepBuilderAPI_MakeEdge(gp_Pnt(*a), gp_Pnt(*b)).Edge()
    w = BRepBuilderAPI_MakeWire(edge((0, 0, 0), (12, 0, 0)), profile, edge((11, 0, 30), (0, 0, 30)), edge((0, 0, 30), (0, 0, 0))).Wire()
    s = BRepPrimAPI_MakeRevol(BRepBuilderAPI_MakeFace(w).Face(), gp_Ax1(gp_Pnt(0, 0, 0), gp_Dir(0, 0, 1))).Shape()
    hole = BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(0, -30, 12), gp_Dir(0, 1, 0)), 3.0, 60.0).Shape()
    return BRepAlgoAPI_Cut(s, hole).Shape()


def offsets():
    """An open shell of five separate faces on offset surfaces (OFFSET_SURFACE in the file): a
    plane moved by 2.5, a cylinder R 8 moved by -1.5, a sphere R 8 by 2, a cone (25°, R 6) by
    1.5, a torus (12, 3) by -1, each trimmed to a parameter rectangle."""
    import math
    from OCP.BRep import BRep_Builder
    from OCP.Geom import Geom_ConicalSurface, Geom_CylindricalSurface, Geom_OffsetSurface, Geom_Plane, Geom_SphericalSurface, Geom_ToroidalSurface
    from OCP.TopoDS import TopoDS_Shell
    from OCP.gp import gp_Ax3
    ax = lambda x, y: gp_Ax3(gp_Pnt(x, y, 0), gp_Dir(0, 0, 1), gp_Dir(1, 0, 0))
    surfaces = [
        (Geom_OffsetSurface(Geom_Plane(ax(0, 0)), 2.5), (0, 20, 0, 10)),
        (Geom_OffsetSurface(Geom_CylindricalSurface(ax(40, 0), 8.0), -1.5), (0, 4, 0, 15)),
        (Geom_OffsetSurface(Geom_SphericalSurface(ax(0, 40), 8.0), 2.0), (0, 3, -0.5, 1.0)),
        (Geom_OffsetSurface(Geom_ConicalSurface(ax(40, 40), math.radians(25), 6.0), 1.5), (0, 4, 0, 12)),
        (Geom_OffsetSurface(Geom_ToroidalSurface(ax(20, 80), 12.0, 3.0), -1.0), (0, 4, -2, 2)),
    ]
    b = BRep_Builder()
    shell = TopoDS_Shell()
    b.MakeShell(shell)
    for s, (u0, u1, v0, v1) in surfaces:
        b.Add(shell, BRepBuilderAPI_MakeFace(s, u0, u1, v0, v1, 1e-9).Face())
    return shell


def write(shape, path, unit="MM", schema="AP214IS"):
    Interface_Static.SetCVal_s("write.step.schema", schema)
    Interface_Static.SetCVal_s("write.step.unit", unit)
    w = STEPControl_Writer()
    w.Transfer(shape, STEPControl_AsIs)
    assert w.Write(path) == IFSelect_RetDone


def read(path):
    r = STEPControl_Reader()
    assert r.ReadFile(path) == IFSelect_RetDone
    r.TransferRoots()
    return r.OneShape()


def faces(shape):
    out = []
    ex = TopExp_Explorer(shape, TopAbs_FACE)
    while ex.More():
        out.append(TopoDS.Face(ex.Current()))
        ex.Next()
    return out


def distance(a, b):
    d = BRepExtrema_DistShapeShape(a, b)
    d.Perform()
    assert d.IsDone()
    return d.Value()


def reference(name, shape, scale=1.0, box=((-15, 75), (-15, 55), (-12, 32)), hole=(30, 20)):
    """Reads the written file back (the reference is of what the file holds) and samples."""
    path = os.path.join(HERE, f"{name}.step")
    s = read(path)
    fs = faces(s)
    info = []
    for f in fs:
        g = GProp_GProps()
        # The adaptive integration to 1e-12 (the default one is off by 2e-7 on the knob's side).
        BRepGProp.SurfaceProperties_s(f, g, 1e-12)
        info.append({"type": TYPES.get(BRepAdaptor_Surface(f).GetType(), "OTHER"), "area": g.Mass() * scale * scale})
    rng = random.Random(7)
    pts = []
    for k in range(600):
        if k % 3 == 0:  # near the bore's axis, inside the hole, above and below
            p = (hole[0] + rng.uniform(-8, 8), hole[1] + rng.uniform(-8, 8), rng.uniform(*box[2]))
        else:
            p = tuple(rng.uniform(*r) for r in box)
        pts.append(p)
    rows = []
    for p in pts:
        q = [c / scale for c in p]  # in the file's unit
        v = BRepBuilderAPI_MakeVertex(gp_Pnt(*q)).Vertex()
        rows.append({"point": list(p), "shape": distance(v, s) * scale, "faces": [distance(v, f) * scale for f in fs]})
    with open(os.path.join(HERE, f"{name}.ref.json"), "w") as f:
        json.dump({"part": name, "faces": info, "points": rows}, f)


PLATE = {
    "size": (120.0, 80.0, 15.0),
    "pocket": ((15.0, 55.0), (15.0, 45.0), 6.0),  # x, y ranges and depth, from the top
    "holes": [(70.0, 12.0), (70.0, 68.0), (108.0, 12.0), (108.0, 68.0)],  # through, radius 4
    "hole_radius": 4.0,
    "boss": ((92.0, 40.0), 10.0, 10.0),  # centre, radius, height above the top
    "bore": (4.0, 8.0),  # the boss's blind bore: radius and depth from the boss's top
}


def plate():
    """The probe-plan part of issue 29: a 120 × 80 × 15 plate with a 40 × 30 × 6 pocket, four
    ⌀8 through holes and a ⌀20 × 10 boss with a ⌀8 × 8 blind bore; its top face carries the
    pocket's opening, the holes and the boss's footprint (the numbers are in PLATE, and the
    machine test's point-in-solid classifier repeats them)."""
    sx, sy, sz = PLATE["size"]
    s = BRepPrimAPI_MakeBox(sx, sy, sz).Shape()
    (x0, x1), (y0, y1), depth = PLATE["pocket"]
    s = BRepAlgoAPI_Cut(s, BRepPrimAPI_MakeBox(gp_Pnt(x0, y0, sz - depth), gp_Pnt(x1, y1, sz + 1)).Shape()).Shape()
    for (x, y) in PLATE["holes"]:
        s = BRepAlgoAPI_Cut(s, BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(x, y, -1), gp_Dir(0, 0, 1)), PLATE["hole_radius"], sz + 2).Shape()).Shape()
    (bx, by), br, bh = PLATE["boss"]
    s = BRepAlgoAPI_Fuse(s, BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(bx, by, sz), gp_Dir(0, 0, 1)), br, bh).Shape()).Shape()
    rr, rd = PLATE["bore"]
    s = BRepAlgoAPI_Cut(s, BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(bx, by, sz + bh - rd), gp_Dir(0, 0, 1)), rr, rd + 1).Shape()).Shape()
    return s


def perforated_plate(n=22):
    """A 230 × 230 × 5 plate with n × n through holes ⌀4 (n² + 6 faces): the import-time
    benchmark part (not committed; `python3 make_corpus.py --large OUT.step`)."""
    from OCP.BRep import BRep_Builder
    from OCP.TopoDS import TopoDS_Compound
    s = BRepPrimAPI_MakeBox(230.0, 230.0, 5.0).Shape()
    holes = TopoDS_Compound()
    b = BRep_Builder()
    b.MakeCompound(holes)
    for i in range(n):
        for j in range(n):
            b.Add(holes, BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(10 + 10 * i, 10 + 10 * j, -1), gp_Dir(0, 0, 1)), 2.0, 7.0).Shape())
    return BRepAlgoAPI_Cut(s, holes).Shape()


if __name__ == "__main__":
    import sys
    if len(sys.argv) == 3 and sys.argv[1] == "--large":
        write(perforated_plate(), sys.argv[2])
        sys.exit(0)
    if len(sys.argv) == 2 and sys.argv[1] == "--plate":
        # The probe-plan part alone (the other files keep their bytes).
        write(plate(), os.path.join(HERE, "plate.step"))
        reference("plate", None, box=((-10, 130), (-10, 90), (-5, 30)), hole=(92, 40))
        sys.exit(0)
    a = block_with_bore()
    write(a, os.path.join(HERE, "block-bore.step"))
    reference("block-bore", a)
    b = block_with_blends()
    write(b, os.path.join(HERE, "block-blends.step"))
    reference("block-blends", b)
    write(a, os.path.join(HERE, "block-bore-inch.step"), unit="INCH")
    # OCCT converts the file's inches to its session unit (mm) when it reads: no scaling here.
    reference("block-bore-inch", a)
    write(shaft(), os.path.join(HERE, "shaft.step"))
    reference("shaft", None, box=((-25, 25), (-25, 25), (-10, 100)), hole=(0, 0))
    write(flange(), os.path.join(HERE, "flange.step"))
    reference("flange", None, box=((-60, 60), (-60, 60), (-8, 20)), hole=(37.5, 0))
    write(freeform(), os.path.join(HERE, "freeform.step"))
    reference("freeform", None, box=((-10, 70), (-10, 50), (-5, 35)), hole=(30, 20))
    write(inclined_hole(), os.path.join(HERE, "inclined-hole.step"))
    reference("inclined-hole", None, hole=(30, 20))
    write(a, os.path.join(HERE, "block-bore-ap242.step"), schema="AP242DIS")
    reference("block-bore-ap242", a)
    write(freeform_holed(), os.path.join(HERE, "freeform-holed.step"))
    reference("freeform-holed", None, box=((-10, 70), (-10, 50), (-5, 35)), hole=(30, 20))
    write(knob(), os.path.join(HERE, "knob.step"))
    reference("knob", None, box=((-22, 22), (-22, 22), (-6, 36)), hole=(0, 0))
    write(offsets(), os.path.join(HERE, "offsets.step"))
    reference("offsets", None, box=((-15, 60), (-15, 100), (-8, 20)), hole=(40, 40))
    write(plate(), os.path.join(HERE, "plate.step"))
    reference("plate", None, box=((-10, 130), (-10, 90), (-5, 30)), hole=(92, 40))
    print("wrote", HERE)
