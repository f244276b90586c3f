"""Benchmark of the nearbed drag laws and of fix nearbed/drag in a DEM bed.

Two parts, printed as Markdown tables:

1. Drag laws: scripts/bench/bench_drag_law.cpp is compiled with the flags of the LIGGGHTS
   build (NEARBED_LIGGGHTS_CXX_FLAGS of its CMakeCache.txt, or --cxxflags) and times
   nearbed::drag::correction() for every model over 1e6 random (h/D, Re, eps): ns per
   evaluation and the ratio to `standard`, for the scalar law and the batch the fix uses.
2. DEM step: a packed bed of about 20 000 equal spheres on a wall, periodic in x and y,
   settled once and saved with write_restart; every timed run starts from that restart.
   Variants: (a) the fork with `fix nearbed/drag ... bed plane`, (b) the fork without the
   fix, (c) the packaged LIGGGHTS without the fix, (d) the fork with `bed particles`;
   --decompose adds the fix with the models `stokes` (e) and `standard` (f).
   Only the timed `run` counts: LIGGGHTS' "Loop time", and the CPU time of the loop (the
   process's CPU time minus that of the same input with `run 0`), which a shared machine
   does not inflate. The variants are interleaved (a b c d a b c d ...), ratios are taken
   within each round and the median over the rounds is reported.
3. --lubrication (instead of 1 and 2): the DEM step of the bedload case's bed
   (cases/bedload/DEM, bed/small.data, DEM-only: the analytic channel flow at Theta 0.3,
   dt 2e-5 s) with fix nearbed/lubrication (DEM/lubrication.include: step implicit at the
   roughness 1e-3, step explicit at the time step's stable roughness, step implicit with the
   shear film) and without it, timed as
   in 2: interleaved rounds, the ratio of Loop time and of loop CPU time within each round,
   their medians.

Example (the fork is found as nearbedlib/environment.py says: $NEARBED_LIGGGHTS, else the
build's):
    /usr/bin/python3 scripts/nearbed bench liggghts --decompose
"""

import math
import os
import platform
import re
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from . import environment
from .lammps_dump import read_dump

LAW_SOURCE = environment.REPO / "scripts" / "bench" / "bench_drag_law.cpp"
LAW_INCLUDE = environment.REPO / "liggghts_src"

# Bed and flow. The flow is a prescribed laminar open-channel profile over the bed; UMAX is
# chosen so that the drag on a top-layer grain is about half its weight: the bed stays in
# place, so with and without the fix the contact work per step is the same and the
# difference is the cost of the fix.
DIAMETER = 1e-3          # m
DENSITY = 2650.0         # kg/m^3
RHO_F = 1000.0           # kg/m^3
NU = 1e-6                # m^2/s
LATTICE_GAP = 1.05       # lattice spacing / D of the initial loose packing
BED_LAYERS = 14          # lattice layers; the box side follows from the particle count
FLOW_DEPTH = 10.0        # H / D
UMAX = 1.0               # m/s, surface velocity of the channel profile
TIMESTEP = 5e-6          # s, about 8 % of the Rayleigh time for E = 5e6 Pa
SKIN = 0.2               # neighbour skin / D
BED_SOLID_FRACTION = 0.3  # the threshold that defines the bed surface, as in `bed particles`

LOOP_RE = re.compile(r"Loop time of ([0-9.eE+-]+) on (\d+) procs .*?"
                     r"for (\d+) steps with (\d+) atoms")
SECTION_RE = re.compile(r"^(Pair|Neigh|Comm|Outpt|Other)\s+time \(%\) = ([0-9.eE+-]+)", re.M)
BUILDS_RE = re.compile(r"^Neighbor list builds = (\d+)", re.M)


# --------------------------------------------------------------------------------------------
# drag laws


def liggghts_cxx_flags(build):
    """The optimisation flags the LIGGGHTS build compiles the fix with (its CMake cache)."""
    cache = Path(build) / "CMakeCache.txt"
    text = cache.read_text() if cache.is_file() else ""
    m = re.search(r"^NEARBED_LIGGGHTS_CXX_FLAGS:\w+=(.*)$", text, re.M)
    if not m:
        raise environment.NotFoundError(f"no NEARBED_LIGGGHTS_CXX_FLAGS in {cache}: build nearbed "
                                        "(bash scripts/build.sh) or give --cxxflags")
    return m.group(1).strip()


