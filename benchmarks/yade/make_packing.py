# make_packing.py -- dense random packing of equal sub-spheres inside a spherical grain, made with
# YADE's own tools (pack.randomDensePack: periodic isotropic compression of a random cloud with
# PeriIsoCompressor, then the periodic cell is tiled and the sub-spheres selected by the keep rule
# below are kept, via the predicate pack.inSphere).
#
# Keep rule: a sub-sphere is kept when |centre| <= D/2 - margin*R.  margin=1 keeps only sub-spheres wholly
# inside the sphere of diameter D (about 410 sub-spheres for the paper's particle, 41 % of the grain volume);
# the default margin=0.5 lets kept sub-spheres protrude by at most R/2 (about 480 sub-spheres, envelope
# diameter about D+R).  The paper's "500 sub-spheres" would need 50 % of the grain volume, which a cut of a
# bulk random packing (solid fraction about 0.64, depleted at the cut) does not reach with margin=1.
#
# Run:   yade -n -x make_packing.py [--diameter 0.6e-3] [--radius 0.03e-3] [--margin 0.5] [--seed 1] [--out spheres.csv]
# Writes a CSV with header x,y,z,r (metres); the grain centre is at the origin.
import argparse, sys, math, json, time

ap = argparse.ArgumentParser(description="random dense packing of equal spheres inside a sphere (YADE)")
ap.add_argument("--diameter", type=float, default=0.6e-3, help="grain diameter D [m] (paper: 0.6 mm)")
ap.add_argument("--radius", type=float, default=0.03e-3, help="sub-sphere RADIUS R [m] (paper: 0.030 mm)")
ap.add_argument("--spheres-in-cell", type=int, default=1500,
                help="number of spheres in the periodic compression cell (randomDensePack spheresInCell)")
ap.add_argument("--margin", type=float, default=0.5,
                help="keep sub-spheres with |centre| <= D/2 - margin*R (1 = wholly inside D)")
ap.add_argument("--seed", type=int, default=1, help="seed of the random cloud (randomDensePack seed)")
ap.add_argument("--out", default="spheres.csv", help="output CSV (x,y,z,r)")
args = ap.parse_args(sys.argv[1:])

from yade import pack

t0 = time.time()
# the predicate inSphere(c, rho) keeps a sphere (x, r) when |x - c| + r <= rho, so rho = D/2 - margin*R + R
rho = 0.5 * args.diameter - args.margin * args.radius + args.radius
pred = pack.inSphere((0, 0, 0), rho)
sp = pack.randomDensePack(pred, radius=args.radius, rRelFuzz=0.0, spheresInCell=args.spheres_in_cell,
                          returnSpherePack=True, seed=args.seed)
spheres = [(tuple(c), r) for c, r in sp]
# recentre on the centroid of the kept sub-spheres (randomDensePack already centres the packing on the
# predicate; this only removes the small offset of the discrete set)
n = len(spheres)
cx = sum(c[0] for c, r in spheres) / n
cy = sum(c[1] for c, r in spheres) / n
cz = sum(c[2] for c, r in spheres) / n
spheres = [((c[0] - cx, c[1] - cy, c[2] - cz), r) for c, r in spheres]

with open(args.out, "w") as f:
    f.write("x,y,z,r\n")
    for c, r in spheres:
        f.write("%.17g,%.17g,%.17g,%.17g\n" % (c[0], c[1], c[2], r))

# statistics: solid fraction, overlaps, pairs within gap factors
R = args.radius
vol = sum(4.0 / 3.0 * math.pi * r ** 3 for c, r in spheres)
phi = vol / (4.0 / 3.0 * math.pi * (0.5 * args.diameter) ** 3)  # relative to the nominal D
pairs = {1.0: 0, 1.05: 0, 1.1: 0, 1.2: 0}
maxov = 0.0
novl = 0
for i in range(n):
    ci, ri = spheres[i]
    for j in range(i + 1, n):
        cj, rj = spheres[j]
        d = math.sqrt(sum((ci[k] - cj[k]) ** 2 for k in range(3)))
        for fct in pairs:
            if d <= fct * (ri + rj):
                pairs[fct] += 1
        if d < ri + rj:
            novl += 1
            maxov = max(maxov, (ri + rj - d) / R)
env = 2.0 * max(math.sqrt(c[0] ** 2 + c[1] ** 2 + c[2] ** 2) + r for c, r in spheres)
hz = max(c[2] + r for c, r in spheres) - min(c[2] - r for c, r in spheres)
stats = {"n_spheres": n, "envelope_diameter_m": env, "height_along_z_m": hz, "solid_fraction_of_grain": phi, "max_overlap_over_R": maxov, "n_overlapping_pairs": novl,
         "pairs_within_factor": {str(k): v for k, v in pairs.items()},
         "coordination_within_factor": {str(k): 2.0 * v / n for k, v in pairs.items()},
         "seconds": time.time() - t0, "args": vars(args)}
print("MAKE_PACKING " + json.dumps(stats))
with open(args.out + ".json", "w") as f:
    json.dump(stats, f, indent=1)
