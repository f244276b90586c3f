"""The classification of `nearbed bench stability` (scripts/nearbedlib/bench_stability.py) on
synthetic records whose class is known: the relaxation of velocity Verlet written out here for
a constant drag coefficient, w(n+1) = (1 - h) w(n) (nearbed_drag_scheme.h), settles monotonically
for h <= 1, oscillates for 1 < h < 2 and grows for h > 2; and the messages of fix nearbed/drag
and of the coupling as their doc pages give them."""
import math

import numpy as np
import pytest

from nearbedlib import bench_stability as bs


def settling_record(h, steps=80, v_t=-1.0):
    """Full-step velocities and drag of a sphere settling from rest with the explicit drag in
    velocity Verlet, in units of the terminal velocity and the submerged weight: the drag is
    evaluated at the half-step velocity, v(n+3/2) = v(n+1/2) + h (v_t - v(n+1/2))."""
    half = 0.5 * h * v_t                      # the setup's force (no drag at rest), half a kick
    v_full, drag = [0.0], [0.0]
    for _ in range(steps):
        f = -half / -v_t                       # the drag over the weight, at the half step
        new_half = half + h * (v_t - half)
        v_full.append(0.5 * (half + new_half))
        drag.append(f)
        half = new_half
    return np.array(v_full), np.array(drag)


def frames_of(v, drag, component=2):
    """The per-frame dicts measure() reads, one particle."""
    out = []
    for vi, fi in zip(v, drag):
        fr = {k: np.zeros(1) for k in ("vx", "vy", "vz", "f_drag[1]", "f_drag[2]", "f_drag[3]")}
        fr[("vx", "vy", "vz")[component]][0] = vi
        fr[f"f_drag[{component + 1}]"][0] = fi
        out.append(fr)
    return out


def evidence(h):
    v, drag = settling_record(h)
    return bs.measure(frames_of(v, drag), [2.0], ke_ref=0.5 * 2.0 * 1.0, u_ref=1.0, f_ref=1.0,
                      target=-1.0, start=0.0, component=2)


QUIET = bs.scan_output("")


@pytest.mark.parametrize("h,expected", [(0.3, "stable"), (1.0, "stable"), (1.3, "oscillating"),
                                        (1.9, "oscillating"), (2.1, "blowup"), (3.0, "blowup")])
def test_explicit_relaxation_is_classified_by_its_factor(h, expected):
    ev = evidence(h)
    assert bs.classify(0, QUIET, ev) == expected, ev


def test_monotone_relaxation_has_no_overshoot_and_reaches_the_target():
    ev = evidence(0.5)
    assert ev["overshoot"] == 0.0
    assert ev["alternations"] == 0
    assert ev["terminal_error"] < 1e-12
    assert ev["finite"] and not ev["blowup"]


def test_overshoot_is_a_fraction_of_the_approach():
    x = np.array([0.0, -0.6, -1.05, -0.99, -1.0])
    assert bs.overshoot(x, -1.0, 0.0) == pytest.approx(0.05)
    assert bs.overshoot(-x, 1.0, 0.0) == pytest.approx(0.05)      # from below
    assert bs.overshoot([2.0, 1.5, 1.2, 1.0], 1.0, 2.0) == 0.0       # from above, monotone
    assert bs.overshoot([2.0, 0.9, 1.0], 1.0, 2.0) == pytest.approx(0.1)


def test_alternations_count_direction_changes_beyond_the_tolerance():
    assert bs.alternations([0, 1, 0, 1, 0, 1], 1.0) == 4
    assert bs.alternations([0, 1, 2, 3, 2, 1], 1.0) == 1             # one turn
    # a period-2 ripple below ALTERNATION_TOL of the scale is noise
    ripple = 1.0 + 0.5 * bs.ALTERNATION_TOL * (-1.0) ** np.arange(20)
    assert bs.alternations(ripple, 1.0) == 0
    assert bs.alternations(ripple, 0.1) == 18
    # a resolved oscillation (20 samples per period) turns twice per period, not every step
    smooth = np.sin(2 * np.pi * np.arange(200) / 20)
    assert bs.alternations(smooth, 1.0) <= 1


