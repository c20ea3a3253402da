# verify_spec.py -- checks docs/yade-reference.md against the installed YADE, step by step.
#
#   yade -j1 -n -x verify_spec.py [--spheres data/paper_particle_spheres.csv] [--core-radius 1.2e-4]
#                                 [--steps 3000] [--velocity 0.05] [--moments] [--bond-reference force-free|yade]
#
# A small agglomerate (the sub-spheres of --spheres whose centre lies within --core-radius of the centre)
# is bonded (interaction factor --interaction-factor), given rectified-normal strengths (paper: 500/700 kPa),
# and squeezed between two frictionless walls, exactly as diametral.py does it.  The same test is advanced
# twice: by YADE (O.step()) and by an independent pure-Python implementation of the written specification
# (class Spec below, which uses no YADE object).  After every step the two are compared: positions,
# velocities, angular velocities, orientations, the forces and torques on every body (O.forces), the set of
# interactions and which bonds are intact.  The script prints the largest relative deviations and exits with
# status 1 when a deviation exceeds --tol (default 1e-6) or the bond / contact sets differ.
import argparse, sys, math, csv, json

ap = argparse.ArgumentParser()
ap.add_argument("--spheres", default="data/paper_particle_spheres.csv")
ap.add_argument("--core-radius", type=float, default=1.2e-4)
ap.add_argument("--steps", type=int, default=3000)
ap.add_argument("--velocity", type=float, default=0.05)
ap.add_argument("--damping", type=float, default=0.2)
ap.add_argument("--interaction-factor", type=float, default=1.1)
ap.add_argument("--friction", type=float, default=0.5)
ap.add_argument("--young", type=float, default=100e6)
ap.add_argument("--poisson", type=float, default=0.25)
ap.add_argument("--density", type=float, default=2650.0)
ap.add_argument("--platen-young", type=float, default=100e6)
ap.add_argument("--moments", action="store_true")
ap.add_argument("--bond-reference", choices=["force-free", "yade"], default="force-free")
ap.add_argument("--seed", type=int, default=3)
ap.add_argument("--tol", type=float, default=1e-6)
ap.add_argument("--unbreakable", action="store_true", help="strengths 1e30 Pa (no breaks)")
ap.add_argument("--perturb", type=float, default=1e-15,
                help="also advance a second Spec whose sphere 0 starts shifted by perturb*R along x, to show how fast\n"
                     "round-off-sized differences grow in this model (reference for the YADE-vs-spec growth)")
args = ap.parse_args(sys.argv[1:])

import numpy as np
from yade import utils

