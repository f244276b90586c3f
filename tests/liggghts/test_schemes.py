"""The time-integration schemes of fix nearbed/drag (keyword `scheme`; doc/fix_nearbed_drag.txt,
"Time integration and stability"; nearbed_drag_scheme.h), run in LIGGGHTS.

LIGGGHTS' velocity Verlet kicks v by (dt/2) f/m, drifts, evaluates f (post_force, at the
half-step velocity), kicks by (dt/2) f/m; a run's setup evaluates f from the full-step velocity
for the first half kick. With the drag coefficient c = 3 pi mu D A, tau = m/c, h = dt/tau and
the particle's other force F_o (here the submerged weight, or the weight and nearbed_fpg):
- exponential: the drag whose kicks give the exact solution of m dv/dt = c (u_f - v) + F_o over
  each step, v -> v_inf + (v - v_inf) exp(-h), v_inf = u_f + tau F_o/m; the setup kicks half a
  step. References: Stokes' settling velocity and relaxation (Stokes 1851), the root of the
  force balance with Cheng's (2009) law (tests/oracles.py, as test_settling.py), the fix's
  channel profile u = UMAX (2q - q^2).
- frozen: the drag of a run's start held over its N steps: one explicit update over N dt.
- every scheme: the impulse is the drag momentum received, m (v - v0) = impulse + F_o t.
"""
import math
import re

import numpy as np
import pytest

import liggghts_case as lc
from oracles import a2, cheng_g
from test_settling import diameter_for, terminal_velocity

RHO_F, NU, RHO_P, G = 1000.0, 1e-6, 2650.0, 9.81
MU = RHO_F * NU
SCHEMES = ["explicit", "frozen", "exponential"]
COLS = ["id", "x", "z", "vx", "vy", "vz", "f_drag[1]", "f_drag[2]", "f_drag[3]", "f_drag[7]",
        "f_drag[8]", "f_drag[9]"]


def volume(d):
    return math.pi / 6 * d ** 3


def mass(d):
    return RHO_P * volume(d)


def submerged_weight(d):
    return (RHO_P - RHO_F) * volume(d) * G


def stokes_coefficient(d):
    return 3 * math.pi * MU * d


def settling(d, dt, runs, scheme, model="standard", travel=0.0, velocity="0 0 0", every=1,
             fluid="uniform 0 0 0 buoyancy 0 0 -9.81", props="", driver_lines=""):
    """One sphere in a periodic box tall enough for `travel` per step (neighbor nsq: no bins;
    rebuilt, and the box wrapped, at every step it is needed), with gravity, the fix and
    nve/sphere; dumps COLS every `every` steps."""
    side = 20 * d
    height = max(side, 4 * travel)
    return lc.header((0, side, 0, side, 0, height), boundary="p p p", skin=0.1 * d,
                     neighbor="nsq") + f"""
neigh_modify delay 0
create_atoms 1 single {side / 2} {side / 2} {height / 2} units box
set atom 1 diameter {d!r} density {RHO_P}
velocity all set {velocity} units box
{props}
fix gravi all gravity {G} vector 0 0 -1
fix drag all nearbed/drag model {model} rho_f {RHO_F} nu {NU} fluid {fluid} scheme {scheme}
fix integr all nve/sphere
timestep {dt!r}
{lc.dump_line(every, "dump.s", COLS)}
{runs}
"""


def frames_of(path):
    """Steps, velocities (n x 3), drag (n x 3), impulse (n x 3) of the single sphere."""
    frames = lc.read_dump(path)
    steps = np.array([s for s, _ in frames])
    pick = lambda cols: np.array([[fr[c][0] for c in cols] for _, fr in frames])
    return (steps, pick(["vx", "vy", "vz"]), pick(["f_drag[1]", "f_drag[2]", "f_drag[3]"]),
            pick(["f_drag[7]", "f_drag[8]", "f_drag[9]"]))


