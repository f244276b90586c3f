"""Every number `nearbed transport` reads is a finite number, or the command stops with a message
naming the file, the line (from 1) and the column, exits non-zero and writes nothing: the
particle dump, the coupling record, the drive's gradP.dat, the OpenFOAM fields and the
'nearbed:' line of the LIGGGHTS log (on the synthetic case of tests/python/synthetic_bedload.py).
A binary or compressed field stops `nearbed transport`, `nearbed channel-init` and `nearbed
profile` with what to do instead of a traceback."""
import gzip
import shutil
import struct
import subprocess
import sys

import numpy as np
import pytest

import synthetic_bedload as sb
from nearbedlib import bedload_case, cli, environment, foam_case, lammps_dump

NEARBED = [sys.executable, str(environment.REPO / "scripts" / "nearbed")]
NONFINITE = ", expected a finite number: the run that wrote it went wrong there (see its log); " \
    "run it again"
ASCII = ("nearbed reads ASCII fields: set writeFormat ascii and writeCompression off in "
         "system/controlDict and run foamFormatConvert in the case")
DUMP = "DEM/post/particles.dump"
RECORD = "CFD/postProcessing/coupling/0/coupling.dat"
COLUMNS = "id type radius x y z vx vy vz".split()


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    """120 frames, the transient to frame 20, fields at 0.0595, 0.08925 and 0.119 s."""
    case = tmp_path_factory.mktemp("records") / "bedload"
    sb.make_case(case, nframes=120, steady_start=20)
    return case


def copy_of(case, tmp_path):
    dest = tmp_path / "bedload"
    shutil.copytree(case, dest)
    return dest


def refused(case, message, command_line=False):
    """The command stops with `message` and writes nothing; with command_line, run as a user
    does: exit 1, the message on stderr."""
    if command_line:
        proc = subprocess.run(NEARBED + ["transport", str(case)], capture_output=True, text=True)
        assert (proc.returncode, proc.stderr) == (1, f"nearbed transport: {message}\n")
        assert proc.stdout == ""
    else:
        with pytest.raises(SystemExit) as err:
            cli.main(["transport", str(case)])
        assert str(err.value) == f"nearbed transport: {message}"
    assert not list(case.glob("transport*"))


def replace_value(path, line, column, value):
    """Put `value` in place of the column-th value of line `line` (from 1) of a file."""
    lines = path.read_text().splitlines(keepends=True)
    words = lines[line - 1].split()
    words[column] = value
    lines[line - 1] = " ".join(words) + "\n"
    path.write_text("".join(lines))


def atom_line(case, frame, grain):
    """Line number (from 1) of the `grain`-th atom line of `frame` in the dump."""
    starts = [k + 1 for k, text in enumerate((case / DUMP).read_text().splitlines())
              if text.startswith("ITEM: ATOMS")]
    return starts[frame] + grain + 1


# ----------------------------------------------------------------------------- the dump

@pytest.mark.parametrize("value", ["nan", "inf", "-inf", "NaN", "1e999"])
def test_a_nonfinite_velocity_in_the_dump(small, tmp_path, value):
    """The example of the issue: one grain's velocity of a mid-record frame is not finite."""
    case = copy_of(small, tmp_path)
    grain = len(sb.GRAINS) - 1                  # a grain of the moving top layer
    line = atom_line(case, 60, grain)
    replace_value(case / DUMP, line, COLUMNS.index("vx"), value)
    refused(case, f"{case / DUMP}: line {line}, column vx: {value}{NONFINITE}",
            command_line=value == "nan")


@pytest.mark.parametrize("column", COLUMNS)
def test_every_column_of_the_dump(small, tmp_path, column):
    """Also the columns q does not use: a record that holds a nan went wrong somewhere."""
    case = copy_of(small, tmp_path)
    line = atom_line(case, 3, 7)
    replace_value(case / DUMP, line, COLUMNS.index(column), "nan")
    refused(case, f"{case / DUMP}: line {line}, column {column}: nan{NONFINITE}")


def test_a_malformed_number_in_the_dump(small, tmp_path):
    """A token that is not a number is named as such, with its column (it used to be reported
    as a wrong count of values)."""
    case = copy_of(small, tmp_path)
    line = atom_line(case, 0, 5)
    replace_value(case / DUMP, line, COLUMNS.index("z"), "0.0.5")
    refused(case, f"{case / DUMP}: line {line}, column z: '0.0.5' is not a number")


