"""Drag laws typed again from the papers, independently of liggghts_src/nearbed_drag_law.h and of
scripts/nearbedlib (it imports neither), as the oracle of the tests that check the laws' results.
Each test folder's conftest.py puts tests/ on sys.path: `from oracles import cheng_g`."""
import math

# Cheng (2009) Powder Technol. 189:395, eq. (11), as the correction to Stokes drag.
def cheng_g(re):
    return (1 + 0.27 * re) ** 0.43 + 0.47 * (re / 24) * (1 - math.exp(-0.04 * re ** 0.38))


# Xie et al. (2023) eq. (4): Stokes-flow wall factor.
def wall_factor(hd):
    return 1 + 0.6235 / (2 * max(hd, 0.5) - 0.11)


def a1(hd, re):
    return wall_factor(hd) * cheng_g(re)


# Xie et al. (2023) eq. (8)-(9), the reconstructed form of the project's spec.
def a2(hd, re, alpha=0.1746, beta1=0.3, beta2=0.28):
    hd = max(hd, 0.5)
    xi = 1 - alpha * math.exp(-beta1 * hd) * (1 - math.exp(-beta2 * re))
    return wall_factor(hd) * ((1 + 0.27 * re) ** (0.43 * xi)
                              + 0.47 * (re / 24) * (1 - math.exp(-0.04 * re ** 0.38)))


def bisect(fun, lo, hi, tol=1e-15, maxiter=200):
    flo = fun(lo)
    for _ in range(maxiter):
        mid = 0.5 * (lo + hi)
        fmid = fun(mid)
        if (fmid > 0) == (flo > 0):
            lo, flo = mid, fmid
        else:
            hi = mid
        if hi - lo < tol * abs(hi):
            break
    return 0.5 * (lo + hi)
