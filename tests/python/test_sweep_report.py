"""The Shields sweep's rows and report (nearbedlib/sweep_bedload.py), on hand-made summaries: a bed
at rest, a record that is not steady, a steady one with its error bar, and a CSV written before
the columns end_s, steady and h_mobile_D existed."""
import csv
import math

import numpy as np
import pytest

from nearbedlib import bedload_laws, bedload_runs, timeseries
from nearbedlib import sweep_bedload as sweep


def summary(theta, q, q_uncertainty, steady, phi_over_q=8.2e3):
    """A transport.json of `nearbed transport` with the entries the sweep reads."""
    return {"Theta": theta, "Theta_cfd": 0.67 * theta, "q": q, "Phi": q * phi_over_q,
            "q_nu": q * phi_over_q / 1.213, "Ga": 1.213, "Re_p": 0.3, "Re_bulk": 12.0,
            "steady_from_s": 2.7, "q_uncertainty": q_uncertainty, "steady": steady,
            "h_mobile_D": 0.76}


def write(path, rows, columns=sweep.COLUMNS):
    with open(path, "w", newline="") as f:
        f.write("# a comment line\n")
        w = csv.DictWriter(f, fieldnames=columns, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow(r)


def test_summary_row_takes_the_summary_and_marks_a_missing_error_bar():
    row = sweep.summary_row(summary(0.2, 5.25e-7, None, False), "standard", "rough", "open",
                            0.2, 10.0, 123.4)
    assert row["Theta"] == 0.2 and row["Theta_cfd"] == pytest.approx(0.134)
    assert row["q"] == 5.25e-7 and row["Phi"] == pytest.approx(5.25e-7 * 8.2e3)
    assert math.isnan(row["q_uncertainty"])          # null in the summary: no error estimate
    assert row["steady"] == 0 and row["end_s"] == 10.0 and row["h_mobile_D"] == 0.76
    assert set(row) == set(sweep.COLUMNS)


def test_report_table_and_plot(tmp_path, capsys):
    rows = [sweep.summary_row(summary(0.1, 1e-17, None, False), "A2", "rough", "open", 0.1, 10, 1),
            sweep.summary_row(summary(0.2, 5.25e-7, None, False), "A2", "rough", "open", 0.2, 10, 1),
            sweep.summary_row(summary(0.3, 6.0e-6, 1.2e-7, True), "A2", "rough", "open", 0.3, 10, 1)]
    path = tmp_path / "sweep.csv"
    write(path, rows)
    plot = tmp_path / "sweep.png"
    sweep.report(str(path), str(plot))
    lines = [l for l in capsys.readouterr().out.splitlines() if l.startswith("| A2")]
    assert len(lines) == 3
    assert "(at rest)" in lines[0]
    assert "(not steady)" in lines[1]
    assert "+- 2 %" in lines[2]                       # 1.2e-7 / 6.0e-6
    # the ratio to the cubic law at the measured Theta, by hand
    q_nu = 6.0e-6 * 8.2e3 / 1.213
    assert f"{q_nu / bedload_laws.cubic2014(0.3):.2f}" in lines[2]
    assert plot.stat().st_size > 10_000


def test_a_csv_without_the_later_columns_is_read(tmp_path, capsys):
    old = [c for c in sweep.COLUMNS if c not in ("end_s", "steady", "h_mobile_D")]
    row = sweep.summary_row(summary(0.3, 6.0e-6, 1.2e-7, True), "standard", "rough", "open",
                            0.3, 12, 1)
    path = tmp_path / "old.csv"
    write(path, [row], columns=old)
    r, = sweep.read_rows(str(path))
    assert r["Theta"] == 0.3 and math.isnan(r["end_s"]) and math.isnan(r["steady"])
    sweep.report(str(path), str(tmp_path / "old.png"))
    assert "+- 2 %" in capsys.readouterr().out


def test_a_record_without_plateau_gets_a_lower_bound_of_its_error(tmp_path, capsys):
    """q(t) strongly correlated over its 10 s (AR(1), tau_int 49.5 frames): `nearbed transport`
    gives no error bar; the sweep keeps the largest blocked error with 8 blocks as a bound."""
    rng = np.random.default_rng(11)
    t = np.arange(0.0, 10.005, 0.01)
    x = np.empty(len(t))
    prev = 0.0
    for i in range(len(t)):
        prev = 0.98 * prev + rng.normal(0.0, 1.0)
        x[i] = prev
    q = 6e-6 * (1 + 0.02 * x)
    case = tmp_path / "case"
    case.mkdir()
    np.savetxt(case / "transport.csv", np.column_stack([t, q]), delimiter=",",
               header="time,q", comments="")
    row = sweep.summary_row(summary(0.3, float(q[t >= 0.5].mean()), None, False), "A1",
                            "rough", "open", 0.3, 10, 1, case=str(case))
    assert row["q_uncertainty_min"] == pytest.approx(
        timeseries.blocking_lower_bound(q[t >= 2.7 - 1e-9]))     # from steady_from_s = 2.7
    assert row["q_uncertainty_min"] > q.std() / math.sqrt(len(q))
    # a summary of the present `nearbed transport` carries the bound: the sweep takes it
    given = dict(summary(0.3, float(q[t >= 0.5].mean()), None, False), q_uncertainty_min=1.5e-7)
    assert sweep.summary_row(given, "A1", "rough", "open", 0.3, 10, 1,
                             case=str(case))["q_uncertainty_min"] == 1.5e-7
    path = tmp_path / "sweep.csv"
    write(path, [row])
    sweep.report(str(path), str(tmp_path / "sweep.png"))
    assert "(no plateau)" in capsys.readouterr().out


def test_threshold_fit_recovers_the_form_it_fits():
    """Points of q_nu = 2 Theta (Theta^2 - 0.12^2) with 3 % noise: Theta_c within its error
    (the bedload laws' threshold form, Ouriemi et al. 2009); exact data: exact constants."""
    theta = np.array([0.15, 0.2, 0.3, 0.5])
    exact = 2.0 * theta * (theta ** 2 - 0.12 ** 2)
    a, c, dc, chi2 = sweep.threshold_fit(theta, exact, 0.03 * exact)
    assert c == pytest.approx(0.12, abs=1e-3) and a == pytest.approx(2.0, rel=1e-2)
    noisy = exact * (1 + 0.03 * np.random.default_rng(5).normal(size=theta.size))
    a, c, dc, chi2 = sweep.threshold_fit(theta, noisy, 0.03 * noisy)
    assert abs(c - 0.12) < 2 * dc and 0 < dc < 0.03


def test_the_coupling_interval_is_read_from_the_run_parameters(tmp_path):
    """The row's couple is what the case's Allrun chose (runParameters), not a copy of its rule."""
    (tmp_path / "CFD" / "constant").mkdir(parents=True)
    (tmp_path / "CFD" / "constant" / "runParameters").write_text(
        "run\n{\n    couple          5;             // DEM steps per fluid step\n"
        "    dt              1e-5;\n}\n")
    assert bedload_runs.run_parameter(str(tmp_path), "couple") == 5
    assert bedload_runs.run_parameter(str(tmp_path), "dt") == 1e-5
    assert math.isnan(bedload_runs.run_parameter(str(tmp_path), "mesh"))
    assert math.isnan(bedload_runs.run_parameter(None, "couple"))


def test_states_of_a_point_are_combined_with_their_scatter(tmp_path, capsys):
    """Two initial states of one point whose q differ by 10 % with 1 % blocking errors (chi2/dof
    = 45: the bed's drift between records, docs/validation.md): one table row with the
    inverse-variance mean and its error scaled by sqrt(chi2/dof) (timeseries.combine_estimates);
    the other point keeps its own row."""
    a = sweep.summary_row(summary(0.3, 6.0e-6, 6.0e-8, True), "A2", "rough", "open", 0.3, 10, 1)
    b = sweep.summary_row(summary(0.3, 6.6e-6, 6.6e-8, True), "A2", "rough", "open", 0.3, 10, 1,
                          shift=0.5)
    c = sweep.summary_row(summary(0.5, 3.0e-5, 3.0e-7, True), "A2", "rough", "open", 0.5, 10, 1)
    rows = sweep.combine_states([dict(a), dict(b), dict(c)])
    assert [r["states"] for r in rows] == [2, 1]
    w = np.array([1 / 6.0e-8 ** 2, 1 / 6.6e-8 ** 2])
    mean = float(np.sum(w * [6.0e-6, 6.6e-6]) / w.sum())
    chi2 = float(np.sum(w * (np.array([6.0e-6, 6.6e-6]) - mean) ** 2))
    assert rows[0]["q"] == pytest.approx(mean) and rows[0]["state_chi2"] == pytest.approx(chi2)
    assert rows[0]["q_uncertainty"] == pytest.approx(math.sqrt(chi2 / w.sum()))
    assert rows[0]["Phi"] == pytest.approx(mean * 8.2e3)
    assert rows[1]["q"] == 3.0e-5 and rows[1]["states"] == 1
    path = tmp_path / "sweep.csv"
    write(path, [a, b, c])
    sweep.report(str(path), str(tmp_path / "sweep.png"))
    lines = [l for l in capsys.readouterr().out.splitlines() if l.startswith("| A2")]
    assert len(lines) == 2 and f"| 2 (chi2/dof {chi2:.1f}) |" in lines[0]
    assert f"+- {100 * math.sqrt(chi2 / w.sum()) / mean:.2g} %" in lines[0]


def test_an_older_csv_gets_the_new_columns_before_rows_are_appended(tmp_path):
    """A sweep CSV of before the shift column is rewritten with every column (its rows and
    comment kept, shift read as 0), so that the rows of --states line up under the header; the
    point it holds counts as done for shift 0 only."""
    old = [c for c in sweep.COLUMNS if c != "shift"]
    row = sweep.summary_row(summary(0.3, 6.0e-6, 1.2e-7, True), "A2", "rough", "open", 0.3, 10, 1)
    path = tmp_path / "old.csv"
    write(path, [row], columns=old)
    sweep.add_new_columns(str(path))
    text = path.read_text().splitlines()
    assert text[0] == "# a comment line" and text[1].split(",") == sweep.COLUMNS
    r, = sweep.read_rows(str(path))
    assert r["shift"] == 0.0 and r["q"] == 6.0e-6
    assert sweep.done(str(path)) == {("A2", "rough", "open", 0.3, 0.0)}
    before = path.read_text()
    sweep.add_new_columns(str(path))                  # already current: unchanged
    assert path.read_text() == before