def test_a_two_cycle_of_the_drag_is_oscillating_though_the_full_step_velocity_is_steady():
    """Velocity Verlet's full-step velocity is the mean of two half steps: a 2-cycle of the
    half-step velocity (a drag alternating between two values) leaves it constant."""
    v = np.full(40, -0.95)
    drag = 1.0 + 0.2 * (-1.0) ** np.arange(40)
    ev = bs.measure(frames_of(v, drag), [1.0], 0.5, 1.0, 1.0, target=-1.0, start=0.0)
    assert ev["overshoot"] == 0.0 and ev["alternations"] >= bs.ALTERNATION_MIN
    assert bs.classify(0, QUIET, ev) == "oscillating"


def test_kinetic_energy_blowup():
    ke_ref = 1.0
    assert bs.kinetic_energy_blowup(np.full(30, 50.0), ke_ref) is False
    assert bs.kinetic_energy_blowup(np.r_[np.ones(10), 150.0, np.ones(10)], ke_ref) is True
    grow = 1.2 ** np.arange(40) * 1e-2           # beyond ke_ref and growing: without bound
    assert grow[-1] < bs.BLOWUP_FACTOR * ke_ref
    assert bs.kinetic_energy_blowup(grow, ke_ref) is True
    assert bs.kinetic_energy_blowup(grow * 1e-3, ke_ref) is False   # growing, still below it
    assert bs.kinetic_energy_blowup([], ke_ref) is False


FIX = "ERROR: Fix nearbed/drag (id drag): "
MESSAGES = {
    "refused_start": FIX + "the explicit drag is unstable: atom 1 has tau = m/(3 pi mu D A) = "
                           "0.147222 (A = 1), dt = 14.7222 gives dt/tau = 100, not below the "
                           "limit 2 of the scheme; a stable time step is below 0.294444",
    "refused_step": "ERROR on proc 0: Fix nearbed/drag (id drag): the explicit drag is unstable "
                    "at step 6: atom 1 has tau = m/(3 pi mu D A) = 0.015855 (A = 5.93335), dt = "
                    "0.0329257 gives dt/tau = 2.07667, not below the limit 2 of the scheme",
    "lost": FIX + "1 particles of group 'all' were lost during the run (1 at its start, 0 at "
                  "its end): they left the box or were deleted",
    "bound": "ERROR on proc 0: Fix nearbed/drag (id drag): atom 3 moves at |v| = 12, velocity "
             "(12, 0, 0), beyond the velocity bound vmax = 1 = 10 x (...) at step 40",
    "nonfinite": "ERROR on proc 0: Fix nearbed/drag (id drag): atom 1: velocity (nan, 0, 0) is "
                 "not finite",
    "residual": "smoothSolver:  Solving for Ux, Initial residual = nan, Final residual = nan",
    "outside": "--> FOAM FATAL ERROR: \n    Particles outside the fluid domain (they left it "
               "through a wall):\n    atom 4 at (0.001 0.002 -0.0004)",
    "spread": "--> FOAM FATAL ERROR: \n    3 cells still have a solid fraction above 1 - "
              "voidfractionMin = 0.99 after 200 spreading iterations",
    "warning": "WARNING: fix nearbed/drag (id drag): the frozen drag oscillates at the run's "
               "start: atom 1 has tau = m/(3 pi mu D A) = 0.147222 (A = 1)",
    "relaxation": "    relaxation number 32 > 10: particles relax within one fluid step to a "
                  "fluid velocity frozen over it, and beyond this limit the coupled relaxation "
                  "oscillated in the stability map (docs/bench_stability.md)",
    "fluid_relaxation": "    fluid relaxation number 2.5 > 1: with momentumSource explicit the "
                        "fluid's relaxation towards its particles overshoots within a fluid step",
}
BANNER = ("trapFpe: Floating point exception trapping enabled (FOAM_SIGFPE).\n"
          "fileModificationChecking : Monitoring run-time modified files using timeStampMaster\n"
          "Using information 'inf' bytes\n")


