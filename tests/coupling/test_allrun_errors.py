"""cases/bedload/Allrun on bad options, a busy case and a failing environment: each stops with
a message that names what was given, what is allowed and what to do, and exit code 1, before
the step it would break; and the settings that used to die in the DEM script (Theta 0, a DEM
step that resolves the Hertz contact by fewer than 10 steps) now run.

- every option is checked as the others are (-theta, -end, -np, -model, -bed), and a Shields
  number whose clear-fluid profile crosses more than kFluidCourantLimit cells per fluid step
  (u_max dt_f/dx, u_max = f h_tau^2/(2 nu), computed here from the case's files) is refused
  with that number, the limit and the options that lower it;
- one run at a time in a case: while a run holds it, a second Allrun, Allclean and DEM/makebed
  are refused, naming the run (its PID, start and command line); when the run is killed with
  kill -9 the kernel releases the lock and a new run starts;
- a case path with a space is refused before OpenFOAM strips it;
- a failing step (blockMesh, postProcess, nearbed channel-init, decomposePar, reconstructPar)
  stops Allrun with the step, its exit code and the end of its log; the tools are replaced by
  scripts that fail, first on PATH;
- a full disk (a small tmpfs) is named after the failing step's own message;
- cases/open_channel and cases/standalone_bedload take the same lock, and open_channel refuses
  arguments it does not know and a path with a space.
"""
import math
import os
import re
import signal
import subprocess
import time
from pathlib import Path

import pytest

from nearbedlib import bedload_runs, environment

USAGE = ("usage: Allrun [-theta T] [-np N] [-end SECONDS] [-model M] [-top 0|1] "
         "[-drive gradient|slope|flowRate] [-bed bed/NAME] [-couple N] [-dt SECONDS] "
         "[-mesh NXxNYxNZ|layers|cubes] [-voidfraction centre|divided] [-shift D] [-filter D] "
         "[-filterheight D] [-experiment NAME] [-D METRES] [-rhop KG/M3] [-rhof KG/M3] "
         "[-nu M2/S] [-Ga GA] [-s S] [-bedheight D] [-depth D] [-height D] [-packing PHI] "
         "[-poly P] [-Reb RE] [-prepare SECONDS] [-lubrication 0|1] [-roughness EPS] "
         "[-lubcutoff C] "
         "[-lubstep implicit|explicit|exponential] [-lubshear 0|1] [-suspension 0|1|whole] [-friction MU] "
         "[-bedlevel PHI] [-selfinduced none|stokeslet] [-interp cell|cellPoint|shares] [-prel R] "
         "[-hold 0|1] [-only bed]")
BEDS = "DEM/ has: bed/small bed/smooth"
# the fluid Courant limit of the coupling (kFluidCourantLimit in liggghts_src/nearbed_exchange.h)
COURANT_LIMIT = 1


def copy(tmp_path, name="bedload"):
    return bedload_runs.fresh_copy(tmp_path / name)


def allrun(case, *args, env=None, script="Allrun", timeout=120):
    return subprocess.run([str(Path(case) / script), *map(str, args)],
                          env=env or bedload_runs.allrun_environment(), capture_output=True,
                          text=True, errors="replace", timeout=timeout)


@pytest.fixture(scope="module")
def case(tmp_path_factory):
    return copy(tmp_path_factory.mktemp("options"))


def option_error(option, value, expected, usage=True):
    return f"Allrun: {option} {value}: expected {expected}" + (f"; {USAGE}" if usage else "") + "\n"


FILTER = ("the filter's standard deviation in grain diameters, 0 or more and below 100 "
          "(0: off; default 2 along x and y, 0 along z)")
ROUGHNESS = "a gap over R_eff above 0 and below the film's cut-off 0.1 (default 1e-3)"
CUTOFF = ("the film's cut-off gap over R_eff above 0 and at most 1, where the squeeze film's law "
          "holds (default 0.1)")
FRICTION = ("the grains' Coulomb friction coefficient from 0 to 2 (default that of "
            "DEM/grains.include)")
BEDLEVEL = ("the solid fraction above 0 and below 1 whose crossing is the drag law's bed surface "
            "(default 0.3)")
PREL = ("the final pressure corrector's relTol from 0 (to the absolute tolerance 1e-9) to below "
        "1 (default 0)")
