# diametral.py -- YADE 2023.02a reference run of one diametral compression test of a bonded agglomerate.
#
#   yade -j1 -n -x diametral.py --spheres spheres.csv [--bonds bonds.csv] [options]     (see --help)
#
# The grain (sub-spheres from spheres.csv, header x,y,z,r, SI) sits between two frictionless rigid
# platens normal to z (utils.wall, FrictMat): the bottom one is fixed, the top one moves down at constant
# velocity.  Both touch the grain at the start (platen planes at min(z-r) and max(z+r)).
#
# Model (see docs/yade-reference.md for every formula):
#   sub-spheres : CohFrictMat (young, poisson, density, frictionAngle, fragile, momentRotationLaw)
#   platens     : FrictMat (platen young, poisson, frictionAngle 0)
#   sphere-sphere: Ig2_Sphere_Sphere_ScGeom6D + Ip2_CohFrictMat_CohFrictMat_CohFrictPhys
#                  + Law2_ScGeom6D_CohFrictPhys_CohesionMoment
#   sphere-platen: Ig2_Wall_Sphere_ScGeom + Ip2_FrictMat_FrictMat_FrictPhys + Law2_ScGeom_FrictPhys_CundallStrack
#   NewtonIntegrator(damping), no gravity, dt = dt_factor * PWaveTimeStep() unless --dt is given.
#
# Step 0 is the bonding step: NewtonIntegrator is dead (nothing moves), the collider and
# Ig2 (interactionDetectionFactor = f, Bo1 aabbEnlargeFactor = f) create every sphere pair with
# distance <= f (R1 + R2), and Ip2 (setCohesionNow=True) makes each of them cohesive, with temporary
# unbreakable strengths.  Then, in Python: the bond set is taken from bonds.csv (if given) or from the
# interactions YADE made; every bond gets its own strengths (normalAdhesion = C_n min(R1,R2)^2,
# shearAdhesion = C_s min(R1,R2)^2); with --bond-reference force-free (default) unp is set to the
# current penetration depth so that every bond starts force-free (stock YADE does NOT do this: a bond made
# across a gap starts in tension kn*gap, one made at an overlap starts in compression; --bond-reference
# yade keeps that); f is reset to 1 for both functors; the top platen gets its velocity; Newton is revived.
# Steps 1, 2, ... are the test.  A PyRunner placed between InteractionLoop and NewtonIntegrator records the
# platen forces (O.forces.f of the walls) together with the platen positions they were computed with.
import argparse, sys, os, json, time, math, csv

ap = argparse.ArgumentParser(description="YADE diametral compression of a bonded agglomerate")
ap.add_argument("--spheres", default="spheres.csv", help="input CSV x,y,z,r [m]")
ap.add_argument("--bonds", default="", help="input CSV i,j,normal_cohesion_Pa,shear_cohesion_Pa (optional)")
ap.add_argument("--bonds-out", default="", help="where to write the bonds YADE made (default OUT_DIR/bonds.csv)")
ap.add_argument("--out-dir", default=".", help="output folder")
ap.add_argument("--young", type=float, default=100e6, help="sub-sphere Young's modulus [Pa]")
ap.add_argument("--poisson", type=float, default=0.25, help="YADE 'poisson' = ks/kn ratio per sphere")
ap.add_argument("--density", type=float, default=2650.0, help="[kg/m3]")
ap.add_argument("--friction", type=float, default=0.5, help="sub-sphere friction angle [rad] (YADE default 0.5)")
ap.add_argument("--platen-young", type=float, default=-1.0,
                help="platen Young's modulus [Pa]; <0: same as --young (then kn_platen = E R); large: kn -> 2 E R")
ap.add_argument("--platen-poisson", type=float, default=-1.0, help="<0: same as --poisson")
ap.add_argument("--interaction-factor", type=float, default=1.1,
                help="bonds for pairs with distance <= f (R1+R2) (Ig2 interactionDetectionFactor and Bo1 aabbEnlargeFactor at step 0)")
ap.add_argument("--bond-reference", choices=["force-free", "yade"], default="force-free",
                help="force-free: unp = initial penetration (bond starts force-free); yade: stock YADE (unp = 0)")
