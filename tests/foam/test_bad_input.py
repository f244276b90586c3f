"""Bad input stops nearbedFoam with a fatal error naming the entry or field, the patch or cell,
and the bad value; valid but suspicious input runs with a warning.

Every case runs the real solver on a 4-cell channel (cases/open_channel/CFD) and checks the exact
message text, as tests/liggghts/test_errors.py does for the fix. docs/nearbedFoam.md lists every
check with its message. NaN and inf cannot be written in an ASCII file (they read as words):
fields get them through binary lists, dictionary entries through `#eval` with floating-point
trapping off (FOAM_SIGFPE=false; with trapping on, `#eval` itself traps).
"""

import re
import shutil

import numpy as np
import pytest

import foam_case as fc
import test_flow_rate as flow_rate

NZ = 4

# Cell and bed-face centres of the 4-cell channel (Lx 0.01, Ly 0.005, H 0.01), as printed
CELL = ["(0.005 0.0025 0.00125)", "(0.005 0.0025 0.00375)", "(0.005 0.0025 0.00625)",
        "(0.005 0.0025 0.00875)"]
BED_FACE = "(0.005 0.0025 0)"
TOP_FACE = "(0.005 0.0025 0.01)"
EPS_RANGE = "out of range [voidfractionMin, 1] = [0.01, 1]"
NU_RULE = "must be finite and > 0 (the kinematic viscosity [m^2/s])"
G_RULE = ("must be finite and > 0 (gravitational acceleration [m/s^2]; the direction is "
          "flowDirection)")
S_RULE = ("must be in [0, 1) (the bed slope as the sine of its angle; reverse the flow by "
          "flowDirection)")
DIR_RULE = "must be finite and non-zero (the flow direction along the bed)"
VFMIN_RULE = "must be in (0, 1) (the smallest accepted void fraction)"
UBAR_RULE = ("must be finite and >= 0 (the superficial bulk velocity [m/s]; reverse the flow by "
             "flowDirection)")
WALL_RULE = ("must be along every wall patch, but |n & flowDirection|/|flowDirection| is up to "
             "{normal} on wall patch 'bed' (no flux crosses a wall)")
STATE = "0/uniform/channelDriveProperties"
STATE_RULE = ("must be finite (the kinematic mean pressure gradient [m/s^2] along flowDirection "
              "of the flowRate drive)")


@pytest.fixture(scope="module")
def base_case(tmp_path_factory):
    case = fc.channel_case(tmp_path_factory.mktemp("base") / "case", nz=NZ)
    # 6 digits, so that the messages show the values as written
    fc.set_entries(case / "system" / "controlDict", writePrecision=6)
    return case


@pytest.fixture
def case(base_case, tmp_path):
    dest = tmp_path / "case"
    shutil.copytree(base_case, dest)
    return dest


def run_broken(case):
    code, out = fc.run([fc.solver_path()], case, check=False)
    assert code != 0, "nearbedFoam accepted bad input"
    assert "FOAM FATAL" in out, out[-2000:]
    assert "sigFpe" not in out and "sigSegv" not in out, out[-2000:]
    return out


def run_ok(case):
    code, out = fc.run([fc.solver_path()], case, check=False)
    assert code == 0, out[-2000:]
    return out


def remove_entry(path, key):
    text = path.read_text()
    text, n = re.subn(rf"^\s*{key}\s+[^;]*;\s*(//.*)?\n", "", text, count=1, flags=re.M)
    assert n == 1
    path.write_text(text)


def set_patch(path, patch, body):
    """Replace the boundary condition of `patch` in a field file by `body` (entries)."""
    text = path.read_text()
    text, n = re.subn(rf"^(\s*{patch}\s*\n\s*)\{{[^}}]*\}}", lambda m: m.group(1) + "{ " + body
                      + " }", text, count=1, flags=re.M)
    assert n == 1
    path.write_text(text)