BAD_OPTIONS = [
    ("-theta", "abc", "a Shields number of 0 or more (default 0.3; 0: no flow)"),
    ("-theta", "-1", "a Shields number of 0 or more (default 0.3; 0: no flow)"),
    ("-end", "0", "the end time of the run in seconds above 0 (default 12)"),
    ("-end", "soon", "the end time of the run in seconds above 0 (default 12)"),
    ("-np", "abc", "a whole number of MPI ranks (1, 2, ...; default 2)"),
    ("-np", "0", "a whole number of MPI ranks (1, 2, ...; default 2)"),
    ("-np", "1.5", "a whole number of MPI ranks (1, 2, ...; default 2)"),
    ("-lubrication", "on", "0 (off) or 1 (the squeeze film of fix nearbed/lubrication, with "
                           "the dry restitution of glass)"),
    ("-lubstep", "backward", "implicit (the film through the implicit step, stable at any "
                             "roughness), explicit (the roughness raised to the DEM step's "
                             "limit) or exponential (the exact step of a lone film, stable at "
                             "any roughness)"),
    ("-suspension", "yes", "0 (off), 1 (the suspension's stress between neighbouring grains: "
                           "fix nearbed/lubrication suspension, its dashpots on their normal "
                           "relative velocity) or whole (on the whole relative velocity: "
                           "dashpots whole)"),
    ("-lubshear", "yes", "0 (the squeeze film alone) or 1 (the shear film beside it: fix "
                         "nearbed/lubrication shear yes)"),
    ("-bedlevel", "1", BEDLEVEL),
    ("-bedlevel", "0", BEDLEVEL),
    ("-roughness", "0", ROUGHNESS),
    ("-roughness", "0.1", ROUGHNESS),
    ("-roughness", "fine", ROUGHNESS),
    ("-lubcutoff", "0", CUTOFF),
    ("-lubcutoff", "1.5", CUTOFF),
    ("-lubcutoff", "wide", CUTOFF),
    ("-friction", "-0.1", FRICTION),
    ("-friction", "2.5", FRICTION),
    ("-friction", "rough", FRICTION),
    ("-selfinduced", "stokes", "none or stokeslet (the grains' own disturbance taken out of the "
                               "velocity they read: docs/coupling.md, \"The particle's own "
                               "disturbance\")"),
    ("-interp", "linear", "cell, cellPoint or shares (how the grains read the fluid: "
                          "docs/coupling.md, \"Interpolation to the particles\")"),
    ("-hold", "yes", "0 (the grains move) or 1 (the grains held where the bed puts them, their "
                     "drag still computed)"),
    ("-prel", "1", PREL),
    ("-prel", "-0.1", PREL),
    ("-prel", "loose", PREL),
    ("-only", "mesh", "bed (make the bed of the settings and stop)"),
    ("-mesh", "cube", "cells along x, y and z as NXxNYxNZ, layers (about 2 D x 2 D x 0.25 D, "
                      "the default) or cubes (about 1 D)"),
    ("-mesh", "16x8", "cells along x, y and z as NXxNYxNZ, layers (about 2 D x 2 D x 0.25 D, "
                      "the default) or cubes (about 1 D)"),
    ("-filter", "-1", FILTER),
    ("-filter", "wide", FILTER),
    ("-filterheight", "100", FILTER),
    ("-model", "stoke", "a drag law of fix nearbed/drag: stokes, schiller, standard, difelice, "
                        "ewy, A1 or A2 (default A2)"),
]


@pytest.mark.parametrize("option,value,expected", BAD_OPTIONS)
def test_bad_option(case, option, value, expected):
    out = allrun(case, option, value)
    assert (out.returncode, out.stdout, out.stderr) == (1, "", option_error(option, value, expected))


def test_stokeslet_needs_the_filter(case):
    """The correction hands over in the bed only through the filter's kernel: without the filter
    (-filter 0) it is refused before anything runs."""
    out = allrun(case, "-selfinduced", "stokeslet", "-filter", "0")
    assert (out.returncode, out.stdout) == (1, "")
    assert out.stderr == (
        "Allrun: -selfinduced stokeslet without -filter: the correction hands over to none in "
        "the bed only through the filter's kernel; without it, it is the cells' estimate for "
        "isolated grains, which rocks the packed bed (docs/coupling.md, \"The particle's own "
        "disturbance\"): give -filter D as well (e.g. -filter 2)\n")