def build_law_bench(workdir, flags, cxx="g++"):
    """Compile bench_drag_law.cpp into workdir with `flags` (a string); returns the executable."""
    exe = Path(workdir) / "bench_drag_law"
    avx2 = Path(workdir) / "nearbed_drag_batch_avx2.o"
    flags = flags.split()
    # the batch kernel is built as in the LIGGGHTS build: its own object with -mavx2 -mfma
    subprocess.run([cxx] + flags + ["-std=c++11", "-mavx2", "-mfma", "-c",
                    str(LAW_INCLUDE / "nearbed_drag_batch_avx2.cpp"), "-o", str(avx2)], check=True)
    cmd = [cxx] + flags + ["-std=c++11", f"-I{LAW_INCLUDE}", str(LAW_SOURCE),
                           str(LAW_INCLUDE / "nearbed_drag_batch.cpp"), str(avx2), "-lmvec",
                           "-o", str(exe)]
    subprocess.run(cmd, check=True)
    return exe


def run_law_bench(exe, evaluations, repeats):
    """Run the law benchmark; returns {"time"|"batch": {model: [ns per evaluation, one per
    repetition]}}: the scalar law and the batch evaluation the fix uses."""
    out = subprocess.run([str(exe), str(evaluations), str(repeats)], check=True,
                         capture_output=True, text=True).stdout
    times = {"time": {}, "batch": {}}
    for line in out.splitlines():
        parts = line.split()
        if parts and parts[0] in times:
            times[parts[0]].setdefault(parts[2], []).append(float(parts[3]))
    return times


def law_rows(times, reference="standard"):
    """Rows (model, median ns/eval, median ratio to reference, batch ns/eval, batch ratio),
    ratios taken per repetition against the same kind of evaluation."""
    rows = []
    for model in times["time"]:
        row = [model]
        for kind in ("time", "batch"):
            ns = times[kind][model]
            ref = times[kind][reference]
            row += [statistics.median(ns), statistics.median([t / r for t, r in zip(ns, ref)])]
        rows.append(tuple(row))
    return rows


# --------------------------------------------------------------------------------------------
# DEM bed


def bed_layout(particles, layers=BED_LAYERS):
    """Lattice columns per side and layers for about `particles` spheres."""
    side = max(4, int(round(math.sqrt(particles / layers))))
    return side, layers


def box_size(side, layers):
    """Box extent (lx, ly, lz) in m: periodic sides of the lattice, room for the flow above."""
    s = LATTICE_GAP * DIAMETER
    return side * s, side * s, (layers + FLOW_DEPTH + 4) * s


def input_header(lx, ly, lz, restart=None):
    """Common part of every input: box or restart, contact model, integration."""
    lines = [
        "atom_style granular",
        "atom_modify map array",
        "boundary p p f",
        "newton off",
        "communicate single vel yes",
        "units si",
        # the bed fills the lower part of the box: split the ranks in x and y only
        "processors * * 1",
    ]
    if restart is None:
        lines += [f"region box block 0 {lx:.9g} 0 {ly:.9g} 0 {lz:.9g} units box",
                  "create_box 1 box"]
    else:
        lines.append(f"read_restart {restart}")
    lines += [
        f"neighbor {SKIN * DIAMETER:.9g} bin",
        "neigh_modify delay 0",
        "fix m1 all property/global youngsModulus peratomtype 5e6",
        "fix m2 all property/global poissonsRatio peratomtype 0.45",
        "fix m3 all property/global coefficientRestitution peratomtypepair 1 0.3",
        "fix m4 all property/global coefficientFriction peratomtypepair 1 0.5",
        "pair_style gran model hertz tangential history",
        "pair_coeff * *",
        f"timestep {TIMESTEP:.9g}",
    ]
    return lines


