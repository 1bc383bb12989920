#!/usr/bin/env python3
"""Check the generated URDFs in models/ against the DH tables they were made from.

For every robot of generate_models.ROBOTS:
  * parse models/<name>.urdf with xml.etree and compute FK base_link -> tool0 by
    walking the URDF joints (revolute, continuous, prismatic, fixed; <mimic>:
    value = multiplier * leader + offset);
  * compute FK directly from the DH table (couplings applied to the DH angles:
    theta_j = q_j + theta_off_j + sum(m * q_leader));
  * compare for 300 random in-limit configurations (random.Random(1)); fail above 1e-9;
  * report dof (non-fixed, non-mimic joints), W sum (sum of joint-origin distances
    from joint 1 to tool0, prismatic joints at their upper limit) and W radial (max
    distance of tool0 from the joint-1 axis over 4000 random in-limit configurations);
  * report non-adjacent collision primitives that overlap at q = 0 (clamped to the
    limits), by sampling the primitive surfaces (approximate, informational only).
Special checks: F200i forearm (link_3) keeps its absolute orientation when joint_2
moves with joint_3 (controller J3) fixed; SCARA table equals the table printed in
paper-robots.md; each file equals the generator's current output.  Every file is also run through `check_urdf` if it is installed.

Exit status 0 if all checks pass.  Python 3 standard library only.
"""

import math
import os
import random
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import generate_models as gm  # noqa: E402

TOL = 1e-9
N_FK = 300
N_REACH = 4000


# ---------------------------------------------------------------------------
# small linear algebra
# ---------------------------------------------------------------------------

def rpy_matrix(r, p, y):
    return gm.matmul(gm.rot_z(y), gm.matmul(gm.rot_y(p), gm.rot_x(r)))


def axis_angle(axis, t):
    """4x4 rotation about a unit axis (Rodrigues)."""
    x, y, z = axis
    c, s, C = math.cos(t), math.sin(t), 1.0 - math.cos(t)
    return [[c + x * x * C, x * y * C - z * s, x * z * C + y * s, 0.0],
            [y * x * C + z * s, c + y * y * C, y * z * C - x * s, 0.0],
            [z * x * C - y * s, z * y * C + x * s, c + z * z * C, 0.0],
            [0.0, 0.0, 0.0, 1.0]]


def apply(T, p):
    return [sum(T[i][k] * p[k] for k in range(3)) + T[i][3] for i in range(3)]


def inverse(T):
    R = [[T[j][i] for j in range(3)] for i in range(3)]
    p = [-sum(R[i][k] * T[k][3] for k in range(3)) for i in range(3)]
    return gm.from_rp(R, p)


def deviation(A, B):
    """(position error [m], rotation error [rad] ~ |R_A - R_B|_F / sqrt 2)."""
    dp = math.sqrt(sum((A[i][3] - B[i][3]) ** 2 for i in range(3)))
    dr = math.sqrt(sum((A[i][j] - B[i][j]) ** 2 for i in range(3) for j in range(3)))
    return dp, dr / math.sqrt(2.0)


def norm(v):
    return math.sqrt(sum(c * c for c in v))


# ---------------------------------------------------------------------------
# URDF parsing and FK
# ---------------------------------------------------------------------------

def floats(s, default):
    return [float(v) for v in s.split()] if s is not None else list(default)


