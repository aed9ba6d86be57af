"""Python interface to the ssdrag closure library (corrected Syamlal solid-solid drag), over its C API.

For post-processing a solver's cells (numpy arrays, a ParaView Programmable Filter) and for looking at a model:

    import ssdrag
    mix = ssdrag.Mixture(d_s=5e-4, d_b=5e-3, rho_s=2650.0, rho_b=800.0, restitution=0.9, friction=0.15)
    model = ssdrag.built_in_model("default")            # or "dense", or ssdrag.load_model("model.toml")
    cells = ssdrag.corrected_cells(model, mix, alpha_s, alpha_b, slip, delta)   # arrays or numbers
    cells.K, cells.omega, cells.clamped, cells.n_clamped

SI units throughout: diameters and delta [m], densities [kg/m^3], slip = |u_b - u_s| [m/s], K [kg m^-3 s^-1]
such that the force on the small phase per unit volume is K (u_b - u_s). Failures raise ssdrag.Error (a
subclass per status: InvalidArgument, OutOfValidity, ModelFileError, UnknownName) with the library's message.
The batched calls need numpy; the single-point calls do not. The library is found through $SSDRAG_LIBRARY
(a path to libssdrag.so), else next to an installed copy of this module, else by the dynamic loader's search.
"""

import ctypes
import ctypes.util
import os
from dataclasses import dataclass
from pathlib import Path

# Set when the module is installed (cmake/SsdragInstallPython.cmake): the shared library, relative to this file.
_INSTALLED_LIBRARY = "@SSDRAG_PYTHON_TO_LIBRARY@"


class Error(Exception):
    """A failure of the library: `status` is its SSDRAG_* code, the message its ssdrag_last_error()."""

    def __init__(self, status, message):
        super().__init__(message)
        self.status = status


class InvalidArgument(Error, ValueError):
    """NaN, negative or impossible input (SSDRAG_ERR_INVALID_ARGUMENT)."""


class OutOfValidity(Error):
    """Outside the model's validity box in strict mode (SSDRAG_ERR_OUT_OF_VALIDITY)."""


class ModelFileError(Error):
    """Model file missing, unreadable or malformed (SSDRAG_ERR_MODEL_FILE)."""


class UnknownName(Error, KeyError):
    """No built-in model of that name (SSDRAG_ERR_UNKNOWN_NAME)."""

    def __str__(self):  # KeyError would quote the message
        return Exception.__str__(self)


_ERRORS = {1: InvalidArgument, 2: OutOfValidity, 3: ModelFileError, 4: UnknownName}
_RDF = {"lebowitz": 0, "mansoori": 1, "carnahan_starling": 2}


def _library_path():
    explicit = os.environ.get("SSDRAG_LIBRARY")
    if explicit:
        return explicit
    if not _INSTALLED_LIBRARY.startswith("@"):
        installed = (Path(__file__).resolve().parent / _INSTALLED_LIBRARY).resolve()
        if installed.exists():
            return str(installed)
    found = ctypes.util.find_library("ssdrag")
    if found is None:
        raise ImportError("ssdrag: libssdrag.so not found; set SSDRAG_LIBRARY to its path "
                          "(e.g. build/closure/libssdrag.so)")
    return found


class _CMixture(ctypes.Structure):
    _fields_ = [("d_s", ctypes.c_double), ("d_b", ctypes.c_double), ("rho_s", ctypes.c_double),
                ("rho_b", ctypes.c_double), ("restitution", ctypes.c_double), ("friction", ctypes.c_double),
                ("rdf", ctypes.c_int), ("max_packing", ctypes.c_double)]


def _load():
    path = _library_path()
    try:
        return ctypes.CDLL(path)
    except OSError as e:
        how = "$SSDRAG_LIBRARY" if os.environ.get("SSDRAG_LIBRARY") else "found"
        raise ImportError(f"ssdrag: cannot load the library {path} ({how}): {e}") from e


_lib = _load()
_P = ctypes.c_void_p
_D = ctypes.c_double
_PD = ctypes.POINTER(ctypes.c_double)
_PI = ctypes.POINTER(ctypes.c_int)
_SZ = ctypes.c_size_t
_PSZ = ctypes.POINTER(ctypes.c_size_t)
_PMIX = ctypes.POINTER(_CMixture)
for _name, _args in {
    "ssdrag_model_default": [ctypes.POINTER(_P)],
    "ssdrag_model_load": [ctypes.c_char_p, ctypes.POINTER(_P)],
    "ssdrag_model_builtin": [ctypes.c_char_p, ctypes.POINTER(_P)],
    "ssdrag_model_set_policy": [_P, ctypes.c_int],
    "ssdrag_model_form": [_P, ctypes.POINTER(ctypes.c_char_p)],
    "ssdrag_model_validity": [_P, _PD],
    "ssdrag_model_has_coverage": [_P, _PI],
    "ssdrag_model_coverage": [_P, _SZ, _PSZ, _PD, _PD, _PD, _PD, _PD],
    "ssdrag_g0": [_PMIX, _D, _D, _PD],
    "ssdrag_syamlal": [_PMIX, _D, _D, _D, _PD],
    "ssdrag_omega_ex": [_P, _D, _D, _D, _PD, _PI],
    "ssdrag_omega_covered": [_P, _D, _D, _D, _PI],
    "ssdrag_corrected_ex": [_P, _PMIX, _D, _D, _D, _D, _PD, _PI],
    "ssdrag_syamlal_n": [_PMIX, _SZ, _PD, _PD, _PD, _PD],
    "ssdrag_corrected_n_fields": [_P, _PMIX, _SZ, _PD, _PD, _PD, _PD, _PD, _PD, _PI, _PSZ],
    "ssdrag_covered_n": [_P, _PMIX, _SZ, _PD, _PD, _PD, _PD, _PI, _PSZ],
}.items():
    getattr(_lib, _name).argtypes = _args
    getattr(_lib, _name).restype = ctypes.c_int