def dynamics_lines():
    """Gravity, the bottom wall and the integrator, the same in every run."""
    return [
        "fix gravi all gravity 9.81 vector 0.0 0.0 -1.0",
        "fix zwall all wall/gran model hertz tangential history primitive type 1 zplane 0.0",
        "fix integr all nve/sphere",
    ]


def settle_input(side, layers, settle_steps, probe_steps):
    """Loose jittered lattice that collapses under gravity into a packed bed.

    The last `probe_steps` form a separate run whose loop time sizes the timed runs.
    """
    lx, ly, lz = box_size(side, layers)
    s = LATTICE_GAP * DIAMETER
    jitter = 0.02 * DIAMETER
    lines = input_header(lx, ly, lz)
    lines += [
        f"lattice sc {s:.9g} origin 0.5 0.5 0.5",
        f"region bed block 0 {side} 0 {side} 0 {layers} units lattice",
        "create_atoms 1 region bed",
        f"set group all diameter {DIAMETER:.9g} density {DENSITY:.9g}",
        # break the lattice symmetry so the columns topple into a random packing
        f"displace_atoms all random {jitter:.9g} {jitter:.9g} 0 15485863 units box",
    ]
    lines += dynamics_lines()
    lines += [
        "thermo 1000",
        "thermo_style custom step atoms ke",
        f"run {settle_steps}",
        f"run {probe_steps}",
        "write_restart bed.restart",
        "write_dump all custom bed.dump id radius x y z",
    ]
    return "\n".join(lines) + "\n"


def drag_fix_line(z_bed, bed, model="A2"):
    """`fix nearbed/drag` with the channel profile over the bed surface z_bed."""
    flow = f"fluid channel {z_bed:.9g} {FLOW_DEPTH * DIAMETER:.9g} {UMAX:.9g}"
    # the `particles` floor is the wall: the estimator then sees the whole bed
    bed_kw = f"bed plane {z_bed:.9g}" if bed == "plane" else "bed particles 0.0"
    return (f"fix drag all nearbed/drag model {model} rho_f {RHO_F:.9g} nu {NU:.9g} "
            f"{flow} {bed_kw}")


def timed_input(steps, fix_line=None):
    """Restart the settled bed, optionally add the drag fix, and run `steps` timed steps."""
    lines = input_header(0, 0, 0, restart="bed.restart")
    lines += dynamics_lines()
    if fix_line:
        lines.append(fix_line)
    # thermo only at the ends: output must not count in the step time
    lines += ["thermo_style custom step atoms ke", f"thermo {steps}", f"run {steps}"]
    return "\n".join(lines) + "\n"


def run_liggghts(exe, infile, workdir, nprocs=1, log="log.liggghts"):
    """Run LIGGGHTS on infile in workdir; returns (log text, CPU seconds of all its processes).

    Raises with the output tail when it fails.
    """
    cmd = environment.mpi_command([str(exe), "-in", str(infile), "-log", log], nprocs)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    proc = subprocess.run(cmd, cwd=workdir, env=environment.run_environment(),
                          capture_output=True, text=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime)
    logfile = Path(workdir) / log
    text = logfile.read_text() if logfile.exists() else ""
    if proc.returncode != 0 or "ERROR" in text:
        raise RuntimeError(f"{' '.join(cmd)} exited {proc.returncode} in {workdir}\n"
                           f"{text[-3000:]}\n{proc.stdout[-2000:]}\n{proc.stderr[-2000:]}")
    return text, cpu


def parse_runs(text):
    """Every run of a log: dicts with loop time, procs, steps, atoms, sections, builds."""
    runs = []
    for m in LOOP_RE.finditer(text):
        tail = text[m.end():]
        nxt = LOOP_RE.search(tail)
        block = tail[:nxt.start()] if nxt else tail
        runs.append({
            "loop": float(m.group(1)), "procs": int(m.group(2)),
            "steps": int(m.group(3)), "atoms": int(m.group(4)),
            "sections": {k: float(v) for k, v in SECTION_RE.findall(block)},
            "builds": int(BUILDS_RE.search(block).group(1)) if BUILDS_RE.search(block) else -1,
        })
    return runs


