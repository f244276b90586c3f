"""Smoke test of `nearbed bench stability --quick` (docs/bench_stability.md): the
command runs a few LIGGGHTS runs of each DEM scenario (and, with nearbedFoam, a few coupled
runs) and writes the CSV, the map and its tables. The classes checked are those that linear
theory fixes for a constant drag coefficient (nearbed_drag_scheme.h): the explicit and frozen
updates stop beyond 2 relaxation times per held interval; exponential carries a sphere with no
other force to the fluid velocity without overshoot at any held interval."""
import subprocess
import sys
from pathlib import Path

import pytest

from nearbedlib import bench_stability as bs
from nearbedlib import environment

NEARBED = Path(__file__).resolve().parents[2] / "scripts" / "nearbed"


def run_quick(out, scenarios):
    cmd = [sys.executable, str(NEARBED), "bench", "stability", "--quick", "--output", str(out),
           "--scenarios"] + scenarios
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          universal_newlines=True, timeout=110)
    assert proc.returncode == 0, proc.stdout[-3000:]
    return proc.stdout, bs.read_csv(out / "stability_map.csv")


def test_quick_dem_map(tmp_path):
    text, rows = run_quick(tmp_path, ["settle", "carry", "bed"])
    expected = len(bs.sweep_specs(("settle", "carry", "bed"), quick=True))
    assert len(rows) == expected
    assert all(r["cls"] in bs.CLASSES for r in rows)
    by = {(r["scenario"], r["scheme"], r["held_over_tau_p"]): r for r in rows}
    for scheme in ("explicit", "frozen"):
        for scenario in ("settle", "carry", "bed"):
            r = by[(scenario, scheme, 3.0)]
            assert r["h_start"] >= 2 and r["cls"] == "refused", r
            assert r["refused_step"] == 0
        assert by[("settle", scheme, 0.1)]["cls"] == "stable"
    carried = [r for r in rows if r["scenario"] == "carry" and r["scheme"] == "exponential"]
    assert carried and all(r["cls"] == "stable" and r["overshoot"] == 0 for r in carried)
    assert all(r["terminal_error"] < 0.01 for r in carried)
    png = tmp_path / "stability_map.png"
    assert png.stat().st_size > 10000
    md = (tmp_path / "stability_map.md").read_text()
    for scheme in bs.SCHEMES:
        assert f"| DEM | {scheme} |" in md
    assert "## Where each scheme fails" in text


def test_quick_coupled_map(tmp_path):
    try:
        environment.program("nearbedFoam")
    except environment.NotFoundError as err:
        pytest.skip(str(err))
    _, rows = run_quick(tmp_path, ["coupled"])
    assert len(rows) == len(bs.sweep_specs(("coupled",), quick=True))
    by = {(r["scheme"], r["held_over_tau_p"]): r for r in rows}
    # frozen holds the drag over the coupling step: refused from dt_f = 2 tau
    assert by[("frozen", 3.0)]["cls"] == "refused"
    assert by[("exponential", 1.0)]["cls"] == "stable"
    assert all(r["frames"] > 1 for r in rows if r["cls"] != "refused")
    assert all(r["relaxation_max"] > 0 for r in rows if r["cls"] != "refused")


def test_quick_packed_bed(tmp_path):
    """One short run of the bedload case's packed bed (A2, 50 DEM steps per fluid step): the
    row's held interval is dt_f / tau_p of the case (D 1 mm, rho_p 2500, nu 1e-4: tau_p =
    rho_p D^2 / (18 rho_f nu) = 1.389 ms; dt_f = 50 x 1e-5 s) and its relaxation number is
    the coupling record's, of the law's tau in the bed: A2 has A >= 1 there (the wall factor),
    so dt_f/tau >= dt_f/tau_p, and the case's comment bounds it by 0.66 (cases/bedload/Allrun)."""
    try:
        environment.program("nearbedFoam")
    except environment.NotFoundError as err:
        pytest.skip(str(err))
    _, rows = run_quick(tmp_path, ["packedbed"])
    assert len(rows) == 1
    r = rows[0]
    assert r["model"] == "A2" and r["steps_held"] == 50
    tau_p = 2500 * 1e-3 ** 2 / (18 * 1000 * 1e-4)
    assert r["held_over_tau_p"] == pytest.approx(50 * 1e-5 / tau_p, rel=1e-5)
    assert r["held_over_tau_p"] <= r["relaxation_max"] <= 0.66
    assert r["cls"] in ("stable", "oscillating") and r["phi_rms"] >= 0
