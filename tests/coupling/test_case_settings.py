"""cases/bedload/Allrun set up for an experiment: the grains, the fluid, the bed and the duct's
flow rate as options, the coupling interval chosen from the packed bed's relaxation-number
limit, and the presets of the laminar experiments of Aussillous et al. (2013) as Biegert,
Vowinckel & Meiburg (2017, J. Comput. Phys. 340, sec. 6, Tables 3 and 4) set them up.

- every new option's value and every combination that sets one thing twice is refused with a
  message that names what was given, what is allowed and what to do, before anything runs;
- the run's parameters (constant/runParameters and the demVariables the DEM script gets,
  expanded by foamDictionary) for given options and for a preset: nu and rho_f of Ga and s
  (Ga = sqrt((s - 1) g D^3)/nu), Ubar = Re_b nu / H (eq. 30, 32: q_f the superficial flux over
  the whole depth, which the flowRate drive holds); blockMesh is replaced by a tool that
  fails, so that Allrun stops once it has written them;
- the defaults unchanged: without options the parameters of the committed bed and the coupling
  interval of 25 DEM steps (A2), the dictionaries byte for byte;
- the coupling interval against a hand computation: tau_p = rho_p D^2/(18 rho_f nu A) with A of
  the law at contact (h/D 0.5), Re_p -> 0 and the bed's void fraction; the largest N with
  N dt/tau_p <= 0.62, the packed bed's last resting point (docs/bench_stability.md); 25 for A2
  and 3 for ewy on the default bed, the intervals measured to rest there;
- a bed of other grains is made under a name of its settings with the settings' density, and
  reused by a second run;
- a preset (A9, on a thin bed to keep it short) runs through its two stages, the mobilisation
  at 8 times the flow rate and the final one, and the DEM gets the preset's grains and fluid.
"""
import math
import os
import re
import subprocess
from pathlib import Path

import numpy as np
import pytest

from nearbedlib import bed as bedlib, bedload_runs, case_settings, drag_law, environment

from test_allrun_errors import USAGE, allrun, copy

# Biegert et al. (2017), Table 3: Dp = 1.1 mm (sec. 6.1), rho_p/rho_f 2.1, Ga 0.397, the bed's
# solid fraction 0.609, the duct's height Ly = 2.0 with R_p = 0.0444 (their units); Table 4:
# Re_b and h_f/D (Exp.) of A9
A9 = {"D": 1.1e-3, "s": 2.1, "Ga": 0.397, "height_D": 2.0 / (2 * 0.0444),
      "Reb": 1.01, "hf_D": 10.29}
G = 9.81


def test_new_usage_names_every_option():
    text = (environment.CASES / "bedload" / "Allrun").read_text()
    for option in ("-experiment NAME", "-D METRES", "-rhop KG/M3", "-rhof KG/M3", "-nu M2/S",
                   "-Ga GA", "-s S", "-bedheight D", "-depth D", "-height D", "-packing PHI",
                   "-poly P", "-Reb RE", "-prepare SECONDS"):
        assert f"[{option}]" in USAGE and f"[{option}]" in text


@pytest.fixture(scope="module")
def case(tmp_path_factory):
    return copy(tmp_path_factory.mktemp("settings"))


BAD_VALUES = [
    ("-D", "abc", "the grains' diameter in metres above 0 (default 0.001, DEM/grains.include)"),
    ("-D", "0", "the grains' diameter in metres above 0 (default 0.001, DEM/grains.include)"),
    ("-rhop", "-2500", "the grains' density in kg/m^3 above 0 (default 2500)"),
    ("-rhof", "water", "the fluid's density in kg/m^3 above 0 (default 1000)"),
    ("-nu", "0", "the fluid's kinematic viscosity in m^2/s above 0 (default 1e-4)"),
    ("-Ga", "0", "a Galileo number sqrt((s - 1) g D^3)/nu above 0, which sets nu"),
    ("-s", "1", "a density ratio rho_p/rho_f above 1, which sets rho_f = rho_p/s"),
    ("-bedheight", "1.5", "the bed's thickness in grain diameters, 2 or more (a frozen bottom "
                          "of 1 D and the mobile bed on it; default 7)"),
    ("-depth", "0.5", "the clear depth above the bed's surface in grain diameters, 1 or more "
                      "(default 10)"),
    ("-height", "2", "the channel's height in grain diameters, 3 or more (default 17: the "
                     "bed's 7 and the clear depth's 10)"),
    ("-packing", "0.7", "a bed's solid fraction from 0.5656 to 0.6000, the packings a settle "
                        "reaches with the grains' contact friction from 0.4 to 0.1 (default: the "
                        "settle at the contact friction of DEM/grains.include)"),
    ("-Reb", "-1", "a bulk Reynolds number q_f/nu above 0 (the duct's flow rate per width over "
                   "the whole depth)"),
    ("-prepare", "soon", "the seconds at 8 times the flow rate before it, 0 or more (0: none)"),
    ("-poly", "0.5", "the grains' spread of diameters: uniform in D (1 - poly, 1 + poly), from 0 "
                     "(all of diameter D, the default) to below 0.5"),
    ("-experiment", "aussillous2013-A3", "aussillous2013-A1, aussillous2013-A2, "
                                         "aussillous2013-A9 or aussillous2013-A10 (the laminar "
                                         "experiments of Aussillous et al. 2013 as Biegert et "
                                         "al. 2017 set them up: cases/bedload/README.md)"),
]


