"""`nearbed bench stability`: the stability map of fix nearbed/drag's drag update schemes
(`scheme explicit | frozen | exponential`) and of the two-way coupling.

Every run is one small simulation, classified from what it printed and what it dumped. The
held interval is the time over which a scheme holds one evaluation of the drag: the DEM step
dt (explicit, exponential), N dt for frozen over runs of N steps, the fluid step dt_f of the
coupling. It is given over the Stokes time tau_p = rho_p D^2/(18 mu) (`held_over_tau_p`) and
over the relaxation time of the law at the run's reference state, tau = m/(3 pi mu D A)
(`h_ref`; `h_start` with the A at the run's start, the value the fix checks there).

Scenarios (DEM-only with the fix's analytic fluid, then coupled with nearbedFoam):

  settle   one sphere settling from rest in quiescent water (model standard, buoyancy), D set
           by the terminal Re_p; reference: the force balance 3 pi mu D A U = (rho_p - rho_f)
           V g. frozen holds the drag over runs of FROZEN_STEPS steps.
  carry    one sphere at rest at h/D = 1 in the laminar channel (fluid channel, model A2, bed
           plane), no gravity: it is carried up to u(z); Re_p is that of the initial slip.
  bed      a bed of two square layers of 9 spheres (Hertz contacts, a floor wall, gravity,
           buoyancy) under the channel flow, loaded by a drag of half the top grains' submerged
           weight; the DEM step is 8 % of the Rayleigh time and dt/tau_p is set by the viscosity.
  coupled  nearbedFoam with LIGGGHTS in-process: a cluster of 8 spheres settling between a
           no-slip bed and lid (coupled_case.py), cells of 1 to 3 D, dt_DEM = 0.1 tau_p,
           dt_f = N dt_DEM; momentumSource semiImplicit, and explicit for cells of D. The
           coupling record gives the relaxation number dt_f/tau_p and the fluid's,
           dt_f sum(3 pi mu D A)/(rho_f eps V) (the largest over the cells).
  packedbed the bedload case (cases/bedload, its saved packed bed of 1 mm grains, s = 2.5,
           nu = 1e-4 m^2/s, one rank, on the settings the map was measured with: cells of
           2 D x 2 D x 1 D and a DEM step of 1e-5 s) at Theta = PACKED_THETA, below the
           threshold of every law (the Shields sweep: 0.078 for ewy, 0.13 for A1/A2,
           docs/validation.md), for PACKED_END s, over the fluid step (DEM steps per fluid step: -couple) for a hindered
           law (ewy, A up to 14 in the bed), the wall laws (A1, A2) and standard; the coupling
           record gives the relaxation number dt_f/tau (h_ref here: the law's tau in the packed
           bed, not tau_p). A bed below its threshold must stay at rest: it oscillates when the
           rms of Phi(t) = q(t)/sqrt((s-1) g D^3) over the second half of the record exceeds
           PACKED_PHI_RMS (at rest: 2e-8 to 2.4e-4; rocking: 1.4e-3 to 0.08).

Classes, the first that applies (CLASSES, classify()):

  blowup       the kinetic energy exceeded BLOWUP_FACTOR times the force-balance estimate
               (1/2) m U_ref^2 at a dumped step, or grew by GROWTH_FACTOR over the last third
               of the run beyond that estimate, or the fix's velocity bound stopped the run (its
               10 x the speeds of the flow is the same factor 100 in energy)
  nan          a non-finite value: the fix's or the coupling's message about one, a NaN or an
               infinity in the output or the dumps, a floating-point exception
  lost         a particle lost: the fix's end-of-run count, LIGGGHTS' "Lost atoms", the
               coupling's particles outside the fluid domain
  eps          the coupling's void fraction left (voidfractionMin, 1]: clamped (spread) cells in
               the coupling record, the spreading error, or the fix's nearbed_voidfraction check
  refused      the fix's stability check stopped the run (the held interval over tau at or
               beyond the scheme's limit, at the run's start or at a step) and nothing above
  error        any other non-zero exit
  oscillating  bounded, but the velocity passed its reference value by more than OVERSHOOT_TOL
               of the approach, or the velocity or the drag changed direction at least
               ALTERNATION_MIN times in a row by more than ALTERNATION_TOL of its scale
               (period-2 oscillation of the held interval; the full-step velocity of velocity
               Verlet is the mean of two half steps, so a 2-cycle shows in the drag); in the
               packed bed: the bed moved (above)
  stable       none of these

The default grid (SWEEP, 1056 runs) took 22 minutes on 2 cores with another sweep running on
both; --full (FULL, 6270 runs) is for a quiet machine. The map is data/stability_map.csv and
.png; data/stability_map.md holds its tables: where each scheme fails and the fix's and the
coupling's checks against the map (docs/bench_stability.md).
"""
import argparse
import concurrent.futures
import csv
import math
import os
import re
import shutil
import subprocess
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np

from . import bedload_case, bedload_runs, coupled_case, drag_law, environment, liggghts_input
from .lammps_dump import DumpError, read_dump

SCHEMES = ("explicit", "frozen", "exponential")
CLASSES = ("stable", "oscillating", "refused", "error", "eps", "lost", "nan", "blowup")
FAILURES = ("refused", "error", "eps", "lost", "nan", "blowup")
SCENARIOS = ("settle", "carry", "bed", "coupled", "packedbed")
COUPLED_SCENARIOS = ("coupled", "packedbed")

OVERSHOOT_TOL = 0.01      # of the approach |target - start|: the terminal velocity to 1 %
ALTERNATION_TOL = 0.01    # of the series' scale
ALTERNATION_MIN = 3       # direction changes in a row
BLOWUP_FACTOR = 100.0     # kinetic energy over (1/2) m U_ref^2: 10 x the speed
GROWTH_FACTOR = 10.0      # energy growth over the last third of a run

FROZEN_STEPS = 10         # DEM steps of a frozen run in the DEM-only scenarios
COUPLED_DEM_RATIO = 0.1   # dt_DEM / tau_p of the coupled runs

RHO_F, NU_WATER, G = 1000.0, 1e-6, 9.81

PACKED_THETA = 0.05       # Shields number of the packed bed: below every law's threshold
PACKED_END = 3.0          # simulated seconds (the oscillation at relaxation 5.5 shows in 1 s)
PACKED_PHI_RMS = 1e-3     # rms of Phi(t) over the second half beyond which the bed moved


# ------------------------------------------------------------------------------ classification
def overshoot(x, target, start):
    """How far the series x went beyond `target` coming from `start`, as a fraction of
    |target - start| (0 if it never passed it)."""
    x = np.asarray(x, float)
    span = target - start
    if span == 0 or x.size == 0:
        return 0.0
    return max(0.0, float(np.max((x - target) / span)))


def alternations(x, scale, tol=ALTERNATION_TOL):
    """Longest run of consecutive direction changes of x whose increments both exceed
    tol * scale: 1 for a single overshoot and return, many for a period-2 oscillation."""
    d = np.diff(np.asarray(x, float))
    big = np.abs(d) > tol * abs(scale)
    flips = big[1:] & big[:-1] & (np.sign(d[1:]) == -np.sign(d[:-1]))
    best = run = 0
    for f in flips:
        run = run + 1 if f else 0
        best = max(best, run)
    return best


