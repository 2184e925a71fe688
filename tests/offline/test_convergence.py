"""The convergence episode includes success: F's moving average within 10 % of its final level AND the
moving-average success rate at least 90 %, for every later window (training.yaml `convergence`)."""

import numpy as np

from dribble.offline.training.report import convergence_episode

W, TOL, MIN_S = 5, 0.10, 0.90


def conv(f, s):
    return convergence_episode(np.asarray(f, float), np.asarray(s, float), W, TOL, MIN_S)


def test_a_run_failing_every_episode_never_converges():
    f = [1000.0] * 100                 # F flat from the start: the F-only rule said "converged at episode 5"
    assert conv(f, [0.0] * 100) is None
    assert conv(f, [1.0] * 100) == 5


def test_convergence_waits_for_success():
    f = [1000.0] * 100
    s = [0.0] * 20 + [1.0] * 80
    assert conv(f, s) == 25            # the first all-good 5-episode window ends at episode 25


def test_convergence_waits_for_the_fitness_and_a_late_dip_moves_it():
    f = list(np.linspace(3000.0, 1000.0, 50)) + [1000.0] * 50
    s = [1.0] * 100
    c = conv(f, s)
    assert 45 <= c <= 55
    s_dip = list(s)
    s_dip[70] = s_dip[71] = 0.0        # two failures late in training: the windows over them fail
    assert conv(f, s_dip) == 72 + W


def test_one_success_in_ten_is_not_enough():
    f = [500.0] * 60
    s = ([1.0] * 4 + [0.0]) * 12       # 80 % success in every window
    assert conv(f, s) is None