def assert_impulse_is_the_momentum(d, steps, v, impulse, dt, other_force, v0):
    """m (v(n) - v0) = impulse(n) + F_o n dt, to round-off of the sums."""
    m = mass(d)
    t = steps[:, None] * dt
    expected = m * (v - np.asarray(v0)) - np.asarray(other_force) * t
    scale = np.abs(other_force).max() * t[-1] + m * np.abs(v).max()
    assert np.abs(impulse - expected).max() < 1e-12 * scale


@pytest.mark.parametrize("ratio", [0.5, 10.0, 100.0])
def test_exponential_stokes_settling_is_the_exact_solution(tmp_path, ratio):
    """Stokes drag with the submerged weight held: v(t) = v_t (1 - exp(-t/tau)), tau =
    rho_p D^2/(18 mu), v_t = -(rho_p - rho_f) g D^2/(18 mu) (Stokes 1851). The half-step
    velocities are exact, so the full step is their mean: v(n) = v_t (1 - exp(-(n - 1/2) h)
    (1 + exp(-h))/2) for n >= 1, to round-off; never beyond v_t, monotone."""
    d = 1e-4
    tau = RHO_P * d * d / (18 * MU)
    vt = -submerged_weight(d) / stokes_coefficient(d)
    dt = ratio * tau
    lc.run(settling(d, dt, "run 20", "exponential", model="stokes", travel=abs(vt) * dt), tmp_path)
    steps, v, _, impulse = frames_of(tmp_path / "dump.s")
    assert list(steps) == list(range(21))
    vz = v[:, 2]
    n = steps[1:]
    expected = vt * (1 - np.exp(-(n - 0.5) * ratio) * (1 + np.exp(-ratio)) / 2)
    print(f"dt/tau {ratio}: v(1) = {vz[1]:.6e}, v(20) = {vz[-1]:.9e}, v_t = {vt:.9e}")
    assert vz[0] == 0.0
    assert np.abs(vz[1:] - expected).max() < 1e-12 * abs(vt)
    assert np.all(vz - vt >= -1e-12 * abs(vt))          # no overshoot
    assert np.all(np.diff(vz) <= 1e-15 * abs(vt))        # monotone
    assert_impulse_is_the_momentum(d, steps, v, impulse, dt, (0, 0, -submerged_weight(d)), (0, 0, 0))


@pytest.mark.parametrize("ratio", [10.0, 100.0])
@pytest.mark.parametrize("re_target", [0.1, 10.0, 100.0])
def test_exponential_settles_at_the_force_balance(tmp_path, re_target, ratio):
    """Cheng's law (model standard) at dt = 10 and 100 tau, tau = m/(3 pi mu D A) at the
    terminal Re: the sphere settles at the root of 3 pi mu D U g(U D/nu) = (rho_p - rho_f) g
    pi D^3/6. Issue 10 asks for 1 %; the update's fixed point is that force balance itself and
    the deviation shrinks per step by |(1 + s) exp(-h) - s| <= 0.55 (s = d ln A/d ln Re <= 0.53
    here, nearbed_drag_scheme.h), so after 40 steps it is there to 1e-6. The relative velocity
    (upward, -v_z) keeps its sign at every step."""
    d = diameter_for(re_target)
    ut = terminal_velocity(d)
    tau = RHO_P * d * d / (18 * MU * cheng_g(ut * d / NU))
    dt = ratio * tau
    # from rest the first step relaxes towards the Stokes speed: up to g(Re) times ut per step
    lc.run(settling(d, dt, "run 40", "exponential", travel=4 * ut * dt), tmp_path)
    steps, v, _, impulse = frames_of(tmp_path / "dump.s")
    vz = v[:, 2]
    print(f"Re {re_target}, dt/tau {ratio}: U = {-vz[-1]:.9e} (force balance {ut:.9e}), "
          f"largest {-vz.min():.4e}")
    assert np.all(vz[1:] < 0)
    assert abs(-vz[-1] - ut) < 1e-6 * ut
    assert abs(vz[-1] - vz[-2]) < 1e-9 * ut
    assert_impulse_is_the_momentum(d, steps, v, impulse, dt, (0, 0, -submerged_weight(d)), (0, 0, 0))