@pytest.mark.parametrize("option,value", [("-roughness", "0.01"), ("-lubcutoff", "0.5"),
                                          ("-lubstep", "explicit")])
def test_film_settings_need_the_film(case, option, value):
    """The film's roughness and step without the film (-lubrication 0, the default): refused
    rather than ignored."""
    out = allrun(case, option, value)
    assert (out.returncode, out.stdout) == (1, "")
    assert out.stderr == (f"Allrun: {option} without -lubrication 1: it sets the squeeze film, "
                          f"which is off; {USAGE}\n")


def test_shear_film_needs_the_film_and_a_stable_step(case):
    """-lubshear 1 without the film, or with the explicit step (the fix refuses it: its shear
    films are too stiff for it), is refused before anything runs."""
    out = allrun(case, "-lubshear", "1")
    assert (out.returncode, out.stdout) == (1, "")
    assert out.stderr == ("Allrun: -lubshear without -lubrication 1: the shear film goes beside "
                          f"the squeeze film, which is off; {USAGE}\n")
    out = allrun(case, "-lubrication", "1", "-lubshear", "1", "-lubstep", "explicit")
    assert (out.returncode, out.stdout) == (1, "")
    assert out.stderr == ("Allrun: -lubshear 1 with -lubstep explicit: the shear film needs the "
                          "implicit or the exponential step (with the spins its films are too "
                          f"stiff for the explicit step at the roughness); {USAGE}\n")


def test_roughness_below_the_cutoff_given(case):
    """The roughness is checked against the cut-off given, not the default's 0.1: 0.2 passes
    that check under -lubcutoff 0.5 and fails under -lubcutoff 0.15."""
    out = allrun(case, "-lubrication", "1", "-lubcutoff", "0.15", "-roughness", "0.2")
    assert (out.returncode, out.stdout) == (1, "")
    assert out.stderr == option_error(
        "-roughness", "0.2", "a gap over R_eff above 0 and below the film's cut-off 0.15 "
                             "(default 1e-3)")


def test_only_bed_stops_once_the_bed_is_there(case):
    """-only bed makes the settings' bed if it is missing and stops: with the committed bed
    it says so, and nothing of a run (mesh, fields, logs) is written."""
    out = allrun(case, "-only", "bed")
    assert out.returncode == 0, out.stderr
    assert out.stdout.splitlines()[-1] == "Allrun: -only bed: DEM/bed/small.data is ready"
    assert not (Path(case) / "CFD" / "constant" / "polyMesh").exists()
    assert not list((Path(case) / "CFD").glob("log.*"))


def test_models_are_those_of_the_fix():
    """The laws Allrun accepts are the fix's (its doc page's `model value =` line)."""
    doc = (environment.REPO / "liggghts_src" / "doc" / "fix_nearbed_drag.txt").read_text()
    line = re.search(r"\{model\} value = (.*)$", doc, re.M).group(1)
    laws = re.findall(r"\{(\w+)\}", line)
    assert ", ".join(laws[:-1]) + " or " + laws[-1] in BAD_OPTIONS[-1][2]


@pytest.mark.parametrize("bed", ["../bed/small", "bed/my bed", "/tmp/bed", "bed/small/"])
def test_bad_bed_name(case, bed):
    out = allrun(case, "-bed", bed)
    assert out.returncode == 1
    assert out.stderr == (f"Allrun: -bed {bed}: expected the name of a saved bed under DEM/ "
                          f"without .data, as bed/NAME (letters, digits, _ . -); {BEDS}\n")


def test_missing_bed(case):
    out = allrun(case, "-bed", "bed/large")
    assert out.returncode == 1
    assert out.stderr == ("Allrun: -bed bed/large: no DEM/bed/large.data and DEM/bed/large.include "
                          "(make them with DEM/makebed -var bed bed/large ...); " + BEDS + "\n")


def case_value(path, name):
    """A number of the case's LIGGGHTS includes (variable NAME style VALUE) or blockMeshDict."""
    text = Path(path).read_text()
    m = re.search(rf"^variable\s+{name}\s+\S+\s+(\S+)", text, re.M) or \
        re.search(rf"^{name}\s+([^;\s]+);", text, re.M)
    return float(m.group(1))