ap.add_argument("--cn-mean", type=float, default=500e3, help="normal cohesion mean [Pa]")
ap.add_argument("--cn-sd", type=float, default=700e3, help="normal cohesion SD [Pa]")
ap.add_argument("--cs-mean", type=float, default=500e3, help="shear cohesion mean [Pa]")
ap.add_argument("--cs-sd", type=float, default=700e3, help="shear cohesion SD [Pa]")
ap.add_argument("--seed", type=int, default=1, help="seed of the strength draws (numpy default_rng)")
ap.add_argument("--unbreakable", action="store_true", help="all bond strengths 1e30 Pa")
ap.add_argument("--moments", action="store_true", help="momentRotationLaw=True (bending/twisting moments, alphaKr=alphaKtw=2)")
ap.add_argument("--velocity", type=float, default=1e-4, help="top platen speed [m/s] (paper: 0.1 mm/s)")
ap.add_argument("--damping", type=float, default=0.2, help="NewtonIntegrator damping")
ap.add_argument("--dt-factor", type=float, default=0.5, help="dt = factor * PWaveTimeStep()")
ap.add_argument("--dt", type=float, default=0.0, help="explicit time step [s] (overrides --dt-factor)")
ap.add_argument("--max-steps", type=int, default=1000000)
ap.add_argument("--max-disp", type=float, default=-1.0, help="stop at this platen travel [m]; <0: 0.05 * grain height")
ap.add_argument("--drop-fraction", type=float, default=0.0,
                help="stop when force < fraction * running peak (after --drop-min-disp); 0 = off")
ap.add_argument("--drop-min-disp", type=float, default=0.0, help="drop rule active only beyond this travel [m]")
ap.add_argument("--record-every", type=int, default=100, help="curve/bond scan period K [steps]")
ap.add_argument("--event-every", type=int, default=0,
                help="bond-break scan period [steps]; 0 = same as --record-every; 1 = exact break modes (slow)")
args = ap.parse_args(sys.argv[1:])

import numpy as np
from yade import utils

os.makedirs(args.out_dir, exist_ok=True)
t_setup = time.time()

# ---------------------------------------------------------------- grain
spheres = []
with open(args.spheres) as f:
    for row in csv.DictReader(f):
        spheres.append((float(row["x"]), float(row["y"]), float(row["z"]), float(row["r"])))
N = len(spheres)
platenE = args.young if args.platen_young < 0 else args.platen_young
platenNu = args.poisson if args.platen_poisson < 0 else args.platen_poisson
HUGE = 1e30
O.materials.append(CohFrictMat(young=args.young, poisson=args.poisson, density=args.density, frictionAngle=args.friction,
                               normalCohesion=HUGE, shearCohesion=HUGE, isCohesive=True, fragile=True,
                               momentRotationLaw=args.moments, alphaKr=2.0, alphaKtw=2.0, etaRoll=-1.0, etaTwist=-1.0,
                               label="grain"))
O.materials.append(FrictMat(young=platenE, poisson=platenNu, density=args.density, frictionAngle=0.0, label="platen"))
for (x, y, z, r) in spheres:
    O.bodies.append(utils.sphere((x, y, z), r, material="grain"))
zmin = min(z - r for (x, y, z, r) in spheres)
zmax = max(z + r for (x, y, z, r) in spheres)
height = zmax - zmin
bottom = O.bodies.append(utils.wall(zmin, axis=2, sense=0, material="platen"))
top = O.bodies.append(utils.wall(zmax, axis=2, sense=0, material="platen"))
f_int = args.interaction_factor
max_disp = args.max_disp if args.max_disp > 0 else 0.05 * height

O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb(aabbEnlargeFactor=f_int, label="bo1s"), Bo1_Wall_Aabb()], label="collider"),
    InteractionLoop(
        [Ig2_Sphere_Sphere_ScGeom6D(interactionDetectionFactor=f_int, label="ig2ss"), Ig2_Wall_Sphere_ScGeom()],
        [Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(setCohesionNow=True, setCohesionOnNewContacts=False, label="ip2c"),
         Ip2_FrictMat_FrictMat_FrictPhys()],
        [Law2_ScGeom6D_CohFrictPhys_CohesionMoment(useIncrementalForm=False, always_use_moment_law=False, label="law2c"),
         Law2_ScGeom_FrictPhys_CundallStrack()]),
    PyRunner(iterPeriod=1, command="observe()", label="obs", dead=True),
    NewtonIntegrator(damping=args.damping, gravity=(0, 0, 0), label="newton"),
]
O.dt = args.dt if args.dt > 0 else args.dt_factor * utils.PWaveTimeStep()

