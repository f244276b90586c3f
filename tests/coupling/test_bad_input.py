"""Every bad input of the coupled solver stops it with a message that names what is wrong
(the entry, the value, the particle), before any step is taken."""
import os
import re
import shutil
import subprocess

import pytest

from nearbedlib import coupled_case as cc
from nearbedlib import environment

ONE = cc.particle_lines([(0.005, 0.0025, 0.005)], 1e-3, 2500.0)


def edit(path, pattern, repl):
    with open(path) as f:
        text = f.read()
    new = re.sub(pattern, repl, text, flags=re.M)
    assert new != text, (path, pattern)
    with open(path, "w") as f:
        f.write(new)


def coupling_file(case):
    return os.path.join(case, "CFD", "constant", "couplingProperties")


def dem_file(case):
    return os.path.join(case, "DEM", "in.coupled")


def add_entries(case, text):
    with open(coupling_file(case), "a") as f:
        f.write(text)


def bed_coupled(case):
    """The fix reads the bed elevation from the fluid side (model A2, bed coupled)."""
    edit(dem_file(case), r"model standard (.*) fluid coupled", r"model A2 \1 fluid coupled bed coupled")


def read_data(case, atoms, velocities=()):
    """The DEM script reads its box and atoms (id type diameter density x y z) from bed.data."""
    text = ("LAMMPS data file\n\n%d atoms\n1 atom types\n\n0 0.01 xlo xhi\n0 0.005 ylo yhi\n"
            "0 0.01 zlo zhi\n\nAtoms\n\n%s\n" % (len(atoms), "\n".join(atoms)))
    if velocities:
        text += "\nVelocities\n\n%s\n" % "\n".join(velocities)
    with open(os.path.join(case, "DEM", "bed.data"), "w") as f:
        f.write(text)
    edit(dem_file(case), r"^region box .*\ncreate_box 1 box\n(.*\n)*?neighbor", "read_data bed.data\nneighbor")


def grains(*lines):
    """Two valid grains of D = 1 mm, and the lines of others (ids from 3)."""
    return ["1 1 1e-3 2500 0.002 0.0025 0.003", "2 1 1e-3 2500 0.006 0.0025 0.003"] + list(lines)


BAD_ATOMS = "Atoms of the DEM that no run can start from: correct them in the DEM script in.coupled"
OVERLAP = ("more than 0.5 (the centre of one inside the other: a contact at rest overlaps by far "
           "less)")


