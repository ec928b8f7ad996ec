#!/usr/bin/env python3
"""Peer comparison: the same pour in cylpack and in LIGGGHTS 3.8 (Debian `liggghts`), side by side.

    python3 bench/liggghts/compare.py [--count 1000] [--time 1.5] [--threads 1] [--out DIR]
                                      [--cylpack build/cylpack] [--only cylpack,spheres,ms2,ms4]
                                      [--skin METRES] [--split xy|auto] [--restart-every SECONDS]
    python3 bench/liggghts/compare.py --resume --only ms4 [the first run's options]
    python3 bench/liggghts/compare.py --progress [--out DIR]

Runs, on this machine and core count:
  cylpack   cylpack pour, L/D = 1 cylinders (exact shape)
  spheres   LIGGGHTS, spheres of the same volume (d = 1.145 d_p), the control
  ms2, ms4  LIGGGHTS `fix multisphere`, the cylinder as glued spheres at two resolutions
            (2 and 4 layers along the axis; see glued_cylinder)
and prints wall time, particle-steps per second and a packing density measured the same way for
all (centre counting in the slab 2 d_p .. H_top - 2 d_p), each also as a ratio to cylpack.
--progress runs nothing: it reads the logs in DIR, finished or not (a run stopped early, one
still running), and prints each run's wall seconds at the same simulated times, with the ratio
to cylpack's: the comparison for a run longer than the time there is to finish it.
--restart-every makes LIGGGHTS save its state every so many simulated seconds; --resume, given
the first run's options, continues each run named in --only from there, and counts the wall time
of the runs before up to the restart (the work after it, lost when it stopped, is not counted).
Every input is written into DIR (default bench/liggghts/out) and kept. See README.md for the
conversions (restitution vs damping ratio, rolling friction, time step, insertion).
"""

import argparse
import math
import os
import random
import shutil
import subprocess
import sys
import time

# Table 2 of the paper, and cylpack's defaults (src/io/config.hpp).
DP = 0.010            # m, volume-equivalent diameter; L/D = 1 -> D = L = d_p
DENSITY = 2500.0      # kg/m^3
YOUNG = 1.0e7         # Pa
POISSON = 0.30
SLIDING = 0.3
ROLLING = 0.002
MU_N = 0.3            # damping ratio (ours)
# Restitution coefficient to give LIGGGHTS so that its dashpot equals ours: the Antypov & Elliott
# closed form for the unclipped force, e = exp(-pi b / sqrt(1 - b^2)), b = sqrt(6/5) mu_n
# (src/model/hertz_mindlin.hpp, restitution_coefficient_unclipped). With mu_t = mu_n the same e
# also matches the tangential dashpot (LIGGGHTS uses the same beta for both).
B = math.sqrt(6.0 / 5.0) * MU_N
RESTITUTION_LIGGGHTS = math.exp(-math.pi * B / math.sqrt(1.0 - B * B))   # 0.3352
RESTITUTION_OURS_CLIPPED = 0.4231   # what our clipped force gives head-on (cylpack pour prints it)
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from cylpack_constants import GRAVITY  # noqa: E402  (cylpack's g, given to LIGGGHTS too)


def next_prime(n):
    """LIGGGHTS insertion seeds must be primes above 10000."""
    n = max(n, 10007)
    while any(n % k == 0 for k in range(2, int(math.isqrt(n)) + 1)):
        n += 1
    return n


def rayleigh_time(radius):
    shear = YOUNG / (2.0 * (1.0 + POISSON))
    return math.pi * radius * math.sqrt(DENSITY / shear) / (0.1631 * POISSON + 0.8766)


