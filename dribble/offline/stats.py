"""The statistics every results table uses: 95 % confidence intervals and the significance of a difference.

- `mean_ci(xs)`: mean with the t-interval mean ± t_{0.975, n−1} · s / √n (n ≥ 2; n = 1 gives an interval of
  (nan, nan), since a single sample says nothing about its spread).
- `proportion_ci(k, n)`: a success rate with the Wilson score interval (well-behaved at 0 % and 100 %).
- `welch(a, b)`: Welch's unequal-variance t-test of mean(a) − mean(b) (scipy.stats.ttest_ind, equal_var=False)
  with the Welch–Satterthwaite confidence interval of the difference. Two samples without any spread are
  decided without a t statistic: p = 1 when their means are equal, p = 0 when they differ (the difference is
  then exact, not a sampling accident).
- `fisher(k1, n1, k2, n2)`: Fisher's exact test of two success rates.
- `bootstrap_ratio(a, b)`: mean(a)/mean(b) with a seeded percentile-bootstrap interval (claims stated as
  ratios or percentages: "75 % slower", "half the faults").
- `prediction_interval(mean, sd, n, m)`: where the mean of m new samples is expected (95 %) when the published
  mean of n samples had standard deviation sd: mean ± t_{0.975, n−1} · sd · √(1/m + 1/n). The results slice
  check compares a small re-run with this interval.

Markdown formatting (`fmt_ci`, `fmt_p`) lives here too, so every report prints the same way.
scipy is imported lazily (offline tool).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

CONFIDENCE = 0.95


@dataclass(frozen=True)
class MeanCI:
    mean: float
    lo: float
    hi: float
    n: int
    sd: float

    def as_dict(self) -> dict:
        return {"mean": _finite(self.mean), "ci95": [_finite(self.lo), _finite(self.hi)], "n": self.n,
                "sd": _finite(self.sd)}


@dataclass(frozen=True)
class Difference:
    """mean(a) − mean(b) with its 95 % interval and the test's p-value."""

    diff: float
    lo: float
    hi: float
    p: float
    test: str

    @property
    def significant(self) -> bool:
        return self.p < 1.0 - CONFIDENCE

    def as_dict(self) -> dict:
        return {"diff": _finite(self.diff), "ci95": [_finite(self.lo), _finite(self.hi)], "p": _finite(self.p),
                "test": self.test, "significant": self.significant}


def _finite(v: float):
    return v if isinstance(v, (int, float)) and math.isfinite(v) else None


def t_quantile(df: float, confidence: float = CONFIDENCE) -> float:
    """Two-sided t quantile (nan for df < 1)."""
    if not df >= 1.0:
        return float("nan")
    from scipy.stats import t
    return float(t.ppf(0.5 + confidence / 2.0, df))


def _clean(xs: Sequence[float]) -> list[float]:
    out = [float(x) for x in xs]
    bad = [x for x in out if not math.isfinite(x)]
    if bad:
        raise ValueError(f"statistics of non-finite values {bad[:3]}")
    return out


def mean_ci(xs: Sequence[float]) -> MeanCI:
    x = _clean(xs)
    n = len(x)
    if n == 0:
        return MeanCI(float("nan"), float("nan"), float("nan"), 0, float("nan"))
    m = math.fsum(x) / n
    if n == 1:
        return MeanCI(m, float("nan"), float("nan"), 1, float("nan"))
    sd = math.sqrt(math.fsum((v - m) ** 2 for v in x) / (n - 1))
    half = t_quantile(n - 1) * sd / math.sqrt(n)
    return MeanCI(m, m - half, m + half, n, sd)


def proportion_ci(k: int, n: int) -> MeanCI:
    """Success rate k/n with the Wilson score interval (sd: the binomial standard error)."""
    if n <= 0:
        return MeanCI(float("nan"), float("nan"), float("nan"), 0, float("nan"))
    if not 0 <= k <= n:
        raise ValueError(f"proportion {k}/{n}: need 0 <= k <= n")
    from scipy.stats import norm
    z = float(norm.ppf(0.5 + CONFIDENCE / 2.0))
    p = k / n
    den = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / den
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    return MeanCI(p, max(0.0, centre - half), min(1.0, centre + half), n, math.sqrt(p * (1 - p) / n))


def welch(a: Sequence[float], b: Sequence[float]) -> Difference:
    """Welch's t-test of mean(a) − mean(b) and the Welch–Satterthwaite 95 % interval of the difference."""
    xa, xb = _clean(a), _clean(b)
    na, nb = len(xa), len(xb)
    if na < 2 or nb < 2:
        ma = math.fsum(xa) / na if na else float("nan")
        mb = math.fsum(xb) / nb if nb else float("nan")
        return Difference(ma - mb, float("nan"), float("nan"), float("nan"), "Welch t (too few samples)")
    ca, cb = mean_ci(xa), mean_ci(xb)
    d = ca.mean - cb.mean
    va, vb = ca.sd ** 2 / na, cb.sd ** 2 / nb
    if va + vb == 0.0:
        return Difference(d, d, d, 1.0 if d == 0.0 else 0.0, "exact (no spread in either sample)")
    from scipy.stats import ttest_ind
    res = ttest_ind(xa, xb, equal_var=False)
    df = (va + vb) ** 2 / (va ** 2 / (na - 1) + vb ** 2 / (nb - 1))
    half = t_quantile(df) * math.sqrt(va + vb)
    return Difference(d, d - half, d + half, float(res.pvalue), "Welch t")


