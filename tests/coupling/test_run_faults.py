"""Faults of a coupled run of cases/bedload (a copy, with its Allrun) and what a user sees: a kill
and a resume lose and repeat nothing; a write cut short is not taken for a complete one; a
damaged DEM restart, an error in the DEM script, a DEM log or folder that cannot be written and
a solver without WM_PROJECT_DIR stop with a message that names the file, the command or the
variable, and what to do."""
import os
import re
import signal
import subprocess
import time

import numpy as np
import pytest

from nearbedlib import bedload_runs
from nearbedlib import environment
from nearbedlib.lammps_dump import TruncatedDump, iter_frames

DT_F = 5e-4       # the case's fluid step: 25 DEM steps of 2e-5 s


def copy(tmp_path, name="bedload"):
    return bedload_runs.fresh_copy(str(tmp_path / name))


def allrun(case, *args, check=True):
    return bedload_runs.run_allrun(case, ["-np", 1] + list(args), timeout=600, check=check)


def dump_steps(case):
    return [step for step, _ in iter_frames(os.path.join(case, "DEM", "post", "particles.dump"))]


def written_dump_steps(case):
    """The steps of the frames written whole so far, of a run that may be writing (or was killed
    while writing) the next one."""
    steps = []
    try:
        for step, _ in iter_frames(os.path.join(case, "DEM", "post", "particles.dump")):
            steps.append(step)
    except TruncatedDump:
        pass
    return steps


def record_times(case):
    base = os.path.join(case, "CFD", "postProcessing", "coupling")
    times = []
    for d in sorted(os.listdir(base), key=float):
        data = np.loadtxt(os.path.join(base, d, "coupling.dat"), comments="#", ndmin=2)
        times += list(data[:, 0])
    return np.array(times)


def test_kill_and_resume_lose_and_repeat_nothing(tmp_path):
    case = copy(tmp_path)
    allrun(case, "-end", 0.02)
    # a run killed (SIGKILL, the whole process group) well after its last write at 0.02 s
    proc = subprocess.Popen([os.path.join(case, "Allrun"), "-np", "1", "-end", "1"],
                            env=bedload_runs.allrun_environment(), stdout=subprocess.DEVNULL,
                            stderr=subprocess.STDOUT, start_new_session=True)
    deadline = time.time() + 300
    while time.time() < deadline and (written_dump_steps(case) or [0])[-1] < 2500:
        time.sleep(1)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    assert written_dump_steps(case)[-1] >= 2500, "the run did not get past 0.05 s"
    # and, whenever the kill fell, a frame cut off inside its atoms, as a kill while writing leaves
    with open(os.path.join(case, "DEM", "post", "particles.dump"), "a") as f:
        f.write("ITEM: TIMESTEP\n99000\nITEM: NUMBER OF ATOMS\n963\nITEM: BOX BOUNDS pp pp ff\n"
                "0 1\n0 1\n0 1\nITEM: ATOMS id type x y z\n1 1 0.5 0.5")
    allrun(case, "-end", 0.03)

    steps = dump_steps(case)
    assert steps == list(range(0, 1501, 500)), steps[:8]     # every 0.01 s once, 0 to 0.03 s
    times = record_times(case)
    np.testing.assert_allclose(times, DT_F * np.arange(1, 61), rtol=0, atol=1e-12)


