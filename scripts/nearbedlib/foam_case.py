"""Set up, run and read the OpenFOAM open-channel case of nearbed.

Helpers of the nearbedFoam tests (tests/foam), the benchmark (`nearbed bench foam`) and
`nearbed profile`.  Fields are read and written in OpenFOAM's ASCII format (a binary or
compressed field is refused with what to do); the template case is cases/open_channel/CFD.
"""

import os
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np

from . import environment, records
from .channel import half_poiseuille

TEMPLATE = environment.CASES / "open_channel" / "CFD"


class FieldError(records.RecordError):
    """A field or dictionary file that cannot be read; the message names the file, what is
    wrong and what to do."""


# what a field of each kind holds per cell
COMPONENTS = {"scalar": 1, "vector": 3, "sphericalTensor": 1, "symmTensor": 6, "tensor": 9}
ASCII_ADVICE = ("nearbed reads ASCII fields: set writeFormat ascii and writeCompression off in "
                "system/controlDict and run foamFormatConvert in the case")


class FoamRunError(RuntimeError):
    """An OpenFOAM application exited non-zero; carries its output."""

    def __init__(self, cmd, returncode, output):
        super().__init__(f"{' '.join(cmd)} exited {returncode}\n{output[-4000:]}")
        self.returncode = returncode
        self.output = output


def solver_path(name="nearbedFoam"):
    """nearbedFoam of the build (see environment.py); any other solver from PATH."""
    if name == "nearbedFoam":
        return str(environment.program(name))
    found = shutil.which(name)
    if not found:
        raise environment.NotFoundError(f"{name} not found on PATH: install openfoam "
                                        "(bash scripts/install_deps.sh)")
    return found