def kinetic_energy_blowup(ke, ke_ref, factor=BLOWUP_FACTOR, growth=GROWTH_FACTOR):
    """KE beyond factor * ke_ref at any sample, or growing by `growth` over the last third of
    the series to beyond ke_ref (growth without bound)."""
    ke = np.asarray(ke, float)
    if ke.size == 0 or ke_ref <= 0:
        return False
    if np.nanmax(ke) > factor * ke_ref:
        return True
    k = (2 * ke.size) // 3
    return bool(ke.size >= 6 and ke[-1] > ke_ref and ke[-1] > growth * max(ke[k], 1e-300))


_NAN = re.compile(r"(?<![A-Za-z_])[-+]?(nan|inf)(?![A-Za-z_])", re.I)
_PATTERNS = {
    # (OpenFOAM's banner says "Floating point exception trapping enabled")
    "nan": re.compile(r"not finite|non-finite|Floating point exception(?! trapping)", re.I),
    "lost": re.compile(r"were lost during the run|Lost atoms|outside the fluid domain"),
    "velocity_bound": re.compile(r"beyond the velocity bound"),
    "eps": re.compile(r"still have a solid fraction above|nearbed_voidfraction = \S+ is outside"),
    "refused": re.compile(r"the (explicit|frozen|exponential) drag is unstable"),
    "warned": re.compile(r"WARNING: fix nearbed/drag \(id \S+\): the \w+ drag oscillates"),
    "warned_relaxation": re.compile(r"(?<!fluid )relaxation number \S+ > "),
    "warned_fluid_relaxation": re.compile(r"fluid relaxation number \S+ > "),
    "warned_courant": re.compile(r"particle Courant number \S+ > "),
    "warned_cells": re.compile(r"(cells|kernels) smaller than \S+ particle volumes"),
}
_REFUSED_STEP = re.compile(r"drag is unstable at step (\d+)")
_ERROR_LINE = re.compile(r"^(ERROR|.*FOAM FATAL).*$", re.M)


def scan_output(text):
    """What a run printed: dict of the flags of _PATTERNS (True/False), `refused_step` (the step
    the fix's check stopped at; 0 at the run's start; None), `message` (the first error line)."""
    out = {name: bool(p.search(text)) for name, p in _PATTERNS.items()}
    errors = [m.group(0) for m in _ERROR_LINE.finditer(text)]
    error_text = "\n".join(errors)
    # a NaN or infinity as a number, in an error or a solver line (not in words)
    out["nan"] = out["nan"] or bool(_NAN.search(error_text)) or any(
        _NAN.search(line) for line in text.splitlines()
        if "residual" in line or line.lstrip().startswith(("Step", "Courant")))
    step = _REFUSED_STEP.search(text)
    out["refused_step"] = int(step.group(1)) if step else (0 if out["refused"] else None)
    out["message"] = errors[0].strip()[:240] if errors else ""
    return out


def classify(returncode, found, evidence):
    """The class of a run (one of CLASSES) from its exit code, scan_output() and the measured
    evidence: dict with `finite`, `blowup` (kinetic_energy_blowup), `overshoot`, `alternations`
    and `clamped` (clamped cells; 0 without a coupling)."""
    if evidence.get("blowup") or found.get("velocity_bound"):
        return "blowup"
    if found.get("nan") or not evidence.get("finite", True):
        return "nan"
    if found.get("lost"):
        return "lost"
    if found.get("eps") or evidence.get("clamped", 0) > 0:
        return "eps"
    if found.get("refused"):
        return "refused"
    if returncode != 0:
        return "error"
    if (evidence.get("overshoot", 0.0) > OVERSHOOT_TOL
            or evidence.get("alternations", 0) >= ALTERNATION_MIN
            or evidence.get("bed_moved", False)):
        return "oscillating"
    return "stable"


def measure(frames, mass, ke_ref, u_ref, f_ref, target=None, start=None, component=2):
    """Evidence of classify() from the dumped frames (lists of arrays per column): the kinetic
    energy against ke_ref, overshoot of the mean velocity component `component` past `target`
    (None: not measured), alternations of every particle's velocity (scale u_ref) and drag
    (scale f_ref); plus `ke_max_ratio` and `terminal_error`."""
    v = np.array([[fr["vx"], fr["vy"], fr["vz"]] for fr in frames], float)   # (t, 3, n)
    fd = np.array([[fr["f_drag[1]"], fr["f_drag[2]"], fr["f_drag[3]"]] for fr in frames], float)
    ev = {"finite": bool(np.all(np.isfinite(v)) and np.all(np.isfinite(fd))),
          "overshoot": 0.0, "alternations": 0, "terminal_error": float("nan"),
          "ke_max_ratio": float("nan"), "blowup": False}
    if v.size == 0:
        return ev
    ke = 0.5 * np.sum(np.asarray(mass)[None, :] * np.sum(v * v, axis=1), axis=1)
    ev["ke_max_ratio"] = float(np.nanmax(ke) / ke_ref) if ke_ref > 0 else float("nan")
    ev["blowup"] = kinetic_energy_blowup(ke, ke_ref)
    if not ev["finite"]:
        return ev
    if target is not None:
        series = v[:, component, :].mean(axis=1)
        ev["overshoot"] = overshoot(series, target, start)
        ev["terminal_error"] = float(abs(series[-1] - target) / abs(target - start))
    ev["alternations"] = int(max(
        [alternations(v[:, c, i], u_ref) for c in range(3) for i in range(v.shape[2])]
        + [alternations(fd[:, c, i], f_ref) for c in range(3) for i in range(fd.shape[2])]))
    return ev


# ------------------------------------------------------------------------------------ physics
def correction(model, h_over_d, re):
    return float(drag_law.correction(model, h_over_d, re))


def log_slope(model, h_over_d, re, rel=1e-4):
    """s = d ln A / d ln Re at Re (0 at Re = 0): the linearised schemes' factors depend on it
    (nearbed_drag_scheme.h)."""
    if re <= 0:
        return 0.0
    lo, hi = correction(model, h_over_d, re * (1 - rel)), correction(model, h_over_d, re * (1 + rel))
    return math.log(hi / lo) / math.log((1 + rel) / (1 - rel))


def settling_diameter(s, re, model="standard", nu=NU_WATER):
    """D of a sphere whose terminal Re_p is `re`: Re A(Re) = (s - 1) g D^3/(18 nu^2)."""
    return (18 * nu * nu * re * correction(model, 10.0, re) / ((s - 1) * G)) ** (1.0 / 3.0)


def stokes_time(s, d, nu):
    """tau_p = rho_p D^2/(18 mu) with rho_p = s rho_f."""
    return s * d * d / (18 * nu)


def wall_factor(h_over_d):
    return correction("A2", h_over_d, 0.0)


