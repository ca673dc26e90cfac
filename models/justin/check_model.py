#!/usr/bin/env python3
"""Consistency check of a model directory (URDF + SRDF + SSV YAML). Python 3 standard library
(uses PyYAML when installed, otherwise a small reader for the regular layout of our SSV files).

usage: check_model.py [MODEL_DIR] [--state NAME ...] [--all-states] [--sample N] [--fingers N]

Prints joint counts by control mode, volume / point / checked-pair counts, masses, verifies
inertias (positive definite, triangle inequality), and for named SRDF states computes forward
kinematics and pairwise swept-sphere distances, listing pairs closer than d_start.

Distances are APPROXIMATE in one respect: the distance of two convex hulls is taken as the
minimum over vertex-triangle and segment-segment distances of their generating points. This is
exact when the two hulls are disjoint (every closest feature pair is vertex-face or edge-edge,
and the faces are among the point triplets) but does not measure penetration depth of
intersecting hulls (then it still returns the distance between hull boundaries, not 0).
"""
import itertools
import math
import os
import random
import re
import sys
import xml.etree.ElementTree as ET

# ------------------------------------------------------------------ small linear algebra


def mat_mul(A, B):
    return [[sum(A[i][k] * B[k][j] for k in range(4)) for j in range(4)] for i in range(4)]


def rpy_mat(r, p, y):
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr]]


def homog(R, t):
    return [R[0] + [t[0]], R[1] + [t[1]], R[2] + [t[2]], [0.0, 0.0, 0.0, 1.0]]


def axis_angle(a, q):
    n = math.sqrt(sum(c * c for c in a))
    x, y, z = (c / n for c in a)
    c, s, C = math.cos(q), math.sin(q), 1 - math.cos(q)
    return [[c + x * x * C, x * y * C - z * s, x * z * C + y * s],
            [y * x * C + z * s, c + y * y * C, y * z * C - x * s],
            [z * x * C - y * s, z * y * C + x * s, c + z * z * C]]


def apply(T, p):
    return tuple(T[i][0] * p[0] + T[i][1] * p[1] + T[i][2] * p[2] + T[i][3] for i in range(3))


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def add(a, b, s=1.0):
    return (a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2])


def norm(a):
    return math.sqrt(dot(a, a))


def clamp(x, lo, hi):
    return lo if x < lo else hi if x > hi else x


def seg_seg(p1, q1, p2, q2):
    """Distance between segments p1q1 and p2q2 (Ericson, RTCD 5.1.9)."""
    d1, d2, r = sub(q1, p1), sub(q2, p2), sub(p1, p2)
    a, e, f = dot(d1, d1), dot(d2, d2), dot(d2, r)
    eps = 1e-14
    if a <= eps and e <= eps:
        return norm(r)
    if a <= eps:
        s, t = 0.0, clamp(f / e, 0.0, 1.0)
    else:
        c = dot(d1, r)
        if e <= eps:
            t, s = 0.0, clamp(-c / a, 0.0, 1.0)
        else:
            b = dot(d1, d2)
            den = a * e - b * b
            s = clamp((b * f - c * e) / den, 0.0, 1.0) if den > eps else 0.0
            t = (b * s + f) / e
            if t < 0.0:
                t, s = 0.0, clamp(-c / a, 0.0, 1.0)
            elif t > 1.0:
                t, s = 1.0, clamp((b - c) / a, 0.0, 1.0)
    return norm(sub(add(p1, d1, s), add(p2, d2, t)))


