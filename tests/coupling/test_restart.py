"""A coupled run resumed from its written state (fluid time directories, the DEM restart written
with them, the coupling's carry field) goes on as the uninterrupted run: particles and fluid agree
to round-off (1e-10 of their scales after 10 more steps); also with static particles kept by the
fluid side and the drag of buried particles held, and with the grains reading through the shares
their volume went to (interpolation shares: the first read after the resume takes the shares of
the deposit the resumed run makes first, as the uninterrupted run takes those of its last)."""
import os
import re

import numpy as np
import pytest

from nearbedlib import coupled_case as cc
from test_conservation import BOX, D, NU, RHO_P


def apart(n=20, seed=5):
    """Random centres at least 1.2 D apart (the contacts must start unloaded), some near the
    floor so that they land on it during the run."""
    rng = np.random.default_rng(seed)
    pts = []
    while len(pts) < n:
        p = rng.uniform((0, 0, 0.00052), (BOX[0], BOX[1], 0.003))
        if all(np.linalg.norm(p - q) > 1.2 * D for q in pts):
            pts.append(p)
    return [tuple(p) for p in pts]


# the skips: particles 15-20 static (kept by the fluid side), the buried ones' drag held
SKIPS = "model standard bed plane 0.003 buried 1 0.1 2"


def make(tmp_path, name, end, variant="plain"):
    skips = variant == "skips"
    coupling = {"staticParticles": "cached"} if skips else {}
    if variant == "shares":
        coupling["interpolation"] = "shares"
    body = cc.particle_lines(apart(), D, RHO_P)
    after = ("dump d all custom 1 dump.particles id x y z vx vy vz omegax omegay omegaz\n"
             "dump_modify d sort id\n"
             'dump_modify d format "%d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g"\n')
    root = cc.make_case(tmp_path / name, box=BOX, cells=(4, 2, 4), nu=NU, end=end,
                        write_interval=0.01, dem_body=body, dem_after=after, restartable=True,
                        contacts={"restitution": 0.1}, dem_dt=1e-5, decompose=(2, 1, 1),
                        coupling=coupling, **({"fix_args": SKIPS} if skips else {}))
    if skips:
        path = os.path.join(root, "DEM", "in.coupled")
        text = open(path).read().replace("fix integr all nve/sphere",
                                         "group mobile id 1:14\nfix integr mobile nve/sphere")
        open(path, "w").write(text)
    return root


@pytest.mark.parametrize("variant", ["plain", "skips", "shares"])
def test_resumed_run_matches_uninterrupted(tmp_path, variant):
    whole = make(tmp_path, "whole", 0.02, variant)
    out = cc.run(whole, np_=2)
    if variant == "skips":
        assert "staticParticles      cached: 6 kept by the fluid side" in out.stdout
    split = make(tmp_path, "split", 0.01, variant)
    cc.run(split, np_=2)
    control = os.path.join(split, "CFD", "system", "controlDict")
    text = open(control).read()
    open(control, "w").write(re.sub(r"^endTime .*$", "endTime 0.02;", text, flags=re.M))
    out = cc.run(split, np_=2)
    assert "nearbed_resume" in open(os.path.join(split, "DEM", "log.liggghts")).read()
    assert "Time = 0.011" in out.stdout and "Time = 0.001\n" not in out.stdout

    _, a = cc.last_frame(whole)
    _, b = cc.last_frame(split)
    for c in ("x", "y", "z"):
        assert np.abs(a[c] - b[c]).max() < 1e-10 * D, c
    vscale = np.abs(a["vz"]).max()
    for c in ("vx", "vy", "vz"):
        assert np.abs(a[c] - b[c]).max() < 1e-10 * vscale, c
    for field in ("U", "voidfraction", "p"):
        fa = cc.internal_field(whole, "0.02", field)
        fb = cc.internal_field(split, "0.02", field)
        scale = np.abs(fa).max()
        print(f"{field}: max difference {np.abs(fa - fb).max() / scale:.2e} of its scale")
        assert np.abs(fa - fb).max() < 1e-10 * scale, field
