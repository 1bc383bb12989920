#!/usr/bin/env python3
"""Generate the URDF models of the paper's eleven test manipulators (and the two-arm model).

Paper: "Inverse kinematics by numerical and analytical cyclic coordinate descent"
(Robotica), Table II.  The kinematic data (standard DH tables, joint limits, tool
transforms) are transcribed from paper-robots.md (shared project data); see
models/README.md for the provenance of every number and for what is assumed.

Usage (from the repository root):

    python3 models/tools/generate_models.py      # writes models/*.urdf
    python3 models/tools/check_models.py         # verifies them

Python 3 standard library only.

DH convention (standard / distal):  T_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)
  revolute:  theta_i = q_i + theta_offset_i
  prismatic: d_i(q)  = q_i + d_i
URDF layout produced by dh_to_urdf():
  base_link --joint_1--> link_1 --joint_2--> link_2 ... link_n --tool0_joint--> tool0
  joint_1 origin      = DH frame 0 in base_link, axis 0 0 1
  joint_{i+1} origin  = Rz(theta_offset_i) Tz(d_i) Tx(a_i) Rx(alpha_i), axis 0 0 1
  tool0_joint origin  = Rz(theta_offset_n) Tz(d_n) Tx(a_n) Rx(alpha_n) * T_tool
Couplings that URDF cannot state directly are written as extra coincident joints
(`<mimic>`, type continuous) placed just before the coupled joint, see COUPLINGS below.
"""

import math
import os

PI = math.pi


def deg(x):
    """Degrees -> radians (the tables give angles in degrees)."""
    return math.radians(x)


# ---------------------------------------------------------------------------
# 4x4 homogeneous transforms as nested lists (no numpy).
# ---------------------------------------------------------------------------

def identity():
    return [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]]


def matmul(A, B):
    return [[sum(A[i][k] * B[k][j] for k in range(4)) for j in range(4)]
            for i in range(4)]


def rot_x(t):
    c, s = math.cos(t), math.sin(t)
    return [[1.0, 0.0, 0.0, 0.0], [0.0, c, -s, 0.0], [0.0, s, c, 0.0], [0.0, 0.0, 0.0, 1.0]]


def rot_y(t):
    c, s = math.cos(t), math.sin(t)
    return [[c, 0.0, s, 0.0], [0.0, 1.0, 0.0, 0.0], [-s, 0.0, c, 0.0], [0.0, 0.0, 0.0, 1.0]]


def rot_z(t):
    c, s = math.cos(t), math.sin(t)
    return [[c, -s, 0.0, 0.0], [s, c, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]]


def trans(x, y, z):
    T = identity()
    T[0][3], T[1][3], T[2][3] = float(x), float(y), float(z)
    return T


def from_rp(R, p):
    """Transform from a 3x3 rotation (rows) and a translation."""
    T = identity()
    for i in range(3):
        for j in range(3):
            T[i][j] = float(R[i][j])
        T[i][3] = float(p[i])
    return T


def dh(theta, d, a, alpha):
    """Standard DH: Rz(theta) Tz(d) Tx(a) Rx(alpha)."""
    return matmul(matmul(rot_z(theta), trans(0, 0, d)), matmul(trans(a, 0, 0), rot_x(alpha)))


def rpy_from_matrix(T):
    """URDF rpy (fixed axes X, Y, Z: R = Rz(yaw) Ry(pitch) Rx(roll)).

    Robust at pitch = +-pi/2: yaw is taken first (0 in the singular case) and
    pitch/roll are fitted exactly to Rz(-yaw) R.
    """
    if math.hypot(T[0][0], T[1][0]) < 1e-12:
        yaw = 0.0
    else:
        yaw = math.atan2(T[1][0], T[0][0])
    c, s = math.cos(yaw), math.sin(yaw)
    r00 = c * T[0][0] + s * T[1][0]
    r20 = T[2][0]
    r11 = -s * T[0][1] + c * T[1][1]
    r12 = -s * T[0][2] + c * T[1][2]
    pitch = math.atan2(-r20, r00)
    roll = math.atan2(-r12, r11)
    return roll, pitch, yaw


# ---------------------------------------------------------------------------
# Number formatting: shortest round-trip repr (at most 17 significant digits),
# with numerical noise snapped away (|x| < 1e-15 -> 0, angles within 1e-14 of a
# multiple of pi/2 -> that multiple).  Snapping changes FK by < 1e-14.
# ---------------------------------------------------------------------------