_lib.ssdrag_model_free.argtypes = [_P]
_lib.ssdrag_model_free.restype = None
_lib.ssdrag_last_error.restype = ctypes.c_char_p
_lib.ssdrag_version.restype = ctypes.c_char_p


def _check(status):
    if status != 0:
        # The message is the calling thread's (thread-local in the library); ctypes calls on this thread.
        raise _ERRORS.get(status, Error)(status, _lib.ssdrag_last_error().decode())


def version():
    """The library's version, e.g. "0.2.0" (the one loaded)."""
    return _lib.ssdrag_version().decode()


@dataclass
class Mixture:
    """The two particle phases: diameters [m], material densities [kg/m^3], restitution e in [0, 1], friction
    mu_f >= 0, the g0 form ("lebowitz", the paper's; "mansoori"; "carnahan_starling") and the limit on
    alpha_s + alpha_b inside g0."""
    d_s: float
    d_b: float
    rho_s: float
    rho_b: float
    restitution: float
    friction: float
    rdf: str = "lebowitz"
    max_packing: float = 0.64

    def _c(self):
        if self.rdf not in _RDF:
            raise InvalidArgument(1, f"Mixture.rdf = {self.rdf!r}; allowed: {', '.join(_RDF)}")
        return _CMixture(self.d_s, self.d_b, self.rho_s, self.rho_b, self.restitution, self.friction,
                         _RDF[self.rdf], self.max_packing)


class Model:
    """A correction model omega(delta_star, ratio, alpha_s): built in, or loaded from a TOML model file."""

    def __init__(self, handle):
        self._h = handle

    def __del__(self):
        if getattr(self, "_h", None) and _lib is not None:  # _lib may be gone at interpreter exit
            _lib.ssdrag_model_free(self._h)
            self._h = None

    @property
    def form(self):
        """The form's name, e.g. "exp_blend_coupled"."""
        name = ctypes.c_char_p()
        _check(_lib.ssdrag_model_form(self._h, ctypes.byref(name)))
        return name.value.decode()

    @property
    def validity(self):
        """The validity box: {"delta_star": (lo, hi), "ratio": (lo, hi), "alpha_s": (lo, hi)}."""
        box = (ctypes.c_double * 6)()
        _check(_lib.ssdrag_model_validity(self._h, box))
        return {"delta_star": (box[0], box[1]), "ratio": (box[2], box[3]), "alpha_s": (box[4], box[5])}

    def set_strict(self, strict):
        """True: points outside the validity box raise OutOfValidity; False (the default): they are clamped."""
        _check(_lib.ssdrag_model_set_policy(self._h, 1 if strict else 0))

    @property
    def has_coverage(self):
        has = ctypes.c_int()
        _check(_lib.ssdrag_model_has_coverage(self._h, ctypes.byref(has)))
        return has.value != 0

    def coverage(self):
        """The coverage's nodes as lists: delta_star (ascending) and per node the alpha_s and r range of the
        fitted points ({} for a model without a coverage)."""
        n = ctypes.c_size_t()
        _check(_lib.ssdrag_model_coverage(self._h, 0, ctypes.byref(n), None, None, None, None, None))
        if n.value == 0:
            return {}
        arrays = [(ctypes.c_double * n.value)() for _ in range(5)]
        _check(_lib.ssdrag_model_coverage(self._h, n.value, ctypes.byref(n), *arrays))
        keys = ("delta_star", "alpha_s_min", "alpha_s_max", "ratio_min", "ratio_max")
        return {k: list(a) for k, a in zip(keys, arrays)}

    def omega(self, delta_star, ratio, alpha_s):
        """(omega, clamped): omega at the point, and whether the point was moved into the validity box."""
        w, c = ctypes.c_double(), ctypes.c_int()
        _check(_lib.ssdrag_omega_ex(self._h, delta_star, ratio, alpha_s, ctypes.byref(w), ctypes.byref(c)))
        return w.value, c.value != 0

    def covers(self, delta_star, ratio, alpha_s):
        """Whether omega at the point rests on the model's data (inside the box and its coverage)."""
        c = ctypes.c_int()
        _check(_lib.ssdrag_omega_covered(self._h, delta_star, ratio, alpha_s, ctypes.byref(c)))
        return c.value != 0