def pt_tri(p, a, b, c):
    """Distance from p to triangle abc (Ericson, RTCD 5.1.5)."""
    ab, ac, ap = sub(b, a), sub(c, a), sub(p, a)
    d1, d2 = dot(ab, ap), dot(ac, ap)
    if d1 <= 0 and d2 <= 0:
        return norm(ap)
    bp = sub(p, b)
    d3, d4 = dot(ab, bp), dot(ac, bp)
    if d3 >= 0 and d4 <= d3:
        return norm(bp)
    vc = d1 * d4 - d3 * d2
    if vc <= 0 and d1 >= 0 and d3 <= 0:
        v = d1 / (d1 - d3)
        return norm(sub(p, add(a, ab, v)))
    cp = sub(p, c)
    d5, d6 = dot(ab, cp), dot(ac, cp)
    if d6 >= 0 and d5 <= d6:
        return norm(cp)
    vb = d5 * d2 - d1 * d6
    if vb <= 0 and d2 >= 0 and d6 <= 0:
        w = d2 / (d2 - d6)
        return norm(sub(p, add(a, ac, w)))
    va = d3 * d6 - d5 * d4
    if va <= 0 and (d4 - d3) >= 0 and (d5 - d6) >= 0:
        w = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        return norm(sub(p, add(b, sub(c, b), w)))
    den = 1.0 / (va + vb + vc)
    v, w = vb * den, vc * den
    q = add(add(a, ab, v), ac, w)
    n = sub(p, q)
    # degenerate (collinear) triangles: fall back to the edges
    if norm(ab) < 1e-12 or abs(norm((ab[1] * ac[2] - ab[2] * ac[1], ab[2] * ac[0] - ab[0] * ac[2],
                                      ab[0] * ac[1] - ab[1] * ac[0]))) < 1e-14:
        return min(seg_seg(p, p, a, b), seg_seg(p, p, b, c), seg_seg(p, p, a, c))
    return norm(n)


def hull_distance(P, Q):
    """Approximate (see module doc) distance between conv(P) and conv(Q)."""
    segP = [(a, b) for a, b in itertools.combinations(P, 2)] or [(P[0], P[0])]
    segQ = [(a, b) for a, b in itertools.combinations(Q, 2)] or [(Q[0], Q[0])]
    if len(P) == 1:
        segP = [(P[0], P[0])]
    if len(Q) == 1:
        segQ = [(Q[0], Q[0])]
    d = min(seg_seg(a, b, c, e) for a, b in segP for c, e in segQ)
    for X, Y in ((P, Q), (Q, P)):
        if len(Y) >= 3:
            for t in itertools.combinations(Y, 3):
                for p in X:
                    d = min(d, pt_tri(p, *t))
    return d


FINGER_TIP = 0.06      # length of the last phalanx (no child joint), as in generate_model.py
FINGER_RADIUS = 0.012  # largest phalanx radius

# ------------------------------------------------------------------ file readers


def read_urdf(path):
    root = ET.parse(path).getroot()
    links = {}
    for l in root.findall("link"):
        inert = l.find("inertial")
        if inert is None:
            links[l.get("name")] = None
            continue
        o = inert.find("origin")
        com = tuple(float(c) for c in o.get("xyz", "0 0 0").split()) if o is not None else (0, 0, 0)
        rpy = tuple(float(c) for c in o.get("rpy", "0 0 0").split()) if o is not None else (0, 0, 0)
        m = float(inert.find("mass").get("value"))
        I = inert.find("inertia")
        g = lambda k: float(I.get(k, "0"))
        links[l.get("name")] = dict(mass=m, com=com, rpy=rpy,
                                    I=[[g("ixx"), g("ixy"), g("ixz")], [g("ixy"), g("iyy"), g("iyz")],
                                       [g("ixz"), g("iyz"), g("izz")]])
        if l.find("collision") is not None:
            links[l.get("name")]["has_collision"] = True
    joints = []
    for j in root.findall("joint"):
        o = j.find("origin")
        xyz = tuple(float(c) for c in o.get("xyz", "0 0 0").split()) if o is not None else (0, 0, 0)
        rpy = tuple(float(c) for c in o.get("rpy", "0 0 0").split()) if o is not None else (0, 0, 0)
        ax = j.find("axis")
        axis = tuple(float(c) for c in ax.get("xyz").split()) if ax is not None else (1.0, 0.0, 0.0)
        lim = j.find("limit")
        lim = {k: float(lim.get(k)) for k in ("lower", "upper", "effort", "velocity") if lim is not None and lim.get(k) is not None}
        joints.append(dict(name=j.get("name"), type=j.get("type"), parent=j.find("parent").get("link"),
                           child=j.find("child").get("link"), xyz=xyz, rpy=rpy, axis=axis, limit=lim,
                           has_origin=o is not None, has_axis=ax is not None))
    return root.get("name"), links, joints