def channel_velocity(z, z0, depth, umax):
    q = min(max((z - z0) / depth, 0.0), 1.0)
    return umax * (2 * q - q * q)


def rayleigh_time(d, rho_p, youngs, poisson):
    """Rayleigh wave time pi R sqrt(rho/G_s)/(0.1631 nu + 0.8766) of a sphere."""
    shear = youngs / (2 * (1 + poisson))
    return math.pi * d / 2 * math.sqrt(rho_p / shear) / (0.1631 * poisson + 0.8766)


# ---------------------------------------------------------------------------------- scenarios
_HEADER = liggghts_input.PREAMBLE + """\
region box block 0 {lx!r} 0 {ly!r} {zlo!r} {zhi!r} units box
create_box 1 box
neighbor {skin!r} {style}
neigh_modify delay 0
"""


def _runs(scheme, updates, steps_held):
    """The run commands: one run, or for frozen a loop of runs of steps_held steps (each run's
    setup evaluates the held drag from the full-step velocity)."""
    if scheme != "frozen":
        return f"run {updates * steps_held}"
    return (f"variable k loop {updates}\nlabel runs\nrun {steps_held}\nnext k\n"
            "jump SELF runs")


def _dump(every):
    cols = "id vx vy vz f_drag[1] f_drag[2] f_drag[3]"
    return (f"dump d all custom {every} dump.s {cols}\n"
            f'dump_modify d sort id format "%d{" %.17g" * 6}"\n')


def _updates(h_ref, minimum=60, cap=3000):
    """Held intervals per run: 15 relaxation times or `minimum`, whichever is more."""
    return int(min(cap, max(minimum, math.ceil(15.0 / max(h_ref, 1e-12)))))


def _base(scenario, scheme, s, ratio, steps_held, **extra):
    row = dict(scenario=scenario, scheme=scheme, density_ratio=s, re_p=float("nan"),
               cells_per_d=float("nan"), source="", held_over_tau_p=ratio,
               steps_held=steps_held, dt_dem_over_tau_p=ratio / steps_held)
    row.update(extra)
    return row


def settle_spec(scheme, s, re, ratio, quick=False):
    """A sphere settling from rest (scenario settle) at held interval ratio * tau_p."""
    model = "standard"
    n_held = FROZEN_STEPS if scheme == "frozen" else 1
    d = settling_diameter(s, re, model)
    tau_p = stokes_time(s, d, NU_WATER)
    dt = ratio * tau_p / n_held
    a_ref = correction(model, 10.0, re)
    ut = re * NU_WATER / d
    h_ref = ratio * a_ref
    updates = _updates(h_ref, 30 if quick else 60)
    travel = 2 * a_ref * ut * dt               # the first step may reach the Stokes speed
    side = 20 * d
    height = max(side, 10 * travel)
    script = _HEADER.format(boundary="p p p", lx=side, ly=side, zlo=0.0, zhi=height,
                            skin=0.1 * d, style="nsq") + f"""\
pair_style none
create_atoms 1 single {side / 2!r} {side / 2!r} {height / 2!r} units box
set atom 1 diameter {d!r} density {s * RHO_F!r}
fix gravi all gravity {G!r} vector 0 0 -1
fix drag all nearbed/drag model {model} rho_f {RHO_F!r} nu {NU_WATER!r} fluid uniform 0 0 0 buoyancy 0 0 {-G!r} scheme {scheme}
fix integr all nve/sphere
timestep {dt!r}
{_dump(n_held)}{_runs(scheme, updates, n_held)}
"""
    m = s * RHO_F * math.pi / 6 * d ** 3
    row = _base("settle", scheme, s, ratio, n_held, re_p=re, a_ref=a_ref,
                s_law=log_slope(model, 10.0, re), h_ref=h_ref, h_start=ratio * correction(model, 10.0, 0.0),
                steps=updates * n_held)
    return dict(row=row, kind="dem", script=script, mass=[m], ke_ref=0.5 * m * ut * ut,
                u_ref=ut, f_ref=(s - 1) * RHO_F * math.pi / 6 * d ** 3 * G, target=-ut, start=0.0,
                component=2)


CARRY_D, CARRY_HD, CARRY_DEPTH = 1e-3, 1.0, 10.0   # D, h/D of the sphere, depth in D


def carry_spec(scheme, s, re, ratio, quick=False):
    """A sphere at rest at h/D = CARRY_HD carried by the channel flow (scenario carry)."""
    d = CARRY_D
    n_held = FROZEN_STEPS if scheme == "frozen" else 1
    tau_p = stokes_time(s, d, NU_WATER)
    dt = ratio * tau_p / n_held
    depth, z = CARRY_DEPTH * d, CARRY_HD * d
    u = re * NU_WATER / d
    q = z / depth
    umax = u / (2 * q - q * q)
    a_start, a_ref = correction("A2", CARRY_HD, re), wall_factor(CARRY_HD)
    h_ref = ratio * a_ref
    updates = _updates(h_ref, 30 if quick else 60)
    length = max(10 * d, 4 * u * dt)
    script = _HEADER.format(boundary="p p f", lx=length, ly=10 * d, zlo=0.0, zhi=depth,
                            skin=0.1 * d, style="nsq") + f"""\
pair_style none
create_atoms 1 single {length / 2!r} {5 * d!r} {z!r} units box
set atom 1 diameter {d!r} density {s * RHO_F!r}
fix drag all nearbed/drag model A2 rho_f {RHO_F!r} nu {NU_WATER!r} fluid channel 0.0 {depth!r} {umax!r} bed plane 0.0 scheme {scheme}
fix integr all nve/sphere
timestep {dt!r}
{_dump(n_held)}{_runs(scheme, updates, n_held)}
"""
    m = s * RHO_F * math.pi / 6 * d ** 3
    row = _base("carry", scheme, s, ratio, n_held, re_p=re, a_ref=a_ref, s_law=0.0,
                h_ref=h_ref, h_start=ratio * a_start, steps=updates * n_held)
    return dict(row=row, kind="dem", script=script, mass=[m], ke_ref=0.5 * m * u * u, u_ref=u,
                f_ref=3 * math.pi * RHO_F * NU_WATER * d * a_start * u, target=u, start=0.0,
                component=0)


BED_D, BED_LOAD, BED_STEPS = 1e-3, 0.5, 2000
BED_CONTACTS = dict(youngs=5e6, poisson=0.45, restitution=0.3, friction=0.5)


def bed_positions(d, n=3):
    """Two square layers of n x n spheres of spacing d, the upper one in the pockets of the
    lower, resting on the floor z = 0 (touching, no overlap)."""
    lower = [((i + 0.5) * d, (j + 0.5) * d, 0.5 * d) for i in range(n) for j in range(n)]
    upper = [(((i + 1) % n) * d, ((j + 1) % n) * d, (0.5 + math.sqrt(0.5)) * d)
             for i in range(n) for j in range(n)]
    return lower + upper


