"""What the coupling leaves out when the scene does not need it (docs/coupling.md, "Skipping
what a scene does not need"), each against the path that does everything:

- staticParticles cached: particles that no time integration moves are gathered and split into
  cells once and their drag is evaluated on the fluid side; the fluid must receive what the
  exchanged path gives it (to round-off), with both balances closed, on 1 and 2 ranks;
- the inputs the fix's model reads: `standard` gets neither the void fraction nor the bed
  elevation, fewer bytes are sent, and the run is the one with allInputs yes;
- fix keyword buried in the coupling: balances closed and rank count irrelevant.
"""
import os
import re

import numpy as np
import pytest

from nearbedlib import coupled_case as cc

D, RHO_P, NU = 1e-3, 2500.0, 1e-4
BOX = (0.01, 0.005, 0.01)
N_MOBILE = 20


def positions(seed=3, n=24):
    rng = np.random.default_rng(seed)
    lx, ly, lz = BOX
    pts = [tuple(p) for p in rng.uniform((0, 0, 0.002), (lx, ly, 0.008), size=(n, 3))]
    pts += [(0.5 * lx + 1e-4, 0.3 * ly, 0.004), (0.5 * lx - 2e-4, 0.7 * ly, 0.006),
            (1e-4, 0.5 * ly, 0.005), (lx - 3e-4, 1e-4, 0.003), (0.3 * lx, 0.5 * ly, 0.00045)]
    return pts


def case(tmp_path, name, fix_args, coupling, nprocs=1, end=0.02, statics=True, dem_after="",
         write_times=None):
    """Particles 1..20 integrated, the rest static (when statics); a flow along x."""
    pts = positions()
    body = cc.particle_lines(pts, D, RHO_P)
    body += "\ndump d all custom 100 dump.particles id x y z vx vy vz\ndump_modify d sort id"
    body += '\ndump_modify d format "%d %.17g %.17g %.17g %.17g %.17g %.17g"'
    root = cc.make_case(tmp_path / name, box=BOX, cells=(4, 2, 4), nu=NU, end=end,
                        dem_body=body, coupling=coupling, decompose=(nprocs, 1, 1),
                        fix_args=fix_args, u0="uniform (0.02 0 0)", dem_after=dem_after)
    if write_times:
        path = tmp_path / name / "CFD" / "system" / "controlDict"
        text = re.sub(r"writeControl .*;", "writeControl runTime;", path.read_text())
        path.write_text(re.sub(r"writeInterval .*;", f"writeInterval {write_times!r};", text))
    if statics:
        path = tmp_path / name / "DEM" / "in.coupled"
        path.write_text(path.read_text().replace(
            "fix integr all nve/sphere",
            f"group mobile id 1:{N_MOBILE}\nfix integr mobile nve/sphere"))
    out = cc.run(root, np_=nprocs)
    return root, out, len(pts)


def balances(root, n):
    rec = cc.read_record(root)
    impulse, fluid, open_ = cc.momentum_vectors(rec)
    scale = np.abs(impulse).max()
    assert scale > 0
    closure = np.abs(fluid + impulse - open_).max() / scale
    assert closure < 1e-12, closure
    assert rec["volume_error"].max() < 1e-12
    assert np.all(rec["particles"] == n)
    return rec, fluid


A2 = "model A2 bed coupled"


@pytest.mark.parametrize("nprocs", [1, 2])
def test_static_cached_gives_the_fluid_what_the_exchange_gives(tmp_path, nprocs):
    ex, out_ex, n = case(tmp_path, f"ex{nprocs}", A2, {}, nprocs)    # the default
    ca, out_ca, _ = case(tmp_path, f"ca{nprocs}", A2, {"staticParticles": "cached"}, nprocs)
    assert "staticParticles      exchanged" in out_ex.stdout
    assert f"staticParticles      cached: {n - N_MOBILE} kept by the fluid side" in out_ca.stdout
    rec_ex, f_ex = balances(ex, n)
    rec_ca, f_ca = balances(ca, n)
    scale = np.abs(f_ex).max()
    err = np.abs(f_ex - f_ca).max() / scale
    print(f"np {nprocs}: fluid source cached against exchanged {err:.2e}")
    assert err < 1e-10
    u_ex = cc.internal_field(ex, "0.02", "U")
    u_ca = cc.internal_field(ca, "0.02", "U")
    assert np.abs(u_ex - u_ca).max() < 1e-10 * np.abs(u_ex).max()
    a, b = cc.last_frame(ex)[1], cc.last_frame(ca)[1]
    for c in ("x", "z", "vx", "vz"):
        assert np.abs(a[c] - b[c]).max() <= 1e-10 * (np.abs(a[c]).max() + 1e-30), c


def test_standard_exchanges_neither_bed_elevation_nor_void_fraction(tmp_path):
    few, out_few, n = case(tmp_path, "few", "model standard bed coupled", {}, 2, statics=False)
    allin, out_all, _ = case(tmp_path, "all", "model standard bed coupled",
                             {"allInputs": "yes"}, 2, statics=False)
    line = [l for l in out_few.stdout.splitlines() if "to the particles" in l][0]
    assert "nearbed_uf" in line and "nearbed_fpg" in line
    assert "nearbed_zbed" not in line and "nearbed_voidfraction" not in line
    line = [l for l in out_all.stdout.splitlines() if "to the particles" in l][0]
    assert "nearbed_zbed" in line and "nearbed_voidfraction" in line
    rec_few, f_few = balances(few, n)
    rec_all, f_all = balances(allin, n)
    # two doubles fewer per particle sent to another rank and step
    assert rec_few["bytes_max"].sum() < rec_all["bytes_max"].sum()
    assert np.abs(f_few - f_all).max() <= 1e-13 * np.abs(f_all).max()