def glued_cylinder(layers):
    """Spheres approximating a D = L = d_p cylinder: `layers` layers of radius r = L / (2 layers)
    along the axis, each a ring of spheres centred at R - r from the axis (touching the band)
    plus a central sphere when the ring leaves a hole. Returns [(x, y, z, r)] in the body frame."""
    radius, length = DP / 2.0, DP
    r = length / (2.0 * layers)
    ring = radius - r
    count = max(3, math.ceil(math.pi * ring / (0.8 * r))) if ring > 1e-12 else 0
    spheres = []
    for k in range(layers):
        z = -length / 2.0 + r + 2.0 * r * k
        for m in range(count):
            a = 2.0 * math.pi * m / count
            spheres.append((ring * math.cos(a), ring * math.sin(a), z, r))
        if ring > r:
            spheres.append((0.0, 0.0, z, r))
    return spheres


def union_volume(spheres, samples=400000, seed=1):
    """Monte Carlo volume of the union of the spheres (m^3)."""
    rng = random.Random(seed)
    lo = [min(s[i] - s[3] for s in spheres) for i in range(3)]
    hi = [max(s[i] + s[3] for s in spheres) for i in range(3)]
    box = (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2])
    inside = 0
    for _ in range(samples):
        p = [lo[i] + rng.random() * (hi[i] - lo[i]) for i in range(3)]
        for x, y, z, r in spheres:
            if (p[0] - x) ** 2 + (p[1] - y) ** 2 + (p[2] - z) ** 2 <= r * r:
                inside += 1
                break
    return box * inside / samples


