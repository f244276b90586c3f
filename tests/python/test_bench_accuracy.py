"""The pure parts of `nearbed bench accuracy` (scripts/nearbedlib/bench_accuracy.py): the error
against the reference with its uncertainty, the combination of runs from several initial states,
the 5 % verdict, the Pareto front, the per-setting summary of a ledger, and the Allrun
arguments of a setting. Known inputs, values worked by hand."""
import math
import os
import re

import numpy as np
import pytest

from nearbedlib import case_settings, environment, study_filter
from nearbedlib import bench_accuracy as ba


def test_relative_error_and_its_uncertainty():
    # 1.05 +- 0.021 against 1.00 +- 0.02: 5 %, relative errors 2 % and 2 % in quadrature
    e, s = ba.relative_error(1.05, 0.021, 1.0, 0.02)
    assert e == pytest.approx(0.05)
    assert s == pytest.approx(1.05 * math.sqrt(0.02 ** 2 + 0.02 ** 2))
    # an exact reference leaves the run's own relative error, scaled by the ratio
    e, s = ba.relative_error(0.9, 0.009, 2.0, 0.0)
    assert e == pytest.approx(-0.55)
    assert s == pytest.approx(0.45 * 0.01)


def test_relative_error_against_sampling():
    """The first-order propagation against the spread of the ratio of two normal samples
    with small relative errors."""
    rng = np.random.default_rng(3)
    a = rng.normal(3.0, 0.03, 200000)
    b = rng.normal(2.0, 0.04, 200000)
    _, s = ba.relative_error(3.0, 0.03, 2.0, 0.04)
    assert np.std(a / b - 1) == pytest.approx(s, rel=0.02)


def test_relative_error_without_uncertainty_is_nan():
    e, s = ba.relative_error(1.1, math.nan, 1.0, 0.01)
    assert e == pytest.approx(0.1) and math.isnan(s)


def test_combine_inverse_variance():
    mean, err, chi2 = ba.combine([1.0, 1.2], [0.1, 0.1])
    # consistent estimates (chi2/dof < 1): the plain inverse-variance error
    mean, err, chi2 = ba.combine([1.0, 1.05], [0.1, 0.1])
    assert mean == pytest.approx(1.025)
    assert chi2 == pytest.approx(2 * 0.25 ** 2)        # (0.025/0.1)^2 twice, 1 dof
    assert err == pytest.approx(0.1 / math.sqrt(2))
    # scattered beyond their errors: the error scaled by sqrt(chi2/dof) (PDG scale factor)
    mean, err, chi2 = ba.combine([1.0, 1.2], [0.1, 0.1])
    assert mean == pytest.approx(1.1)
    assert chi2 == pytest.approx(2.0)                  # (0.1/0.1)^2 + (0.1/0.1)^2, 1 dof
    assert err == pytest.approx(0.1 / math.sqrt(2) * math.sqrt(2.0))
    mean, err, chi2 = ba.combine([1.0, 2.0], [0.1, 0.2])   # weights 100 and 25
    assert mean == pytest.approx(1.2)
    assert chi2 == pytest.approx(100 * 0.2 ** 2 + 25 * 0.8 ** 2)
    assert err == pytest.approx(math.sqrt(chi2 / 125))


def test_combine_one_or_without_errors():
    assert ba.combine([2.5], [0.1])[:2] == (2.5, pytest.approx(0.1))
    assert math.isnan(ba.combine([2.5], [0.1])[2])
    # without blocking errors, the scatter of independent runs: std / sqrt(n)
    mean, err, chi2 = ba.combine([1.0, 2.0], [0.1, math.nan])
    assert mean == 1.5 and err == pytest.approx(0.5) and math.isnan(chi2)
    mean, err, _ = ba.combine([1.0, 2.0, 4.0], [math.nan] * 3)
    assert err == pytest.approx(math.sqrt(7 / 3) / math.sqrt(3))
    assert math.isnan(ba.combine([2.5], [math.nan])[1])
    with pytest.raises(ValueError):
        ba.combine([], [])