@pytest.mark.parametrize("option,value,expected", BAD_VALUES, ids=[f"{o} {v}" for o, v, _ in BAD_VALUES])
def test_bad_value(case, option, value, expected):
    out = allrun(case, option, value)
    assert (out.returncode, out.stdout, out.stderr) == (
        1, "", f"Allrun: {option} {value}: expected {expected}; {USAGE}\n")


CONFLICTS = [
    (("-nu", "1e-4", "-Ga", "1"), "Allrun: -nu 1e-4 -Ga 1: both set the fluid's viscosity; give one of them"),
    (("-s", "2", "-rhof", "1100"), "Allrun: -rhof 1100 -s 2: both set the fluid's density; give one of them"),
    (("-top", "1", "-theta", "0.3", "-Reb", "1"),
     "Allrun: -theta 0.3 -Reb 1: both set the flow rate (-theta through the laminar clear-fluid "
     "flux of its drive); give one of them"),
    (("-bedheight", "5", "-depth", "5", "-height", "12"),
     "Allrun: -bedheight 5 -depth 5 -height 12: the channel's height is the bed's thickness and "
     "the clear depth; give two of them"),
    (("-Reb", "1",),
     "Allrun: -Reb 1: the bulk Reynolds number sets the flow rate of the duct's drive (-drive "
     "flowRate), and this run is driven by -drive gradient; add -top 1 (the duct, driven at a "
     "flow rate), or give -theta"),
    (("-top", "1", "-prepare", "1"),
     "Allrun: -prepare 1: the bed is prepared at 8 times the flow rate of -Reb; give -Reb (and "
     "-top 1)"),
    (("-top", "1", "-Reb", "1", "-prepare", "12"),
     "Allrun: -prepare 12 -end 12: the preparation must end before the run does: give a later "
     "-end or a shorter -prepare"),
    (("-bed", "bed/smooth", "-D", "0.0011", "-packing", "0.6"),
     "Allrun: -bed bed/smooth: a saved bed has its own grains and shape; give -bed or the "
     "settings of a bed to make (-D, -packing), not both"),
    (("-bed", "bed/smooth", "-poly", "0.1"),
     "Allrun: -bed bed/smooth: a saved bed has its own grains and shape; give -bed or the "
     "settings of a bed to make (-poly), not both"),
    (("-rhop", "900",),
     "Allrun: the grains' density rho_p = 900 kg/m^3 is not above the fluid's rho_f = 1000 "
     "kg/m^3: they would not settle into a bed; give heavier grains (-rhop) or a lighter fluid "
     "(-rhof, -s)"),
]


@pytest.mark.parametrize("args,message", CONFLICTS, ids=[" ".join(a) for a, _ in CONFLICTS])
def test_conflicting_options(case, args, message):
    out = allrun(case, *args)
    assert (out.returncode, out.stdout, out.stderr) == (1, "", message + "\n")


# --------------------------------------------------------------------------- parameters

@pytest.fixture
def no_mesh(tmp_path):
    """Allrun's environment with a blockMesh that fails: Allrun stops once it has written the
    run's parameters (and made the bed)."""
    folder = tmp_path / "tools"
    folder.mkdir()
    tool = folder / "blockMesh"
    tool.write_text("#!/bin/sh\necho 'blockMesh: not in this test'\nexit 3\n")
    tool.chmod(0o755)
    env = bedload_runs.allrun_environment()
    env["PATH"] = f"{folder}{os.pathsep}{env['PATH']}"
    return env