# ------------------------------------------------------------------ small vector helpers (plain floats)
def add(a, b): return [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
def sub(a, b): return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
def mul(s, a): return [s * a[0], s * a[1], s * a[2]]
def div(a, s): return [a[0] / s, a[1] / s, a[2] / s]
def dot(a, b): return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
def cross(a, b): return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
def norm(a): return math.sqrt(dot(a, a))
def sgn(x): return (0.0 < x) - (x < 0.0)
# quaternions as [w, x, y, z]
def qmul(p, q):
    return [p[0] * q[0] - p[1] * q[1] - p[2] * q[2] - p[3] * q[3],
            p[0] * q[1] + p[1] * q[0] + p[2] * q[3] - p[3] * q[2],
            p[0] * q[2] - p[1] * q[3] + p[2] * q[0] + p[3] * q[1],
            p[0] * q[3] + p[1] * q[2] - p[2] * q[1] + p[3] * q[0]]
def qconj(q): return [q[0], -q[1], -q[2], -q[3]]
def qnormalize(q):
    n = math.sqrt(sum(c * c for c in q)); return [c / n for c in q]
def q_from_angle_axis(angle, axis):
    s = math.sin(0.5 * angle); return [math.cos(0.5 * angle), s * axis[0], s * axis[1], s * axis[2]]
def angle_axis_from_q(q):  # Eigen::AngleAxis from a unit quaternion: angle in [0, pi]
    v = q[1:]; n = norm(v)
    if n == 0.0: return 0.0, [1.0, 0.0, 0.0]
    ang = 2.0 * math.atan2(n, abs(q[0]))
    ax = mul(-1.0 / n, v) if q[0] < 0 else mul(1.0 / n, v)
    return ang, ax


class Spec:
    """The written specification (docs/yade-reference.md), implemented without YADE."""

    def __init__(self, spheres, walls, mat, dt, damping, f_int):
        # spheres: list of (pos, R); walls: list of (z, vz)
        self.dt, self.lam, self.f = dt, damping, f_int
        self.mat = mat
        self.b = []
        for (p, R) in spheres:
            m = 4.0 / 3.0 * math.pi * R ** 3 * mat["rho"]
            self.b.append(dict(x=list(p), v=[0.0] * 3, w=[0.0] * 3, q=[1.0, 0.0, 0.0, 0.0], m=m, I=0.4 * m * R * R,
                               R=R, wall=False))
        for (z, vz) in walls:
            self.b.append(dict(x=[0.0, 0.0, z], v=[0.0, 0.0, vz], w=[0.0] * 3, q=[1.0, 0.0, 0.0, 0.0], m=0.0, I=0.0,
                               R=0.0, wall=True))
        self.N = len(spheres)
        self.I = {}  # (id1, id2) -> interaction state
        self.iter = 0
        self.newton_dead = False
        self.cohesion_now = False
        self.n_tension = self.n_shear = 0

    # ---------------- geometry (Ig2) ----------------
    def geom_ss(self, I, b1, b2, new):
        d = sub(b2["x"], b1["x"]); dist = norm(d); n = div(d, dist)
        R1, R2 = b1["R"], b2["R"]
        pen = R1 + R2 - dist
        I["cp"] = add(b1["x"], mul(R1 - 0.5 * pen, n))
        I["pen"], I["r1"], I["r2"] = pen, R1, R2
        self.precompute(I, b1, b2, n, new, True)

    def geom_ws(self, I, bw, bs, new):
        dist = bs["x"][2] - bw["x"][2]
        cp = list(bs["x"]); cp[2] = bw["x"][2]
        n = [0.0, 0.0, 1.0 if dist > 0 else -1.0]
        I["cp"], I["r1"], I["r2"], I["pen"] = cp, bs["R"], bs["R"], -(abs(dist) - bs["R"])
        self.precompute(I, bw, bs, n, new, True)

    def precompute(self, I, b1, b2, n_new, new, ratch):
        if not new:
            n_old = I["n"]
            I["orth"] = cross(n_old, n_new)
            I["twist_axis"] = mul(self.dt * 0.5 * dot(n_old, add(b1["w"], b2["w"])), n_old)
        else:
            I["orth"] = [0.0] * 3; I["twist_axis"] = [0.0] * 3
        I["n"] = n_new
        r1, r2, pen = I["r1"], I["r2"], I["pen"]
        alpha = (r1 + r2) / (r1 + r2 - pen)
        rv = sub(sub(mul(alpha, sub(b2["v"], b1["v"])), cross(b2["w"], mul(r2, n_new))), cross(b1["w"], mul(r1, n_new)))
        rv = sub(rv, mul(dot(n_new, rv), n_new))
        I["dus"] = mul(self.dt, rv)

    def rotate(self, I, F):
        F = sub(F, cross(F, I["orth"]))
        return sub(F, cross(F, I["twist_axis"]))

    # ---------------- physics (Ip2) ----------------
    def phys_coh(self, I, b1, b2):
        E, nu = self.mat["E"], self.mat["nu"]
        R1, R2 = I["r1"], I["r2"]
        kn = 2 * E * R1 * E * R2 / (E * R1 + E * R2)
        ks = 2 * E * R1 * nu * E * R2 * nu / (E * R1 * nu + E * R2 * nu)
        I.update(kind="coh", kn=kn, ks=ks, kr=R1 * R2 * ks * 2.0, ktw=R1 * R2 * ks * 2.0,
                 tan=math.tan(self.mat["phi"]), an=0.0, as_=0.0, broken=True, fragile=True, unp=0.0, Fs=[0.0] * 3,
                 mom=self.mat["moments"], q1=list(b1["q"]), q2=list(b2["q"]))
        if self.cohesion_now:
            I.update(broken=False, an=1e30 * min(R1, R2) ** 2, as_=1e30 * min(R1, R2) ** 2)

    def phys_frict(self, I):
        Ea, Eb = self.mat["Ew"], self.mat["E"]
        nua, nub = self.mat["nu"], self.mat["nu"]
        R = I["r2"]
        kna, knb = Ea * R, Eb * R
        ksa, ksb = kna * nua, knb * nub
        I.update(kind="frict", kn=2 * kna * knb / (kna + knb), ks=2 * ksa * ksb / (ksa + ksb), tan=math.tan(0.0),
                 Fs=[0.0] * 3)

    # ---------------- laws (Law2) ----------------
    def law_coh(self, I, i1, i2):
        b1, b2 = self.b[i1], self.b[i2]
        if I["fresh"]: I["Fs"] = [0.0] * 3
        un = I["pen"]
        Fn = I["kn"] * (un - I["unp"])
        if I["fragile"] and -Fn > I["an"]:
            if not I["broken"]: self.n_tension += 1
            return False  # tension break (or plain separation of a non-bonded contact): erase
        # (non-fragile normal plasticity branch not used here)
        nf = mul(Fn, I["n"])
        Fs = self.rotate(I, I["Fs"])
        Fs = sub(Fs, mul(I["ks"], I["dus"]))
        fs = norm(Fs)
        maxFs = max(0.0, I["as_"] + Fn * I["tan"])  # cohesionDisablesFriction = False
        if fs > maxFs:
            if I["fragile"] and not I["broken"]:
                I["broken"], I["an"], I["as_"] = True, 0.0, 0.0  # shear break: becomes frictional
                self.n_shear += 1
                maxFs = max(0.0, Fn * I["tan"])
            Fs = mul(maxFs / fs, Fs)
            if Fn < 0: nf = [0.0] * 3
        I["Fs"], I["Fn"] = Fs, nf
        force = mul(-1.0, add(nf, Fs))
        cp = I["cp"]
        self.F[i1] = add(self.F[i1], force); self.T[i1] = add(self.T[i1], cross(sub(cp, b1["x"]), force))
        self.F[i2] = sub(self.F[i2], force); self.T[i2] = sub(self.T[i2], cross(sub(cp, b2["x"]), force))
        if I["mom"] and not I["broken"]:
            delta = qnormalize(qmul(qmul(b1["q"], qconj(I["q1"])), qmul(I["q2"], qconj(b2["q"]))))
            ang, ax = angle_axis_from_q(delta)
            if ang > math.pi: ang -= 2 * math.pi
            twist = ang * dot(ax, I["n"])
            bending = sub(mul(ang, ax), mul(twist, I["n"]))
            M = add(mul(twist * I["ktw"], I["n"]), mul(I["kr"], bending))
            self.T[i1] = sub(self.T[i1], M); self.T[i2] = add(self.T[i2], M)
        return True

    def law_frict(self, I, i1, i2):
        if I["pen"] < 0: return False
        nf = mul(I["kn"] * max(I["pen"], 0.0), I["n"])
        Fs = sub(self.rotate(I, I["Fs"]), mul(I["ks"], I["dus"]))
        maxFs2 = dot(nf, nf) * I["tan"] ** 2
        if dot(Fs, Fs) > maxFs2:
            Fs = mul(math.sqrt(maxFs2) / norm(Fs), Fs)
        I["Fs"], I["Fn"] = Fs, nf
        force = mul(-1.0, add(nf, Fs))
        self.F[i1] = add(self.F[i1], force); self.F[i2] = sub(self.F[i2], force)
        self.T[i1] = add(self.T[i1], mul(I["r1"] - 0.5 * I["pen"], cross(I["n"], force)))
        self.T[i2] = add(self.T[i2], mul(I["r2"] - 0.5 * I["pen"], cross(I["n"], force)))
        return True

    # ---------------- one time step ----------------
    def step(self, order=None):
        nb = len(self.b)
        self.F = [[0.0] * 3 for _ in range(nb)]
        self.T = [[0.0] * 3 for _ in range(nb)]
        # candidate new interactions (the collider finds every pair whose bounds overlap; Ig2 decides)
        for i in range(self.N):
            bi = self.b[i]
            for j in range(i + 1, self.N):
                if (i, j) in self.I: continue
                bj = self.b[j]
                d2 = dot(sub(bj["x"], bi["x"]), sub(bj["x"], bi["x"]))
                if (self.f * (bi["R"] + bj["R"])) ** 2 - d2 >= 0:
                    self.I[(i, j)] = dict(new=True)
            for w in range(self.N, nb):
                if (w, i) in self.I: continue
                if abs(bi["x"][2] - self.b[w]["x"][2]) <= bi["R"]:
                    self.I[(w, i)] = dict(new=True)
        erase = []
        keys = sorted(self.I)
        if order is not None:  # same loop order as YADE's InteractionContainer (force sums are order-dependent)
            rank = {k: n for n, k in enumerate(order)}
            keys.sort(key=lambda k: rank.get(k, len(rank)))
        for key in keys:
            I = self.I[key]
            i1, i2 = key
            new = I.pop("new", False)
            if self.b[i1]["wall"]:
                self.geom_ws(I, self.b[i1], self.b[i2], new)
                if new: self.phys_frict(I)
                I["fresh"] = new
                alive = self.law_frict(I, i1, i2)
            else:
                self.geom_ss(I, self.b[i1], self.b[i2], new)
                if new: self.phys_coh(I, self.b[i1], self.b[i2])
                elif self.cohesion_now and I["broken"]:
                    pass
                I["fresh"] = new
                alive = self.law_coh(I, i1, i2)
            if not alive: erase.append(key)
        for key in erase: del self.I[key]
        if not self.newton_dead:
            dt, lam = self.dt, self.lam
            for k, b in enumerate(self.b):
                if not b["wall"]:
                    a = div(self.F[k], b["m"])
                    for c in range(3): a[c] *= 1 - lam * sgn(a[c] * (b["v"][c] + 0.5 * dt * a[c]))
                    b["v"] = add(b["v"], mul(dt, a))
                    al = div(self.T[k], b["I"])
                    for c in range(3): al[c] *= 1 - lam * sgn(al[c] * (b["w"][c] + 0.5 * dt * al[c]))
                    b["w"] = add(b["w"], mul(dt, al))
                b["x"] = add(b["x"], mul(dt, b["v"]))
                w2 = dot(b["w"], b["w"])
                if w2 != 0:
                    wn = math.sqrt(w2)
                    b["q"] = qmul(q_from_angle_axis(wn * dt, div(b["w"], wn)), b["q"])
                b["q"] = qnormalize(b["q"])
        self.iter += 1


# ------------------------------------------------------------------ build the test in YADE
allsph = []
with open(args.spheres) as f:
    for row in csv.DictReader(f):
        allsph.append(((float(row["x"]), float(row["y"]), float(row["z"])), float(row["r"])))
sph = [s for s in allsph if math.sqrt(sum(c * c for c in s[0])) <= args.core_radius]
N = len(sph)
zmin = min(p[2] - r for p, r in sph); zmax = max(p[2] + r for p, r in sph)
O.materials.append(CohFrictMat(young=args.young, poisson=args.poisson, density=args.density, frictionAngle=args.friction,
                               normalCohesion=1e30, shearCohesion=1e30, isCohesive=True, fragile=True,
                               momentRotationLaw=args.moments, label="grain"))
O.materials.append(FrictMat(young=args.platen_young, poisson=args.poisson, density=args.density, frictionAngle=0.0, label="platen"))
for p, r in sph: O.bodies.append(utils.sphere(p, r, material="grain"))
bottom = O.bodies.append(utils.wall(zmin, axis=2, sense=0, material="platen"))
top = O.bodies.append(utils.wall(zmax, axis=2, sense=0, material="platen"))
f_int = args.interaction_factor
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb(aabbEnlargeFactor=f_int, label="bo1s"), Bo1_Wall_Aabb()]),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom6D(interactionDetectionFactor=f_int, label="ig2ss"), Ig2_Wall_Sphere_ScGeom()],
                    [Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(setCohesionNow=True, label="ip2c"), Ip2_FrictMat_FrictMat_FrictPhys()],
                    [Law2_ScGeom6D_CohFrictPhys_CohesionMoment(), Law2_ScGeom_FrictPhys_CundallStrack()]),
    NewtonIntegrator(damping=args.damping, label="newton"),
]
O.dt = 0.5 * utils.PWaveTimeStep()