def liggghts_input(kind, count, width, height, sim_time, template_file, sphere_radius,
                   density, seed, skin=0.2 * DP, restart_every=0.0, split="auto"):
    """A LIGGGHTS script for the pour: periodic x/y, frictional floor of the same material;
    `skin` is the neighbour-list skin (m), LIGGGHTS' own performance knob; every `restart_every`
    simulated seconds (0: never) the state goes to restart_a.bin and restart_b.bin in turn.
    `split` is how MPI processes share the box: "xy" cuts it only across x and y (`processors
    * * 1`), so each process holds a column of the bed from the floor up; "auto" leaves it to
    LIGGGHTS, which cuts the tall, narrow box across z, so that once the particles have fallen
    into the lower half one process does all the work (what every run before 453f815 did)."""
    if split not in SPLITS:
        raise ValueError("split must be one of %s, got %r" % (", ".join(SPLITS), split))
    dt = 0.2 * rayleigh_time(sphere_radius)
    steps = int(round(sim_time / dt))
    lines = [
        "# cylpack peer comparison: %s, written by bench/liggghts/compare.py" % kind,
        "atom_style granular",
        "atom_modify map array",
        "boundary p p f",
        "newton off",
        "communicate single vel yes",
        "units si",
    ] + (["processors * * 1"] if split == "xy" else []) + [
        "region domain block 0 %.9g 0 %.9g 0 %.9g units box" % (width, width, height + DP),
        "create_box 1 domain",
        "neighbor %.9g bin" % skin,
        "neigh_modify delay 0",
        "fix m1 all property/global youngsModulus peratomtype %.9g" % YOUNG,
        "fix m2 all property/global poissonsRatio peratomtype %.9g" % POISSON,
        "fix m3 all property/global coefficientRestitution peratomtypepair 1 %.9g"
        % RESTITUTION_LIGGGHTS,
        "fix m4 all property/global coefficientFriction peratomtypepair 1 %.9g" % SLIDING,
        # cdt: M_r = mu_r F_n r_eff (omega_rel direction): the paper's eq. 5 with r = the sphere
        # radius instead of the distance to the contact point.
        "fix m5 all property/global coefficientRollingFriction peratomtypepair 1 %.9g" % ROLLING,
        "pair_style gran model hertz tangential history rolling_friction cdt",
        "pair_coeff * *",
        "timestep %.9g" % dt,
        "fix gravi all gravity %.9g vector 0.0 0.0 -1.0" % GRAVITY,
        "fix floor all wall/gran model hertz tangential history rolling_friction cdt "
        "primitive type 1 zplane 0.0",
        "region fill block 0 %.9g 0 %.9g %.9g %.9g units box" % (width, width, DP, height),
    ]
    if kind == "spheres":
        lines += [
            "fix pts all particletemplate/sphere 15485863 atom_type 1 density constant %.9g "
            "radius constant %.9g" % (density, sphere_radius),
            "fix pdd all particledistribution/discrete 32452843 1 pts 1.0",
            "fix ins all insert/pack seed %d distributiontemplate pdd vel constant 0. 0. -0.05 "
            "insert_every once overlapcheck yes all_in yes particles_in_region %d region fill"
            % (seed, count),
            "fix integr all nve/sphere",
        ]
    else:
        nspheres = sum(1 for _ in open(template_file))
        lines += [
            "fix pts all particletemplate/multisphere 15485863 atom_type 1 density constant %.9g "
            "nspheres %d ntry 1000000 spheres file %s scale 1.0 type 1"
            % (density, nspheres, os.path.basename(template_file)),
            "fix pdd all particledistribution/discrete 32452843 1 pts 1.0",
            "fix ins all insert/pack seed %d distributiontemplate pdd vel constant 0. 0. -0.05 "
            "orientation random insert_every once overlapcheck yes all_in yes "
            "particles_in_region %d region fill" % (seed, count),
            "fix ms all multisphere",
        ]
    lines += [
        "compute ke all ke",
        # cpu: the run's elapsed wall seconds, so that a long run shows its progress (and a
        # run stopped early still gives its rate).
        "thermo_style custom step atoms c_ke cpu",
        "thermo %d" % max(1, steps // 100),
        "thermo_modify lost ignore norm no flush yes",
        "run 1",
    ]
    if restart_every > 0.0:
        lines.append("restart %d %s %s" % (max(1, int(round(restart_every / dt))),
                                           *RESTART_FILES))
    lines += [
        "dump final all custom %d final_*.dump id x y z radius" % steps,
        "run %d upto" % steps,
    ]
    return "\n".join(lines) + "\n", dt, steps


def default_skin(sphere_radius):
    """LIGGGHTS' neighbour skin when --skin is not given: 0.4 sphere diameters, at most 0.2 d_p
    (2 mm). The 52-sphere clump (r = 1.25 mm) gets 1 mm, 14 % faster than 2 mm at N = 1,000
    (README.md, "LIGGGHTS' neighbour skin, tuned"); the spheres and the 8-sphere clump keep the
    2 mm of every run before, not tuned."""
    return min(0.2 * DP, 0.8 * sphere_radius)


RESTART_FILES = ("restart_a.bin", "restart_b.bin")
FORCED_RESTART_PREFIX = "restart_forced_liggghts_"   # LIGGGHTS' own, on SIGTERM
SPLITS = ("xy", "auto")
# What only the first run needs: the box (read_restart makes it) and the insertion.
FIRST_RUN_ONLY = ("region domain ", "region fill ", "fix pts ", "fix pdd ", "fix ins ")


def resume_script(script, restart_file):
    """The pour's script (in.pour) continued from a restart file: read_restart in place of the
    box, no insertion; the material, contact model, integration (fix multisphere, whose bodies
    the restart file holds under the same fix ID), output and `run N upto` as before. LIGGGHTS'
    restart files keep the atoms and the fixes' state but not the settings, so those are given
    again."""
    lines = []
    for line in script.splitlines():
        if line.startswith("create_box "):
            lines.append("read_restart %s" % restart_file)
        elif line != "run 1" and not line.startswith(FIRST_RUN_ONLY):
            lines.append(line)
    return "\n".join(lines) + "\n"


def latest_restart(directory):
    """The restart files in `directory`, newest first (the newer may be cut short if the run
    was killed while writing it; the older is the fallback): the two written in turn, and any
    that LIGGGHTS wrote when it was stopped with SIGTERM (restart_forced_liggghts_<step>.data,
    at the step it stopped, so that a resume from it loses nothing)."""
    found = [os.path.join(directory, f) for f in os.listdir(directory)
             if f in RESTART_FILES or (f.startswith(FORCED_RESTART_PREFIX) and f.endswith(".data"))]
    return sorted(found, key=os.path.getmtime, reverse=True)


def centre_density(points, width, per_body, body_volume):
    """(count of centres in the slab 2 d_p .. top - 2 d_p) / per_body * V_p / (A * h)."""
    if not points:
        return math.nan
    top = max(z for z in points)
    lo, hi = 2.0 * DP, top - 2.0 * DP
    if hi <= lo:
        return math.nan
    n = sum(1 for z in points if lo <= z < hi) / per_body
    return n * body_volume / (width * width * (hi - lo))


def read_dump_z(path):
    zs, reading, columns = [], False, []
    with open(path) as f:
        for line in f:
            if line.startswith("ITEM: ATOMS"):
                columns = line.split()[2:]
                reading = True
                continue
            if line.startswith("ITEM:"):
                reading = False
                continue
            if reading:
                zs.append(float(line.split()[columns.index("z")]))
    return zs


def liggghts_progress(log_path, dt):
    """[(simulated s, wall s)] from the thermo lines (step ... cpu) of a LIGGGHTS log, the runs
    chained (each run's cpu column restarts at 0)."""
    points, offset, last, columns = [], 0.0, 0.0, None
    with open(log_path) as f:
        for line in f:
            words = line.split()
            if words[:1] == ["Step"]:
                columns = words
                offset += last
                last = 0.0
                continue
            if columns is None:
                continue
            if len(words) != len(columns) or not words[0].isdigit():
                columns = None if words[:1] == ["Loop"] else columns
                continue
            last = float(words[columns.index("CPU")])
            points.append((int(words[0]) * dt, offset + last))
    return points


def liggghts_logs(directory):
    """A run's LIGGGHTS logs in order: the first run's, then each resumed one's."""
    logs = [os.path.join(directory, "log.liggghts")]
    k = 1
    while os.path.exists(os.path.join(directory, "log.resume%d.liggghts" % k)):
        logs.append(os.path.join(directory, "log.resume%d.liggghts" % k))
        k += 1
    return [log for log in logs if os.path.exists(log)]


def chained_progress(logs, dt):
    """[(simulated s, wall s)] over a run and its resumptions: each resumed log starts at the
    restart file's step, its wall counted from the earlier logs' wall at that step (their points
    past it dropped: work redone)."""
    points = []
    for log in logs:
        segment = liggghts_progress(log, dt)
        if not segment:
            continue
        if points:
            t0 = segment[0][0]
            w0 = wall_reached(points, t0)
            points = [p for p in points if p[0] < t0] + [(t, w0 + w) for t, w in segment]
        else:
            points = segment
    return points


def cylpack_progress(log_path):
    """[(simulated s, wall s)] from cylpack's progress lines ("t = T s  step N  [wall W s]  R
    steps/s ..."; without the wall field, as before 3d3ff40, W = N / R)."""
    points = []
    with open(log_path) as f:
        for line in f:
            words = line.split()
            if words[:2] != ["t", "="] or "steps/s" not in words:
                continue
            t = float(words[2])
            if "wall" in words[:6]:
                wall = float(words[words.index("wall") + 1])
            else:
                rate = float(words[words.index("steps/s") - 1])
                wall = int(words[words.index("step") + 1]) / rate if rate > 0 else math.nan
            points.append((t, wall))
    return points


def wall_at(points, t):
    """Wall seconds at simulated time t, linear between the logged points; NaN past the end."""
    previous = (0.0, 0.0)
    for point in points:
        if point[0] >= t:
            (t0, w0), (t1, w1) = previous, point
            return w0 + (w1 - w0) * (t - t0) / (t1 - t0) if t1 > t0 else w1
        previous = point
    return math.nan


def wall_reached(points, t):
    """wall_at, and past the last logged point (a run killed after writing a restart file but
    before its next thermo line) the last interval's rate carried on to t."""
    w = wall_at(points, t)
    if math.isnan(w) and points and t > points[-1][0]:
        (t0, w0), (t1, w1) = (points[-2] if len(points) > 1 else (0.0, 0.0)), points[-1]
        w = w1 + ((w1 - w0) / (t1 - t0) if t1 > t0 else 0.0) * (t - t1)
    return w


def print_progress(out):
    runs = []
    log = os.path.join(out, "cylpack", "log.txt")
    if os.path.exists(log):
        runs.append(("cylpack", cylpack_progress(log)))
    for key in ("spheres", "ms2", "ms4"):
        logs, script = liggghts_logs(os.path.join(out, key)), os.path.join(out, key, "in.pour")
        if logs and os.path.exists(script):
            with open(script) as f:
                dt = next(float(l.split()[1]) for l in f if l.startswith("timestep "))
            runs.append((key, chained_progress(logs, dt)))
    runs = [(key, points) for key, points in runs if points]
    if not runs:
        print("no progress in", out)
        return 1
    print("wall seconds to each simulated time (ratio to cylpack's in brackets)")
    print("%8s " % "t, s" + " ".join("%20s" % key for key, _ in runs))
    # Up to where every run has got (the last lines say how far each went).
    end = min(points[-1][0] for _, points in runs)
    base = dict(runs).get("cylpack")
    for k in range(1, 31):
        t = end * k / 30.0
        row = []
        for key, points in runs:
            w = wall_at(points, t)
            base_wall = wall_at(base, t) if base and key != "cylpack" else math.nan
            known = not (math.isnan(w) or math.isnan(base_wall))
            row.append("%10.1f %9s" % (w, "(%.2f)" % (w / base_wall) if known else ""))
        print("%8.3f " % t + " ".join("%20s" % r for r in row))
    for key, points in runs:
        print("%s: last logged t = %.4f s at %.1f s wall" % (key, points[-1][0], points[-1][1]))
    return 0


def run_liggghts(directory, script, log, threads, stdout="stdout.txt"):
    """Runs LIGGGHTS on `script` in `directory` (MPI when threads > 1); (status, wall s)."""
    cmd = ["liggghts", "-in", script, "-log", log]
    if threads > 1 and shutil.which("mpirun"):
        cmd = ["mpirun", "--allow-run-as-root", "-np", str(threads)] + cmd
    return run_timed(cmd, directory, os.path.join(directory, stdout),
                     dict(os.environ, OMP_NUM_THREADS=str(threads)))


def resume_run(directory, script, expected, dt, threads):
    """Continues the run in `directory` from its newest restart file (the older one if that
    fails); (status, wall s), the wall counting the earlier runs up to the restart, or None
    when there is nothing to resume."""
    if not os.path.exists(script):
        print("%s: no such file: nothing to resume (run without --resume first)" % script)
        return None
    with open(script) as f:
        if f.read() != expected:
            print("%s was written with other options: give --resume the --count, --time, "
                  "--height, --seed, --skin, --split and --restart-every of the first run" % script)
            return None
    restarts = latest_restart(directory)
    if not restarts:
        print("%s: no restart file (%s): was the first run given --restart-every?"
              % (directory, " or ".join(RESTART_FILES)))
        return None
    earlier = liggghts_logs(directory)
    before = chained_progress(earlier, dt)
    k = len(earlier)
    for restart in restarts:
        name = "in.resume%d" % k
        with open(os.path.join(directory, name), "w") as f:
            f.write(resume_script(expected, os.path.basename(restart)))
        log = "log.resume%d.liggghts" % k
        status, wall = run_liggghts(directory, name, log, threads, "stdout.resume%d.txt" % k)
        segment = liggghts_progress(os.path.join(directory, log), dt)
        if status == 0 and segment:
            # The earlier runs' wall up to the restarted step; their work past it is lost.
            prior = wall_reached(before, segment[0][0])
            print("%s: resumed from %s at t = %.4g s (%.1f s wall before it)"
                  % (directory, os.path.basename(restart), segment[0][0], prior))
            return status, prior + wall
        print("%s: resuming from %s failed (see %s)" % (directory, restart, log))
        k += 1
    return 1, math.nan


def run_timed(command, cwd, log, env=None):
    """Runs `command` in `cwd`, its output into `log`; (status, wall s)."""
    start = time.monotonic()
    with open(log, "w") as out:
        status = subprocess.call(command, cwd=cwd, stdout=out, stderr=subprocess.STDOUT, env=env)
    return status, time.monotonic() - start


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--count", type=int, default=1000)
    parser.add_argument("--time", type=float, default=2.5, help="simulated time, s")
    parser.add_argument("--height", type=float, default=2.0,
                        help="fill height, m (default: the paper's 2 m; the width keeps the paper's "
                             "particles per floor area, so this keeps its fill fraction too)")
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "out"))
    parser.add_argument("--cylpack", default="build/cylpack")
    parser.add_argument("--only", default="cylpack,spheres,ms2,ms4")
    parser.add_argument("--skin", type=float, default=None,
                        help="LIGGGHTS' neighbour skin, m (default 0.4 sphere diameters, at most "
                             "0.2 d_p = 2 mm: 1 mm for ms4, 2 mm for the others); cylpack's own "
                             "is set in its config")
    parser.add_argument("--split", choices=SPLITS, default="xy",
                        help="how LIGGGHTS' MPI processes share the box: xy (default): columns "
                             "from the floor up (processors * * 1); auto: LIGGGHTS' own choice, "
                             "which cuts across z and leaves one process idle once the bed has "
                             "formed (every run before 453f815)")
    parser.add_argument("--restart-every", type=float, default=0.0, metavar="SECONDS",
                        help="LIGGGHTS writes a restart file every SECONDS simulated (two files "
                             "in turn; 0: none), for --resume")
    parser.add_argument("--resume", action="store_true",
                        help="continue the LIGGGHTS runs in --out from their restart files "
                             "(the options of the first run)")
    parser.add_argument("--progress", action="store_true",
                        help="run nothing: wall time against simulated time from the logs in --out")
    args = parser.parse_args()
    if args.skin is not None and not args.skin > 0.0:
        parser.error("--skin must be a positive length in metres, got %g" % args.skin)
    if args.restart_every < 0.0:
        parser.error("--restart-every must be 0 (none) or a positive time, got %g"
                     % args.restart_every)
    if args.resume and "cylpack" in args.only.split(","):
        parser.error("--resume continues LIGGGHTS runs; leave cylpack out of --only (its own "
                     "pour resumes from its checkpoint)")
    if args.progress:
        return print_progress(args.out)
    wanted = args.only.split(",")

    # The paper's bed (0.2 x 0.2 m for 10,000) at the same areal number density.
    width = 0.2 * math.sqrt(args.count / 10000.0)
    width = max(width, 4.0 * DP)
    height = args.height
    volume = math.pi * DP ** 3 / 4.0
    os.makedirs(args.out, exist_ok=True)
    results = []

    if "cylpack" in wanted:
        d = os.path.join(args.out, "cylpack")
        shutil.rmtree(d, ignore_errors=True)
        cmd = [os.path.abspath(args.cylpack), "pour", "--out", d, "--threads", str(args.threads),
               "--seed", str(args.seed),
               "--set", "particles.count=%d" % args.count, "--set", "box.width_x=%.9g" % width,
               "--set", "box.width_y=%.9g" % width, "--set", "box.height=%.9g" % height,
               "--set", "run.max_time=%.9g" % args.time, "--set", "output.vtk_frames=false",
               # The simulation only, as LIGGGHTS runs it: no analysis and report after it.
               "--no-analysis",
               # Run the whole simulated time, as LIGGGHTS does, for equal work.
               "--set", "settling.kinetic_energy_threshold=1e-30"]
        status, wall = run_timed(cmd, ".", os.path.join(args.out, "cylpack.log"))
        if status == 0:
            import json
            with open(os.path.join(d, "summary.json")) as f:
                s = json.load(f)
            zs = []
            with open(os.path.join(d, "packing.csv")) as f:
                header = f.readline().strip().split(",")
                for line in f:
                    zs.append(float(line.split(",")[header.index("z")]))
            rho = centre_density(zs, width, 1, volume)
            results.append(("cylpack (exact cylinders)", wall, s["steps"], len(zs), rho, rho))
        else:
            print("cylpack failed, see", os.path.join(args.out, "cylpack.log"))

    runs = []
    if "spheres" in wanted:
        # Same volume as the cylinder (pi d_p^3 / 4): d = (3/2)^(1/3) d_p, not d_p.
        runs.append(("spheres", "LIGGGHTS spheres (same volume)", None,
                     0.5 * DP * 1.5 ** (1.0 / 3.0), 1))
    for layers, key in ((2, "ms2"), (4, "ms4")):
        if key in wanted:
            runs.append((key, "LIGGGHTS multisphere, %d layers" % layers, layers, None, None))
    for key, label, layers, sphere_radius, per_body in runs:
        d = os.path.join(args.out, key)
        if not args.resume:
            shutil.rmtree(d, ignore_errors=True)
            os.makedirs(d)
        template, density, solid = None, DENSITY, volume
        if layers:
            spheres = glued_cylinder(layers)
            template = os.path.join(d, "cylinder_%d.txt" % layers)
            if not args.resume:
                with open(template, "w") as f:
                    for x, y, z, r in spheres:
                        f.write("%.9g %.9g %.9g %.9g\n" % (x, y, z, r))
            # Same mass as the cylinder: LIGGGHTS takes the clump's (Monte Carlo) union volume.
            solid = union_volume(spheres)  # a clump fills its union, not the cylinder
            density = DENSITY * volume / solid
            sphere_radius, per_body = spheres[0][3], len(spheres)
        text, dt, steps = liggghts_input("spheres" if not layers else "multisphere", args.count,
                                         width, height, args.time, template, sphere_radius,
                                         density, next_prime(10007 + args.seed),
                                         args.skin or default_skin(sphere_radius),
                                         args.restart_every, args.split)
        script = os.path.join(d, "in.pour")
        if args.resume:
            ran = resume_run(d, script, text, dt, args.threads)
            if ran is None:
                continue
            status, wall = ran
        else:
            with open(script, "w") as f:
                f.write(text)
            status, wall = run_liggghts(d, "in.pour", "log.liggghts", args.threads)
        dumps = sorted(f for f in os.listdir(d) if f.startswith("final_"))
        if status != 0 or not dumps:
            print(label, "failed, see", os.path.join(d, "stdout*.txt"))
            continue
        zs = read_dump_z(os.path.join(d, dumps[-1]))
        # Envelope: each body counted as the cylinder it stands for (V_p); solid: its own volume
        # (a clump's union of spheres, 0.59 V_p for 2 layers, 0.51 for 4). An envelope density
        # above 0.74 means clumps nest into each other's scallops.
        results.append((label, wall, steps, args.count,
                        centre_density(zs, width, per_body, volume),
                        centre_density(zs, width, per_body, solid)))

    print("N = %d, simulated %.3g s, box %.4g x %.4g m, fill height %.3g m, %d thread(s), "
          "LIGGGHTS skin %s, split %s" % (args.count, args.time, width, width, height,
                                          args.threads, "%.3g mm" % (1e3 * args.skin)
                                          if args.skin else "by sphere size (see in.pour)",
                                          args.split))
    print("%-34s %10s %10s %14s %9s %9s   %s" % (
        "run", "wall s", "steps", "particle-st/s", "envelope", "solid",
        "ratios to cylpack (wall, p-s/s, envelope density)"))
    base = results[0] if results and results[0][0].startswith("cylpack") else None
    for label, wall, steps, n, envelope, solid in results:
        rate = n * steps / wall
        ratio = ""
        if base is not None:
            base_rate = base[3] * base[2] / base[1]
            ratio = "%.3g  %.3g  %.3g" % (wall / base[1], rate / base_rate, envelope / base[4])
        print("%-34s %10.2f %10d %14.4g %9.4f %9.4f   %s" % (label, wall, steps, rate, envelope,
                                                          solid, ratio))
    return 0


if __name__ == "__main__":
    sys.exit(main())
