#!/usr/bin/env python3
"""Generator of the Justin-like stand-in model (justin.urdf, justin.srdf, justin.ssv.yaml).

All numbers live here, once; README.md gives their source. Standard library only.
Run:  python3 models/justin/generate_model.py   (writes next to this file)
The generated files are committed; check_model.py verifies them independently.

Frames: world z up, x forward, y to the robot's left. Zero configuration: arms stretched
sideways (T-pose), torso upright, fingers straight, legs diagonal.
"""
import itertools
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
PI = math.pi

# ----------------------------------------------------------------------------------------
# Kinematic tree description: list of (joint, parent link, child link) built depth-first.
# ----------------------------------------------------------------------------------------
links = {}    # name -> dict(mass, com, inertia(ixx, iyy, izz), comment)
joints = []   # dicts in depth-first order
link_order = ["world"]


def box_inertia(m, sx, sy, sz):
    return (m * (sy * sy + sz * sz) / 12.0, m * (sx * sx + sz * sz) / 12.0,
            m * (sx * sx + sy * sy) / 12.0)


def cyl_inertia(m, r, h, axis="z"):
    """Solid cylinder radius r, length h along `axis`."""
    a = m * r * r / 2.0
    t = m * (3 * r * r + h * h) / 12.0
    return {"x": (a, t, t), "y": (t, a, t), "z": (t, t, a)}[axis]


def add_link(name, mass, com, inertia, comment=""):
    links[name] = dict(mass=mass, com=com, inertia=inertia, comment=comment)


def add_joint(name, jtype, parent, child, xyz, rpy=(0, 0, 0), axis=(0, 0, 1), lower=None,
              upper=None, effort=None, velocity=None, comment=""):
    joints.append(dict(name=name, type=jtype, parent=parent, child=child, xyz=xyz, rpy=rpy,
                       axis=axis, lower=lower, upper=upper, effort=effort, velocity=velocity,
                       comment=comment))
    link_order.append(child)


# ---------------- platform (fixed to world) and legs ----------------
PLATFORM_MASS = 110.0          # estimate: 150 kg platform+legs total minus 4 x 10 kg legs
LEG_MASS, WHEEL_MASS = 6.0, 4.0
add_link("platform_link", PLATFORM_MASS, (0, 0, 0.30), box_inertia(PLATFORM_MASS, 0.60, 0.50, 0.40),
         "mobile base body 0.60 x 0.50 x 0.40 m, z 0.10..0.50 (batteries, drives, computers)")
LEGS = {  # name: (x, y, yaw of the leg at q = 0)
    "fl": (0.22, 0.17, PI / 4), "fr": (0.22, -0.17, -PI / 4),
    "rl": (-0.22, 0.17, 3 * PI / 4), "rr": (-0.22, -0.17, -3 * PI / 4),
}
LEG_LEN, LEG_Z, WHEEL_DROP, WHEEL_R = 0.20, 0.15, 0.08, 0.07
ARM_NAMES = ("left", "right")


def build_platform_legs():
    for leg, (x, y, yaw) in LEGS.items():
        add_joint(f"leg_{leg}_joint", "revolute", "platform_link", f"leg_{leg}_link",
                  (x, y, LEG_Z), (0, 0, yaw), (0, 0, 1), -0.6, 0.6, 150.0, 0.5,
                  f"leg swing about z (variable footprint), {leg}")
        add_link(f"leg_{leg}_link", LEG_MASS, (LEG_LEN / 2, 0, 0),
                 box_inertia(LEG_MASS, LEG_LEN, 0.08, 0.08), f"leg beam 0.20 m, {leg}")
        add_joint(f"wheel_{leg}_steer_joint", "revolute", f"leg_{leg}_link", f"wheel_{leg}_link",
                  (LEG_LEN, 0, 0), (0, 0, 0), (0, 0, 1), -PI, PI, 30.0, 3.0,
                  f"wheel steering about z, {leg}")
        add_link(f"wheel_{leg}_link", WHEEL_MASS, (0, 0, -WHEEL_DROP),
                 cyl_inertia(WHEEL_MASS, WHEEL_R, 0.04, "y"),
                 f"steered wheel unit, wheel r = 0.07 m, axle 0.08 m below the leg, {leg}")