def bed_spec(scheme, s, ratio, quick=False):
    """A small bed with contacts in the channel flow (scenario bed); the viscosity sets tau_p."""
    d = BED_D
    n_held = FROZEN_STEPS if scheme == "frozen" else 1
    rho_p = s * RHO_F
    dt = 0.08 * rayleigh_time(d, rho_p, BED_CONTACTS["youngs"], BED_CONTACTS["poisson"])
    tau_p = n_held * dt / ratio
    nu = rho_p * d * d / (18 * tau_p) / RHO_F
    pts = bed_positions(d)
    z_top = pts[-1][2]
    depth = 10 * d
    weight = (rho_p - RHO_F) * math.pi / 6 * d ** 3 * G
    u_top = BED_LOAD * weight / (3 * math.pi * RHO_F * nu * d * wall_factor(z_top / d))
    q = z_top / depth
    umax = u_top / (2 * q - q * q)
    steps = (BED_STEPS // 4 if quick else BED_STEPS)
    atoms = "\n".join(f"create_atoms 1 single {x!r} {y!r} {z!r} units box" for x, y, z in pts)
    script = _HEADER.format(boundary="p p f", lx=3 * d, ly=3 * d, zlo=0.0, zhi=depth,
                            skin=0.1 * d, style="bin") + f"""\
{coupled_case.contact_lines(BED_CONTACTS)}
{atoms}
set group all diameter {d!r} density {rho_p!r}
fix gravi all gravity {G!r} vector 0 0 -1
fix drag all nearbed/drag model A2 rho_f {RHO_F!r} nu {nu!r} fluid channel 0.0 {depth!r} {umax!r} bed plane 0.0 buoyancy 0 0 {-G!r} scheme {scheme}
fix integr all nve/sphere
timestep {dt!r}
{_dump(n_held)}{_runs(scheme, steps // n_held, n_held)}
"""
    m = rho_p * math.pi / 6 * d ** 3
    u_settle = weight / (3 * math.pi * RHO_F * nu * d)
    u_ref = max(u_top, u_settle)
    a_ref = wall_factor(0.5)                 # the lower layer, at contact: the stiffest
    row = _base("bed", scheme, s, ratio, n_held, re_p=u_top * d / nu, a_ref=a_ref, s_law=0.0,
                h_ref=ratio * a_ref, h_start=ratio * a_ref, steps=steps)
    return dict(row=row, kind="dem", script=script, mass=[m] * len(pts),
                ke_ref=0.5 * m * u_ref * u_ref * len(pts), u_ref=u_ref, f_ref=weight,
                target=None, start=None, component=0)


COUPLED_D, COUPLED_RE = 1e-3, 0.01
COUPLED_BOX = (6, 6, 24)            # in D: divisible by cells of 1, 2 and 3 D


def cluster_positions(d, box):
    """8 spheres on a cube of edge 1.5 d, centred horizontally, 6 d below the top."""
    cx, cy, cz = box[0] / 2, box[1] / 2, box[2] - 6 * d
    h = 0.75 * d
    return [(cx + i * h, cy + j * h, cz + k * h) for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)]


def coupled_spec(scheme, s, cell, ratio, source="semiImplicit", quick=False):
    """A cluster settling in the coupled solver (scenario coupled): cells of `cell` D, dt_f =
    ratio tau_p, dt_DEM = COUPLED_DEM_RATIO tau_p."""
    d = COUPLED_D
    a_ref = correction("standard", 10.0, COUPLED_RE)
    nu = math.sqrt((s - 1) * G * d ** 3 / (18 * COUPLED_RE * a_ref))
    tau_p = stokes_time(s, d, nu)
    n = max(1, int(round(ratio / COUPLED_DEM_RATIO)))
    dt_dem = COUPLED_DEM_RATIO * tau_p
    dt_f = n * dt_dem
    ut = COUPLED_RE * nu / d
    box = tuple(b * d for b in COUPLED_BOX)
    # 15 tau_p, at least 30 steps, at most a fall of 12 d at 2.5 u_t (the cluster is faster)
    steps = max(30, math.ceil(15 * tau_p / dt_f))
    steps = min(steps, max(12, int(12 * d / (2.5 * ut * dt_f))))
    if quick:
        steps = min(steps, 12)
    row = _base("coupled", scheme, s, n * COUPLED_DEM_RATIO, 1, re_p=COUPLED_RE,
                cells_per_d=1.0 / cell, source=source, a_ref=a_ref,
                s_law=log_slope("standard", 10.0, COUPLED_RE),
                h_ref=n * COUPLED_DEM_RATIO * a_ref, h_start=n * COUPLED_DEM_RATIO,
                steps=steps, dt_dem_over_tau_p=COUPLED_DEM_RATIO)
    row["steps_held"] = n
    m = s * RHO_F * math.pi / 6 * d ** 3
    return dict(row=row, kind="coupled", mass=[m] * 8, ke_ref=0.5 * m * ut * ut * 8, u_ref=ut,
                f_ref=(s - 1) * RHO_F * math.pi / 6 * d ** 3 * G, target=None, start=None,
                component=2,
                case=dict(box=box, cells=tuple(int(round(b / cell)) for b in COUPLED_BOX),
                          nu=nu, rho_f=RHO_F, dt=dt_f, end=steps * dt_f, dem_dt=dt_dem,
                          every=n, scheme=scheme, density=s * RHO_F, d=d, source=source))


def packedbed_spec(model, couple, quick=False):
    """The bedload case's packed bed at Theta = PACKED_THETA (scenario packedbed) with `couple`
    DEM steps per fluid step; the held interval and the relaxation number come from the run."""
    row = _base("packedbed", "explicit", float("nan"), float("nan"), couple, model=model,
                source="", steps=float("nan"), h_ref=float("nan"), h_start=float("nan"))
    # no dumped frames: the class comes from q(t) and the record (run_packedbed)
    return dict(row=row, kind="packedbed", model=model, couple=couple,
                end=0.05 if quick else PACKED_END, mass=[], ke_ref=0.0, u_ref=1.0, f_ref=1.0,
                target=None, start=None, component=0)


# ----------------------------------------------------------------------------------- running
def _frames(path):
    try:
        return [fr for _, fr in read_dump(path, finite=False)]   # nan and inf mark a diverged run
    except (OSError, DumpError):
        return []


def _finish(spec, returncode, text, frames, seconds, extra=None):
    found = scan_output(text)
    ev = measure(frames, spec["mass"], spec["ke_ref"], spec["u_ref"], spec["f_ref"],
                 spec["target"], spec["start"], spec["component"])
    ev.update(extra or {})
    row = dict(spec["row"])
    row.update(cls=classify(returncode, found, ev), refused_step=found["refused_step"],
               warned=found["warned"], warned_relaxation=found["warned_relaxation"],
               warned_courant=found["warned_courant"], warned_cells=found["warned_cells"],
               warned_fluid_relaxation=found["warned_fluid_relaxation"],
               ke_max_ratio=ev["ke_max_ratio"], overshoot=ev["overshoot"],
               alternations=ev["alternations"], terminal_error=ev["terminal_error"],
               relaxation_max=ev.get("relaxation_max", float("nan")),
               fluid_relaxation_max=ev.get("fluid_relaxation_max", float("nan")),
               particle_courant_max=ev.get("particle_courant_max", float("nan")),
               clamped_cells=ev.get("clamped", 0), frames=len(frames),
               returncode=returncode, seconds=round(seconds, 2), message=found["message"])
    return row