def read_srdf(path):
    root = ET.parse(path).getroot()
    dis = [(d.get("link1"), d.get("link2"), d.get("reason")) for d in root.findall("disable_collisions")]
    states = {}
    for s in root.findall("group_state"):
        states[s.get("name")] = {j.get("name"): float(j.get("value")) for j in s.findall("joint")}
    return root.get("name"), dis, states


def read_ssv(path):
    try:
        import yaml  # PyYAML, if present
        with open(path) as f:
            return yaml.safe_load(f)
    except ImportError:
        pass
    # minimal reader for the regular layout written by generate_model.py
    doc = {"parameters": {}, "control": {"position": []}, "volumes": []}
    section = None
    for raw in open(path):
        line = raw.split("#", 1)[0].rstrip()
        if not line.strip():
            continue
        if not line.startswith(" "):
            key, _, val = line.partition(":")
            section = key.strip()
            if val.strip():
                doc[section] = val.strip()
            continue
        s = line.strip()
        if section == "volumes":
            if s.startswith("- name:"):
                doc["volumes"].append({"name": s.split(":", 1)[1].strip()})
            else:
                k, _, v = s.partition(":")
                v = v.strip()
                if k == "points":
                    doc["volumes"][-1]["points"] = [[float(c) for c in g.split(",")]
                                                    for g in re.findall(r"\[([^\[\]]+)\]", v)]
                elif k in ("radius", "F_max"):
                    doc["volumes"][-1][k] = float(v)
                else:
                    doc["volumes"][-1][k] = v
        elif section == "control":
            if s.startswith("- "):
                doc["control"]["position"].append(s[2:].strip())
            else:
                k, _, v = s.partition(":")
                if v.strip().startswith("["):
                    doc["control"][k] = [x.strip() for x in v.strip()[1:-1].split(",") if x.strip()]
                elif v.strip():
                    doc["control"][k] = v.strip()
        elif section == "parameters":
            k, _, v = s.partition(":")
            v = v.strip()
            try:
                doc["parameters"][k] = float(v)
            except ValueError:
                doc["parameters"][k] = v
    return doc


# ------------------------------------------------------------------ model


class Model:
    def __init__(self, d):
        d = os.path.abspath(d)
        name = os.path.basename(os.path.normpath(d))
        self.name = name
        self.robot, self.links, self.joints = read_urdf(os.path.join(d, name + ".urdf"))
        self.srdf_name, self.disabled, self.states = read_srdf(os.path.join(d, name + ".srdf"))
        self.ssv = read_ssv(os.path.join(d, name + ".ssv.yaml"))
        self.children = {}
        for j in self.joints:
            self.children.setdefault(j["parent"], []).append(j)
        parents = {j["child"] for j in self.joints}
        roots = [l for l in self.links if l not in parents]
        assert len(roots) == 1, f"expected one root, got {roots}"
        self.root = roots[0]
        self.order = []  # joints depth-first in URDF child order
        stack = [self.root]

        def dfs(link):
            for j in self.children.get(link, []):
                self.order.append(j)
                dfs(j["child"])
        dfs(self.root)
        self.movable = [j for j in self.order if j["type"] in ("revolute", "continuous", "prismatic")]
        self.vols = self.ssv.get("volumes", [])
        ctrl = self.ssv.get("control", {}) or {}
        self.default_mode = ctrl.get("default", "torque")
        self.position = set(ctrl.get("position", []) or [])
        self.torque = set(ctrl.get("torque", []) or [])

    def mode(self, jname):
        if jname in self.position:
            return "position"
        if jname in self.torque:
            return "torque"
        return self.default_mode

    def fk(self, q):
        T = {self.root: [[1.0 if i == j else 0.0 for j in range(4)] for i in range(4)]}
        for j in self.order:
            X = mat_mul(T[j["parent"]], homog(rpy_mat(*j["rpy"]), j["xyz"]))
            v = q.get(j["name"], 0.0)
            if j["type"] in ("revolute", "continuous"):
                X = mat_mul(X, homog(axis_angle(j["axis"], v), (0, 0, 0)))
            elif j["type"] == "prismatic":
                n = norm(j["axis"])
                X = mat_mul(X, homog(axis_angle((0, 0, 1), 0), tuple(v * c / n for c in j["axis"])))
            T[j["child"]] = X
        return T

    def world_points(self, q):
        T = self.fk(q)
        return [[apply(T[v["link"]], p) for p in v["points"]] for v in self.vols]

    def pairs(self):
        """(checked, excluded-with-reason) over unordered volume pairs."""
        dis = {}
        for a, b, r in self.disabled:
            dis[frozenset((a, b))] = r
        checked, excluded = [], []
        for i, j in itertools.combinations(range(len(self.vols)), 2):
            la, lb = self.vols[i]["link"], self.vols[j]["link"]
            if la == lb:
                excluded.append((i, j, "same link"))
            elif frozenset((la, lb)) in dis:
                excluded.append((i, j, dis[frozenset((la, lb))]))
            else:
                checked.append((i, j))
        return checked, excluded

    def distances(self, q, pairs):
        W = self.world_points(q)
        out = []
        for i, j in pairs:
            d = hull_distance(W[i], W[j]) - self.vols[i]["radius"] - self.vols[j]["radius"]
            out.append((d, i, j))
        return sorted(out)