# ---------------- torso ----------------
TORSO_Z = 0.50   # top of the platform
TORSO = [  # joint, link, origin in parent, axis, lower, upper, mass, length, radius
    ("torso_joint1", "torso_link1", (0, 0, TORSO_Z), (0, 0, 1), -3.0, 3.0, 2.5, 0.12, 0.11),
    ("torso_joint2", "torso_link2", (0, 0, 0.12), (0, 1, 0), -0.35, 1.57, 3.5, 0.30, 0.09),
    ("torso_joint3", "torso_link3", (0, 0, 0.30), (0, 1, 0), -2.0, 0.35, 2.5, 0.25, 0.09),
]
CHEST_MASS, CHEST_Z = 3.0, 0.25   # torso_link4 (chest) rigidly on torso_link3 at z = 0.25
SHOULDER_Z, SHOULDER_Y = 0.22, 0.10   # arm mounts in the chest frame


def build_torso():
    parent = "platform_link"
    for j, l, xyz, ax, lo, up, m, h, r in TORSO:
        add_joint(j, "revolute", parent, l, xyz, (0, 0, 0), ax, lo, up, 200.0, 1.0,
                  "torso, torque-controlled")
        add_link(l, m, (0, 0, h / 2), cyl_inertia(m, r, h, "z"), f"torso segment {h} m")
        parent = l


def build_arm(side):
    s = 1.0 if side == "left" else -1.0
    # mount frame: z along +y (left) / -y (right), x forward
    add_joint(f"{side}_arm_joint1", "revolute", "torso_link4", f"{side}_arm_link1",
              (0, s * SHOULDER_Y, SHOULDER_Z), (-s * PI / 2, 0, 0), (0, 0, 1), -2.967, 2.967, 176.0,
              1.92, f"{side} arm A1 (LWR-III-like), torque-controlled")
    LWR = [  # joint index, origin z in previous link, axis, limit, effort, velocity, mass, seg len, r
        (1, 0.00, None, None, None, None, 2.7, 0.20, 0.07),
        (2, 0.20, (0, 1, 0), 2.094, 176.0, 1.92, 2.7, 0.20, 0.07),
        (3, 0.20, (0, 0, 1), 2.967, 100.0, 2.23, 2.5, 0.20, 0.065),
        (4, 0.20, (0, 1, 0), 2.094, 100.0, 2.23, 2.5, 0.195, 0.065),
        (5, 0.195, (0, 0, 1), 2.967, 100.0, 3.56, 1.7, 0.195, 0.06),
        (6, 0.195, (0, 1, 0), 2.094, 38.0, 3.21, 1.6, 0.04, 0.06),
        (7, 0.04, (0, 0, 1), 2.967, 38.0, 3.21, 0.3, 0.07, 0.04),
    ]
    for k, z, ax, lim, eff, vel, m, h, r in LWR:
        if k > 1:
            add_joint(f"{side}_arm_joint{k}", "revolute", f"{side}_arm_link{k-1}", f"{side}_arm_link{k}",
                      (0, 0, z), (0, 0, 0), ax, -lim, lim, eff, vel, f"{side} arm A{k}")
        add_link(f"{side}_arm_link{k}", m, (0, 0, h / 2), cyl_inertia(m, r, h, "z"),
                 f"LWR-III-like link {k}")
    build_hand(side, s)


# ---------------- hands (DLR-Hand-II-like, 4 fingers x 3 joints) ----------------
PALM_MASS = 1.32
PALM_OFFSET = 0.07   # arm_link7 -> palm (flange 0.038 m beyond joint 7 origin + FT sensor/adapter)
PALM_LEN = 0.11
FINGER = [  # link suffix, length, mass, radius
    ("link1", 0.02, 0.03, 0.012), ("link2", 0.055, 0.05, 0.011), ("link3", 0.06, 0.04, 0.010),
]
FINGER_LIMITS = [(-0.26, 0.26, 2.0), (-0.17, 1.57, 2.0), (0.0, 1.57, 1.0)]   # lower, upper, effort


