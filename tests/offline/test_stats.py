"""dribble/offline/stats.py: the intervals and tests every results table uses, against hand values and scipy."""

import math

import pytest
from scipy import stats as sps

from dribble.offline.stats import fisher, fmt_ci, mean_ci, prediction_interval, proportion_ci, welch


def test_mean_ci_is_the_t_interval():
    xs = [1.0, 2.0, 3.0, 4.0]
    c = mean_ci(xs)
    half = sps.t.ppf(0.975, 3) * sps.tstd(xs) / 2.0
    assert c.mean == 2.5 and c.n == 4 and c.sd == pytest.approx(sps.tstd(xs))
    assert (c.lo, c.hi) == pytest.approx((2.5 - half, 2.5 + half))
    one = mean_ci([7.0])
    assert one.mean == 7.0 and math.isnan(one.lo) and fmt_ci(one) == "7.0"
    assert mean_ci([]).n == 0 and fmt_ci(mean_ci([])) == "–"
    with pytest.raises(ValueError, match="non-finite"):
        mean_ci([1.0, float("nan")])


def test_welch_matches_scipy_and_decides_samples_without_spread():
    a, b = [10.0, 11.0, 12.5, 9.5], [13.0, 14.5, 12.0, 15.0, 13.5]
    d = welch(a, b)
    assert d.p == pytest.approx(sps.ttest_ind(a, b, equal_var=False).pvalue)
    assert d.diff == pytest.approx(sum(a) / 4 - sum(b) / 5) and d.lo < d.diff < d.hi and d.significant
    same = welch([5.0, 5.0], [5.0, 5.0])
    assert same.p == 1.0 and not same.significant
    apart = welch([5.0, 5.0, 5.0], [6.0, 6.0])
    assert apart.p == 0.0 and apart.diff == -1.0 and apart.lo == apart.hi == -1.0
    assert math.isnan(welch([1.0], [2.0, 3.0]).p)


def test_proportions():
    c = proportion_ci(50, 50)
    assert c.mean == 1.0 and c.hi == 1.0 and 0.92 < c.lo < 0.94     # Wilson: not the degenerate [1, 1]
    assert proportion_ci(0, 10).lo == 0.0 and proportion_ci(0, 10).hi > 0.2
    f = fisher(10, 10, 0, 10)
    assert f.p == pytest.approx(sps.fisher_exact([[10, 0], [0, 10]])[1]) and f.diff == 1.0 and f.significant
    with pytest.raises(ValueError):
        proportion_ci(11, 10)


def test_prediction_interval_widens_for_a_small_slice():
    lo1, hi1 = prediction_interval(30.0, 1.0, 50, 50)
    lo3, hi3 = prediction_interval(30.0, 1.0, 50, 3)
    assert hi3 - lo3 > hi1 - lo1 and lo3 < 30.0 < hi3
    assert hi3 - 30.0 == pytest.approx(sps.t.ppf(0.975, 49) * math.sqrt(1 / 3 + 1 / 50))
