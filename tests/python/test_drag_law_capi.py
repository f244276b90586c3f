"""scripts/nearbedlib/drag_law.py evaluates the scalar C++ laws of nearbed_drag_law.h through the C
interface (libnearbed_drag.so), checked against the spec's limits and values by hand (see
tests/unit/test_drag_law.cpp for the hand computations; tests/unit/test_drag_batch.cpp holds the
fix's batch evaluation to these scalar laws)."""
import numpy as np
import pytest

from nearbedlib import drag_law


def test_models_and_defaults():
    assert drag_law.models() == ["stokes", "schiller", "standard", "difelice", "ewy", "A1", "A2"]
    assert drag_law.default_parameters() == {"alpha": 0.1746, "beta1": 0.3, "beta2": 0.28,
                                             "eps_min": 0.01}


def test_values_through_the_c_interface():
    # O'Neill (1968) contact value within 0.1 %; Cheng (2009) C_D = 4.25548 at Re = 10
    assert abs(drag_law.correction("A2", 0.5, 0.0) / 1.7009 - 1) < 1e-3
    assert abs(24 * drag_law.cheng_g(10.0) / 10 - 4.25548) < 1e-4
    assert abs(drag_law.correction("ewy", 0.0, 10.0, 0.6) - 6.527778) < 1e-6
    hd = np.array([0.5, 1.0, 2.0, 5.0])
    assert np.allclose(drag_law.correction("A1", hd, 1e-12), drag_law.wall_factor(hd), rtol=1e-11)
    # arrays broadcast and keep their shape
    a = drag_law.correction("A2", hd[:, None], np.array([0.1, 1.0, 10.0])[None, :])
    assert a.shape == (4, 3) and np.all(np.isfinite(a))


def test_a2_constants_are_passed_through():
    base = drag_law.correction("A2", 0.75, 10.0)
    other = drag_law.correction("A2", 0.75, 10.0, alpha=0.3)
    assert other < base            # a larger alpha lowers the exponent of the inertial term
    assert drag_law.correction("A2", 0.75, 10.0, alpha=0.0) == pytest.approx(
        drag_law.correction("A1", 0.75, 10.0), rel=1e-15)
    assert drag_law.correction("A2", 6.0, 10.0, hcut=5.0) == drag_law.cheng_g(10.0)


def test_unknown_model_is_named():
    with pytest.raises(ValueError, match="unknown drag model 'cheng'"):
        drag_law.correction("cheng", 1.0, 1.0)


def test_what_the_fix_and_the_coupling_share():
    """The property names and the coupling's limits reach Python as nearbed_exchange.h has them
    (the header parsed here independently of the C interface)."""
    import re
    from pathlib import Path
    header = (Path(__file__).resolve().parents[2] / "liggghts_src" / "nearbed_exchange.h").read_text()
    names = dict(re.findall(r'constexpr const char \*(kProperty\w+) = "(\w+)";', header))
    assert drag_law.property_names() == [names[k] for k in (
        "kPropertyFluidVelocity", "kPropertyVoidFraction", "kPropertyBedElevation",
        "kPropertyPressureForce")]
    limits = dict(re.findall(r"constexpr double (k\w+Limit) = ([0-9.eE+-]+);", header))
    for name, const in (("relaxation", "kRelaxationLimit"),
                        ("fluid_relaxation", "kFluidRelaxationLimit"),
                        ("particle_courant", "kParticleCourantLimit"),
                        ("fluid_courant", "kFluidCourantLimit"),
                        ("cell_particle_volume", "kCellParticleVolumeLimit")):
        assert drag_law.coupling_limit(name) == float(limits[const]), name
    with pytest.raises(ValueError, match="no coupling limit 'courant'"):
        drag_law.coupling_limit("courant")