def finger_bases(s):
    """finger: (xyz in palm frame, rpy).  Palm frame: z along the hand, x palm normal (fingers
    flex toward +x), y across the palm; mirrored in y for the right hand."""
    return {
        "index": ((0.0, s * 0.035, PALM_LEN), (0, 0, 0)),
        "middle": ((0.0, 0.0, PALM_LEN), (0, 0, 0)),
        "ring": ((0.0, -s * 0.035, PALM_LEN), (0, 0, 0)),
        "thumb": ((0.02, s * 0.05, 0.06), (0.0, 0.0, 0.0)),
    }


def build_hand(side, s):
    add_joint(f"{side}_hand_mount_joint", "fixed", f"{side}_arm_link7", f"{side}_hand_palm_link",
              (0, 0, PALM_OFFSET), comment=f"{side} hand rigidly on the flange")
    add_link(f"{side}_hand_palm_link", PALM_MASS, (0.0, 0, 0.055),
             box_inertia(PALM_MASS, 0.05, 0.10, PALM_LEN), "palm 0.05 x 0.10 x 0.11 m")
    for f, (xyz, rpy) in finger_bases(s).items():
        parent = f"{side}_hand_palm_link"
        for k, ((suf, h, m, r), (lo, up, eff)) in enumerate(zip(FINGER, FINGER_LIMITS), start=1):
            ax = (1, 0, 0) if k == 1 else (0, 1, 0)
            org = xyz if k == 1 else (0, 0, FINGER[k - 2][1])
            add_joint(f"{side}_hand_{f}_joint{k}", "revolute", parent, f"{side}_hand_{f}_{suf}",
                      org, rpy if k == 1 else (0, 0, 0), ax, lo, up, eff, 3.0,
                      f"{side} hand {f} " + ("abduction" if k == 1 else "flexion"))
            add_link(f"{side}_hand_{f}_{suf}", m, (0, 0, h / 2), cyl_inertia(m, r, h, "z"),
                     f"{f} phalanx {k}")
            parent = f"{side}_hand_{f}_{suf}"


def build_head():
    add_joint("neck_pan_joint", "revolute", "torso_link4", "neck_link", (0, 0, 0.32), (0, 0, 0),
              (0, 0, 1), -1.57, 1.57, 10.0, 2.0, "neck pan, position-controlled")
    add_link("neck_link", 0.4, (0, 0, 0.05), cyl_inertia(0.4, 0.04, 0.10, "z"), "pan unit")
    add_joint("neck_tilt_joint", "revolute", "neck_link", "head_link", (0, 0, 0.10), (0, 0, 0),
              (0, 1, 0), -0.6, 0.8, 10.0, 2.0, "neck tilt, position-controlled")
    add_link("head_link", 1.5, (0.03, 0, 0.07), box_inertia(1.5, 0.14, 0.22, 0.14),
             "stereo sensor head 0.14 x 0.22 x 0.14 m")


def build():
    build_platform_legs()
    build_torso()
    add_joint("torso_chest_joint", "fixed", "torso_link3", "torso_link4", (0, 0, CHEST_Z),
              comment="chest rigidly on torso_link3 (real Justin: 4th torso joint coupled to the 3rd)")
    add_link("torso_link4", CHEST_MASS, (0, 0, 0.16), box_inertia(CHEST_MASS, 0.20, 0.24, 0.32),
             "chest / shoulder housing 0.20 x 0.24 x 0.32 m")
    # children of every link are written in alphabetical order of their joint names, so that
    # the URDF file order and urdfdom's (name-sorted) child order give the same depth-first order
    build_arm("left")
    build_head()
    build_arm("right")


# platform_link is fixed to world
joints.append(dict(name="platform_fixed_joint", type="fixed", parent="world", child="platform_link",
                   xyz=(0, 0, 0), rpy=(0, 0, 0), axis=None, lower=None, upper=None, effort=None,
                   velocity=None, comment="planar x/y/yaw of the platform is not part of q"))
link_order.append("platform_link")
build()

# ----------------------------------------------------------------------------------------
# Swept-sphere volumes (28 volumes, 78 points)
# ----------------------------------------------------------------------------------------


def box_pts(x0, x1, y0, y1, z0, z1):
    return [(x, y, z) for x in (x0, x1) for y in (y0, y1) for z in (z0, z1)]