def binary_list(values):
    values = np.asarray(values, dtype="<f8")
    kind = "scalar" if values.ndim == 1 else "vector"
    return f"nonuniform List<{kind}> {len(values)}(".encode() + values.tobytes() + b")"


def write_binary_field(path, internal=None, patch=None, values=None):
    """Rewrite a field file in binary format with raw doubles: the internal field and/or the
    fixedValue values of one patch."""
    if patch:
        set_patch(path, patch, "type fixedValue; value @PATCH@;")
    text = path.read_text().replace("format      ascii;", "format      binary;")
    if internal is not None:
        text = re.sub(r"^internalField\s[^;]*;", "internalField   @INTERNAL@;", text, count=1,
                      flags=re.M)
    data = text.encode()
    if internal is not None:
        data = data.replace(b"@INTERNAL@", binary_list(internal))
    if patch:
        data = data.replace(b"@PATCH@", binary_list(values))
    path.write_bytes(data)


# --- missing or unreadable input ---------------------------------------------------------------

@pytest.mark.parametrize("field", ["U", "p", "voidfraction", "Ksl", "Us"])
def test_missing_field(case, field):
    (case / "0" / field).unlink()
    out = run_broken(case)
    assert f'cannot find file "{case.resolve()}/0/{field}"' in out


@pytest.mark.parametrize("path, key", [
    ("constant/channelProperties", "S"),
    ("constant/channelProperties", "drive"),
    ("constant/transportProperties", "nu"),
])
def test_missing_entry(case, path, key):
    remove_entry(case / path, key)
    out = run_broken(case)
    assert f"Entry '{key}' not found in dictionary \"{case.resolve()}/{path}" in out


def test_missing_coeffs(case):
    fc.set_entries(case / "constant" / "channelProperties", drive="pressureGradient")
    text = (case / "constant" / "channelProperties").read_text()
    (case / "constant" / "channelProperties").write_text(
        text.replace("pressureGradientCoeffs", "pressureCoeffs"))
    out = run_broken(case)
    assert "Entry 'pressureGradientCoeffs' not found in dictionary" in out


def test_unknown_drive_lists_choices(case):
    fc.set_entries(case / "constant" / "channelProperties", drive="gravity")
    out = run_broken(case)
    assert "gravity is not in enumeration: 3(slope pressureGradient flowRate)" in out


def test_word_for_number(case):
    fc.set_entries(case / "constant" / "channelProperties", S="steep")
    out = run_broken(case)
    assert "expected scalar value, found on line 19: word 'steep'" in out
    assert "constant/channelProperties.slopeCoeffs.S" in out


def test_missing_channel_properties(case):
    (case / "constant" / "channelProperties").unlink()
    out = run_broken(case)
    assert f'cannot find file "{case.resolve()}/constant/channelProperties"' in out


# --- dictionary entries --------------------------------------------------------------------------