CASES = {
    "step ratio": (lambda c: edit(dem_file(c), r"^timestep .*$", "timestep 0.0003"),
                   "The fluid time step 0.001 (controlDict deltaT) is not a whole multiple of "
                   "the DEM time step 0.0003 (timestep of the DEM script)"),
    "unknown entry": (lambda c: open(coupling_file(c), "a").write("voidFractionModel divided;\n"),
                      "unknown entry 'voidFractionModel'"),
    "unknown model": (lambda c: open(coupling_file(c), "a").write("voidFraction cubes;\n"),
                      "Unknown voidFraction cubes"),
    "unknown interpolation": (lambda c: open(coupling_file(c), "a").write("interpolation linear;\n"),
                              "entry 'interpolation': expected cell | cellPoint | shares, "
                              "got linear"),
    "unknown source": (lambda c: open(coupling_file(c), "a").write("momentumSource implicit;\n"),
                       "Unknown momentumSource implicit"),
    "no DEM directory": (lambda c: edit(coupling_file(c), r'^demDirectory .*$', 'demDirectory "../DEMx";'),
                         "entry 'demDirectory': no directory"),
    "no DEM script": (lambda c: edit(coupling_file(c), r"^demScript .*$", "demScript in.missing;"),
                      "entry 'demScript': no file"),
    "no drag fix": (lambda c: edit(dem_file(c), r"^fix drag .*$", ""),
                    "the DEM script must define exactly one fix nearbed/drag, found 0"),
    "fluid not coupled": (lambda c: edit(dem_file(c), r"fluid coupled", "fluid uniform 0 0 0"),
                          "fix drag (nearbed/drag) of the DEM script must read the fluid from the "
                          "coupling: 'fluid coupled'"),
    "nu differs": (lambda c: edit(dem_file(c), r"nu 0\.0001 fluid", "nu 0.001 fluid"),
                   "nu of the fluid (transportProperties) is 0.0001, nu of fix drag is 0.001: "
                   "they must be equal"),
    "periodicity differs": (lambda c: edit(dem_file(c), r"^boundary p p f$", "boundary f p f"),
                            "The fluid mesh is periodic in x but the DEM box is not"),
    "box differs": (lambda c: edit(dem_file(c), r"^region box block 0 0\.01 ", "region box block 0 0.012 "),
                    "Periodic in x: the DEM box spans 0 to 0.012, the fluid mesh 0 to 0.01"),
    "adjustable step": (lambda c: open(os.path.join(c, "CFD", "system", "controlDict"), "a").write(
                            "adjustTimeStep yes;\nmaxCo 0.5;\n"),
                        "adjustTimeStep yes: the coupled fluid time step must stay a fixed "
                        "multiple of the DEM time step"),
    "slope without tilt": (lambda c: edit(os.path.join(c, "CFD", "constant", "channelProperties"),
                                          r"drive pressureGradient;\s*pressureGradientCoeffs\s*\{\s*gradP \(0 0 0\);\s*\}",
                                          "drive slope; slopeCoeffs { g 9.81; S 0.01; flowDirection (1 0 0); }"),
                           "drive slope: the DEM's gravity (0 0 -9.81) has 0 m/s^2 along the flow, "
                           "the fluid's slope g S = 0.0981"),
    "tilt with pressure gradient": (
        lambda c: (edit(dem_file(c), r"^fix gravi .*$", "fix gravi all gravity 9.81 vector 0.01 0 -0.99995"),
                   edit(os.path.join(c, "CFD", "constant", "channelProperties"),
                        r"gradP \(0 0 0\)", "gradP (-0.01 0 0)")),
        "drive pressureGradient: the DEM's gravity"),
    "broken couplingProperties": (lambda c: open(coupling_file(c), "w").write("demScript in.coupled;\n"),
                                  "problem while reading header for object couplingProperties"),
    "particle outside": (lambda c: (edit(dem_file(c), r"^region box block (\S+ \S+ \S+ \S+) 0 0\.01 ",
                                         r"region box block \1 0 0.02 "),
                                    edit(dem_file(c), r"single 0\.005 0\.0025 0\.005", "single 0.005 0.0025 0.015")),
                         "Particles outside the fluid domain (they left it through a wall):\n"
                         "    atom 1 at (0.005 0.0025 0.015)"),
    # entries: the value given and what is allowed
    "checkInterval negative": (lambda c: add_entries(c, "checkInterval -3;\n"),
                               "entry 'checkInterval' = -3: must be a whole number >= 0 (coupling "
                               "steps between the printed checks; 0: at write times)"),
    "checkInterval fraction": (lambda c: add_entries(c, "checkInterval 2.5;\n"),
                               "entry 'checkInterval' = 2.5: must be a whole number >= 0"),
    "filterWidth negative": (lambda c: add_entries(c, "filterWidth -1;\n"),
                             "entry 'filterWidth' = -1: must be in [0, 100) (the filter's standard "
                             "deviation along x and y in largest particle diameters; 0: off)"),
    "filterHeight too large": (lambda c: add_entries(c, "filterHeight 100;\n"),
                               "entry 'filterHeight' = 100: must be in [0, 100) (the filter's "
                               "standard deviation along z in largest particle diameters; 0: none "
                               "along z)"),
    "smoothingLength renamed": (lambda c: add_entries(c, "smoothingLength 1;\n"),
                                "entry 'smoothingLength' is now the particle filter: filterWidth "
                                "L; filterHeight L; (the same Gaussian, which now also filters the "
                                "velocity the particles read"),
    "nShells 0": (lambda c: add_entries(c, "dividedCoeffs { nShells 0; }\n"),
                  "entry 'nShells' = 0: must be a whole number in [1, 100] (the shells of equal "
                  "volume a particle is cut into)"),
    "nDirections odd": (lambda c: add_entries(c, "dividedCoeffs { nDirections 7; }\n"),
                        "entry 'nDirections' = 7: must be even (the directions come in antipodal "
                        "pairs)"),
    "solidFraction above 1": (lambda c: (bed_coupled(c), add_entries(
                                  c, "voidFractionCrossingCoeffs { solidFraction 1.5; }\n")),
                              "entry 'solidFraction' = 1.5: must be in (0, 1) (the solid fraction "
                              "whose crossing, going up, is the bed surface)"),
    "columnWidth 0": (lambda c: (bed_coupled(c), add_entries(
                          c, "voidFractionCrossingCoeffs { columnWidth 0; }\n")),
                      "entry 'columnWidth' = 0: must be finite and > 0 (the smallest column width "
                      "in largest particle diameters)"),
    "maxIncrease below 1": (lambda c: add_entries(
                                c, "couplingInterval adaptive;\nadaptiveCoeffs { maxIncrease 0.5; }\n"),
                            "entry 'maxIncrease' = 0.5: must be finite and >= 1 (the largest growth "
                            "of the step from one step to the next)"),
    "maxRelaxation 0": (lambda c: add_entries(
                            c, "couplingInterval adaptive;\nadaptiveCoeffs { maxRelaxation 0; }\n"),
                        "entry 'maxRelaxation' = 0: must be finite and > 0 (the largest relaxation "
                        "number dt_f/tau_p)"),
    "voidfractionMin above 1": (lambda c: edit(os.path.join(c, "CFD", "constant", "channelProperties"),
                                               r"^voidfractionMin .*$", "voidfractionMin 1.5;"),
                                "entry 'voidfractionMin' = 1.5: must be in (0, 1) (the smallest "
                                "accepted void fraction)"),
    # demVariables: only the script's index variables take the value given
    "demVariables unknown": (lambda c: (add_entries(c, "demVariables { theta 0.3; }\n"),
                                        edit(dem_file(c), r"^units si$", "variable thetas index 0.1\nunits si")),
                             "entry 'demVariables' theta: the DEM script in.coupled defines no index "
                             "variable theta, so the value given is not used as such: give one of "
                             "its index variables (thetas), or define it in the script (variable "
                             "theta index <default>)"),
    # the DEM's processor grid is the fluid's with demProcessors matchFluid
    "processors in the script": (lambda c: edit(dem_file(c), r"^region box", "processors * * 1\nregion box"),
                                 "The DEM script in.coupled sets its own processor grid (processors "
                                 "* * 1, in use 1 1 1), but with demProcessors matchFluid "
                                 "(couplingProperties, the default) the coupling gives LIGGGHTS the "
                                 "fluid's grid 1 1 1: remove the processors command from the script, "
                                 "or set demProcessors script"),
    # the atoms, named before the first step (contacts: overlaps are forces)
    "nan coordinate": (lambda c: read_data(c, grains("3 1 1e-3 2500 nan 0.0025 0.007")),
                       BAD_ATOMS + " or the file it reads (bed.data)\n"
                       "    atom 3 (bed.data line 14, Atoms): x = nan is not a finite number\n"),
    "nan velocity": (lambda c: read_data(c, grains(), ["1 0 0 0 0 0 0", "2 0 nan 0 0 0 0"]),
                     "    atom 2 (bed.data line 18, Velocities): vy = nan is not a finite number\n"
                     "    atom 2: velocity (0 nan 0) is not finite\n"),
    "zero radius": (lambda c: read_data(c, grains("3 1 0 2500 0.004 0.0025 0.007")),
                    "    atom 3: radius 0: must be finite and > 0 (a particle of the coupling has a "
                    "volume)\n"),
    "nan density": (lambda c: read_data(c, grains("3 1 1e-3 nan 0.004 0.0025 0.007")),
                    "    atom 3 (bed.data line 14, Atoms): density = nan is not a finite number\n"
                    "    atom 3: mass nan: must be finite and > 0 (density nan)\n"),
    "outside the box": (lambda c: open(dem_file(c), "a").write("set atom 1 z 0.012\n"),
                        BAD_ATOMS + "\n    atom 1: z = 0.012 is outside the DEM box (0 to 0.01, "
                        "boundary f)\n"),
    "overlap": (lambda c: read_data(c, grains("3 1 1e-3 2500 0.0061 0.0025 0.003")),
                "    atoms 2 and 3 overlap by 0.0009 = 0.9 of the smaller diameter 0.001, " + OVERLAP),
    "overlap across the periodic face": (
        lambda c: read_data(c, grains("3 1 1e-3 2500 0.0098 0.0025 0.008", "4 1 1e-3 2500 0.0001 0.0025 0.008")),
        "    atoms 3 and 4 overlap by 0.0007 = 0.7 of the smaller diameter 0.001, " + OVERLAP),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_bad_input_is_named(tmp_path, name):
    change, message = CASES[name]
    case = cc.make_case(tmp_path / "case", dem_body=ONE, end=0.002, contacts={"friction": 0.5})
    change(str(case))
    out = cc.run(case, check=False)
    assert out.returncode != 0, out.stdout[-2000:]
    assert message in out.stdout, out.stdout[-2500:]
    assert "Time = 0.001" not in out.stdout      # stopped before the first step


def test_resume_without_dem_restart(tmp_path):
    case = cc.make_case(tmp_path / "case", dem_body=ONE, end=0.002)
    cc.run(case)
    for name in os.listdir(os.path.join(case, "DEM", "restart")):
        os.remove(os.path.join(case, "DEM", "restart", name))
    edit(os.path.join(case, "CFD", "system", "controlDict"), r"^endTime .*$", "endTime 0.004;")
    out = cc.run(case, check=False)
    assert out.returncode != 0
    assert "The fluid starts at t = 0.002 but there is no DEM restart" in out.stdout, out.stdout[-2000:]


def test_decomposition_not_into_boxes(tmp_path):
    """A checkerboard of processors (decomposePar method manual): no rank's cells fill a box."""
    case = cc.make_case(tmp_path / "case", dem_body=ONE, end=0.002, cells=(8, 2, 8), decompose=(2, 1, 1))
    edit(os.path.join(case, "CFD", "system", "decomposeParDict"), r"^method simple;",
         'method manual;\nmanualCoeffs { dataFile "cellDecomposition"; }')
    owners = [(i + k) % 2 for k in range(8) for j in range(2) for i in range(8)]
    cc.foam_file(os.path.join(case, "CFD", "constant", "cellDecomposition"), "labelList",
                 "cellDecomposition", "%d\n(\n%s\n)\n" % (len(owners), "\n".join(map(str, owners))))
    out = cc.run(case, np_=2, check=False)
    assert out.returncode != 0
    assert "The coupling needs the fluid mesh decomposed into boxes" in out.stdout, out.stdout[-2000:]


def test_entry_error_gives_its_line(tmp_path):
    """The file and line of the entry, as OpenFOAM gives them for a sub-dictionary's entry."""
    case = cc.make_case(tmp_path / "case", dem_body=ONE, end=0.002)
    add_entries(case, "dividedCoeffs\n{\n    nDirections 20;\n    nShells 0;\n}\n")
    with open(coupling_file(case)) as f:
        line = 1 + [k for k, text in enumerate(f) if "nShells" in text][0]
    out = cc.run(case, check=False)
    assert out.returncode != 0
    assert ("file: %s.dividedCoeffs.nShells at line %d." % (coupling_file(case), line)
            in out.stdout), out.stdout[-2000:]


def test_dem_variables_of_included_files(tmp_path):
    """An index variable of a file the script includes by a variable's value takes the value
    given; an unknown name is refused, listing the index variables of the script and its files."""
    case = cc.make_case(tmp_path / "case", dem_body=ONE, end=0.002,
                        coupling={"demVariables": "{ diameter 0.0008; }"})
    with open(os.path.join(case, "DEM", "grain.include"), "w") as f:
        f.write("variable diameter index 0.001   # grain diameter (m)\n")
    edit(dem_file(case), r"^units si$", "variable part index grain\ninclude ${part}.include\nunits si")
    edit(dem_file(case), r"diameter 0\.001 ", "diameter ${diameter} ")
    cc.run(case, check=True)
    assert "set atom 1 diameter 0.0008" in open(os.path.join(case, "DEM", "log.liggghts")).read()

    edit(coupling_file(case), r"diameter 0\.0008", "diametre 0.0008")
    out = cc.run(case, check=False)
    assert out.returncode != 0
    assert ("entry 'demVariables' diametre: the DEM script in.coupled (with grain.include) defines "
            "no index variable diametre, so the value given is not used as such: give one of its "
            "index variables (part diameter)") in out.stdout, out.stdout[-2000:]


BEDLOAD = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "cases", "bedload")