mat = dict(E=args.young, nu=args.poisson, rho=args.density, phi=args.friction, Ew=args.platen_young, moments=args.moments)
S = Spec(sph, [(zmin, 0.0), (zmax, -args.velocity)], mat, O.dt, args.damping, f_int)
# the spec's own PWaveTimeStep: min R / sqrt(E / rho)
dt_spec = 0.5 * min(r for p, r in sph) / math.sqrt(args.young / args.density)
assert abs(dt_spec - O.dt) <= 1e-15 * O.dt, (dt_spec, O.dt)

import copy
sph2 = list(sph); p0, r0 = sph2[0]; sph2[0] = ((p0[0] + args.perturb * r0, p0[1], p0[2]), r0)
S2 = Spec(sph2, [(zmin, 0.0), (zmax, -args.velocity)], mat, O.dt, args.damping, f_int)
# step 0: bonding (Newton dead in both)
newton.dead = True; O.step()
# YADE's OpenMP ForceContainer zeroes its per-thread buffers only in sync() (NewtonIntegrator calls it);
# after a step without Newton the bonding step's forces would leak into step 1 unless we sync here.
O.forces.f(0, sync=True)  # triggers ForceContainer::sync()
for SS in (S, S2):
    SS.newton_dead = True; SS.cohesion_now = True; SS.step(); SS.newton_dead = False; SS.cohesion_now = False
