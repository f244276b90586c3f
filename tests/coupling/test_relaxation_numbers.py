"""The coupling's relaxation numbers (docs/coupling.md, "Checks and output"): per step the record
holds the particles' dt_f 3 pi mu D A / m (relaxation) and the fluid's,
dt_f sum(3 pi mu D A)/(rho_f eps V), the largest over the cells (fluid_relaxation). One sphere
wholly in its cell (voidFraction centre, no smoothing) gives the ratio of the two exactly:
m / (rho_f (V - V_p)). The explicit source warns beyond the fluid limit 5 (the stability map,
docs/bench_stability.md), the semi-implicit one, which takes that relaxation implicitly, does not."""
import math

import numpy as np
import pytest

from nearbedlib import coupled_case as cc

D, RHO_P, RHO_F, NU = 1e-3, 8000.0, 1000.0, 1e-4
CELL = 1.5 * D


@pytest.mark.parametrize("source", ["explicit", "semiImplicit"])
def test_fluid_relaxation_number_of_one_sphere(tmp_path, source):
    tau_p = RHO_P * D * D / (18 * RHO_F * NU)
    dt_f = 5 * tau_p                                   # 7.3 for the fluid: beyond 5
    case = cc.make_case(tmp_path / source, box=(2 * CELL, 2 * CELL, 16 * CELL), cells=(2, 2, 16),
                        nu=NU, rho_f=RHO_F, dt=dt_f, end=6 * dt_f, top="lid",
                        dem_dt=dt_f / 30, fix_args="model standard scheme exponential",
                        dem_body=cc.particle_lines([(0.5 * CELL, 0.5 * CELL, 13.5 * CELL)], D,
                                                   RHO_P),
                        coupling={"voidFraction": "centre", "momentumSource": source,
                                  "checkInterval": "3"})
    out = cc.run(case)
    rec = cc.read_record(case)
    volume_p = math.pi / 6 * D ** 3
    expected = RHO_P * volume_p / (RHO_F * (CELL ** 3 - volume_p))
    assert np.all(rec["relaxation"] > 4.9)
    assert np.allclose(rec["fluid_relaxation"] / rec["relaxation"], expected, rtol=1e-9, atol=0)
    assert np.all(rec["fluid_relaxation"] > 5)
    warned = "fluid relaxation number " in out.stdout and " > 5: with momentumSource explicit" \
        in out.stdout
    assert warned == (source == "explicit"), out.stdout[-3000:]
    assert "    fluid relaxation number       " in out.stdout
