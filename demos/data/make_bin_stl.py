#!/usr/bin/env python3
"""Writes bin.stl, the open-top bin of demo 03's scene: an ASCII STL written by the project.

The bin is 0.40 m x 0.40 m x 0.25 m outside, with 0.02 m walls and floor, its frame at the
centre of its underside (z up). Each wall and the floor is a closed box surface (12 triangles),
so the mesh is a union of five closed boxes: FCL treats meshes as surfaces, and thin closed
walls are what a gripper can actually hit.

    python3 demos/data/make_bin_stl.py    (rewrites demos/data/bin.stl next to this script)
"""
import os

OUTER_X, OUTER_Y, HEIGHT, WALL = 0.40, 0.40, 0.25, 0.02


def box(lo, hi):
    """The 12 outward-facing triangles of the box [lo, hi]."""
    x0, y0, z0 = lo
    x1, y1, z1 = hi
    v = [(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0),
         (x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)]
    faces = [((0, 0, -1), (0, 2, 1)), ((0, 0, -1), (0, 3, 2)),   # bottom
             ((0, 0, 1), (4, 5, 6)), ((0, 0, 1), (4, 6, 7)),      # top
             ((0, -1, 0), (0, 1, 5)), ((0, -1, 0), (0, 5, 4)),    # -y
             ((0, 1, 0), (3, 7, 6)), ((0, 1, 0), (3, 6, 2)),      # +y
             ((-1, 0, 0), (0, 4, 7)), ((-1, 0, 0), (0, 7, 3)),    # -x
             ((1, 0, 0), (1, 2, 6)), ((1, 0, 0), (1, 6, 5))]      # +x
    return [(n, tuple(v[i] for i in tri)) for n, tri in faces]


def main():
    hx, hy = OUTER_X / 2, OUTER_Y / 2
    parts = [
        box((-hx, -hy, 0.0), (hx, hy, WALL)),                     # floor
        box((-hx, -hy, WALL), (-hx + WALL, hy, HEIGHT)),          # -x wall
        box((hx - WALL, -hy, WALL), (hx, hy, HEIGHT)),            # +x wall
        box((-hx + WALL, -hy, WALL), (hx - WALL, -hy + WALL, HEIGHT)),  # -y wall
        box((-hx + WALL, hy - WALL, WALL), (hx - WALL, hy, HEIGHT)),    # +y wall
    ]
    lines = ["solid cyclik_bin"]
    for part in parts:
        for n, tri in part:
            lines.append("  facet normal %g %g %g" % n)
            lines.append("    outer loop")
            for p in tri:
                lines.append("      vertex %.4f %.4f %.4f" % p)
            lines.append("    endloop")
            lines.append("  endfacet")
    lines.append("endsolid cyclik_bin")
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "bin.stl")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