def test_interrupted_write_is_not_resumed_from(tmp_path):
    case = copy(tmp_path)
    allrun(case, "-end", 0.01)
    restart = os.path.join(case, "DEM", "restart", "0.01.restart")
    os.rename(restart, restart + ".writing")      # as a kill between the fields and the restart
    out = allrun(case, "-end", 0.02)
    assert ("Allrun: the write of t = 0.01 was interrupted (no DEM/restart/0.01.restart): "
            "removing CFD/0.01 (and processor*/0.01); the run resumes from the write before it"
            in out.stdout)
    assert os.path.isfile(os.path.join(case, "DEM", "restart", "0.02.restart"))
    assert dump_steps(case)[0] == 0 and len(dump_steps(case)) == 3      # a fresh start

    # the solver itself, started on such a time, says what happened and what to do
    os.rename(os.path.join(case, "DEM", "restart", "0.02.restart"),
              os.path.join(case, "DEM", "restart", "0.02.restart.writing"))
    env = bedload_runs.allrun_environment()
    out = subprocess.run(["nearbedFoam"], cwd=os.path.join(case, "CFD"), env=env, stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, universal_newlines=True)
    assert out.returncode != 0
    assert ("but there is no DEM restart " + os.path.join(case, "DEM", "restart", "0.02.restart")
            + " written with it: the write of that time was interrupted (the run was killed or "
            "the disk is full). Remove the time directory 0.02 (and processor*/0.02) to resume "
            "from the write before it, or start afresh") in " ".join(out.stdout.split())


