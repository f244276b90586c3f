"""`nearbed study experiment`: the table of a laminar experiment against the case's variants,
and the experiments' values it compares with (Biegert, Vowinckel & Meiburg 2017, J. Comput.
Phys. 340, Tables 4 and 5, as cases/bedload/Allrun's presets and README list them)."""
import re
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "scripts"))

from nearbedlib import ensemble, experiment_measures as em, study_experiment as se  # noqa: E402


def row(variant, shift, q_v_over_q_f, sh, experiment="aussillous2013-A9", end=12):
    summary = {"q": 1e-6, "exp_Sh": sh, "exp_Sh_uncertainty": 0.01, "exp_h_f_D": 10.0,
               "exp_Re_b": 1.0, "exp_q_f": 3e-4, "exp_q_v": q_v_over_q_f * 3e-4,
               "exp_q_v_over_q_f": q_v_over_q_f, "exp_q_v_over_q_f_uncertainty": None,
               "exp_q_over_q_f": 0.3 * q_v_over_q_f}
    return {k: str(v) for k, v in se.ledger_row(experiment, variant, shift, end, summary, 100.0,
                                                 101.0, "/x").items()}


def table_line(table, first):
    lines = [l for l in table.splitlines() if l.startswith(f"| {first} |")]
    assert len(lines) == 1, table
    return [c.strip() for c in lines[0].strip("|").split("|")]


def test_variants_combined_between_states_and_against_the_band():
    """Two states of A2 at q_v/q_f 0.030 and 0.034: the mean 0.032 with the standard error
    s/sqrt(2) = 0.002, 3.90 times the measured mean 8.20e-3, above the band's 1.15e-2; one
    state of standard at 0.010: inside the band (4.87e-3 .. 1.15e-2), no error; a state of
    another experiment or record length is not counted."""
    rows = [row("A2", 0, 0.030, 0.40), row("A2", 0.5, 0.034, 0.42), row("standard", 0, 0.010, 0.4),
            row("A2", 0, 0.5, 0.4, experiment="aussillous2013-A10"), row("A2", 0, 0.5, 0.4, end=8)]
    mean, err = ensemble.mean_and_error([0.030, 0.034])
    assert err == pytest.approx(0.002)
    t = se.table(rows, "aussillous2013-A9", 12.0)
    a2 = table_line(t, "A2")
    assert a2[1] == "2"
    assert a2[2] == "0.410 +- 0.010"
    assert a2[5] == f"{mean:.3g} +- {err:.2g}"
    assert float(a2[6]) == pytest.approx(round(0.032 / 8.20e-3, 2))
    assert a2[7] == "above"
    # taken to the measured Sh 0.37 by the third power: 0.032 (0.37/0.41)^3 / 8.20e-3
    assert float(a2[8]) == pytest.approx(round(0.032 * (0.37 / 0.41) ** 3 / 8.20e-3, 2))
    std = table_line(t, "standard")
    assert std[1] == "1" and "+-" not in std[5] and std[7] == "yes"
    measured = table_line(t, "measured")
    assert measured[2] == "0.37 +- 0.04" and "0.0082" in measured[5]


def test_unknown_variant_is_refused():
    with pytest.raises(se.StudyError, match="expected one of"):
        se.state_arguments("aussillous2013-A9", "friction", 0, 12)


def test_state_arguments_are_the_presets_with_one_change():
    args = se.state_arguments("aussillous2013-A9", "lubrication", 0.5, 12)
    assert args[:2] == ["-experiment", "aussillous2013-A9"]
    assert args[args.index("-lubrication") + 1] == "1"
    assert args[args.index("-shift") + 1] == "0.5"
    assert "-shift" not in se.state_arguments("aussillous2013-A9", "A2", 0, 12)


def last_option(args, name):
    """The value Allrun takes: its options are read in order, a later one replacing."""
    return [args[k + 1] for k, a in enumerate(args) if a == name][-1]


def test_variants_keep_the_cells_they_were_measured_on():
    """The ledger's variants ran on cubes of 1 D without the filter, the case's defaults then:
    they keep them now that the defaults are the filter on layers; a variant's own cells win."""
    a2 = se.state_arguments("aussillous2013-A9", "A2", 0, 12)
    assert last_option(a2, "-mesh") == "cubes" and last_option(a2, "-filter") == "0"
    assert last_option(se.state_arguments("aussillous2013-A9", "cells-z2", 0, 12),
                       "-mesh") == "16x8x45"
    layers = se.state_arguments("aussillous2013-A9", "layers", 0, 12)
    assert last_option(layers, "-mesh") == "layers" and last_option(layers, "-filter") == "2"


