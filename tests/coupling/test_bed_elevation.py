"""The bed elevation from the fluid side (bedElevation voidFractionCrossing, from the void
fraction of the cells) against fix nearbed/drag's `bed particles` (from the grains) on the same
bed, the saved bed of cases/bedload: both find where the solid fraction of 2 D wide columns
falls through 0.3 (nearbed_bed_surface.h). Probe grains 7 D above the bed read both at 32
points: their h/D with `bed particles`, their nearbed_zbed in the coupled run. The fluid side
resolves the profile on layers of cells, the grains' side on slabs of D/10. On the cubes of 1 D
without the particle filter (the columns of the two the same) they agree within a fifth of a
diameter, and on the mean surface within D/20. On the case's defaults (the filter of 2 D across
the flow on layers of 0.25 D) the fluid side's columns are the filter's, wider than the grains'
2 D: the points differ by more, the mean surface, which a filter that conserves each layer's
solid volume leaves where it was, within D/20 still."""
import os
import re
import shutil
import subprocess

import numpy as np
import pytest

from nearbedlib import environment
from nearbedlib.lammps_dump import read_dump

CASE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "cases", "bedload")
D = 1e-3


def probes():
    xs = (np.arange(8) + 0.37) * 2e-3
    ys = (np.arange(4) + 0.61) * 2e-3
    return [(x, y, 0.0145) for y in ys for x in xs]


def add_probes_and_dump(script, dump_columns, name):
    text = open(script).read()
    lines = "".join(f"create_atoms 1 single {x!r} {y!r} {z!r} units box\n" for x, y, z in probes())
    lines += f"group probes id > 963\nset group probes diameter {D!r} density 2500\n"
    text = text.replace("include         ${bed}.include\n", "include         ${bed}.include\n" + lines)
    fmt = " ".join(["%d"] + ["%.12g"] * (len(dump_columns) - 1))
    dump = (f"dump zb probes custom 1 post/{name} {' '.join(dump_columns)}\n"
            f'dump_modify zb sort id format "{fmt}"\n')
    text = text.replace('if "${coupled} == 0" then "run', dump + 'if "${coupled} == 0" then "run')
    open(script, "w").write(text)


@pytest.mark.parametrize("cells", [["-mesh", "cubes", "-filter", "0"], []],
                         ids=["cubes unfiltered", "defaults"])
def test_fluid_side_bed_elevation_matches_bed_particles(tmp_path, cells):
    case = tmp_path / "bedload"
    shutil.copytree(CASE, case, ignore=shutil.ignore_patterns("processor*", "postProcessing"))
    env = environment.run_environment(openfoam=True)
    env["PATH"] = str(environment.build_dir() / "bin") + os.pathsep + env.get("PATH", "")
    script = case / "DEM" / "in.bedload"
    original = open(script).read()

    # the grains' side: LIGGGHTS alone, bed particles, one step
    add_probes_and_dump(script, ["id", "z", "f_drag[5]"], "probes_particles.dump")
    (case / "DEM" / "post").mkdir()
    out = subprocess.run([str(environment.program("liggghts")), "-in", "in.bedload", "-var",
                          "coupled", "0", "-var", "tflow", "1e-5", "-var", "dump_dt", "1e-5",
                          "-echo", "none", "-log", "log.alone"], cwd=case / "DEM", env=env,
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True, errors="replace")
    assert out.returncode == 0, out.stdout[-2000:]
    _, alone = read_dump(case / "DEM" / "post" / "probes_particles.dump")[0]
    assert np.all(alone["f_drag[5]"] > 0.5)
    z_particles = alone["z"] - alone["f_drag[5]"] * D

    # the fluid side: the coupled run, fluid frozen, one fluid step
    open(script, "w").write(original)
    add_probes_and_dump(script, ["id", "f_drag_nearbed_zbed"], "probes_fluid.dump")
    props = case / "CFD" / "constant" / "couplingProperties"
    text = re.sub(r"^checkInterval .*$", "checkInterval 0;\nfrozenFluid on;",
                  open(props).read(), flags=re.M)
    open(props, "w").write(text)
    out = subprocess.run([str(case / "Allrun"), "-end", "0.0005", "-np", "1", *cells], env=env,
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True, errors="replace",
                         timeout=600)
    assert "nearbedFoam (log" in out.stdout, out.stdout[-2000:]
    frames = dict(read_dump(case / "DEM" / "post" / "probes_fluid.dump"))
    z_fluid = frames[1]["f_drag_nearbed_zbed"]

    diff = (z_fluid - z_particles) / D
    print(f"bed elevation at 32 probes: fluid side {z_fluid.mean() / D:.3f} D, bed particles "
          f"{z_particles.mean() / D:.3f} D; difference mean {diff.mean():+.3f} D, "
          f"largest {np.abs(diff).max():.3f} D")
    if cells:
        assert np.abs(diff).max() < 0.2
    assert abs(diff.mean()) < 0.05