def fmt_len(x):
    x = float(x)
    if abs(x) < 1e-15:
        x = 0.0
    return repr(x)


def fmt_ang(x):
    x = float(x)
    k = round(x / (PI / 2))
    if abs(x - k * (PI / 2)) < 1e-14:
        x = k * (PI / 2)
    if abs(x) < 1e-15:
        x = 0.0
    return repr(x)


def origin_attr(T):
    r, p, y = rpy_from_matrix(T)
    xyz = " ".join(fmt_len(T[i][3]) for i in range(3))
    rpy = " ".join(fmt_ang(v) for v in (r, p, y))
    return 'xyz="%s" rpy="%s"' % (xyz, rpy)


# ---------------------------------------------------------------------------
# Robot data.  One dict per robot.
#   dh rows: (joint name, type, theta_offset [rad], d [m], a [m], alpha [rad],
#             lower, upper)   type: 'revolute' | 'continuous' | 'prismatic'
#   frame0:  DH frame 0 in base_link (rotation whose z is the table's z0, origin)
#   tool:    DH frame n -> tool0 (rotation rows, translation)
#   couplings: {coupled joint: [(leader joint, multiplier), ...]}
#             DH angle of the coupled row = q_joint + theta_off + sum(m * q_leader)
#   radius:  collision cylinder radius [m]
# ---------------------------------------------------------------------------

R_IDENTITY = ((1, 0, 0), (0, 1, 0), (0, 0, 1))
R_FLIP_X = ((-1, 0, 0), (0, 1, 0), (0, 0, -1))      # tool of the ROS-I arms (Ry(pi))
RAD_LWA = 1.5708  # the LWA3 source uses 1.5708 for pi/2 (alpha = 90.0002 deg)

ROBOTS = []

# 1. synthetic_excavator_ec240b (paper-robots.md section 1; no public model)
ROBOTS.append(dict(
    name="ec240b", paper="EC240B", section=1, W=10.47, radius=0.35,
    frame0=dict(R=R_IDENTITY, p=(0, 0, 0)),
    dh=[
        ("swing_joint", "continuous", deg(0), 2.00, 0.30, deg(90), None, None),
        ("boom_joint", "revolute", deg(0), 0.0, 5.70, deg(0), -0.8, 1.1),
        ("arm_joint", "revolute", deg(0), 0.0, 2.97, deg(0), -2.7, -0.5),
        ("bucket_joint", "revolute", deg(0), 0.0, 1.50, deg(0), -2.6, 0.6),
    ],
    tool=dict(R=((1, 0, 0), (0, 0, 1), (0, -1, 0)), p=(0, 0, 0)),
    base=dict(box=(4.6, 3.2, 1.0), xyz=(0, 0, 0.5)),   # undercarriage (invented)
))

# 2. fanuc_lrmate200i (section 2; ros-industrial/fanuc fanuc_lrmate200i_support)
#    Fanuc J3 is measured from the horizontal: urdf_joint_3 = fanuc_J3 + fanuc_J2.
#    joint_3 below is the controller J3; joint_3_from_j2 mimics joint_2 (+1).
ROBOTS.append(dict(
    name="f200i", paper="F200i", section=2, W=0.70, radius=0.045,
    frame0=dict(R=R_IDENTITY, p=(0, 0, 0)),
    dh=[
        ("joint_1", "revolute", deg(0), 0.35, 0.15, deg(-90), -2.79, 2.79),
        ("joint_2", "revolute", deg(-90), 0.0, 0.25, deg(180), -0.58, 2.65),
        ("joint_3", "revolute", deg(0), 0.0, 0.075, deg(-90), -2.61, 2.88),
        ("joint_4", "revolute", deg(0), -0.29, 0.0, deg(90), -3.32, 3.32),
        ("joint_5", "revolute", deg(180), 0.0, 0.0, deg(90), -2.09, 2.09),
        ("joint_6", "revolute", deg(0), -0.08, 0.0, deg(0), -6.28, 6.28),
    ],
    tool=dict(R=R_FLIP_X, p=(0, 0, 0)),
    couplings={"joint_3": [("joint_2", 1.0)]},
    coupling_names={("joint_3", "joint_2"): ("joint_3_from_j2", "link_3_c2")},
))