def bed_surface(radius, z, area, threshold=BED_SOLID_FRACTION, dz=None):
    """Highest height where the box-averaged solid fraction falls below `threshold`.

    The same definition as `bed particles` uses per column, here over the whole box.
    """
    dz = dz or 0.01 * DIAMETER
    grid = np.arange(0.0, (z + radius).max() + dz, dz)
    phi = np.zeros_like(grid)
    for chunk in np.array_split(np.arange(z.size), max(1, z.size // 2000)):
        d2 = radius[chunk, None] ** 2 - (grid[None, :] - z[chunk, None]) ** 2
        phi += np.pi * np.clip(d2, 0.0, None).sum(axis=0)
    phi /= area
    above = np.nonzero(phi >= threshold)[0]
    return grid[above[-1]] if above.size else 0.0


def settle_bed(exe, workdir, particles, nprocs, settle_steps, probe_steps):
    """Settle the bed once in workdir; returns (atoms, z_bed, us per step of the probe run).

    A bed settled earlier in the same workdir with the same settings is reused.
    """
    side, layers = bed_layout(particles)
    workdir = Path(workdir)
    infile = workdir / "settle.in"
    text = settle_input(side, layers, settle_steps, probe_steps)
    log = workdir / "log.settle"
    reuse = (infile.exists() and infile.read_text() == text and log.exists()
             and (workdir / "bed.restart").exists() and (workdir / "bed.dump").exists())
    if not reuse:
        infile.write_text(text)
        run_liggghts(exe, infile.name, workdir, nprocs, log=log.name)
    probe = parse_runs(log.read_text())[-1]
    lx, ly, _ = box_size(side, layers)
    bed = read_dump(workdir / "bed.dump")[-1][1]
    radius, z = bed["radius"], bed["z"]
    return probe["atoms"], bed_surface(radius, z, lx * ly), 1e6 * probe["loop"] / probe["steps"]


def make_variants(fork, stock, z_bed, decompose=False):
    """The timed variants: [(key, label, binary, fix line or None)], (b) is the reference.

    With decompose, two more rows split the cost of the fix: model `stokes` (A = 1, the
    fix's particle loop without a drag law) and `standard` (Cheng's law, no wall factor).
    """
    variants = [
        ("a", "fork, fix nearbed/drag A2, bed plane", fork, drag_fix_line(z_bed, "plane")),
        ("b", "fork, no drag fix", fork, None),
        ("c", "stock LIGGGHTS, no drag fix", stock, None),
        ("d", "fork, fix nearbed/drag A2, bed particles", fork,
         drag_fix_line(z_bed, "particles")),
    ]
    if decompose:
        variants += [
            ("e", "fork, fix nearbed/drag stokes", fork, drag_fix_line(z_bed, "plane", "stokes")),
            ("f", "fork, fix nearbed/drag standard", fork,
             drag_fix_line(z_bed, "plane", "standard")),
        ]
    return variants


def time_variants(variants, workdir, steps, repeats, nprocs, progress=None):
    """Interleaved timed runs; returns {variant key: [run dicts, one per round]}.

    Besides the wall-clock loop time, every run records the CPU time of the loop: CPU time of
    the process minus that of the same input with `run 0` (start-up, restart, setup), per
    rank. On a shared machine the CPU time is not inflated by the time the run spends
    descheduled.
    """
    results = {key: [] for key, _, _, _ in variants}
    for rnd in range(repeats):
        for key, _, exe, fix_line in variants:
            infile = Path(workdir) / f"timed_{key}.in"
            infile.write_text(timed_input(steps, fix_line))
            text, cpu = run_liggghts(exe, infile.name, workdir, nprocs, log=f"log.timed_{key}")
            setup = Path(workdir) / f"setup_{key}.in"
            setup.write_text(timed_input(0, fix_line))
            cpu0 = run_liggghts(exe, setup.name, workdir, nprocs, log=f"log.setup_{key}")[1]
            run = parse_runs(text)[-1]
            run["cpu"] = max(cpu - cpu0, 0.0) / nprocs
            results[key].append(run)
            if progress:
                progress(f"  round {rnd + 1}/{repeats} ({key}): "
                         f"{1e6 * run['loop'] / run['steps']:.0f} us/step wall, "
                         f"{1e6 * run['cpu'] / run['steps']:.0f} us/step CPU")
    return results


def per_step_us(run, what="loop"):
    """us per step of a run: `loop` (wall), `cpu`, or a section of LIGGGHTS' breakdown.

    A section is given in CPU time: its share of the loop time times the loop's CPU time.
    """
    if what in ("loop", "cpu"):
        return 1e6 * run[what] / run["steps"]
    share = run["sections"].get(what, float("nan")) / run["loop"]
    return 1e6 * share * run["cpu"] / run["steps"]


def median_ratio(results, num, den, what="loop"):
    """Median over the rounds of the ratio num/den, both taken in the same round."""
    return statistics.median(n[what] / d[what] for n, d in zip(results[num], results[den]))


def dem_rows(variants, results):
    """Per variant: medians of wall and CPU us/step, Pair and Other, builds, ratios to (b)."""
    rows = []
    for key, label, _, _ in variants:
        runs = results[key]
        rows.append({
            "key": key, "label": label,
            "wall": statistics.median(per_step_us(r) for r in runs),
            "cpu": statistics.median(per_step_us(r, "cpu") for r in runs),
            "pair": statistics.median(per_step_us(r, "Pair") for r in runs),
            "other": statistics.median(per_step_us(r, "Other") for r in runs),
            "builds": "/".join(str(r["builds"]) for r in runs),
            "ratio_wall": median_ratio(results, key, "b", "loop"),
            "ratio_cpu": median_ratio(results, key, "b", "cpu"),
        })
    return rows


# --------------------------------------------------------------------------------------------
# report


def machine_note():
    """CPU model, core count and kernel, for the table's caption."""
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as fh:
            cpu = next(l.split(":", 1)[1].strip() for l in fh if l.startswith("model name"))
    except (OSError, StopIteration):
        pass
    return f"{cpu}, {os.cpu_count()} cores, Linux {platform.release()}"


def markdown(law, dem, info):
    """The report as Markdown."""
    out = [f"Machine: {info['machine']}.", ""]
    out.append(f"### Drag laws: `correction()` over {info['evaluations']:.0e} random "
               f"(h/D, Re, eps), median of {info['law_repeats']} repetitions, "
               f"`g++ {info['cxxflags']}`, "
               "CPU time")
    out += ["", "| model | scalar ns / evaluation | ratio to `standard` | batch ns / evaluation "
            "(as in the fix) | ratio to `standard` |", "|---|---:|---:|---:|---:|"]
    for model, ns, ratio, bns, bratio in law:
        out.append(f"| `{model}` | {ns:.1f} | {ratio:.2f} | {bns:.1f} | {bratio:.2f} |")
    out.append("")
    if dem:
        out.append(f"### DEM step: {info['atoms']} spheres, {info['nprocs']} MPI rank(s), "
                   f"{info['steps']} steps per run, median of {info['repeats']} interleaved "
                   "rounds")
        out += ["",
                "| variant | µs/step, Loop time | µs/step, CPU | Pair, CPU µs/step "
                "| Other, CPU µs/step | neighbour builds | ratio to (b), Loop time "
                "| ratio to (b), CPU |",
                "|---|---:|---:|---:|---:|---:|---:|---:|"]
        for r in dem:
            out.append(f"| ({r['key']}) {r['label']} | {r['wall']:.0f} | {r['cpu']:.0f} "
                       f"| {r['pair']:.0f} | {r['other']:.0f} | {r['builds']} "
                       f"| {r['ratio_wall']:.3f} | {r['ratio_cpu']:.3f} |")
        out += ["",
                "CPU is per rank, loop only (start-up subtracted). Pair and Other are "
                "LIGGGHTS' own breakdown of the loop, as shares of the CPU time; the fixes, "
                "nearbed/drag included, are in Other.", ""]
        out.append(f"- fix cost a/b: {info['ab_wall']:.3f} (Loop time), {info['ab_cpu']:.3f} "
                   f"(CPU); target <= 1.10; {info['fix_ns']:.0f} ns per particle and step (CPU)")
        out.append(f"- fork against stock b/c: {info['bc_wall']:.3f} (Loop time), "
                   f"{info['bc_cpu']:.3f} (CPU); target <= 1.00")
        out.append(f"- bed surface z_bed = {info['z_bed'] * 1e3:.3f} mm "
                   f"({info['z_bed'] / DIAMETER:.2f} D above the wall)")
    out.append(f"- A2 against standard: {info['a2']:.2f} (scalar), {info['a2_batch']:.2f} (batch); "
               "target <= 1.5")
    out.append(f"- load average (1 min) before / after: {info['load']}")
    out.append("")
    return "\n".join(out)


# --------------------------------------------------------------------------------------------
# the bedload case's DEM step with and without fix nearbed/lubrication

BEDLOAD_DEM = environment.REPO / "cases" / "bedload" / "DEM"
BEDLOAD_VARS = ["-var", "coupled", "0", "-var", "tflow", "0", "-var", "dtdem", "2e-5"]


# the film's settings timed: DEM/lubrication.include's variables before it is included
FILM_VARIANTS = {
    "implicit": "variable lub_step index implicit\n",
    "explicit": "variable lub_step index explicit\n",
    "shear": "variable lub_step index implicit\nvariable lub_shear index 1\n",
    # the suspension's dashpots alone (films no) on a uniform void fraction 0.4 (the packed
    # bed's; every grain at the cap, the stiffest case), in.bedload's index variables replaced
    "suspension": ("variable lubrication delete\nvariable lubrication index 0\n"
                   "variable suspension delete\nvariable suspension index 1\n"
                   "fix eps all property/atom nearbed_voidfraction scalar yes no no 0.4\n"),
}
# how the rows name them
FILM_LABELS = {"implicit": "step implicit", "explicit": "step explicit",
               "shear": "step implicit shear yes", "suspension": "films no suspension 0.585"}


def lubrication_inputs(steps):
    """{name: input}: the case's DEM-only set-up (in.bedload runs 0 steps), then `steps` steps
    with DEM/lubrication.include (its implicit step at the roughness 1e-3, its explicit step at
    the roughness the time step keeps stable, and the implicit step with the shear film) and
    without, and the set-up alone (its CPU time is taken off)."""
    setup = "include in.bedload\n"
    timed = "thermo_style custom step atoms ke\nthermo %d\nrun %d\n" % (steps, steps)
    film = {name: variables + "include lubrication.include\n"
            for name, variables in FILM_VARIANTS.items()}
    inputs = {name: setup + film[name] + timed for name in FILM_VARIANTS}
    inputs["without"] = setup + timed
    inputs["setup"] = setup + film["implicit"]
    return inputs


def lubrication_bench(exe, workdir, steps, repeats, nprocs, say):
    """Print the DEM step of the bedload case with the fix (either step) and without, and their
    ratios."""
    case = Path(workdir) / "bedload_DEM"
    shutil.copytree(BEDLOAD_DEM, case, dirs_exist_ok=True)
    inputs = lubrication_inputs(steps)
    for name, text in inputs.items():
        (case / f"in.{name}").write_text(text)

    def run(name):
        cmd = environment.mpi_command([str(exe), "-in", f"in.{name}", "-log", f"log.{name}",
                                       "-echo", "none"] + BEDLOAD_VARS, nprocs)
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        proc = subprocess.run(cmd, cwd=case, env=environment.run_environment(),
                              capture_output=True, text=True)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        text = (case / f"log.{name}").read_text()
        if proc.returncode != 0 or "ERROR" in text:
            raise RuntimeError(f"{' '.join(cmd)} exited {proc.returncode} in {case}\n"
                               f"{text[-3000:]}\n{proc.stderr[-2000:]}")
        cpu = (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime)
        return text, cpu

    names = tuple(FILM_VARIANTS) + ("without",)
    settings = {}
    setup_text, cpu_setup = run("setup")
    rows = {name: [] for name in names}
    say(f"bedload DEM: {repeats} rounds of fix nearbed/lubrication (step implicit, step "
        f"explicit, step implicit with shear yes, the suspension alone) and without it, {steps} "
        f"steps each, "
        f"{nprocs} rank(s)")
    for k in range(repeats):
        for name in names:
            text, cpu = run(name)
            if name in FILM_VARIANTS:
                found = re.search(r"^(lubrication|suspension): .*$", text, re.M)
                settings[name] = found.group(0) if found else ""
            last = parse_runs(text)[-1]
            rows[name].append({"loop": last["loop"], "cpu": cpu - cpu_setup,
                               "builds": last["builds"], "pair": last["sections"].get("Pair"),
                               "atoms": last["atoms"]})
            say(f"  round {k + 1} {name:8s}: Loop time {last['loop']:.3f} s "
                f"({1e6 * last['loop'] / steps:.1f} us/step), loop CPU {cpu - cpu_setup:.3f} s, "
                f"{last['builds']} neighbour builds")
    for step in FILM_VARIANTS:
        pairs = list(zip(rows[step], rows["without"]))
        loop = statistics.median(w["loop"] / o["loop"] for w, o in pairs)
        cpu = statistics.median(w["cpu"] / o["cpu"] for w, o in pairs)
        say(settings[step])
        say(f"DEM step with fix nearbed/lubrication {FILM_LABELS[step]} / without "
            f"({rows[step][0]['atoms']} grains, median of {repeats} rounds): Loop time "
            f"{loop:.3f}, loop CPU {cpu:.3f}")
    return 0


def add_arguments(p):
    """The options of `nearbed bench liggghts`."""
    p.add_argument("--liggghts", type=os.path.abspath, default=None,
                   help="the fork's binary (default $NEARBED_LIGGGHTS, else the build's)")
    p.add_argument("--cxxflags", default=None,
                   help="compiler flags of the drag-law benchmark (default those of the "
                        "LIGGGHTS build, NEARBED_LIGGGHTS_CXX_FLAGS of <build>/CMakeCache.txt)")
    p.add_argument("--stock", type=os.path.abspath, default="/usr/bin/liggghts",
                   help="the packaged LIGGGHTS without the nearbed fix (default %(default)s)")
    p.add_argument("--particles", type=int, default=20000,
                   help="approximate number of spheres in the bed (default %(default)s)")
    p.add_argument("--steps", type=int, default=0,
                   help="steps per timed run; 0 sizes them for about --seconds (default)")
    p.add_argument("--seconds", type=float, default=6.0,
                   help="target length of a timed run without the fix, with --steps 0 "
                        "(default %(default)s)")
    p.add_argument("--repeats", type=int, default=3,
                   help="interleaved rounds of the DEM variants (default %(default)s)")
    p.add_argument("--np", type=int, default=1, help="MPI ranks (default %(default)s)")
    p.add_argument("--settle-steps", type=int, default=11000,
                   help="steps of the settling run that builds the bed (default %(default)s)")
    p.add_argument("--law-evaluations", type=int, default=1000000,
                   help="random (h/D, Re, eps) per drag-law pass (default %(default)s)")
    p.add_argument("--law-repeats", type=int, default=7,
                   help="repetitions of the drag-law passes (default %(default)s)")
    p.add_argument("--decompose", action="store_true",
                   help="two more DEM rows, the fix with models stokes and standard, that "
                        "split its cost into particle loop and drag law")
    p.add_argument("--skip-dem", action="store_true", help="only the drag-law benchmark")
    p.add_argument("--lubrication", action="store_true",
                   help="only the bedload case's DEM step with and without fix "
                        "nearbed/lubrication (cases/bedload/DEM/lubrication.include)")
    p.add_argument("--lub-steps", type=int, default=5000,
                   help="steps per timed run of --lubrication (default %(default)s)")
    p.add_argument("--workdir", type=os.path.abspath, help="keep inputs, logs and the settled bed here "
                                     "(default: a temporary directory, removed at the end)")
    p.add_argument("--output", type=os.path.abspath, help="also write the tables as Markdown to this file")
    p.set_defaults(func=cmd_liggghts)


def cmd_liggghts(args):
    def say(msg):
        # flushed, so that progress shows when the output is piped
        print(msg, flush=True)

    keep = args.workdir is not None
    workdir = Path(args.workdir) if keep else Path(tempfile.mkdtemp(prefix="nearbed_bench_"))
    workdir.mkdir(parents=True, exist_ok=True)
    try:
        if args.lubrication:
            exe = args.liggghts or str(environment.program("liggghts"))
            return lubrication_bench(exe, workdir, args.lub_steps, args.repeats, args.np, say)
        flags = args.cxxflags or liggghts_cxx_flags(environment.build_dir())
        say(f"drag laws: compiling {LAW_SOURCE.relative_to(environment.REPO)} (g++ {flags})")
        exe = build_law_bench(workdir, flags)
        times = run_law_bench(exe, args.law_evaluations, args.law_repeats)
        law = law_rows(times)
        info = {"machine": machine_note(), "evaluations": args.law_evaluations,
                "cxxflags": flags,
                "law_repeats": args.law_repeats,
                "a2": next(row[2] for row in law if row[0] == "A2"),
                "a2_batch": next(row[4] for row in law if row[0] == "A2")}
        for model, ns, ratio, bns, bratio in law:
            say(f"  {model:9s} {ns:7.1f} ns/eval  {ratio:5.2f} x standard   batch {bns:6.1f} ns/eval "
                f"{bratio:5.2f} x standard")
        load0 = os.getloadavg()[0]
        if args.skip_dem:
            info["load"] = f"{load0:.2f} / {os.getloadavg()[0]:.2f}"
            report = markdown(law, None, info)
            say("")
            say(report)
            if args.output:
                Path(args.output).write_text(report)
            return 0

        args.liggghts = args.liggghts or str(environment.program("liggghts"))
        for exe_path in (args.liggghts, args.stock):
            if not (Path(exe_path).is_file() and os.access(exe_path, os.X_OK)):
                sys.exit(f"LIGGGHTS binary not found: {exe_path}")

        say(f"DEM: settling a bed of about {args.particles} spheres ({args.settle_steps} steps)")
        t0 = time.time()
        atoms, z_bed, probe_us = settle_bed(args.liggghts, workdir, args.particles, args.np,
                                            args.settle_steps, 500)
        say(f"  {atoms} spheres, bed surface {z_bed * 1e3:.3f} mm, {probe_us:.0f} us/step "
            f"without the fix ({time.time() - t0:.0f} s)")
        steps = args.steps or max(100, int(round(args.seconds * 1e6 / probe_us / 100.0)) * 100)

        variants = make_variants(args.liggghts, args.stock, z_bed, args.decompose)
        say(f"DEM: {args.repeats} rounds of {' '.join(f'({v[0]})' for v in variants)}, "
            f"{steps} steps each, {args.np} rank(s)")
        results = time_variants(variants, workdir, steps, args.repeats, args.np, progress=say)
        dem = dem_rows(variants, results)
        info.update({
            "atoms": atoms, "nprocs": args.np, "steps": steps, "repeats": args.repeats,
            "ab_wall": median_ratio(results, "a", "b"),
            "ab_cpu": median_ratio(results, "a", "b", "cpu"),
            "bc_wall": median_ratio(results, "b", "c"),
            "bc_cpu": median_ratio(results, "b", "c", "cpu"),
            "z_bed": z_bed, "load": f"{load0:.2f} / {os.getloadavg()[0]:.2f}",
            # CPU us per step and rank -> ns per particle and step
            "fix_ns": 1e3 * (dem[0]["cpu"] - dem[1]["cpu"]) * args.np / atoms,
        })
        report = markdown(law, dem, info)
        say("")
        say(report)
        if args.output:
            Path(args.output).write_text(report)
            say(f"written to {args.output}")
        if keep:
            say(f"inputs and logs kept in {workdir}")
        return 0
    finally:
        if not keep:
            shutil.rmtree(workdir, ignore_errors=True)
