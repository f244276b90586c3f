"""The benchmark pages' tables are what the report commands make of the ledgers in data/: every
row of `nearbed bench accuracy --report` (bedload at 10 s, the held sphere; the former study's
bedload at 10 s and 0.2 s: `--runs data/bench_accuracy_former_runs.csv`) and of
`nearbed study filter --report` appears as it is in its page, so a page cannot keep numbers its
data no longer give. The tables are made by the commands' own functions from the committed
ledgers (no run, nothing written)."""
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "scripts"))

from nearbedlib import bench_accuracy, study_filter  # noqa: E402

DATA = REPO / "data"


def accuracy_table(ledger, part, end=None):
    """The table the page shows: of q at 10 s, of the cost alone at 0.2 s, of the held sphere."""
    rows = [r for r in bench_accuracy.read_ledger(DATA / ledger)
            if r["kind"] == part and (end is None or abs(r["end_s"] - end) < 1e-9)]
    make = bench_accuracy.summarise_bedload if part == "bedload" else \
        bench_accuracy.summarise_fixed
    summaries = bench_accuracy.by_axis(make(rows))
    if end is not None and end < 1:
        return bench_accuracy.cost_markdown(summaries)
    return bench_accuracy.markdown(summaries)


def rows_of(table):
    return [line for line in table.splitlines() if line.startswith("| ")]


@pytest.mark.parametrize("ledger,part,end", [
    ("bench_accuracy_runs.csv", "bedload", 10.0), ("bench_accuracy_runs.csv", "fixed", None),
    ("bench_accuracy_former_runs.csv", "bedload", 10.0),
    ("bench_accuracy_former_runs.csv", "bedload", 0.2)])
def test_accuracy_page_holds_the_ledgers_tables(ledger, part, end):
    page = (REPO / "docs" / "bench_accuracy.md").read_text()
    table = accuracy_table(ledger, part, end)
    assert len(rows_of(table)) > 3
    missing = [line for line in rows_of(table) if line not in page]
    assert not missing, f"docs/bench_accuracy.md lacks rows of its {part} table: {missing}"


def test_filter_study_tables_are_in_the_coupling_page():
    if not study_filter.FIXED_LEDGER.is_file() and not study_filter.BEDLOAD_LEDGER.is_file():
        pytest.skip("no ledger of nearbed study filter in data/")
    page = (REPO / "docs" / "coupling.md").read_text()
    tables = []
    if study_filter.FIXED_LEDGER.is_file():
        rows = study_filter.read_ledger(study_filter.FIXED_LEDGER)
        tables += [study_filter.fixed_table(rows), study_filter.fixed_points_table(rows)]
    if study_filter.BEDLOAD_LEDGER.is_file():
        tables.append(study_filter.bedload_table(study_filter.read_ledger(
            study_filter.BEDLOAD_LEDGER), 10.0))
    if study_filter.SETTLING_LEDGER.is_file():
        tables.append(study_filter.settling_table(study_filter.read_ledger(
            study_filter.SETTLING_LEDGER)))
    missing = [line for t in tables for line in rows_of(t) if line not in page]
    assert not missing, f"docs/coupling.md lacks rows of nearbed study filter's tables: {missing}"


def test_experiment_study_table_is_in_the_validation_page():
    from nearbedlib import study_experiment
    if not study_experiment.LEDGER.is_file():
        pytest.skip("no ledger of nearbed study experiment in data/")
    rows = study_experiment.read_ledger(study_experiment.LEDGER)
    page = (REPO / "docs" / "validation.md").read_text()
    experiments = sorted({(r["experiment"], float(r["end_s"])) for r in rows})
    missing = [line for name, end in experiments
               for line in rows_of(study_experiment.table(rows, name, end)) if line not in page]
    assert not missing, f"docs/validation.md lacks rows of nearbed study experiment's table: {missing}"


def test_validation_page_holds_the_filtered_fixed_sphere_rows():
    """The CFD-DEM table of docs/validation.md through the filter: each of its rows is a row of
    `nearbed study filter --report`'s table of the held sphere (the same ledger)."""
    page = (REPO / "docs" / "validation.md").read_text()
    header = "| filter width [D] | filter height [D] | cells [D] | model |"
    assert header in page
    lines = page[page.index(header):].splitlines()
    shown = []
    for line in lines[2:]:
        if not line.startswith("| "):
            break
        shown.append(line)
    table = study_filter.fixed_table(study_filter.read_ledger(study_filter.FIXED_LEDGER))
    assert len(shown) >= 8
    assert not [line for line in shown if line not in rows_of(table)]
