#!/usr/bin/python3
"""Preview of a packing written by `crush pack` (no ParaView needed): a central slice with the
bonds, the radial solid-fraction profile (wall layering), and the coordination histogram.

Usage: /usr/bin/python3 scripts/plot_packing.py DIR [--out DIR/packing.png]
Reads DIR/spheres.csv (x,y,z,r in m) and DIR/bonds.csv (i,j,...)."""
import argparse
import csv
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402


def read(path):
    with open(path) as f:
        return list(csv.DictReader(row for row in f if not row.startswith("#")))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("--out", help="PNG to write (default DIR/packing.png)")
    a = ap.parse_args()
    spheres = [(float(s["x"]), float(s["y"]), float(s["z"]), float(s["r"])) for s in read(os.path.join(a.dir, "spheres.csv"))]
    bonds = [(int(b["i"]), int(b["j"])) for b in read(os.path.join(a.dir, "bonds.csv"))]
    n = len(spheres)
    cx = sum(s[0] * s[3] ** 3 for s in spheres) / sum(s[3] ** 3 for s in spheres)
    cy = sum(s[1] * s[3] ** 3 for s in spheres) / sum(s[3] ** 3 for s in spheres)
    cz = sum(s[2] * s[3] ** 3 for s in spheres) / sum(s[3] ** 3 for s in spheres)
    rmean = sum(s[3] for s in spheres) / n
    reach = max(math.dist((s[0], s[1], s[2]), (cx, cy, cz)) + s[3] for s in spheres)

    fig, ax = plt.subplots(1, 3, figsize=(15, 4.8))
    # (a) the sub-spheres cut by the plane z = cz, and the bonds between sub-spheres near it
    for x, y, z, r in spheres:
        h = abs(z - cz)
        if h < r:
            ax[0].add_patch(Circle((x * 1e3, y * 1e3), math.sqrt(r * r - h * h) * 1e3, fc="#9ecae1", ec="#3182bd", lw=0.5))
    for i, j in bonds:
        if abs(spheres[i][2] - cz) < rmean and abs(spheres[j][2] - cz) < rmean:
            ax[0].plot([spheres[i][0] * 1e3, spheres[j][0] * 1e3], [spheres[i][1] * 1e3, spheres[j][1] * 1e3], "k-", lw=0.6)
    ax[0].set_aspect("equal")
    ax[0].set_xlim((cx - reach) * 1e3, (cx + reach) * 1e3)
    ax[0].set_ylim((cy - reach) * 1e3, (cy + reach) * 1e3)
    ax[0].set_xlabel("x (mm)")
    ax[0].set_ylabel("y (mm)")
    ax[0].set_title(f"slice z = centre: {n} sub-spheres, {len(bonds)} bonds")

    # (b) solid fraction in spherical shells about the centre: exact, from the volume of each
    # sub-sphere inside a ball of radius rho (the lens of two spheres)
    def inside(d, r, rho):
        if d >= rho + r:
            return 0.0
        if d <= abs(rho - r):
            return 4 / 3 * math.pi * min(r, rho) ** 3
        return math.pi * (rho + r - d) ** 2 * (d * d + 2 * d * r - 3 * r * r + 2 * d * rho + 6 * r * rho - 3 * rho * rho) / (12 * d)

    shells = 30
    edges = [reach * k / shells for k in range(shells + 1)]
    dist = [math.dist((x, y, z), (cx, cy, cz)) for x, y, z, _ in spheres]
    cum = [sum(inside(dist[k], spheres[k][3], e) for k in range(n)) for e in edges]
    vol = [cum[k + 1] - cum[k] for k in range(shells)]
    shell_vol = [4 / 3 * math.pi * (edges[k + 1] ** 3 - edges[k] ** 3) for k in range(shells)]
    ax[1].plot([(edges[k] + edges[k + 1]) / 2 / rmean for k in range(shells)], [vol[k] / shell_vol[k] for k in range(shells)], "o-")
    ax[1].set_xlabel("distance from the centre / mean radius")
    ax[1].set_ylabel("solid fraction in the shell")
    ax[1].set_title("radial profile (layering at the wall)")

    # (c) coordination histogram
    z = [0] * n
    for i, j in bonds:
        z[i] += 1
        z[j] += 1
    ax[2].hist(z, bins=range(0, max(z) + 2), align="left", rwidth=0.8)
    ax[2].set_xlabel("bonds per sub-sphere")
    ax[2].set_ylabel("sub-spheres")
    ax[2].set_title(f"coordination: mean {2 * len(bonds) / n:.2f}")
    fig.tight_layout()
    out = a.out or os.path.join(a.dir, "packing.png")
    fig.savefig(out, dpi=110)
    print(out)


if __name__ == "__main__":
    main()
