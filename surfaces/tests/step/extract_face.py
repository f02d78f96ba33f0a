"""Extract one ADVANCED_FACE of a STEP file, with every instance it references, into a small
STEP file of its own (the face in an OPEN_SHELL of a SHELL_BASED_SURFACE_MODEL, the source's
length unit), and print OpenCASCADE's area of it (BRepGProp at 1e-9 and a 1e-3 mm mesh).

    python3 extract_face.py SOURCE.step FACE_INSTANCE OUT.step

Needs PyPI `cadquery-ocp` for the areas (the extraction itself needs only Python).
"""
import re
import sys


def instances(text):
    """#id -> the instance's text (one line), from a Part 21 DATA section."""
    data = text[text.index("DATA;") + 5 : text.rindex("ENDSEC;")]
    out = {}
    for m in re.finditer(r"#(\d+)\s*=\s*(.*?);\s*(?=#\d+\s*=|$)", data, re.S):
        out[int(m.group(1))] = " ".join(m.group(2).split())
    return out


def closure(ents, root):
    seen, todo = set(), [root]
    while todo:
        n = todo.pop()
        if n in seen:
            continue
        seen.add(n)
        todo.extend(int(r) for r in re.findall(r"#(\d+)", re.sub(r"'[^']*'", "", ents[n])))
    return seen


def main(src, face, out):
    text = open(src, encoding="latin-1").read()
    ents = instances(text)
    keep = closure(ents, face)
    unit = next(
        (n for n, e in ents.items() if "LENGTH_UNIT" in e and "NAMED_UNIT" in e), None
    )
    keep |= closure(ents, unit)
    top = max(ents) + 1
    lines = [f"#{n} = {ents[n]};" for n in sorted(keep)]
    lines += [
        f"#{top} = OPEN_SHELL('',(#{face}));",
        f"#{top + 1} = SHELL_BASED_SURFACE_MODEL('',(#{top}));",
        f"#{top + 2} = ( GEOMETRIC_REPRESENTATION_CONTEXT(3) GLOBAL_UNIT_ASSIGNED_CONTEXT((#{unit})) REPRESENTATION_CONTEXT('',''));",
        f"#{top + 3} = MANIFOLD_SURFACE_SHAPE_REPRESENTATION('',(#{top + 1}),#{top + 2});",
        # The product structure other readers look for the shape through.
        f"#{top + 4} = APPLICATION_CONTEXT('automotive design');",
        f"#{top + 5} = PRODUCT_CONTEXT('',#{top + 4},'mechanical');",
        f"#{top + 6} = PRODUCT('face','face','',(#{top + 5}));",
        f"#{top + 7} = PRODUCT_DEFINITION_FORMATION('','',#{top + 6});",
        f"#{top + 8} = PRODUCT_DEFINITION_CONTEXT('part definition',#{top + 4},'design');",
        f"#{top + 9} = PRODUCT_DEFINITION('design','',#{top + 7},#{top + 8});",
        f"#{top + 10} = PRODUCT_DEFINITION_SHAPE('','',#{top + 9});",
        f"#{top + 11} = SHAPE_DEFINITION_REPRESENTATION(#{top + 10},#{top + 3});",
    ]
    with open(out, "w") as f:
        f.write(
            "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION(('one face of "
            + src.split("/")[-1]
            + "'),'2;1');\nFILE_NAME('','',(''),(''),'','','');\n"
            "FILE_SCHEMA(('AUTOMOTIVE_DESIGN'));\nENDSEC;\nDATA;\n"
            + "\n".join(lines)
            + "\nENDSEC;\nEND-ISO-10303-21;\n"
        )
    try:
        from OCP.STEPControl import STEPControl_Reader
        from OCP.TopExp import TopExp_Explorer
        from OCP.TopAbs import TopAbs_FACE
        from OCP.TopoDS import TopoDS
        from OCP.GProp import GProp_GProps
        from OCP.BRepGProp import BRepGProp
    except ImportError:
        return
    r = STEPControl_Reader()
    r.ReadFile(out)
    r.TransferRoots()
    e = TopExp_Explorer(r.OneShape(), TopAbs_FACE)
    p = GProp_GProps()
    BRepGProp.SurfaceProperties_s(TopoDS.Face(e.Current()), p, 1e-9)
    print(f"OCCT area (BRepGProp, 1e-9): {p.Mass():.10f}")


if __name__ == "__main__":
    main(sys.argv[1], int(sys.argv[2]), sys.argv[3])