# 3. fanuc_m710ic50 scaled to the M-710i (section 3; ros-industrial/fanuc
#    fanuc_m710ic_support).  All lengths scaled by 1.71 / 2.05 so that the
#    wrist-centre reach equals the paper's W = 1.71 m; limits unchanged.
F710I_SCALE = 1.71 / 2.05
ROBOTS.append(dict(
    name="f710i", paper="F710i", section=3, W=1.71, radius=0.10, scale=F710I_SCALE,
    frame0=dict(R=R_IDENTITY, p=(0, 0, 0)),
    dh=[
        ("joint_1", "revolute", deg(0), 0.565, 0.15, deg(-90), -3.1415, 3.1415),
        ("joint_2", "revolute", deg(-90), 0.0, 0.87, deg(180), -1.5707, 2.3561),
        ("joint_3", "revolute", deg(0), 0.0, 0.17, deg(-90), -2.7925, 4.8869),
        ("joint_4", "revolute", deg(0), -1.016, 0.0, deg(90), -6.2830, 6.2830),
        ("joint_5", "revolute", deg(180), 0.0, 0.0, deg(90), -2.1816, 2.1816),
        ("joint_6", "revolute", deg(0), -0.175, 0.0, deg(0), -6.2831, 6.2831),
    ],
    tool=dict(R=R_FLIP_X, p=(0, 0, 0)),
))

# 4. motoman_sia20d as IA20 (section 4; ros-industrial/motoman motoman_sia20d_support)
ROBOTS.append(dict(
    name="ia20", paper="IA20", section=4, W=1.34, radius=0.075,
    frame0=dict(R=R_IDENTITY, p=(0, 0, 0)),
    dh=[
        ("joint_s", "revolute", deg(180), 0.41, 0.0, deg(90), -3.1415, 3.1415),
        ("joint_l", "revolute", deg(180), 0.0, 0.0, deg(90), -1.9198, 1.9198),
        ("joint_e", "revolute", deg(0), 0.49, 0.0, deg(90), -2.9670, 2.9670),
        ("joint_u", "revolute", deg(0), 0.0, 0.0, deg(90), -2.2689, 2.2689),
        ("joint_r", "revolute", deg(180), -0.42, 0.0, deg(90), -3.1415, 3.1415),
        ("joint_b", "revolute", deg(180), 0.0, 0.0, deg(90), -1.9198, 1.9198),
        ("joint_t", "revolute", deg(0), -0.18, 0.0, deg(0), -3.1415, 3.1415),
    ],
    tool=dict(R=R_FLIP_X, p=(0, 0, 0)),
))

# 5. synthetic_3roll_wrist_6dof as KRE320L (section 5; no public model)
K320L_DH = [
    ("joint_1", "revolute", deg(0), 0.45, 0.15, deg(-90), -2.9671, 2.9671),
    ("joint_2", "revolute", deg(-90), 0.0, 0.60, deg(180), -1.5708, 2.0944),
    ("joint_3", "revolute", deg(0), 0.0, 0.10, deg(90), -2.4435, 2.6180),
    ("joint_4", "revolute", deg(90), 0.65, 0.0, deg(60), -3.1416, 3.1416),
    ("joint_5", "revolute", deg(180), 0.0, 0.0, deg(60), -3.1416, 3.1416),
    ("joint_6", "revolute", deg(0), 0.10, 0.0, deg(0), -6.2832, 6.2832),
]
K320L_TOOL = dict(R=((0, 1, 0), (-1, 0, 0), (0, 0, 1)), p=(0, 0, 0))
ROBOTS.append(dict(
    name="k320l", paper="K320L", section=5, W=2.72, radius=0.08,
    frame0=dict(R=R_IDENTITY, p=(0, 0, 0)),
    dh=K320L_DH, tool=K320L_TOOL,
))

# 6. KRE443L: the same arm with the assumed coupled wrist (section 6)
#    theta = C phi, C = [[1,0,0],[c54,1,0],[c64,c65,1]], c54=-1, c64=1, c65=-1
#    (joint values of joint_4..joint_6 are the motor angles phi4..phi6)
ROBOTS.append(dict(
    name="k443l", paper="K443L", section=6, W=2.95, radius=0.08,
    frame0=dict(R=R_IDENTITY, p=(0, 0, 0)),
    dh=K320L_DH, tool=K320L_TOOL,
    couplings={"joint_5": [("joint_4", -1.0)],
               "joint_6": [("joint_4", 1.0), ("joint_5", -1.0)]},
))