TP, CP, CD = "constant/transportProperties", "constant/channelProperties", "system/controlDict"
ENTRY_CASES = [
    # dictionary, entries set, message
    (TP, {"nu": "-1e-5"}, f"entry 'nu' = -1e-05: {NU_RULE}"),
    (TP, {"nu": "0"}, f"entry 'nu' = 0: {NU_RULE}"),
    (TP, {"nu": "1e-400"}, f"entry 'nu' = 0: {NU_RULE}"),   # underflows to 0 on reading
    (CP, {"voidfractionMin": "0"}, f"entry 'voidfractionMin' = 0: {VFMIN_RULE}"),
    (CP, {"voidfractionMin": "1"}, f"entry 'voidfractionMin' = 1: {VFMIN_RULE}"),
    (CP, {"voidfractionMin": "-0.2"}, f"entry 'voidfractionMin' = -0.2: {VFMIN_RULE}"),
    (CP, {"g": "0"}, f"entry 'g' = 0: {G_RULE}"),
    (CP, {"g": "-9.81"}, f"entry 'g' = -9.81: {G_RULE}"),
    (CP, {"S": "-1e-3"}, f"entry 'S' = -0.001: {S_RULE}"),
    (CP, {"S": "1"}, f"entry 'S' = 1: {S_RULE}"),
    (CP, {"S": "1e30"}, f"entry 'S' = 1e+30: {S_RULE}"),
    (CP, {"flowDirection": "(0 0 0)"}, f"entry 'flowDirection' = (0 0 0): {DIR_RULE}"),
    (CD, {"deltaT": "0"}, "entry 'deltaT' = 0: must be finite and > 0 (the time step [s])"),
    (CD, {"deltaT": "-5"}, "entry 'deltaT' = -5: must be finite and > 0 (the time step [s])"),
    (CD, {"deltaT": "5; adjustTimeStep yes; maxCo 0"},
     "entry 'maxCo' = 0: must be finite and > 0 with adjustTimeStep (the largest Courant number)"),
    (CD, {"deltaT": "5; adjustTimeStep yes; maxDeltaT -1"},
     "entry 'maxDeltaT' = -1: must be finite and > 0 with adjustTimeStep (the largest time step "
     "[s])"),
]


@pytest.mark.parametrize("dictionary, entries, message", ENTRY_CASES)
def test_bad_entry_is_named(case, dictionary, entries, message):
    fc.set_entries(case / dictionary, **entries)
    out = run_broken(case)
    assert "FOAM FATAL IO ERROR" in out
    assert message in out, out[-2000:]
    assert f"file: {case.resolve()}/{dictionary}" in out


INF = '#eval "1e300*1e300"'
NAN = '#eval "0*(1e300*1e300)"'
INF_VECTOR = '#eval "vector(1e300*1e300, 0, 0)"'
NONFINITE_ENTRY_CASES = [
    # dictionary, key, value, drive (None: slope), message as a regular expression
    (TP, "nu", INF, None, re.escape(f"entry 'nu' = inf: {NU_RULE}")),
    (CP, "g", INF, None, re.escape(f"entry 'g' = inf: {G_RULE}")),
    # the sign printed for a NaN is the platform's
    (CP, "S", NAN, None, "entry 'S' = -?nan: " + re.escape(S_RULE)),
    (CP, "flowDirection", INF_VECTOR, None,
     re.escape(f"entry 'flowDirection' = (inf 0 0): {DIR_RULE}")),
    (CP, "gradP", INF_VECTOR, "pressureGradient",
     re.escape("entry 'gradP' = (inf 0 0): must be finite (the kinematic mean pressure "
               "gradient [m/s^2])")),
]


@pytest.mark.parametrize("dictionary, key, value, drive, pattern", NONFINITE_ENTRY_CASES)
def test_nonfinite_entry_is_named(case, monkeypatch, dictionary, key, value, drive, pattern):
    monkeypatch.setenv("FOAM_SIGFPE", "false")
    fc.set_entries(case / dictionary, **{key: value})
    if drive:
        fc.set_entries(case / "constant" / "channelProperties", drive=drive)
    out = run_broken(case)
    assert re.search(pattern, out), out[-2000:]


INF_WORD = '#eval "1e300*1e300"'
FLOW_RATE_CASES = [
    # Ubar, flowDirection, message as a regular expression
    ("-0.01", "(1 0 0)", re.escape(f"entry 'Ubar' = -0.01: {UBAR_RULE}")),
    (INF_WORD, "(1 0 0)", re.escape(f"entry 'Ubar' = inf: {UBAR_RULE}")),
    ('#eval "0*(1e300*1e300)"', "(1 0 0)", "entry 'Ubar' = -?nan: " + re.escape(UBAR_RULE)),
    ("0.01", "(0 0 0)", re.escape(f"entry 'flowDirection' = (0 0 0): {DIR_RULE}")),
    ("0.01", '#eval "vector(0, 1e300*1e300, 0)"',
     re.escape(f"entry 'flowDirection' = (0 inf 0): {DIR_RULE}")),
    ("0.01", "(0 0 1)", re.escape("entry 'flowDirection' = (0 0 1): "
                                  + WALL_RULE.format(normal=1))),
    ("0.01", "(1 0 0.01)", re.escape("entry 'flowDirection' = (1 0 0.01): "
                                     + WALL_RULE.format(normal=0.0099995))),
]