VOLUMES = []  # (group comment, name, link, radius, points)


def vol(group, name, link, r, pts):
    VOLUMES.append((group, name, link, r, [tuple(round(c, 4) for c in p) for p in pts]))


def build_volumes():
    for side in ARM_NAMES:
        s = 1 if side == "left" else -1
        g = f"{side} arm (8 volumes, 21 points)"
        a = f"{side}_arm_link"
        vol(g, f"{side}_shoulder", a + "1", 0.075, [(0, 0, 0.06), (0, 0, 0.20)])
        vol(g, f"{side}_upper_arm_a", a + "2", 0.07, [(0, 0, 0.0), (0, 0, 0.20)])
        vol(g, f"{side}_upper_arm_b", a + "3", 0.068, [(0, 0, 0.02), (0, 0, 0.20)])
        vol(g, f"{side}_elbow", a + "4", 0.068, [(0, 0, 0.0), (0, 0, 0.175)])
        vol(g, f"{side}_forearm", a + "5", 0.063, [(0, 0, 0.02), (0, 0, 0.195)])
        vol(g, f"{side}_wrist", a + "6", 0.07, [(0, 0, 0.02)])
        vol(g, f"{side}_flange", a + "7", 0.05, [(0, 0, 0.02), (0, 0, 0.06)])
        # hand: box over palm and every finger configuration (fingers have no own volume)
        vol(g, f"{side}_hand", f"{side}_hand_palm_link", 0.03,
            [(x, s * y, z) for (x, y, z) in box_pts(-0.012, 0.13, -0.06, 0.075, 0.03, 0.235)])
    g = "mobile platform (5 volumes, 16 points)"
    vol(g, "platform_base", "platform_link", 0.05, box_pts(-0.25, 0.25, -0.20, 0.20, 0.15, 0.45))
    for leg in LEGS:
        # covers the leg beam and the wheel at any steering angle (wheel is a disc r 0.07,
        # width 0.04 centred 0.08 m below the leg tip: farthest point 0.073 m from the centre)
        vol(g, f"leg_{leg}", f"leg_{leg}_link", 0.075, [(0.0, 0, 0.0), (LEG_LEN, 0, -0.075)])
    g = "torso (4 volumes, 10 points)"
    vol(g, "torso_base", "torso_link1", 0.115, [(0, 0, 0.02), (0, 0, 0.10)])
    vol(g, "torso_lower", "torso_link2", 0.095, [(0, 0, 0.03), (0, 0, 0.27)])
    vol(g, "torso_upper", "torso_link3", 0.095, [(0, 0, 0.03), (0, 0, 0.22)])
    vol(g, "chest", "torso_link4", 0.10, [(0, y, z) for y in (-0.06, 0.06) for z in (0.04, 0.24)])
    g = "head (2 volumes, 6 points)"
    vol(g, "neck", "neck_link", 0.045, [(0, 0, 0.0), (0, 0, 0.08)])
    vol(g, "head", "head_link", 0.07, [(x, y, 0.07) for x in (-0.0, 0.07) for y in (-0.05, 0.05)])
    g = "floor (1 volume, 4 points)"
    vol(g, "floor", "world", 0.01, [(x, y, -0.01) for x in (-2.5, 2.5) for y in (-2.5, 2.5)])


build_volumes()

POSITION_JOINTS = ["neck_pan_joint", "neck_tilt_joint"] + [
    f"{k}_{leg}_{t}" for leg in LEGS for k, t in (("leg", "joint"), ("wheel", "steer_joint"))]
POSITION_JOINTS = ["neck_pan_joint", "neck_tilt_joint"] + [
    n for leg in LEGS for n in (f"leg_{leg}_joint", f"wheel_{leg}_steer_joint")]

# ----------------------------------------------------------------------------------------
# Writers
# ----------------------------------------------------------------------------------------


def fmt(v):
    if v is None:
        return ""
    r = round(float(v), 6)
    if r == 0:
        r = 0.0
    return repr(r)


def vec(v):
    return " ".join(fmt(c) for c in v)


