"""Every malformed, missing or contradictory argument of fix nearbed/lubrication, and every set-up
it cannot work in, stops LIGGGHTS with the message listed in the section "Errors" of
doc/fix_nearbed_lubrication.txt, checked here word for word."""
import pytest

import liggghts_case as lc
from test_lubrication import box_header

PREFIX = "ERROR: Fix nearbed/lubrication (id lub): "

ARGUMENTS = [
    ("", "missing keyword 'mu' (dynamic viscosity of the fluid)"),
    ("mu", "keyword 'mu': missing value(s), expected a positive dynamic viscosity"),
    ("mu water", "keyword 'mu': expected a positive dynamic viscosity, got 'water'"),
    ("mu 0", "keyword 'mu': expected a positive dynamic viscosity, got '0'"),
    ("mu 0.1 mu 0.2", "keyword 'mu' given twice"),
    ("mu 0.1 cutoff -1", "keyword 'cutoff': expected a positive gap over R_eff, got '-1'"),
    ("mu 0.1 roughness 0", "keyword 'roughness': expected a positive gap over R_eff, got '0'"),
    ("mu 0.1 roughness inf", "keyword 'roughness': expected a positive gap over R_eff, got 'inf'"),
    ("mu 0.1 roughness 0.1",
     "keyword 'roughness': 0.1 is not below the cutoff 0.1 (gaps over R_eff): the film would "
     "never act; give a roughness below the cutoff"),
    ("mu 0.1 cutoff 0.01 roughness 0.05",
     "keyword 'roughness': 0.05 is not below the cutoff 0.01 (gaps over R_eff): the film would "
     "never act; give a roughness below the cutoff"),
    ("mu 0.1 wall", "keyword 'wall': missing value(s), expected zplane Z0"),
    ("mu 0.1 wall yplane 0", "keyword 'wall': unknown wall 'yplane'; expected zplane"),
    ("mu 0.1 wall zplane",
     "keyword 'wall zplane': missing value(s), expected the wall elevation Z0"),
    ("mu 0.1 wall zplane low", "keyword 'wall zplane': expected the wall elevation Z0, got 'low'"),
    ("mu 0.1 step", "keyword 'step': missing value(s), expected implicit, explicit or "
                    "exponential"),
    ("mu 0.1 step backward", "keyword 'step': unknown step 'backward'; expected implicit, "
                             "explicit or exponential"),
    ("mu 0.1 step implicit step explicit", "keyword 'step' given twice"),
    ("mu 0.1 shear", "keyword 'shear': missing value(s), expected yes or no"),
    ("mu 0.1 shear on", "keyword 'shear': expected yes or no, got 'on'"),
    ("mu 0.1 shear yes step explicit",
     "keyword 'shear yes' needs step implicit or exponential: with the spins, a grain's shear "
     "films are too stiff for the explicit step at the roughness (3.5 c_t dt/m over its films)"),
    ("mu 0.1 films", "keyword 'films': missing value(s), expected yes or no"),
    ("mu 0.1 films off", "keyword 'films': expected yes or no, got 'off'"),
    ("mu 0.1 films no", "'films no' without 'suspension PHI_M': the fix would apply nothing"),
    ("mu 0.1 films no suspension 0.585 shear yes",
     "keyword 'shear' sets the films, which 'films no' turns off"),
    ("mu 0.1 films no suspension 0.585 cutoff 0.2",
     "keyword 'cutoff' sets the films, which 'films no' turns off"),
    ("mu 0.1 suspension 1", "keyword 'suspension': expected a maximum packing PHI_M in (0,1), "
                            "got '1'"),
    ("mu 0.1 suspension", "keyword 'suspension': missing value(s), expected a maximum packing "
                          "PHI_M in (0,1)"),
    ("mu 0.1 suspension 0.585 cap 1.2", "keyword 'cap': expected a cap of phi/phi_m in (0,1), "
                                        "got '1.2'"),
    ("mu 0.1 suspension 0.585 reach 0", "keyword 'reach': expected a positive gap over R_eff, "
                                        "got '0'"),
    ("mu 0.1 reach 0.5", "keyword 'reach' sets the suspension's dashpots: give 'suspension "
                         "PHI_M' as well"),
    ("mu 0.1 cap 0.9", "keyword 'cap' sets the suspension's dashpots: give 'suspension PHI_M' "
                       "as well"),
    ("mu 0.1 dashpots whole", "keyword 'dashpots' sets the suspension's dashpots: give "
                              "'suspension PHI_M' as well"),
    ("mu 0.1 suspension 0.585 dashpots all", "keyword 'dashpots': expected normal or whole, "
                                             "got 'all'"),
    ("mu 0.1 colour red", "unknown keyword 'colour'"),
]


@pytest.mark.parametrize("args,message", ARGUMENTS)
def test_bad_arguments(tmp_path, args, message):
    script = box_header() + f"fix lub all nearbed/lubrication {args}\n"
    out = lc.run(script, tmp_path, check=False)
    assert out.returncode != 0
    assert PREFIX + message in out.stdout, out.stdout[-2000:]