Z0, DEPTH, UMAX = 0.0, 0.01, 0.05


@pytest.mark.parametrize("ratio", [10.0, 100.0])
def test_exponential_carries_a_sphere_at_the_channel_velocity(tmp_path, ratio):
    """A sphere at rest at h/D = 2 in the channel flow (fluid channel: u = UMAX (2q - q^2),
    q = (z - Z0)/H), model A2, no gravity, dt = 10 and 100 tau with tau = m/(3 pi mu D A) at the
    end state (U_r = 0: A = f(2), Xie et al. 2023 eq. 4): v_x rises to u(z) without passing it
    (the relative velocity keeps its sign), and z does not move."""
    d, z = 1e-3, 0.002
    q = (z - Z0) / DEPTH
    u = UMAX * (2 * q - q * q)
    tau = mass(d) / (stokes_coefficient(d) * a2((z - Z0) / d, 0.0))
    dt = ratio * tau
    length = max(10 * d, 4 * u * dt)
    script = lc.header((0, length, 0, 10 * d, Z0, Z0 + DEPTH), skin=0.1 * d, neighbor="nsq") + f"""
neigh_modify delay 0
create_atoms 1 single {length / 2} {5 * d} {z} units box
set atom 1 diameter {d} density {RHO_P}
fix drag all nearbed/drag model A2 rho_f {RHO_F} nu {NU} fluid channel {Z0} {DEPTH} {UMAX} bed plane {Z0} scheme exponential
fix integr all nve/sphere
timestep {dt!r}
{lc.dump_line(1, "dump.c", COLS)}
run 30
"""
    lc.run(script, tmp_path)
    frames = lc.read_dump(tmp_path / "dump.c")
    vx = np.array([fr["vx"][0] for _, fr in frames])
    print(f"dt/tau {ratio}: u(z) = {u:.9e}, v_x = {vx[1]:.9e} (step 1) {vx[-1]:.9e} (step 30)")
    assert all(fr["z"][0] == z and fr["vz"][0] == 0.0 for _, fr in frames)
    assert vx[0] == 0.0
    assert np.all(np.diff(vx) >= 0) and np.all(vx <= u * (1 + 1e-12))
    assert abs(vx[-1] - u) < 1e-9 * u


def reference_settling(d, model, times):
    """Settling from rest: Stokes' v_t (1 - exp(-t/tau_p)), or for `standard` the ODE
    m dv/dt = 3 pi mu D g(|v| D/nu) (-v) - (rho_p - rho_f) V g integrated with RK4 at tau/100."""
    m, c, fo = mass(d), stokes_coefficient(d), -submerged_weight(d)
    if model == "stokes":
        return fo / c * (1 - np.exp(-np.asarray(times) * c / m))
    tau = m / (c * cheng_g(terminal_velocity(d) * d / NU))
    accel = lambda v: (c * cheng_g(abs(v) * d / NU) * (-v) + fo) / m
    out, v, t, h = [], 0.0, 0.0, tau / 100
    for target in times:
        while t < target - 1e-9 * h:
            step = min(h, target - t)
            k1 = accel(v)
            k2 = accel(v + 0.5 * step * k1)
            k3 = accel(v + 0.5 * step * k2)
            k4 = accel(v + step * k3)
            v += step * (k1 + 2 * k2 + 2 * k3 + k4) / 6
            t += step
        out.append(v)
    return np.array(out)