# 7. kuka_kr16_2 (section 7; ros-industrial/kuka_experimental kuka_kr16_support)
#    z0 points down (A1 axis 0 0 -1): frame 0 = Rx(pi).
ROBOTS.append(dict(
    name="kr16", paper="KR16", section=7, W=1.80, radius=0.10,
    frame0=dict(R=((1, 0, 0), (0, -1, 0), (0, 0, -1)), p=(0, 0, 0)),
    dh=[
        ("joint_a1", "revolute", deg(0), -0.675, 0.26, deg(90), -3.2289, 3.2289),
        ("joint_a2", "revolute", deg(0), 0.0, 0.68, deg(0), -2.7053, 0.6109),
        ("joint_a3", "revolute", deg(90), 0.0, 0.035, deg(-90), -2.2689, 2.6878),
        ("joint_a4", "revolute", deg(0), -0.67, 0.0, deg(90), -6.1087, 6.1087),
        ("joint_a5", "revolute", deg(180), 0.0, 0.0, deg(90), -2.2689, 2.2689),
        ("joint_a6", "revolute", deg(0), -0.158, 0.0, deg(0), -6.1087, 6.1087),
    ],
    tool=dict(R=R_FLIP_X, p=(0, 0, 0)),
))

# 8. katana_6m180 (section 8; uos/katana_driver katana_description), 5 dof.
#    The table's tip katana_gripper_tool_frame is called tool0 here.
ROBOTS.append(dict(
    name="katana", paper="Katana", section=8, W=0.33, radius=0.025,
    frame0=dict(R=R_IDENTITY, p=(0, 0, 0)),
    dh=[
        ("katana_motor1_pan_joint", "revolute", deg(0), 0.2015, 0.0, deg(90), -3.0255, 2.8911),
        ("katana_motor2_lift_joint", "revolute", deg(0), 0.0, 0.19, deg(0), -0.1352, 2.1686),
        ("katana_motor3_lift_joint", "revolute", deg(0), 0.0, 0.139, deg(180), -2.2218, 2.0542),
        ("katana_motor4_lift_joint", "revolute", deg(-90), 0.0, 0.0, deg(90), -2.0333, 1.8761),
        ("katana_motor5_wrist_roll_joint", "revolute", deg(0), -0.3028, 0.0, deg(0), -2.9932, 2.8710),
    ],
    tool=dict(R=((0, 0, 1), (0, 1, 0), (-1, 0, 0)), p=(0, 0, 0)),
))

# 9. schunk_lwa3 (section 9; ipa320/schunk_modular_robotics + ipa320/schunk_robots
#    mounting: 0.5 m pedestal, turned upright).  z0 = -z: frame 0 = Rx(pi).
#    The table's tip arm_7_link is called tool0 here.
LWA3_ARM = [
    ("arm_1_joint", "revolute", deg(180), -0.75, 0.0, RAD_LWA, -3.1415, 3.1415),
    ("arm_2_joint", "revolute", deg(-180), 0.0, 0.0, RAD_LWA, -1.97, 1.97),
    ("arm_3_joint", "revolute", deg(180), -0.408, 0.0, RAD_LWA, -3.1415, 3.1415),
    ("arm_4_joint", "revolute", deg(-180), 0.0, 0.0, RAD_LWA, -1.97, 1.97),
    ("arm_5_joint", "revolute", deg(180), -0.3165, 0.0, RAD_LWA, -3.1415, 3.1415),
    ("arm_6_joint", "revolute", deg(-180), 0.0, 0.0, RAD_LWA, -1.97, 1.97),
    ("arm_7_joint", "revolute", deg(0), -0.1927, 0.0, deg(0), -3.1415, 3.1415),
]
LWA3_TOOL = dict(R=((-1, 0, 0), (0, -1, 0), (0, 0, 1)), p=(0, 0, 0))
ROBOTS.append(dict(
    name="lwa3", paper="LWA3", section=9, W=0.95, radius=0.06,
    frame0=dict(R=((1, 0, 0), (0, -1, 0), (0, 0, -1)), p=(0, 0, 0)),
    dh=LWA3_ARM, tool=LWA3_TOOL,
    base=dict(cylinder=(0.09, 0.04), xyz=(0, 0, 0.02)),
))