@pytest.mark.parametrize("err,sigma,expected", [
    (0.01, 0.01, "within"),         # 0.01 + 0.02 < 0.05
    (-0.02, 0.014, "within"),       # 0.048
    (-0.02, 0.016, "unresolved"),   # 0.052: 2 sigma reach beyond 5 %
    (0.04, 0.01, "unresolved"),     # 0.02 .. 0.06
    (0.10, 0.02, "beyond"),         # 0.06 > 0.05
    (-0.08, 0.01, "beyond"),
    (0.0, math.nan, "unresolved"),
])
def test_verdict(err, sigma, expected):
    assert ba.verdict(err, sigma) == expected


def test_pareto_front():
    costs = [1.0, 2.0, 3.0, 4.0, 0.5]
    errors = [0.5, 0.1, 0.2, 0.05, -0.9]        # |error| counts
    assert ba.pareto_front(costs, errors) == [4, 0, 1, 3]   # 2 is beaten by 1
    # a tie is not a domination; a point equal in cost and worse in error is
    assert ba.pareto_front([1, 1, 1], [0.1, 0.1, 0.2]) == [0, 1]
    assert ba.pareto_front([2.0], [0.3]) == [0]


def row(label, value, error, cpu, wall, end=15.0, axis="x", shift=0.0):
    return dict(kind="bedload", label=label, axis=axis, shift=shift, point="", couple=50,
                dt=1e-5, mesh="8x4x17", filter=2.0, cells_h=0.5, cells_z=1.0,
                voidfraction="divided", model="A2", end_s=end, value=value, value_error=error,
                steady_from_s=3.0, reference_value=math.nan, cpu_s=cpu, wall_s=wall, case="")


def test_summarise_bedload():
    rows = [row("reference", 1.0e-6, 2e-8, 2000, 4000, axis="reference"),
            row("reference", 1.04e-6, 2e-8, 2200, 4400, axis="reference", shift=0.5),
            row("fast", 1.05e-6, 3e-8, 300, 900, axis="coupling interval")]
    ref, fast = ba.summarise_bedload(rows)
    # chi2/dof = 2: the inverse-variance error 2e-8/sqrt(2) scaled by sqrt(2)
    assert ref.value == pytest.approx(1.02e-6) and ref.value_error == pytest.approx(2e-8)
    assert ref.chi2 == pytest.approx(2.0)
    assert ref.cpu_per_s == pytest.approx(4200 / 30) and ref.verdict == "reference"
    assert ref.error == 0.0 and ref.speedup_cpu == pytest.approx(1.0)
    e, s = ba.relative_error(1.05e-6, 3e-8, 1.02e-6, 2e-8)
    assert fast.error == pytest.approx(e) and fast.error_uncertainty == pytest.approx(s)
    assert fast.verdict == ba.verdict(e, s) == "unresolved"   # +2.9 % +- 3.6 %
    assert fast.speedup_cpu == pytest.approx((4200 / 30) / (300 / 15))
    assert fast.speedup_wall == pytest.approx((8400 / 30) / (900 / 15))
    table = ba.table_rows([ref, fast])
    assert [t["runs"] for t in table] == [2, 1] and table[0]["simulated_s"] == 30.0


def test_a_run_too_short_for_the_clock_has_no_speedup():
    """The solver's ClockTime counts whole seconds: a short run on an idle machine reports 0 s
    of wall time; its speed-up is unknown (NaN), not a division by zero."""
    rows = [row("reference", 1.0e-6, 2e-8, 2, 1, axis="reference"),
            row("default", 1.0e-6, 2e-8, 1, 0, axis="default")]
    ref, default = ba.summarise_bedload(rows)
    assert math.isnan(default.speedup_wall) and default.speedup_cpu == pytest.approx(2.0)
    assert math.isnan(ba.speedup(1.0, 0.0)) and ba.speedup(3.0, 1.5) == 2.0


def test_summarise_fixed():
    def fixed(label, point, a, a_res, cpu, end):
        r = row(label, a, 0.0, cpu, cpu, end=end)
        r.update(kind="fixed", point=point, reference_value=a_res)
        return r
    rows = [fixed("reference", "1:1", 1.0, 1.5, 4.0, 0.1),
            fixed("reference", "2:1", 0.8, 1.2, 2.0, 0.1),
            fixed("coarse", "1:1", 1.1, 1.5, 1.0, 1.0), fixed("coarse", "2:1", 0.76, 1.2, 1.0, 1.0)]
    ref, coarse = ba.summarise_fixed(rows)
    assert ref.error == 0.0 and ref.verdict == "reference"
    assert coarse.error == pytest.approx((0.1 + 0.05) / 2)
    assert coarse.extra["max_error"] == pytest.approx(0.1)
    assert coarse.error_resolved == pytest.approx((abs(1.1 / 1.5 - 1) + abs(0.76 / 1.2 - 1)) / 2)
    assert coarse.cpu_per_s == pytest.approx(1.0)            # 2 s over 2 s simulated
    assert coarse.speedup_cpu == pytest.approx(30.0)          # 6 s over 0.2 s
    assert coarse.verdict == "beyond"