def eig_sym3(I):
    """Eigenvalues of a symmetric 3x3 (closed form)."""
    a, b, c = I[0][0], I[1][1], I[2][2]
    d, e, f = I[0][1], I[1][2], I[0][2]
    p1 = d * d + e * e + f * f
    if p1 < 1e-30:
        return sorted([a, b, c])
    q = (a + b + c) / 3
    p2 = (a - q) ** 2 + (b - q) ** 2 + (c - q) ** 2 + 2 * p1
    p = math.sqrt(p2 / 6)
    B = [[(I[i][j] - (q if i == j else 0)) / p for j in range(3)] for i in range(3)]
    detB = (B[0][0] * (B[1][1] * B[2][2] - B[1][2] * B[2][1]) - B[0][1] * (B[1][0] * B[2][2] - B[1][2] * B[2][0])
            + B[0][2] * (B[1][0] * B[2][1] - B[1][1] * B[2][0]))
    r = clamp(detB / 2, -1, 1)
    phi = math.acos(r) / 3
    e1 = q + 2 * p * math.cos(phi)
    e3 = q + 2 * p * math.cos(phi + 2 * math.pi / 3)
    return sorted([e1, 3 * q - e1 - e3, e3])


def main(argv):
    args, k = [], 0
    while k < len(argv):
        if argv[k] in ("--state", "--sample", "--fingers"):
            k += 2
            continue
        if not argv[k].startswith("--"):
            args.append(argv[k])
        k += 1
    d = args[0] if args else os.path.dirname(os.path.abspath(__file__))
    opts = argv
    M = Model(d)
    ok = True

    def fail(msg):
        nonlocal ok
        ok = False
        print("FAIL:", msg)

    print(f"model '{M.name}' (URDF robot '{M.robot}', SRDF robot '{M.srdf_name}'), root link '{M.root}'")
    # joints
    modes = {}
    for j in M.movable:
        modes.setdefault(M.mode(j["name"]), []).append(j["name"])
        lim = j["limit"]
        if j["type"] != "continuous" and not all(k in lim for k in ("lower", "upper", "effort", "velocity")):
            fail(f"joint {j['name']}: incomplete <limit>")
        if lim and lim.get("lower", 0) > lim.get("upper", 0):
            fail(f"joint {j['name']}: lower > upper")
        if not j["has_axis"] or norm(j["axis"]) < 1e-9:
            fail(f"joint {j['name']}: missing/zero axis")
        if not j["has_origin"]:
            fail(f"joint {j['name']}: missing origin")
        vals = list(j["xyz"]) + list(j["rpy"]) + list(j["axis"]) + list(lim.values())
        if not all(math.isfinite(v) for v in vals):
            fail(f"joint {j['name']}: non-finite number")
    for j in M.joints:
        if j["type"] not in ("revolute", "continuous", "prismatic", "fixed"):
            fail(f"joint {j['name']}: type {j['type']}")
    for n in M.position | M.torque:
        if n not in {j["name"] for j in M.movable}:
            fail(f"control list names unknown/fixed joint {n}")
    print(f"movable joints (dof): {len(M.movable)}  ({', '.join(f'{k} {len(v)}' for k, v in sorted(modes.items()))})")
    # inertias
    total, nbad = 0.0, 0
    for name, l in M.links.items():
        if l is None:
            if name != M.root:
                print(f"note: link {name} has no <inertial>")
            continue
        if l.get("has_collision"):
            print(f"note: link {name} has <collision> element(s)")
        total += l["mass"]
        ev = eig_sym3(l["I"])
        if l["mass"] <= 0 or ev[0] <= 0 or ev[0] + ev[1] < ev[2] * (1 - 1e-9):
            nbad += 1
            fail(f"link {name}: mass {l['mass']} inertia eigenvalues {ev} not physical")
    print(f"links: {len(M.links)}, inertias checked (positive definite + triangle inequality): "
          f"{'all OK' if nbad == 0 else str(nbad) + ' bad'}")
    print(f"total mass: {total:.2f} kg")
    # subtree masses
    def subtree_mass(link):
        m = (M.links.get(link) or {}).get("mass", 0.0)
        return m + sum(subtree_mass(j["child"]) for j in M.children.get(link, []))
    if "torso_link1" in M.links:
        ub = subtree_mass("torso_link1")
        print(f"upper body (torso_link1 subtree: torso + arms + hands + head): {ub:.2f} kg; "
              f"platform + legs: {total - ub:.2f} kg")
        for side in ("left", "right"):
            if f"{side}_arm_link1" in M.links:
                arm = subtree_mass(f"{side}_arm_link1") - subtree_mass(f"{side}_hand_palm_link")
                print(f"  {side} arm links 1-7: {arm:.2f} kg, {side} hand: {subtree_mass(f'{side}_hand_palm_link'):.2f} kg")
    # volumes
    npts = sum(len(v["points"]) for v in M.vols)
    print(f"volumes: {len(M.vols)}, generating points: {npts} ({npts / max(1, len(M.vols)):.2f} per volume)")
    names = set()
    for v in M.vols:
        if v["name"] in names:
            fail(f"duplicate volume {v['name']}")
        names.add(v["name"])
        if v["link"] not in M.links:
            fail(f"volume {v['name']}: unknown link {v['link']}")
        if not v["radius"] > 0:
            fail(f"volume {v['name']}: radius {v['radius']}")
    for a, b, r in M.disabled:
        for l in (a, b):
            if l not in M.links:
                fail(f"SRDF disable_collisions names unknown link {l}")
        if not r:
            fail(f"SRDF pair {a}-{b} without reason")
    checked, excluded = M.pairs()
    reasons = {}
    for i, j, r in excluded:
        reasons[r] = reasons.get(r, 0) + 1
    nv = len(M.vols)
    print(f"volume pairs: {nv * (nv - 1) // 2}, excluded {len(excluded)} "
          f"({', '.join(f'{k}: {v}' for k, v in sorted(reasons.items()))}), checked {len(checked)}")
    ds = M.ssv.get("parameters", {}).get("d_start", 0.15)
    # states
    want = []
    for k, a in enumerate(opts):
        if a == "--state":
            want.append(opts[k + 1])
    if "--all-states" in opts:
        want = list(M.states)
    for s in want:
        q = M.states[s]
        for jn, v in q.items():
            j = next((j for j in M.movable if j["name"] == jn), None)
            if j is None:
                fail(f"state {s}: unknown joint {jn}")
            elif not (j["limit"].get("lower", -1e9) - 1e-9 <= v <= j["limit"].get("upper", 1e9) + 1e-9):
                fail(f"state {s}: {jn} = {v} outside limits")
        dist = M.distances(q, checked)
        close = [x for x in dist if x[0] < ds]
        print(f"state '{s}': min distance {dist[0][0]:.4f} m ({M.vols[dist[0][1]]['name']} - "
              f"{M.vols[dist[0][2]]['name']}); {len(close)} pairs within d_start = {ds} m")
        for d_, i, j in close:
            print(f"    {d_:8.4f}  {M.vols[i]['name']} - {M.vols[j]['name']}")
    # random sampling: minimum distance per pair over random configurations
    if "--sample" in opts:
        n = int(opts[opts.index("--sample") + 1])
        rng = random.Random(1)
        allpairs = list(itertools.combinations(range(nv), 2))
        best = {p: float("inf") for p in allpairs}
        rad = [v["radius"] for v in M.vols]
        for it in range(n):
            q = {}
            for j in M.movable:
                lo, up = j["limit"].get("lower", -math.pi), j["limit"].get("upper", math.pi)
                u = rng.random()
                q[j["name"]] = lo if u < 0.1 else up if u < 0.2 else rng.uniform(lo, up)
            W = M.world_points(q)
            cen = []
            for P in W:
                c = tuple(sum(p[k] for p in P) / len(P) for k in range(3))
                cen.append((c, max(norm(sub(p, c)) for p in P)))
            for i, j in allpairs:
                lb = norm(sub(cen[i][0], cen[j][0])) - cen[i][1] - cen[j][1] - rad[i] - rad[j]
                if lb >= best[(i, j)]:
                    continue
                d_ = hull_distance(W[i], W[j]) - rad[i] - rad[j]
                best[(i, j)] = min(best[(i, j)], d_)
        exc = {(i, j): r for i, j, r in excluded}
        print(f"sampled minimum distance per pair over {n} random configurations (all pairs):")
        for (i, j), d_ in sorted(best.items(), key=lambda x: -x[1]):
            print(f"  {d_:8.4f}  {M.vols[i]['name']}[{M.vols[i]['link']}] - {M.vols[j]['name']}[{M.vols[j]['link']}]"
                  f"  {'EXCLUDED: ' + exc[(i, j)] if (i, j) in exc else ''}")
    # finger coverage: the hand volume (an axis-aligned box in the palm frame) must contain every
    # finger phalanx (segment from joint origin to the next joint / tip, grown by the phalanx radius)
    if "--fingers" in opts:
        n = int(opts[opts.index("--fingers") + 1])
        rng = random.Random(2)
        worst = {}
        for v in M.vols:
            if not v["name"].endswith("hand"):
                continue
            P = v["points"]
            lo = [min(p[k] for p in P) for k in range(3)]
            hi = [max(p[k] for p in P) for k in range(3)]
            palm = v["link"]
            fj = [j for j in M.movable if j["name"].startswith(palm.replace("palm_link", ""))]
            for it in range(n):
                q = {j["name"]: rng.uniform(j["limit"]["lower"], j["limit"]["upper"]) for j in fj}
                if it < 2:
                    q = {j["name"]: j["limit"]["lower" if it == 0 else "upper"] for j in fj}
                T = M.fk(q)
                Tp = T[palm]
                # inverse of a rigid transform
                R = [[Tp[c][r] for c in range(3)] for r in range(3)]
                t = [-sum(R[r][c] * Tp[c][3] for c in range(3)) for r in range(3)]
                inv = homog(R, t)
                for j in fj:
                    L = j["child"]
                    nxt = [c for c in M.children.get(L, [])]
                    ends = [c["xyz"] for c in nxt] or [(0, 0, FINGER_TIP)]
                    for e in [(0, 0, 0)] + [tuple(x) for x in ends]:
                        p = apply(mat_mul(inv, T[L]), e)
                        out = norm(tuple(max(lo[k] - p[k], 0, p[k] - hi[k]) for k in range(3)))
                        margin = v["radius"] - out - FINGER_RADIUS
                        key = v["name"]
                        worst[key] = min(worst.get(key, 1e9), margin)
        for k, m in worst.items():
            print(f"finger coverage of volume '{k}' over {n} finger configurations: worst margin {m * 1000:.1f} mm"
                  + ("" if m >= 0 else "  <-- finger leaves the volume"))
            if m < 0:
                fail(f"fingers not covered by {k}")
    print("RESULT:", "OK" if ok else "FAILED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