def run_bedload(case):
    """cases/bedload's Allrun for one fluid step on one rank; the solver's log."""
    env = cc.foam_env()
    env["PATH"] = str(environment.build_dir() / "bin") + os.pathsep + env.get("PATH", "")
    subprocess.run([os.path.join(case, "Allrun"), "-np", "1", "-end", "0.0005"], env=env,
                   stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=600)
    with open(os.path.join(case, "CFD", "log.nearbedFoam")) as f:
        return f.read()


def copy_bedload(tmp_path):
    case = str(tmp_path / "bedload")
    shutil.copytree(BEDLOAD, case, ignore=shutil.ignore_patterns("processor*", "postProcessing"))
    return case


def test_bedload_negative_dem_step(tmp_path):
    """dtdem of the bedload case's demVariables below 0 is refused by its DEM script (it would
    take the step derived from nhertz instead)."""
    case = copy_bedload(tmp_path)
    edit(os.path.join(case, "CFD", "constant", "couplingProperties"), r"^(\s*dtdem\s+).*;", r"\g<1>-1;")
    log = run_bedload(case)
    assert ("grains.include: dtdem=-1: expected a DEM time step > 0 (s), or 0 for the step derived "
            "from nhertz\nERROR: Illegal quit command") in log, log[-2000:]
    assert "Time = 0.0005" not in log