def courant(case, theta, couple=25, dt=2e-5, nx=8):
    # nx 8: the default layers' cells of 2 D along the flow on the committed bed
    """u_max dt_f/dx of the open channel's clear-fluid profile at Theta, and u_max and dx."""
    grains, mesh = case / "DEM" / "grains.include", case / "CFD" / "system" / "blockMeshDict"
    D, rhop, rhof, g, nu = (case_value(grains, n) for n in ("D", "rhop", "rhof", "g", "nu"))
    htau = case_value(mesh, "H") - case_value(case / "DEM" / "bed" / "small.include", "bed_zsurf")
    f = theta * (rhop / rhof - 1) * g * D / htau
    umax = f * htau ** 2 / (2 * nu)
    dx = case_value(mesh, "Lx") / nx
    return umax * couple * dt / dx, umax, dx


def courant_error(theta, co, umax, dx, lower, couple=25, dt="2e-5", dtf="0.0005"):
    return (f"Allrun: -theta {theta}: the clear-fluid profile's top speed {umax:.3g} m/s gives "
            f"a fluid Courant number u_max dt_f/dx = {co:.3g} on cells of {dx:.3g} m along the "
            f"flow and a fluid step of {dtf} s (-couple {couple} x -dt {dt}), above the "
            f"coupling's limit {COURANT_LIMIT}: the flow cannot be resolved; lower the fluid step "
            f"({lower}) or lengthen the cells along the flow (-mesh), or aim at a lower Shields "
            f"number\n")


def test_courant_limit_from_the_coupling():
    from nearbedlib import drag_law
    assert drag_law.coupling_limit("fluid_courant") == float(COURANT_LIMIT)


@pytest.mark.parametrize("theta", [50, 6])
def test_unresolved_flow_is_refused(case, theta):
    """Theta 50 (Courant 9 on the defaults' cells of 2 D along the flow, 18 on the cubes of 1 D,
    once a sigFpe) and Theta 6, just above the limit:
    the suggested -couple is the largest that keeps the number at the limit."""
    co, umax, dx = courant(case, theta)
    assert co > COURANT_LIMIT
    out = allrun(case, "-theta", theta)
    assert out.returncode == 1
    couple = int(25 * COURANT_LIMIT / co)
    assert courant(case, theta, couple=couple)[0] <= COURANT_LIMIT < courant(case, theta, couple + 1)[0]
    assert out.stderr == courant_error(theta, co, umax, dx, f"e.g. -couple {couple}")


def test_unresolved_flow_needs_a_smaller_dem_step(case):
    """Theta 500 on cells of 4 mm: even one DEM step of 2e-5 s per fluid step is too long; the
    DEM step suggested gives a Courant number below the limit."""
    co, umax, dx = courant(case, 500, nx=4)
    out = allrun(case, "-theta", 500, "-mesh", "4x4x17")
    assert out.returncode == 1
    dt = float(re.search(r"e\.g\. -couple 1 -dt (\S+)\)", out.stderr).group(1))
    assert courant(case, 500, couple=1, dt=dt, nx=4)[0] <= COURANT_LIMIT
    assert out.stderr == courant_error(500, co, umax, dx, f"e.g. -couple 1 -dt {dt:.2g}")


def test_path_with_a_space(tmp_path):
    case = copy(tmp_path / "my runs")
    out = allrun(case)
    assert out.returncode == 1
    assert out.stderr == (f"Allrun: the case's path '{case}' has a space or quote, which OpenFOAM "
                          f"cannot take: copy the case to a path without them (cp -r '{case}' "
                          f"/path/without/spaces) and run it there\n")
    assert not (case / "Allrun.lock").exists() and not (case / "CFD" / "0").exists()


def wait_for(condition, what, timeout=60):
    end = time.time() + timeout
    while not condition():
        assert time.time() < end, what
        time.sleep(0.05)


def held_by(case):
    text = (case / "Allrun.lock").read_text() if (case / "Allrun.lock").exists() else ""
    return text.rstrip("\n")