def test_a_dump_cut_inside_its_last_line(small, tmp_path):
    """A run stopped while writing: the last line lacks its end, so its last number may be cut
    short too; the frame is left out with a warning."""
    case = copy_of(small, tmp_path)
    text = (case / DUMP).read_text()
    (case / DUMP).write_text(text[:-4])         # '... 0 0\n' -> '... 0'
    res = bedload_case.analyse(str(case))
    assert len(res.t) == 119
    assert res.warnings == [f"{case / DUMP}: ends inside frame 119 (timestep 11900): 249 of "
                            f"250 atom lines; that frame is left out"]


def write_dump(path, rows, natoms=None):
    path.write_text(f"ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n{natoms or len(rows)}\n"
                    "ITEM: BOX BOUNDS pp pp ff\n0 1\n0 1\n0 1\nITEM: ATOMS id vx\n"
                    + "".join(f"{i} {v}\n" for i, v in rows))


def test_the_dump_reader(tmp_path):
    """The reader itself: nan refused by default, kept with finite=False (the stability
    benchmark classifies a diverged run by it); a negative atom count refused."""
    path = tmp_path / "dump"
    write_dump(path, [(1, 0.5), (2, "nan")])
    with pytest.raises(lammps_dump.DumpError) as err:
        lammps_dump.read_dump(path)
    assert str(err.value) == f"{path}: line 11, column vx: nan{NONFINITE}"
    (_, frame), = lammps_dump.read_dump(path, finite=False)
    assert frame["vx"][0] == 0.5 and np.isnan(frame["vx"][1])
    write_dump(path, [], natoms=-2)
    with pytest.raises(lammps_dump.DumpError) as err:
        lammps_dump.read_dump(path)
    assert str(err.value) == f"{path}: line 4: -2 atoms, expected a count >= 0"


# ----------------------------------------------------------------------- the coupling record

def record_line(case, time):
    """Line number (from 1) of the record's line at `time`."""
    for k, text in enumerate((case / RECORD).read_text().splitlines(), start=1):
        if not text.startswith("#") and abs(float(text.split()[0]) - time) < 1e-9:
            return k
    raise AssertionError(time)


RECORD_COLUMNS = "time particles impulse_x impulse_y impulse_z fluid_x fluid_y fluid_z".split()


@pytest.mark.parametrize("column", ["impulse_x", "time", "fluid_z"])
def test_a_nonfinite_value_in_the_coupling_record(small, tmp_path, column):
    case = copy_of(small, tmp_path)
    line = record_line(case, 0.05)
    replace_value(case / RECORD, line, RECORD_COLUMNS.index(column), "nan")
    refused(case, f"{case / RECORD}: line {line}, column {column}: nan{NONFINITE}")


def test_the_last_line_of_the_record_is_checked_too(small, tmp_path):
    """A complete last line (it ends the line) with a nan is refused, not taken as cut."""
    case = copy_of(small, tmp_path)
    line = len((case / RECORD).read_text().splitlines())
    replace_value(case / RECORD, line, RECORD_COLUMNS.index("impulse_x"), "-inf")
    refused(case, f"{case / RECORD}: line {line}, column impulse_x: -inf{NONFINITE}")
    replace_value(case / RECORD, line, RECORD_COLUMNS.index("impulse_x"), "3e-7x")
    refused(case, f"{case / RECORD}: line {line}, column impulse_x: '3e-7x' is not a number")


def test_a_record_cut_inside_its_last_number(small, tmp_path):
    """The last line without its end of line is left out even when its values parse: its last
    number may be cut short."""
    case = copy_of(small, tmp_path)
    text = (case / RECORD).read_text()
    (case / RECORD).write_text(text + "0.13 250 3.9e-07 0 0 -3.9e-07 0 0")
    res = bedload_case.analyse(str(case))
    assert res.warnings == [f"{case / RECORD}: the last line is incomplete; it is left out"]


# ------------------------------------------------------------------ the drive's gradP.dat

GRADIENT = "CFD/postProcessing/channelDrive/0/gradP.dat"


