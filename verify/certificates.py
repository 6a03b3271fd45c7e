"""Lyapunov certificates of the modes: ``P_j``, residual checks and decay bounds.

For mode ``j`` the closed loop ``A_j - B_j K_j`` comes from the mode's
:class:`automata.linear.Design` -- the same object the runtime's controllers
read their gain from -- and ``P_j`` solves

    P_j (A_j - B_j K_j) + (A_j - B_j K_j)^T P_j = -I

(``control.lyap`` called on the transpose, :attr:`Design.lyapunov`). Every
certificate is re-checked here with numpy: the relative residual of the
Lyapunov equation and ``P_j > 0``.

Two decay bounds of ``V(t) = x(t)^T P x(t)`` along ``x(t) = e^{(A - BK) t} x0``:

* *Lyapunov rate.* With the computed residual ``R = P Acl + Acl^T P + I``,
  ``dV/dt = -|x|^2 + x^T R x <= -(1 - |R|) |x|^2 <= -r V`` with
  ``r = (1 - |R|_2) / lambda_max(P)``, hence ``V(t) <= V(0) e^{-r t}``.
* *Modal.* With ``Acl = S D S^{-1} + E`` (``E`` the rounding of the
  eigendecomposition), ``y = S^{-1} x`` obeys ``y' = (D + S^{-1} E S) y``, so
  ``|y(t)| <= |y(0)| e^{mu t}`` with ``mu = max Re lambda + |S^{-1} E S|``
  and ``V(t)^(1/2) <= |P^(1/2) S| |S^{-1} x0| e^{mu t}``. (The seed's printed
  bound drops the ``t`` in the exponent and adds a spurious ``dim(x)`` factor;
  this is the corrected one.) A defective or nearly defective loop gives an
  ill-conditioned ``S``: the modal bound is then dropped, never trusted.

Both hold for every ``t >= 0``; :meth:`Certificate.bound` keeps the tighter.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from math import log

import numpy as np

from automata.linear import SOLVER
from verify.errors import VerificationError

__all__ = ["Certificate", "certify"]

RESIDUAL_TOLERANCE = 1e-9
_SAFETY = 1.0 + 1e-9          # inflation of computed bounds against rounding
_MAX_CONDITION = 1e10         # eigenvector matrices worse than this are not used


def relative_residual(acl: np.ndarray, p: np.ndarray) -> float:
    """``|P A + A^T P + I|_F / (|I|_F + 2 |A|_F |P|_F)``."""
    n = acl.shape[0]
    res = p @ acl + acl.T @ p + np.eye(n)
    scale = np.sqrt(n) + 2.0 * np.linalg.norm(acl) * np.linalg.norm(p)
    return float(np.linalg.norm(res) / scale)


@dataclass(frozen=True, eq=False)
class Certificate:
    """A checked Lyapunov certificate of one mode's closed loop.

    Parameters
    ----------
    mode : str
        Mode name.
    state_names : tuple of str
        Error coordinates (``e_x, ..., de_x, ...``).
    closed_loop, input_matrix, gain, lyapunov : ndarray
        ``A - B K``, ``B``, ``K`` and ``P``.
    residual : float
        Relative residual of the Lyapunov equation.
    rate : float
        ``r`` of the bound ``V(t) <= V(0) e^{-r t}``.
    modal_factor, modal_rate : float or None
        ``|P^(1/2) S|`` and ``mu`` of the modal bound (None when dropped).
    modal_inverse : ndarray or None
        ``S^{-1}``.
    modal_gain : float or None
        ``|P^(1/2) S| |S^{-1} P^(-1/2)|``: the modal bound as a multiple of ``V(0)``.
    """

    mode: str
    state_names: tuple[str, ...]
    closed_loop: np.ndarray = field(repr=False)
    input_matrix: np.ndarray = field(repr=False)
    gain: np.ndarray = field(repr=False)
    lyapunov: np.ndarray = field(repr=False)
    residual: float
    rate: float
    modal_factor: float | None = None
    modal_rate: float | None = None
    modal_inverse: np.ndarray | None = field(default=None, repr=False)
    modal_gain: float | None = None

    @property
    def p_range(self) -> tuple[float, float]:
        """``(lambda_min(P), lambda_max(P))``."""
        lam = np.linalg.eigvalsh(self.lyapunov)
        return float(lam[0]), float(lam[-1])

    def value(self, x: np.ndarray) -> float:
        """``V(x) = x^T P x``."""
        x = np.asarray(x, dtype=float)
        return float(x @ self.lyapunov @ x)

    def bound(self, t: float | np.ndarray, x0: np.ndarray) -> np.ndarray | float:
        """Upper bound of ``V(x(t))`` from ``x(0) = x0``: the tighter of the two bounds."""
        t = np.asarray(t, dtype=float)
        lyap = self.value(x0) * np.exp(-self.rate * t)
        factor, rate, inverse = self.modal_factor, self.modal_rate, self.modal_inverse
        if factor is None or rate is None or inverse is None:
            return lyap * _SAFETY
        y0 = float(np.linalg.norm(inverse @ np.asarray(x0, dtype=float)))
        modal = (factor * y0) ** 2 * np.exp(2.0 * rate * t)
        return np.minimum(lyap, modal) * _SAFETY

    def envelope(self, t: float | np.ndarray) -> np.ndarray | float:
        """``sup V(t) / V(0)`` over initial states, as bounded by the two bounds."""
        t = np.asarray(t, dtype=float)
        lyap = np.exp(-self.rate * t)
        gain, rate = self.modal_gain, self.modal_rate
        if gain is None or rate is None:
            return lyap * _SAFETY
        return np.minimum(lyap, gain ** 2 * np.exp(2.0 * rate * t)) * _SAFETY

    def lyapunov_time(self, ratio: float) -> float:
        """Time after which ``V(0) e^{-r t} <= ratio V(0)`` (``0 < ratio <= 1``)."""
        return max(0.0, -log(ratio / _SAFETY) / self.rate) if ratio < 1.0 else 0.0

    def settle_time(self, ratio: float) -> float:
        """Smallest ``t`` at which :meth:`envelope` is at most ``ratio``."""
        if ratio >= 1.0 / _SAFETY:
            return 0.0
        best = self.lyapunov_time(ratio)
        gain, rate = self.modal_gain, self.modal_rate
        if gain is not None and rate is not None:
            modal = (log(gain ** 2 * _SAFETY) - log(ratio)) / (-2.0 * rate)
            best = min(best, max(0.0, modal))
        return best

    def chord_time(self, ratio: float) -> float:
        """Smallest ``tau`` such that the chord from ``(0, 1)`` to ``(tau, ratio)`` lies above
        :meth:`envelope` on ``[0, tau]``.

        Both bounds are convex in ``t`` (exponentials), but their minimum is not: it has
        one kink where they cross (at most one crossing, since their logarithms are
        lines). On each side of the kink the difference between the chord and the
        active bound is concave (a line minus a convex function), so its minimum over
        the piece is at an end: the chord dominates iff it dominates at both ends of
        each piece, i.e. at the kink. Dominance grows with ``tau``; bisect between the
        settle time and the Lyapunov-rate chord (which always dominates, by convexity).
        """
        if ratio >= 1.0 / _SAFETY:
            return 0.0
        low, high = self.settle_time(ratio), self.lyapunov_time(ratio)
        gain, rate = self.modal_gain, self.modal_rate
        if gain is None or rate is None or high - low <= 1e-12:
            return high
        slope = -2.0 * rate - self.rate
        if slope <= 0.0:
            return high
        kink = log(gain ** 2) / slope

        def dominates(tau: float) -> bool:
            if kink >= tau:
                return True
            chord = 1.0 - (1.0 - ratio) * kink / tau
            return chord >= float(self.envelope(kink))

        if dominates(low):
            return low
        for _ in range(60):
            mid = 0.5 * (low + high)
            low, high = (low, mid) if dominates(mid) else (mid, high)
        return high

    def state_space(self):
        """The closed loop as a python-control ``StateSpace`` (input: reference acceleration,
        output: the error state)."""
        import control

        n = self.closed_loop.shape[0]
        return control.ss(self.closed_loop, self.input_matrix, np.eye(n),
                          np.zeros((n, self.input_matrix.shape[1])))


def _modal(acl: np.ndarray, p: np.ndarray) -> tuple[float, float, np.ndarray, float] | None:
    lam, s = np.linalg.eig(acl)
    pl, pu = np.linalg.eigh(p)
    p_half = pu @ np.diag(np.sqrt(pl)) @ pu.T
    p_half_inv = pu @ np.diag(1.0 / np.sqrt(pl)) @ pu.T
    s = s / np.linalg.norm(p_half @ s, axis=0)          # equilibrate columns in the P-norm
    if not np.all(np.isfinite(s)) or np.linalg.cond(s) > _MAX_CONDITION:
        return None
    s_inv = np.linalg.inv(s)
    defect = s_inv @ (acl - s @ np.diag(lam) @ s_inv) @ s
    mu = float(np.max(lam.real) + np.linalg.norm(defect, 2))
    if mu >= 0.0:
        return None
    factor = float(np.linalg.norm(p_half @ s, 2))
    gain = factor * float(np.linalg.norm(s_inv @ p_half_inv, 2))
    return factor, mu, s_inv, gain


def certify(acl: np.ndarray, b: np.ndarray, k: np.ndarray, p: np.ndarray | None = None, *,
            mode: str = "", state_names: tuple[str, ...] = (), where: str | None = None) -> Certificate:
    """Check (or compute) the Lyapunov certificate of a closed loop.

    Parameters
    ----------
    acl, b, k : ndarray
        ``A - B K``, ``B`` and ``K``.
    p : ndarray, optional
        A candidate ``P``; computed with ``control.lyap(acl.T, I)`` when omitted.
    mode, state_names, where : str
        Names and location used in the certificate and in error messages.

    Raises
    ------
    VerificationError
        If ``A - B K`` is not Hurwitz (no quadratic Lyapunov function exists), or ``P``
        fails the residual or positivity check.
    """
    acl = np.asarray(acl, dtype=float)
    n = acl.shape[0]
    label = f"mode {mode}: " if mode else ""
    eig = np.linalg.eigvals(acl)
    if not np.all(np.isfinite(eig)) or np.max(eig.real) >= 0.0:
        raise VerificationError(
            f"{label}closed loop A - B K is not Hurwitz: found eigenvalues {np.round(eig, 6).tolist()}, "
            "expected negative real parts (no Lyapunov function P > 0 with P (A - BK) + (A - BK)^T P = -I "
            "exists otherwise)", where=where)
    if p is None:
        import control

        p = np.asarray(control.lyap(acl.T, np.eye(n), method=SOLVER), dtype=float)
    p = np.asarray(p, dtype=float)
    if p.shape != (n, n) or not np.all(np.isfinite(p)):
        raise VerificationError(f"{label}expected a finite {n}x{n} P, found shape {p.shape}", where=where)
    p = 0.5 * (p + p.T)
    residual = relative_residual(acl, p)
    if residual > RESIDUAL_TOLERANCE:
        raise VerificationError(f"{label}found a Lyapunov residual {residual:.3g}; expected at most "
                                f"{RESIDUAL_TOLERANCE:g} (an ill-conditioned design)",
                                where=where)
    lam = np.linalg.eigvalsh(p)
    if lam[0] <= 0.0:
        raise VerificationError(f"{label}P is not positive definite: found the smallest eigenvalue {lam[0]:.3g}, "
                                "expected a positive one",
                                where=where)
    absolute = float(np.linalg.norm(p @ acl + acl.T @ p + np.eye(n), 2))
    rate = (1.0 - absolute) / float(lam[-1])
    modal = _modal(acl, p)
    factor, mu, s_inv, gain = modal if modal is not None else (None, None, None, None)
    names = tuple(state_names) or tuple(f"x{i}" for i in range(n))
    return Certificate(mode=mode, state_names=names, closed_loop=acl, input_matrix=np.asarray(b, float),
                       gain=np.asarray(k, float), lyapunov=p, residual=residual, rate=rate,
                       modal_factor=factor, modal_rate=mu, modal_inverse=s_inv, modal_gain=gain)
