from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from behaviour.controllers import FLC_DIR
from behaviour.flc_params import TunedParameters, load_tuned_controller
from dribble.core.configloader import load_file
from dribble.offline.flc_tuning.alignment_episodes import random_scenes
from dribble.offline.flc_tuning.de_tuning import Fitness, load_checkpoint, load_tuning_setup, tune
from dribble.offline.kinematic_model import DEFAULT_PARAMS_FILE
from dribble.robot.configuration import load_settings

SETTINGS = load_settings().settings
BEH = SETTINGS.behaviour
FIELD = SETTINGS.field
SETUP = load_tuning_setup()


def small_fitness(n=3):
    return Fitness(BEH, FIELD, str(DEFAULT_PARAMS_FILE),
                   random_scenes(n, 11, SETUP.training_scenes, FIELD.opponent_goal_mm), 5, SETUP.aligned)


def test_de_small_budget_improves_on_initial_parameters(tmp_path: Path):
    fit = small_fitness()
    de = replace(SETUP.de, popsize=2)
    ck = tmp_path / "ck.npz"
    res = tune(fit, 2, seed=3, setup=de, checkpoint=ck, progress=None)
    assert res.generations == 2 and len(res.history) == 2
    assert res.best_fitness < res.initial_fitness
    assert fit(res.best_x) == pytest.approx(res.best_fitness)     # deterministic objective
    assert res.layout.ordered(res.best_x)                          # the fuzzy sets stayed in order
    # checkpoint: no pickle, holds the population and history; resuming continues the generation count
    saved = load_checkpoint(ck)
    assert saved["generations"] == 2 and saved["population"].shape == (22, 11)
    with np.load(ck, allow_pickle=False) as z:
        assert set(z.files) >= {"population", "energies", "history", "header"}
    res2 = tune(fit, 3, seed=3, setup=de, checkpoint=ck, resume=True, progress=None)
    assert res2.generations == 3 and res2.history[:2] == res.history
    assert res2.best_fitness <= res.best_fitness


def test_shipped_tuned_parameters_load_with_provenance():
    path = FLC_DIR / "tuned.yaml"
    tuned = load_file(TunedParameters, path)
    p = tuned.provenance
    assert p.generations >= 1 and p.scenes >= 1 and len(p.fitness_history) == p.generations
    assert p.best_fitness <= p.initial_fitness
    flc = load_tuned_controller(BEH.limits, path)
    assert flc.parameter_values() == {k: dict(v) for k, v in tuned.parameters.items()}


class _InterruptingFitness(Fitness):
    """Raises KeyboardInterrupt (as Ctrl-C would) in the middle of the second generation."""

    calls = 0

    def __call__(self, x):
        type(self).calls += 1
        if type(self).calls == 1 + 22 + 22 + 5:     # initial, init population, generation 1, then 5 into gen 2
            raise KeyboardInterrupt
        return super().__call__(x)


def test_interrupt_keeps_finished_generations(tmp_path: Path):
    base = small_fitness(2)
    fit = _InterruptingFitness(BEH, FIELD, base.kinematic_file, base.scenes, base.seed, base.criteria)
    ck = tmp_path / "ck.npz"
    res = tune(fit, 5, seed=1, setup=replace(SETUP.de, popsize=2), checkpoint=ck, progress=None)
    assert res.interrupted and res.generations == 1
    assert load_checkpoint(ck)["generations"] == 1
    assert res.best_fitness == pytest.approx(min(load_checkpoint(ck)["energies"]))


def test_fuzzy_sets_stay_ordered():
    """Table 1's labels keep their meaning: γ Low is centred below γ High, on load and during DE."""
    from behaviour.controllers import load_fuzzy_controller
    from dribble.core.errors import ConfigError
    from dribble.offline.flc_tuning.de_tuning import ParameterLayout
    flc = load_fuzzy_controller(BEH.limits)
    layout = ParameterLayout.of(flc)
    i = layout.names.index(("vx_gain", "gamma_low_center_deg"))
    j = layout.names.index(("vx_gain", "gamma_high_center_deg"))
    assert (i, j, 10.0) in layout.orders and layout.ordered(layout.initial)
    bad = list(layout.initial)
    bad[i], bad[j] = 59.2, 57.7                                   # the earlier tuning's out-of-order sets
    assert not layout.ordered(bad)
    with pytest.raises(ConfigError, match="gamma_low_center_deg = 59.2 must be at least 10 below"):
        flc.with_parameters(layout.to_values(bad))
    c = layout.constraint()
    assert np.any(c.A @ np.array(bad) > c.ub) and np.all(c.A @ np.array(layout.initial) <= c.ub)
    assert small_fitness(1)(np.array(bad)) == float("inf")        # an infeasible vector has no controller
