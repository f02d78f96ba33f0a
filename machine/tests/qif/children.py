#!/usr/bin/env python3
"""Writes machine/src/qif/children.txt: for every element name QIF 3.0 declares, the names of
the elements its type(s) may contain (a name declared several times: the union), substitution
group members included; `*` where the content model has a wildcard. The QIF reader refuses an
element under a parent whose type cannot hold it (a misplaced or misspelled element).

Run from the repository root: python3 machine/tests/qif/children.py
(needs PyPI's xmlschema; the output is committed, so `cargo test` needs no Python)."""
import os, sys
from collections import defaultdict
import xmlschema
from xmlschema.validators import XsdElement, XsdAnyElement

here = os.path.dirname(os.path.abspath(__file__))
schema = xmlschema.XMLSchema(os.path.join(here, "schema", "QIFApplications", "QIFDocument.xsd"))
QIF = "{http://qifstandards.org/xsd/qif3}"
groups = schema.maps.substitution_groups

def members(name, seen):
    out = set()
    for m in groups.get(name, ()):
        if m.name in seen:
            continue
        seen.add(m.name)
        out.add(m.local_name)
        out |= members(m.name, seen)
    return out

allowed = defaultdict(set)
for c in schema.maps.iter_components():
    if not isinstance(c, XsdElement) or c.name is None or not c.name.startswith(QIF):
        continue
    t = c.type
    allowed[c.local_name]  # an element with simple content holds none
    if t.is_simple() or t.content is None or not hasattr(t.content, "iter_elements"):
        continue
    for e in t.content.iter_elements():
        if isinstance(e, XsdAnyElement):
            allowed[c.local_name].add("*")
        elif isinstance(e, XsdElement):
            if not getattr(e, "abstract", False):
                allowed[c.local_name].add(e.local_name)
            allowed[c.local_name] |= members(e.name, set())

out = os.path.join(here, "..", "..", "src", "qif", "children.txt")
with open(out, "w") as f:
    for name in sorted(allowed):
        f.write(" ".join([name] + sorted(allowed[name])) + "\n")
print(f"{len(allowed)} elements -> {os.path.normpath(out)}", file=sys.stderr)