def test_one_run_at_a_time(tmp_path):
    """A run in the background holds the case; a second Allrun, Allclean and DEM/makebed are
    refused and name it. Killed with kill -9, the Allrun shell leaves nearbedFoam running, which
    still holds the case; once that is killed too, the case is free: Theta 0 (a bed at rest)
    runs to its end and writes the transport summary."""
    case = copy(tmp_path)
    holder = subprocess.Popen([str(case / "Allrun"), "-theta", "0", "-np", "1", "-end", "5"],
                              env=bedload_runs.allrun_environment(), stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        line = re.compile(rf"PID {holder.pid}, started \d{{4}}-\d\d-\d\d \d\d:\d\d:\d\d: "
                          rf"{re.escape(str(case))}/Allrun -theta 0 -np 1 -end 5$")
        wait_for(lambda: line.match(held_by(case)), "the run did not take the case")
        running = held_by(case)
        out = allrun(case, "-theta", "0.4")
        assert out.returncode == 1
        assert out.stderr == (f"Allrun: the case {case} is in use by another run ({running}): two "
                              f"runs in one case overwrite each other's mesh, fields and logs; "
                              f"wait for it to end, stop it (kill {holder.pid}), or run a copy of "
                              f"the case\n")
        out = allrun(case, script="Allclean")
        assert out.returncode == 1
        assert out.stderr == (f"Allclean: {case} is in use by a run: {running}; cleaning would "
                              f"delete its mesh and fields: wait for it to end or stop it "
                              f"(kill {holder.pid})\n")
        out = allrun(case, "--force", script="DEM/makebed")
        assert out.returncode == 1
        assert out.stderr == (f"makebed: the case {case} is in use by a run: {running}; making a "
                              f"bed now would overwrite what it reads and writes: wait for it to "
                              f"end or stop it (kill {holder.pid})\n")
        assert (case / "DEM" / "bed" / "small.data").exists()

        log = case / "CFD" / "log.nearbedFoam"
        wait_for(lambda: log.exists() and "Time = " in log.read_text(), "nearbedFoam did not start")
        os.kill(holder.pid, signal.SIGKILL)
        holder.wait()
        out = allrun(case)
        assert out.returncode == 1
        assert out.stderr == (f"Allrun: the case {case} is in use by another run ({running}): two "
                              f"runs in one case overwrite each other's mesh, fields and logs; "
                              f"wait for it to end, stop the programs it started, which still "
                              f"hold the case after it ended (fuser -k {case}/Allrun.lock), or "
                              f"run a copy of the case\n")
    finally:
        try:
            os.killpg(holder.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        holder.wait()
    # the kernel released the lock with the last process that held it
    wait_for(lambda: allrun(case, script="Allclean").returncode == 0, "the case stays locked", 10)
    assert not (case / "Allrun.lock").exists()
    out = allrun(case, "-theta", "0", "-np", "1", "-end", "0.01")
    assert out.returncode == 0, out.stdout[-2000:] + out.stderr
    assert "Shields number   Theta = 0.0000 (force balance)" in out.stdout
    dem_log = (case / "DEM" / "log.liggghts").read_text()
    assert re.search(r"^bedload: flow at Theta=0: f=0 m/s\^2 .* St=0 .*e_wet/e_dry = "
                     r"exp\(-35/St\) = 0\)$", dem_log, re.M)


def test_coarse_hertz_step_warns_and_runs(tmp_path):
    """-dt 3e-5 resolves the Hertz contact by 9.6 steps: the DEM script warns and runs on."""
    case = copy(tmp_path)
    out = allrun(case, "-dt", "3e-5", "-np", "1", "-end", "0.02")
    assert out.returncode == 0, out.stdout[-2000:] + out.stderr
    log = (case / "DEM" / "log.liggghts").read_text()
    warning = re.search(r"^bedload: WARNING: dt=3e-05 s resolves the Hertz contact time (\S+) s "
                        r"by (\S+) steps only \(at least 10; the default of Allrun, 2e-5 s, gives "
                        r"14, the bed was made with 25\)$", log, re.M)
    assert warning and float(warning.group(2)) == pytest.approx(float(warning.group(1)) / 3e-5)
    assert float(warning.group(2)) < 10


def nested_prints(text):
    """The texts of prints nested in an if ('"print 'TEXT'"'), continuation lines joined."""
    text = re.sub(r"&\s*\n", " ", text)
    return re.findall(r"\"print '(.*?)'\"(?=\s|$)", text, re.M)


def test_nested_prints_hold_no_quote():
    """LIGGGHTS parses a print nested in an if twice: an apostrophe in its single-quoted text
    ends the quote ("Input line quote not followed by whitespace")."""
    scripts = [p for p in environment.CASES.glob("*/DEM/*")
               if p.is_file() and not p.name.endswith((".data", ".dump"))]
    texts = [t for p in scripts for t in nested_prints(p.read_text())]
    assert len(texts) >= 3                    # the Hertz warning and makebed.in's two stops
    assert [t for t in texts if "'" in t or '"' in t] == []
    assert nested_prints("""if "1" then &\n   "print 'a b'" "quit 1"\n""") == ["a b"]


@pytest.fixture
def failing_tools(tmp_path):
    """A folder for tools that print a line and fail, first on PATH."""
    folder = tmp_path / "tools"
    folder.mkdir()
    env = bedload_runs.allrun_environment()
    env["PATH"] = f"{folder}{os.pathsep}{env['PATH']}"

    def make(name, code=3, line=None):
        tool = folder / name
        tool.write_text(f"#!/bin/sh\necho '{line or name + ': cannot go on'}'\nexit {code}\n")
        tool.chmod(0o755)
        return env
    return make


@pytest.mark.parametrize("tool,args", [("blockMesh", ()), ("postProcess", ()),
                                       ("decomposePar", ("-np", "2"))])
def test_failing_step(tmp_path, failing_tools, tool, args):
    case = copy(tmp_path)
    out = allrun(case, "-end", "0.01", *args, env=failing_tools(tool))
    log = "log.writeCellCentres" if tool == "postProcess" else f"log.{tool}"
    assert out.returncode == 1
    assert out.stderr == (f"Allrun: {tool}{' -func writeCellCentres -time 0' if tool == 'postProcess' else ''}"
                          f" failed (exit 3) in {case}/CFD; the end of CFD/{log}:\n"
                          f"{tool}: cannot go on\n")


def test_failing_channel_init(tmp_path, failing_tools):
    """postProcess that writes no cell centres: channel-init fails and says so in its log."""
    case = copy(tmp_path)
    out = allrun(case, "-end", "0.01", env=failing_tools("postProcess", code=0, line="nothing"))
    assert out.returncode == 1
    head = (f"Allrun: nearbed channel-init . --f (\\S+) --zbed (\\S+) --top 0.017 failed \\(exit 1\\) "
            f"in {re.escape(str(case))}/CFD; the end of CFD/log.channelInit:\n")
    assert re.match(head, out.stderr), out.stderr
    assert out.stderr.splitlines()[1:] == (case / "CFD" / "log.channelInit").read_text().splitlines()
    assert out.stderr.splitlines()[1].startswith("nearbed channel-init: ")


def test_failing_reconstruction(tmp_path, failing_tools):
    case = copy(tmp_path)
    out = allrun(case, "-np", "2", "-end", "0.01", env=failing_tools("reconstructPar"))
    assert out.returncode == 1
    assert out.stderr == (f"Allrun: reconstructPar -newTimes failed (exit 3) in {case}/CFD; the end "
                          f"of CFD/log.reconstructPar:\nreconstructPar: cannot go on\n")


def test_full_disk(tmp_path):
    """On a file system of 1.2 MB the copy (0.7 MB) leaves too little for the run's files:
    whichever step fails, Allrun ends with the disk's state and the command to resume."""
    disk = tmp_path / "disk"
    disk.mkdir()
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=1200k", "tmpfs", str(disk)],
                      capture_output=True).returncode != 0:
        pytest.skip("cannot mount a tmpfs here (needs root)")
    try:
        case = copy(disk)
        out = allrun(case, "-np", "1", "-end", "0.01")
        assert out.returncode == 1
        last = out.stderr.splitlines()[-1]
        m = re.fullmatch(rf"Allrun: the disk holding {re.escape(str(case))} is full \((\d+) kB "
                         rf"free\): free space and resume with {re.escape(str(case))}/Allrun -np 1 "
                         rf"-end 0\.01", last)
        assert m, out.stderr[-2000:]
        assert int(m.group(1)) < 100
    finally:
        for _ in range(50):                   # the run's last processes may still be exiting
            if subprocess.run(["umount", str(disk)], capture_output=True).returncode == 0:
                break
            time.sleep(0.2)
        else:
            subprocess.run(["umount", "-l", str(disk)])


# The other cases' scripts that run in place: the same lock (held here by a process that takes
# it as Allrun does), the arguments, the path.
HOLD = """import fcntl, os, sys, time
f = open(sys.argv[1], "a")
fcntl.flock(f, fcntl.LOCK_EX)
f.truncate(0)
f.write(f"PID {os.getpid()}, started 2026-05-04 10:00:00: ./Allrun\\n")
f.flush()
print("held", flush=True)
time.sleep(600)
"""


def other_case(tmp_path, name):
    case = tmp_path / name
    subprocess.run(["cp", "-r", str(environment.CASES / name), str(case)], check=True)
    subprocess.run([str(case / "Allclean")], check=True)
    return case


@pytest.mark.parametrize("name,results", [("open_channel", "mesh, fields and logs"),
                                          ("standalone_bedload", "dump and logs")])
def test_other_cases_one_run_at_a_time(tmp_path, name, results):
    case = other_case(tmp_path, name)
    holder = subprocess.Popen(["/usr/bin/python3", "-c", HOLD, str(case / "Allrun.lock")],
                              stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline() == "held\n"
        running = f"PID {holder.pid}, started 2026-05-04 10:00:00: ./Allrun"
        out = allrun(case)
        assert out.returncode == 1
        assert out.stderr == (f"Allrun: the case {case} is in use by another run ({running}): two "
                              f"runs in one case overwrite each other's {results}; wait for it "
                              f"to end, stop it (kill {holder.pid}), or run a copy of the case\n")
        out = allrun(case, script="Allclean")
        cleaned = "mesh and fields" if name == "open_channel" else "dump and logs"
        assert out.returncode == 1
        assert out.stderr == (f"Allclean: {case} is in use by a run: {running}; cleaning would "
                              f"delete its {cleaned}: wait for it to end or stop it "
                              f"(kill {holder.pid})\n")
    finally:
        holder.kill()                         # kill -9: the kernel releases the lock
        holder.wait()
    out = allrun(case, script="Allclean")
    assert out.returncode == 0, out.stderr
    assert not (case / "Allrun.lock").exists()


def test_open_channel_arguments_and_path(tmp_path):
    case = other_case(tmp_path, "open_channel")
    for args in (["-np", "2"], ["-parallel", "4"]):
        out = allrun(case, *args)
        assert out.returncode == 1
        assert out.stderr == f"Allrun: unknown arguments '{' '.join(args)}'; usage: Allrun [-parallel]\n"
    (tmp_path / "my runs").mkdir()
    spaced = other_case(tmp_path / "my runs", "open_channel")
    out = allrun(spaced)
    assert out.returncode == 1
    assert out.stderr == (f"Allrun: the case's path '{spaced}' has a space or quote, which OpenFOAM "
                          f"cannot take: copy the case to a path without them (cp -r '{spaced}' "
                          f"/path/without/spaces) and run it there\n")


def test_a_loose_final_corrector_on_several_ranks_warns(case):
    """-prel above 0 on 2 ranks: a warning (the A9 preset's flux measured 10 % lower on 2 ranks
    than on one with it, docs/validation.md), before anything runs; here the run then stops at a
    bad option, which shows that the warning comes first. Converged (the default) or on one
    rank: none."""
    out = allrun(case, "-np", "2", "-prel", "0.01", "-friction", "5")
    assert out.returncode == 1
    assert out.stderr.startswith("Allrun: warning: -prel 0.01 on 2 ranks: the final pressure "
                                 "corrector stops at an iterate that depends on the decomposition")
    assert "-friction 5" in out.stderr
    for args in (["-np", "1", "-prel", "0.01"], ["-np", "2"], ["-np", "2", "-prel", "0.0"],
                 ["-experiment", "aussillous2013-A9", "-np", "2"]):
        out = allrun(case, *args, "-friction", "5")
        assert out.returncode == 1 and "warning" not in out.stderr, args
