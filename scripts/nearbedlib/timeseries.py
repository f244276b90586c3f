"""Steady state, mean and uncertainty of a sampled time series (the transport rate q(t)).

Three steps, each a pure function of the samples x[0..n-1] (evenly spaced in time):

1. Start of the steady state: MSER-5 (White 1997, Simulation 69(6), 323-334; the batch size 5 of
   White, Cobb & Spratt 2000, Proc. 2000 Winter Simulation Conference).  The series is cut into
   m batches of 5 samples with means Z_j; for each truncation d (in batches)

       MSER(d) = (1 / (m - d)^2) sum_{j >= d} (Z_j - mean_{j >= d} Z)^2,

   the squared standard error of the remaining mean, is smallest where the transient is gone
   and as much of the record as possible is kept.  The truncation is d* = argmin MSER(d).  The
   last max(5, m/10) batches are never a candidate (MSER of a few batches is noise), and a d*
   in the second half of the record means the record has not settled: no steady state (the
   usual rule that goes with MSER: the run is too short).
2. Standard error of the mean of the steady part: blocking (Flyvbjerg & Petersen 1989, J. Chem.
   Phys. 91, 461-466).  Neighbouring samples are averaged pairwise again and again; at block
   size B = 2^k with n_k blocks the naive error s_k = sqrt(var_k / (n_k - 1)) grows with B
   until the blocks are uncorrelated, then stays on a plateau, the error of the mean.  The
   plateau is taken at the smallest B with B^3 > 2 n (s_k / s_0)^4 (Lee, Conduit, Nemec,
   Lopez Rios & Drummond 2011, Phys. Rev. E 83, 066706: the block size that balances
   the residual correlation bias against the statistical error of s_k), which must leave at
   least MIN_BLOCKS blocks; s_k itself is uncertain by s_k / sqrt(2 (n_k - 1)).  The error
   reported is the largest s_j of the block sizes up to that one: for a correlated series that
   is s_k itself (s grows with B), but a periodic one (grains rolling in phase) has an s_k that
   dips where the block spans whole periods, which would understate the error.
3. Integrated autocorrelation time tau_int = 1/2 + sum_{t >= 1} rho(t), estimated with Sokal's
   self-consistent window (Sokal 1997, "Monte Carlo methods in statistical mechanics:
   foundations and new algorithms", Cargese lectures, sec. 3): the sum runs to the smallest M
   with M >= WINDOW_C tau_int(M); its error is tau_int sqrt(2 (2 M + 1) / n) (Madras & Sokal
   1988, J. Stat. Phys. 50, 109).  var(mean) = var(x) 2 tau_int / n, so the plateau
   of step 2 also implies tau_int = (s_plateau / s_0)^2 / 2: the two are independent estimates.

Means of several records (runs from different initial states) are combined by inverse variance,
their error scaled up where they scatter more than their errors say (combine_estimates).
"""
import math
from dataclasses import dataclass

import numpy as np

MSER_BATCH = 5          # samples per batch (MSER-5)
MSER_MIN_BATCHES = 10   # fewer batches than this cannot show a transient and a steady part
MIN_BLOCKS = 8          # blocks left at the plateau: the error is then known to 27 %
WINDOW_C = 6.0          # Sokal's window constant (he advises 4 to 10)


class SteadyStateError(ValueError):
    """The record cannot give a steady-state mean with an uncertainty."""


class RecordTooShort(SteadyStateError):
    """Too few samples for the steady-state detection or for the error estimate."""


class NotSteady(SteadyStateError):
    """The record has not reached a steady state."""