def write_gradient_log(case, grads, end="\n"):
    path = case / GRADIENT
    path.parent.mkdir(parents=True)
    lines = ["# Channel drive flowRate: f = -gradP flowDirection, Ubar the superficial bulk "
             "velocity",
             "# Time\tgradP [m/s^2]\tUbar [m/s]\tUbar before the last correction [m/s]"]
    lines += [f"{0.01 * (k + 1):g}\t{g}\t0.01\t0.01" for k, g in enumerate(grads)]
    path.write_text("\n".join(lines) + end)


@pytest.mark.parametrize("value, what", [("nan", f"nan{NONFINITE}"),
                                         ("-0.2.", "'-0.2.' is not a number")])
def test_a_bad_gradient(small, tmp_path, value, what):
    case = copy_of(small, tmp_path)
    write_gradient_log(case, [-0.2] * 5 + [value] + [-0.2] * 6)
    refused(case, f"{case / GRADIENT}: line 8, column gradP [m/s^2]: {what}")


def test_a_gradient_log_cut_inside_its_last_line(small, tmp_path):
    """The cut last line is left out: the mean is that of the others (it would be -9 else)."""
    case = copy_of(small, tmp_path)
    write_gradient_log(case, [-0.2] * 11 + ["-9"], end="")
    res = bedload_case.analyse(str(case))
    assert res.summary["drive_acceleration"] == pytest.approx(0.2, rel=1e-12)
    assert res.warnings == [f"{case / GRADIENT}: the last line is incomplete; it is left out"]


# -------------------------------------------------------------------------- the fields

def field_line(path, cell):
    """Line number (from 1) of the value of `cell` in a nonuniform field of one value a line."""
    lines = path.read_text().splitlines()
    return lines.index("(", lines.index(f"{len(sb.cell_centres())}")) + 2 + cell


@pytest.mark.parametrize("name, cell, where, value", [
    ("0.119/U", 17, "cell 17, component x", "(nan 0.0 0.0)"),
    ("0.119/U", 0, "cell 0, component z", "(0.1 0.0 inf)"),
    ("0.08925/voidfraction", 159, "cell 159", "nan"),
    ("0/C", 3, "cell 3, component y", "(0.1 NaN 0.0)")])
def test_a_nonfinite_field_value(small, tmp_path, name, cell, where, value):
    case = copy_of(small, tmp_path)
    path = case / "CFD" / name
    line = field_line(path, cell)
    lines = path.read_text().splitlines(keepends=True)
    lines[line - 1] = value + "\n"
    path.write_text("".join(lines))
    bad = [v for v in value.strip("()").split() if v.lower() in ("nan", "inf")][0]
    refused(case, f"{path}: line {line}, {where}: {bad}{NONFINITE}")


def test_a_malformed_or_short_field(small, tmp_path):
    case = copy_of(small, tmp_path)
    path = case / "CFD" / "0.119" / "voidfraction"
    text = path.read_text()
    line = field_line(path, 42)
    lines = text.splitlines(keepends=True)
    path.write_text("".join(lines[:line - 1] + ["1.0e\n"] + lines[line:]))
    refused(case, f"{path}: line {line}, cell 42: '1.0e' is not a number")
    path.write_text("".join(lines[:line - 1] + lines[line:]))
    refused(case, f"{path}: internalField has 159 values, its List<scalar> of 160 needs 160")
    path.write_text(text.replace("nonuniform List<scalar> \n160\n", "uniform nan;\n//"))
    line = path.read_text().splitlines().index("internalField   uniform nan;") + 1
    refused(case, f"{path}: line {line}, internalField: nan{NONFINITE}")


def binary_field(path):
    """A vector field rewritten as OpenFOAM writes it with writeFormat binary (postProcess
    -func writeCellCentres does so for 0/C): the header in text, the list as raw doubles."""
    text = path.read_text()
    head = text[:text.index("internalField")].replace(
        "format      ascii;", 'format      binary;\n    arch        "LSB;label=32;scalar=64";')
    values = foam_case.read_internal_field(path)
    path.write_bytes(head.encode() + f"internalField   nonuniform List<vector> \n"
                                     f"{len(values)}\n(".encode()
                     + struct.pack(f"<{values.size}d", *values.ravel()) + b")\n;\n")