@pytest.mark.parametrize("model", ["stokes", "standard"])
def test_schemes_agree_at_small_dt(tmp_path, model):
    """dt = 0.01 tau (tau at the terminal velocity), a sphere settling from rest for 8 tau, at
    Re 10 (Cheng's law) or with Stokes drag; frozen held over runs of 2 steps. Each scheme is
    against the reference of reference_settling() (Stokes 1851; RK4 of Cheng's law) a
    first-order update with the interval Delta it holds the drag over (dt; frozen 2 dt), whose
    global error on w' = -w/tau is |exp(-k Delta/tau) - (1 - Delta/tau)^k| |w0| <= Delta/(2 e
    tau) |w0| to leading order. The stated tolerance, Delta/(2 tau) |v_t|, leaves a factor e for
    velocity Verlet's half-step offset and the Re-dependence of tau (tangent rate (1 + s)/tau,
    s = 0.3 at Re 10): 0.5 % of v_t (explicit, exponential), 1 % (frozen)."""
    d = diameter_for(10.0)
    a_t = 1.0 if model == "stokes" else cheng_g(terminal_velocity(d) * d / NU)
    tau = mass(d) / (stokes_coefficient(d) * a_t)
    vt = -submerged_weight(d) / (stokes_coefficient(d) * a_t) if model == "stokes" \
        else -terminal_velocity(d)
    dt = 0.01 * tau
    held = {"explicit": 1, "exponential": 1, "frozen": 2}
    errors = {}
    for scheme in SCHEMES:
        work = tmp_path / scheme
        work.mkdir()
        runs = ("run 800" if held[scheme] == 1 else
                f"variable k loop {800 // held[scheme]}\nlabel runs\nrun {held[scheme]}\n"
                "next k\njump SELF runs")
        lc.run(settling(d, dt, runs, scheme, model=model, every=10), work)
        steps, v, _, _ = frames_of(work / "dump.s")
        assert steps[-1] == 800
        ref = reference_settling(d, model, steps * dt)
        errors[scheme] = np.abs(v[:, 2] - ref).max() / abs(vt)
        assert abs(v[-1, 2] - vt) < 1e-3 * abs(vt)       # exp(-8) of the way from terminal
    print(f"{model}: largest error / |v_t|: " + ", ".join(f"{k} {e:.2e}" for k, e in errors.items()))
    for scheme, err in errors.items():
        assert err < held[scheme] * 0.01 / 2, scheme


def test_frozen_run_is_one_explicit_update(tmp_path):
    """Stokes drag, runs of N = 10 steps of dt = 0.05 tau: the drag of a run's setup,
    c (0 - v(n)) from the full-step velocity, kicks all 2N half steps, so v(n+N) = v(n) + N dt
    (c (0 - v(n)) + F_o)/m, to round-off, the explicit update over the run; the per-atom drag
    stays that value through the run. A `run N pre no` without input change evaluates it at its
    first step, from v(n+1/2) = v(n) + (dt/2) (F_previous + F_o)/m, for the remaining
    (N - 1/2) dt."""
    d, n = 1e-4, 10
    m, c = mass(d), stokes_coefficient(d)
    dt = 0.05 * m / c
    fo = np.array([0.0, 0.0, -submerged_weight(d)])
    lc.run(settling(d, dt, f"run {n}\nrun {n}\nrun {n} pre no post no", "frozen", model="stokes",
                    velocity="0.004 -0.001 0.002"), tmp_path)
    steps, v, drag, impulse = frames_of(tmp_path / "dump.s")
    assert list(steps) == list(range(3 * n + 1))
    assert np.allclose(drag[0], c * (0.0 - v[0]), rtol=1e-14)     # dumped at the setup
    for start in (0, n):
        force = c * (0.0 - v[start])
        assert np.allclose(drag[start + 1], force, rtol=1e-14)
        assert np.all(drag[start + 1:start + n + 1] == drag[start + 1])
        expected = v[start] + n * dt * (force + fo) / m
        assert np.allclose(v[start + n], expected, rtol=1e-13, atol=1e-15 * np.abs(v).max())
    start = 2 * n
    half = v[start] + 0.5 * dt * (drag[start] + fo) / m
    force = c * (0.0 - half)
    assert np.allclose(drag[start + 1], force, rtol=1e-13)
    assert np.all(drag[start + 2:] == drag[start + 1])
    expected = half + (n - 0.5) * dt * (force + fo) / m
    assert np.allclose(v[-1], expected, rtol=1e-13, atol=1e-15 * np.abs(v).max())
    assert_impulse_is_the_momentum(d, steps, v, impulse, dt, fo, (0.004, -0.001, 0.002))