def fisher(k1: int, n1: int, k2: int, n2: int) -> Difference:
    """Fisher's exact test of the success rates k1/n1 and k2/n2 (interval: Newcombe's hybrid of the Wilson
    intervals)."""
    if n1 <= 0 or n2 <= 0:
        return Difference(float("nan"), float("nan"), float("nan"), float("nan"), "Fisher exact (no runs)")
    from scipy.stats import fisher_exact
    p1, p2 = proportion_ci(k1, n1), proportion_ci(k2, n2)
    d = p1.mean - p2.mean
    lo = d - math.sqrt((p1.mean - p1.lo) ** 2 + (p2.hi - p2.mean) ** 2)
    hi = d + math.sqrt((p1.hi - p1.mean) ** 2 + (p2.mean - p2.lo) ** 2)
    _, p = fisher_exact([[k1, n1 - k1], [k2, n2 - k2]])
    return Difference(d, lo, hi, float(p), "Fisher exact")


def prediction_interval(mean: float, sd: float, n: int, m: int) -> tuple[float, float]:
    """95 % interval for the mean of m new samples given a published mean and sd of n samples."""
    if n < 2 or m < 1 or not math.isfinite(sd):
        return float("nan"), float("nan")
    half = t_quantile(n - 1) * sd * math.sqrt(1.0 / m + 1.0 / n)
    return mean - half, mean + half


def bootstrap_ratio(a: Sequence[float], b: Sequence[float], resamples: int = 10000, seed: int = 0) -> MeanCI:
    """mean(a) / mean(b) with a 95 % percentile bootstrap interval (a and b resampled independently, seeded);
    `sd` is the bootstrap standard error."""
    import numpy as np
    xa, xb = np.asarray(_clean(a)), np.asarray(_clean(b))
    if len(xa) == 0 or len(xb) == 0 or xb.mean() == 0.0:
        return MeanCI(float("nan"), float("nan"), float("nan"), 0, float("nan"))
    rng = np.random.default_rng(seed)
    ra = xa[rng.integers(0, len(xa), size=(resamples, len(xa)))].mean(axis=1)
    rb = xb[rng.integers(0, len(xb), size=(resamples, len(xb)))].mean(axis=1)
    ok = rb != 0.0
    ratios = ra[ok] / rb[ok]
    lo, hi = np.percentile(ratios, [100 * (1 - CONFIDENCE) / 2, 100 * (1 + CONFIDENCE) / 2])
    return MeanCI(float(xa.mean() / xb.mean()), float(lo), float(hi), min(len(xa), len(xb)), float(ratios.std()))


def best(candidates: dict[str, Sequence[float]], lower_is_better: bool = True) -> str:
    """The name whose sample mean is best (ties: the first given)."""
    if not candidates:
        raise ValueError("best of no candidates")
    sign = 1.0 if lower_is_better else -1.0

    def score(k: str) -> float:
        m = mean_ci(candidates[k]).mean
        return sign * m if math.isfinite(m) else math.inf
    return min(candidates, key=score)


# -- formatting ----------------------------------------------------------------------------------------------------

def fmt_ci(c: MeanCI, digits: int = 1, scale: float = 1.0) -> str:
    """'31.8 [31.6, 32.0]' (interval omitted when undefined)."""
    if c.n == 0 or not math.isfinite(c.mean):
        return "–"
    m = f"{c.mean * scale:.{digits}f}"
    if not (math.isfinite(c.lo) and math.isfinite(c.hi)):
        return m
    return f"{m} [{c.lo * scale:.{digits}f}, {c.hi * scale:.{digits}f}]"


def fmt_diff(d: Difference, digits: int = 1, scale: float = 1.0) -> str:
    if not math.isfinite(d.diff):
        return "–"
    s = f"{d.diff * scale:+.{digits}f}"
    if math.isfinite(d.lo) and math.isfinite(d.hi):
        s += f" [{d.lo * scale:+.{digits}f}, {d.hi * scale:+.{digits}f}]"
    return s


def fmt_p(p: float) -> str:
    if not math.isfinite(p):
        return "–"
    return "< 0.001" if p < 0.001 else f"{p:.3f}"


SIGNIFICANCE_NOTE = ("95 % confidence intervals in brackets: t-interval of the mean (Wilson for success rates). "
                     "Difference: learned/tuned minus the best baseline, Welch's unequal-variance t-test "
                     "(Fisher's exact test for success rates); p < 0.05 counts as significant "
                     "(dribble/offline/stats.py).")