def written(case, *args, env, timeout=600):
    """Allrun's output and the run's parameters (run { ... } of runParameters) and the DEM's
    variables (demVariables of couplingProperties, expanded by foamDictionary)."""
    out = allrun(case, *args, env=env, timeout=timeout)
    errors = [line for line in out.stderr.splitlines() if not line.startswith("Allrun: warning:")]
    assert out.returncode == 1 and errors[0].startswith("Allrun: blockMesh failed"), \
        out.stdout[-3000:] + out.stderr
    text = (case / "CFD" / "constant" / "runParameters").read_text()
    body = re.search(r"^run\s*\{(.*?)^\}", text, re.M | re.S).group(1)
    run = dict(re.findall(r"^\s*(\w+)\s+\"?([^\";\s]*)\"?;", body, re.M))
    return out, run, coupling_entry(case, "demVariables", env)


def expanded_dictionary(case, path, env, *options):
    """The text of a dictionary of the case's CFD/ (path relative to it), expanded by
    foamDictionary."""
    return subprocess.run(
        ["foamDictionary", "-expand", path, *options], cwd=case / "CFD",
        env={**env, "FOAM_CASE": str(case / "CFD")}, capture_output=True, text=True,
        check=True).stdout


def coupling_entry(case, entry, env):
    """{key: value} of a sub-dictionary of couplingProperties, expanded by foamDictionary."""
    expanded = expanded_dictionary(case, "constant/couplingProperties", env, "-entry", entry)
    return dict(re.findall(r"^\s*(\w+)\s+\"?([^\";\s]*)\"?;", expanded, re.M))


def hand_couple(model, d, rho_p, rho_f, nu, dt, void_fraction):
    """The coupling interval by hand: tau_p with the law's A of a grain resting on the bed, at
    the largest relaxation number the packed bed rested at (docs/bench_stability.md: standard
    0.55, A1 and A2 0.62; the others A2's)."""
    limit = 0.55 if model == "standard" else 0.62
    a = float(drag_law.correction(model, 0.5, 0.0, void_fraction))
    tau = rho_p * d ** 2 / (18 * rho_f * nu * a)
    n = math.floor(limit * tau / dt + 1e-9)
    assert n * dt / tau <= limit + 1e-12 < (n + 1) * dt / tau
    return n, n * dt / tau


def default_bed_void_fraction():
    include = (environment.CASES / "bedload" / "DEM" / "bed" / "small.include").read_text()
    return 1 - float(re.search(r"^variable bed_phi\s+equal\s+(\S+)", include, re.M).group(1))


def test_defaults_unchanged(tmp_path, no_mesh):
    """Without options: the committed bed, 25 DEM steps of 2e-5 s (A2), the layers of 2 D x 2 D
    x 0.25 D through the filter of 2 D across the flow, where the transport rate was shown to
    converge (docs/coupling.md, "Measured: the coupled answer against the cells"), no warning,
    the dictionaries Allrun edits unchanged."""
    case = copy(tmp_path)
    before = {p: (case / "CFD" / p).read_bytes()
              for p in ("system/blockMeshDict", "constant/transportProperties")}
    out, run, dem = written(case, env=no_mesh)
    assert {k: run[k] for k in ("theta", "model", "bed", "couple", "dt", "deltaT", "nx", "ny",
                                "nz", "D", "rhop", "rhof", "nu", "Reb", "endTime")} == {
        "theta": "0.3", "model": "A2", "bed": "bed/small", "couple": "25", "dt": "2e-5",
        "deltaT": "0.0005", "nx": "8", "ny": "4", "nz": "68", "D": "0.001", "rhop": "2500",
        "rhof": "1000", "nu": "1e-4", "Reb": "0", "endTime": "12"}
    assert (run["filterWidth"], run["filterHeight"]) == ("2", "0")
    assert "Allrun: warning" not in out.stderr
    assert float(run["f"]) == pytest.approx(0.44086576, rel=1e-8)   # Theta 0.3 over bed/small
    assert {p: (case / "CFD" / p).read_bytes() for p in before} == before
    n, relaxation = hand_couple("A2", 1e-3, 2500, 1000, 1e-4, 2e-5, default_bed_void_fraction())
    assert n == 25
    assert f"Allrun: -couple 25: the most DEM steps of 2e-05 s per fluid step (0.0005 s)" in out.stdout
    assert f"gives {relaxation:.3g} (the coupling warns above 0.7)" in out.stdout
    assert (dem["D"], dem["rhop"], dem["rhof"], dem["model"], dem["bed"]) == (
        "0.001", "2500", "1000", "A2", "bed/small")
    assert float(dem["nu"]) == 1e-4


