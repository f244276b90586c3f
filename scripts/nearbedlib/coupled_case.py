"""Box-channel coupled cases (CFD/ + DEM/) written from parameters, for the coupling tests and
benchmarks, and the commands that run them: blockMesh, decomposePar, nearbedFoam serial or under
mpirun.

Programs and the run environment come from nearbedlib.environment (the build's nearbedFoam,
the packaged OpenFOAM, mpirun).
"""
import os
import subprocess
import textwrap

import numpy as np

from . import environment, liggghts_input

HEADER = """FoamFile
{{
    version     2.0;
    format      ascii;
    class       {cls};
    object      {obj};
}}
"""

FIELDS = {
    # name: (class, dimensions, internal, {patch kind: bc})
    "U": ("volVectorField", "[0 1 -1 0 0 0 0]", "uniform (0 0 0)",
          {"bed": "noSlip", "top": "slip", "lid": "noSlip"}),
    "p": ("volScalarField", "[0 2 -2 0 0 0 0]", "uniform 0",
          {"bed": "zeroGradient", "top": "zeroGradient", "lid": "zeroGradient"}),
    "voidfraction": ("volScalarField", "[0 0 0 0 0 0 0]", "uniform 1",
                     {"bed": "zeroGradient", "top": "zeroGradient", "lid": "zeroGradient"}),
    "Ksl": ("volScalarField", "[0 0 -1 0 0 0 0]", "uniform 0",
            {"bed": "zeroGradient", "top": "zeroGradient", "lid": "zeroGradient"}),
    "Us": ("volVectorField", "[0 1 -1 0 0 0 0]", "uniform (0 0 0)",
           {"bed": "zeroGradient", "top": "zeroGradient", "lid": "zeroGradient"}),
}


def foam_env():
    return environment.run_environment(openfoam=True)


def solver():
    return str(environment.program("nearbedFoam"))