def run_dem(spec, workdir):
    os.makedirs(workdir, exist_ok=True)
    with open(os.path.join(workdir, "in.run"), "w") as f:
        f.write(spec["script"])
    cmd = [str(environment.program("liggghts")), "-echo", "none", "-log", "log.run", "-in", "in.run"]
    t0 = time.time()
    try:
        proc = subprocess.run(cmd, cwd=workdir, env=environment.run_environment(),
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                              universal_newlines=True, errors="replace", timeout=600)
        code, text = proc.returncode, proc.stdout
    except subprocess.TimeoutExpired as err:
        code, text = -1, (err.stdout or b"").decode(errors="replace") + "\nERROR: timeout"
    return _finish(spec, code, text, _frames(os.path.join(workdir, "dump.s")), time.time() - t0)


def run_coupled(spec, workdir):
    c = spec["case"]
    d = c["d"]
    pts = cluster_positions(d, c["box"])
    every = c["every"]
    dump = (f"dump d all custom {every} dump.s id vx vy vz f_drag[1] f_drag[2] f_drag[3]\n"
            f'dump_modify d sort id format "%d{" %.17g" * 6}"\n')
    case = coupled_case.make_case(
        workdir, box=c["box"], cells=c["cells"], nu=c["nu"], rho_f=c["rho_f"], dt=c["dt"],
        end=c["end"], top="lid", dem_dt=c["dem_dt"], fix_args=f"model standard scheme {c['scheme']}",
        dem_body=coupled_case.particle_lines(pts, d, c["density"]), dem_after=dump,
        coupling={"momentumSource": c["source"], "checkInterval": "1"})
    t0 = time.time()
    try:
        proc = coupled_case.run(case, check=False, timeout=900)
        code, text = proc.returncode, proc.stdout
    except subprocess.TimeoutExpired as err:
        code, text = -1, (err.stdout or b"").decode(errors="replace") + "\nERROR: timeout"
    except subprocess.CalledProcessError as err:   # blockMesh
        code, text = err.returncode, f"ERROR: {err}"
    seconds = time.time() - t0
    extra = {}
    try:
        with warnings.catch_warnings():   # a run stopped before its first step: no lines
            warnings.simplefilter("ignore")
            rec = coupled_case.read_record(case)
        extra = dict(clamped=int(np.nansum(rec["clamped_cells"])),
                     relaxation_max=float(np.nanmax(rec["relaxation"])),
                     particle_courant_max=float(np.nanmax(rec["particle_Co"])),
                     fluid_relaxation_max=float(np.nanmax(rec.get("fluid_relaxation", np.nan))))
        if np.any(rec["particles"] < len(pts)):
            text += "\nLost atoms (coupling record)"
    except (OSError, IndexError, KeyError, ValueError):
        pass
    return _finish(spec, code, text, _frames(os.path.join(case, "DEM", "dump.s")), seconds, extra)


def phi_rms(t, q, scale):
    """rms of Phi(t) = q(t)/scale over the second half of the record t (the start, where the
    saved bed settles into the new flow, left out)."""
    t, q = np.asarray(t, float), np.asarray(q, float)
    late = q[t >= 0.5 * t[-1]] / scale
    return float(np.sqrt(np.mean(late * late)))


def run_packedbed(spec, workdir):
    """One run of the bedload case's Allrun (one rank) in workdir/case; the map's row."""
    case = bedload_runs.fresh_copy(os.path.join(workdir, "case"))
    args = ["-np", "1", "-model", spec["model"], "-theta", f"{PACKED_THETA:g}",
            "-couple", str(spec["couple"]), "-end", f"{spec['end']:g}"]
    args += bedload_runs.former_defaults(couple=False)
    t0 = time.time()
    try:
        proc = bedload_runs.run_allrun(case, args, timeout=3600)
        code, text = proc.returncode, proc.stdout
    except subprocess.TimeoutExpired as err:
        code, text = -1, (err.stdout or "") + "\nERROR: timeout"
    seconds = time.time() - t0
    solver_log = os.path.join(case, "CFD", "log.nearbedFoam")
    if os.path.isfile(solver_log):
        with open(solver_log, errors="replace") as f:
            text += f.read()
    row = dict(spec["row"])
    extra = {}
    try:
        p = bedload_case.read_parameters(os.path.join(case, "DEM", "log.liggghts"),
                                         bedload_case.COUPLED_KEYS)
        s = p["rho_p"] / p["rho_f"]
        dt_f = spec["couple"] * p["dt"]
        tau_p = p["rho_p"] * p["D"] ** 2 / (18 * p["rho_f"] * p["nu"])
        row.update(density_ratio=s, held_over_tau_p=dt_f / tau_p,
                   dt_dem_over_tau_p=p["dt"] / tau_p, cells_per_d=float("nan"))
        series = np.loadtxt(os.path.join(case, "transport.csv"), delimiter=",", skiprows=1,
                            ndmin=2)
        rms = phi_rms(series[:, 0], series[:, 1], math.sqrt((s - 1) * p["g"] * p["D"] ** 3))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            rec = coupled_case.read_record(case)
        relax = float(np.nanmax(rec["relaxation"]))
        row.update(h_ref=relax, h_start=float(rec["relaxation"][0]), steps=len(rec["relaxation"]),
                   phi_rms=rms)
        extra = dict(finite=bool(np.all(np.isfinite(series))), bed_moved=rms > PACKED_PHI_RMS,
                     clamped=int(np.nansum(rec["clamped_cells"])), relaxation_max=relax,
                     particle_courant_max=float(np.nanmax(rec["particle_Co"])),
                     fluid_relaxation_max=float(np.nanmax(rec.get("fluid_relaxation", np.nan))))
    except (OSError, IndexError, KeyError, ValueError, bedload_case.CaseError) as err:
        text += f"\nERROR: the packed-bed run's outputs: {err}"
        code = code or 1
    return _finish(dict(spec, row=row), code, text, [], seconds, extra)


RUNNERS = {"coupled": run_coupled, "packedbed": run_packedbed}     # else run_dem


def run_one(spec, workdir, keep=False):
    """Run one spec in `workdir` (removed afterwards unless keep); returns its CSV row."""
    try:
        row = RUNNERS.get(spec["kind"], run_dem)(spec, workdir)
    finally:
        if not keep:
            shutil.rmtree(workdir, ignore_errors=True)
    return row