# 10. schunk_lwa3 on a synthetic 2 m rail (section 10).  Frame 0 at 0.1 m above the
#     rail base, z0 = +x (the rail direction).  The x0 direction is not printed in
#     paper-robots.md; it is fixed by the next row (theta 180, alpha -90) and the
#     upright arm of section 9: x0 = +y, y0 = +z, i.e. R0 = Ry(pi/2) Rz(pi/2).
#     With it, arm_1 is vertical (z1 = -z) and the arm above the carriage is posed
#     exactly as in section 9.
ROBOTS.append(dict(
    name="p_lwa3", paper="P-LWA3", section=10, W=1.08, radius=0.06,
    frame0=dict(R=((0, 0, 1), (1, 0, 0), (0, 1, 0)), p=(0, 0, 0.1)),
    dh=[("rail_joint", "prismatic", deg(180), 0.0, 0.0, deg(-90), 0.0, 2.0),
        ("arm_1_joint", "revolute", deg(90), -0.75, 0.0, RAD_LWA, -3.1415, 3.1415)]
    + LWA3_ARM[1:],
    tool=LWA3_TOOL,
    # rail (invented): 2.4 m long box below the carriage; carriage box on link_1
    base=dict(box=(2.4, 0.25, 0.06), xyz=(1.0, 0, 0.03)),
    # link_1 frame axes: x = world y, y = world z, z = world x (rail direction)
    link_geometry={"link_1": [dict(box=(0.25, 0.07, 0.30), xyz=(0, 0, 0))]},
))

# 11. synthetic_scara_w086 (section 11; no public model), R-R-P-R.
#     paper-robots.md lists d1 = 0 and d4 = 0.36.  All axes are parallel, so the
#     vertical offset can be split freely; here d1 = 0.45 (the column, arms at
#     0.45 m) and d4 = -0.09 (quill tip 0.09 m below the arm plane at q3 = 0).
#     FK is identical (d1 + d4 = 0.36); check_models.py compares both tables.
ROBOTS.append(dict(
    name="scara", paper="SCARA", section=11, W=0.86, radius=0.05,
    frame0=dict(R=R_IDENTITY, p=(0, 0, 0)),
    dh=[
        ("joint_1", "revolute", deg(0), 0.45, 0.50, deg(0), -2.8798, 2.8798),
        ("joint_2", "revolute", deg(0), 0.0, 0.36, deg(180), -2.5307, 2.5307),
        ("joint_3", "prismatic", deg(0), 0.0, 0.0, deg(180), 0.0, 0.30),
        ("joint_4", "revolute", deg(0), -0.09, 0.0, deg(0), -6.2832, 6.2832),
    ],
    paper_dh=[  # as printed in paper-robots.md section 11
        ("joint_1", "revolute", deg(0), 0.0, 0.50, deg(0), -2.8798, 2.8798),
        ("joint_2", "revolute", deg(0), 0.0, 0.36, deg(180), -2.5307, 2.5307),
        ("joint_3", "prismatic", deg(0), 0.0, 0.0, deg(180), 0.0, 0.30),
        ("joint_4", "revolute", deg(0), 0.36, 0.0, deg(0), -6.2832, 6.2832),
    ],
    tool=dict(R=((1, 0, 0), (0, -1, 0), (0, 0, -1)), p=(0, 0, 0)),
    base=dict(cylinder=(0.12, 0.08), xyz=(0, 0, 0.04)),
    # quill (link_3): shaft through the end of arm 2, 0.35 m long, above the tool
    link_geometry={"link_3": [dict(cylinder=(0.025, 0.30), xyz=(0, 0, -0.17))]},
))


def scaled_dh(robot, rows=None):
    """DH rows with the robot's length scale applied (F710i)."""
    s = robot.get("scale", 1.0)
    rows = robot["dh"] if rows is None else rows
    return [(n, t, th, d * s, a * s, al, lo, up) for (n, t, th, d, a, al, lo, up) in rows]


# ---------------------------------------------------------------------------
# DH -> URDF
# ---------------------------------------------------------------------------

EFFORT, VELOCITY = "100", "2"
MIMIC_TYPE = "continuous"


