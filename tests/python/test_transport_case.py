"""`nearbed transport` on a synthetic coupled bedload case (tests/python/synthetic_bedload.py)
whose every measured quantity is known by hand, and each of its error messages on broken input.

What is known: q(t) = (pi D / 6)(u_top(t) + U2) per frame, its steady start (the transient ends
at frame 100), the AR(1) noise of u_top (phi = 0.6: tau_int = (1 + phi) / (2 (1 - phi)) = 2
frames); the bed surface zc_top + 0.3931 D of the top lattice layer; the fluid: the exact
discrete channel solution, so the fluid stress at z_b is rho_f f (H - z_b) (free-slip top) or
rho_f f (H/2 - z_b) (lid), the same as the force balance, and the fluid's momentum balance
closes with no drag; the drag of the coupling record is DRAG per bed area.
"""
import json
import math
import shutil
import subprocess
import sys

import numpy as np
import pytest

import synthetic_bedload as sb
from nearbedlib import bedload_case, cli, environment

NEARBED = [sys.executable, str(environment.REPO / "scripts" / "nearbed")]
FRAME_DT = sb.STEPS_PER_FRAME * sb.DT


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """The synthetic case, built once; tests that break it work on copies."""
    case = tmp_path_factory.mktemp("synthetic") / "bedload"
    u_top = sb.make_case(case)
    return case, u_top


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    """A shorter case (120 frames, transient to frame 20, last time directory 0.119) for the
    tests that break it."""
    case = tmp_path_factory.mktemp("small") / "bedload"
    sb.make_case(case, nframes=120, steady_start=20)
    return case, None


