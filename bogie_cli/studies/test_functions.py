"""Analytic test functions for global sensitivity analysis, with their exact indices.

Canonical cases (ARCHITECTURE style rule 7, after SALib ``test_functions``) used by the tests, the
benchmark and the ``problem:`` form of a GSA study. Every function takes an input matrix of shape
``(runs, inputs)`` and returns one value per run, vectorised with numpy.

Sources (see ``/work/shared/reference/REFERENCES.md``, "Study methods"):

- Ishigami: f = sin x1 + a sin^2 x2 + b x3^4 sin x1, x_i ~ U(-pi, pi); REFERENCES 2.1.
- Sobol' G: g = prod (|4 x_i - 2| + a_i)/(1 + a_i), x_i ~ U(0, 1); REFERENCES 2.2.
- Sudret (2008) product: f = prod (1 + 3 x_i^2)/2, x_i ~ U(0, 1); REFERENCES "Multiplicative
  functions where M-DRM is exact".
- Product of lognormals: Y = prod X_i^p_i with ln X_i ~ N(m_i, s_i); ln Y is normal, so the mean,
  the variance and all Sobol' indices are closed form.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

#: Names accepted by the ``problem:`` key of a GSA study.
PROBLEM_NAMES = ("ishigami", "sobol_g", "sudret_product", "lognormal_product")


def ishigami(inputs: np.ndarray, a: float = 7.0, b: float = 0.1, shift: float = 0.0) -> np.ndarray:
    """Ishigami function, optionally shifted by a constant.

    Parameters
    ----------
    inputs : ndarray, shape (runs, 3)
        Input values x1, x2, x3, each on U(-pi, pi) [1].
    a : float
        Amplitude of the sin^2 x2 term [1].
    b : float
        Coefficient of the x3^4 sin x1 interaction [1].
    shift : float
        Constant added to the output; Sobol' indices do not depend on it, M-DRM does [1].

    Returns
    -------
    ndarray, shape (runs,)
        Function values [1].
    """
    x = np.atleast_2d(np.asarray(inputs, dtype=float))
    return np.sin(x[:, 0]) + a * np.sin(x[:, 1]) ** 2 + b * x[:, 2] ** 4 * np.sin(x[:, 0]) + shift


def ishigami_indices(a: float = 7.0, b: float = 0.1) -> dict[str, np.ndarray | float]:
    """Exact mean, variance, first-order and total indices of the Ishigami function.

    Closed form of REFERENCES 2.1: V1 = (1 + b pi^4/5)^2/2, V2 = a^2/8, V13 = 8 b^2 pi^8/225.

    Parameters
    ----------
    a : float
        Amplitude of the sin^2 x2 term [1].
    b : float
        Coefficient of the interaction term [1].

    Returns
    -------
    dict
        ``mean`` [1], ``variance`` [1], ``first_order`` (3,) [1], ``total_order`` (3,) [1].
    """
    pi = math.pi
    v1 = 0.5 * (1.0 + b * pi**4 / 5.0) ** 2
    v2 = a**2 / 8.0
    v13 = 8.0 * b**2 * pi**8 / 225.0
    variance = a**2 / 8.0 + b * pi**4 / 5.0 + b**2 * pi**8 / 18.0 + 0.5
    first = np.array([v1, v2, 0.0]) / variance
    total = np.array([v1 + v13, v2, v13]) / variance
    return {"mean": a / 2.0, "variance": variance, "first_order": first, "total_order": total}


def sobol_g(inputs: np.ndarray, a: Sequence[float]) -> np.ndarray:
    """Sobol' G function.

    Parameters
    ----------
    inputs : ndarray, shape (runs, len(a))
        Input values, each on U(0, 1) [1].
    a : sequence of float
        Importance coefficients a_i >= 0; small a_i means an important input [1].

    Returns
    -------
    ndarray, shape (runs,)
        Function values [1].
    """
    x = np.atleast_2d(np.asarray(inputs, dtype=float))
    coefficients = np.asarray(a, dtype=float)
    return np.prod((np.abs(4.0 * x - 2.0) + coefficients) / (1.0 + coefficients), axis=1)


def sobol_g_indices(a: Sequence[float]) -> dict[str, np.ndarray | float]:
    """Exact indices of the Sobol' G function (REFERENCES 2.2, the closed form SALib implements).

    Parameters
    ----------
    a : sequence of float
        Importance coefficients [1].

    Returns
    -------
    dict
        ``mean`` [1], ``variance`` [1], ``first_order`` [1], ``total_order`` [1].
    """
    coefficients = np.asarray(a, dtype=float)
    partial = 1.0 / (3.0 * (1.0 + coefficients) ** 2)
    variance = float(np.prod(1.0 + partial) - 1.0)
    first = partial / variance
    total = partial * np.prod(1.0 + partial) / (1.0 + partial) / variance
    return {"mean": 1.0, "variance": variance, "first_order": first, "total_order": total}


def sudret_product(inputs: np.ndarray) -> np.ndarray:
    """Sudret (2008) product function f = prod (1 + 3 x_i^2)/2.

    Parameters
    ----------
    inputs : ndarray, shape (runs, n)
        Input values, each on U(0, 1) [1].

    Returns
    -------
    ndarray, shape (runs,)
        Function values [1].
    """
    x = np.atleast_2d(np.asarray(inputs, dtype=float))
    return np.prod((1.0 + 3.0 * x**2) / 2.0, axis=1)


def sudret_product_indices(dimension: int) -> dict[str, np.ndarray | float]:
    """Exact indices of the Sudret product: each factor has mean 1 and variance 1/5.

    For n = 3: V = 0.728, S_i = 25/91, S_Ti = 36/91 (REFERENCES "Multiplicative functions").

    Parameters
    ----------
    dimension : int
        Number of inputs n [1].

    Returns
    -------
    dict
        ``mean`` [1], ``variance`` [1], ``first_order`` [1], ``total_order`` [1].
    """
    partial = 0.2  # E[((1+3x^2)/2)^2] - 1 = (1 + 2 + 9/5)/4 - 1 for x ~ U(0, 1)
    variance = (1.0 + partial) ** dimension - 1.0
    first = np.full(dimension, partial / variance)
    total = np.full(dimension, partial * (1.0 + partial) ** (dimension - 1) / variance)
    return {"mean": 1.0, "variance": variance, "first_order": first, "total_order": total}


def lognormal_product(inputs: np.ndarray, exponents: Sequence[float]) -> np.ndarray:
    """Product of powers Y = prod X_i^p_i (inputs lognormal in the reference case).

    Parameters
    ----------
    inputs : ndarray, shape (runs, len(exponents))
        Positive input values [1].
    exponents : sequence of float
        Powers p_i [1].

    Returns
    -------
    ndarray, shape (runs,)
        Function values [1].
    """
    x = np.atleast_2d(np.asarray(inputs, dtype=float))
    return np.prod(x ** np.asarray(exponents, dtype=float), axis=1)


def lognormal_product_indices(
    log_means: Sequence[float], log_stds: Sequence[float], exponents: Sequence[float]
) -> dict[str, np.ndarray | float]:
    """Exact moments and indices of Y = prod X_i^p_i with ln X_i ~ N(m_i, s_i).

    ln Y ~ N(sum p_i m_i, sum p_i^2 s_i^2). Each factor Z_i = X_i^p_i has
    E[Z_i^2]/E[Z_i]^2 = exp(p_i^2 s_i^2), so S_i = (r_i - 1)/(prod r - 1) exactly.

    Parameters
    ----------
    log_means : sequence of float
        Means m_i of ln X_i [1].
    log_stds : sequence of float
        Standard deviations s_i of ln X_i [1].
    exponents : sequence of float
        Powers p_i [1].

    Returns
    -------
    dict
        ``mean`` [1], ``variance`` [1], ``first_order`` [1], ``total_order`` [1].
    """
    m = np.asarray(log_means, dtype=float)
    s = np.asarray(log_stds, dtype=float)
    p = np.asarray(exponents, dtype=float)
    location = float(np.sum(p * m))
    scale2 = float(np.sum(p**2 * s**2))
    mean = math.exp(location + scale2 / 2.0)
    variance = math.expm1(scale2) * math.exp(2.0 * location + scale2)
    ratio = np.exp(p**2 * s**2)
    first = (ratio - 1.0) / math.expm1(scale2)
    total = (1.0 - 1.0 / ratio) / (1.0 - math.exp(-scale2))
    return {"mean": mean, "variance": variance, "first_order": first, "total_order": total}