def one_sphere(header, fix_args="mu 0.1", extra=""):
    return (header + "create_atoms 1 single 0.01 0.01 0.01 units box\n"
            "set group all diameter 0.001 density 2500\n" + extra
            + f"fix lub all nearbed/lubrication {fix_args}\nrun 0\n")


def test_skin_must_reach_the_cutoff(tmp_path):
    # cutoff 1 x R_eff = 2.5e-4 m of two spheres of radius 5e-4 m, beyond the skin of 2e-4 m
    out = lc.run(one_sphere(box_header(), "mu 0.1 cutoff 1"), tmp_path, check=False)
    assert out.returncode != 0
    assert (PREFIX + "the neighbor skin 0.0002 does not reach the cut-off gap 0.00025 of the "
            "largest particles (cutoff 1 x R_eff, R_eff = 0.00025 of two particles of radius "
            "0.0005): set a skin above 0.00025 (e.g. 'neighbor 0.0005 bin'), or a smaller "
            "cutoff") in out.stdout, out.stdout[-2000:]


def test_time_step_too_long_for_the_roughness(tmp_path):
    # 6 pi 0.1 (1/1e-3 - 1/0.1) 2e-5 x R/m, R/m = 5e-4/(2500 pi/6 1e-9) = 381.972: 14.256;
    # the roughness 1/(1/(6 pi 0.1 2e-5 381.972) + 1/0.1) = 0.0125874, the step 2e-5/14.256
    out = lc.run(one_sphere(box_header(), "mu 0.1 step explicit",
                            extra="fix integr all nve/sphere\ntimestep 2e-5\n"),
                 tmp_path, check=False)
    assert out.returncode != 0
    assert (PREFIX + "the squeeze film at the roughness is too stiff for the time step: "
            "c dt/m* = 14.256 with c = 6 pi mu R_eff (1/roughness - 1/cutoff) (mu = 0.1, "
            "roughness 0.001, cutoff 0.1), dt = 2e-05 and R/m = 381.972 of the moving particle "
            "with the largest R/m, above the limit 1 of the explicit step (the film would turn an "
            "approach into a rebound; unstable from 2): set a roughness of at least 0.0125874 or "
            "a time step below 1.40292e-06, or take the implicit step (step implicit, the "
            "default), stable at any roughness") in out.stdout, out.stdout[-2000:]


def test_implicit_step_has_no_time_step_limit(tmp_path):
    # the same sphere and step with the default (implicit) step: it runs
    lc.run(one_sphere(box_header(), extra="fix integr all nve/sphere\ntimestep 2e-5\n"),
           tmp_path)


def test_static_particles_set_no_time_step_limit(tmp_path):
    # the same sphere, not integrated: no film can change its velocity
    lc.run(one_sphere(box_header(), extra="timestep 2e-5\n"), tmp_path)


def test_needs_a_granular_pair_style(tmp_path):
    header = lc.header((0, 0.02, 0, 0.02, 0, 0.02))  # pair_style none
    out = lc.run(one_sphere(header), tmp_path, check=False)
    assert out.returncode != 0
    assert (PREFIX + "needs a granular pair style (pair_style gran ...): its neighbour cut-off, "
            "the contact distance plus the skin, is the list the films are found in") in out.stdout


def test_suspension_needs_the_void_fraction(tmp_path):
    out = lc.run(one_sphere(box_header(), "mu 0.1 suspension 0.585"), tmp_path, check=False)
    assert out.returncode != 0
    assert (PREFIX + "suspension: needs the void fraction at each particle, the per-atom "
            "property nearbed_voidfraction that the coupling fills (fix nearbed/drag fluid "
            "coupled makes it); without the coupling define it, e.g. 'fix eps all property/atom "
            "nearbed_voidfraction scalar yes no no 0.45'") in out.stdout, out.stdout[-2000:]


def test_suspension_refuses_a_void_fraction_out_of_range(tmp_path):
    eps = "fix eps all property/atom nearbed_voidfraction scalar yes no no 1.5\n"
    out = lc.run(one_sphere(box_header(), "mu 0.1 suspension 0.585", extra=eps), tmp_path,
                 check=False)
    assert out.returncode != 0
    assert ("suspension: particle 1 has the void fraction 1.5 (per-atom property "
            "nearbed_voidfraction), expected a value in [0,1]") in out.stdout, out.stdout[-2000:]


def test_skin_must_reach_the_suspensions_reach(tmp_path):
    # reach 1 x R_eff = 2.5e-4 m of two spheres of radius 5e-4 m, beyond the skin of 2e-4 m
    eps = "fix eps all property/atom nearbed_voidfraction scalar yes no no 0.5\n"
    out = lc.run(one_sphere(box_header(), "mu 0.1 suspension 0.585 reach 1", extra=eps),
                 tmp_path, check=False)
    assert out.returncode != 0
    assert (PREFIX + "the neighbor skin 0.0002 does not reach the suspension's gap 0.00025 of "
            "the largest particles (reach 1 x R_eff, R_eff = 0.00025 of two particles of radius "
            "0.0005): set a skin above 0.00025 (e.g. 'neighbor 0.0005 bin'), or a smaller "
            "reach") in out.stdout, out.stdout[-2000:]