def test_bedload_bad_bed_data(tmp_path):
    """The saved bed with a nan coordinate and a grain moved 0.1 D from another: both named, with
    the data file, before the first step."""
    case = copy_bedload(tmp_path)
    data = os.path.join(case, "DEM", "bed", "small.data")
    with open(data) as f:
        lines = f.read().split("\n")
    first, end = lines.index("Atoms") + 2, lines.index("Velocities")
    row = {int(lines[k].split()[0]): k for k in range(first, end) if lines[k].strip()}
    w5 = lines[row[5]].split()
    w5[4] = "nan"
    lines[row[5]] = " ".join(w5)
    w1, w3 = lines[row[1]].split(), lines[row[3]].split()
    w3[4:7] = ["%.17g" % (float(w1[4]) + 1e-4), w1[5], w1[6]]
    lines[row[3]] = " ".join(w3)
    with open(data, "w") as f:
        f.write("\n".join(lines))
    log = run_bedload(case)
    assert ("Atoms of the DEM that no run can start from: correct them in the DEM script in.bedload "
            "(with grains.include, bed/small.include, contacts.include, lubrication.include) or "
            "the file it reads (bed/small.data)\n") in log, log[-3000:]
    assert ("    atom 5 (bed/small.data line %d, Atoms): x = nan is not a finite number\n"
            % (row[5] + 1)) in log
    assert "    atoms 1 and 3 overlap by 0.0009 = 0.9 of the smaller diameter 0.001, " + OVERLAP in log
    assert "Time = 0.0005" not in log


def test_overlaps_across_ranks(tmp_path):
    """2 ranks: a pair astride the processor face (x = 0.005) and one astride the periodic face,
    each named once."""
    case = cc.make_case(tmp_path / "case", end=0.002, contacts={"friction": 0.5}, decompose=(2, 1, 1))
    read_data(case, grains("3 1 1e-3 2500 0.00485 0.0025 0.007", "4 1 1e-3 2500 0.00515 0.0025 0.007",
                           "5 1 1e-3 2500 0.0099 0.0025 0.009", "6 1 1e-3 2500 0.0002 0.0025 0.009"))
    out = cc.run(case, np_=2, check=False)
    assert out.returncode != 0
    for pair in ("3 and 4", "5 and 6"):
        line = "    atoms %s overlap by 0.0007 = 0.7 of the smaller diameter 0.001, %s" % (pair, OVERLAP)
        assert out.stdout.count(line) == 1, out.stdout[-2000:]
    assert out.stdout.count(" overlap by ") == 2