# ---------------------------------------------------------------- step 0: bonding
newton.dead = True
O.step()
# YADE's OpenMP ForceContainer zeroes its per-thread buffers only in sync() (NewtonIntegrator calls it);
# after a step without Newton the bonding step's forces would leak into step 1 unless we sync here.
O.forces.f(0, sync=True)  # triggers ForceContainer::sync()
made = {}
for I in O.interactions:
    if not I.isReal or I.id1 >= N or I.id2 >= N:
        continue
    if isinstance(I.phys, CohFrictPhys) and not I.phys.cohesionBroken:
        made[(min(I.id1, I.id2), max(I.id1, I.id2))] = I

if args.bonds:
    bond_list, cn, cs = [], [], []
    with open(args.bonds) as f:
        for row in csv.DictReader(f):
            i, j = int(row["i"]), int(row["j"])
            bond_list.append((min(i, j), max(i, j)))
            cn.append(float(row["normal_cohesion_Pa"]))
            cs.append(float(row["shear_cohesion_Pa"]))
    cn, cs = np.array(cn), np.array(cs)
    wanted = set(bond_list)
    for key, I in made.items():  # cohesive interactions YADE made that the file does not list: plain contacts
        if key not in wanted:
            I.phys.cohesionBroken = True
            I.phys.normalAdhesion = 0.0
            I.phys.shearAdhesion = 0.0
    for key in bond_list:  # listed pairs YADE did not make (other interaction factor): create them explicitly
        if key not in made:
            I = utils.createInteraction(key[0], key[1])
            I.phys.cohesionBroken = False
            I.phys.fragile = True
            made[key] = I
    bonds_source = args.bonds
else:
    bond_list = sorted(made.keys())
    rng = np.random.default_rng(args.seed)
    cn = np.maximum(rng.normal(args.cn_mean, args.cn_sd, len(bond_list)), 0.0)  # rectified normal
    cs = np.maximum(rng.normal(args.cs_mean, args.cs_sd, len(bond_list)), 0.0)
    bonds_source = "yade(interactionDetectionFactor=%g)" % f_int
    bonds_out = args.bonds_out or os.path.join(args.out_dir, "bonds.csv")
    with open(bonds_out, "w") as f:
        f.write("i,j,normal_cohesion_Pa,shear_cohesion_Pa\n")
        for k, (i, j) in enumerate(bond_list):
            f.write("%d,%d,%.17g,%.17g\n" % (i, j, cn[k], cs[k]))
if args.unbreakable:
    cn = np.full(len(bond_list), HUGE)
    cs = np.full(len(bond_list), HUGE)

init_pen = []
for k, key in enumerate(bond_list):
    I = made[key]
    rmin = min(spheres[key[0]][3], spheres[key[1]][3])
    I.phys.normalAdhesion = float(cn[k]) * rmin ** 2
    I.phys.shearAdhesion = float(cs[k]) * rmin ** 2
    init_pen.append(I.geom.penetrationDepth)
    if args.bond_reference == "force-free":
        I.phys.unp = I.geom.penetrationDepth
ig2ss.interactionDetectionFactor = 1.0
bo1s.aabbEnlargeFactor = 1.0
O.bodies[top].state.vel = Vector3(0, 0, -args.velocity)
newton.dead = False
obs.dead = False

nb0 = len(bond_list)
intact = {key: k for k, key in enumerate(bond_list)}
top_z0, bot_z0 = O.bodies[top].state.pos[2], O.bodies[bottom].state.pos[2]
K = max(1, args.record_every)
KE = K if args.event_every <= 0 else max(1, args.event_every)
P = math.gcd(K, KE)
obs.iterPeriod = P
curve = open(os.path.join(args.out_dir, "curve.csv"), "w")
curve.write("step,time_s,displacement_m,force_top_N,force_bottom_N,bonds_intact\n")
events = open(os.path.join(args.out_dir, "breaks.csv"), "w")
events.write("step,i,j,mode,last_seen_step\n")
state = {"peak": 0.0, "peak_disp": 0.0, "peak_step": 0, "stop": "max_steps", "n_tension": 0, "n_shear": 0,
         "last_scan": 0, "calls": 0, "first_break_step": -1, "first_break_force": float("nan"), "first_break_disp": float("nan")}


