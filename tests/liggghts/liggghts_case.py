"""Run LIGGGHTS input scripts for the tests and read what they dump.

The binary and the MPI launcher are found as scripts/nearbedlib/environment.py says (ctest sets
NEARBED_LIGGGHTS and NEARBED_MPIEXEC to those of the build); the driver that runs a script as the
coupling does (input_update_driver.cpp) is $NEARBED_INPUT_UPDATE_DRIVER, else the build's.
"""
import os
import subprocess
import sys
import textwrap

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
from nearbedlib import environment, liggghts_input  # noqa: E402
from nearbedlib.lammps_dump import read_dump  # noqa: E402,F401  (re-exported for the tests)

# A box of the given size with the granular atom style and no contacts: the particles only feel
# what the fixes of the test apply, so the expected forces are known in closed form.
HEADER = liggghts_input.PREAMBLE + """\
processors {processors}
region box block {xlo} {xhi} {ylo} {yhi} {zlo} {zhi} units box
create_box 1 box
neighbor {skin} {neighbor}
pair_style none
"""


def liggghts_exe():
    """The nearbed LIGGGHTS (raises environment.NotFoundError, a RuntimeError, if missing)."""
    return str(environment.program("liggghts"))


def input_update_driver():
    """The driver of input_update_driver.cpp (raises environment.NotFoundError if missing)."""
    path = os.environ.get("NEARBED_INPUT_UPDATE_DRIVER") or str(
        environment.build_dir() / "tests" / "nearbed_input_update_driver")
    if not os.path.isfile(path):
        raise environment.NotFoundError(f"the input-update driver {path} does not exist; build "
                                        "nearbed (bash scripts/build.sh)")
    return path


def header(box, boundary="p p f", skin=1e-4, processors="* * *", neighbor="bin"):
    """The HEADER for a box; neighbor nsq for a box much longer than the skin (no bins)."""
    xlo, xhi, ylo, yhi, zlo, zhi = box
    return HEADER.format(boundary=boundary, processors=processors, skin=skin, neighbor=neighbor,
                         xlo=xlo, xhi=xhi, ylo=ylo, yhi=yhi, zlo=zlo, zhi=zhi)


def run(script, workdir, nprocs=1, name="in.test", check=True, timeout=240, driver=False):
    """Write the script to workdir and run it; returns the CompletedProcess. With `driver`, the
    script runs through input_update_driver() (its lines `input_update begin|end ID`)."""
    workdir = str(workdir)
    path = os.path.join(workdir, name)
    with open(path, "w") as f:
        f.write(textwrap.dedent(script))
    if driver:
        command = [input_update_driver(), name, "-echo", "none", "-log", "log." + name]
    else:
        command = [liggghts_exe(), "-echo", "none", "-log", "log." + name, "-in", name]
    cmd = environment.mpi_command(command, nprocs)
    proc = subprocess.run(cmd, cwd=workdir, env=environment.run_environment(),
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          universal_newlines=True, errors="replace", timeout=timeout)
    if check and proc.returncode != 0:
        raise AssertionError("liggghts failed (%d):\n%s" % (proc.returncode, proc.stdout[-3000:]))
    return proc


def dump_line(every, path, columns):
    """A dump custom command whose values keep full double precision."""
    fmt = " ".join(["%d"] + ["%.17g"] * (len(columns) - 1))
    return ("dump nbdump all custom {every} {path} {cols}\n"
            "dump_modify nbdump sort id format \"{fmt}\"\n").format(
                every=every, path=path, cols=" ".join(columns), fmt=fmt)
