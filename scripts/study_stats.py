#!/usr/bin/python3
"""study_stats.py: the small statistics of the accuracy studies (weighted line fit, mean and standard error, median)."""
import math


def linfit(x, y, w=None):
    """Weighted least squares y = a + b x: a, b, their standard errors (from the weights if given, else from
    the residuals)."""
    import numpy as np
    x, y = np.asarray(x, float), np.asarray(y, float)
    W = np.ones_like(x) if w is None else np.asarray(w, float)
    A = np.vstack([np.ones_like(x), x]).T
    cov = np.linalg.inv(A.T @ (A * W[:, None]))
    a, b = cov @ (A.T @ (W * y))
    if w is None:
        r = y - a - b * x
        cov = cov * (r @ r) / max(1, len(x) - 2)
    return a, b, math.sqrt(cov[0, 0]), math.sqrt(cov[1, 1])


def mean_se(v):
    v = [x for x in v if x is not None and math.isfinite(x)]
    if not v:
        return float("nan"), float("nan"), 0
    m = sum(v) / len(v)
    if len(v) < 2:
        return m, float("nan"), 1
    sd = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1))
    return m, sd / math.sqrt(len(v)), len(v)


def median(v):
    v = sorted(v)
    n = len(v)
    return float("nan") if n == 0 else (v[n // 2] if n % 2 else 0.5 * (v[n // 2 - 1] + v[n // 2]))
