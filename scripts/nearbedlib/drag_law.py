"""The drag laws of liggghts_src/nearbed_drag_law.h, evaluated through its C interface
(libnearbed_drag.so, found as environment.py says).

These are the scalar laws.  fix nearbed/drag evaluates the same laws in the batch of
nearbed_drag_batch.h (vector exp/log on AVX2), equal to the scalar laws to a few units in the
last place (tests/unit/test_drag_batch.cpp).
"""
import ctypes
import math

import numpy as np

from . import environment

_lib = None


def library_path():
    """The C interface's shared library (raises environment.NotFoundError if missing)."""
    return environment.program("libnearbed_drag")


def _load():
    global _lib
    if _lib is None:
        lib = ctypes.CDLL(str(library_path()))
        dp = ctypes.POINTER(ctypes.c_double)
        lib.nearbed_model_count.restype = ctypes.c_int
        lib.nearbed_model_name.restype = ctypes.c_char_p
        lib.nearbed_model_name.argtypes = [ctypes.c_int]
        lib.nearbed_model_index.restype = ctypes.c_int
        lib.nearbed_model_index.argtypes = [ctypes.c_char_p]
        lib.nearbed_correction.restype = ctypes.c_int
        lib.nearbed_correction.argtypes = [ctypes.c_int, ctypes.c_int, dp, dp, dp, ctypes.c_double,
                                           ctypes.c_double, ctypes.c_double, ctypes.c_double,
                                           ctypes.c_double, dp]
        lib.nearbed_wall_factor.argtypes = [ctypes.c_int, dp, dp]
        lib.nearbed_cheng_g.argtypes = [ctypes.c_int, dp, dp]
        lib.nearbed_default_parameters.argtypes = [dp, dp, dp, dp]
        lib.nearbed_property_name.restype = ctypes.c_char_p
        lib.nearbed_property_name.argtypes = [ctypes.c_int]
        lib.nearbed_coupling_limit.restype = ctypes.c_double
        lib.nearbed_coupling_limit.argtypes = [ctypes.c_char_p]
        _lib = lib
    return _lib


def _ptr(a):
    return a.ctypes.data_as(ctypes.POINTER(ctypes.c_double))


def models():
    lib = _load()
    return [lib.nearbed_model_name(i).decode() for i in range(lib.nearbed_model_count())]


def property_names():
    """The per-atom properties the coupling sets and fix nearbed/drag reads (nearbed_exchange.h):
    fluid velocity, void fraction, bed elevation, pressure-gradient force."""
    lib = _load()
    return [lib.nearbed_property_name(i).decode() for i in range(4)]


def coupling_limit(name):
    """A limit of the coupling's checks (nearbed_exchange.h): relaxation, fluid_relaxation,
    particle_courant, fluid_courant or cell_particle_volume."""
    value = _load().nearbed_coupling_limit(name.encode())
    if math.isnan(value):
        raise ValueError(f"no coupling limit '{name}': expected relaxation, fluid_relaxation, "
                         "particle_courant, fluid_courant or cell_particle_volume")
    return value


def default_parameters():
    """dict alpha, beta1, beta2, eps_min: the published A2 constants of the C++ code."""
    vals = [ctypes.c_double() for _ in range(4)]
    _load().nearbed_default_parameters(*[ctypes.byref(v) for v in vals])
    return dict(zip(("alpha", "beta1", "beta2", "eps_min"), (v.value for v in vals)))


def correction(model, h_over_d, re, eps=1.0, alpha=None, beta1=None, beta2=None,
               hcut=math.inf, eps_min=None):
    """A of `model` (a name of models()) at arrays h/D, Re, eps (broadcast)."""
    lib = _load()
    index = lib.nearbed_model_index(model.encode())
    if index < 0:
        raise ValueError(f"unknown drag model {model!r}; expected one of {', '.join(models())}")
    d = default_parameters()
    hd, r, e = np.broadcast_arrays(np.asarray(h_over_d, float), np.asarray(re, float),
                                   np.asarray(eps, float))
    hd, r, e = (np.ascontiguousarray(x, dtype=float).ravel() for x in (hd, r, e))
    out = np.empty_like(hd)
    lib.nearbed_correction(index, hd.size, _ptr(hd), _ptr(r), _ptr(e),
                           d["alpha"] if alpha is None else alpha,
                           d["beta1"] if beta1 is None else beta1,
                           d["beta2"] if beta2 is None else beta2,
                           hcut, d["eps_min"] if eps_min is None else eps_min, _ptr(out))
    shape = np.broadcast(np.asarray(h_over_d), np.asarray(re), np.asarray(eps)).shape
    return out.reshape(shape)


def wall_factor(h_over_d):
    hd = np.ascontiguousarray(np.atleast_1d(h_over_d), dtype=float)
    out = np.empty_like(hd)
    _load().nearbed_wall_factor(hd.size, _ptr(hd), _ptr(out))
    return out.reshape(np.shape(h_over_d))


def cheng_g(re):
    r = np.ascontiguousarray(np.atleast_1d(re), dtype=float)
    out = np.empty_like(r)
    _load().nearbed_cheng_g(r.size, _ptr(r), _ptr(out))
    return out.reshape(np.shape(re))