class Urdf:
    def __init__(self, path):
        root = ET.parse(path).getroot()
        self.name = root.get("name")
        self.links = {}
        self.nonprimitive = []     # links with mesh (non-primitive) collision geometry
        for l in root.findall("link"):
            geoms = []
            for c in l.findall("collision"):
                o = c.find("origin")
                xyz = floats(o.get("xyz") if o is not None else None, (0, 0, 0))
                rpy = floats(o.get("rpy") if o is not None else None, (0, 0, 0))
                T = rpy_matrix(*rpy)
                T[0][3], T[1][3], T[2][3] = xyz
                g = c.find("geometry")[0]
                if g.tag == "sphere":
                    geoms.append(("sphere", T, float(g.get("radius"))))
                elif g.tag == "cylinder":
                    geoms.append(("cylinder", T, float(g.get("radius")), float(g.get("length"))))
                elif g.tag == "box":
                    geoms.append(("box", T, floats(g.get("size"), ())))
                else:
                    self.nonprimitive.append(l.get("name"))
            self.links[l.get("name")] = geoms
        self.joints = {}
        self.by_child = {}
        for j in root.findall("joint"):
            o = j.find("origin")
            xyz = floats(o.get("xyz") if o is not None else None, (0, 0, 0))
            rpy = floats(o.get("rpy") if o is not None else None, (0, 0, 0))
            T = rpy_matrix(*rpy)
            T[0][3], T[1][3], T[2][3] = xyz
            ax = j.find("axis")
            axis = floats(ax.get("xyz") if ax is not None else None, (1, 0, 0))
            n = norm(axis)
            axis = [c / n for c in axis]
            lim = j.find("limit")
            mim = j.find("mimic")
            jd = dict(name=j.get("name"), type=j.get("type"),
                      parent=j.find("parent").get("link"), child=j.find("child").get("link"),
                      origin=T, axis=axis,
                      lower=float(lim.get("lower", 0)) if lim is not None else None,
                      upper=float(lim.get("upper", 0)) if lim is not None else None,
                      mimic=None if mim is None else (mim.get("joint"),
                                                       float(mim.get("multiplier", 1)),
                                                       float(mim.get("offset", 0))))
            self.joints[jd["name"]] = jd
            self.by_child[jd["child"]] = jd

    def chain(self, tip="tool0", root="base_link"):
        out, link = [], tip
        while link != root:
            j = self.by_child[link]
            out.append(j)
            link = j["parent"]
        return out[::-1]

    def variables(self):
        return [j for j in self.chain() if j["type"] != "fixed" and j["mimic"] is None]

    def fk(self, q, tip="tool0", all_links=False):
        """q: {variable joint name: value}.  Returns T(base_link -> tip) or {link: T}."""
        T = gm.identity()
        frames = {"base_link": T}
        for j in self.chain(tip):
            if j["mimic"] is not None:
                leader, m, off = j["mimic"]
                v = m * q[leader] + off
            else:
                v = q.get(j["name"], 0.0)
            T = gm.matmul(T, j["origin"])
            if j["type"] in ("revolute", "continuous"):
                T = gm.matmul(T, axis_angle(j["axis"], v))
            elif j["type"] == "prismatic":
                T = gm.matmul(T, gm.trans(*[c * v for c in j["axis"]]))
            frames[j["child"]] = T
        return frames if all_links else T


# ---------------------------------------------------------------------------
# DH FK directly from the tables
# ---------------------------------------------------------------------------

def dh_fk(robot, q, rows=None):
    rows = gm.scaled_dh(robot, rows)
    coup = robot.get("couplings", {})
    T = gm.from_rp(robot["frame0"]["R"], robot["frame0"]["p"])
    for (name, jtype, th, d, a, al, _, _) in rows:
        v = q[name]
        if jtype == "prismatic":
            T = gm.matmul(T, gm.dh(th, d + v, a, al))
        else:
            theta = v + th + sum(m * q[leader] for leader, m in coup.get(name, []))
            T = gm.matmul(T, gm.dh(theta, d, a, al))
    return gm.matmul(T, gm.from_rp(robot["tool"]["R"], robot["tool"]["p"]))


def sample(vars_, rng):
    q = {}
    for j in vars_:
        if j["type"] == "continuous":
            q[j["name"]] = rng.uniform(-math.pi, math.pi)
        else:
            q[j["name"]] = rng.uniform(j["lower"], j["upper"])
    return q


# ---------------------------------------------------------------------------
# reach estimates
# ---------------------------------------------------------------------------

def w_sum(u):
    total = 0.0
    for j in u.chain()[1:]:
        p = [j["origin"][i][3] for i in range(3)]
        pj = u.by_child[j["parent"]]
        if pj["type"] == "prismatic":          # parent joint moved to its upper limit
            p = [p[i] + pj["upper"] * pj["axis"][i] for i in range(3)]
        total += norm(p)
    return total


def w_radial(u, rng):
    j1 = u.chain()[0]
    o = [j1["origin"][i][3] for i in range(3)]
    ax = [sum(j1["origin"][i][k] * j1["axis"][k] for k in range(3)) for i in range(3)]
    best = 0.0
    vars_ = u.variables()
    for _ in range(N_REACH):
        T = u.fk(sample(vars_, rng))
        v = [T[i][3] - o[i] for i in range(3)]
        t = sum(v[i] * ax[i] for i in range(3))
        best = max(best, norm([v[i] - t * ax[i] for i in range(3)]))
    return best


# ---------------------------------------------------------------------------
# approximate overlap test of collision primitives (informational)
# ---------------------------------------------------------------------------

