# Usage: python3 cylinder_area.py FILE.step FACE_INSTANCE   (numpy; prints the face area in mm²)
"""Area of a cylinder face bounded by lines, circles and ellipses, by Green's theorem on the
cylinder's (angle, axial) chart from densely sampled 3-D edges (conic arcs: the shorter arc)."""
import re, math, sys
import numpy as np
F, face = sys.argv[1], int(sys.argv[2])
txt = open(F).read()
E = {int(m.group(1)): m.group(2).replace('\n', '') for m in re.finditer(r'#(\d+)\s*=\s*(.*?);\s*\n', txt, re.S)}
refs = lambda i: [int(x) for x in re.findall(r'#(\d+)', E[i])]
def nums(i): return np.array([float(x) for x in re.findall(r'[-\d.E+]+(?=[,)])', E[i].split('(', 2)[2])])
def ax(i): return [nums(k) for k in refs(i)]
def vtx(i): return nums(refs(i)[0])
bound, surf = refs(face)[0], refs(face)[-1]
co, cz, cx = ax(refs(surf)[0]); cy = np.cross(cz, cx); R = float(E[surf].split(',')[-1].rstrip(')'))
loop = refs(bound)[0]
pts = []
for oe in refs(loop):
    ec = refs(oe)[0]; fwd = E[oe].strip().endswith('.T.)')
    v1, v2, c = refs(ec); a, b = vtx(v1), vtx(v2)
    kind = E[c].split('(')[0]
    if kind == 'LINE':
        seg = np.linspace(0, 1, 2001)[:, None] * (b - a) + a
    else:
        o, z, x = ax(refs(c)[0]); y = np.cross(z, x)
        r = [float(s) for s in re.findall(r',([-\d.E+]+)', E[c])]
        ra, rb = (r[0], r[0]) if kind == 'CIRCLE' else (r[0], r[1])
        ang = lambda p: math.atan2((p - o) @ y / rb, (p - o) @ x / ra)
        t1, t2 = ang(a), ang(b)
        d = (t2 - t1) % (2 * math.pi)
        if d > math.pi: d -= 2 * math.pi  # the shorter arc
        t = t1 + np.linspace(0, 1, 20001) * d
        seg = o + ra * np.cos(t)[:, None] * x + rb * np.sin(t)[:, None] * y
    if not fwd: seg = seg[::-1]
    pts.append(seg)
P = np.concatenate(pts)
th = np.unwrap(np.arctan2((P - co) @ cy, (P - co) @ cx)); h = (P - co) @ cz
area = abs(np.sum(0.5 * (th[1:] - th[:-1]) * (h[1:] + h[:-1]))) * R
print(face, area * 25.4 ** 2 if 'INCH' in txt else area)