def test_scan_output_reads_the_messages():
    quiet = bs.scan_output(BANNER)
    assert not any(quiet[k] for k in ("nan", "lost", "refused", "eps", "warned", "velocity_bound"))
    assert quiet["refused_step"] is None and quiet["message"] == ""
    f = bs.scan_output(BANNER + MESSAGES["refused_start"])
    assert f["refused"] and f["refused_step"] == 0 and f["message"].startswith("ERROR: Fix")
    f = bs.scan_output(MESSAGES["refused_step"])
    assert f["refused"] and f["refused_step"] == 6 and not f["nan"]
    assert bs.scan_output(MESSAGES["lost"])["lost"]
    assert bs.scan_output(MESSAGES["outside"])["lost"]
    assert bs.scan_output(MESSAGES["bound"])["velocity_bound"]
    assert bs.scan_output(MESSAGES["nonfinite"])["nan"]
    assert bs.scan_output(MESSAGES["residual"])["nan"]
    assert bs.scan_output(MESSAGES["spread"])["eps"]
    f = bs.scan_output(MESSAGES["warning"] + "\n" + MESSAGES["relaxation"])
    assert f["warned"] and f["warned_relaxation"] and not f["refused"]
    assert not f["warned_fluid_relaxation"]
    f = bs.scan_output(MESSAGES["fluid_relaxation"])
    assert f["warned_fluid_relaxation"] and not f["warned_relaxation"]


def test_classify_takes_the_first_class_that_applies():
    calm = dict(finite=True, blowup=False, overshoot=0.0, alternations=0, clamped=0)
    scan = bs.scan_output
    assert bs.classify(0, QUIET, calm) == "stable"
    assert bs.classify(1, scan(MESSAGES["refused_start"]), calm) == "refused"
    # the velocity bound is the fix's blow-up check, whatever else the run printed
    assert bs.classify(1, scan(MESSAGES["bound"] + MESSAGES["lost"]), calm) == "blowup"
    assert bs.classify(1, scan(MESSAGES["lost"]), dict(calm, blowup=True)) == "blowup"
    assert bs.classify(1, scan(MESSAGES["nonfinite"]), calm) == "nan"
    assert bs.classify(0, QUIET, dict(calm, finite=False)) == "nan"
    assert bs.classify(1, scan(MESSAGES["lost"]), calm) == "lost"
    assert bs.classify(0, QUIET, dict(calm, clamped=4)) == "eps"
    assert bs.classify(1, scan(MESSAGES["spread"]), calm) == "eps"
    assert bs.classify(2, QUIET, calm) == "error"
    assert bs.classify(0, scan(MESSAGES["warning"]), dict(calm, overshoot=0.02)) == "oscillating"
    assert bs.classify(0, QUIET, dict(calm, overshoot=0.5 * bs.OVERSHOOT_TOL)) == "stable"
    assert bs.classify(0, QUIET, dict(calm, alternations=bs.ALTERNATION_MIN)) == "oscillating"
    assert bs.classify(0, QUIET, dict(calm, bed_moved=True)) == "oscillating"
    assert set(bs.FAILURES) < set(bs.CLASSES)


def test_phi_rms_is_of_the_second_half_of_the_record():
    """A bed at rest below its threshold: Phi(t) over the second half only (the saved bed's
    settling at the start is left out); a sine of amplitude a has rms a / sqrt(2)."""
    t = np.linspace(0.0, 2.0, 2001)
    q = np.where(t < 1.0, 5.0, 3e-3 * np.sin(2 * np.pi * 10 * t))
    assert bs.phi_rms(t, q, 1.0) == pytest.approx(3e-3 / np.sqrt(2), rel=1e-3)
    assert bs.phi_rms(t, 2 * q, 2.0) == pytest.approx(bs.phi_rms(t, q, 1.0))


