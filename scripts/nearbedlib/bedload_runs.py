"""Copies and runs of cases/bedload for the studies that run it many times (the Shields sweep,
`nearbed bench accuracy`, `bench stability`'s packed bed, the coupling and skip benchmarks)."""
import math
import os
import shutil
import subprocess

from . import environment

CASE = environment.CASES / "bedload"

# initial states (Allrun -shift, in D: the saved bed moved along the flow by fractions of a
# grain, so that it sits differently against the cells of every mesh), in the order taken
STATE_SHIFTS = (0.0, 0.5, 0.25, 0.75, 0.125, 0.625, 0.375, 0.875,
                0.0625, 0.5625, 0.3125, 0.8125, 0.1875, 0.6875, 0.4375, 0.9375)

# The case's defaults before cells of 1 D (2 D x 2 D x 1 D cells, a DEM step of 1e-5 s, 50 DEM
# steps per fluid step, 5 for the hindered laws, no particle filter: docs/bench_accuracy.md,
# "The former study"). The Shields sweep and the coupling, skip and packed-bed benchmarks were
# measured with them and pass them, so that a new point is comparable with the committed ones.
HINDERED_MODELS = ("ewy", "difelice")


# The cells and filter of the studies measured before the filter on layers became the case's
# defaults: cubes of about 1 D without the filter (`study experiment`'s variants, `bench
# step-cost`'s); options given after these replace them
FORMER_CELLS = ["-mesh", "cubes", "-filter", "0"]


def former_defaults(model=None, couple=True):
    """Allrun's options of the former defaults (without -couple when couple is False)."""
    args = ["-mesh", "8x4x17", "-filter", "0", "-dt", "1e-5"]
    if couple:
        args += ["-couple", "5" if model in HINDERED_MODELS else "50"]
    return args


def run_parameter(case, name):
    """A number of the case's CFD/constant/runParameters as its Allrun wrote it (NaN if none):
    e.g. the coupling interval Allrun chose for the model where -couple was not given."""
    path = os.path.join(case or "", "CFD", "constant", "runParameters")
    if not case or not os.path.isfile(path):
        return math.nan
    with open(path) as f:
        for line in f:
            words = line.replace(";", " ").split()
            if len(words) >= 2 and words[0] == name:
                return float(words[1])
    return math.nan


# what a run writes into the case (Allrun, the solver, `nearbed transport`): left out of a copy,
# so that a copy of a case that has been run starts afresh from the saved bed
RUN_OUTPUTS = ("processor*", "postProcessing", "[1-9]*", "0.[0-9]*", "post", "restart", "VTK",
               "transport.csv", "transport.json", "transport*.png", "transport_experiments.csv",
               "log.*", "Allrun.*")


def copy_case_files(dest, source=CASE):
    """The case's files without a run's outputs copied onto dest (what else dest holds stays)."""
    shutil.copytree(source, dest, ignore=shutil.ignore_patterns(*RUN_OUTPUTS),
                    dirs_exist_ok=True)
    return dest


def fresh_copy(dest, source=CASE):
    """A copy of the bedload case at dest (replacing what is there) without a run's outputs."""
    shutil.rmtree(dest, ignore_errors=True)
    return copy_case_files(dest, source)


def allrun_environment():
    """The environment of an Allrun: OpenFOAM's, and this build's programs (nearbed,
    nearbedFoam) first on PATH, as Allrun calls them by name."""
    env = environment.run_environment(openfoam=True)
    env["PATH"] = str(environment.build_dir() / "bin") + os.pathsep + env.get("PATH", "")
    return env


def run_allrun(case, args, log=None, timeout=None, check=False):
    """Run case/Allrun with args; its output goes to the file log (or is captured). Returns the
    CompletedProcess; with check, a failed run (captured output) raises RuntimeError with the
    tail of its output, else the caller says what a failure means."""
    cmd = [os.path.join(case, "Allrun")] + [str(a) for a in args]
    if log is None:
        out = subprocess.run(cmd, env=allrun_environment(), stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT, universal_newlines=True,
                             errors="replace", timeout=timeout)
        if check and out.returncode != 0:
            raise RuntimeError(f"{case}: Allrun failed ({out.returncode}):\n{out.stdout[-3000:]}")
        return out
    with open(log, "w") as out:
        return subprocess.run(cmd, env=allrun_environment(), stdout=out,
                              stderr=subprocess.STDOUT, timeout=timeout)