def _model_from(call, *args):
    h = _P()
    _check(call(*args, ctypes.byref(h)))
    return Model(h)


def default_model():
    """The built-in default model."""
    return _model_from(_lib.ssdrag_model_default)


def built_in_model(name):
    """A built-in model by name ("default", "dense"); UnknownName naming the valid ones for another."""
    return _model_from(_lib.ssdrag_model_builtin, os.fsencode(name))


def load_model(path):
    """A model from a TOML model file (ssdrag-calibrate's output)."""
    return _model_from(_lib.ssdrag_model_load, os.fsencode(path))


def g0(mix, alpha_s, alpha_b):
    """The radial distribution function at contact of the mixture's form."""
    out = ctypes.c_double()
    _check(_lib.ssdrag_g0(ctypes.byref(mix._c()), alpha_s, alpha_b, ctypes.byref(out)))
    return out.value


def syamlal(mix, alpha_s, alpha_b, slip):
    """Syamlal's K_sb [kg m^-3 s^-1] (the paper's eq. (10)) for one cell."""
    out = ctypes.c_double()
    _check(_lib.ssdrag_syamlal(ctypes.byref(mix._c()), alpha_s, alpha_b, slip, ctypes.byref(out)))
    return out.value


def corrected(model, mix, alpha_s, alpha_b, slip, delta):
    """(K_cg, clamped) for one cell of size delta [m]: K_cg = omega(delta / (d_s + d_b), d_b / d_s, alpha_s) K_sb."""
    out, c = ctypes.c_double(), ctypes.c_int()
    _check(_lib.ssdrag_corrected_ex(model._h, ctypes.byref(mix._c()), alpha_s, alpha_b, slip, delta,
                                    ctypes.byref(out), ctypes.byref(c)))
    return out.value, c.value != 0


@dataclass
class Cells:
    """The batched call's results, arrays of the cells' (broadcast) shape: K_cg, omega the factor applied
    (K_cg / K_sb: omega at the cell's point clamped into the validity box, 1 where K = 0), clamped (the point
    was moved into the box), and their count."""
    K: object
    omega: object
    clamped: object
    n_clamped: int


def _cell_arrays(alpha_s, alpha_b, slip, delta):
    import numpy as np  # only the batched calls need it
    arrays = np.broadcast_arrays(*(np.asarray(a, dtype=np.float64) for a in (alpha_s, alpha_b, slip, delta)))
    shape = arrays[0].shape
    flat = [np.ascontiguousarray(a).reshape(-1) for a in arrays]
    return np, shape, flat


def _ptr(a, kind=_PD):
    return a.ctypes.data_as(kind)


def syamlal_cells(mix, alpha_s, alpha_b, slip):
    """Syamlal's K_sb of many cells at once (ssdrag_syamlal_n); arrays or numbers, broadcast together."""
    np, shape, (a_s, a_b, u, _) = _cell_arrays(alpha_s, alpha_b, slip, 1.0)
    K = np.empty(a_s.size)
    _check(_lib.ssdrag_syamlal_n(ctypes.byref(mix._c()), a_s.size, _ptr(a_s), _ptr(a_b), _ptr(u), _ptr(K)))
    return K.reshape(shape)


def corrected_cells(model, mix, alpha_s, alpha_b, slip, delta):
    """K_cg of many cells at once (ssdrag_corrected_n_fields), with the per-cell omega and clamp flags. The
    inputs are arrays or numbers, broadcast together (a constant cell size may be one number)."""
    np, shape, (a_s, a_b, u, d) = _cell_arrays(alpha_s, alpha_b, slip, delta)
    n = a_s.size
    K, w, c = np.empty(n), np.empty(n), np.empty(n, dtype=np.intc)
    n_clamped = ctypes.c_size_t()
    _check(_lib.ssdrag_corrected_n_fields(model._h, ctypes.byref(mix._c()), n, _ptr(a_s), _ptr(a_b), _ptr(u),
                                          _ptr(d), _ptr(K), _ptr(w), _ptr(c, _PI), ctypes.byref(n_clamped)))
    return Cells(K.reshape(shape), w.reshape(shape), (c != 0).reshape(shape), n_clamped.value)


def covered_cells(model, mix, alpha_s, alpha_b, slip, delta):
    """Per cell, whether the omega corrected_cells uses there rests on the model's data (cells with K = 0 count
    as covered); a boolean array of the cells' (broadcast) shape."""
    np, shape, (a_s, a_b, u, d) = _cell_arrays(alpha_s, alpha_b, slip, delta)
    n = a_s.size
    c = np.empty(n, dtype=np.intc)
    n_uncovered = ctypes.c_size_t()
    _check(_lib.ssdrag_covered_n(model._h, ctypes.byref(mix._c()), n, _ptr(a_s), _ptr(a_b), _ptr(u), _ptr(d),
                                 _ptr(c, _PI), ctypes.byref(n_uncovered)))
    return (c != 0).reshape(shape)