def coupling_joints(robot, joint):
    """[(mimic joint name, link name, leader, multiplier)] inserted before `joint`."""
    out = []
    names = robot.get("coupling_names", {})
    base_index = joint.split("_")[-1]
    for leader, mult in robot.get("couplings", {}).get(joint, []):
        jn, ln = names.get((joint, leader), (
            "%s_from_%s" % (joint, leader.split("_")[-1]),
            "link_%s_c%s" % (base_index, leader.split("_")[-1])))
        out.append((jn, ln, leader, mult))
    return out


def segment_geometry(p_end, r, trim_end):
    """Primitives for the link body from the link origin to p_end (in link frame).

    The body follows the DH path: first along z (d), then along the common normal
    (a).  The end towards the next joint is shortened by trim_end so that links
    two apart do not touch in the straight configuration.
    """
    x, y, z = p_end
    pts = [(0.0, 0.0, 0.0)]
    if abs(z) > 1e-9:
        pts.append((0.0, 0.0, z))
    if math.hypot(x, y) > 1e-9:
        pts.append((x, y, z))
    if len(pts) == 1:
        return [dict(sphere=r, xyz=(0.0, 0.0, 0.0))]
    segs = list(zip(pts[:-1], pts[1:]))
    out = []
    for k, (p0, p1) in enumerate(segs):
        v = [p1[i] - p0[i] for i in range(3)]
        L = math.sqrt(sum(c * c for c in v))
        u = [c / L for c in v]
        if k == len(segs) - 1:
            L_eff = L - trim_end
        else:
            L_eff = L
        if L_eff < 0.2 * r:
            if k == 0:
                out.append(dict(sphere=r, xyz=p0))
            continue
        c = [p0[i] + 0.5 * L_eff * u[i] for i in range(3)]
        pitch = math.atan2(math.hypot(u[0], u[1]), u[2])
        yaw = math.atan2(u[1], u[0]) if math.hypot(u[0], u[1]) > 1e-12 else 0.0
        out.append(dict(cylinder=(r, L_eff), xyz=tuple(c), rpy=(0.0, pitch, yaw)))
        if k < len(segs) - 1:
            out.append(dict(sphere=r, xyz=p1))   # fills the corner of an L-shaped link
    return out


def geometry_xml(g, indent):
    xyz = " ".join(fmt_len(v) for v in g.get("xyz", (0, 0, 0)))
    rpy = " ".join(fmt_ang(v) for v in g.get("rpy", (0, 0, 0)))
    if "sphere" in g:
        shape = '<sphere radius="%s"/>' % fmt_len(g["sphere"])
    elif "cylinder" in g:
        shape = '<cylinder radius="%s" length="%s"/>' % tuple(fmt_len(v) for v in g["cylinder"])
    else:
        shape = '<box size="%s"/>' % " ".join(fmt_len(v) for v in g["box"])
    lines = []
    for tag in ("visual", "collision"):
        lines.append(indent + "<%s>" % tag)
        lines.append(indent + '  <origin xyz="%s" rpy="%s"/>' % (xyz, rpy))
        lines.append(indent + "  <geometry>%s</geometry>" % shape)
        if tag == "visual":
            lines.append(indent + '  <material name="grey"/>')
        lines.append(indent + "</%s>" % tag)
    return lines


def link_xml(name, geoms):
    lines = ['  <link name="%s">' % name]
    lines.append("    <inertial>")
    lines.append('      <origin xyz="0 0 0" rpy="0 0 0"/>')
    lines.append('      <mass value="1"/>')
    lines.append('      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>')
    lines.append("    </inertial>")
    for g in geoms:
        lines.extend(geometry_xml(g, "    "))
    lines.append("  </link>")
    return lines


def joint_xml(name, jtype, parent, child, T, lower=None, upper=None, mimic=None):
    lines = ['  <joint name="%s" type="%s">' % (name, jtype)]
    lines.append('    <parent link="%s"/>' % parent)
    lines.append('    <child link="%s"/>' % child)
    lines.append("    <origin %s/>" % origin_attr(T))
    if jtype != "fixed":
        lines.append('    <axis xyz="0 0 1"/>')
    if jtype in ("revolute", "prismatic"):
        lines.append('    <limit lower="%s" upper="%s" effort="%s" velocity="%s"/>'
                     % (fmt_len(lower), fmt_len(upper), EFFORT, VELOCITY))
    elif jtype == "continuous" and mimic is None:
        lines.append('    <limit effort="%s" velocity="%s"/>' % (EFFORT, VELOCITY))
    if mimic is not None:
        lines.append('    <mimic joint="%s" multiplier="%s" offset="0"/>'
                     % (mimic[0], repr(float(mimic[1]))))
    lines.append("  </joint>")
    return lines


