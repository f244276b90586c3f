"""The coupled bedload case (cases/bedload with its own Allrun and set-up: the saved bed, contacts
with tangential history, A2, staticParticles cached, the drag of buried grains held) resumed
twice goes on as the run that was never stopped: 0.01 s, a resume to 0.02 s and one to 0.03 s
against a straight 0.03 s, on 1 and 2 ranks. The straight run writes its end alone, so the
resumed runs start at times where it wrote nothing (the case that a setup of the DEM changed:
its contact forces evaluated again with the full-step velocities).

Checked: every run writes its end time (fields, DEM restart, VTK particles); the particle dump of
the resumed runs holds every frame once (the frames at a resume's start are not repeated) and
the frames a fluid step after each resume equal the straight run's to the dump's 9 digits, and
the last within the round-off the bed's contacts amplify; the DEM's log holds every run; the fluid fields at 0.03 s agree to 1e-6 of their scales; the coupling record's
segments, read in order, hold every step once."""
import os

import numpy as np
import pytest

from nearbedlib import bedload_runs
from nearbedlib import coupled_case as cc
from nearbedlib.lammps_dump import iter_frames

D = 1e-3
DT_F = 5e-4       # the case's fluid step: 25 DEM steps of 2e-5 s


def prepare(case):
    bedload_runs.fresh_copy(case)
    control = os.path.join(case, "CFD", "system", "controlDict")
    text = open(control).read()
    assert "writePrecision  17;" in text      # the fields read back as written
    # a frame of the particles every fluid step
    props = os.path.join(case, "CFD", "constant", "couplingProperties")
    text = open(props).read()
    open(props, "w").write(text.replace("    shift ", "    dump_dt         0.0005;\n    shift ", 1))
    return case


def run(case, end, np_):
    out = bedload_runs.run_allrun(case, ["-np", np_, "-end", end], timeout=600, check=True)
    cfd = os.path.join(case, "CFD")
    # the end is written, complete: fields, DEM restart, VTK particles
    assert os.path.isfile(os.path.join(cfd, str(end), "U")), out.stdout[-2000:]
    assert os.path.isfile(os.path.join(case, "DEM", "restart", f"{end}.restart"))
    assert not os.path.exists(os.path.join(case, "DEM", "restart", f"{end}.restart.writing"))
    assert os.path.isfile(os.path.join(cfd, "VTK", f"particles_{end}.vtk"))
    return out


def frames(case):
    return [(step, fr) for step, fr in
            iter_frames(os.path.join(case, "DEM", "post", "particles.dump"), sort_by_id=True)]


@pytest.mark.parametrize("np_", [1, 2])
def test_resumed_bedload_matches_straight_run(tmp_path, np_):
    straight = prepare(str(tmp_path / "straight"))
    run(straight, 0.03, np_)
    split = prepare(str(tmp_path / "split"))
    run(split, 0.01, np_)
    run(split, 0.02, np_)
    run(split, 0.03, np_)

    a, b = frames(straight), frames(split)
    steps_a, steps_b = [s for s, _ in a], [s for s, _ in b]
    assert len(set(steps_b)) == len(steps_b), "a frame repeated by a resume"
    assert steps_a == steps_b
    assert len(steps_a) == 61      # 0 to 0.03 s every fluid step
    # Round-off (the neighbour lists rebuilt in another order, a grain wrapped across the
    # periodic faces earlier) is amplified by the contacts of the bed (e-folding in about 50 DEM
    # steps): one fluid step after each resume the dump's 9 digits agree (a position of up to
    # 16 D to 1e-11 m, 1e-8 D); a setup of the DEM at a resume moved the grains by 1e-4 D in
    # that step, 1e-3 D by the end
    vscale = max(np.abs(fr[c]).max() for _, fr in a for c in ("vx", "vy", "vz"))
    box = {"x": 0.016, "y": 0.008}

    def differences(fa, fb):
        dx = 0.0
        for c in ("x", "y", "z"):
            d = fa[c] - fb[c]
            if c in box:        # the same point across a periodic face
                d = (d + box[c] / 2) % box[c] - box[c] / 2
            dx = max(dx, np.abs(d).max())
        dv = max(np.abs(fa[c] - fb[c]).max() for c in ("vx", "vy", "vz"))
        return dx / D, dv / vscale

    for (step, fa), (_, fb) in zip(a, b):
        assert np.array_equal(fa["id"], fb["id"]), step
        dx, dv = differences(fa, fb)
        if step in (525, 1025):        # a fluid step after the resumes at 0.01 and 0.02 s
            print(f"{np_} rank(s), step {step}: {dx:.2e} D, {dv:.2e} of the largest velocity")
            assert dx < 2e-8 and dv < 1e-8, step
    dx, dv = differences(a[-1][1], b[-1][1])
    print(f"{np_} rank(s), at 0.03 s: {dx:.2e} D, {dv:.2e} of the largest velocity")
    assert dx < 1e-6 and dv < 1e-5

    # the fields, written with 17 digits, carry the grains' round-off (on 1 rank below 1e-10
    # of their scales, on 2 ranks 1e-8 of it for U)
    for field in ("U", "p", "voidfraction"):
        fa = cc.internal_field(straight, "0.03", field)
        fb = cc.internal_field(split, "0.03", field)
        scale = np.abs(fa).max()
        print(f"{np_} rank(s), {field} at 0.03 s: {np.abs(fa - fb).max() / scale:.2e} of its scale")
        assert np.abs(fa - fb).max() < 1e-6 * scale, field

    # the DEM's log holds the three runs (a resumed one appends to it), each resume the note of
    # the frames it cut (the last run's end frame, written again)
    log = open(os.path.join(split, "DEM", "log.liggghts")).read().splitlines()
    assert sum(line.startswith("nearbed: D=") for line in log) == 3
    cuts = [line for line in log if line.startswith("Coupling: resumed at step")]
    assert [c.split(":")[1] for c in cuts] == [" resumed at step 500", " resumed at step 1000"]

    # the record's segments (0, 0.01, 0.02) hold each step once, those of the straight run
    base = os.path.join(split, "CFD", "postProcessing", "coupling")
    times = []
    for d in sorted(os.listdir(base), key=float):
        data = np.loadtxt(os.path.join(base, d, "coupling.dat"), comments="#", ndmin=2)
        times += list(data[:, 0])
    assert sorted(os.listdir(base), key=float) == ["0", "0.01", "0.02"]
    np.testing.assert_allclose(times, DT_F * np.arange(1, 61), rtol=0, atol=1e-12)
