"""Face areas of the STEP corpus: ours (`cas model info --json`) against OpenCASCADE's
BRepGProp at 1e-9 and, for every face where the two differ by more than 1e-6 relative,
OpenCASCADE's own mesh of the face (BRepMesh, 1e-3 mm deflection: a lower bound on a convex
face, accurate to about 1e-5). Faces are matched by order (OCCT's explorer follows the
file's shells as ours does; the file is left out when the kinds disagree, as in assemblies).

    python3 docs/step-corpus/areas.py ../shared/step-corpus [FILE ...] > docs/step-corpus/areas.txt

Needs PyPI `cadquery-ocp` and a release build of `cas` (target/release/cas).
"""
import json
import os
import subprocess
import sys

from OCP.BRep import BRep_Tool
from OCP.BRepAdaptor import BRepAdaptor_Surface
from OCP.BRepGProp import BRepGProp
from OCP.BRepMesh import BRepMesh_IncrementalMesh
from OCP.GProp import GProp_GProps
from OCP.STEPControl import STEPControl_Reader
from OCP.TopAbs import TopAbs_FACE
from OCP.TopExp import TopExp_Explorer
from OCP.TopLoc import TopLoc_Location
from OCP.TopoDS import TopoDS

KIND = {
    "PLANE": "Plane",
    "CYLINDRICAL_SURFACE": "Cylinder",
    "CONICAL_SURFACE": "Cone",
    "SPHERICAL_SURFACE": "Sphere",
    "TOROIDAL_SURFACE": "Torus",
    "SURFACE_OF_LINEAR_EXTRUSION": "SurfaceOfExtrusion",
    "SURFACE_OF_REVOLUTION": "SurfaceOfRevolution",
}
CAS = os.path.join(os.path.dirname(__file__), "..", "..", "target", "release", "cas")


def faces(path):
    r = STEPControl_Reader()
    r.ReadFile(path)
    r.TransferRoots()
    e = TopExp_Explorer(r.OneShape(), TopAbs_FACE)
    while e.More():
        yield TopoDS.Face(e.Current())
        e.Next()


def gprop(face):
    p = GProp_GProps()
    BRepGProp.SurfaceProperties_s(face, p, 1e-9)
    return p.Mass()


def mesh(face, deflection=1e-3):
    BRepMesh_IncrementalMesh(face, deflection, False, 0.05)
    loc = TopLoc_Location()
    t = BRep_Tool.Triangulation_s(face, loc)
    if t is None:
        return float("nan")
    area = 0.0
    for j in range(1, t.NbTriangles() + 1):
        a, b, c = (t.Node(k).XYZ() for k in t.Triangle(j).Get())
        area += b.Subtracted(a).Crossed(c.Subtracted(a)).Modulus() / 2
    return area


def main(corpus, names):
    names = names or sorted(
        f for f in os.listdir(corpus) if f.lower().endswith((".stp", ".step"))
    )
    total = {"faces": 0, "within": 0, "compared": 0}
    for name in names:
        path = os.path.join(corpus, name)
        p = subprocess.run([CAS, "model", "info", path, "--json"], capture_output=True, text=True)
        if p.returncode != 0:
            print(f"{name}: cas refused it")
            continue
        ours = json.loads(p.stdout)["faces"]
        occt = list(faces(path))
        kinds = [str(BRepAdaptor_Surface(f).GetType()).split("_")[-1] for f in occt]
        if len(ours) != len(occt) or any(
            KIND.get(o["type"], "BSplineSurface") != k for o, k in zip(ours, kinds)
        ):
            print(f"{name}: faces not matched by order ({len(ours)} ours, {len(occt)} OCCT's)")
            continue
        off = []
        for o, f in zip(ours, occt):
            g = gprop(f)
            total["faces"] += 1
            if abs(o["area"] - g) <= 1e-6 * g:
                total["within"] += 1
            else:
                off.append((o, g, mesh(f)))
        total["compared"] += 1
        print(f"{name}: {len(ours)} faces, {len(off)} beyond 1e-6 of BRepGProp")
        for o, g, m in sorted(off, key=lambda x: -abs(x[0]["area"] - x[1]) / x[1]):
            nearer = "ours" if abs(o["area"] - m) < abs(g - m) else "BRepGProp"
            print(
                f"  {o['id']:>10} {o['type']:<28} ours {o['area']:.9g}  BRepGProp {g:.9g}"
                f" ({(o['area'] - g) / g:+.1e})  mesh {m:.9g} ({(o['area'] - m) / m:+.1e}; nearer: {nearer})"
            )
    print(
        f"\n{total['compared']} files matched face by face: {total['within']} of {total['faces']} faces within 1e-6 of BRepGProp"
    )


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2:])
