"""Two placements of one box, written by OpenCASCADE's XCAF STEP writer (PyPI cadquery-ocp).

    python3 make_assembly.py      # writes two-boxes.step, two-boxes-reversed.step, one-box.step

The box is [0,10]x[0,20]x[0,30] mm. Occurrence 1 translates it by (100, 0, 0); occurrence 2
turns it 90 degrees about +z, then translates it by (0, 50, 5). The tests compute the distance
to the two boxes in closed form, so these files need no reference readings.

two-boxes-reversed.step is the same assembly written the way Alibre Design writes its
relationships (OCCT's trj4_s1-ai-214): rep_1 of each REPRESENTATION_RELATIONSHIP_WITH_TRANSFORMATION
is the assembly and rep_2 the component, transform_item_1 is the placement of the component in
the assembly but listed among the component's items, and transform_item_2 an identity placement
listed among the assembly's: only the items' positions in ITEM_DEFINED_TRANSFORMATION, read with
the representations' positions, give the placement.

one-box.step is occurrence 2 exported alone: the box moved to its placement, as one part.
"""
import math
import os
import re

from OCP.BRepBuilderAPI import BRepBuilderAPI_Transform
from OCP.BRepPrimAPI import BRepPrimAPI_MakeBox
from OCP.STEPControl import STEPControl_Writer
from OCP.gp import gp_Ax1, gp_Dir, gp_Pnt, gp_Trsf, gp_Vec
from OCP.STEPCAFControl import STEPCAFControl_Writer
from OCP.STEPControl import STEPControl_AsIs
from OCP.TCollection import TCollection_ExtendedString
from OCP.TDocStd import TDocStd_Document
from OCP.TopLoc import TopLoc_Location
from OCP.XCAFDoc import XCAFDoc_DocumentTool

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    doc = TDocStd_Document(TCollection_ExtendedString("XmlOcaf"))
    tool = XCAFDoc_DocumentTool.ShapeTool_s(doc.Main())
    part = tool.AddShape(BRepPrimAPI_MakeBox(10.0, 20.0, 30.0).Shape(), False)
    assembly = tool.NewShape()
    first = gp_Trsf()
    first.SetTranslation(gp_Vec(100, 0, 0))
    turn = gp_Trsf()
    turn.SetRotation(gp_Ax1(gp_Pnt(0, 0, 0), gp_Dir(0, 0, 1)), math.pi / 2)
    shift = gp_Trsf()
    shift.SetTranslation(gp_Vec(0, 50, 5))
    tool.AddComponent(assembly, part, TopLoc_Location(first))
    tool.AddComponent(assembly, part, TopLoc_Location(shift * turn))
    tool.UpdateAssemblies()
    writer = STEPCAFControl_Writer()
    writer.Transfer(doc, STEPControl_AsIs)
    path = os.path.join(HERE, "two-boxes.step")
    writer.Write(path)
    reverse(path, os.path.join(HERE, "two-boxes-reversed.step"))
    alone = STEPControl_Writer()
    moved = BRepBuilderAPI_Transform(BRepPrimAPI_MakeBox(10.0, 20.0, 30.0).Shape(), shift * turn, True)
    alone.Transfer(moved.Shape(), STEPControl_AsIs)
    alone.Write(os.path.join(HERE, "one-box.step"))


def reverse(src, dst):
    text = open(src).read()
    rels = re.findall(r"REPRESENTATION_RELATIONSHIP\('([^']*)','([^']*)',(#\d+),(#\d+)\)", text)
    items = re.findall(r"ITEM_DEFINED_TRANSFORMATION\('([^']*)','([^']*)',(#\d+),(#\d+)\)", text)
    assert rels and len(items) == len(rels)
    child, parent = rels[0][2], rels[0][3]
    text = re.sub(
        r"REPRESENTATION_RELATIONSHIP\('([^']*)','([^']*)',(#\d+),(#\d+)\)",
        lambda m: f"REPRESENTATION_RELATIONSHIP('{m[1]}','{m[2]}',{m[4]},{m[3]})",
        text,
    )
    # Each relationship gets an identity placement of its own, listed in the assembly only (as
    # Alibre writes them), as transform_item_2; the assembly's placement becomes transform_item_1.
    origin = re.search(r"\n(#\d+) = AXIS2_PLACEMENT_3D\('',(#\d+),(#\d+),(#\d+)\);", text)
    assert origin[1] == items[0][2], "the component's placement is the first placement"
    top = max(int(n) for n in re.findall(r"\n#(\d+) =", text))
    fresh = []
    for k, (name, description, _, placement) in enumerate(items):
        new = f"#{top + 1 + k}"
        fresh.append(new)
        text = text.replace(
            f"ITEM_DEFINED_TRANSFORMATION('{name}','{description}',{items[k][2]},{placement})",
            f"ITEM_DEFINED_TRANSFORMATION('{name}','{description}',{placement},{new})",
            1,
        )
    definitions = "".join(
        f"{n} = AXIS2_PLACEMENT_3D('',{origin[2]},{origin[3]},{origin[4]});\n" for n in fresh
    )
    text = text.replace("ENDSEC;\nDATA;", "ENDSEC;\nDATA;", 1)
    end = text.rindex("ENDSEC;")
    text = text[:end] + definitions + text[end:]
    # The assembly's placements move to the component's item list; the assembly lists the
    # identities.
    placements = [i[3] for i in items]
    for rep, add in ((parent, False), (child, True)):
        m = re.search(rf"\n{rep} = (\w*SHAPE_REPRESENTATION)\('([^']*)',\(([^)]*)\)", text)
        listed = [s.strip() for s in m[3].split(",")]
        if add:
            listed += placements
        else:
            listed = [s for s in listed if s not in placements] + fresh
        text = text[: m.start(3)] + ",".join(listed) + text[m.end(3) :]
    open(dst, "w").write(text)


if __name__ == "__main__":
    main()
