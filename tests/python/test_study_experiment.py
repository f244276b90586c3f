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