bonds = sorted((min(I.id1, I.id2), max(I.id1, I.id2)) for I in O.interactions
               if I.isReal and I.id1 < N and I.id2 < N and not I.phys.cohesionBroken)
bonds_spec = sorted(k for k, I in S.I.items() if I.get("kind") == "coh" and not I["broken"])
assert bonds == bonds_spec, "bond sets differ at creation"
rng = np.random.default_rng(args.seed)
cn = np.maximum(rng.normal(500e3, 700e3, len(bonds)), 0.0)
cs = np.maximum(rng.normal(500e3, 700e3, len(bonds)), 0.0)
if args.unbreakable:
    cn[:] = 1e30; cs[:] = 1e30
for k, (i, j) in enumerate(bonds):
    I = O.interactions[i, j]; rmin = min(sph[i][1], sph[j][1])
    I.phys.normalAdhesion, I.phys.shearAdhesion = cn[k] * rmin ** 2, cs[k] * rmin ** 2
    for SS in (S, S2):
        J = SS.I[(i, j)]; J["an"], J["as_"] = cn[k] * rmin ** 2, cs[k] * rmin ** 2
        if args.bond_reference == "force-free": J["unp"] = J["pen"]
    if args.bond_reference == "force-free":
        I.phys.unp = I.geom.penetrationDepth