@pytest.fixture(scope="module")
def analysed(built):
    """The command run on the intact case, as a user would."""
    case, u_top = built
    proc = subprocess.run(NEARBED + ["transport", str(case)], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    return case, u_top, proc, json.loads((case / "transport.json").read_text())


def copy_of(built, tmp_path):
    dest = tmp_path / "bedload"
    shutil.copytree(built[0], dest)
    for f in dest.glob("transport*"):
        f.unlink()
    return dest


def transport_error(case, *args):
    """The message `nearbed transport` stops with."""
    with pytest.raises(SystemExit) as err:
        cli.main(["transport", str(case), *args])
    return str(err.value)


def test_rate_steady_start_and_autocorrelation(analysed):
    case, u_top, proc, s = analysed
    assert s["steady"] and proc.stderr == ""
    start = int(round(s["steady_from_s"] / FRAME_DT))
    assert abs(start - 100) <= 5                      # within one MSER batch of the step
    q_exact = float(sb.rate(u_top[start:]).mean())    # the mean of the known q(t)
    assert s["q"] == pytest.approx(q_exact, rel=1e-9)
    q_true = float(sb.rate(sb.U0))                    # the mean of the process
    assert abs(s["q"] - q_true) < 3 * s["q_uncertainty"]
    # the standard error of the mean of an AR(1) series: sd(q) sqrt(2 tau / n)
    n = 600 - start
    err_exact = math.pi * sb.D / 6 * sb.U0 * 0.05 * math.sqrt(2 * 2.0 / n)
    assert abs(s["q_uncertainty"] - err_exact) < 3 * s["q_uncertainty_uncertainty"]
    assert abs(s["tau_int_s"] - 2.0 * FRAME_DT) < 3 * s["tau_int_error_s"]
    # the series written is the known one
    table = np.loadtxt(case / "transport.csv", delimiter=",", skiprows=1)
    assert np.allclose(table[:, 0], FRAME_DT * np.arange(600))
    assert np.allclose(table[:, 1], sb.rate(u_top), rtol=1e-9)


def test_bed_surface_mobile_layer_and_shields_numbers(analysed):
    case, u_top, proc, s = analysed
    z_b = s["z_bed_m"]
    # slab means (D/10) interpolated linearly between slab centres, as the fix does
    assert z_b == pytest.approx(sb.bed_surface(), abs=0.01 * sb.D)
    assert s["frozen_top_m"] == pytest.approx(sb.D)
    assert s["bed_thickness_D"] == pytest.approx((z_b - sb.D) / sb.D)
    # mobile layer: the slab centres in layer 2 (centres 3.5 D) move at U2, the first centre
    # below it (2.95 D) not at all: z_m = 3.05 D + (U2 - 0.01 u_top) / U2 * (2.95 - 3.05) D
    start = int(round(s["steady_from_s"] / FRAME_DT))
    w = (sb.U2 - 0.01 * u_top[start:].mean()) / sb.U2
    assert s["h_mobile_m"] == pytest.approx(z_b - (3.05 - 0.1 * w) * sb.D, rel=1e-9)
    # Shields number: rho_f f h_f / ((rho_p - rho_f) g D), both ways
    tau = sb.RHO_F * sb.F_DRIVE * (sb.H - z_b)
    assert s["tau_b_balance_Pa"] == pytest.approx(tau, rel=1e-12)
    assert s["tau_b_cfd_Pa"] == pytest.approx(tau, rel=1e-9)
    theta = tau / ((sb.RHO_P - sb.RHO_F) * sb.G * sb.D)
    assert s["Theta"] == pytest.approx(theta, rel=1e-12)
    assert s["Theta_cfd"] == pytest.approx(theta, rel=1e-9)
    ga = math.sqrt(1.5 * sb.G * sb.D ** 3) / sb.NU
    assert s["Ga"] == pytest.approx(ga)
    assert s["Re_p"] == pytest.approx(theta * ga ** 2)
    assert s["Phi"] == pytest.approx(s["q"] / math.sqrt(1.5 * sb.G * sb.D ** 3))
    assert s["q_nu"] == pytest.approx(s["Phi"] / ga)
    # the caps above z_b: the cumulative volume is exact on the slab edges and cubic between
    assert s["grain_volume_above_m"] == pytest.approx(sb.grain_volume_above(z_b), rel=1e-9)


def test_fluid_flow_rate_drag_and_averaged_times(analysed):
    """q_f = sum_k u_k dz of u_k = u(z_k) + f dz^2 / (8 nu): the midpoint rule of the quadratic
    adds f H dz^2 / (24 nu), so q_f = f H^3 / (3 nu) + f H dz^2 / (6 nu)."""
    case, u_top, proc, s = analysed
    dz = sb.H / sb.NZ
    q_f = sb.F_DRIVE * sb.H ** 3 / (3 * sb.NU) + sb.F_DRIVE * sb.H * dz ** 2 / (6 * sb.NU)
    assert s["q_fluid"] == pytest.approx(q_f, rel=1e-12)
    assert s["Re_bulk"] == pytest.approx(q_f / sb.NU, rel=1e-12)
    h_f = s["h_fluid_m"]
    assert s["Fr"] == pytest.approx(q_f / h_f / math.sqrt(sb.G * h_f))
    assert s["drag_per_area_Pa"] == pytest.approx(sb.DRAG, rel=1e-9)
    assert abs(s["drag_fluid_balance_Pa"]) < 1e-9 * sb.RHO_F * sb.F_DRIVE * sb.H
    # the initial 0 and the time before the steady start (zero velocity) are not averaged
    assert s["fluid_times_s"] == pytest.approx([0.2995, 0.44925, 0.599])


def test_outputs_and_summary_for_a_sweep(analysed):
    case, u_top, proc, s = analysed
    for name in ("transport.png", "transport_profiles.png", "transport_laws.png"):
        assert (case / name).stat().st_size > 20000
    for key in ("model", "bottom", "flow", "Theta", "Phi", "q_nu", "Ga", "Re_p", "Re_bulk",
                "steady_from_s", "q_uncertainty"):
        assert key in s
    assert (s["model"], s["bottom"], s["flow"]) == ("A2", "rough", "open")
    assert set(s["laws_q_nu"]) == {"charru2004", "ouriemi2009", "cubic2014"}
    # the profiles: the solid flux phi_m u_p integrates to q (slabs of D/10 over H = 20 D)
    g = s["profiles"]["grains"]
    assert len(g["z_m"]) == 200 and len(s["profiles"]["fluid"]["u"]) == sb.NZ
    flux = sum(p * u for p, u in zip(g["phi_mobile"], g["u_p"]) if u is not None)
    assert flux * sb.D / 10 == pytest.approx(s["q"], rel=1e-6)
    out = proc.stdout
    assert out.startswith("nearbed transport: coupled case, 600 frames over t = 0.000 .. 0.599 s")
    assert f"Shields number   Theta = {s['Theta']:.4f} (force balance), " \
        f"{s['Theta_cfd']:.4f} (CFD)" in out
    assert f"transport rate   q     = {s['q']:.4e} +- {s['q_uncertainty']:.1e} m^2/s" in out


def test_lid(built, tmp_path):
    """Closed duct: the lid takes rho_f f H / 2 (the discrete wall flux of the exact discrete
    solution), the bed rho_f f (H/2 - z_b): balance and CFD agree."""
    case = tmp_path / "lid"
    sb.make_case(case, lid=True)
    res = bedload_case.analyse(str(case))
    s = res.summary
    assert s["tau_lid_Pa"] == pytest.approx(sb.RHO_F * sb.F_DRIVE * sb.H / 2, rel=1e-9)
    tau = sb.RHO_F * sb.F_DRIVE * (sb.H / 2 - s["z_bed_m"])
    assert s["tau_b_balance_Pa"] == pytest.approx(tau, rel=1e-9)
    assert s["tau_b_cfd_Pa"] == pytest.approx(tau, rel=1e-9)
    assert abs(s["drag_fluid_balance_Pa"]) < 1e-9 * sb.RHO_F * sb.F_DRIVE * sb.H


def test_a_resumed_run(built, analysed, tmp_path):
    """A run resumed from its restart at t0 = 0.3 s, as `Allrun -end` does: the dump repeats
    the frame of t0 (the resumed run's first) and the coupling record has a second segment
    CFD/postProcessing/coupling/0.3 whose cumulative impulse starts again from zero.  A second
    case resumes from an earlier restart (0.25 s) than the first run reached (0.35 s): its
    frames and lines replace the ones they repeat, which are wrong on purpose.  Both must give
    the intact case's rate, statistics and drag."""
    intact = analysed[3]
    u_top = built[1]
    for resume, reached in ((0.3, 0.3), (0.25, 0.35)):
        case = copy_of(built, tmp_path / f"resumed_{resume:g}")
        k0, k1 = round(resume / FRAME_DT), round(reached / FRAME_DT)
        with open(case / "DEM" / "post" / "particles.dump", "w") as f:
            for i in range(k1 + 1):         # the first run, wrong after its restart
                f.write(sb.frame_text(i * sb.STEPS_PER_FRAME, u_top[i] + (i > k0)))
            for i in range(k0, len(u_top)):
                f.write(sb.frame_text(i * sb.STEPS_PER_FRAME, u_top[i]))
        record = case / "CFD" / "postProcessing" / "coupling" / "0" / "coupling.dat"
        lines = record.read_text().splitlines()
        head = [ln for ln in lines if ln.startswith("#")]
        rows = [[float(v) for v in ln.split()] for ln in lines if not ln.startswith("#")]
        first = [r if r[0] <= resume + 1e-9 else [r[0], r[1], 7.0] + r[3:] for r in rows
                 if r[0] <= reached + 1e-9]
        offset = next(r[2] for r in rows if abs(r[0] - resume) < 1e-9)
        second = [[r[0], r[1], r[2] - offset, r[3], r[4], r[5] + offset] + r[6:] for r in rows
                  if r[0] > resume + 1e-9]
        record.write_text("\n".join(head + [" ".join(repr(v) for v in r) for r in first])
                          + "\n")
        d = record.parent.parent / f"{resume:g}"
        d.mkdir()
        (d / "coupling.dat").write_text(
            "\n".join(head + [" ".join(repr(v) for v in r) for r in second]) + "\n")
        s = bedload_case.analyse(str(case)).summary
        for key in ("q", "q_uncertainty", "steady_from_s", "samples_averaged", "Theta",
                    "Phi", "h_mobile_m"):
            assert s[key] == pytest.approx(intact[key], rel=1e-12), (resume, key)
        assert s["drag_per_area_Pa"] == pytest.approx(sb.DRAG, rel=1e-9)
        assert s["frames"] == intact["frames"]


def test_a_dump_that_starts_again(small, tmp_path):
    """A run started afresh into the old dump (timestep 0 again): the later run replaces the
    earlier, with a warning that says so."""
    case = copy_of(small, tmp_path)
    s0 = bedload_case.analyse(str(case)).summary
    path = case / "DEM" / "post" / "particles.dump"
    path.write_text(path.read_text() * 2)
    res = bedload_case.analyse(str(case))
    assert res.summary["q"] == pytest.approx(s0["q"], rel=1e-12)
    assert res.summary["frames"] == s0["frames"]
    assert f"{path}: frame 120 (timestep 0) goes back from timestep 11900: a resumed run; its " \
        "frames replace the 120 earlier ones from there" in res.warnings


def write_gradient_log(case, t0, times, grads):
    d = case / "CFD" / "postProcessing" / "channelDrive" / f"{t0:g}"
    d.mkdir(parents=True, exist_ok=True)
    lines = ["# Channel drive flowRate: f = -gradP flowDirection, Ubar the superficial bulk velocity",
             "# Time\tgradP [m/s^2]\tUbar [m/s]\tUbar before the last correction [m/s]"]
    lines += [f"{t!r}\t{g!r}\t0.01\t0.01" for t, g in zip(times, grads)]
    (d / "gradP.dat").write_text("\n".join(lines) + "\n")


def test_flow_rate(built, tmp_path):
    """A duct at a fixed flow rate: the drive of the balance is the mean gradient the run needed
    over the averaged window (CFD/postProcessing/channelDrive), not the estimate on the DEM's
    'nearbed:' line. The log is in two segments, as after a resume: the second replaces what the
    first wrote after the second's start (there the first is wrong on purpose), and the first
    is wrong before the averaged window too. The fields are the exact channel of F_DRIVE, so
    the balance must agree with the CFD's stress."""
    case = tmp_path / "flow_rate"
    sb.make_case(case, lid=True, log_changes={"gradP": -2.0 * sb.F_DRIVE})
    t_end = (600 - 1) * FRAME_DT
    t = np.arange(0.0, t_end + 1e-9, 0.01)
    first = np.where(t < 0.05, -5.0 * sb.F_DRIVE, -sb.F_DRIVE)
    first[t >= 0.7 * t_end] = -3.0 * sb.F_DRIVE
    write_gradient_log(case, 0.0, t, first)
    later = t[t >= 0.7 * t_end]
    write_gradient_log(case, later[0], later, np.full(later.size, -sb.F_DRIVE))
    s = bedload_case.analyse(str(case)).summary
    assert s["steady_from_s"] > 0.05
    assert s["drive"] == "flowRate"
    assert s["drive_acceleration"] == pytest.approx(sb.F_DRIVE, rel=1e-12)
    tau = sb.RHO_F * sb.F_DRIVE * (sb.H / 2 - s["z_bed_m"])
    assert s["tau_b_balance_Pa"] == pytest.approx(tau, rel=1e-9)
    assert s["tau_b_cfd_Pa"] == pytest.approx(tau, rel=1e-9)


def test_slope(built, tmp_path):
    """A slope S: f = g S for the fluid, and the balance adds the grains' excess weight above
    the surface, (rho_p - rho_f) g S V_above, which the fluid stress does not carry; Theta uses
    the gravity normal to the bed, g sqrt(1 - S^2)."""
    case = tmp_path / "slope"
    S = 0.02
    sb.make_case(case, slope=S)
    s = bedload_case.analyse(str(case)).summary
    z_b = s["z_bed_m"]
    fluid = sb.RHO_F * sb.G * S * (sb.H - z_b)
    grains = (sb.RHO_P - sb.RHO_F) * sb.G * S * s["grain_volume_above_m"]
    assert s["tau_b_cfd_Pa"] == pytest.approx(fluid, rel=1e-9)
    assert s["tau_b_balance_Pa"] == pytest.approx(fluid + grains, rel=1e-12)
    assert grains == pytest.approx((sb.RHO_P - sb.RHO_F) * sb.G * S * sb.grain_volume_above(z_b),
                                   rel=1e-9)
    g_n = sb.G * math.sqrt(1 - S * S)
    assert s["Theta"] == pytest.approx((fluid + grains) / ((sb.RHO_P - sb.RHO_F) * g_n * sb.D))


def test_steady_from_overrides_the_detection(small, tmp_path):
    case = copy_of(small, tmp_path)
    s = bedload_case.analyse(str(case), steady_from=0.06).summary
    assert s["steady_from_s"] == pytest.approx(0.06)
    assert s["samples_averaged"] == 60
    assert transport_error(case, "--steady-from", "1") == (
        "nearbed transport: --steady-from 1 s is after the last frame (t = 0.119 s)")


def test_a_record_that_is_not_steady(small, tmp_path):
    """u_top grows all along: the command says there is no steady state, still writes its
    outputs (averaged over the second half, no uncertainty) and fails with --require-steady."""
    case = copy_of(small, tmp_path)
    sb.write_dump(case, sb.U0 * np.linspace(1.0, 3.0, 120))
    proc = subprocess.run(NEARBED + ["transport", str(case), "--require-steady"],
                          capture_output=True, text=True)
    assert proc.returncode == 1
    lines = proc.stderr.splitlines()
    assert lines[0].startswith("nearbed transport: warning: no steady state: the MSER-5 "
                               "truncation point t = ")
    assert lines[0].endswith("lies in the second half of the record (t = 0 .. 0.119 s); run "
                             "longer; q is the mean from t = 0.06 s without an uncertainty")
    assert lines[1].endswith("run longer (--require-steady)")
    s = json.loads((case / "transport.json").read_text())
    assert s["steady"] is False and s["q_uncertainty"] is None and s["steady_from_s"] is None
    assert s["averaged_from_s"] == pytest.approx(0.06)
    assert "(NOT STEADY, mean from t = 0.060 s; 60 frames)" in proc.stdout
    assert (case / "transport.png").exists()


def test_records_too_short(built, tmp_path):
    """Forty frames: too few for MSER-5 (50).  Sixty frames correlated over tau_int = 9.5
    frames (phi = 0.9): the steady start is found, but the plateau criterion
    B^3 > 2 n (s_B / s_1)^4, with (s_B / s_1)^2 up to 2 tau_int = 19, needs blocks of about
    40 frames, not 8 of them: the mean of the steady part has no error, and the summary keeps
    its steady start."""
    case = tmp_path / "forty"
    sb.make_case(case, nframes=40, steady_start=0)
    res = bedload_case.analyse(str(case))
    assert res.steady is None and not res.start_is_steady
    assert res.failure == ("record too short for the steady-state detection: 40 samples, MSER-5 "
                           "needs at least 50 (10 batches of 5)")
    case = tmp_path / "sixty"
    sb.make_case(case, nframes=60, steady_start=0, phi=0.9)
    res = bedload_case.analyse(str(case))
    assert res.steady is None and res.start_is_steady
    assert res.failure.startswith("steady part too short for the block-averaging error: ")
    assert res.summary["steady_from_s"] == pytest.approx(res.t[res.start])
    assert res.summary["q_uncertainty"] is None


def test_an_incomplete_last_frame_or_record_line_is_left_out(small, tmp_path):
    case = copy_of(small, tmp_path)
    dump = case / "DEM" / "post" / "particles.dump"
    dump.write_text("".join(dump.read_text().splitlines(True)[:-2]))
    record = case / "CFD" / "postProcessing" / "coupling" / "0" / "coupling.dat"
    record.write_text(record.read_text() + "0.13 250 1e-6")
    res = bedload_case.analyse(str(case))
    assert len(res.t) == 119
    assert res.warnings == [
        f"{dump}: ends inside frame 119 (timestep 11900): 248 of 250 atom lines; that frame "
        f"is left out", f"{record}: the last line is incomplete; it is left out"]


def edit_log(case, old, new):
    log = case / "DEM" / "log.liggghts"
    text = log.read_text()
    assert old in text
    log.write_text(text.replace(old, new))


def break_dump(case, fn):
    dump = case / "DEM" / "post" / "particles.dump"
    dump.write_text(fn(dump.read_text()))


LOG = "DEM/log.liggghts"
DUMP = "DEM/post/particles.dump"
RECORD = "CFD/postProcessing/coupling/0/coupling.dat"
BROKEN = {
    "no log": (lambda c: (c / LOG).unlink(),
               "{c}/DEM/log.liggghts not found (the LIGGGHTS log with the 'nearbed:' line)"),
    "no nearbed line": (lambda c: (c / LOG).write_text("LIGGGHTS\n"),
                        "{c}/DEM/log.liggghts: no 'nearbed:' parameter line"),
    "missing keys": (lambda c: edit_log(c, " H=0.02 drive=0", ""),
                     "{c}/DEM/log.liggghts: the 'nearbed:' line lacks H, drive"),
    "not a number": (lambda c: edit_log(c, "D=0.001", "D=1mm"),
                     "{c}/DEM/log.liggghts: line 2: nearbed: D=1mm is not a number"),
    "negative": (lambda c: edit_log(c, "nu=0.0001", "nu=-0.0001"),
                 "{c}/DEM/log.liggghts: nearbed: nu=-0.0001 must be > 0"),
    "light grains": (lambda c: edit_log(c, "rho_p=2500.0", "rho_p=900"),
                     "{c}/DEM/log.liggghts: nearbed: rho_p=900 must exceed rho_f=1000"),
    "bad drive": (lambda c: edit_log(c, "drive=0", "drive=2"),
                  "{c}/DEM/log.liggghts: nearbed: drive=2 must be 0 or 1"),
    "no gradP": (lambda c: edit_log(c, " gradP=-0.2", ""),
                 "{c}/DEM/log.liggghts: the 'nearbed:' line lacks gradP (needed with drive=0)"),
    "no S": (lambda c: edit_log(c, "drive=0", "drive=1"),
             "{c}/DEM/log.liggghts: the 'nearbed:' line lacks S (needed with drive=1)"),
    "no dump": (lambda c: (c / DUMP).unlink(),
                "particle dump {c}/DEM/post/particles.dump not found"),
    "dump missing a line": (
        lambda c: break_dump(c, lambda t: "".join(
            line for k, line in enumerate(t.splitlines(True)) if k != 258)),
        "{c}/DEM/post/particles.dump: line 259: frame 0 (timestep 0) has 249 of 250 atom lines"),
    "no type column": (
        lambda c: break_dump(c, lambda t: t.replace("ITEM: ATOMS id type radius",
                                                    "ITEM: ATOMS id kind radius")),
        "{c}/DEM/post/particles.dump: the dump lacks the column(s) type (has id kind radius x y "
        "z vx vy vz; needs type radius z vx)"),
    "odd type": (
        lambda c: break_dump(c, lambda t: t.replace("\n1 2 0.0005", "\n1 3 0.0005")),
        "{c}/DEM/post/particles.dump: frame 0 (timestep 0) has particles of type 3; expected 1 "
        "(mobile) and 2 (frozen)"),
    "no mobile grains": (
        lambda c: break_dump(c, lambda t: t.replace(" 1 0.0005 ", " 2 0.0005 ")),
        "{c}/DEM/post/particles.dump: frame 0 (timestep 0) has no mobile (type 1) particles"),
    "no cell centres": (
        lambda c: (c / "CFD" / "0" / "C").unlink(),
        "{c}/CFD/0/C not found: write the cell centres with `postProcess -func writeCellCentres "
        "-time 0` in {c}/CFD"),
    "no fields": (
        lambda c: [shutil.rmtree(d) for d in (c / "CFD").iterdir()
                   if d.name not in ("0", "postProcessing")],
        "nearbed transport: {c}/CFD: no time directory with U and voidfraction (other than the "
        "initial 0)"),
    "no voidfraction": (
        lambda c: [(d / "voidfraction").unlink() for d in (c / "CFD").iterdir()
                   if d.name not in ("0", "postProcessing")],
        "nearbed transport: {c}/CFD: no time directory with U and voidfraction (other than the "
        "initial 0)"),
    "wrong depth": (
        lambda c: edit_log(c, "H=0.02", "H=0.021"),
        "{c}/CFD: the mesh spans z = 0 .. 0.02 m, the 'nearbed:' line zfloor = 0, zfloor + H = "
        "0.021 m"),
    "binary field": (
        lambda c: (c / "CFD" / "0.119" / "U").write_text(
            (c / "CFD" / "0.119" / "U").read_text().replace("ascii", "binary")),
        "{c}/CFD/0.119/U: binary format (writeFormat binary in system/controlDict); nearbed "
        "reads ASCII fields: set writeFormat ascii and writeCompression off in "
        "system/controlDict and run foamFormatConvert in the case"),
    "field of another mesh": (
        lambda c: (c / "CFD" / "0.119" / "voidfraction").write_text(
            sb.foam_file("volScalarField", "voidfraction", np.ones(10))),
        "{c}/CFD/0.119/voidfraction has 10 cells, the cell centres 160"),
    "no coupling record": (
        lambda c: shutil.rmtree(c / "CFD" / "postProcessing"),
        "no coupling record {c}/CFD/postProcessing/coupling/<t0>/coupling.dat"),
    "record without header": (
        lambda c: (c / RECORD).write_text("\n".join(
            line for line in (c / RECORD).read_text().splitlines()
            if not line.startswith("# time"))),
        "{c}/CFD/postProcessing/coupling/0/coupling.dat: no '# time ...' line naming the columns "
        "before the data"),
    "record without impulse": (
        lambda c: (c / RECORD).write_text((c / RECORD).read_text().replace("impulse_x", "drag_x")),
        "{c}/CFD/postProcessing/coupling/0/coupling.dat: no column impulse_x (has time particles "
        "drag_x impulse_y impulse_z fluid_x fluid_y fluid_z)"),
    "record with a bad line": (
        lambda c: (c / RECORD).write_text(
            (c / RECORD).read_text().replace("\n0.02 ", "\n0.02 x ", 1)),
        "{c}/CFD/postProcessing/coupling/0/coupling.dat: line 5: 9 values '0.02 x 250 "
        "3.0000000000000004e-07 0 0 -3.0000000000000004e-0', the header names 8 columns"),
    "dump and record apart in time": (
        lambda c: edit_log(c, "zfloor=0.0", "zfloor=0.0 tstart=100"),
        "the dump's times t = 100 .. 100.119 s (tstart + step dt) do not overlap those of "
        "{c}/CFD/postProcessing/coupling/0/coupling.dat, t = 0.01 .. 0.12 s: reset the DEM "
        "timestep to 0 where the coupled run starts, or give tstart on the 'nearbed:' line"),
}


@pytest.mark.parametrize("name", sorted(BROKEN))
def test_error_messages(small, tmp_path, name):
    case = copy_of(small, tmp_path)
    breaker, message = BROKEN[name]
    breaker(case)
    got = transport_error(case)
    message = message.format(c=case)
    if not message.startswith("nearbed transport: "):
        message = "nearbed transport: " + message
    assert got == message


def test_error_from_the_command_line(small, tmp_path):
    case = copy_of(small, tmp_path)
    (case / "CFD" / "0" / "C").unlink()
    proc = subprocess.run(NEARBED + ["transport", str(case)], capture_output=True, text=True)
    assert proc.returncode == 1
    assert proc.stderr == (f"nearbed transport: {case}/CFD/0/C not found: write the cell "
                           f"centres with `postProcess -func writeCellCentres -time 0` in "
                           f"{case}/CFD\n")
    assert proc.stdout == ""