def dh_to_urdf(robot):
    """Build the URDF text of one robot from its DH table."""
    rows = scaled_dh(robot)
    n = len(rows)
    r = robot["radius"]
    trim = 1.15 * r
    T0 = from_rp(robot["frame0"]["R"], robot["frame0"]["p"])
    Ttool = from_rp(robot["tool"]["R"], robot["tool"]["p"])
    custom = robot.get("link_geometry", {})

    # constant part of row i: the placement of joint i+1 (or tool0) in link_i
    const = [dh(th, d, a, al) for (_, _, th, d, a, al, _, _) in rows]

    out = ['<?xml version="1.0"?>',
           "<!-- Generated by models/tools/generate_models.py; do not edit by hand. -->",
           "<!-- %s (paper Table II), data: paper-robots.md section %d; see models/README.md. -->"
           % (robot["paper"], robot["section"]),
           '<robot name="%s">' % robot["name"],
           '  <material name="grey"><color rgba="0.7 0.7 0.72 1"/></material>']

    # base link
    b = robot.get("base")
    if b is None:
        h = 2.0 * r
        b = dict(cylinder=(1.6 * r, h), xyz=(0, 0, 0.5 * h))
    out += link_xml("base_link", [b])

    parent = "base_link"
    for i, (jname, jtype, th, d, a, al, lo, up) in enumerate(rows):
        # placement of this joint in its parent
        T = T0 if i == 0 else const[i - 1]
        # coincident coupling joints before the real joint
        for (cj, cl, leader, mult) in coupling_joints(robot, jname):
            out += joint_xml(cj, MIMIC_TYPE, parent, cl, T, mimic=(leader, mult))
            out += link_xml(cl, [])
            parent, T = cl, identity()
        child = "link_%d" % (i + 1)
        out += joint_xml(jname, jtype, parent, child, T, lo, up)
        # link body: from this joint origin to the next joint origin (or tool0)
        Tn = const[i] if i < n - 1 else matmul(const[i], Ttool)
        if child in custom:
            geoms = custom[child]
        else:
            p_end = (Tn[0][3], Tn[1][3], Tn[2][3])
            geoms = segment_geometry(p_end, r, trim if i < n - 1 else 0.0)
        out += link_xml(child, geoms)
        parent = child

    Tt = matmul(const[-1], Ttool)
    out += joint_xml("tool0_joint", "fixed", parent, "tool0", Tt)
    # small tool sphere; kept clear of a wrist sphere (radius r) at the last joint
    L = math.sqrt(sum(Tt[i][3] ** 2 for i in range(3)))
    r_tool = min(0.5 * r, 0.9 * (L - r))
    out += link_xml("tool0", [dict(sphere=r_tool, xyz=(0, 0, 0))] if r_tool >= 0.1 * r else [])
    out.append("</robot>")
    return "\n".join(out) + "\n"


# ---------------------------------------------------------------------------
# The two-arm model (not a paper robot): two 7-dof arms on one torso, written by
# this project as a stand-in for a dual-arm workcell (closed-chain planning,
# issue 6).  Arm proportions and limits are those of a typical 7 kg-class
# S-R-S arm (shoulder 0.34 m, upper arm 0.40 m, forearm 0.40 m, flange 0.126 m,
# ranges +-170 / +-120 deg); no manufacturer data or model is used.
# ---------------------------------------------------------------------------