def velocity_verlet(v0, uf, fo, c, m, dt, steps, start_force):
    """The explicit drag's velocity Verlet written out from a full-step v0 whose first half kick
    uses start_force (drag only): the full-step velocities of the following steps."""
    v, f, out = np.array(v0, float), np.asarray(start_force) + fo, []
    for _ in range(steps):
        v = v + 0.5 * dt * f / m
        f = c * (uf - v) + fo
        v = v + 0.5 * dt * f / m
        out.append(v)
    return np.array(out)


@pytest.mark.parametrize("scheme,ratio", [("explicit", 0.05), ("frozen", 0.05),
                                          ("exponential", 0.05), ("exponential", 5.0)])
def test_input_update_between_runs(tmp_path, scheme, ratio):
    """The coupling's sequence (cfdem_coupling/coupling/liggghtsLink), through the driver:
    `run N`, then per coupling step begin_input_update(), new nearbed_uf, end_input_update(),
    `run N pre no post no`. Stokes drag, gravity and nearbed_fpg = rho_f V g (buoyancy), so
    F_o = -(rho_p - rho_f) V g. end_input_update() evaluates the next run's first force from
    v(n) with the new u_f, as a setup does: explicit then follows its velocity-Verlet
    recurrence from that force; frozen holds it, v(n+N) = v(n) + N dt (c (u_f - v(n)) + F_o)/m;
    exponential kicks half a step with phi(h/2) and then follows the exact solution at the half
    steps, v(n+k) = v_inf + (v(n) - v_inf) exp(-(k - 1/2) h) (1 + exp(-h))/2, v_inf = u_f + tau
    F_o/m. The impulse is the drag momentum received over all runs."""
    d, n = 1e-4, 10
    m, c = mass(d), stokes_coefficient(d)
    tau = m / c
    dt = ratio * tau
    fo = np.array([0.0, 0.0, -submerged_weight(d)])
    fluids = [(0.0, 0.0, 0.0), (0.003, 0.0, 0.001), (-0.002, 0.001, 0.0)]
    props = ("fix uf all property/atom nearbed_uf vector yes no no 0 0 0\n"
             f"fix fpg all property/atom nearbed_fpg vector yes no no 0 0 {RHO_F * volume(d) * G!r}")
    runs = [f"run {n}"]
    for uf in fluids[1:]:
        runs += ["input_update begin drag",
                 "set atom 1 property/atom nearbed_uf %r %r %r" % uf,
                 "input_update end drag",
                 f"run {n} pre no post no"]
    v_settle = abs(fo[2]) / c
    lc.run(settling(d, dt, "\n".join(runs), scheme, model="stokes", fluid="coupled",
                    props=props, velocity="0.001 0 0", travel=v_settle * dt), tmp_path,
           driver=True)
    steps, v, drag, impulse = frames_of(tmp_path / "dump.s")
    assert list(steps) == list(range(3 * n + 1))
    h = ratio
    for k, uf in enumerate(fluids):
        start = k * n
        uf = np.array(uf)
        first = c * (uf - v[start])                    # the force of the run's first half kick
        if scheme == "explicit":
            expected = velocity_verlet(v[start], uf, fo, c, m, dt, n, first)
        elif scheme == "frozen":
            expected = v[start] + np.arange(1, n + 1)[:, None] * dt * (first + fo) / m
        else:
            v_inf = uf + tau * fo / m
            decay = np.exp(-(np.arange(1, n + 1) - 0.5) * h) * (1 + np.exp(-h)) / 2
            expected = v_inf + (v[start] - v_inf) * decay[:, None]
        err = np.abs(v[start + 1:start + n + 1] - expected).max()
        print(f"{scheme} dt/tau {ratio}, run {k + 1}: largest error {err:.2e} m/s")
        assert err < 1e-12 * np.abs(v).max(), k
    assert_impulse_is_the_momentum(d, steps, v, impulse, dt, fo, (0.001, 0.0, 0.0))