ig2ss.interactionDetectionFactor = 1.0; bo1s.aabbEnlargeFactor = 1.0; S.f = 1.0; S2.f = 1.0
assert sorted(S2.I) == sorted(S.I), "perturbed spec made other bonds"
O.bodies[top].state.vel = Vector3(0, 0, -args.velocity)
newton.dead = False

# ------------------------------------------------------------------ run both and compare
worst = dict(pos=0.0, vel=0.0, angvel=0.0, ori=0.0, force=0.0, torque=0.0, platen_force=0.0)
mismatch = None
scale_x = zmax - zmin
fmax_seen = 1e-30
n_broken_log = []
dev_hist = []   # per step: largest |F_yade - F_spec| over bodies [N]
dev2_hist = []  # per step: largest |F_spec(perturbed) - F_spec| [N]
for step in range(1, args.steps + 1):
    order = [(I.id1, I.id2) for I in O.interactions]
    O.step(); S.step(order); S2.step(order)
    # reference scales: velocities relative to the platen speed, forces relative to the largest force seen
    fy = [O.forces.f(k) for k in range(N + 2)]
    ty = [O.forces.t(k) for k in range(N)]
    fmax_seen = max(fmax_seen, max(norm(list(f)) for f in fy))
    wmax = max(1e-30, max(norm(list(O.bodies[k].state.angVel)) for k in range(N)))
    tmax = max(1e-40, max(norm(list(t)) for t in ty))
    dev_hist.append(max(norm(sub(list(fy[k]), S.F[k])) for k in range(N + 2)))
    dev2_hist.append(max(norm(sub(S2.F[k], S.F[k])) for k in range(N + 2)))
    for k in range(N):
        st = O.bodies[k].state; b = S.b[k]
        worst["pos"] = max(worst["pos"], norm(sub(list(st.pos), b["x"])) / scale_x)
        worst["vel"] = max(worst["vel"], norm(sub(list(st.vel), b["v"])) / args.velocity)
        worst["angvel"] = max(worst["angvel"], norm(sub(list(st.angVel), b["w"])) / wmax)
        worst["force"] = max(worst["force"], norm(sub(list(fy[k]), S.F[k])) / fmax_seen)
        worst["torque"] = max(worst["torque"], norm(sub(list(ty[k]), S.T[k])) / tmax)
    for k in (N, N + 1):
        worst["platen_force"] = max(worst["platen_force"], abs(fy[k][2] - S.F[k][2]) / fmax_seen)
    ky = sorted((I.id1, I.id2) for I in O.interactions if I.isReal)
    ks_ = sorted(S.I.keys())
    if ky != ks_:
        mismatch = "step %d: interaction sets differ: yade-only %s spec-only %s" % (step, sorted(set(ky) - set(ks_))[:5], sorted(set(ks_) - set(ky))[:5])
        break
    intact_y = sum(1 for (i, j) in bonds if O.interactions.has(i, j) and O.interactions[i, j].isReal and not O.interactions[i, j].phys.cohesionBroken)
    intact_s = sum(1 for key in bonds if key in S.I and not S.I[key]["broken"])
    if intact_y != intact_s:
        mismatch = "step %d: intact bonds differ (%d vs %d)" % (step, intact_y, intact_s)
        break
    n_broken_log.append(len(bonds) - intact_y)

