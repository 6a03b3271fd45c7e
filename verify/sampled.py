"""Sampled-data certificates: the closed loop as the runtime executes it, held for one period.

The supervisor computes its input at ``t_k = k T`` and holds it for
``T = 1 / control_rate``. For the error model ``x' = A x + B u`` with
``u = -K x_k`` held over the period,

    x(t_k + tau) = M(tau) x_k,   M(tau) = e^{A tau} - (int_0^tau e^{A s} ds) B K,

and ``Phi = M(T)`` is the per-tick transition. Both come from the exponential of
the augmented matrix ``[[A, B], [0, 0]] tau`` (exact for any linear model).

For a mode with continuous-time certificate ``P`` (``V = x^T P x``, the value the
runtime reports) this module certifies the held loop:

* ``P_d`` solves ``Phi^T P_d Phi - P_d = -I`` (``scipy.linalg.solve_discrete_lyapunov``
  on ``Phi^T``, the same equation as ``control.dlyap(Phi.T, I)``); its residual and
  ``P_d > 0`` are re-checked;
* per tick, in ``P_d``: ``V_d(x_{k+1}) <= rho V_d(x_k)``,
  ``rho = lambda_max(P_d^{-1/2} Phi^T P_d Phi P_d^{-1/2}) < 1``; in ``P`` itself
  ``V(x_{k+1}) <= rho_p V(x_k)`` (``rho_p`` may exceed 1: ``P`` is a certificate of
  the continuous loop, not of the held one);
* ``V <= c_up V_d`` and ``V_d <= c_down V`` (generalized eigenvalues), so
  ``V(x_{k+n}) <= V(x_k) * envelope(n)`` with
  ``envelope(n) = min(rho_p^n, c_up c_down rho^n)`` -- sound for every ``n``;
* from a known state, tighter: with ``Phi = S D S^{-1}`` (when ``S`` is well conditioned),
  ``V(x_{k+n})^(1/2) <= sum_i |d_i|^n |P^{1/2} s_i| |(S^{-1} x_k)_i| + n e (r + e)^(n-1) V(x_k)^(1/2)``
  (the triangle inequality over the modes of ``Phi_0 = S D S^{-1}``; ``e`` is the rounding
  ``|Phi - Phi_0|`` in the ``P``-norm and ``r = rho_p^(1/2)``, from
  ``Phi^n - Phi_0^n = sum_j Phi_0^j (Phi - Phi_0) Phi^(n-1-j)``;
  :meth:`SampledCertificate.bound_from` keeps the smaller of the two);
* between ticks ``V(x(t_k + tau)) <= mu V(x_k)`` for ``tau`` in ``[0, T]``:
  ``mu = max_tau lambda_max(P^{-1/2} M(tau)^T P M(tau) P^{-1/2})``, evaluated on a grid of
  ``tau`` plus a Lipschitz margin (``|d/dtau M(tau)| <= e^{|A| T} |A - B K|``);
* under a disturbance ``x_{k+1} = Phi x_k + d_k``: ``x_n = Phi^n x_0 + z_n`` with
  ``z_n = sum_i Phi^(n-1-i) d_i``, and ``V_d(z_n)^(1/2) <= sigma_n = sum_i rho^((n-1-i)/2) |d_i|_{P_d}``
  (each ``Phi^m`` shrinks the ``P_d``-norm by ``rho^(m/2)``), so ``V(z_n) <= c_up sigma_n^2``:
  :meth:`SampledCertificate.disturbance_floor`, the floor the disturbance a run actually saw
  permits (at most ``c_up (max_i |d_i|_{P_d} / (1 - rho^(1/2)))^2``, the ultimate ball).

These bounds hold for the linear error model under the hold. The nonlinear loop
departs from it (the heading turns during a hold, the held feed-forward lags the
reference, actuators saturate); the concrete check (:mod:`verify.concrete`)
therefore runs the loop itself and carries every departure, measured on the run,
instead of assuming it away.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from verify.errors import VerificationError

__all__ = ["SampledCertificate", "certify_sampled", "held_transition"]

RESIDUAL_TOLERANCE = 1e-9
_SAFETY = 1.0 + 1e-9
_GRID = 64
_MAX_CONDITION = 1e8          # eigenvector matrices worse than this are not used
_TABLES = 512                 # ranges of n whose decay tables a certificate keeps ...
_TABLE_SIZE = 1024            # ... if at most this long
_CHUNK = 1 << 12              # rows of errors whose floors are computed at once ...
_SLICE = 2048                 # ... in products of this many rows


def held_transition(a: np.ndarray, b: np.ndarray, k: np.ndarray, tau: float) -> np.ndarray:
    """``M(tau) = e^{A tau} - (int_0^tau e^{A s} ds) B K``: the error ``tau`` after a tick.

    Exact in closed form when ``A^2 = 0`` (the double integrator: ``e^{A tau} = I + A tau``,
    the integral ``I tau + A tau^2 / 2``), else from the exponential of the augmented matrix.
    """
    n, m = b.shape
    if not np.any(a @ a):
        return np.eye(n) + a * tau - (np.eye(n) * tau + a * (0.5 * tau * tau)) @ b @ k
    from scipy.linalg import expm

    aug = np.zeros((n + m, n + m))
    aug[:n, :n], aug[:n, n:] = a, b
    e = expm(aug * tau)
    return e[:n, :n] - e[:n, n:] @ k


def _product(x: np.ndarray, m: np.ndarray) -> np.ndarray:
    """``x @ m`` for many rows ``x``, :data:`_SLICE` rows per product: each is small enough for the BLAS
    to compute on one thread (threads started for a long thin product cost more than they save on
    a shared machine); the rows come out as from one product."""
    out = np.empty((len(x), m.shape[1]))
    for start in range(0, len(x), _SLICE):
        np.matmul(x[start:start + _SLICE], m, out=out[start:start + _SLICE])
    return out


def _sym_half(p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    lam, u = np.linalg.eigh(p)
    return u @ np.diag(np.sqrt(lam)) @ u.T, u @ np.diag(1.0 / np.sqrt(lam)) @ u.T


def _factor(half: np.ndarray, inv_half: np.ndarray, m: np.ndarray) -> float:
    """``lambda_max(P^{-1/2} M^T P M P^{-1/2})`` = ``|P^{1/2} M P^{-1/2}|_2^2``."""
    return float(np.linalg.norm(half @ m @ inv_half, 2)) ** 2


@dataclass(frozen=True, eq=False)
class SampledCertificate:
    """The certificate of one mode's closed loop held at the control period.

    Parameters
    ----------
    mode : str
    period : float
        ``T`` (s).
    phi : ndarray
        ``Phi = M(T)``.
    lyapunov : ndarray
        ``P`` (continuous-time, the runtime's ``V``).
    discrete_lyapunov : ndarray
        ``P_d``.
    residual : float
        Relative residual of the discrete Lyapunov equation.
    rho, rho_p : float
        Per-tick factors in ``P_d`` and in ``P``.
    c_up, c_down : float
        ``V <= c_up V_d``, ``V_d <= c_down V``.
    mu : float
        Intersample factor in ``P``.
    modes : tuple or None
        ``(|d_i|, |P^{1/2} s_i|, S^{-1}, e)`` of the modal bound (None: ``Phi`` too close to
        defective, the bound is not used).
    """

    mode: str
    period: float
    phi: np.ndarray = field(repr=False)
    lyapunov: np.ndarray = field(repr=False)
    discrete_lyapunov: np.ndarray = field(repr=False)
    residual: float
    rho: float
    rho_p: float
    c_up: float
    c_down: float
    mu: float
    modes: tuple | None = field(default=None, repr=False)

    _tables: dict = field(default_factory=dict, init=False, repr=False)

    def bound_from(self, x: np.ndarray, n: np.ndarray) -> np.ndarray:
        """Upper bounds of ``V(x_{k+n})`` for the ticks ``n`` after a tick with error ``x``."""
        return self._bound(x, self._decay(np.asarray(n, dtype=float)))

    def bound_over(self, x: np.ndarray, first: int, count: int) -> np.ndarray:
        """:meth:`bound_from` for ``n = first, ..., first + count - 1``; the tables of a short
        range of ``n`` (the same for every ``x``) are kept for the next call with that range."""
        n = np.arange(first, first + count, dtype=float)
        if count > _TABLE_SIZE:
            return self._bound(x, self._decay(n))
        tables = self._tables.get((first, count))
        if tables is None:
            if len(self._tables) >= _TABLES:
                self._tables.clear()
            tables = self._tables[first, count] = self._decay(n)
        return self._bound(x, tables)

    def _decay(self, n: np.ndarray) -> tuple:
        """What the bound needs of ``n`` alone: the envelope, and the modal powers and drift."""
        if self.modes is None:
            return self.envelope(n), None, None
        size, _, _, eps = self.modes
        r = math.sqrt(self.rho_p) + eps
        return (self.envelope(n), np.exp(n[:, None] * np.log(size)[None, :]),
                n * eps * r ** np.maximum(n - 1.0, 0.0))

    def _bound(self, x: np.ndarray, tables: tuple) -> np.ndarray:
        envelope, powers, drift = tables
        x = np.asarray(x, dtype=float)
        value = float(x @ self.lyapunov @ x)
        out = value * envelope
        if powers is not None and self.modes is not None:    # the tables have powers only with modes
            _, norms, s_inv, _ = self.modes
            root = powers @ (norms * np.abs(s_inv @ x))
            root = root + drift * math.sqrt(value)
            out = np.minimum(out, root ** 2 * _SAFETY)
        return out

    def disturbance_floor(self, errors: np.ndarray) -> float:
        """``c_up sigma_n^2``: a bound of ``V`` of the part of the last error that the disturbance made.

        Parameters
        ----------
        errors : ndarray, shape (n + 1, dim)
            Consecutive errors ``x_0, ..., x_n`` of the held loop (one visit of the mode).

        Returns
        -------
        float
            With ``d_k = x_{k+1} - Phi x_k`` (what the loop met beyond its linear model) and
            ``sigma_n = sum_k rho^((n-1-k)/2) |d_k|_{P_d}``: ``V(x_n - Phi^n x_0) <= c_up sigma_n^2``,
            the value returned (0 for fewer than two errors).
        """
        x = np.asarray(errors, dtype=float)
        if len(x) < 2:
            return 0.0
        d = x[1:] - x[:-1] @ self.phi.T
        norms = np.sqrt(np.maximum(((d @ self.discrete_lyapunov) * d).sum(axis=1), 0.0))
        fade = math.sqrt(self.rho) ** np.arange(len(norms) - 1, -1, -1.0)
        return self.c_up * float(norms @ fade) ** 2 * _SAFETY

    def disturbance_floors(self, visits: list[np.ndarray]) -> np.ndarray:
        """:meth:`disturbance_floor` of each of ``visits`` (arrays of consecutive errors), in a few
        vectorized passes over all of them.

        The weights ``rho^((n-1-k)/2)`` are the same powers as there (exponents counted from each
        visit's last tick: nothing overflows, faded terms underflow to 0 alike) and the products the same
        row by row, except where that method multiplies a single row (a visit of two ticks), which the
        BLAS may round otherwise in the last bit of ``d`` (an absolute ``u |x|``, within the rounding
        both carry). Else only the order of the summation differs: each sum of the ``n`` nonnegative
        terms is within a relative ``(n + 1) u`` of the exact one (``u`` the unit roundoff), so a floor
        lies within about ``4 (n + 1) u`` of :meth:`disturbance_floor`'s and is at least
        ``1 - 2 (n + 1) u`` times the exact value: inside the ``_SAFETY`` margin both apply (``1e-9``)
        for visits under ``10^6`` ticks.
        """
        out = np.zeros(len(visits))
        chunk: list[int] = []
        rows = 0
        for i, x in enumerate(visits):       # chunks of at most _CHUNK rows (one longer visit alone)
            if chunk and rows + len(x) > _CHUNK:
                out[chunk] = self._floors([visits[j] for j in chunk])
                chunk, rows = [], 0
            chunk.append(i)
            rows += len(x)
        if chunk:
            out[chunk] = self._floors([visits[j] for j in chunk])
        return out

    def _floors(self, visits: list[np.ndarray]) -> np.ndarray:
        lengths = np.fromiter(map(len, visits), dtype=int, count=len(visits))
        x = np.concatenate([np.asarray(v, dtype=float) for v in visits])
        if len(x) < 2:
            return np.zeros(len(visits))
        d = x[1:] - _product(x[:-1], self.phi.T)          # row k: x_{k+1} - Phi x_k, within a visit or across two
        norms = np.sqrt(np.maximum(np.einsum("ij,ij->i", _product(d, self.discrete_lyapunov), d), 0.0))
        visit = np.repeat(np.arange(len(visits)), lengths)[:-1]
        last = np.cumsum(lengths)[visit] - 2              # each row's visit's last difference
        inside = np.flatnonzero(np.arange(len(d)) <= last)
        fade = math.sqrt(self.rho) ** (last[inside] - inside).astype(float)
        sigma = np.bincount(visit[inside], weights=norms[inside] * fade, minlength=len(visits))
        return self.c_up * sigma ** 2 * _SAFETY

    def envelope(self, n: int | np.ndarray) -> float | np.ndarray:
        """``sup V(x_{k+n}) / V(x_k)`` of the held linear loop (``n`` ticks), a sound bound."""
        n = np.asarray(n, dtype=float)
        modal = self.c_up * self.c_down * self.rho ** n
        direct = self.rho_p ** n if self.rho_p < 1.0 else np.inf
        return np.minimum(np.minimum(modal, direct), np.where(n == 0, 1.0, np.inf)) * _SAFETY

    def ticks_to(self, ratio: float) -> int:
        """Fewest ticks ``n`` with ``envelope(n) <= ratio`` (``0 < ratio``); 0 when ``ratio >= 1``."""
        if ratio * (1.0 - 1e-12) >= _SAFETY:
            return 0
        target = math.log(ratio / _SAFETY)
        counts = [math.ceil((target - math.log(self.c_up * self.c_down)) / math.log(self.rho))]
        if self.rho_p < 1.0:
            counts.append(math.ceil(target / math.log(self.rho_p)))
        n = max(1, min(counts))
        while n > 1 and float(self.envelope(n - 1)) <= ratio:   # rounding of the logarithms
            n -= 1
        while float(self.envelope(n)) > ratio:
            n += 1
        return n


def certify_sampled(a: np.ndarray, b: np.ndarray, k: np.ndarray, p: np.ndarray, period: float, *,
                    mode: str = "", where: str | None = None) -> SampledCertificate:
    """Certify the loop ``x' = A x - B K x_k`` held for ``period`` against ``V = x^T P x``.

    Parameters
    ----------
    a, b, k : ndarray
        The error model and the gain (``u = -K x``).
    p : ndarray
        The mode's continuous-time Lyapunov matrix.
    period : float
        The control period ``T`` (s).
    mode, where : str
        Names for the certificate and the error messages.

    Raises
    ------
    VerificationError
        The held loop is not stable at this period (``Phi`` not Schur: the control rate is
        too low for the gains), or ``P_d`` fails its residual or positivity check.
    """
    from scipy.linalg import solve_discrete_lyapunov

    label = f"mode {mode}: " if mode else ""
    a, b, k, p = (np.asarray(m, dtype=float) for m in (a, b, k, p))
    n = a.shape[0]
    phi = held_transition(a, b, k, period)
    radius = float(np.max(np.abs(np.linalg.eigvals(phi))))
    if not math.isfinite(radius) or radius >= 1.0:
        raise VerificationError(
            f"{label}the closed loop held for T = {period:.4g} s is unstable: found the spectral radius of Phi "
            f"{radius:.6g}, expected < 1: raise simulation.control_rate or lower the gains", where=where)
    pd = np.asarray(solve_discrete_lyapunov(phi.T, np.eye(n)), dtype=float)
    pd = 0.5 * (pd + pd.T)
    res = phi.T @ pd @ phi - pd + np.eye(n)
    residual = float(np.linalg.norm(res) / (math.sqrt(n) + np.linalg.norm(phi) ** 2 * np.linalg.norm(pd)))
    if not residual <= RESIDUAL_TOLERANCE:
        raise VerificationError(f"{label}found a discrete Lyapunov residual {residual:.3g}; expected at most "
                                f"{RESIDUAL_TOLERANCE:g}", where=where)
    if np.linalg.eigvalsh(pd)[0] <= 0.0:
        raise VerificationError(f"{label}found P_d not positive definite; expected a positive definite solution",
                                where=where)
    pd_half, pd_inv = _sym_half(pd)
    p_half, p_inv = _sym_half(p)
    rho = _factor(pd_half, pd_inv, phi)
    rho_p = _factor(p_half, p_inv, phi)
    c_up = float(np.linalg.eigvalsh(pd_inv @ p @ pd_inv)[-1])
    c_down = float(np.linalg.eigvalsh(p_inv @ pd @ p_inv)[-1])
    taus = np.linspace(0.0, period, _GRID + 1)
    grid = max(_factor(p_half, p_inv, held_transition(a, b, k, float(tau))) for tau in taus)
    acl = a - b @ k
    lipschitz = (float(np.linalg.norm(p_half, 2) * np.linalg.norm(p_inv, 2)) * math.exp(np.linalg.norm(a, 2) * period)
                 * float(np.linalg.norm(acl, 2)))
    mu = (math.sqrt(grid) + lipschitz * period / (2.0 * _GRID)) ** 2
    return SampledCertificate(mode=mode, period=period, phi=phi, lyapunov=p, discrete_lyapunov=pd,
                              residual=residual, rho=rho * _SAFETY, rho_p=rho_p * _SAFETY, c_up=c_up * _SAFETY,
                              c_down=c_down * _SAFETY, mu=mu * _SAFETY, modes=_modes(phi, p_half, p_inv))


def _modes(phi: np.ndarray, p_half: np.ndarray, p_inv: np.ndarray) -> tuple | None:
    """``(|d_i|, |P^{1/2} s_i|, S^{-1}, e)`` of ``Phi_0 = S D S^{-1}``, ``e = |Phi - Phi_0|`` in the P-norm."""
    d, s = np.linalg.eig(phi)
    if not np.all(np.isfinite(s)) or np.linalg.cond(s) > _MAX_CONDITION or np.max(np.abs(d)) >= 1.0:
        return None
    s_inv = np.linalg.inv(s)
    rounding = phi - s @ np.diag(d) @ s_inv
    eps = float(np.linalg.norm(p_half @ rounding @ p_inv, 2)) * _SAFETY + 1e-15
    return np.abs(d), np.linalg.norm(p_half @ s, axis=0), s_inv, eps
