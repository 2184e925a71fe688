"""The CI slice check (at most ~3 minutes): a small slice of each headline result — two kinematic training runs,
three scene-1 validation runs in pybullet, five held-out FLC scenes — is re-run at this revision and must agree
with the figure published in results/headline.json (`dribble results`): reproduced exactly, or its mean inside
the published 95 % prediction interval for a slice of that size. When it fails, the message names the target to
re-make (`dribble results --only NAME`). The second half shows that the check can fail: a perturbed figure."""

import math

import pytest

from dribble.core.paths import PROJECT_ROOT
from dribble.offline.results.headline import check_slice, entry, read_headlines, run_slice, slice_bounds

HEADLINE = PROJECT_ROOT / "results" / "headline.json"
#: headline entry -> the results target that publishes it
REQUIRED = {"kinematic_training_M1-R1_eval_fitness": "ball_pushing_kinematic",
            "validation_scene1_sim_policy_t_f": "validation_sim",
            "flc_kinematic_tuned_time_to_alignment": "flc_tuning"}


def published(name: str) -> dict:
    entries = read_headlines(HEADLINE)
    if name not in entries:
        pytest.fail(f"{HEADLINE} has no entry {name!r}: make it with `dribble results --only {REQUIRED[name]}`")
    return entries[name]


@pytest.mark.parametrize("name", sorted(REQUIRED))
def test_slice_agrees_with_the_published_figure(name):
    e = published(name)
    values = run_slice(e["slice"], workers=2)
    ok, message = check_slice(e, values)
    assert ok, message + f" — the published result is stale or the code changed it: `dribble results --only " \
                         f"{REQUIRED[name]}`"


def _expected(e):
    return [math.nan if v is None else v for v in e["slice_expected"]]


@pytest.mark.parametrize("name", sorted(REQUIRED))
def test_the_check_fails_on_a_perturbed_figure(name):
    e = published(name)
    lo, hi = e["slice_interval"]
    assert lo is not None and hi is not None and lo < e["mean"] < hi
    lo, hi = slice_bounds(e)                                                 # around the same seeds' mean
    assert lo < e["slice_expected_mean"] < hi
    assert check_slice(e, _expected(e))[0]                                  # the published runs themselves
    consistent = [e["slice_expected_mean"] + 0.4 * (hi - lo) * (-1) ** k for k in range(e["slice"]["m"])]
    assert check_slice(e, consistent)[0]                                    # consistent, not identical: passes
    shift = (hi - lo) + 0.01 * abs(e["mean"])
    for sign in (+1.0, -1.0):
        perturbed = [v + sign * shift for v in _expected(e) if math.isfinite(v)]
        perturbed += [e["mean"]] * (e["slice"]["m"] - len(perturbed))
        ok, message = check_slice(e, perturbed)
        assert not ok and "OUTSIDE" in message


def test_check_logic_on_a_synthetic_figure():
    e = entry("t_f", [30.0, 31.0, 32.0, 31.0, 30.5, None], {"kind": "validate", "m": 3, "args": {}}, "s", range(6))
    assert e["n"] == 5 and e["failed_runs"] == 1 and e["slice_expected"] == [30.0, 31.0, 32.0]
    assert check_slice(e, [30.0, 31.0, 32.0]) == (True, "t_f: reproduced exactly ([30.0, 31.0, 32.0])")
    assert check_slice(e, [30.2, 31.1, 31.3])[0]
    assert not check_slice(e, [36.0, 36.5, 37.0])[0]
    assert not check_slice(e, [30.0, math.nan, 31.0])[0]                    # a run failed that had succeeded
    assert not check_slice(e, [30.0, 31.0])[0]                              # wrong number of runs