@pytest.mark.parametrize("ubar, direction, pattern", FLOW_RATE_CASES)
def test_bad_flow_rate_entry_is_named(case, monkeypatch, ubar, direction, pattern):
    monkeypatch.setenv("FOAM_SIGFPE", "false")
    flow_rate.set_flow_rate(case, ubar=ubar, direction=direction)
    out = run_broken(case)
    assert "FOAM FATAL IO ERROR" in out
    assert re.search(pattern, out), out[-2000:]
    assert f"file: {case.resolve()}/constant/channelProperties.flowRateCoeffs" in out


def test_flow_rate_missing_entries(case):
    fc.set_entries(case / "constant" / "channelProperties", drive="flowRate")
    out = run_broken(case)
    assert "Entry 'flowRateCoeffs' not found in dictionary" in out
    flow_rate.set_flow_rate(case)
    remove_entry(case / "constant" / "channelProperties", "Ubar")
    out = run_broken(case)
    assert (f"Entry 'Ubar' not found in dictionary \"{case.resolve()}/constant/channelProperties."
            "flowRateCoeffs\"") in out


def write_state(case, body):
    """0/uniform/channelDriveProperties, the state a flowRate run writes, with `body`."""
    path = case / STATE
    path.parent.mkdir(exist_ok=True)
    path.write_text("FoamFile { version 2.0; format ascii; class dictionary; "
                    f"location \"0/uniform\"; object channelDriveProperties; }}\n{body}\n")


def test_flow_rate_bad_restart_gradient(case, monkeypatch):
    """The gradient a flowRate run starts from (written by an earlier run) is checked too."""
    monkeypatch.setenv("FOAM_SIGFPE", "false")
    flow_rate.set_flow_rate(case)
    write_state(case, f"gradP {INF_WORD};")
    out = run_broken(case)
    assert f"entry 'gradP' = inf: {STATE_RULE}" in out, out[-2000:]
    assert f"file: {case.resolve()}/{STATE}" in out
    write_state(case, "gradient 0;")
    out = run_broken(case)
    assert f"Entry 'gradP' not found in dictionary \"{case.resolve()}/{STATE}\"" in out


def test_flow_rate_needs_a_response(case):
    """A U solver that does not solve (maxIter 0) leaves the drive's response at zero."""
    flow_rate.set_flow_rate(case)
    path = case / "system" / "fvSolution"
    text, n = re.subn(r"(\bU\s*\{[^}]*?relTol\s+0;)", r"\1 maxIter 0;", path.read_text(), count=1)
    assert n == 1
    path.write_text(text)
    out = run_broken(case)
    assert ("drive flowRate: the response of the momentum equation to the drive has the bulk "
            "velocity 0 s per m/s^2 at time 5, not > 0: the flow rate cannot be held (check the "
            "solver of U)") in out, out[-2000:]


# --- fields at start-up --------------------------------------------------------------------------