# -------------------------------------------------------------------------------------- sweep
# settle and carry depend on the density ratio only through tau_p (their classes were the same at
# 1.05, 1.5, 2.5 and 8 on the full set), so the default grid runs them at the ends of the range
SWEEP = dict(
    ratios=(0.03, 0.1, 0.2, 0.3, 0.5, 0.7, 1.0, 1.4, 2.0, 3.0, 5.0, 10.0, 30.0, 100.0),
    density_ratios=(1.05, 1.5, 2.5, 8.0),
    free_density_ratios=(1.05, 8.0),
    reynolds=(0.1, 1.0, 10.0, 100.0),
    coupled_ratios=(0.1, 0.3, 1.0, 3.0, 10.0, 30.0),
    coupled_density_ratios=(1.05, 2.5, 8.0),
    coupled_cells=(1.0, 2.0, 3.0),            # cell size in D
    # the packed bed: DEM steps per fluid step of each law (dt 1e-5 s, cells of 2 D x 2 D x 1 D:
    # bedload_runs.former_defaults, the map's settings): relaxation numbers
    # 0.51 to 6 for ewy, 0.62 to 1.9 for A2
    packed=(("ewy", (5, 10, 15, 20, 30, 50)), ("A2", (50, 75, 100, 150)), ("A1", (50, 75)),
            ("standard", (50, 75, 100))),
)
# the denser grid of --full (about 4 times the runs of SWEEP: for a quiet machine)
FULL = dict(
    ratios=(0.02, 0.03, 0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 0.85, 1.0, 1.2, 1.4, 1.7, 2.0, 2.5, 3.0,
            5.0, 10.0, 20.0, 30.0, 100.0),
    density_ratios=(1.05, 1.2, 1.5, 2.5, 4.0, 8.0),
    free_density_ratios=(1.05, 1.2, 1.5, 2.5, 4.0, 8.0),
    reynolds=(0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0),
    coupled_ratios=(0.1, 0.2, 0.3, 0.5, 1.0, 2.0, 3.0, 5.0, 10.0, 30.0),
    coupled_density_ratios=(1.05, 1.5, 2.5, 8.0),
    coupled_cells=(1.0, 1.5, 2.0, 3.0),
    packed=(("ewy", (5, 10, 15, 20, 25, 30, 40, 50)), ("A2", (40, 50, 60, 75, 100, 150, 200)),
            ("A1", (40, 50, 60, 75, 100)), ("standard", (40, 50, 60, 75, 100, 150))),
)
QUICK = dict(ratios=(0.1, 0.7, 3.0), density_ratios=(2.5,), free_density_ratios=(2.5,),
             reynolds=(10.0,),
             coupled_ratios=(1.0, 3.0), coupled_density_ratios=(2.5,), coupled_cells=(2.0,),
             packed=(("A2", (50,)),))


def sweep_specs(scenarios=SCENARIOS, quick=False, full=False):
    """The specs of the default sweep (or of the --quick smoke test, or of the --full grid)."""
    p = QUICK if quick else FULL if full else SWEEP
    specs = []
    if "packedbed" in scenarios:        # first: the longest runs
        specs += [packedbed_spec(model, n, quick) for model, couples in p["packed"]
                  for n in couples]
    for scheme in SCHEMES:
        for s in sorted(set(p["density_ratios"]) | set(p["free_density_ratios"])):
            free = s in p["free_density_ratios"]
            for r in p["ratios"]:
                if "settle" in scenarios and free:
                    specs += [settle_spec(scheme, s, re, r, quick) for re in p["reynolds"]]
                if "carry" in scenarios and free:
                    specs += [carry_spec(scheme, s, re, r, quick) for re in p["reynolds"]]
                if "bed" in scenarios and s in p["density_ratios"]:
                    specs.append(bed_spec(scheme, s, r, quick))
        if "coupled" in scenarios:
            for s in p["coupled_density_ratios"]:
                for cell in p["coupled_cells"]:
                    sources = ("semiImplicit", "explicit") if cell == 1.0 else ("semiImplicit",)
                    for source in sources:
                        specs += [coupled_spec(scheme, s, cell, r, source, quick)
                                  for r in p["coupled_ratios"]]
    return specs


COLUMNS = ("scenario", "scheme", "model", "density_ratio", "re_p", "cells_per_d", "source",
           "held_over_tau_p", "dt_dem_over_tau_p", "steps_held", "a_ref", "s_law", "h_start",
           "h_ref", "steps", "cls", "refused_step", "warned", "warned_relaxation",
           "warned_courant", "warned_cells", "warned_fluid_relaxation", "ke_max_ratio",
           "overshoot", "alternations", "terminal_error", "relaxation_max",
           "fluid_relaxation_max", "particle_courant_max", "clamped_cells", "phi_rms",
           "frames", "returncode", "seconds", "message")


def write_csv(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})


def read_csv(path):
    def value(k, v):
        if k in ("scenario", "scheme", "model", "source", "cls", "message"):
            return v
        if k.startswith("warned"):
            return v == "True"
        if v in ("", "None"):
            return None
        return float(v)
    with open(path) as f:
        return [{k: value(k, v) for k, v in r.items()} for r in csv.DictReader(f)]


def run_sweep(specs, jobs=2, workdir=None, log=print):
    """Run the specs on `jobs` workers; rows in the order of the specs."""
    keep = workdir is not None
    root = workdir or tempfile.mkdtemp(prefix="nearbed_stability_")
    os.makedirs(root, exist_ok=True)
    rows = [None] * len(specs)
    t0 = time.time()
    try:
        with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
            futures = {}
            for i, spec in enumerate(specs):
                r = spec["row"]
                name = f"{i:04d}_{r['scenario']}_{r['scheme']}"
                futures[pool.submit(run_one, spec, os.path.join(root, name), keep)] = i
            for done, fut in enumerate(concurrent.futures.as_completed(futures), 1):
                i = futures[fut]
                rows[i] = fut.result()
                r = rows[i]
                log(f"[{done}/{len(specs)} {time.time() - t0:6.0f} s] {r['scenario']:8s} "
                    f"{r['scheme']:11s} s {r['density_ratio']:<5g} held/tau_p "
                    f"{r['held_over_tau_p']:<6g} h {r['h_ref']:<8.3g} {r['cls']}")
    finally:
        if not keep:
            shutil.rmtree(root, ignore_errors=True)
    return rows


# ------------------------------------------------------------------------------------ reports
def _group_key(r):
    """The parameter a map row is plotted against, besides the held interval."""
    if r["scenario"] in ("settle", "carry"):
        return ("Re_p", r["re_p"])
    if r["scenario"] == "bed":
        return ("s", r["density_ratio"])
    if r["scenario"] == "packedbed":
        return ("model", r["model"])
    return ("cells/D " + r["source"], r["cells_per_d"])


