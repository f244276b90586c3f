"""nearbedlib.timeseries on series whose statistics are known exactly.

AR(1), x_t = phi x_{t-1} + e_t: rho(t) = phi^t, so tau_int = 1/2 + sum_t phi^t
= (1 + phi) / (2 (1 - phi)) and var(mean) = var(x) 2 tau_int / n for n >> tau_int (Sokal 1997;
Flyvbjerg & Petersen 1989).  The estimates are compared with these within
their own statistical errors (three standard deviations; fixed seeds keep the test repeatable,
and the margins were not tuned to them).
"""
import math

import numpy as np
import pytest

from nearbedlib import timeseries as ts


def ar1(n, phi, sd, seed):
    """Stationary AR(1) series of standard deviation sd."""
    rng = np.random.default_rng(seed)
    e = rng.normal(0.0, sd * math.sqrt(1.0 - phi * phi), n)
    x = np.empty(n)
    prev = rng.normal(0.0, sd)
    for i in range(n):
        prev = phi * prev + e[i]
        x[i] = prev
    return x


@pytest.mark.parametrize("phi,seed", [(0.0, 3), (0.5, 4), (0.8, 5), (0.9, 6)])
def test_ar1_autocorrelation_time_and_blocking_error(phi, seed):
    n, sd = 40000, 2.0
    x = 7.0 + ar1(n, phi, sd, seed)
    tau_exact = (1 + phi) / (2 * (1 - phi))
    err_exact = sd * math.sqrt(2 * tau_exact / n)
    tau, dtau, window = ts.integrated_autocorrelation_time(x)
    assert abs(tau - tau_exact) < 3 * dtau + 0.02, (tau, dtau, tau_exact)
    blk = ts.blocking(x)
    assert blk.blocks >= ts.MIN_BLOCKS
    assert abs(blk.error - err_exact) < 3 * blk.error_uncertainty, (blk.error, err_exact)
    # the plateau implies the same tau_int, within the error of the blocked error
    assert abs(0.5 * (blk.error / blk.levels[0][2]) ** 2 - tau_exact) < \
        6 * tau_exact * blk.error_uncertainty / blk.error


def test_steady_state_of_a_series_with_a_transient():
    """A step transient of 1000 samples 4 standard deviations above the steady level, then
    AR(1) noise: MSER-5 finds the end of the step, the mean is the steady level."""
    n, start, sd, phi = 6000, 1000, 1.0, 0.8
    t = 0.01 * np.arange(n)
    x = 3.0 + ar1(n, phi, sd, 11)
    x[:start] += 4.0
    st = ts.steady_state(t, x)
    assert abs(st.start - start) <= 5 * ts.MSER_BATCH
    assert st.t_start == pytest.approx(t[st.start])
    assert abs(st.mean - 3.0) < 3 * st.error
    tau_exact = (1 + phi) / (2 * (1 - phi))
    assert abs(st.tau_int - 0.01 * tau_exact) < 3 * st.tau_int_error + 1e-4
    assert st.dt == pytest.approx(0.01)


def test_exponential_transient_is_cut_where_it_is_below_the_noise():
    """x = 10 exp(-t/tau) + noise of unit variance: the transient is under one standard error
    of the remaining mean from t = tau ln(10 / sd_mean); MSER-5 truncates between where it is
    one standard deviation of the noise (tau ln 10) and a few times later."""
    n, tau = 8000, 300.0
    t = np.arange(n, dtype=float)
    x = 10.0 * np.exp(-t / tau) + ar1(n, 0.0, 1.0, 12)
    start = ts.steady_start(t, x)
    assert tau * math.log(10.0) <= start <= 4 * tau * math.log(10.0)


def test_a_drifting_record_is_not_steady():
    t = 0.5 * np.arange(2000)
    x = 0.01 * t + ar1(2000, 0.5, 1.0, 13)
    with pytest.raises(ts.NotSteady) as err:
        ts.steady_state(t, x)
    assert str(err.value).startswith("no steady state: the MSER-5 truncation point t = ")
    assert str(err.value).endswith("s lies in the second half of the record "
                                   "(t = 0 .. 999.5 s); run longer")


def test_too_short_for_the_steady_state_detection():
    with pytest.raises(ts.RecordTooShort) as err:
        ts.steady_state(np.arange(49.0), np.ones(49))
    assert str(err.value) == ("record too short for the steady-state detection: 49 samples, "
                              "MSER-5 needs at least 50 (10 batches of 5)")


def test_too_short_for_the_error_estimate():
    """Strongly correlated (tau_int = 99.5 samples) and 300 samples long: no block size leaves
    8 blocks and passes the plateau criterion."""
    x = ar1(300, 0.99, 1.0, 14)
    with pytest.raises(ts.RecordTooShort) as err:
        ts.blocking(x)
    assert str(err.value) == ("steady part too short for the block-averaging error: 300 "
                              "samples; the blocked standard error reaches no plateau with "
                              "at least 8 blocks")
    with pytest.raises(ts.RecordTooShort) as err:
        ts.steady_state(np.arange(300.0), x, start=0)
    assert "steady part too short" in str(err.value)