FIELD_CASES = [
    # field, internal values (None: unchanged), (patch, boundary condition) or None, message
    ("voidfraction", [1.0, 1.0, 1.0, 0.0], None,
     f"voidfraction {EPS_RANGE} in 1 of 4 cells at time 0: 0 in cell 3 at {CELL[3]}"),
    ("voidfraction", [1.5, 1.0, 1.0, 0.5], None,
     f"voidfraction {EPS_RANGE} in 1 of 4 cells at time 0: 1.5 in cell 0 at {CELL[0]}"),
    ("voidfraction", None, ("bed", "type fixedValue; value uniform 0;"),
     f"voidfraction {EPS_RANGE} on 1 of 1 faces of patch 'bed' at time 0: 0 on face 0 at "
     f"{BED_FACE}"),
    ("voidfraction", None, ("bed", "type fixedValue; value uniform -1;"),
     f"voidfraction {EPS_RANGE} on 1 of 1 faces of patch 'bed' at time 0: -1 on face 0 at "
     f"{BED_FACE}"),
    ("voidfraction", None, ("top", "type fixedValue; value uniform 1.01;"),
     f"voidfraction {EPS_RANGE} on 1 of 1 faces of patch 'top' at time 0: 1.01 on face 0 at "
     f"{TOP_FACE}"),
    ("Ksl", [0.0, -1.0, -2.0, 0.0], None,
     f"Ksl negative in 2 of 4 cells at time 0: -1 in cell 1 at {CELL[1]}"),
    ("Ksl", None, ("bed", "type fixedValue; value uniform -1;"),
     f"Ksl negative on 1 of 1 faces of patch 'bed' at time 0: -1 on face 0 at {BED_FACE}"),
]


@pytest.mark.parametrize("field, internal, patch, message", FIELD_CASES)
def test_bad_field_value_is_located(case, field, internal, patch, message):
    path = case / "0" / field
    if internal is not None:
        fc.set_internal_field(path, internal)
    if patch:
        set_patch(path, *patch)
    out = run_broken(case)
    assert message in out, out[-2000:]


def test_voidfraction_at_its_limit_to_round_off_is_accepted(case):
    """The coupling's solid-fraction limit fills a cell to 1 - voidfractionMin, which 1 - V_s/V
    can leave a unit in the last place below voidfractionMin (0.0099999999999998979 for
    0.01: a moving bed on cells of 0.25 D stopped there): accepted, as 1 + SMALL is above."""
    fc.set_internal_field(case / "0" / "voidfraction", [1.0, 1.0, 1.0, 0.0099999999999998979])
    run_ok(case)


def test_voidfraction_range_follows_voidfractionMin(case):
    fc.set_entries(case / "constant" / "channelProperties", voidfractionMin=0.5)
    fc.set_internal_field(case / "0" / "voidfraction", [0.4, 1.0, 1.0, 1.0])
    out = run_broken(case)
    assert ("voidfraction out of range [voidfractionMin, 1] = [0.5, 1] in 1 of 4 cells at "
            f"time 0: 0.4 in cell 0 at {CELL[0]}") in out


NAN3 = [np.nan, 0.0, 0.0]
NONFINITE_FIELD_CASES = [
    ("voidfraction", [1.0, 1.0, np.nan, 1.0], None, None,
     f"voidfraction not finite in 1 of 4 cells at time 0: nan in cell 2 at {CELL[2]}"),
    ("Ksl", [0.0, np.inf, 0.0, 0.0], None, None,
     f"Ksl not finite in 1 of 4 cells at time 0: inf in cell 1 at {CELL[1]}"),
    ("p", [0.0, 0.0, 0.0, np.nan], None, None,
     f"p not finite in 1 of 4 cells at time 0: nan in cell 3 at {CELL[3]}"),
    ("U", [[0.0] * 3, NAN3, [0.0] * 3, [0.0] * 3], None, None,
     f"U not finite in 1 of 4 cells at time 0: (nan 0 0) in cell 1 at {CELL[1]}"),
    ("Us", [NAN3] * 4, None, None,
     f"Us not finite in 4 of 4 cells at time 0: (nan 0 0) in cell 0 at {CELL[0]}"),
    ("U", None, "bed", [NAN3],
     f"U not finite on 1 of 1 faces of patch 'bed' at time 0: (nan 0 0) on face 0 at {BED_FACE}"),
    ("Us", None, "top", [[0.0, np.inf, 0.0]],
     f"Us not finite on 1 of 1 faces of patch 'top' at time 0: (0 inf 0) on face 0 at "
     f"{TOP_FACE}"),
    ("voidfraction", None, "bed", [np.nan],
     f"voidfraction not finite on 1 of 1 faces of patch 'bed' at time 0: nan on face 0 at "
     f"{BED_FACE}"),
    ("Ksl", None, "bed", [np.inf],
     f"Ksl not finite on 1 of 1 faces of patch 'bed' at time 0: inf on face 0 at {BED_FACE}"),
]


