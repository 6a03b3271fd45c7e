"""Linear feedback designs of modes: the one source of every mode's gain.

A mode's controller is designed on a linear error model declared in the
spec. The only model so far is the double integrator on a list of axes:
``x = [e; e_dot]`` with ``e`` the reference minus the state on each axis,

    A = [[0, I], [0, 0]],   B = [[0], [I]],

and ``K`` from pole placement (``control.place``) or LQR (``control.lqr``).
The runtime's controllers read ``K`` from here and the verifier reads the
closed loop ``A - B K`` from here, so the two can never disagree.

python-control is imported on first use of a gain, not at import.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from automata.errors import SpecError

__all__ = ["Design", "MODELS", "METHODS", "SOLVER"]

MODELS = ("double_integrator",)
METHODS = ("place", "lqr")
#: python-control's backend for ``lyap`` and ``lqr``: SciPy, so a design does not depend on slycot
#: being installed (``control.place`` always uses SciPy's ``place_poles``).
SOLVER = "scipy"


@dataclass(frozen=True)
class Design:
    """The linear design of one mode's controller.

    Parameters
    ----------
    axes : tuple of str
        Names of the error axes (``("x", "y", "theta")``).
    method : {"place", "lqr"}
        How ``K`` is computed.
    poles : tuple of complex, optional
        Closed-loop poles for ``place``; one per state (``2 * len(axes)``).
    q, r : tuple of float, optional
        Diagonals of the LQR weights (``2 * len(axes)`` and ``len(axes)``).
    model : str
        The error model; ``"double_integrator"``.
    where : str
        Where the design stands in its spec, for error messages.

    Examples
    --------
    >>> d = Design(axes=("x",), method="place", poles=(-1.0, -2.0))
    >>> d.gain.round(6).tolist()
    [[2.0, 3.0]]
    """

    axes: tuple[str, ...]
    method: str
    poles: tuple[complex, ...] | None = None
    q: tuple[float, ...] | None = None
    r: tuple[float, ...] | None = None
    model: str = "double_integrator"
    where: str = "design"

    @property
    def n_states(self) -> int:
        """Dimension of the error state."""
        return 2 * len(self.axes)

    @property
    def n_inputs(self) -> int:
        """Dimension of the (linearized) input."""
        return len(self.axes)

    @property
    def state_names(self) -> tuple[str, ...]:
        """``("e_x", ..., "de_x", ...)``: position errors, then rate errors."""
        return tuple(f"e_{a}" for a in self.axes) + tuple(f"de_{a}" for a in self.axes)

    @cached_property
    def matrices(self) -> tuple[np.ndarray, np.ndarray]:
        """The open-loop error model ``(A, B)``."""
        if self.model not in MODELS:
            raise SpecError(f"unknown error model {self.model!r}; expected one of {list(MODELS)}",
                            where=f"{self.where}.model")
        m = self.n_inputs
        a = np.zeros((2 * m, 2 * m))
        a[:m, m:] = np.eye(m)
        b = np.zeros((2 * m, m))
        b[m:, :] = np.eye(m)
        return a, b

    @cached_property
    def gain(self) -> np.ndarray:
        """The state-feedback gain ``K`` (``n_inputs x n_states``); ``u = -K x`` in error form.

        Raises
        ------
        SpecError
            If the design data do not fit the model or give no stable loop.
        """
        a, b = self.matrices
        if self.method == "place":
            k = self._place(a, b)
        elif self.method == "lqr":
            k = self._lqr(a, b)
        else:
            raise SpecError(f"unknown design method {self.method!r}; expected one of {list(METHODS)}",
                            where=f"{self.where}.method")
        eig = np.linalg.eigvals(a - b @ k)
        if not np.all(np.isfinite(eig)) or np.max(eig.real) >= 0.0:
            raise SpecError(f"closed loop A - B K is not Hurwitz: found eigenvalues {np.round(eig, 6).tolist()}, "
                            "expected negative real parts",
                            where=self.where)
        return k

    @property
    def closed_loop(self) -> np.ndarray:
        """``A - B K``."""
        a, b = self.matrices
        return a - b @ self.gain

    @cached_property
    def lyapunov(self) -> np.ndarray:
        """``P`` with ``P (A - B K) + (A - B K)^T P = -I`` (``control.lyap`` on the transpose)."""
        import control

        acl = self.closed_loop
        return np.asarray(control.lyap(acl.T, np.eye(self.n_states), method=SOLVER), dtype=float)

    def adopt(self, gain: np.ndarray, lyapunov: np.ndarray) -> None:
        """Take ``K`` and ``P`` computed earlier (a checked cache entry) instead of computing them.

        The caller vouches that they are this design's solution (the verifier's
        certificate cache re-checks poles, residual and ``P > 0`` first); values
        already computed are kept. Spares python-control's import.
        """
        shape = (self.n_inputs, self.n_states)
        if np.shape(gain) != shape or np.shape(lyapunov) != (self.n_states, self.n_states):
            raise ValueError(f"expected K {shape} and P {(self.n_states,) * 2}, "
                             f"found {np.shape(gain)} and {np.shape(lyapunov)}")
        self.__dict__.setdefault("gain", np.asarray(gain, dtype=float))
        self.__dict__.setdefault("lyapunov", np.asarray(lyapunov, dtype=float))

    def _place(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        where = f"{self.where}.poles"
        if self.poles is None:
            raise SpecError("method 'place': found no 'poles'; expected a list of closed-loop poles", where=self.where)
        poles = np.asarray(self.poles, dtype=complex)
        if poles.shape != (self.n_states,):
            raise SpecError(f"expected {self.n_states} poles (2 per axis of {list(self.axes)}), "
                            f"found {poles.size}", where=where)
        if not np.all(np.isfinite(poles)):
            raise SpecError(f"found non-finite poles {poles.tolist()}; expected finite numbers", where=where)
        if np.max(poles.real) >= 0.0:
            raise SpecError(f"found poles {poles.tolist()}; expected every pole with a negative real part",
                            where=where)
        worst, count = Counter(np.round(poles, 9).tolist()).most_common(1)[0]
        if count > self.n_inputs:
            raise SpecError(f"found pole {worst} repeated {count} times; expected at most rank(B) = "
                            f"{self.n_inputs} repetitions", where=where)
        conj = np.sort_complex(np.conj(poles))
        if not np.allclose(np.sort_complex(poles), conj):
            raise SpecError(f"found complex poles {poles.tolist()} without their conjugates; expected conjugate "
                            "pairs", where=where)
        import control

        try:
            k = np.asarray(control.place(a, b, poles), dtype=float)
        except (ValueError, np.linalg.LinAlgError) as exc:
            raise SpecError(f"pole placement failed: found {exc}; expected poles that A, B can place",
                            where=where) from None
        return k

    def _lqr(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        if self.q is None or self.r is None:
            raise SpecError("method 'lqr': found no 'q' or no 'r'; expected both weight diagonals", where=self.where)
        q = np.asarray(self.q, dtype=float)
        r = np.asarray(self.r, dtype=float)
        if q.shape != (self.n_states,):
            raise SpecError(f"expected {self.n_states} entries in q, found {q.size}", where=f"{self.where}.q")
        if r.shape != (self.n_inputs,):
            raise SpecError(f"expected {self.n_inputs} entries in r, found {r.size}", where=f"{self.where}.r")
        if not (np.all(np.isfinite(q)) and np.all(q >= 0.0)):
            raise SpecError(f"found q = {q.tolist()}; expected finite, non-negative weights", where=f"{self.where}.q")
        if not (np.all(np.isfinite(r)) and np.all(r > 0.0)):
            raise SpecError(f"found r = {r.tolist()}; expected finite, positive weights", where=f"{self.where}.r")
        import control

        try:
            k, _, _ = control.lqr(a, b, np.diag(q), np.diag(r), method=SOLVER)
        except (ValueError, np.linalg.LinAlgError) as exc:
            raise SpecError(f"LQR design failed: found {exc}; expected a stabilizable A, B and weights",
                            where=self.where) from None
        return np.asarray(k, dtype=float)