@pytest.mark.parametrize("args,want", [
    ([], ("0", "0.001", "implicit", "0.1", "0.4", 0.3)),
    (["-lubrication", "1", "-roughness", "0.004", "-lubstep", "explicit", "-bedlevel", "0.45",
      "-lubcutoff", "0.5", "-friction", "0.15"],
     ("1", "0.004", "explicit", "0.5", "0.15", 0.45))])
def test_film_and_bed_level_reach_the_runs(tmp_path, no_mesh, args, want):
    """The film's settings reach the DEM script (demVariables lubrication, lub_rough, lub_step,
    lub_cutoff of DEM/lubrication.include), -friction its contacts (friction of
    DEM/grains.include) and -bedlevel the coupling's bed surface (voidFractionCrossingCoeffs
    solidFraction); without options the fix's defaults, grains.include's friction 0.4 and the
    level of bed particles, 0.3."""
    case = copy(tmp_path)
    out, run, dem = written(case, *args, env=no_mesh)
    assert (dem["lubrication"], dem["lub_rough"], dem["lub_step"], dem["lub_cutoff"],
            dem["friction"]) == want[:5]
    assert float(coupling_entry(case, "voidFractionCrossingCoeffs", no_mesh)["solidFraction"]) \
        == want[5]


def final_pressure_tolerances(case, env):
    """(tolerance, relTol) of solvers/pFinal in fvSolution, expanded by foamDictionary."""
    expanded = expanded_dictionary(case, "system/fvSolution", env)
    pfinal = re.search(r"^\s*pFinal\s*\{([^}]*)\}", expanded, re.M).group(1)
    values = dict(re.findall(r"^\s*(\w+)\s+([^;\s]*);", pfinal, re.M))
    return float(values["tolerance"]), float(values["relTol"])


@pytest.mark.parametrize("args,want", [([], (1e-9, 0.0)),
                                       (["-np", "1", "-prel", "0.01"], (1e-9, 0.01))])
def test_final_pressure_corrector_of_prel(tmp_path, no_mesh, args, want):
    """-prel sets the final pressure corrector's relTol (fvSolution pFinal, read through the
    run's parameters), converged to the absolute tolerance without it (relTol 0), which stays
    that of p."""
    case = copy(tmp_path)
    written(case, *args, env=no_mesh)
    assert final_pressure_tolerances(case, no_mesh) == want


@pytest.mark.parametrize("model,expected", [("A2", 25), ("A1", 25), ("ewy", 3), ("standard", None),
                                            ("difelice", None)])
def test_coupling_interval_by_hand(model, expected):
    """The module's choice against the hand computation; A2 and ewy give the intervals
    measured to rest on the default bed (docs/bench_stability.md: 25 at 0.62, 3 at 0.69)."""
    eps = default_bed_void_fraction()
    n, relaxation, a, tau = case_settings.coupling_interval(model, 1e-3, 2500, 1000, 1e-4, 2e-5, eps)
    assert (n, relaxation) == (pytest.approx(hand_couple(model, 1e-3, 2500, 1000, 1e-4, 2e-5, eps)[0]),
                               pytest.approx(hand_couple(model, 1e-3, 2500, 1000, 1e-4, 2e-5, eps)[1]))
    if expected is not None:
        assert n == expected


def test_fluid_of_ga_and_s_and_flow_rate_of_reb(tmp_path, no_mesh):
    """-Ga and -s on the committed bed (its grains: D 1 mm, rho_p 2500): rho_f = rho_p/s,
    nu = sqrt((s - 1) g D^3)/Ga; in the duct Ubar = Re_b nu / H; the coupling interval of that
    fluid by hand; -couple overrides it."""
    case = copy(tmp_path)
    out, run, dem = written(case, "-Ga", "0.8", "-s", "2.4", "-top", "1", "-Reb", "2",
                            env=no_mesh)
    rho_f = 2500 / 2.4
    nu = math.sqrt(1.4 * G * 1e-9) / 0.8
    assert float(run["rhof"]) == pytest.approx(rho_f, rel=1e-5)
    assert float(run["nu"]) == pytest.approx(nu, rel=1e-5)
    assert float(dem["nu"]) == float(run["nu"]) and dem["rhof"] == run["rhof"]
    assert (run["bed"], run["Reb"], run["driveType"]) == ("bed/small", "2", "flowRate")
    assert float(run["Ubar"]) == pytest.approx(2 * float(run["nu"]) / 0.017, rel=1e-8)
    n, _ = hand_couple("A2", 1e-3, 2500, float(run["rhof"]), float(run["nu"]), 2e-5,
                       default_bed_void_fraction())
    assert run["couple"] == str(n)
    transport = (case / "CFD" / "constant" / "transportProperties").read_text()
    assert re.search(rf"^nu\s+{re.escape(run['nu'])};", transport, re.M)
    out, run, _ = written(case, "-Ga", "0.8", "-s", "2.4", "-top", "1", "-Reb", "2",
                          "-couple", "7", env=no_mesh)
    assert run["couple"] == "7" and "-couple 7:" not in out.stdout