GROUP_BANNERS = {
    "platform_fixed_joint": "Mobile platform: body fixed to world (its planar motion is not in q)",
    "leg_fl_joint": "Platform & legs: 4 x (leg swing + wheel steering), position-controlled",
    "torso_joint1": "Torso: 3 DoF, torque-controlled (yaw, pitch, pitch) + rigid chest",
    "neck_pan_joint": "Head & neck: pan-tilt unit, position-controlled",
    "left_arm_joint1": "Left arm: 7 DoF LWR-III-like, torque-controlled",
    "left_hand_mount_joint": "Left hand: DLR-Hand-II-like, 4 fingers x 3 joints, torque-controlled",
    "right_arm_joint1": "Right arm: 7 DoF LWR-III-like, torque-controlled",
    "right_hand_mount_joint": "Right hand: DLR-Hand-II-like, 4 fingers x 3 joints, torque-controlled",
}


def write_urdf(path):
    out = ['<?xml version="1.0"?>',
           "<!-- Justin-like humanoid: a public-data STAND-IN for DLR's Rollin' Justin, not DLR data.",
           "     Generated by generate_model.py; sources of every number in README.md.",
           "     No <collision> elements: all collision volumes are in justin.ssv.yaml.",
           "     Frames: z up, x forward, y left. Joints listed depth-first from the root. -->",
           '<robot name="justin">', "", '  <link name="world"/>  <!-- massless root; the floor volume sits here -->']
    for j in joints:
        if j["name"] in GROUP_BANNERS:
            out += ["", f"  <!-- ===== {GROUP_BANNERS[j['name']]} ===== -->"]
        if j["comment"]:
            out.append(f"  <!-- {j['name']}: {j['comment']} -->")
        out.append(f'  <joint name="{j["name"]}" type="{j["type"]}">')
        out.append(f'    <parent link="{j["parent"]}"/>')
        out.append(f'    <child link="{j["child"]}"/>')
        out.append(f'    <origin xyz="{vec(j["xyz"])}" rpy="{vec(j["rpy"])}"/>')
        if j["type"] != "fixed":
            out.append(f'    <axis xyz="{vec(j["axis"])}"/>')
            out.append(f'    <limit lower="{fmt(j["lower"])}" upper="{fmt(j["upper"])}" '
                       f'effort="{fmt(j["effort"])}" velocity="{fmt(j["velocity"])}"/>')
        out.append("  </joint>")
        l = links[j["child"]]
        if l["comment"]:
            out.append(f"  <!-- {j['child']}: {l['comment']}, {fmt(l['mass'])} kg -->")
        out.append(f'  <link name="{j["child"]}">')
        out.append("    <inertial>")
        out.append(f'      <origin xyz="{vec(l["com"])}" rpy="0 0 0"/>')
        out.append(f'      <mass value="{fmt(l["mass"])}"/>')
        ixx, iyy, izz = l["inertia"]
        out.append(f'      <inertia ixx="{ixx:.6g}" ixy="0" ixz="0" iyy="{iyy:.6g}" iyz="0" izz="{izz:.6g}"/>')
        out.append("    </inertial>")
        out.append("  </link>")
    out += ["", "</robot>", ""]
    open(path, "w").write("\n".join(out))


def write_ssv(path):
    out = ["# Swept-sphere volume (SSV) collision model of the Justin-like stand-in (paper Fig. 2):",
           "# 28 volumes (left arm 8, right arm 8, mobile platform 5, torso 4, head 2, floor 1),",
           "# 78 generating points. Each volume: convex hull of `points` (link frame, m) grown by",
           "# `radius` (m). Generated by generate_model.py; see README.md for the sources.",
           "name: justin",
           "parameters:            # the paper's experiment values",
           "  d_start: 0.15        # m   field onset distance (14)",
           "  F_max: 25.0          # N   maximum repulsive force (15), default for every volume",
           "  n_p: 25              # closest pairs given a field (III.A)",
           "  zeta: [0.7, 0.7]     # zeta_1, zeta_2 of (28)",
           "  d_geom: 0.005        # m   geometric minimum distance (IV.G.3)",
           "  d_os: {constant: 0.01, per_speed: 0.02}   # d_os = constant + per_speed * approach speed",
           "  admittance: {stiffness: 100.0, damping_ratio: 1.0}   # (31) K_pc, zeta of D_pc",
           "  cycle_period: 0.001  # s",
           "  gravity: [0, 0, -9.81]",
           "control:",
           "  default: torque      # torso 3 + arms 2x7 + hands 2x12 = 41 torque-controlled joints",
           "  position:            # head & neck 2 + platform legs 8 = 10 position-controlled joints"]
    for n in POSITION_JOINTS:
        out.append(f"    - {n}")
    out.append("volumes:")
    group = None
    for g, name, link, r, pts in VOLUMES:
        if g != group:
            out.append(f"  # ---- {g} ----")
            group = g
        out.append(f"  - name: {name}")
        out.append(f"    link: {link}")
        out.append(f"    radius: {fmt(r)}")
        out.append("    points: [" + ", ".join("[" + ", ".join(fmt(c) for c in p) + "]" for p in pts) + "]")
    out.append("")
    open(path, "w").write("\n".join(out))