DUAL_ARM = dict(
    name="dual_arm", radius=0.06,
    # base_link: a pedestal column; torso: a shoulder plate 0.85 m above the floor
    base=dict(box=(0.30, 0.30, 0.85), xyz=(0, 0, 0.425)),
    torso_height=0.85,
    torso=dict(box=(0.30, 0.90, 0.10), xyz=(0, 0, 0.05)),
    # arm mounts on top of the torso plate, arms upright at q = 0
    mounts={"left": (0.0, 0.30, 0.10), "right": (0.0, -0.30, 0.10)},
    dh=[
        ("joint_1", "revolute", 0.0, 0.34, 0.0, deg(-90), deg(-170), deg(170)),
        ("joint_2", "revolute", 0.0, 0.0, 0.0, deg(90), deg(-120), deg(120)),
        ("joint_3", "revolute", 0.0, 0.40, 0.0, deg(90), deg(-170), deg(170)),
        ("joint_4", "revolute", 0.0, 0.0, 0.0, deg(-90), deg(-120), deg(120)),
        ("joint_5", "revolute", 0.0, 0.40, 0.0, deg(-90), deg(-170), deg(170)),
        ("joint_6", "revolute", 0.0, 0.0, 0.0, deg(90), deg(-120), deg(120)),
        ("joint_7", "revolute", 0.0, 0.126, 0.0, deg(0), deg(-175), deg(175)),
    ],
    # flange -> tool: a 0.10 m gripper, tool z out of the flange
    tool=dict(R=R_IDENTITY, p=(0, 0, 0.10)),
)


def dual_arm_link_geometry(robot, i):
    """Link i of an arm: the zero-length links (joints 2, 4, 6) are spheres of 1.3 r at the
    joint; the others a cylinder along z shortened by 1.8 r at each end that meets a joint
    sphere, so that links two apart stay clear up to a bend of about 120 deg."""
    rows = robot["dh"]
    r = robot["radius"]
    zero = [abs(d) < 1e-12 and abs(a) < 1e-12 for (_, _, _, d, a, _, _, _) in rows]
    if zero[i]:
        return [dict(sphere=1.3 * r, xyz=(0.0, 0.0, 0.0))]
    _, _, _, d, a, _, _, _ = rows[i]
    length = d + (robot["tool"]["p"][2] if i == len(rows) - 1 else 0.0)
    start = 1.8 * r if i > 0 and zero[i - 1] else 0.0
    end = length - (1.8 * r if i < len(rows) - 1 and zero[i + 1] else 0.0)
    return [dict(cylinder=(r, end - start), xyz=(0.0, 0.0, 0.5 * (start + end)))]


def dual_arm_urdf(robot=DUAL_ARM):
    """The URDF text of the two-arm model."""
    rows = robot["dh"]
    n = len(rows)
    Ttool = from_rp(robot["tool"]["R"], robot["tool"]["p"])
    const = [dh(th, d, a, al) for (_, _, th, d, a, al, _, _) in rows]
    out = ['<?xml version="1.0"?>',
           "<!-- Generated by models/tools/generate_models.py; do not edit by hand. -->",
           "<!-- Two 7-dof arms on one torso: a stand-in written by the project; "
           "see models/README.md. -->",
           '<robot name="%s">' % robot["name"],
           '  <material name="grey"><color rgba="0.7 0.7 0.72 1"/></material>']
    out += link_xml("base_link", [robot["base"]])
    out += joint_xml("torso_joint", "fixed", "base_link", "torso",
                     trans(0, 0, robot["torso_height"]))
    out += link_xml("torso", [robot["torso"]])
    for side in ("left", "right"):
        parent = "torso"
        for i, (jname, jtype, th, d, a, al, lo, up) in enumerate(rows):
            T = trans(*robot["mounts"][side]) if i == 0 else const[i - 1]
            child = "%s_link_%d" % (side, i + 1)
            out += joint_xml("%s_%s" % (side, jname), jtype, parent, child, T, lo, up)
            out += link_xml(child, dual_arm_link_geometry(robot, i))
            parent = child
        Tt = matmul(const[-1], Ttool)
        out += joint_xml("%s_tool_joint" % side, "fixed", parent, "%s_tool" % side, Tt)
        out += link_xml("%s_tool" % side, [dict(sphere=0.5 * robot["radius"], xyz=(0, 0, 0))])
    out.append("</robot>")
    return "\n".join(out) + "\n"


def models_dir():
    return os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))


def main():
    d = models_dir()
    for robot in ROBOTS:
        path = os.path.join(d, robot["name"] + ".urdf")
        with open(path, "w") as f:
            f.write(dh_to_urdf(robot))
        print("wrote models/%s.urdf" % robot["name"])
    path = os.path.join(d, DUAL_ARM["name"] + ".urdf")
    with open(path, "w") as f:
        f.write(dual_arm_urdf())
    print("wrote models/%s.urdf" % DUAL_ARM["name"])


if __name__ == "__main__":
    main()