def test_bed_made_under_its_name(tmp_path, no_mesh):
    """Grains of another density on a thin bed: DEM/makebed makes bed/D0.001_rhop2600_bed3_depth4
    with every grain at 2600 kg/m^3, the mesh's box follows it (H = 7 D: the default layers of
    2 D x 2 D x 0.25 D, 8 x 4 x 28; -mesh cubes: 16 x 8 x 7 of 1 D); a second run reuses it."""
    case = copy(tmp_path)
    out, run, _ = written(case, "-rhop", "2600", "-bedheight", "3", "-depth", "4", "-np", "1",
                          env=no_mesh)
    name = "bed/D0.001_rhop2600_bed3_depth4"
    assert run["bed"] == name
    data = bedlib.read_data(case / "DEM" / f"{name}.data")
    assert set(data["density"]) == {2600.0}
    assert data["box"][2][1] - data["box"][2][0] == pytest.approx(7e-3)
    assert (case / "DEM" / f"{name}.include").exists()
    assert (run["nx"], run["ny"], run["nz"]) == ("8", "4", "28")
    assert "Allrun: warning" not in out.stderr
    mesh = (case / "CFD" / "system" / "blockMeshDict").read_text()
    assert re.search(r"^H\s+0\.007;", mesh, re.M)
    out, run, _ = written(case, "-rhop", "2600", "-bedheight", "3", "-depth", "4", "-np", "1",
                          "-mesh", "cubes", env=no_mesh)
    assert f"makebed: {name}.data and {name}.include exist" in out.stdout
    assert (run["nx"], run["ny"], run["nz"]) == ("16", "8", "7")
    # through the filter on cells of 1 D along z: outside what was shown to converge
    assert out.stderr.startswith("Allrun: warning: cells of 1 D along z: through the filter the "
                                 "transport rate converges on cells of 0.25 D and thinner")


def test_polydisperse_bed_made_under_its_name(tmp_path, no_mesh):
    """-poly 0.1 on a thin bed: DEM/makebed makes bed/D0.001_rhop2500_bed3_depth4_poly0.1 of the
    five diameters D (1 + 0.1 k), k = -0.8, -0.4, 0, 0.4, 0.8, as many of each (binomial counts
    of p = 1/5 within 4 standard deviations), its grains' volume that of the bed's solid
    fraction (as monodisperse: the count from the mean volume of the five, Vp (1 + 0.96 poly^2)),
    and the DEM gets poly."""
    case = copy(tmp_path)
    out, run, dem = written(case, "-bedheight", "3", "-depth", "4", "-poly", "0.1", "-np", "1",
                            env=no_mesh)
    name = "bed/D0.001_rhop2500_bed3_depth4_poly0.1"
    assert run["bed"] == name and run["poly"] == "0.1" and dem["poly"] == "0.1"
    data = bedlib.read_data(case / "DEM" / f"{name}.data")
    d = 1e-3 * (1 + 0.1 * np.array([-0.8, -0.4, 0.0, 0.4, 0.8]))
    sizes, counts = np.unique(np.round(data["diameter"], 12), return_counts=True)
    assert np.allclose(sizes, d, rtol=1e-9, atol=0)
    n = counts.sum()
    assert np.all(abs(counts - n / 5) <= 4 * math.sqrt(n * 0.2 * 0.8)), counts
    volume = math.pi / 6 * (data["diameter"] ** 3).sum()
    expected = 0.563 * 16e-3 * 8e-3 * 3e-3         # makebed.in's phi_bed over Lx Ly bed_height
    assert volume == pytest.approx(expected, rel=0.03)
    out, run, _ = written(case, "-bedheight", "3", "-depth", "4", "-poly", "0.1", "-np", "1",
                          env=no_mesh)
    assert f"makebed: {name}.data and {name}.include exist" in out.stdout