# ----------------------------------------------------------------------------------------
# SRDF: excluded pairs (76 of 378 -> 302 checked) and named states
# ----------------------------------------------------------------------------------------


def vol_link(name):
    return next(v[2] for v in VOLUMES if v[1] == name)


def exclusions():
    """(link1, link2, reason, comment) -- every volume is on its own link, so link pairs and
    volume pairs correspond one to one."""
    vol_links = [v[2] for v in VOLUMES]
    parent = {j["child"]: j["parent"] for j in joints}
    out = []
    # Adjacent: the two volume links are connected by one joint
    for j in joints:
        if j["parent"] in vol_links and j["child"] in vol_links:
            out.append((j["parent"], j["child"], "Adjacent", f"joint {j['name']}"))
    assert len(out) == 27, len(out)
    legs = [f"leg_{l}_link" for l in LEGS]
    for l in legs:
        out.append(("world", l, "Always in contact: wheel on floor",
                    "the leg volume encloses the wheel, which stands on the floor"))
    for side in ARM_NAMES:
        out.append((f"{side}_arm_link5", f"{side}_arm_link7", "Always in contact: wrist",
                    "only joint 6 between them; the flange stays inside the forearm's end cap"))
        out.append((f"{side}_arm_link6", f"{side}_hand_palm_link", "Constant distance: wrist",
                    "only joint 7 (rotation about the wrist sphere's axis) between them: distance fixed at 0.02 m"))
    upper = ["torso_link1", "torso_link2", "torso_link3", "torso_link4", "neck_link",
             "left_arm_link1", "right_arm_link1"]
    for l in upper:
        out.append(("world", l, "Never", "torso/neck/shoulder stay > 0.3 m above the floor"))
    for a, b in itertools.combinations(legs, 2):
        out.append((a, b, "Never", "leg swing limits keep the legs > 0.15 m apart"))
    for l in legs:
        for u in upper:
            out.append((l, u, "Never", "legs stay below z = 0.3 m; torso/neck/shoulders stay > 0.25 m away"))
    assert len(out) == 76, len(out)
    return out


def mirror_left(q_left):
    """Right-arm values mirroring left-arm values (the right mount is the left one mirrored
    in y): joints 1, 3, 5, 7 change sign, 2, 4, 6 keep it."""
    return {n.replace("left_", "right_"): (-v if n[-1] in "1357" else v) for n, v in q_left.items()}


_HOME_L = {"left_arm_joint1": 1.5708, "left_arm_joint2": 1.3, "left_arm_joint3": -1.5708,
           "left_arm_joint4": 1.2}
