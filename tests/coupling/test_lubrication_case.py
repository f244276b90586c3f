"""cases/bedload with -lubrication 1: the DEM script sets up fix nearbed/lubrication for the
case's grains, fluid and floor (DEM/lubrication.include: mu = rho_f nu, the floor at z = 0, the
implicit step at the roughness asked, or with -lubstep explicit the roughness raised to what the
DEM step keeps stable) and the contacts take the dry restitution of glass (0.97,
DEM/grains.include restitution_dry) instead of the wet 0.1; a short coupled run with it starts,
runs and is analysed."""
import math
import re

import pytest

from nearbedlib import bedload_runs


@pytest.mark.parametrize("options,step", [([], "implicit"),
                                          (["-lubstep", "explicit"], "explicit"),
                                          (["-lubstep", "exponential"], "exponential"),
                                          (["-roughness", "0.004"], "implicit"),
                                          (["-lubshear", "1"], "implicit")])
def test_lubrication_option_sets_up_the_film_and_dry_contacts(tmp_path, options, step):
    case = bedload_runs.fresh_copy(tmp_path / "bedload")
    out = bedload_runs.run_allrun(str(case), ["-np", "1", "-end", "0.01", "-lubrication", "1"]
                                  + options)
    assert out.returncode == 0, out.stdout[-3000:]
    log = (case / "DEM" / "log.liggghts").read_text()
    line = re.search(r"^lubrication: mu=(\S+) Pa s, cutoff (\S+) R_eff, roughness (\S+) R_eff "
                     r"\(asked (\S+)\), step (\S+) \(the explicit step is stable from (\S+) "
                     r"R_eff at (\S+) s\), shear film (\S+), floor at z=(\S+)$", log, re.M)
    assert line, "the lubrication line of the DEM log"
    mu, cutoff, rough, asked, got_step, stable, dt, shear, floor = line.groups()
    assert shear == ("yes" if "-lubshear" in options else "no")
    assert re.search(rf"^fix lub all nearbed/lubrication .* shear {shear}$", log, re.M)
    assert abs(float(mu) - 1000 * 1e-4) < 1e-12          # rho_f nu of DEM/grains.include
    want_asked = float(options[1]) if "-roughness" in options else 1e-3
    assert float(cutoff) == 0.1 and float(asked) == want_asked and float(dt) == 2e-5
    assert got_step == step
    assert float(stable) > float(asked)
    if step == "explicit":
        assert float(rough) == float(stable)   # raised to the stable roughness
    else:
        assert float(rough) == float(asked)    # the implicit step takes it as it is
    assert float(floor) == 0.0
    # the stable roughness by hand: the explicit film at it, 6 pi mu dt (R/m) / (1/h_r -
    # 1/h_cut) = 0.9, R/m = 3/(4 pi rho_p r^2) of the smallest grain, r = D (1 - poly)/2
    grains = (case / "DEM" / "grains.include").read_text()

    def value(name):
        return float(re.search(rf"^variable\s+{name}\s+\w+\s+(\S+)", grains, re.M).group(1))
    r = value("D") * (1 - value("poly")) / 2
    r_over_m = 3 / (4 * math.pi * value("rhop") * r * r)
    by_hand = 1 / (0.9 / (6 * math.pi * float(mu) * float(dt) * r_over_m) + 1 / float(cutoff))
    assert abs(float(stable) - by_hand) < 1e-9 * by_hand
    assert "e=0.97" in log and "e=0.1 " not in log
    # the log's lines count the films, and the shear films at their cap (none without shear)
    lines = log.splitlines()
    last = max(k for k, l in enumerate(lines) if l.split()[:3] == ["Step", "Time", "Atoms"])
    assert lines[last].split()[-3:] == ["lub[1]", "lub[2]", "lub[4]"]
    pair_films, _, capped = (float(x) for x in lines[last + 1].split()[-3:])
    assert pair_films > 0 and (capped >= 0 if shear == "yes" else capped == 0)
    assert "transport rate" in out.stdout


def test_longer_cutoff_grows_the_skin_and_friction_reaches_the_contacts(tmp_path):
    """-lubcutoff 1: the film reaches gaps of R_eff and the DEM's neighbour skin grows to
    1.25 R_eff of the largest grains (D/4 for the case's monodisperse grains: 1.25e-3 x 0.25 =
    3.125e-4 m, above the 0.2 D it is otherwise), which fix nearbed/lubrication needs to see
    every film; -friction 0.15 reaches the contacts' coefficient; a short run starts and ends."""
    case = bedload_runs.fresh_copy(tmp_path / "bedload")
    out = bedload_runs.run_allrun(str(case), ["-np", "1", "-end", "0.01", "-lubrication", "1",
                                              "-lubcutoff", "1", "-friction", "0.15"])
    assert out.returncode == 0, out.stdout[-3000:]
    log = (case / "DEM" / "log.liggghts").read_text()
    skins = re.findall(r"^neighbor\s+([0-9.eE+-]+) bin$", log, re.M)   # as expanded
    assert skins and all(float(v) == pytest.approx(1.25 * 1e-3 / 4, rel=1e-12) for v in skins)
    assert re.search(r"^lubrication: mu=\S+ Pa s, cutoff 1 R_eff,", log, re.M)
    number = r"([0-9.eE+-]+)"
    fric = re.findall(r"^fix m4 all property/global coefficientFriction peratomtypepair 2\s+"
                      + " ".join([number] * 4) + "$", log, re.M)
    assert fric and {float(v) for v in fric[-1]} == {0.15}
    assert "transport rate" in out.stdout


@pytest.mark.parametrize("value,options", [("1", []),
                                           ("1", ["-lubrication", "1", "-lubshear", "1"]),
                                           ("whole", [])])
def test_suspension_option_sets_up_the_dashpots_on_the_coupled_void_fraction(tmp_path, value,
                                                                             options):
    """-suspension 1 (whole: dashpots whole), alone (films no, the wet restitution kept) or
    beside both films: the fix gets Boyer et al.'s phi_m 0.585, the reach 0.5 and the cap 0.95; the coupling sends it the
    void fraction (which the case's law A2 does not read: were it not sent, every grain would
    read eps = 1, phi = 0, and the dashpots would be zero, their solve taking no iteration)."""
    case = bedload_runs.fresh_copy(tmp_path / "bedload")
    out = bedload_runs.run_allrun(str(case), ["-np", "1", "-end", "0.01", "-suspension", value]
                                  + options)
    assert out.returncode == 0, out.stdout[-3000:]
    log = (case / "DEM" / "log.liggghts").read_text()
    films = "-lubrication" in options
    fix = re.findall(r"^fix lub all nearbed/lubrication mu \S+ (.*)$", log, re.M)[-1]
    kind = "whole" if value == "whole" else "normal"
    assert fix.endswith(f"suspension 0.585 reach 0.5 cap 0.95 dashpots {kind}")
    assert fix.startswith("cutoff 0.1") if films else fix.startswith("films no ")
    assert ("e=0.97" if films else "e=0.1 ") in log
    assert re.search(r"^\s+to the particles\s+nearbed_uf nearbed_voidfraction ",
                     (case / "CFD" / "log.nearbedFoam").read_text(), re.M)
    lines = log.splitlines()
    last = max(k for k, l in enumerate(lines) if l.split()[:3] == ["Step", "Time", "Atoms"])
    assert lines[last].split()[-2:] == ["lub[5]", "lub[7]"]
    pairs, iterations = (float(x) for x in lines[last + 1].split()[-2:])
    assert pairs > 1000 and iterations >= 1
    assert "transport rate" in out.stdout