def test_preset_parameters(tmp_path, no_mesh):
    """-experiment aussillous2013-A9 without making its bed (its name is checked, the bed's
    settings replaced by a thin one): the preset's grains, fluid, duct and flow rate."""
    case = copy(tmp_path)
    out, run, dem = written(case, "-experiment", "aussillous2013-A9", "-bedheight", "3",
                            "-np", "1", "-end", "0.04", "-prepare", "0.02", env=no_mesh)
    rho_f = 2500 / A9["s"]
    nu = math.sqrt((A9["s"] - 1) * G * A9["D"] ** 3) / A9["Ga"]
    assert float(run["D"]) == A9["D"] and float(run["rhof"]) == pytest.approx(rho_f, rel=1e-5)
    assert float(run["nu"]) == pytest.approx(nu, rel=1e-5)
    assert (run["top"], run["driveType"], run["experiment"]) == ("1", "flowRate", "aussillous2013-A9")
    depth = A9["hf_D"] + 0.40
    assert run["bed"] == f"bed/D0.0011_rhop2500_bed3_depth{depth:g}_phi0.6"
    # the first stage: the bed mobilised at 8 times the flow rate until -prepare
    assert (run["Reb"], run["endTime"]) == ("8.08", "0.02")
    h = (3 + depth) * A9["D"]
    assert float(run["Ubar"]) == pytest.approx(8.08 * float(run["nu"]) / h, rel=1e-6)
    assert "Allrun: -prepare 0.02: the bed is first mobilised at 8 times the flow rate (Re_b 8.08) until t = 0.02 s, then run at Re_b 1.01" in out.stdout
    assert (dem["D"], dem["rhop"], dem["rhof"]) == ("0.0011", "2500", run["rhof"])


def test_preset_default_geometry():
    """The preset's bed: the duct of Table 3 (22.52 D) less the clear depth of Table 4 and the
    0.40 D between the levels 0.05 and 0.3 of a settled bed (measured on bed/small)."""
    text = (environment.CASES / "bedload" / "Allrun").read_text()
    assert "preset height 22.52" in text and f"{A9['height_D']:.2f}" == "22.52"
    props = bedlib.bed_properties(bedlib.read_data(environment.CASES / "bedload" / "DEM" / "bed" / "small.data"))
    from nearbedlib import experiment_measures as em
    zc, phi = props["profile"]
    assert (em.particle_top(zc, phi) - props["zsurf"]) / props["D"] == pytest.approx(0.40, abs=0.005)


def test_preset_runs(tmp_path):
    """A9 on a thin bed, 0.02 s at 8 times the flow rate then to 0.04 s at Re_b 1.01: both
    stages run, the DEM gets the preset's grains and fluid (its 'nearbed:' line), the flow-rate
    drive holds the final Ubar."""
    case = copy(tmp_path)
    out = allrun(case, "-experiment", "aussillous2013-A9", "-bedheight", "3", "-np", "1",
                 "-end", "0.04", "-prepare", "0.02", timeout=900)
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr
    log = (case / "DEM" / "log.liggghts").read_text()
    line = re.findall(r"^nearbed: (.*)$", log, re.M)[-1]
    values = dict(item.split("=", 1) for item in line.split())
    assert float(values["D"]) == A9["D"] and float(values["rho_p"]) == 2500
    assert float(values["rho_f"]) == pytest.approx(2500 / A9["s"], rel=1e-5)
    assert float(values["nu"]) == pytest.approx(math.sqrt(1.1 * G * A9["D"] ** 3) / A9["Ga"], rel=1e-5)
    assert float(values["top"]) == 1
    assert (case / "CFD" / "0.02").is_dir() and (case / "CFD" / "0.04").is_dir()
    run = (case / "CFD" / "constant" / "runParameters").read_text()
    assert re.search(r"^\s*Reb\s+1\.01;", run, re.M) and re.search(r"^\s*endTime\s+0\.04;", run, re.M)


def test_without_the_filter_it_warns(tmp_path, no_mesh):
    """Without the filter the transport rate was shown to depend on the cells (docs/coupling.md,
    "Measured: the coupled answer against the cells"): Allrun says so, and runs."""
    case = copy(tmp_path)
    out, run, _ = written(case, "-np", "1", "-filter", "0", env=no_mesh)
    assert run["filterWidth"] == "0"
    assert out.stderr.startswith("Allrun: warning: -filter 0: without the coupling's filter the "
                                 "transport rate depends on the cells")