def surface_points(g, n=400):
    kind, T = g[0], g[1]
    pts = []
    if kind == "sphere":
        r = g[2]
        for k in range(n):
            z = 1.0 - 2.0 * (k + 0.5) / n
            rho = math.sqrt(max(0.0, 1.0 - z * z))
            phi = k * math.pi * (3.0 - math.sqrt(5.0))
            pts.append((r * rho * math.cos(phi), r * rho * math.sin(phi), r * z))
    elif kind == "cylinder":
        r, L = g[2], g[3]
        for a in range(24):
            phi = 2 * math.pi * a / 24
            for b in range(13):
                pts.append((r * math.cos(phi), r * math.sin(phi), -L / 2 + L * b / 12))
            for rr in (0.0, 0.5 * r, r):
                pts.append((rr * math.cos(phi), rr * math.sin(phi), -L / 2))
                pts.append((rr * math.cos(phi), rr * math.sin(phi), L / 2))
    else:
        sx, sy, sz = g[2]
        m = 7
        for a in range(m):
            for b in range(m):
                u, v = -0.5 + a / (m - 1), -0.5 + b / (m - 1)
                for s in (-0.5, 0.5):
                    pts.append((s * sx, u * sy, v * sz))
                    pts.append((u * sx, s * sy, v * sz))
                    pts.append((u * sx, v * sy, s * sz))
    return [apply(T, p) for p in pts]


def inside(g, p, eps=1e-6):
    kind, T = g[0], g[1]
    x, y, z = apply(inverse(T), p)
    if kind == "sphere":
        return x * x + y * y + z * z < (g[2] - eps) ** 2
    if kind == "cylinder":
        return abs(z) < g[3] / 2 - eps and x * x + y * y < (g[2] - eps) ** 2
    sx, sy, sz = g[2]
    return abs(x) < sx / 2 - eps and abs(y) < sy / 2 - eps and abs(z) < sz / 2 - eps


def world_geoms(u, frames, link):
    return [(g[0], gm.matmul(frames[link], g[1])) + tuple(g[2:]) for g in u.links[link]]


def adjacent_pairs(u):
    """Links with geometry that are joined directly or through geometry-less links."""
    def geometric_parent(link):
        while link in u.by_child:
            link = u.by_child[link]["parent"]
            if u.links[link]:
                return link
        return None
    pairs = set()
    for link in u.links:
        if u.links[link]:
            p = geometric_parent(link)
            if p is not None:
                pairs.add(frozenset((link, p)))
    return pairs


def zero_config_contacts(u):
    q = {}
    for j in u.variables():
        lo = j["lower"] if j["lower"] is not None else -math.inf
        hi = j["upper"] if j["upper"] is not None else math.inf
        q[j["name"]] = min(max(0.0, lo), hi)
    frames = u.fk(q, all_links=True)
    adj = adjacent_pairs(u)
    links = [l for l in frames if u.links.get(l)]
    contacts = []
    for i, a in enumerate(links):
        for b in links[i + 1:]:
            if frozenset((a, b)) in adj:
                continue
            ga, gb = world_geoms(u, frames, a), world_geoms(u, frames, b)
            hit = any(inside(y, p) for x in ga for p in surface_points(x) for y in gb) or \
                any(inside(x, p) for y in gb for p in surface_points(y) for x in ga)
            if hit:
                contacts.append("%s-%s" % (a, b))
    return contacts


# ---------------------------------------------------------------------------

def check_f200i_coupling(u, rng):
    """Forearm (link_3) orientation must not change when joint_2 moves, joint_3 fixed."""
    worst = 0.0
    vars_ = u.variables()
    for _ in range(100):
        q = sample(vars_, rng)
        A = u.fk(q, tip="link_3")
        q2 = dict(q)
        q2["joint_2"] += rng.uniform(-0.5, 0.5)
        B = u.fk(q2, tip="link_3")
        worst = max(worst, deviation(A, B)[1])
    return worst


def check_dual_arm(d):
    """The two-arm model: file = generator output, FK of each arm = its DH table, no
    zero-configuration contacts between non-adjacent links.  Returns (ok, message)."""
    robot = gm.DUAL_ARM
    path = os.path.join(d, robot["name"] + ".urdf")
    u = Urdf(path)
    ok = True
    with open(path) as f:
        if f.read() != gm.dual_arm_urdf():
            print("%s: file differs from generate_models.py output (regenerate)" % path)
            ok = False
    rng = random.Random(1)
    dp = dr = 0.0
    frames_zero = {}
    for side in ("left", "right"):
        tip = side + "_tool"
        vars_ = [j for j in u.chain(tip) if j["type"] != "fixed"]
        ok = ok and len(vars_) == len(robot["dh"])
        for _ in range(N_FK):
            q = sample(vars_, rng)
            T = gm.identity()
            for j in u.chain(tip):
                T = gm.matmul(T, j["origin"])
                if j["type"] != "fixed":
                    T = gm.matmul(T, axis_angle(j["axis"], q[j["name"]]))
            R = gm.matmul(gm.trans(0, 0, robot["torso_height"]),
                          gm.trans(*robot["mounts"][side]))
            for (name, _, th, dd, a, al, _, _) in robot["dh"]:
                R = gm.matmul(R, gm.dh(q[side + "_" + name] + th, dd, a, al))
            R = gm.matmul(R, gm.from_rp(robot["tool"]["R"], robot["tool"]["p"]))
            a_, b_ = deviation(T, R)
            dp, dr = max(dp, a_), max(dr, b_)
        T = gm.identity()
        frames_zero["base_link"] = T
        for j in u.chain(tip):
            T = gm.matmul(T, j["origin"])
            frames_zero[j["child"]] = T
    adj = adjacent_pairs(u)
    links = [l for l in frames_zero if u.links.get(l)]
    contacts = []
    for i, a in enumerate(links):
        for b in links[i + 1:]:
            if frozenset((a, b)) in adj:
                continue
            ga, gb = world_geoms(u, frames_zero, a), world_geoms(u, frames_zero, b)
            if any(inside(y, p) for x in ga for p in surface_points(x) for y in gb) or \
                    any(inside(x, p) for y in gb for p in surface_points(y) for x in ga):
                contacts.append("%s-%s" % (a, b))
    ok = ok and dp <= TOL and dr <= TOL and not contacts and not u.nonprimitive
    return ok, ("%-8s two 7-dof arms: max dp %.2e m, max dR %.2e rad (both arms vs DH), "
                "zero-config contacts: %s%s" % (robot["name"], dp, dr,
                                               ", ".join(contacts) if contacts else "none",
                                               "" if ok else "   <-- FAIL"))