def test_states_run_on_one_rank_unless_the_variant_says():
    one = se.state_arguments("aussillous2013-A9", "converged", 0, 12)
    two = se.state_arguments("aussillous2013-A9", "converged-np2", 0, 12)
    assert one.count("-np") == 1 and se.state_ranks(one) == 1
    assert two.count("-np") == 1 and se.state_ranks(two) == 2
    # the same physics: the two variants differ in their ranks alone
    for args in (one, two):
        del args[args.index("-np"):args.index("-np") + 2]
    assert sorted(one) == sorted(two)


def test_experiments_are_allruns_presets():
    """Every experiment of the table is a preset of Allrun -experiment with its Re_b and h_f,
    and the measured bands hold mean - sd < mean < mean + sd (Sh against eq. 31:
    test_experiment_measures)."""
    allrun = (REPO / "cases" / "bedload" / "Allrun").read_text()
    for name, e in em.EXPERIMENTS.items():
        m = re.search(rf"{re.escape(name)}\) experiment_reb=([0-9.]+); experiment_hf=([0-9.]+)",
                      allrun)
        assert m, name
        assert float(m.group(1)) == e["Re_b"] and float(m.group(2)) == e["h_f_D"], name
        lo, mid, hi = e["q_v_over_q_f"]
        assert lo < mid < hi
        # the band is symmetric about the mean (mean +- sd) to the table's rounding
        assert (mid - lo) == pytest.approx(hi - mid, abs=1.1e-3), name


def test_a_source_made_before_takes_the_cases_files_again(tmp_path):
    """A study's source case made before (its bed made: bed_made) takes the case's scripts and
    dictionaries of today, so that a state with an option added since runs; the beds it made
    and the marker stay, and no run output of the case comes with them."""
    from nearbedlib import bedload_runs
    case = bedload_runs.fresh_copy(tmp_path / "case")
    (case / "Allrun.log").write_text("an output of a run of the case\n")
    source = tmp_path / "keep" / "source_aussillous2013-A9"
    bedload_runs.fresh_copy(source, source=case)
    (source / "bed_made").write_text("")
    (source / "DEM" / "bed" / "made.data").write_text("the bed the study made\n")
    (source / "Allrun").write_text("#!/bin/sh\n# the Allrun of an older checkout\n")
    got = se.prepare_source(str(tmp_path / "keep"), "aussillous2013-A9", str(case))
    assert Path(got) == source
    assert (source / "Allrun").read_bytes() == (case / "Allrun").read_bytes()
    assert (source / "DEM" / "bed" / "made.data").read_text() == "the bed the study made\n"
    assert (source / "bed_made").is_file()
    assert not (source / "Allrun.log").exists()


def test_rheology_columns_of_the_table():
    """The grains' mu / mu(J) and mu / (mu_c(J) + J) (rheology_mu_over_boyer and
    rheology_mu_over_boyer_contacts of each state's summary) combined like the fluxes: two
    states at 0.50 and 0.60 give 0.55 +- 0.05, at 0.8 and 0.9 0.85 +- 0.05; a row written
    before the columns existed counts as none."""
    rows = [row("A2", 0, 0.03, 0.4), row("A2", 0.5, 0.03, 0.4), row("standard", 0, 0.02, 0.4)]
    rows[0]["mu_over_boyer"], rows[1]["mu_over_boyer"] = "0.5", "0.6"
    rows[0]["mu_over_boyer_contacts"], rows[1]["mu_over_boyer_contacts"] = "0.8", "0.9"
    del rows[2]["mu_over_boyer"], rows[2]["mu_over_boyer_contacts"]
    t = se.table(rows, "aussillous2013-A9", 12.0)
    assert t.splitlines()[0].endswith("| mu/mu(J) | mu/(mu_c(J) + J) |")
    assert table_line(t, "A2")[-2:] == ["0.55 +- 0.05", "0.85 +- 0.05"]
    assert table_line(t, "standard")[-2:] == ["n/a", "n/a"]


def test_a_ledger_of_fewer_columns_takes_the_new_ones(tmp_path):
    """append_row on a ledger written before the rheology's columns were added: its rows keep
    their values and get "nan" in the new columns, the new row all of its own; a row of the
    older columns then goes in with "nan" in the new ones; a ledger whose columns are neither
    the beginning of these nor begin with them is refused (the rows would shift)."""
    from nearbedlib import study_filter
    old = se.COLUMNS[:-3]
    ledger = tmp_path / "ledger.csv"
    study_filter.write_ledger(ledger, old, [{k: v for k, v in row("A2", 0, 0.03, 0.4).items()
                                             if k in old}], se.HEADER)
    new = row("standard", 0, 0.02, 0.4)
    new["mu_over_boyer"] = "0.6"
    study_filter.append_row(ledger, se.COLUMNS, new, se.HEADER)
    text = ledger.read_text().splitlines()
    assert text[0] == se.HEADER.rstrip("\n") and text[1] == ",".join(se.COLUMNS)
    rows = se.read_ledger(ledger)
    assert [r["variant"] for r in rows] == ["A2", "standard"]
    assert (rows[0]["mu_over_boyer"], rows[0]["phi_over_boyer"],
            rows[0]["mu_over_boyer_contacts"]) == ("nan", "nan", "nan")
    assert rows[0]["q_v_over_q_f"] == "0.03" and rows[1]["mu_over_boyer"] == "0.6"
    # a study started before the columns were added, beside the newer one: its row is
    # appended with "nan" in the columns it does not know
    older = {k: v for k, v in row("A2", 0.5, 0.04, 0.4).items() if k in old}
    study_filter.append_row(ledger, old, older, se.HEADER)
    rows = se.read_ledger(ledger)
    assert ledger.read_text().splitlines()[1] == ",".join(se.COLUMNS)
    assert [r["shift"] for r in rows] == ["0", "0", "0.5"]
    assert rows[2]["q_v_over_q_f"] == "0.04" and rows[2]["mu_over_boyer"] == "nan"
    shuffled = tmp_path / "other.csv"
    study_filter.write_ledger(shuffled, list(reversed(se.COLUMNS)), [], se.HEADER)
    with pytest.raises(ValueError, match="are not these"):
        study_filter.append_row(shuffled, se.COLUMNS, new, se.HEADER)