def test_fastest_within():
    rows = [row("reference", 1.0e-6, 1e-8, 2000, 2000, axis="reference"),
            row("a", 1.01e-6, 1e-8, 500, 500), row("b", 1.02e-6, 1e-8, 200, 200),
            row("c", 1.2e-6, 1e-8, 100, 100)]
    lines = ba.fastest_within(ba.summarise_bedload(rows))
    assert lines[0].startswith("bedload: cheapest within 5 % of the reference")
    assert ": b," in lines[0] and "10.00 x faster (CPU)" in lines[0]


def test_allrun_arguments():
    """The cells and the filter always, as `nearbed study filter` passes them (its runs are
    the benchmark's: study_filter.bedload_arguments); the rest only where it differs."""
    default = ba.Setting("default", "default", {})
    assert ba.allrun_arguments(default, 0.0, 15) == ["-np", "1", "-end", "15", "-mesh", "8x4x68",
                                                     "-filter", "2"]
    dt = ba.Setting("dt5e-06", "DEM time step", {"dt": 5e-6, "couple": 100})
    assert ba.allrun_arguments(dt, 0.5, 12.5)[8:] == ["-couple", "100", "-dt", "5e-06",
                                                      "-shift", "0.5"]
    same = ba.Setting("same", "x", {"couple": 25, "model": "A2"})
    assert ba.allrun_arguments(same, 0.0, 6) == ba.allrun_arguments(default, 0.0, 6)
    mesh = ba.Setting("m", "x", {"mesh": "8x4x9", "filter": 0.0, "voidfraction": "centre",
                                 "model": "ewy"})
    assert ba.allrun_arguments(mesh, 0.0, 6)[4:] == ["-mesh", "8x4x9", "-filter", "0",
                                                     "-voidfraction", "centre", "-model", "ewy"]
    for s in ba.bedload_settings():
        for shift in s.shifts:
            if s.value("dt") == ba.ALLRUN_DEFAULTS["dt"] and s.value("model") == "A2":
                couple = s.value("couple")
                assert ba.allrun_arguments(s, shift, 10) == study_filter.bedload_arguments(
                    s.value("filter"), 0.0, s.value("mesh"), shift, 10,
                    None if couple == ba.ALLRUN_DEFAULTS["couple"] else couple)


def test_allrun_defaults_are_the_cases():
    """ALLRUN_DEFAULTS is what cases/bedload/Allrun runs without options (its defaults line and
    its coupling interval for A2; its layers on the committed bed's box: 2 D x 2 D x 0.25 D)."""
    allrun = open(os.path.join(environment.CASES, "bedload", "Allrun")).read()
    line = re.search(r"^couple=\"\"; dt=(\S+); mesh=(\S+); voidfraction=(\w+);", allrun, re.M)
    assert line, "the defaults line of cases/bedload/Allrun"
    assert float(line.group(1)) == ba.ALLRUN_DEFAULTS["dt"]
    assert line.group(2) == "layers"
    assert ba.ALLRUN_DEFAULTS["mesh"] == "x".join(str(round(n)) for n in (
        ba.BOX_D[0] / 2, ba.BOX_D[1] / 2, ba.BOX_D[2] * 4))
    assert line.group(3) == ba.ALLRUN_DEFAULTS["voidfraction"]
    line = re.search(r"^filterwidth=(\S+); filterheight=(\S+)$", allrun, re.M)
    assert float(line.group(1)) == ba.ALLRUN_DEFAULTS["filter"] and float(line.group(2)) == 0
    assert re.search(r"^theta=.*; model=A2;", allrun, re.M)
    # the coupling interval Allrun chooses for A2 on its default grains and bed
    assert "nearbed couple-interval --model \"$model\"" in allrun
    dem = os.path.join(environment.CASES, "bedload", "DEM")
    grains = open(os.path.join(dem, "grains.include")).read()
    bed = open(os.path.join(dem, "bed", "small.include")).read()

    def value(text, name):
        return float(re.search(rf"^variable\s+{name}\s+\w+\s+(\S+)", text, re.M).group(1))
    n = case_settings.coupling_interval(
        "A2", value(grains, "D"), value(grains, "rhop"), value(grains, "rhof"),
        value(grains, "nu"), ba.ALLRUN_DEFAULTS["dt"], 1 - value(bed, "bed_phi"))[0]
    assert n == ba.ALLRUN_DEFAULTS["couple"]