def onsets(rows):
    """Per scenario, scheme and plotted parameter (over all density ratios): the smallest held
    interval (over tau_p, and h_ref) of a run that is not stable, and of a failure."""
    groups = {}
    for r in rows:
        name, value = _group_key(r)
        groups.setdefault((r["scenario"], r["scheme"], name, value), []).append(r)
    out = []
    for (scenario, scheme, name, value), rs in sorted(groups.items(), key=lambda kv: (
            SCENARIOS.index(kv[0][0]), SCHEMES.index(kv[0][1]), kv[0][2], kv[0][3])):
        bad = [r for r in rs if r["cls"] != "stable"]
        fail = [r for r in rs if r["cls"] in FAILURES]
        first_bad = min(bad, key=lambda r: r["h_ref"]) if bad else None
        first_fail = min(fail, key=lambda r: r["h_ref"]) if fail else None
        good = [r for r in rs if r["cls"] == "stable"]
        out.append(dict(scenario=scenario, scheme=scheme, parameter=name, value=value,
                        runs=len(rs), first_bad=first_bad, first_fail=first_fail,
                        last_stable=max(good, key=lambda r: r["h_ref"]) if good else None,
                        classes=sorted({r["cls"] for r in rs}, key=CLASSES.index)))
    return out


def check_agreement(rows):
    """The fix's warnings and errors against the classes, per scheme (DEM-only runs and the
    coupled ones apart): a run is flagged when the fix warned or refused it."""
    out = []
    for layer, sel in (("DEM", lambda r: r["scenario"] not in COUPLED_SCENARIOS),
                       ("coupled", lambda r: r["scenario"] in COUPLED_SCENARIOS)):
        for scheme in SCHEMES:
            rs = [r for r in rows if sel(r) and r["scheme"] == scheme]
            if not rs:
                continue
            flagged = lambda r: r["warned"] or r["cls"] == "refused"
            missed = [r for r in rs if r["cls"] != "stable" and not flagged(r)]
            alarms = [r for r in rs if r["cls"] == "stable" and flagged(r)]
            out.append(dict(layer=layer, scheme=scheme, runs=len(rs),
                            bad=sum(r["cls"] != "stable" for r in rs), missed=missed,
                            alarms=alarms))
    return out


def coupling_agreement(rows):
    """The coupling's relaxation-number and particle-Courant warnings against the classes, over
    the coupled runs the fix did not refuse (a refused run stops before the coupling's checks)."""
    rs = [r for r in rows if r["scenario"] in COUPLED_SCENARIOS and r["cls"] != "refused"]
    out = []
    for key, label in (("warned_relaxation", "relaxation number dt_f/tau_p"),
                       ("warned_fluid_relaxation", "fluid relaxation number (explicit source)"),
                       ("warned_courant", "particle Courant number")):
        out.append(dict(check=label,
                        warned_bad=sum(bool(r.get(key)) and r["cls"] != "stable" for r in rs),
                        warned_stable=sum(bool(r.get(key)) and r["cls"] == "stable" for r in rs),
                        quiet_bad=sum(not r.get(key) and r["cls"] != "stable" for r in rs),
                        quiet_stable=sum(not r.get(key) and r["cls"] == "stable" for r in rs)))
    return out


def _at(r):
    if r is None:
        return "-"
    return f"{r['held_over_tau_p']:g} ({r['h_ref']:.3g}, {r['cls']})"


def markdown(rows):
    """The tables of data/stability_map.md."""
    lines = ["## Where each scheme fails", "",
             "Smallest held interval over tau_p of a run that is not stable and of a failure, "
             "over all density ratios; in brackets h_ref (over tau = m/(3 pi mu D A) at the "
             "reference state; packedbed: the largest relaxation number dt_f/tau of the "
             "coupling record, the law's tau in the packed bed) and the class.", "",
             "| scenario | scheme | parameter | runs | last stable | first not stable | "
             "first failure | classes |", "|---|---|---|---:|---|---|---|---|"]
    for o in onsets(rows):
        value = f"{o['value']:g}" if isinstance(o["value"], float) else o["value"]
        lines.append(f"| {o['scenario']} | {o['scheme']} | {o['parameter']} = {value} | "
                     f"{o['runs']} | {_at(o['last_stable'])} | {_at(o['first_bad'])} | "
                     f"{_at(o['first_fail'])} | {', '.join(o['classes'])} |")
    lines += ["", "## The fix's checks against the map", "",
              "A run is flagged when fix nearbed/drag warned (oscillating) or refused it; "
              "missed: not stable and not flagged; false alarms: stable and flagged.", "",
              "| layer | scheme | runs | not stable | missed (largest h_ref) | "
              "false alarms (smallest h_ref) |", "|---|---|---:|---:|---|---|"]
    for a in check_agreement(rows):
        miss = (f"{len(a['missed'])} ({max(r['h_ref'] for r in a['missed']):.3g})"
                if a["missed"] else "0")
        alarm = (f"{len(a['alarms'])} ({min(r['h_ref'] for r in a['alarms']):.3g})"
                 if a["alarms"] else "0")
        lines.append(f"| {a['layer']} | {a['scheme']} | {a['runs']} | {a['bad']} | {miss} | "
                     f"{alarm} |")
    lines += ["", "## The coupling's warnings against the map", "",
              "Coupled runs that the fix did not refuse.", "",
              "| check | warned, not stable | warned, stable | quiet, not stable | quiet, stable |",
              "|---|---:|---:|---:|---:|"]
    for c in coupling_agreement(rows):
        lines.append(f"| {c['check']} | {c['warned_bad']} | {c['warned_stable']} | "
                     f"{c['quiet_bad']} | {c['quiet_stable']} |")
    return "\n".join(lines) + "\n"


MARKERS = {"stable": ("o", "tab:green"), "oscillating": ("D", "tab:orange"),
           "refused": ("x", "0.45"), "error": ("*", "k"), "eps": ("P", "tab:blue"),
           "lost": ("s", "tab:brown"), "nan": ("v", "tab:purple"), "blowup": ("^", "tab:red")}


def _panels(rows):
    """Rows of the figure: (title, selector, y label, y of a row, y ticks, kind)."""
    out = []
    dens = sorted({r["density_ratio"] for r in rows})

    def offset(r):          # the density ratios side by side at each y value (log axis)
        k = dens.index(r["density_ratio"]) if r["density_ratio"] in dens else 0
        return 10 ** (0.07 * (k - (len(dens) - 1) / 2))
    for sc, label in (("settle", "settling sphere (standard): terminal Re_p"),
                      ("carry", "sphere carried by the channel (A2, h/D = 1): initial Re_p")):
        if any(r["scenario"] == sc for r in rows):
            ticks = sorted({r["re_p"] for r in rows if r["scenario"] == sc})
            out.append((label, lambda r, sc=sc: r["scenario"] == sc, "Re_p",
                        lambda r: r["re_p"] * offset(r), ticks, sc))
    if any(r["scenario"] == "bed" for r in rows):
        out.append(("bed with contacts (A2): density ratio", lambda r: r["scenario"] == "bed",
                    "s = rho_p/rho_f", lambda r: r["density_ratio"], dens, "bed"))
    for source in ("semiImplicit", "explicit"):
        sel = (lambda r, so=source: r["scenario"] == "coupled" and r["source"] == so)
        if any(sel(r) for r in rows):
            ticks = sorted({r["cells_per_d"] for r in rows if sel(r)})
            out.append((f"coupled cluster, momentumSource {source}: cells per D", sel,
                        "cells per D", lambda r: r["cells_per_d"] * offset(r), ticks, "coupled"))
    sel = lambda r: r["scenario"] == "packedbed"
    if any(sel(r) for r in rows):
        out.append((f"packed bed, Theta {PACKED_THETA:g}: relaxation number", sel,
                    "dt_f / tau (coupling record)",
                    lambda r: r["h_ref"], [0.3, 1.0, 3.0, 10.0], "packedbed"))
    return out