def test_frozen_limits_follow_the_run_length(tmp_path):
    """Stokes drag at dt = 0.3 tau (explicit: monotone): frozen over runs of N = 5 steps holds
    it for N dt = 1.5 tau, one explicit update of factor 1 - 1.5 per run (oscillating: the
    warning, and v_x(5) = -0.5 v_x(0)); N = 10 gives 3 tau, beyond the limit 2: the error at the
    run's start. Exponential at dt = 3 tau (where explicit stops): no warning, v_x decays by
    exp(-3) per step."""
    d = 1e-3
    tau = RHO_P * d * d / (18 * MU)                       # 0.147222 s
    def one(scheme, ratio, n, name):
        work = tmp_path / name
        work.mkdir()
        script = settling(d, ratio * tau, f"run {n}", scheme, model="stokes",
                          fluid="uniform 0 0 0", velocity="0.01 0 0")
        script = script.replace(f"fix gravi all gravity {G} vector 0 0 -1\n", "")
        return lc.run(script, work, check=False), work
    out, work = one("frozen", 0.3, 5, "frozen5")
    assert out.returncode == 0, out.stdout[-1500:]
    expected = ("WARNING: fix nearbed/drag (id drag): the frozen drag oscillates at the run's "
                "start: atom 1 has tau = m/(3 pi mu D A) = 0.147222 (A = 1), the run of N = 5 "
                "steps of dt = 0.0441667 holds it for N dt = 0.220833: N dt/tau = 1.5, above the "
                "limit 1: its velocity relative to the fluid changes sign every run (unstable "
                "from N dt/tau = 2); a monotone run is shorter than 0.147222 (")
    assert expected in out.stdout, out.stdout[-1500:]
    _, v, _, _ = frames_of(work / "dump.s")
    assert abs(v[-1, 0] - (1 - 1.5) * 0.01) < 1e-14
    out, work = one("frozen", 0.3, 10, "frozen10")
    assert out.returncode != 0
    expected = ("ERROR: Fix nearbed/drag (id drag): the frozen drag is unstable: atom 1 has tau = "
                "m/(3 pi mu D A) = 0.147222 (A = 1), the run of N = 10 steps of dt = 0.0441667 "
                "holds it for N dt = 0.441667: N dt/tau = 3, not below the limit 2 of the "
                "scheme; a stable run is shorter than 0.294444 (")
    assert expected in out.stdout, out.stdout[-1500:]
    assert lc.read_dump(work / "dump.s") == []
    out, work = one("frozen", 0.3, 3, "frozen3")
    assert out.returncode == 0 and "WARNING" not in out.stdout, out.stdout[-1500:]
    out, work = one("exponential", 3.0, 10, "exponential")
    assert out.returncode == 0 and "WARNING" not in out.stdout, out.stdout[-1500:]
    _, v, _, _ = frames_of(work / "dump.s")
    k = np.arange(1, 11)
    assert np.allclose(v[1:, 0], 0.01 * np.exp(-(k - 0.5) * 3.0) * (1 + np.exp(-3.0)) / 2,
                       rtol=1e-12, atol=0)


def test_exponential_drag_of_a_particle_no_integrator_moves(tmp_path):
    """Two spheres in the fix's group, gravity on both, nve/sphere on the first only: the held
    sphere gets the drag on a sphere at rest, 3 pi mu D u(z) (Stokes), with no vertical part
    (U_r has none), not the relaxation drag; the free one settles at its terminal velocity
    -m g/(3 pi mu D) (no buoyancy)."""
    d = 1e-4
    m, c = mass(d), stokes_coefficient(d)
    z1, z2 = 0.006, 0.003
    u = lambda z: UMAX * (2 * z / DEPTH - (z / DEPTH) ** 2)
    dt = 10 * m / c
    length = 4 * u(z1) * dt
    script = lc.header((0, length, 0, 20 * d, -0.1, DEPTH), skin=0.1 * d,
                       neighbor="nsq") + f"""
neigh_modify delay 0
create_atoms 1 single {length / 2} {10 * d} {z1} units box
create_atoms 1 single {length / 4} {10 * d} {z2} units box
set group all diameter {d} density {RHO_P}
group free id 1
fix gravi all gravity {G} vector 0 0 -1
fix drag all nearbed/drag model stokes rho_f {RHO_F} nu {NU} fluid channel {Z0} {DEPTH} {UMAX} scheme exponential
fix integr free nve/sphere
timestep {dt!r}
{lc.dump_line(1, "dump.two", COLS)}
run 10
"""
    lc.run(script, tmp_path)
    frames = lc.read_dump(tmp_path / "dump.two")
    for _, fr in frames[1:]:
        assert fr["z"][1] == z2 and fr["vx"][1] == 0.0
        assert abs(fr["f_drag[1]"][1] - c * u(z2)) < 1e-13 * c * u(z2)
        assert fr["f_drag[3]"][1] == 0.0
    last = frames[-1][1]
    assert abs(last["vz"][0] + m * G / c) < 1e-12 * m * G / c