def test_a_compressed_field(small, tmp_path):
    case = copy_of(small, tmp_path)
    for d in ("0.0595", "0.08925", "0.119"):
        path = case / "CFD" / d / "U"
        (path.parent / "U.gz").write_bytes(gzip.compress(path.read_bytes()))
        path.unlink()
    refused(case, f"{case}/CFD/0.0595/U.gz: compressed (writeCompression on in "
                  f"system/controlDict); {ASCII}")


# ------------------------------------------------------------------------ channel-init, profile

def channel_init(case):
    return subprocess.run(NEARBED + ["channel-init", str(case), "--f", "0.2", "--zbed", "0.005",
                                     "--top", "0.02"], capture_output=True, text=True)


def test_channel_init_on_binary_and_compressed_cell_centres(small, tmp_path):
    """`writeFormat binary` in system/controlDict makes postProcess write 0/C in binary; so
    does a compressed one: the command says what to do and leaves 0/U as it was."""
    cfd = copy_of(small, tmp_path) / "CFD"
    (cfd / "constant").mkdir()
    (cfd / "constant" / "transportProperties").write_text("nu              1e-4;\n")
    u = cfd / "0" / "U"
    before = u.read_text()
    proc = channel_init(cfd)
    assert proc.returncode == 0, proc.stderr          # the intact case works
    u.write_text(before)
    binary_field(cfd / "0" / "C")
    proc = channel_init(cfd)
    assert (proc.returncode, proc.stderr) == (
        1, f"nearbed channel-init: {cfd}/0/C: binary format (writeFormat binary in "
           f"system/controlDict); {ASCII}\n")
    (cfd / "0" / "C").rename(cfd / "0" / "C.gz")
    proc = channel_init(cfd)
    assert (proc.returncode, proc.stderr) == (
        1, f"nearbed channel-init: {cfd}/0/C.gz: compressed (writeCompression on in "
           f"system/controlDict); {ASCII}\n")
    (cfd / "0" / "C.gz").unlink()
    proc = channel_init(cfd)
    assert (proc.returncode, proc.stderr) == (
        1, f"nearbed channel-init: {cfd}/0/C missing: run 'postProcess -func writeCellCentres "
           f"-time 0' in {cfd} first\n")
    assert u.read_text() == before


def test_profile_of_a_binary_field(tmp_path):
    """`nearbed profile` of the open-channel case whose latest U is binary."""
    case = tmp_path / "open_channel"
    shutil.copytree(environment.CASES / "open_channel" / "CFD", case)
    (case / "1").mkdir()
    (case / "1" / "U").write_text(sb.foam_file("volVectorField", "U", np.zeros((4, 3))))
    binary_field(case / "1" / "U")
    proc = subprocess.run(NEARBED + ["profile", str(case)], capture_output=True, text=True)
    assert (proc.returncode, proc.stderr) == (
        1, f"nearbed profile: {case}/1/U: binary format (writeFormat binary in "
           f"system/controlDict); {ASCII}\n")


# ---------------------------------------------------------------------------- the log

@pytest.mark.parametrize("old, new, message", [
    ("gradP=-0.2", "gradP=nan", "nearbed: gradP=nan is not a finite number: check the variables "
                                "the input script prints there"),
    ("D=0.001", "D=inf", "nearbed: D=inf is not a finite number: check the variables the input "
                         "script prints there"),
    ("zfloor=0.0", "zfloor=0.0 tstart=1s", "nearbed: tstart=1s is not a number")])
def test_a_bad_number_on_the_nearbed_line(small, tmp_path, old, new, message):
    case = copy_of(small, tmp_path)
    log = case / "DEM" / "log.liggghts"
    assert old in log.read_text()
    log.write_text(log.read_text().replace(old, new))
    refused(case, f"{log}: line 2: {message}")


def test_other_values_of_the_nearbed_line_stay_text(small, tmp_path):
    """A key nearbed does not use may hold anything, nan too; it is kept as text, so the
    summary holds no NaN."""
    case = copy_of(small, tmp_path)
    log = case / "DEM" / "log.liggghts"
    log.write_text(log.read_text().replace("model=A2", "model=nan"))
    p = bedload_case.read_parameters(str(log), bedload_case.COUPLED_KEYS)
    assert p["model"] == "nan" and p["D"] == sb.D