def test_truncated_restart_names_the_file(tmp_path):
    case = copy(tmp_path)
    allrun(case, "-end", 0.01)
    restart = os.path.join(case, "DEM", "restart", "0.01.restart")
    with open(restart, "r+b") as f:
        f.truncate(os.path.getsize(restart) // 2)
    out = allrun(case, "-end", 0.02, check=False)
    assert out.returncode != 0
    assert "ERROR: Did not assign all atoms correctly" in out.stdout
    assert f"Last command: read_restart {restart}" in out.stdout


def test_dem_script_error_shows_the_command_and_the_log(tmp_path):
    case = copy(tmp_path)
    script = os.path.join(case, "DEM", "in.bedload")
    with open(script, "a") as f:
        f.write("fix extra all nonexistent/style 1\n")
    out = allrun(case, "-end", 0.01, check=False)
    assert out.returncode != 0
    assert "ERROR: Invalid fix style" in out.stdout
    assert "Last command: fix extra all nonexistent/style 1" in out.stdout
    dem = os.path.join(case, "DEM")
    assert f"Starting LIGGGHTS: {dem}/in.bedload (its log: {dem}/log.liggghts)" in out.stdout


def test_dem_log_in_a_missing_folder(tmp_path):
    case = copy(tmp_path)
    props = os.path.join(case, "CFD", "constant", "couplingProperties")
    text = open(props).read()
    open(props, "w").write(text.replace("demLog          log.liggghts;",
                                        'demLog          "logs/log.liggghts";'))
    out = allrun(case, "-end", 0.01, check=False)
    assert out.returncode != 0
    dem = os.path.join(case, "DEM")
    assert (f"the folder {dem}/logs of the DEM's log (entry 'demLog' logs/log.liggghts) cannot "
            "be written: No such file or directory. Make it writable, or copy the case to a "
            "folder of your own") in " ".join(out.stdout.split())


def test_read_only_dem_folder(tmp_path):
    case = copy(tmp_path)
    dem = os.path.join(case, "DEM")
    # root writes through file modes: a read-only mount of the folder is what a user meets
    saved = str(tmp_path / "dem_saved")
    os.rename(dem, saved)
    os.mkdir(dem)
    if subprocess.run(["mount", "--bind", saved, dem]).returncode != 0:
        pytest.skip("cannot bind-mount here")
    try:
        if subprocess.run(["mount", "-o", "remount,bind,ro", dem]).returncode != 0:
            pytest.skip("cannot remount read-only here")
        out = allrun(case, "-end", 0.01, check=False)
    finally:
        subprocess.run(["umount", dem])
    assert out.returncode != 0
    assert (f"the folder {dem} of the DEM's log (entry 'demLog' log.liggghts) cannot be "
            "written: Read-only file system. Make it writable, or copy the case to a folder of "
            "your own") in " ".join(out.stdout.split())


def test_solver_without_wm_project_dir(tmp_path):
    """OpenFOAM reads its etc/ files while its libraries load: bin/nearbedFoam sets
    WM_PROJECT_DIR to the installation of the build when it is unset, and refuses one without
    etc/controlDict."""
    solver = str(environment.build_dir() / "bin" / "nearbedFoam")
    env = environment.run_environment(openfoam=True)
    env.pop("WM_PROJECT_DIR", None)
    out = subprocess.run([solver, "-help"], env=env, stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, universal_newlines=True)
    assert out.returncode == 0 and "Usage: nearbedFoam" in out.stdout, out.stdout[-2000:]
    env["WM_PROJECT_DIR"] = str(tmp_path)
    out = subprocess.run([solver, "-help"], env=env, stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, universal_newlines=True)
    assert out.returncode == 1
    assert out.stdout.strip() == (
        f"nearbedFoam: WM_PROJECT_DIR={tmp_path} has no etc/controlDict: OpenFOAM v1912 finds its "
        "etc/ files there; set WM_PROJECT_DIR to the OpenFOAM installation (Debian's package: "
        "/usr/share/openfoam; bash scripts/install_deps.sh installs it)")


def test_resume_from_an_earlier_write_keeps_each_step_once(tmp_path):
    """A run resumed from a write before its last (the later ones removed) at a fixed flow rate
    (-top 1: the drive's gradient log gradP.dat): the segments of the coupling record and of the
    drive's log, read in order, hold every step once, up to the new end; a run's end written
    alone holds the drive's state."""
    case = copy(tmp_path)
    allrun(case, "-top", 1, "-end", 0.01)
    allrun(case, "-top", 1, "-end", 0.02)
    # 0.02 s is the end alone of that run (its write interval counts from 0.01): the drive's
    # gradient is written with the end, the one gradP.dat logs at that step
    state = open(os.path.join(case, "CFD", "0.02", "uniform", "channelDriveProperties")).read()
    gradp = float(re.search(r"^gradP\s+(\S+);", state, flags=re.M).group(1))
    logged = np.loadtxt(os.path.join(case, "CFD", "postProcessing", "channelDrive", "0.01",
                                     "gradP.dat"), comments="#", ndmin=2)
    assert abs(logged[-1, 0] - 0.02) < 1e-12 and gradp == logged[-1, 1]
    for path in (os.path.join(case, "CFD", "0.02"), os.path.join(case, "DEM", "restart", "0.02.restart")):
        subprocess.run(["rm", "-rf", path], check=True)
    allrun(case, "-top", 1, "-end", 0.03)
    np.testing.assert_allclose(record_times(case), DT_F * np.arange(1, 61), rtol=0, atol=1e-12)
    base = os.path.join(case, "CFD", "postProcessing", "channelDrive")
    assert sorted(os.listdir(base), key=float) == ["0", "0.01"]
    times = []
    for d in sorted(os.listdir(base), key=float):
        times += list(np.loadtxt(os.path.join(base, d, "gradP.dat"), comments="#", ndmin=2)[:, 0])
    np.testing.assert_allclose(times, DT_F * np.arange(1, 61), rtol=0, atol=1e-9)


def test_bed_of_another_density_is_refused(tmp_path):
    """A grain density changed in DEM/grains.include (rhop) with the saved bed made at another
    one: Allrun refuses the bed, naming both, before anything runs."""
    case = copy(tmp_path)
    grains = os.path.join(case, "DEM", "grains.include")
    text = open(grains).read()
    open(grains, "w").write(text.replace("variable rhop        index 2500", "variable rhop        index 2600"))
    out = allrun(case, "-end", 0.01, check=False)
    assert out.returncode != 0
    assert ("Allrun: 963 grains of DEM/bed/small.data have a density other than rho_p = 2600 "
            "kg/m^3 of DEM/grains.include (e.g. 2500): make the bed again with these settings "
            "(DEM/makebed --force) or set rhop back" in out.stdout), out.stdout[-2000:]