@pytest.mark.parametrize("field, internal, patch, values, message", NONFINITE_FIELD_CASES)
def test_nonfinite_field_value_is_located(case, field, internal, patch, values, message):
    write_binary_field(case / "0" / field, internal, patch, values)
    out = run_broken(case)
    assert message in out, out[-2000:]


def test_nonfinite_fexplicit(case):
    shutil.copy(case / "0" / "Us", case / "0" / "fExplicit")
    path = case / "0" / "fExplicit"
    text = path.read_text().replace("object      Us;", "object      fExplicit;")
    path.write_text(text.replace("[0 1 -1 0 0 0 0]", "[0 1 -2 0 0 0 0]"))
    write_binary_field(path, [[0.0] * 3, [0.0] * 3, [0.0] * 3, [0.0, 0.0, -np.inf]])
    out = run_broken(case)
    assert (f"fExplicit not finite in 1 of 4 cells at time 0: (0 0 -inf) in cell 3 at {CELL[3]}"
            in out)


@pytest.mark.parametrize("field, dimensions, message", [
    ("Ksl", "[1 -3 -1 0 0 0 0]",
     "field Ksl (0/Ksl) has dimensions [1 -3 -1 0 0 0 0], expected [0 0 -1 0 0 0 0] "
     "(per unit fluid mass, 1/s)"),
    ("p", "[1 -1 -2 0 0 0 0]",
     "field p (0/p) has dimensions [1 -1 -2 0 0 0 0], expected [0 2 -2 0 0 0 0] "
     "(kinematic pressure, m^2/s^2)"),
    ("voidfraction", "[0 1 0 0 0 0 0]",
     "field voidfraction (0/voidfraction) has dimensions [0 1 0 0 0 0 0], expected "
     "[0 0 0 0 0 0 0] (fluid volume fraction)"),
])
def test_field_dimensions(case, field, dimensions, message):
    fc.set_entries(case / "0" / field, dimensions=dimensions)
    out = run_broken(case)
    assert message in out, out[-2000:]


# --- fields during the run -----------------------------------------------------------------------

@pytest.mark.parametrize("field, patch, table, message", [
    ("voidfraction", "top", "((0 1) (5 1) (10 0.001))",
     f"voidfraction {EPS_RANGE} on 1 of 1 faces of patch 'top' at time 10: 0.001 on face 0 at "
     f"{TOP_FACE}"),
    ("Ksl", "bed", "((0 0) (5 0) (10 -1))",
     f"Ksl negative on 1 of 1 faces of patch 'bed' at time 10: -1 on face 0 at {BED_FACE}"),
])
def test_checked_every_time_step(case, field, patch, table, message):
    """A boundary value that turns bad at t = 10 (the time steps are 5 s) stops that step."""
    set_patch(case / "0" / field, patch, f"type uniformFixedValue; uniformValue table {table};")
    out = run_broken(case)
    assert message in out, out[-2000:]
    assert "\nTime = 10\n" in out and "\nTime = 15\n" not in out