def write(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(textwrap.dedent(text))


def foam_file(path, cls, obj, body):
    write(path, HEADER.format(cls=cls, obj=obj) + textwrap.dedent(body))


def make_case(root, *, box=(0.01, 0.005, 0.01), cells=(4, 2, 4), nu=1e-4, rho_f=1000.0,
              dt=1e-3, end=0.05, write_interval=None, top="top", drive=None,
              coupling=None, dem_body="", dem_dt=1e-4, gravity=(0.0, 0.0, -9.81),
              fix_args="model standard", boundary="p p f", decompose=None, vf_min=0.01,
              contacts=None, u0=None, fv_solution=None, restartable=False, dem_after=""):
    """Write a periodic box channel: bed wall at z = 0, top 'top' (slip) or 'lid' (no-slip).

    dem_body: LIGGGHTS commands that create the particles (after the box and the contact
    settings); fix_args: arguments of fix nearbed/drag after the group (rho_f, nu, fluid coupled
    are added). coupling: extra couplingProperties entries (dict of name -> text).
    contacts: None (no contacts, pair_style none) or a dict of Hertz settings (youngs, poisson,
    restitution, friction): granular pairs and a floor wall at z = 0. u0: initial fluid velocity
    (text of an OpenFOAM internalField, e.g. 'uniform (0.01 0 0)'). fv_solution: the text of
    system/fvSolution (default: solved to 1e-12). restartable: on a fresh start the script makes the
    box and the particles; when the solver resumes (nearbed_resume) it reads the DEM restart
    instead. dem_after: commands after the fixes (dumps)."""
    root = str(root)
    cfd = os.path.join(root, "CFD")
    lx, ly, lz = box
    nx, ny, nz = cells
    top_type = "patch" if top == "top" else "wall"
    foam_file(os.path.join(cfd, "system", "blockMeshDict"), "dictionary", "blockMeshDict", f"""
        scale 1;
        vertices ((0 0 0) ({lx} 0 0) ({lx} {ly} 0) (0 {ly} 0)
                  (0 0 {lz}) ({lx} 0 {lz}) ({lx} {ly} {lz}) (0 {ly} {lz}));
        blocks (hex (0 1 2 3 4 5 6 7) ({nx} {ny} {nz}) simpleGrading (1 1 1));
        boundary
        (
            bed {{ type wall; faces ((0 3 2 1)); }}
            {top} {{ type {top_type}; faces ((4 5 6 7)); }}
            inlet {{ type cyclic; neighbourPatch outlet; faces ((0 4 7 3)); }}
            outlet {{ type cyclic; neighbourPatch inlet; faces ((1 2 6 5)); }}
            left {{ type cyclic; neighbourPatch right; faces ((0 1 5 4)); }}
            right {{ type cyclic; neighbourPatch left; faces ((3 7 6 2)); }}
        );
        """)
    for name, (cls, dims, internal, bcs) in FIELDS.items():
        if name == "U" and u0:
            internal = u0
        foam_file(os.path.join(cfd, "0", name), cls, name, f"""
            dimensions {dims};
            internalField {internal};
            boundaryField
            {{
                #includeEtc "caseDicts/setConstraintTypes"
                bed {{ type {bcs['bed']}; }}
                {top} {{ type {bcs[top]}; }}
            }}
            """)
    wi = write_interval if write_interval is not None else end
    foam_file(os.path.join(cfd, "system", "controlDict"), "dictionary", "controlDict", f"""
        application nearbedFoam;
        startFrom latestTime;
        startTime 0;
        stopAt endTime;
        endTime {end!r};
        deltaT {dt!r};
        writeControl timeStep;
        writeInterval {max(1, int(round(wi / dt)))};
        purgeWrite 0;
        writeFormat ascii;
        writePrecision 17;
        writeCompression off;
        timeFormat general;
        timePrecision 8;
        runTimeModifiable false;
        """)
    foam_file(os.path.join(cfd, "system", "fvSchemes"), "dictionary", "fvSchemes", """
        ddtSchemes { default Euler; }
        gradSchemes { default Gauss linear; }
        divSchemes { default Gauss linear; }
        laplacianSchemes { default Gauss linear corrected; }
        interpolationSchemes { default linear; }
        snGradSchemes { default corrected; }
        """)
    foam_file(os.path.join(cfd, "system", "fvSolution"), "dictionary", "fvSolution", fv_solution or """
        solvers
        {
            p { solver PCG; preconditioner DIC; tolerance 1e-12; relTol 0; }
            pFinal { $p; }
            U { solver PBiCGStab; preconditioner DILU; tolerance 1e-13; relTol 0; }
            UFinal { $U; }
        }
        PIMPLE { momentumPredictor yes; nOuterCorrectors 1; nCorrectors 2;
                 nNonOrthogonalCorrectors 0; pRefCell 0; pRefValue 0; }
        """)
    foam_file(os.path.join(cfd, "constant", "transportProperties"), "dictionary",
              "transportProperties", f"nu {nu!r};\n")
    drv = drive or {"drive": "pressureGradient", "gradP": "(0 0 0)"}
    coeffs = "\n".join(f"    {k} {v};" for k, v in drv.items() if k != "drive")
    foam_file(os.path.join(cfd, "constant", "channelProperties"), "dictionary",
              "channelProperties", f"""
        drive {drv['drive']};
        {drv['drive']}Coeffs
        {{
        {coeffs}
        }}
        voidfractionMin {vf_min!r};
        """)
    entries = {"demDirectory": '"../DEM"', "demScript": "in.coupled"}
    entries.update(coupling or {})
    foam_file(os.path.join(cfd, "constant", "couplingProperties"), "dictionary",
              "couplingProperties", "".join(f"{k} {v};\n" for k, v in entries.items()))
    n = decompose or (1, 1, 1)
    foam_file(os.path.join(cfd, "system", "decomposeParDict"), "dictionary", "decomposeParDict",
              f"""
        numberOfSubdomains {n[0] * n[1] * n[2]};
        method simple;
        coeffs {{ n ({n[0]} {n[1]} {n[2]}); }}
        """)
    gx, gy, gz = gravity
    gmag = float(np.sqrt(gx * gx + gy * gy + gz * gz))
    grav = (f"fix gravi all gravity {gmag!r} vector {gx!r} {gy!r} {gz!r}" if gmag > 0 else "")
    create = f"""\
region box block 0 {lx} 0 {ly} 0 {lz} units box
create_box 1 box
{textwrap.dedent(dem_body)}
"""
    if restartable:   # LIGGGHTS 3.8 cannot include a file within an if: jump over it
        create = ('variable nearbed_resume index 0\n'
                  'if "${nearbed_resume} == 1" then "jump SELF resume"\n'
                  + create +
                  'jump SELF settings\n'
                  'label resume\n'
                  'read_restart ${nearbed_restart}\n'
                  'label settings\n')
    write(os.path.join(root, "DEM", "in.coupled"), f"""\
{liggghts_input.PREAMBLE.format(boundary=boundary)}{create}
neighbor 0.0001 bin
neigh_modify delay 0
{contact_lines(contacts)}
{grav}
fix drag all nearbed/drag {fix_args} rho_f {rho_f!r} nu {nu!r} fluid coupled
fix integr all nve/sphere
timestep {dem_dt!r}
{textwrap.dedent(dem_after)}
""")
    return root


def contact_lines(contacts):
    """LIGGGHTS commands of the contact model: none, or Hertz with a floor wall at z = 0."""
    if not contacts:
        return "pair_style none"
    c = dict(youngs=5e6, poisson=0.45, restitution=0.3, friction=0.5)
    c.update(contacts)
    return textwrap.dedent(f"""\
        fix m1 all property/global youngsModulus peratomtype {c['youngs']!r}
        fix m2 all property/global poissonsRatio peratomtype {c['poisson']!r}
        fix m3 all property/global coefficientRestitution peratomtypepair 1 {c['restitution']!r}
        fix m4 all property/global coefficientFriction peratomtypepair 1 {c['friction']!r}
        pair_style gran model hertz tangential history
        pair_coeff * *
        fix floor all wall/gran model hertz tangential history primitive type 1 zplane 0.0""")


def run(case, np_=1, check=True, timeout=600, args=()):
    """blockMesh (once) and, on several ranks, decomposePar (once: a resumed run keeps its
    processor directories), then nearbedFoam in CFD/; returns the CompletedProcess."""
    cfd = os.path.join(str(case), "CFD")
    env = foam_env()
    if not os.path.exists(os.path.join(cfd, "constant", "polyMesh", "owner")):
        subprocess.run(["blockMesh"], cwd=cfd, env=env, check=True, stdout=subprocess.DEVNULL)
    if np_ > 1 and not os.path.isdir(os.path.join(cfd, "processor0")):
        subprocess.run(["decomposePar", "-force"], cwd=cfd, env=env, check=True,
                       stdout=subprocess.DEVNULL)
    cmd = [solver()] + list(args) + (["-parallel"] if np_ > 1 else [])
    cmd = environment.mpi_command(cmd, np_)
    proc = subprocess.run(cmd, cwd=cfd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          universal_newlines=True, errors="replace", timeout=timeout)
    if check and proc.returncode != 0:
        raise AssertionError("nearbedFoam failed (%d):\n%s" % (proc.returncode, proc.stdout[-4000:]))
    return proc


def read_record(case):
    """The coupling's per-step record (postProcessing/coupling/<t0>/coupling.dat) as a dict of
    column -> array, of the run that started last."""
    base = os.path.join(str(case), "CFD", "postProcessing", "coupling")
    starts = sorted(os.listdir(base), key=float)
    path = os.path.join(base, starts[-1], "coupling.dat")
    with open(path) as f:
        header = [line for line in f if line.startswith("#")][1].split()[1:]
    data = np.atleast_2d(np.loadtxt(path))
    return {c: data[:, k] for k, c in enumerate(header)}


def momentum_vectors(rec):
    """The particles' drag impulse, the source the fluid received and the last step's open part
    of a record (read_record), each (steps x 3) [N s]: fluid = -impulse + open, to round-off."""
    return tuple(np.column_stack([rec[f"{name}_{c}"] for c in "xyz"])
                 for name in ("impulse", "fluid", "open"))


def internal_field(case, time, name, ncells_per_proc=None):
    """A field's cell values, serial or gathered from processor*/ (concatenated by processor)."""
    from .foam_case import read_internal_field
    cfd = os.path.join(str(case), "CFD")
    procs = sorted((d for d in os.listdir(cfd) if d.startswith("processor")),
                   key=lambda d: int(d[len("processor"):]))
    dirs = [os.path.join(cfd, p) for p in procs] or [cfd]
    parts = [read_internal_field(os.path.join(d, time, name), ncells_per_proc) for d in dirs]
    return np.concatenate(parts)


def last_frame(case, name="dump.particles"):
    """Last frame of a DEM text dump written in DEM/ (atoms sorted by id)."""
    from .lammps_dump import read_dump
    return read_dump(os.path.join(str(case), "DEM", name))[-1]


def particle_lines(positions, diameter, density, atom_type=1):
    """create_atoms/set commands of single particles."""
    out = []
    for k, (x, y, z) in enumerate(positions, start=1):
        out.append(f"create_atoms {atom_type} single {x!r} {y!r} {z!r} units box")
        out.append(f"set atom {k} diameter {diameter!r} density {density!r}")
    return "\n".join(out)