def test_near_bed_model_and_buried_get_the_bed_elevation(tmp_path):
    _, out, _ = case(tmp_path, "a2", "model standard bed coupled buried 1 1e-3 5", {},
                     statics=False, end=0.002)
    line = [l for l in out.stdout.splitlines() if "to the particles" in l][0]
    assert "nearbed_zbed" in line and "nearbed_voidfraction" not in line
    _, out, _ = case(tmp_path, "df", "model difelice", {}, statics=False, end=0.002)
    line = [l for l in out.stdout.splitlines() if "to the particles" in l][0]
    assert "nearbed_voidfraction" in line and "nearbed_zbed" not in line


def test_buried_and_static_on_one_and_two_ranks(tmp_path):
    """Every switch on: a bed plane above most particles buries them (held over 2 DEM steps:
    dt/tau of the hold 0.14 in this viscous fluid), the static ones cached; balances closed,
    ranks irrelevant."""
    fix = "model standard bed plane 0.008 buried 1 0.1 2"
    count = 'variable h equal f_drag[8]\nfix hp all print 10 "HELDCOUNT ${h}"'
    cached = {"staticParticles": "cached"}
    one, out1, n = case(tmp_path, "one", fix, cached, 1, dem_after=count)
    two, _, _ = case(tmp_path, "two", fix, cached, 2, dem_after=count)
    _, f1 = balances(one, n)
    _, f2 = balances(two, n)
    assert np.abs(f1 - f2).max() <= 1e-10 * np.abs(f1).max()
    for root in (one, two):
        with open(os.path.join(root, "DEM", "log.liggghts")) as f:
            held = [float(l.split()[1]) for l in f if l.startswith("HELDCOUNT")]
        assert held and max(held) > 0, held


def test_cached_with_bed_particles_is_refused(tmp_path):
    pts = positions()
    root = cc.make_case(tmp_path / "bp", box=BOX, cells=(4, 2, 4), nu=NU, end=0.002,
                        dem_body=cc.particle_lines(pts, D, RHO_P),
                        coupling={"staticParticles": "cached"},
                        fix_args="model A2 bed particles 0.0")
    out = cc.run(root, check=False)
    assert out.returncode != 0
    assert "entry 'staticParticles' cached" in out.stdout
    assert "estimates the bed from the particles" in " ".join(out.stdout.split())


def test_adaptive_interval_stays_within_its_limits(tmp_path):
    """couplingInterval adaptive from 1 DEM step: the fluid step grows by maxIncrease at most,
    stays a whole number of DEM steps and below maxDeltaT, keeps the relaxation number of the
    step within maxRelaxation (the numbers of one step choose the next; the particles' drag
    coefficients change little in one step), lands on the end time, and the balances close."""
    coeffs = "{ maxRelaxation 0.5; maxParticleCourant 0.3; maxFluidCourant 0.5; " \
             "maxDeltaT 2e-3; maxIncrease 1.5; }"
    root, out, n = case(tmp_path, "adaptive", A2, {"couplingInterval": "adaptive",
                                                   "adaptiveCoeffs": coeffs}, end=0.03,
                        write_times=0.01)
    assert "adaptive: relaxation <= 0.5" in out.stdout
    # the controlDict's deltaT 1e-3 is the first step; the DEM's is 1e-4
    rec, _ = balances(root, n)
    t = np.concatenate([[0.0], rec["time"]])
    dt = np.diff(t)
    steps = dt / 1e-4
    assert np.all(np.abs(steps - np.round(steps)) < 1e-6), steps
    assert np.all(np.round(steps) >= 1)
    assert dt.max() <= 2e-3 * (1 + 1e-9)
    assert np.all(dt[1:] <= 1.5 * dt[:-1] * (1 + 1e-9) + 1e-4)
    assert np.all(rec["relaxation"][1:] <= 0.5 * 1.05), rec["relaxation"]
    assert np.all(rec["particle_Co"][1:] <= 0.3 * 1.05)
    assert abs(t[-1] - 0.03) < 1e-9
    # writeControl runTime: the steps land on the write times, written there and only there
    written = sorted(float(d) for d in os.listdir(os.path.join(root, "CFD"))
                     if d[0].isdigit() and d != "0")
    assert np.allclose(written, [0.01, 0.02, 0.03], rtol=0, atol=1e-12), written
    # it did adapt: the relaxation number limits the step below maxDeltaT
    assert len(set(np.round(steps[1:]).astype(int))) > 1 or rec["relaxation"].max() > 0.4


def test_adaptive_entries_are_checked(tmp_path):
    pts = positions()[:3]
    root = cc.make_case(tmp_path / "bad", box=BOX, cells=(4, 2, 4), nu=NU, end=0.002,
                        dem_body=cc.particle_lines(pts, D, RHO_P),
                        coupling={"couplingInterval": "fixed",
                                  "adaptiveCoeffs": "{ maxDeltaT 1e-3; }"})
    out = cc.run(root, check=False)
    assert out.returncode != 0
    assert "entry 'adaptiveCoeffs' is for couplingInterval adaptive" in out.stdout