def test_packed_bed_rows_in_the_tables():
    """The packed bed's rows are grouped by law, counted with the coupled layer and with the
    coupling's warnings, and plotted on their relaxation numbers."""
    def row(model, h, cls, warned_relaxation):
        return dict(scenario="packedbed", scheme="explicit", model=model, density_ratio=2.5,
                    re_p=float("nan"), cells_per_d=float("nan"), source="",
                    held_over_tau_p=h / 15, h_ref=h, cls=cls, warned=False,
                    warned_relaxation=warned_relaxation, warned_courant=False,
                    warned_fluid_relaxation=False)
    rows = [row("ewy", 0.55, "stable", False), row("ewy", 2.2, "stable", True),
            row("ewy", 5.5, "oscillating", True), row("A2", 0.66, "stable", False)]
    o = {x["value"]: x for x in bs.onsets(rows)}
    assert o["ewy"]["first_bad"]["h_ref"] == 5.5 and o["ewy"]["last_stable"]["h_ref"] == 2.2
    assert o["A2"]["first_bad"] is None
    assert [a["layer"] for a in bs.check_agreement(rows)] == ["coupled"]
    c = {x["check"]: x for x in bs.coupling_agreement(rows)}["relaxation number dt_f/tau_p"]
    assert (c["warned_bad"], c["warned_stable"], c["quiet_stable"]) == (1, 1, 2)
    assert "| packedbed | explicit | model = ewy | 3 |" in bs.markdown(rows)
    assert [p[5] for p in bs._panels(rows)] == ["packedbed"]


def test_report_tables_from_rows():
    """onsets() and check_agreement() on hand-made rows."""
    def row(scheme, ratio, cls, warned=False):
        return dict(scenario="settle", scheme=scheme, density_ratio=2.5, re_p=1.0,
                    cells_per_d=float("nan"), source="", held_over_tau_p=ratio, h_ref=ratio,
                    cls=cls, warned=warned, warned_relaxation=False, warned_courant=False)
    rows = [row("explicit", 0.5, "stable"), row("explicit", 0.9, "oscillating"),
            row("explicit", 1.5, "oscillating", True), row("explicit", 3.0, "refused"),
            row("exponential", 3.0, "stable"), row("exponential", 30.0, "oscillating")]
    o = {x["scheme"]: x for x in bs.onsets(rows)}
    assert o["explicit"]["first_bad"]["h_ref"] == 0.9
    assert o["explicit"]["first_fail"]["cls"] == "refused"
    assert o["explicit"]["last_stable"]["h_ref"] == 0.5
    assert o["exponential"]["first_fail"] is None
    a = {x["scheme"]: x for x in bs.check_agreement(rows)}
    assert [r["h_ref"] for r in a["explicit"]["missed"]] == [0.9]
    assert a["explicit"]["alarms"] == [] and a["exponential"]["bad"] == 1
    text = bs.markdown(rows)
    assert "| settle | explicit | Re_p = 1 | 4 |" in text