def test_parallel_names_the_processor(case):
    """Split across the depth, the top two cells are processor 1's cells 0 and 1."""
    fc.set_internal_field(case / "0" / "voidfraction", [1.0, 1.0, 1.0, 0.001])
    fc.run(["decomposePar"], case)
    code, out = fc.run([fc.solver_path()], case, nprocs=2, check=False)
    assert code != 0
    assert (f"voidfraction {EPS_RANGE} in 1 of 2 cells at time 0: 0.001 in cell 1 of processor 1 "
            f"at {CELL[3]}") in out, out[-2000:]


# --- warnings --------------------------------------------------------------------------------------

def reynolds_line(out):
    m = re.search(r"Clear-fluid laminar estimate: depth H (\S+) m \(largest wall distance\), "
                  r"Reynolds number \|f\| H\^3/\(3 nu\^2\) (\S+)", out)
    assert m, out[:3000]
    return float(m.group(1)), float(m.group(2))


def test_valid_case_has_no_warning(case):
    """The Reynolds number of the template case against g S H^3 / (3 nu^2) from its files."""
    out = run_ok(case)
    warned_by = re.findall(r"--> FOAM Warning :\s*\n\s*From function (.*)", out)
    # (OpenFOAM warns when $PWD is not the directory the test runs the solver in)
    assert all("cwd" in where for where in warned_by), warned_by
    par = fc.case_parameters(case)
    depth, reynolds = reynolds_line(out)
    assert depth == pytest.approx(par["H"], rel=1e-6)
    assert reynolds == pytest.approx(par["gS"] * par["H"] ** 3 / (3 * par["nu"] ** 2), rel=1e-5)


def test_valid_flow_rate_case_has_no_warning(case):
    """The flowRate Reynolds number Ubar H/nu from the case's files."""
    flow_rate.set_flow_rate(case)
    fc.set_entries(case / "system" / "controlDict", endTime=5)
    out = run_ok(case)
    warned_by = re.findall(r"--> FOAM Warning :\s*\n\s*From function (.*)", out)
    assert all("cwd" in where for where in warned_by), warned_by
    m = re.search(r"Clear-fluid laminar estimate: depth H (\S+) m \(largest wall distance\), "
                  r"Reynolds number Ubar H/nu (\S+)", out)
    assert m, out[:3000]
    par = fc.case_parameters(case)
    assert float(m.group(2)) == pytest.approx(flow_rate.UBAR * par["H"] / par["nu"], rel=1e-5)
    assert "Channel drive flowRate: gradP " in out


def test_flow_rate_reynolds_warning(case):
    flow_rate.set_flow_rate(case, ubar=1)
    fc.set_entries(case / "system" / "controlDict", endTime=5)
    out = run_ok(case)
    assert ("the drive gives a clear-fluid laminar Reynolds number U_b H/nu = Ubar H/nu = 1000 "
            "(Ubar 1 m/s, H 0.01 m, nu 1e-05 m^2/s), above 500, where open-channel flow stops "
            "being laminar (Chow 1959); nearbedFoam has no turbulence model") in out


def test_reynolds_warning(case):
    fc.set_entries(case / "constant" / "channelProperties", S=0.5)
    fc.set_entries(case / "system" / "controlDict", endTime=5)
    out = run_ok(case)
    assert ("the drive gives a clear-fluid laminar Reynolds number U_b H/nu = |f| H^3/(3 nu^2) = "
            "16350 (|f| 4.905 m/s^2, H 0.01 m, nu 1e-05 m^2/s), above 500, where open-channel "
            "flow stops being laminar (Chow 1959); nearbedFoam has no turbulence model") in out


def test_drive_normal_to_the_bed_warns(case):
    fc.set_entries(case / "constant" / "channelProperties", flowDirection="(0 0 1)")
    fc.set_entries(case / "system" / "controlDict", endTime=5)
    out = run_ok(case)
    assert ("the drive (0 0 0.00981) has a component normal to wall patch 'bed' (|n & f|/|f| up "
            "to 1): that part drives no flow along the bed and only loads the pressure; give the "
            "drive along the bed") in out