def test_cells_per_diameter():
    assert ba.cells_per_diameter("8x4x17") == (pytest.approx(0.5), pytest.approx(1.0))
    assert ba.cells_per_diameter("16x8x17") == (pytest.approx(1.0), pytest.approx(1.0))
    h, z = ba.cells_per_diameter("5x3x6")
    assert h == pytest.approx(math.sqrt(5 / 16 * 3 / 8)) and z == pytest.approx(6 / 17)


def test_settings_labels_are_unique():
    for settings in (ba.bedload_settings(), ba.fixed_settings()):
        labels = [s.label for s in settings]
        assert len(labels) == len(set(labels))
        assert labels[0] == "reference"


def test_ledger_round_trip(tmp_path):
    """Rows appended to the ledger come back with their numbers (NaN kept) and their keys,
    which decide what a resumed benchmark skips."""
    path = tmp_path / "runs.csv"
    ledger = ba.Ledger(str(path))
    ledger.add(row("reference", 1.0e-6, math.nan, 20.5, 41.0, axis="reference"))
    ledger.add(row("fast", 1.1e-6, 3e-8, 2.0, 4.0, shift=0.5))
    rows = ba.read_ledger(str(path))
    assert [r["label"] for r in rows] == ["reference", "fast"]
    assert math.isnan(rows[0]["value_error"]) and rows[1]["value_error"] == pytest.approx(3e-8)
    assert rows[1]["couple"] == 50 and rows[1]["cpu_s"] == pytest.approx(2.0)
    assert rows[1]["filter"] == 2.0
    assert ba.Ledger(str(path)).keys() == {("bedload", "reference", 0.0, "", 15.0),
                                           ("bedload", "fast", 0.5, "", 15.0)}
    assert ba.read_ledger(str(tmp_path / "none.csv")) == []


def test_plot_writes_a_png(tmp_path):
    """Both panels, the reference at error 0 and a setting without an uncertainty."""
    rows = [row("reference", 1.0e-6, 1e-8, 2000, 2000, axis="reference"),
            row("a", 1.01e-6, math.nan, 500, 500, axis="coupling interval")]
    fixed = [dict(r, kind="fixed", point="1:1", reference_value=1.5, value=v)
             for r, v in zip(rows, (1.0, 1.1))]
    summaries = ba.summarise_bedload(rows) + ba.summarise_fixed(fixed)
    out = tmp_path / "pareto.png"
    ba.plot(str(out), summaries)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_table_order():
    s = [ba.Summary("fixed", "reference", "reference", []),
         ba.Summary("bedload", "couple100", "coupling interval", []),
         ba.Summary("fixed", "cells3", "cells per diameter", []),
         ba.Summary("bedload", "fast", "combination", []),
         ba.Summary("bedload", "reference", "reference", []),
         ba.Summary("bedload", "default", "default", [])]
    assert [(x.kind, x.label) for x in ba.by_axis(s)] == [
        ("bedload", "reference"), ("bedload", "default"), ("bedload", "couple100"),
        ("bedload", "fast"), ("fixed", "reference"), ("fixed", "cells3")]


def test_solver_times_leave_out_the_start_up(tmp_path):
    log = tmp_path / "log.nearbedFoam"
    log.write_text("Create time\n\nTime = 0.0005\n\nExecutionTime = 2.5 s  ClockTime = 3 s\n\n"
                   "Time = 0.001\n\nExecutionTime = 2.6 s  ClockTime = 3 s\n\n"
                   "Time = 0.0015\n\nExecutionTime = 2.75 s  ClockTime = 4 s\n\nEnd\n")
    cpu, wall = ba.solver_times(str(log))
    assert cpu == pytest.approx(0.25) and wall == pytest.approx(1.0)
    log.write_text("Time = 0.0005\n\nExecutionTime = 2.5 s  ClockTime = 3 s\n")
    with pytest.raises(RuntimeError, match="fewer than two"):
        ba.solver_times(str(log))