def scan_bonds(step):
    broken = []
    for key in list(intact.keys()):
        I = O.interactions[key[0], key[1]] if O.interactions.has(key[0], key[1]) else None
        if I is None or not I.isReal:
            broken.append((key, "tension"))  # erased: tension (or a shear break at a gap, if KE > 1)
        elif I.phys.cohesionBroken:
            broken.append((key, "shear"))
    for key, mode in broken:
        del intact[key]
        state["n_" + mode] += 1
        events.write("%d,%d,%d,%s,%d\n" % (step, key[0], key[1], mode, state["last_scan"]))
    state["last_scan"] = step
    return len(broken)


def observe():
    # runs after InteractionLoop and before NewtonIntegrator: forces and positions belong to the same state.
    # PyRunner fires every P = gcd(K, KE) steps (PeriodicEngine counts from its last run, not from iter 0).
    it = O.iter
    state["calls"] += 1
    c = state["calls"]
    do_scan = (c % (KE // P) == 0)
    do_rec = (c % (K // P) == 0)
    disp = (top_z0 - O.bodies[top].state.pos[2]) - (O.bodies[bottom].state.pos[2] - bot_z0)
    ftop = O.forces.f(top, sync=True)[2]
    fbot = -O.forces.f(bottom, sync=True)[2]
    nbrk = scan_bonds(it) if do_scan else 0
    if nbrk and state["first_break_step"] < 0:
        state["first_break_step"], state["first_break_force"], state["first_break_disp"] = it, ftop, disp
    if not do_rec:
        return
    curve.write("%d,%.17g,%.17g,%.17g,%.17g,%d\n" % (it, O.time, disp, ftop, fbot, len(intact)))
    if ftop > state["peak"]:
        state["peak"], state["peak_disp"], state["peak_step"] = ftop, disp, it
    if disp >= max_disp:
        state["stop"] = "max_disp"
        O.pause()
    elif args.drop_fraction > 0 and disp >= args.drop_min_disp and state["peak"] > 0 and ftop < args.drop_fraction * state["peak"]:
        state["stop"] = "drop"
        O.pause()


setup_seconds = time.time() - t_setup
t0 = time.time()
O.run(args.max_steps, True)
wall = time.time() - t0
steps = O.iter - 1
curve.close()
events.close()

try:
    import yade.config
    yade_version = str(yade.config.version)
except Exception:
    yade_version = "unknown"
nreal = sum(1 for I in O.interactions if I.isReal)
summary = {
    "yade_version": yade_version,
    "n_spheres": N, "n_bonds": nb0, "coordination_bonds": 2.0 * nb0 / N, "bonds_source": bonds_source,
    "bond_reference": args.bond_reference,
    "initial_penetration_min_m": min(init_pen) if init_pen else None,
    "initial_penetration_max_m": max(init_pen) if init_pen else None,
    "grain_height_m": height, "dt_s": O.dt, "pwave_dt_s": utils.PWaveTimeStep(), "steps": steps,
    "peak_force_N": state["peak"], "displacement_at_peak_m": state["peak_disp"], "step_at_peak": state["peak_step"],
    "first_break_step": state["first_break_step"], "first_break_force_N": state["first_break_force"],
    "first_break_displacement_m": state["first_break_disp"],
    "bonds_broken_tension": state["n_tension"], "bonds_broken_shear": state["n_shear"], "bonds_intact_end": len(intact),
    "stop_reason": state["stop"], "final_displacement_m": (top_z0 - O.bodies[top].state.pos[2]),
    "wall_seconds": wall, "seconds_per_step": wall / max(1, steps), "setup_seconds": setup_seconds,
    "omp_threads": os.environ.get("OMP_NUM_THREADS", "?"), "record_every": K, "event_every": KE,
    "real_interactions_end": nreal, "args": vars(args),
}
with open(os.path.join(args.out_dir, "summary.json"), "w") as f:
    json.dump(summary, f, indent=1)
print("DIAMETRAL_SUMMARY " + json.dumps({k: summary[k] for k in summary if k != "args"}))