def test_refresh_analyses_the_runs_on_disk_again(tmp_path, capsys):
    """--refresh: the row of a state whose run is on disk (here the synthetic coupled case of
    tests/python/synthetic_bedload.py) is rewritten from `nearbed transport` of it, its variant,
    state and costs kept; a row whose run is gone stays as it was."""
    import argparse
    import json
    import synthetic_bedload as sb
    case = tmp_path / "run"
    sb.make_case(case)
    stale = row("A2", 0, 0.99, 0.9)
    stale["case"] = str(case)
    gone = row("standard", 0, 0.02, 0.4)
    gone["case"] = str(tmp_path / "gone")
    ledger = tmp_path / "ledger.csv"
    from nearbedlib import study_filter
    study_filter.write_ledger(ledger, se.COLUMNS, [stale, gone], se.HEADER)
    se.refresh(argparse.Namespace(ledger=str(ledger), experiment="aussillous2013-A9"))
    summary = json.loads((case / "transport.json").read_text())
    rows = se.read_ledger(ledger)
    assert rows[0] == {k: str(v) for k, v in se.ledger_row(
        "aussillous2013-A9", "A2", 0.0, 12.0, summary, 100.0, 101.0, str(case)).items()}
    assert float(rows[0]["q_v_over_q_f"]) == pytest.approx(summary["exp_q_v_over_q_f"],
                                                           rel=1e-5)
    assert rows[0]["mu_over_boyer"] == "nan"     # the lattice has no compared layer
    assert rows[1] == gone
    assert f"{case} analysed again" in capsys.readouterr().out


def test_flux_against_rheology_plot(tmp_path):
    """The plot of the variants' flux against their mu / mu(J) is drawn from the states that
    have both, and not at all without any."""
    rows = [row("A2", 0, 0.03, 0.4), row("standard", 0, 0.02, 0.4)]
    path = tmp_path / "rheology.png"
    assert se.plot_rheology(str(path), rows, "aussillous2013-A9", 12.0) is None
    assert not path.exists()
    rows[0]["mu_over_boyer"] = "0.55"
    assert se.plot_rheology(str(path), rows, "aussillous2013-A9", 12.0) == str(path)
    assert path.stat().st_size > 10000


def test_comparison_of_two_variants():
    """np2-loose (0.027, 0.026) against A2 (0.030, 0.031, 0.029): the relative difference of the
    means and Welch's t by hand; a variant of one state is not compared."""
    rows = [row("A2", s, q, 0.40) for s, q in ((0, 0.030), (0.5, 0.031), (0.25, 0.029))]
    rows += [row("np2-loose", s, q, 0.40) for s, q in ((0, 0.027), (0.5, 0.026))]
    rows += [row("standard", 0, 0.01, 0.4)]
    line = se.comparison(rows, "aussillous2013-A9", 12.0, "A2", "np2-loose")
    assert line.startswith("np2-loose (2 states) against A2 (3):")
    # q_v/q_f: means 0.030 and 0.0265, standard deviations 0.001 and 0.0005 sqrt(2), so
    # standard errors 0.001/sqrt(3) and 0.0005
    ea, eb = 0.001 / 3 ** 0.5, 0.0005
    t = (0.0265 - 0.030) / (ea ** 2 + eb ** 2) ** 0.5
    diff = 100 * (0.0265 / 0.030 - 1)
    assert f"q_v/q_f {diff:+.1f} %" in line and f"(t {t:.2f}," in line
    # h_f/D is the same in every state: no difference, no error, t 0
    assert "h_f/D +0.0 % +- 0.0 % (t 0.00," in line
    assert se.comparison(rows, "aussillous2013-A9", 12.0, "A2", "standard").endswith(
        "needs 2 states or more of each")