def main():
    d = gm.models_dir()
    ok = True
    have_check_urdf = shutil.which("check_urdf") is not None
    print("%-8s %-7s %4s %10s %10s %7s %8s %9s  %s"
          % ("model", "paper", "dof", "max dp[m]", "max dR", "W paper", "W sum", "W radial",
             "zero-config contacts (non-adjacent)"))
    for robot in gm.ROBOTS:
        path = os.path.join(d, robot["name"] + ".urdf")
        u = Urdf(path)
        with open(path) as f:
            if f.read() != gm.dh_to_urdf(robot):
                print("%s: file differs from generate_models.py output (regenerate)" % path)
                ok = False
        rng = random.Random(1)
        vars_ = u.variables()
        dp = dr = 0.0
        for _ in range(N_FK):
            q = sample(vars_, rng)
            a, b = deviation(u.fk(q), dh_fk(robot, q))
            dp, dr = max(dp, a), max(dr, b)
            if "paper_dh" in robot:   # the table as printed must give the same FK
                a, b = deviation(u.fk(q), dh_fk(robot, q, robot["paper_dh"]))
                dp, dr = max(dp, a), max(dr, b)
        wr = w_radial(u, random.Random(1))
        contacts = zero_config_contacts(u)
        good = dp <= TOL and dr <= TOL and len(vars_) == len(robot["dh"])
        if u.chain()[0]["parent"] != "base_link" or "tool0" not in u.links or u.nonprimitive:
            good = False
        print("%-8s %-7s %4d %10.2e %10.2e %7.2f %8.3f %9.3f  %s%s"
              % (robot["name"], robot["paper"], len(vars_), dp, dr, robot["W"], w_sum(u), wr,
                 ", ".join(contacts) if contacts else "none", "" if good else "   <-- FAIL"))
        ok = ok and good
        if robot["name"] == "f200i":
            dev = check_f200i_coupling(u, random.Random(2))
            # the same test with the opposite mimic sign, to show that it is decisive
            u.joints["joint_3_from_j2"]["mimic"] = ("joint_2", -1.0, 0.0)
            dev_neg = check_f200i_coupling(u, random.Random(2))
            u.joints["joint_3_from_j2"]["mimic"] = ("joint_2", 1.0, 0.0)
            print("         F200i: forearm orientation change when joint_2 moves "
                  "(joint_3 fixed): %.1e rad with multiplier +1 (%.2f rad with -1)"
                  % (dev, dev_neg))
            ok = ok and dev <= TOL and dev_neg > 0.1
        if have_check_urdf:
            r = subprocess.run(["check_urdf", path], stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, universal_newlines=True)
            if r.returncode != 0:
                print("         check_urdf FAILED:\n" + r.stdout)
                ok = False
    dual_ok, dual_message = check_dual_arm(d)
    print(dual_message)
    ok = ok and dual_ok
    if have_check_urdf:
        path = os.path.join(d, gm.DUAL_ARM["name"] + ".urdf")
        r = subprocess.run(["check_urdf", path], stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, universal_newlines=True)
        if r.returncode != 0:
            print("         check_urdf FAILED:\n" + r.stdout)
            ok = False
    print("check_urdf: %s" % ("all files pass" if have_check_urdf and ok else
                              "not installed (skipped)" if not have_check_urdf else "see above"))
    print("RESULT: %s" % ("OK" if ok else "FAILED"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