STATES = {
    "home": ("relaxed: upper arms down, forearms forward, fingers straight; no pair within 0.04 m",
             dict(**_HOME_L, **mirror_left(_HOME_L))),
    "arms_crossed": ("entangled arms (paper IV/V): forearms crossed in front of the chest, left over "
                     "right; many pairs within d_start, none penetrating",
                     {"left_arm_joint1": 1.12, "left_arm_joint2": 1.47, "left_arm_joint3": -0.48,
                      "left_arm_joint4": 1.97, "right_arm_joint1": -1.01, "right_arm_joint2": 1.70,
                      "right_arm_joint3": 0.55, "right_arm_joint4": 1.26}),
    "arms_forward": ("both arms stretched forward horizontally at shoulder height",
                     {"left_arm_joint2": 1.5708, "right_arm_joint2": 1.5708}),
    "hands_together": ("hands about 4 cm apart in front of the chest (paper Fig. 8: left hand vs right hand)",
                       {"left_arm_joint1": 1.51, "left_arm_joint2": 0.95, "left_arm_joint3": -1.35,
                        "left_arm_joint4": 2.03, "right_arm_joint1": -1.15, "right_arm_joint2": 1.17,
                        "right_arm_joint3": 1.05, "right_arm_joint4": 1.79}),
    "arms_in_front": ("paper Fig. 7 left, start of the throw (sca simulate): both arms in front of the chest, "
                      "right as in hands_together, left hand 0.20 m from the right hand (outside d_start)",
                      {"left_arm_joint1": 1.45, "left_arm_joint2": 0.95, "left_arm_joint3": -1.2,
                       "left_arm_joint4": 1.6, "right_arm_joint1": -1.15, "right_arm_joint2": 1.17,
                       "right_arm_joint3": 1.05, "right_arm_joint4": 1.79}),
    "torso_bent": ("torso bent forward over the platform, head tilted down, arms relaxed, legs spread",
                   dict(torso_joint2=0.8, torso_joint3=-0.3, neck_tilt_joint=0.5, leg_fl_joint=-0.4,
                        leg_fr_joint=0.4, leg_rl_joint=0.4, leg_rr_joint=-0.4,
                        **_HOME_L, **mirror_left(_HOME_L))),
}


def write_srdf(path):
    out = ['<?xml version="1.0"?>',
           "<!-- Justin-like stand-in (not DLR data): semantic description, MoveIt convention.",
           "     Generated by generate_model.py. 28 volumes, each on its own link -> 378 pairs;",
           "     76 disabled here (27 Adjacent, 6 Always in contact, 2 Constant distance, 41 Never) -> 302 checked,",
           "     as in the paper (III.B). 'Never' pairs were confirmed by check_model.py (sample option)",
           "     (minimum over 20000 random configurations, see README.md). -->",
           '<robot name="justin">', ""]
    groups = {
        "torso": [j["name"] for j in joints if j["name"].startswith("torso_joint")],
        "left_arm": [f"left_arm_joint{k}" for k in range(1, 8)],
        "right_arm": [f"right_arm_joint{k}" for k in range(1, 8)],
        "left_hand": [j["name"] for j in joints if j["name"].startswith("left_hand_") and j["type"] != "fixed"],
        "right_hand": [j["name"] for j in joints if j["name"].startswith("right_hand_") and j["type"] != "fixed"],
        "head": ["neck_pan_joint", "neck_tilt_joint"],
        "platform_legs": [n for n in POSITION_JOINTS if n.startswith(("leg_", "wheel_"))],
    }
    for g, js in groups.items():
        out.append(f'  <group name="{g}">')
        out += [f'    <joint name="{n}"/>' for n in js]
        out.append("  </group>")
    out.append('  <group name="all">')
    out += [f'    <group name="{g}"/>' for g in groups]
    out.append("  </group>")
    out.append("")
    out.append("  <!-- named configurations; joints not mentioned are 0 -->")
    for name, (comment, q) in STATES.items():
        out.append(f"  <!-- {name}: {comment} -->")
        out.append(f'  <group_state name="{name}" group="all">')
        out += [f'    <joint name="{n}" value="{fmt(v)}"/>' for n, v in q.items()]
        out.append("  </group_state>")
    out.append("")
    last = None
    for a, b, r, c in exclusions():
        if (r, c) != last:
            out.append(f"  <!-- {r}: {c} -->")
            last = (r, c)
        out.append(f'  <disable_collisions link1="{a}" link2="{b}" reason="{r}"/>')
    out += ["", "</robot>", ""]
    open(path, "w").write("\n".join(out))


if __name__ == "__main__":
    write_urdf(os.path.join(HERE, "justin.urdf"))
    write_ssv(os.path.join(HERE, "justin.ssv.yaml"))
    write_srdf(os.path.join(HERE, "justin.srdf"))