def mser_truncation(x, batch=MSER_BATCH):
    """MSER-5: index of the first steady sample, and the MSER statistic of every truncation
    (in batches).  Raises RecordTooShort below MSER_MIN_BATCHES batches."""
    x = np.asarray(x, dtype=float)
    m = len(x) // batch
    if m < MSER_MIN_BATCHES:
        raise RecordTooShort(
            f"record too short for the steady-state detection: {len(x)} samples, MSER-5 "
            f"needs at least {MSER_MIN_BATCHES * batch} ({MSER_MIN_BATCHES} batches of {batch})")
    z = x[:m * batch].reshape(m, batch).mean(axis=1)
    kept = np.arange(m, 0, -1, dtype=float)               # batches kept after truncation d
    s1 = np.cumsum(z[::-1])[::-1]
    s2 = np.cumsum((z * z)[::-1])[::-1]
    mser = np.maximum(s2 / kept - (s1 / kept) ** 2, 0.0) / kept
    last = m - max(5, m // 10)                            # last candidate truncation
    return int(np.argmin(mser[:last + 1])) * batch, mser


def steady_start(t, x):
    """Index of the first steady sample of x(t) (MSER-5).  Raises RecordTooShort, or NotSteady
    when the truncation lies in the second half of the record."""
    start, _ = mser_truncation(x)
    if 2 * start > len(x):
        raise NotSteady(
            f"no steady state: the MSER-5 truncation point t = {t[start]:.4g} s lies in the "
            f"second half of the record (t = {t[0]:.4g} .. {t[-1]:.4g} s); run longer")
    return start


@dataclass
class Blocking:
    """Blocking analysis: the error of the mean at the plateau and every level."""
    error: float            # standard error of the mean
    error_uncertainty: float
    block_size: int         # samples per block at the plateau
    blocks: int             # blocks at the plateau
    levels: np.ndarray      # rows (block size, blocks, s_k, uncertainty of s_k)


def blocking_levels(x):
    """Every level of the blocking of x: rows (block size, blocks, s_k, uncertainty of s_k)."""
    y = np.asarray(x, dtype=float)
    rows = []
    size = 1
    while len(y) >= 2:
        k = len(y)
        s = math.sqrt(y.var() / (k - 1))
        rows.append((size, k, s, s / math.sqrt(2.0 * (k - 1))))
        y = 0.5 * (y[0:k - 1:2] + y[1:k:2])
        size *= 2
    return np.array(rows) if rows else np.zeros((0, 4))


def blocking_lower_bound(x, min_blocks=MIN_BLOCKS):
    """The largest blocked standard error s_k with at least min_blocks blocks: the error of the
    mean is at least this when blocking finds no plateau (s_k still grows with the block)."""
    levels = blocking_levels(x)
    ok = levels[levels[:, 1] >= min_blocks] if len(levels) else levels
    return float(ok[:, 2].max()) if len(ok) else math.nan


def blocking(x, min_blocks=MIN_BLOCKS):
    """Flyvbjerg-Petersen blocking of x with the plateau criterion of Lee et al. (2011).

    Raises RecordTooShort when no block size passes the criterion with min_blocks blocks."""
    n = len(x)
    levels = blocking_levels(x)
    rows = [tuple(r) for r in levels]
    if len(rows) == 0 or rows[0][2] == 0.0:
        if len(rows) and n >= min_blocks:             # a constant series: no fluctuation at all
            return Blocking(0.0, 0.0, 1, n, levels)
        raise RecordTooShort(f"steady part too short for the block-averaging error: {n} samples")
    s0 = rows[0][2]
    for i, (size, k, s, ds) in enumerate(rows):
        if k < min_blocks:
            break
        if size ** 3 > 2.0 * n * (s / s0) ** 4:
            j = max(range(i + 1), key=lambda m: rows[m][2])     # never below a smaller block
            return Blocking(rows[j][2], rows[j][3], int(size), int(k), levels)
    raise RecordTooShort(
        f"steady part too short for the block-averaging error: {n} samples; the blocked "
        f"standard error reaches no plateau with at least {min_blocks} blocks")


def autocorrelation(x):
    """Normalised autocorrelation rho(t), t = 0 .. n-1 (FFT, zero-padded: no wrap-around)."""
    y = np.asarray(x, dtype=float) - np.mean(x)
    n = len(y)
    f = np.fft.rfft(y, 2 * n)
    acf = np.fft.irfft(f * np.conj(f))[:n]
    return acf / acf[0] if acf[0] > 0 else np.zeros(n)


def integrated_autocorrelation_time(x, c=WINDOW_C):
    """(tau_int, its error, window M) in samples, Sokal's automatic window.

    Raises RecordTooShort when no window M < n/2 satisfies M >= c tau_int(M)."""
    x = np.asarray(x, dtype=float)
    n = len(x)
    if n < 4 or np.ptp(x) == 0.0:
        if n >= 4:
            return 0.5, 0.0, 0
        raise RecordTooShort(f"steady part too short for the autocorrelation time: {n} samples")
    tau = 0.5 + np.cumsum(autocorrelation(x)[1:])      # tau[M-1] = tau_int with window M
    window = np.arange(1, n)
    ok = np.nonzero(window >= c * tau)[0]
    if len(ok) == 0 or window[ok[0]] >= n // 2:
        raise RecordTooShort(
            f"steady part too short for the autocorrelation time: {n} samples; the "
            f"autocorrelation has not decayed within half of it")
    m = int(window[ok[0]])
    t = float(tau[m - 1])
    return t, t * math.sqrt(2.0 * (2 * m + 1) / n), m


@dataclass
class SteadyState:
    """Steady-state statistics of a sampled series."""
    start: int                  # index of the first steady sample
    t_start: float              # its time
    n: int                      # steady samples
    mean: float
    error: float                # standard error of the mean (blocking plateau)
    error_uncertainty: float
    block_size: int
    blocks: int
    tau_int: float              # integrated autocorrelation time [time units]
    tau_int_error: float
    tau_int_blocking: float     # tau_int implied by the blocking plateau [time units]
    dt: float                   # sample spacing


def steady_state(t, x, start=None):
    """Steady-state mean of x(t) with its uncertainty and autocorrelation time.

    start: index of the first steady sample, None to detect it (MSER-5).  Raises
    RecordTooShort or NotSteady."""
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    if start is None:
        start = steady_start(t, x)
    tail = x[start:]
    dt = float((t[-1] - t[start]) / (len(tail) - 1)) if len(tail) > 1 else 0.0
    blk = blocking(tail)
    tau, dtau, _ = integrated_autocorrelation_time(tail)
    s0 = blk.levels[0][2]
    tau_blk = 0.5 * (blk.error / s0) ** 2 if s0 > 0 else 0.5
    return SteadyState(int(start), float(t[start]), len(tail), float(tail.mean()), blk.error,
                       blk.error_uncertainty, blk.block_size, blk.blocks, tau * dt, dtau * dt,
                       tau_blk * dt, dt)


def combine_estimates(values, errors):
    """Inverse-variance mean of independent estimates with their standard errors: (mean,
    error, chi2 per degree of freedom or NaN for one estimate). When the estimates scatter more
    than their errors say (chi2 per dof > 1: records of q from different initial states, whose
    blocking errors miss the slow drift of the bed), the error is scaled by sqrt(chi2), the
    Particle Data Group's scale factor (Review of Particle Physics, Introduction, "Averages
    and fits"); it is never made smaller. One estimate without an error
    is returned as it is, error NaN; several, any without an error: the plain mean and the
    standard error of their scatter (independent runs: a cruder error, n - 1 degrees of
    freedom), chi2 NaN."""
    v = np.asarray(values, dtype=float)
    e = np.asarray(errors, dtype=float)
    if len(v) == 0:
        raise ValueError("no estimates to combine")
    if not np.all(np.isfinite(e) & (e > 0)):
        scatter = float(v.std(ddof=1) / math.sqrt(len(v))) if len(v) > 1 else math.nan
        return float(v.mean()), scatter, math.nan
    w = 1.0 / e ** 2
    mean = float(np.sum(w * v) / np.sum(w))
    chi2 = float(np.sum(w * (v - mean) ** 2) / (len(v) - 1)) if len(v) > 1 else math.nan
    scale = math.sqrt(chi2) if chi2 > 1.0 else 1.0
    return mean, scale / math.sqrt(float(np.sum(w))), chi2