def test_lower_bound_of_the_error_where_blocking_finds_no_plateau():
    """AR(1) with tau_int = 49.5 samples over 1000 samples: no plateau with 8 blocks, so the
    largest blocked error with 8 blocks or more bounds the true one from below; it is more
    than the naive error of uncorrelated samples, and for white noise it is that naive error
    (the plateau from the start, within its uncertainty)."""
    phi, n, sd = 0.98, 1000, 1.0
    tau_exact = (1 + phi) / (2 * (1 - phi))
    err_exact = sd * math.sqrt(2 * tau_exact / n)
    below = 0
    for seed in range(20):
        x = ar1(n, phi, sd, 100 + seed)
        with pytest.raises(ts.RecordTooShort):
            ts.blocking(x)
        bound = ts.blocking_lower_bound(x)
        assert bound > 2 * x.std() / math.sqrt(n)
        below += bound < err_exact
    assert below >= 18                    # a bound, up to the scatter of the blocked error
    white = np.random.default_rng(7).normal(0.0, 1.0, 4096)
    naive = white.std(ddof=1) / math.sqrt(len(white))
    assert abs(ts.blocking_lower_bound(white) - naive) < 3 * naive / math.sqrt(2 * 8)
    assert math.isnan(ts.blocking_lower_bound(white[:7]))      # fewer than 8 blocks at all


def test_autocorrelation_that_does_not_decay():
    x = np.arange(200.0)           # a ramp: rho(t) decays over the whole record
    with pytest.raises(ts.RecordTooShort) as err:
        ts.integrated_autocorrelation_time(x)
    assert str(err.value) == ("steady part too short for the autocorrelation time: 200 "
                              "samples; the autocorrelation has not decayed within half of it")


def test_a_constant_series():
    """No fluctuation (grains at rest): mean exact, zero error, tau_int 1/2 sample."""
    t = np.arange(100.0)
    st = ts.steady_state(t, np.full(100, 2.5))
    assert (st.start, st.mean, st.error, st.tau_int) == (0, 2.5, 0.0, 0.5)


def test_mser_statistic_by_hand():
    """Ten batches of means 9, 1, 1, ..., 1 (the first batch a transient): MSER(0) is
    var/10 = (64 * 9 / 100) / 10 > 0 = MSER(1), so the truncation is one batch."""
    x = np.repeat([9.0] + [1.0] * 9, 5)
    start, mser = ts.mser_truncation(x)
    assert start == 5
    assert mser[0] == pytest.approx(64 * 9 / 100 / 10)
    assert mser[1] == 0.0


def test_a_periodic_series_is_not_given_a_smaller_error_than_the_naive_one():
    """q(t) of grains rolling in phase: a sinusoid of period 8 samples plus a little noise.
    Blocks of whole periods cancel the oscillation, so the blocked error dips at B = 8; the
    reported error never falls below that of the smaller blocks (here the naive one)."""
    n = 4000
    x = np.sin(2 * math.pi * np.arange(n) / 8.0) + 0.05 * ar1(n, 0.0, 1.0, 15)
    blk = ts.blocking(x)
    assert blk.error >= blk.levels[0][2]
    assert blk.levels[3][2] < 0.2 * blk.levels[0][2]      # the dip at B = 8 is there


def test_the_report_gives_the_lower_bound_where_blocking_finds_no_plateau():
    """`nearbed transport` on a steady record without a blocking plateau (the AR(1) above,
    tau_int = 99.5 samples over 300): no error bar, but the summary and the printed line carry
    the largest blocked error as a lower bound of it; a record with an error bar has none."""
    from nearbedlib import bedload_case, transport_report
    t = np.arange(300.0)
    x = 1e-6 * (5.0 + 0.1 * ar1(300, 0.99, 1.0, 14))
    res = bedload_case.Result("coupled", {}, t, x, 0, True, float(x.mean()))
    res.summary = bedload_case._statistics_summary(res)
    bound = ts.blocking_lower_bound(x)
    assert res.summary["q_uncertainty"] is None and res.summary["q_uncertainty_min"] == bound
    assert f"NO ERROR ESTIMATE: at least +- {bound:.1e} by blocking; 300 frames" \
        in transport_report._averaging_line(res)
    white = 1e-6 * (5.0 + 0.1 * np.random.default_rng(7).normal(0.0, 1.0, 4096))
    tw = np.arange(4096.0)
    st = ts.steady_state(tw, white, 0)
    res = bedload_case.Result("coupled", {}, tw, white, 0, True, float(white.mean()), st)
    res.summary = bedload_case._statistics_summary(res)
    assert "q_uncertainty_min" not in res.summary \
        and "at least" not in transport_report._averaging_line(res)