def test_the_row_takes_the_coupling_interval_the_run_used(tmp_path):
    """Without -couple Allrun chooses the interval from the law (38 DEM steps for standard on the
    committed bed): the ledger holds what the run's parameters say, not the setting's default."""
    (tmp_path / "CFD" / "constant").mkdir(parents=True)
    (tmp_path / "CFD" / "constant" / "runParameters").write_text(
        "run\n{\n    couple          38;             // DEM steps per fluid step\n"
        "    deltaT          0.00076;\n}\n")
    assert ba.coupling_interval_run(str(tmp_path)) == 38
    (tmp_path / "CFD" / "constant" / "runParameters").write_text("run\n{\n}\n")
    with pytest.raises(RuntimeError, match="no couple"):
        ba.coupling_interval_run(str(tmp_path))


def test_fastest_within_not_slower_than_the_reference():
    rows = [row("reference", 1.0e-6, 1e-8, 1000, 1000, axis="reference"),
            row("a", 1.01e-6, 1e-8, 1100, 1100)]
    (line,) = ba.fastest_within(ba.summarise_bedload(rows))
    assert "no setting within 5 % of the reference is cheaper than the reference" in line


def test_plot_without_a_reference(tmp_path):
    """Runs of some settings before the reference's: the table has no errors, the plot says so
    instead of failing on an empty log axis."""
    summaries = ba.summarise_bedload([row("default", 1.0e-6, 1e-8, 20, 20, axis="default")])
    assert math.isnan(summaries[0].error)
    out = tmp_path / "pareto.png"
    ba.plot(str(out), summaries)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_fastest_within_without_a_reference():
    (line,) = ba.fastest_within(ba.summarise_bedload([row("default", 1e-6, 1e-8, 20, 20)]))
    assert line.startswith("bedload: no reference run yet")


def test_state_spread_pools_the_settings_run_from_several_states():
    """Relative standard deviations 2 % (4 states) and 4 % (6 states), pooled by their degrees of
    freedom 3 and 5: sqrt((3 x 0.02^2 + 5 x 0.04^2) / 8); a setting of 2 states does not count."""
    def states(mean, rel, n):
        x = np.linspace(-1.0, 1.0, n)
        return mean * (1 + rel * x / x.std(ddof=1))
    groups = [states(6e-6, 0.02, 4), states(7e-6, 0.04, 6), [1e-6, 2e-6]]
    assert ba.state_spread(groups) == pytest.approx(math.sqrt((3 * 0.02 ** 2 + 5 * 0.04 ** 2) / 8))
    assert math.isnan(ba.state_spread([[1e-6, 2e-6], [3e-6]]))


def test_a_setting_run_once_gets_the_spread_of_states_as_its_error():
    """The reference from four states (relative spread 3 %), a setting run once without a
    blocking error: its error is 3 % of its q, and its verdict can then be resolved (here 20 %
    off: beyond); one whose blocking error is larger keeps it."""
    ref = [6e-6 * (1 + 0.03 * x / np.std([-1.5, -0.5, 0.5, 1.5], ddof=1))
           for x in (-1.5, -0.5, 0.5, 1.5)]
    rows = [row("reference", q, math.nan, 100, 100, axis="reference", shift=k / 4)
            for k, q in enumerate(ref)]
    rows += [row("coarse", 7.2e-6, math.nan, 10, 10, axis="cells per diameter"),
             row("noisy", 6.0e-6, 6e-7, 10, 10, axis="cells per diameter")]
    ref_s, coarse, noisy = ba.summarise_bedload(rows)
    assert coarse.value_error == pytest.approx(0.03 * 7.2e-6) and coarse.extra["spread"] == pytest.approx(0.03)
    assert coarse.verdict == "beyond"
    assert noisy.value_error == 6e-7 and "spread" not in noisy.extra
    assert "(spread of states)" in ba.markdown([ref_s, coarse, noisy])