def _theory(ax, kind, scheme):
    """The linear limits on the held interval over tau_p, from the A and s of the law."""
    if kind in ("settle", "carry"):
        res = np.logspace(-1.3, 2.3, 60)
        if kind == "settle":
            a = np.array([correction("standard", 10.0, x) for x in res])
            s = np.array([log_slope("standard", 10.0, x) for x in res])
        else:   # the fix's view at the start (A of the initial slip); the end state has s = 0
            a = np.array([correction("A2", CARRY_HD, x) for x in res])
            s = np.zeros_like(res)
        if scheme == "exponential":
            if kind == "settle":
                ax.plot(np.log((1 + s) / s) / a, res, "m:", lw=1, label="h = ln((1+s)/s)")
            return
        for k, ls in ((1, "--"), (2, "-")):
            ax.plot(k / a, res, "k" + ls, lw=0.8, label=f"h = {k}")
            if kind == "settle":
                ax.plot(k / ((1 + s) * a), res, "m" + ls, lw=0.8, label=f"h (1+s) = {k}")
    elif kind == "packedbed":
        ax.axhline(drag_law.coupling_limit("relaxation"), color="k", ls="--", lw=0.8,
                   label="the coupling's warning")
    elif scheme != "exponential" and (kind == "bed" or scheme == "frozen"):
        a = wall_factor(0.5) if kind == "bed" else correction("standard", 10.0, COUPLED_RE)
        for k, ls in ((1, "--"), (2, "-")):
            ax.axvline(k / a, color="k", ls=ls, lw=0.8, label=f"h = {k}")


def plot_map(path, rows):
    """The map: one column per scheme, one row per scenario; markers by class."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    panels = _panels(rows)
    fig, axes = plt.subplots(len(panels), len(SCHEMES), figsize=(4.3 * len(SCHEMES),
                             3.2 * len(panels)), squeeze=False, sharex=True)
    for i, (title, sel, ylabel, y, ticks, kind) in enumerate(panels):
        for j, scheme in enumerate(SCHEMES):
            ax = axes[i][j]
            rs = [r for r in rows if sel(r) and r["scheme"] == scheme]
            for cls in CLASSES:
                pts = [(r["held_over_tau_p"], y(r)) for r in rs if r["cls"] == cls]
                if pts:
                    m, c = MARKERS[cls]
                    ax.scatter(*zip(*pts), marker=m, c=c, s=20, label=cls, lw=1.1)
            _theory(ax, kind, scheme)
            if kind == "packedbed":       # the laws share the panel: name each point's
                for r in rs:
                    ax.annotate(r["model"], (r["held_over_tau_p"], y(r)), fontsize=5.5,
                                xytext=(3, 2), textcoords="offset points")
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_xlim(0.015, 200)
            ax.set_ylim(min(ticks) / 1.8, max(ticks) * 1.8)
            ax.set_yticks(ticks)
            ax.set_yticklabels([f"{t:.3g}" for t in ticks], fontsize=7)
            ax.minorticks_off()
            ax.set_title(f"{scheme}: {title}", fontsize=8)
            ax.set_ylabel(ylabel, fontsize=8)
            ax.grid(True, which="major", lw=0.3)
            if i == len(panels) - 1:
                ax.set_xlabel("held interval / tau_p (dt; frozen N dt; coupled dt_f)", fontsize=8)
            ax.legend(fontsize=5.5, loc="lower left", framealpha=0.7)
    fig.suptitle("Stability map of fix nearbed/drag's schemes (nearbed bench stability); "
                 "at each y, side by side: density ratios " +
                 ", ".join(f"{s:g}" for s in sorted({r['density_ratio'] for r in rows})),
                 fontsize=9)
    fig.tight_layout(rect=(0, 0, 1, 0.98))
    fig.savefig(path, dpi=110)
    plt.close(fig)


# ---------------------------------------------------------------------------------------- CLI
def cmd_stability(args):
    out = Path(args.output or (Path.cwd() / "stability_quick" if args.quick else environment.DATA))
    out.mkdir(parents=True, exist_ok=True)
    csv_path, png_path, md_path = (out / f"stability_map.{e}" for e in ("csv", "png", "md"))
    if args.replot:
        rows = read_csv(csv_path)
    else:
        specs = sweep_specs(tuple(args.scenarios), args.quick, args.full)
        print(f"nearbed bench stability: {len(specs)} runs on {args.jobs} workers", flush=True)
        t0 = time.time()
        rows = run_sweep(specs, args.jobs, args.workdir,
                         log=(lambda m: print(m, flush=True)) if args.verbose else (lambda m: None))
        print(f"nearbed bench stability: {len(rows)} runs in {time.time() - t0:.0f} s")
        if args.update and csv_path.exists():
            # the scenarios run replace theirs in the existing map; the others are kept
            rows = [r for r in read_csv(csv_path) if r["scenario"] not in args.scenarios] + rows
        write_csv(csv_path, rows)
    plot_map(png_path, rows)
    text = markdown(rows)
    md_path.write_text(text)
    print(text)
    print(f"  wrote {csv_path}, {png_path}, {md_path}")
    return 0


def add_subcommand(benches):
    """Register `stability` on the subparsers of `nearbed bench`."""
    p = benches.add_parser(
        "stability", help="stability map of the drag schemes and the coupling",
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--quick", action="store_true",
                   help="a few runs of every scenario (smoke test, well under a minute)")
    p.add_argument("--full", action="store_true",
                   help="the denser grid FULL (more held intervals, density ratios, Re_p and "
                        "cells per D: about 4 times the runs; for a quiet machine)")
    p.add_argument("--scenarios", nargs="+", choices=SCENARIOS, default=list(SCENARIOS),
                   help="scenarios to run (default all)")
    p.add_argument("--jobs", type=int, default=2, help="runs at a time (default 2)")
    p.add_argument("--output", type=os.path.abspath, default=None, metavar="DIR",
                   help="where stability_map.csv, .png and .md go (default data/; with --quick "
                        "./stability_quick)")
    p.add_argument("--workdir", type=os.path.abspath, default=None, metavar="DIR",
                   help="keep every run's inputs and outputs under DIR (default: a temporary "
                        "folder, removed)")
    p.add_argument("--update", action="store_true",
                   help="keep the rows of the other scenarios of an existing stability_map.csv "
                        "in the output folder (with --scenarios: re-run some of the map)")
    p.add_argument("--replot", action="store_true",
                   help="no runs: redraw the map and the tables from the CSV in the output folder")
    p.add_argument("--verbose", action="store_true", help="print every run's class as it ends")
    p.set_defaults(func=cmd_stability)
    return p