def run(cmd, case, log=None, nprocs=1, check=True):
    """Run an OpenFOAM command in `case`; with nprocs > 1 under mpirun with -parallel.

    Returns (returncode, output).  Output also goes to case/log.<app> (or `log`).
    """
    app = Path(str(cmd[0])).name
    if nprocs > 1:
        cmd = environment.mpi_command(list(cmd) + ["-parallel"], nprocs)
    cmd = [str(c) for c in cmd]
    proc = subprocess.run(cmd, cwd=case, env=environment.run_environment(openfoam=True),
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    name = log or "log." + app
    (Path(case) / name).write_text(proc.stdout)
    if check and proc.returncode != 0:
        raise FoamRunError(cmd, proc.returncode, proc.stdout)
    return proc.returncode, proc.stdout


def set_entries(path, **entries):
    """Replace top-level `key value;` lines of a dictionary (first occurrence, kept aligned)."""
    path = Path(path)
    text = path.read_text()
    for key, value in entries.items():
        pattern = re.compile(rf"^(\s*{re.escape(key)}\s+)[^;]*;", re.M)
        text, n = pattern.subn(lambda m: m.group(1) + str(value) + ";", text, count=1)
        if n != 1:
            raise KeyError(f"{key} not found in {path}")
    path.write_text(text)


def foam_value(x):
    """A scalar or vector in OpenFOAM syntax, written to round-trip."""
    x = np.asarray(x, dtype=float)
    if x.ndim == 0:
        return repr(float(x))
    return "(" + " ".join(repr(float(v)) for v in x) + ")"


def set_internal_field(path, values):
    """Set internalField of a field file to `values` (one scalar or vector per cell)."""
    values = np.asarray(values, dtype=float)
    kind = "scalar" if values.ndim == 1 else "vector"
    body = "\n".join(foam_value(v) for v in values)
    new = f"internalField   nonuniform List<{kind}>\n{len(values)}\n(\n{body}\n)\n;"
    path = Path(path)
    text, n = re.subn(r"^internalField\s[^;]*;", lambda m: new, path.read_text(), count=1,
                      flags=re.M)
    if n != 1:
        raise KeyError(f"internalField not found in {path}")
    path.write_text(text)


def read_ascii(path):
    """The text of an ASCII OpenFOAM file; FieldError when it is missing, binary or compressed
    (only path.gz exists)."""
    path = str(path)
    if not os.path.isfile(path):
        if os.path.isfile(path + ".gz"):
            raise FieldError(f"{path}.gz: compressed (writeCompression on in "
                             f"system/controlDict); {ASCII_ADVICE}")
        raise FieldError(f"{path} not found")
    with open(path, "rb") as f:
        raw = f.read()
    if re.search(rb"\bFoamFile\s*\{[^}]*\bformat\s+binary\s*;", raw):
        raise FieldError(f"{path}: binary format (writeFormat binary in system/controlDict); "
                         f"{ASCII_ADVICE}")
    return raw.decode(errors="replace")


def read_internal_field(path, ncells=None):
    """internalField of an ASCII field file as an array: (n,) scalars or (n, 3) vectors.

    Raises FieldError for a file that is missing, binary or compressed, and for a value that
    is not a finite number (naming its line, cell and component)."""
    text = read_ascii(path)
    m = re.search(r"^internalField\s+uniform\s+([^;]+);", text, re.M)
    if m:
        if ncells is None:
            raise FieldError(f"{path}: uniform internalField, expected one value per cell")
        line = text.count("\n", 0, m.start(1)) + 1
        try:
            val = np.array([records.number(path, line, "internalField", v)
                            for v in m.group(1).strip("() ").split()])
        except records.RecordError as err:
            raise FieldError(str(err)) from None
        return np.tile(val, (ncells, 1)).squeeze()
    m = re.search(r"^internalField\s+nonuniform\s+List<(\w+)>\s*(\d+)\s*\(", text, re.M)
    if not m:
        raise FieldError(f"{path}: no internalField")
    kind, n = m.group(1), int(m.group(2))
    if kind not in COMPONENTS:
        raise FieldError(f"{path}: internalField is a List<{kind}>, expected one of "
                         f"{', '.join(COMPONENTS)}")
    depth, end = 1, m.end()
    brackets = re.compile(r"[()]")
    while depth:        # the list's closing parenthesis (short lists sit on one line)
        found = brackets.search(text, end)
        if found is None:
            raise FieldError(f"{path}: the list of internalField does not end (no closing "
                             f"parenthesis)")
        end = found.end()
        depth += 1 if text[end - 1] == "(" else -1
    body = text[m.end():end - 1]
    ncomp = COMPONENTS[kind]
    try:
        nums = np.array(body.replace("(", " ").replace(")", " ").split(), dtype=float)
    except ValueError:
        nums = None
    if nums is None or nums.size != n * ncomp or not np.isfinite(nums).all():
        _check_values(path, text.count("\n", 0, m.end()) + 1, body, kind, n)
    return nums.reshape(n, -1).squeeze() if kind != "scalar" else nums


def _check_values(path, first_line, body, kind, n):
    """Name the first value of a list that is not a finite number (the line from first_line,
    where the list opens), else its wrong count."""
    ncomp = COMPONENTS[kind]
    k = 0
    for offset, row in enumerate(body.split("\n")):
        for value in row.replace("(", " ").replace(")", " ").split():
            cell, comp = divmod(k, ncomp)
            where = f"cell {cell}" + ("" if ncomp == 1 else f", component {'xyz'[comp]}"
                                      if kind == "vector" else f", component {comp}")
            try:
                records.number(path, first_line + offset, where, value)
            except records.RecordError as err:
                raise FieldError(str(err)) from None
            k += 1
    raise FieldError(f"{path}: internalField has {k} values, its List<{kind}> of {n} needs "
                     f"{n * ncomp}")


def latest_time(case):
    """Name of the latest time directory of a (reconstructed or serial) case."""
    times = []
    for d in Path(case).iterdir():
        try:
            times.append((float(d.name), d.name))
        except ValueError:
            pass
    return max(times)[1]


def channel_case(dest, nz, nx=1, ny=1, lx=None, ly=None, h=None, template=TEMPLATE):
    """Copy the open-channel case to `dest`, set the mesh and run blockMesh. Returns dest."""
    dest = Path(dest)
    if dest.exists():
        shutil.rmtree(dest)
    shutil.copytree(template, dest)
    geometry = {"nx": nx, "ny": ny, "nz": nz}
    for key, val in (("Lx", lx), ("Ly", ly), ("H", h)):
        if val is not None:
            geometry[key] = repr(float(val))
    set_entries(dest / "system" / "blockMeshDict", **geometry)
    run(["blockMesh"], dest)
    return dest


def case_parameters(case):
    """Depth H, viscosity nu and driving acceleration g*S of a channel case (from its files)."""
    def entry(path, key):
        text = read_ascii(path)
        m = re.search(rf"^\s*{key}\s+([^;]+);", text, re.M)
        if not m:
            raise FieldError(f"{path}: no entry {key}")
        try:
            return records.number(path, text.count("\n", 0, m.start()) + 1, f"entry {key}",
                                  m.group(1).split()[-1])
        except records.RecordError as err:
            raise FieldError(str(err)) from None
    case = Path(case)
    return {
        "H": entry(case / "system" / "blockMeshDict", "H"),
        "nz": int(entry(case / "system" / "blockMeshDict", "nz")),
        "nu": entry(case / "constant" / "transportProperties", "nu"),
        "gS": entry(case / "constant" / "channelProperties", "g")
        * entry(case / "constant" / "channelProperties", "S"),
    }


def cell_centres_z(nz, h):
    """Heights of the cell centres of a uniform grid of nz cells over depth h."""
    return (np.arange(nz) + 0.5) * (h / nz)


def depth_profile(u, nx=1, ny=1, nz=None):
    """Average a blockMesh field (x fastest, then y, then z) over x and y: one value per layer."""
    u = np.asarray(u)
    nz = nz or len(u) // (nx * ny)
    return u.reshape(nz, ny * nx, *u.shape[1:]).mean(axis=1)


PIMPLE_TURBULENCE = """FoamFile { version 2.0; format ascii; class dictionary; object turbulenceProperties; }
simulationType  laminar;
laminar { laminarModel Stokes; }
"""

PIMPLE_FV_OPTIONS = """FoamFile {{ version 2.0; format ascii; class dictionary; object fvOptions; }}
slope
{{
    type            vectorSemiImplicitSource;
    selectionMode   all;
    volumeMode      specific;
    injectionRateSuSp
    {{
        U           ({force} 0);
    }}
}}
"""


def make_pimple_case(case):
    """Turn a clear-fluid nearbedFoam channel case into the same problem for pimpleFoam.

    Laminar Stokes model; the slope force g S along x as a uniform explicit source, written
    as the same double that nearbedFoam forms (g*S*(1 0 0)).
    """
    case = Path(case)
    g_s = case_parameters(case)["gS"]
    (case / "constant" / "turbulenceProperties").write_text(PIMPLE_TURBULENCE)
    (case / "system" / "fvOptions").write_text(
        PIMPLE_FV_OPTIONS.format(force=foam_value([g_s, 0.0, 0.0])))
    set_entries(case / "system" / "controlDict", application="pimpleFoam")
    return case


def profile_report(case, nx=None, ny=None):
    """Depth profile of the latest time of a channel case against the clear-fluid profile."""
    case = Path(case)
    par = case_parameters(case)
    text = (case / "system" / "blockMeshDict").read_text()
    nx = nx or int(re.search(r"^nx\s+(\d+);", text, re.M).group(1))
    ny = ny or int(re.search(r"^ny\s+(\d+);", text, re.M).group(1))
    time = latest_time(case)
    u = read_internal_field(case / time / "U", ncells=nx * ny * par["nz"])
    ux = depth_profile(np.atleast_2d(u)[:, 0] if u.ndim > 1 else u, nx, ny, par["nz"])
    z = cell_centres_z(par["nz"], par["H"])
    ua = half_poiseuille(z, par["gS"], par["nu"], par["H"])
    lines = [f"time {time}: {par['nz']} cells over H = {par['H']} m",
             f"{'z [m]':>12} {'u_x [m/s]':>14} {'half-Poiseuille':>16}"]
    lines += [f"{zi:12.5e} {ui:14.7e} {uai:16.7e}" for zi, ui, uai in zip(z, ux, ua)]
    err = np.sqrt(np.mean((ux - ua) ** 2) / np.mean(ua ** 2))
    lines.append(f"L2 relative difference from half-Poiseuille: {err:.3e}"
                 " (the analytic profile holds for clear fluid only)")
    return "\n".join(lines)