def test_sweep_covers_every_scheme_and_the_parameters_of_the_issue():
    specs = bs.sweep_specs()
    rows = [s["row"] for s in specs]
    assert {r["scheme"] for r in rows} == set(bs.SCHEMES)
    dem = [r for r in rows if r["scenario"] not in bs.COUPLED_SCENARIOS]
    assert min(r["held_over_tau_p"] for r in dem) <= 0.03 and max(r["held_over_tau_p"] for r in dem) >= 100
    assert {r["density_ratio"] for r in dem} == {1.05, 1.5, 2.5, 8.0}
    assert min(r["re_p"] for r in rows if r["scenario"] == "settle") == 0.1
    assert max(r["re_p"] for r in rows if r["scenario"] == "settle") == 100
    coupled = [r for r in rows if r["scenario"] == "coupled"]
    assert {round(r["cells_per_d"], 3) for r in coupled} == {0.333, 0.5, 1.0}
    assert {r["source"] for r in coupled} == {"semiImplicit", "explicit"}
    # frozen holds the drag over FROZEN_STEPS DEM steps; the held interval is what is swept
    frozen = [r for r in dem if r["scheme"] == "frozen"]
    assert all(r["steps_held"] == bs.FROZEN_STEPS for r in frozen)
    assert all(math.isclose(r["dt_dem_over_tau_p"] * r["steps_held"], r["held_over_tau_p"])
               for r in rows if r["scenario"] != "packedbed")
    # the packed bed: a hindered and a wall-only law, each over several fluid steps
    packed = [r for r in rows if r["scenario"] == "packedbed"]
    assert {r["model"] for r in packed} == {"ewy", "A2", "A1", "standard"}
    assert all(len({r["steps_held"] for r in packed if r["model"] == m}) >= 3
               for m in ("ewy", "A2"))


def test_full_grid_contains_the_default_one():
    """--full refines every axis of the default sweep and keeps its points."""
    for key, values in bs.SWEEP.items():
        if key == "packed":         # per law: its fluid steps
            full = dict(bs.FULL[key])
            assert set(dict(values)) == set(full)
            for model, couples in values:
                assert set(couples) < set(full[model]), model
            continue
        assert set(values) <= set(bs.FULL[key]), key
        assert len(bs.FULL[key]) > len(values), key
    assert len(bs.sweep_specs(full=True)) > 3 * len(bs.sweep_specs())


def test_csv_round_trip_and_update_of_one_scenario(tmp_path, monkeypatch):
    """--update replaces the rows of the scenarios run and keeps the others' (no runs here)."""
    def row(scenario, cls):
        r = {k: None for k in bs.COLUMNS}
        r.update(scenario=scenario, scheme="explicit", density_ratio=2.5, re_p=1.0,
                 cells_per_d=1.0, source="semiImplicit", held_over_tau_p=0.5, h_ref=0.5,
                 cls=cls, warned=False, warned_relaxation=True, warned_courant=False,
                 warned_cells=False, warned_fluid_relaxation=False, message="")
        return r
    bs.write_csv(tmp_path / "stability_map.csv", [row("settle", "stable"), row("coupled", "stable")])
    back = bs.read_csv(tmp_path / "stability_map.csv")
    assert [r["scenario"] for r in back] == ["settle", "coupled"]
    assert back[1]["warned_relaxation"] is True and back[0]["held_over_tau_p"] == 0.5
    monkeypatch.setattr(bs, "run_sweep", lambda specs, *a, **k: [row("coupled", "oscillating")])
    monkeypatch.setattr(bs, "plot_map", lambda path, rows: None)
    parser = __import__("argparse").ArgumentParser()
    bs.add_subcommand(parser.add_subparsers())
    args = parser.parse_args(["stability", "--scenarios", "coupled", "--update",
                              "--output", str(tmp_path)])
    assert bs.cmd_stability(args) == 0
    rows = bs.read_csv(tmp_path / "stability_map.csv")
    assert sorted((r["scenario"], r["cls"]) for r in rows) == [("coupled", "oscillating"),
                                                               ("settle", "stable")]


def test_the_maps_coupling_limit_is_the_solvers():
    """The map draws the coupling's relaxation-number warning, read through the C interface:
    it must be the constant the solver warns with (kRelaxationLimit in nearbed_exchange.h)."""
    import re
    from pathlib import Path
    from nearbedlib import drag_law
    src = (Path(__file__).resolve().parents[2] / "liggghts_src" / "nearbed_exchange.h").read_text()
    value = re.search(r"constexpr double kRelaxationLimit = ([0-9.eE+-]+);", src)
    assert value and float(value.group(1)) == drag_law.coupling_limit("relaxation")