def test_exponential_needs_the_forces_before_it(tmp_path):
    """The other forces are read from f when the fix acts, in the order the fixes are defined:
    fix gravity after it would be integrated explicitly (at dt = 10 tau, settling 10 times too
    fast), so it is refused; before it, the run goes."""
    base = lc.header((0, 0.01, 0, 0.01, 0, 0.01)) + """
create_atoms 1 single 0.005 0.005 0.005 units box
set atom 1 diameter 0.001 density 2650
"""
    drag = "fix drag all nearbed/drag model stokes rho_f 1000 nu 1e-6 fluid uniform 0 0 0 scheme exponential\n"
    gravity = "fix gravi all gravity 9.81 vector 0 0 -1\n"
    out = lc.run(base + drag + gravity + "fix integr all nve/sphere\nrun 1\n", tmp_path, check=False,
                 name="in.after")
    assert out.returncode != 0
    assert ("ERROR: Fix nearbed/drag (id drag): scheme exponential holds the other forces on a "
            "particle over a step, read from its force when this fix acts (post_force, in the "
            "order the fixes are defined): fix 'gravi' (style gravity) acts after it on particles "
            "of group 'all'; define fix nearbed/drag after the fixes that apply forces (") \
        in out.stdout, out.stdout[-1500:]
    lc.run(base + gravity + drag + "fix integr all nve/sphere\nrun 1\n", tmp_path, name="in.before")
    out = lc.run(base + gravity + drag + "fix integr all nve/limit absolute 1e-4\nrun 1\n", tmp_path,
                 check=False, name="in.limit")
    assert out.returncode != 0
    assert ("ERROR: Fix nearbed/drag (id drag): scheme exponential is derived for the "
            "velocity-Verlet kicks v += (dt/2) f/m of fix nve/sphere and fix nve: fix 'integr' "
            "(style nve/limit) integrates particles of group 'all' (") in out.stdout, \
        out.stdout[-1500:]
    out = lc.run(base + "fix push all addforce 1e400 0 0\n" + drag
                 + "fix integr all nve/sphere\nrun 1\n", tmp_path, check=False, name="in.inf")
    assert out.returncode != 0
    assert ("ERROR on proc 0: Fix nearbed/drag (id drag): atom 1: the force on it without this "
            "fix's drag, (inf, 0, 0), is not finite (scheme exponential holds it over the step) (") \
        in out.stdout, out.stdout[-1500:]


def test_scheme_is_echoed(tmp_path):
    script = lc.header((0, 0.01, 0, 0.01, 0, 0.01)) + """
create_atoms 1 single 0.005 0.005 0.005 units box
set atom 1 diameter 0.001 density 2650
fix drag all nearbed/drag model stokes rho_f 1000 nu 1e-6 fluid uniform 0 0 0 scheme frozen
run 1
"""
    out = lc.run(script, tmp_path)
    assert re.search(r"^fix nearbed/drag \(id drag\): model stokes, scheme frozen, rho_f 1000, "
                     r"nu 1e-06$", out.stdout, re.M), out.stdout[-1500:]