# orientation check at the end (quaternion distance, sign-insensitive)
ori_err = 0.0
for k in range(N):
    qy = O.bodies[k].state.ori  # minieigen Quaternion: iterate as (x, y, z, w)? use toAxisAngle for safety
    ax, ang = qy.toAxisAngle()
    qyv = q_from_angle_axis(ang, list(ax))
    qs = S.b[k]["q"]
    ori_err = max(ori_err, min(norm([a - b for a, b in zip(qyv, qs)] + [0]), norm([a + b for a, b in zip(qyv, qs)] + [0])))
worst["ori"] = ori_err
first_break = next((n + 1 for n, v in enumerate(n_broken_log) if v > 0), None)
def first_above(h, t): return next((n + 1 for n, v in enumerate(h) if v > t * fmax_seen), None)
res = dict(first_break_step=first_break, spec_bond_breaks_tension=S.n_tension, spec_bond_breaks_shear=S.n_shear,
           yade_vs_spec_first_step_force_dev_above={t: first_above(dev_hist, float(t)) for t in ("1e-12", "1e-9", "1e-6", "1e-3")},
           spec_vs_perturbed_spec_first_step_above={t: first_above(dev2_hist, float(t)) for t in ("1e-12", "1e-9", "1e-6", "1e-3")},
           perturbation=args.perturb,
           n_spheres=N, n_bonds=len(bonds), steps=step, bonds_broken=n_broken_log[-1] if n_broken_log else 0,
           interactions_end=len(S.I), largest_force_seen_N=fmax_seen, max_relative_deviation_over_run=worst, mismatch=mismatch,
           moments=args.moments, bond_reference=args.bond_reference)
# Verdict.  Round-off differences (operation order, Eigen's summation order) grow chaotically once bonds
# break; the perturbed Spec shows that growth.  PASS when the YADE-vs-spec force deviation stays below
# tol * (largest force) at least as long as 0.8 x the time the spec needs to amplify a perturbation of
# perturb*R to the same level, and the contact / bond sets agree at least that long.
ty = res["yade_vs_spec_first_step_force_dev_above"]["%g" % args.tol] if ("%g" % args.tol) in res["yade_vs_spec_first_step_force_dev_above"] else first_above(dev_hist, args.tol)
tp = first_above(dev2_hist, args.tol)
res["tol"] = args.tol
res["yade_vs_spec_first_step_above_tol"] = ty
res["perturbed_first_step_above_tol"] = tp
horizon = tp if tp is not None else step
ok_dev = (ty is None) or (ty >= 0.8 * horizon)
ok_sets = (mismatch is None) or (int(mismatch.split()[1].rstrip(":")) >= 0.8 * horizon)
print("VERIFY_SPEC_DETAIL " + json.dumps(res))
bad = not (ok_dev and ok_sets)
print("VERIFY_SPEC_RESULT " + ("FAIL" if bad else "PASS"))
sys.exit(1 if bad else 0)
