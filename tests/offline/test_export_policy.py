"""The shipped policy from a training folder: the run with the lowest final training F, loadable, with provenance."""

from __future__ import annotations

import json

import numpy as np
import pytest

from behaviour.rl.policy import InterpolatedPolicy
from dribble.core.errors import DribbleError
from dribble.offline.training.export import export_policy, select_run
from dribble.offline.training.runner import final_window, load_runs


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    from dribble.cli import main
    out = tmp_path_factory.mktemp("export") / "train"
    assert main(["train", "--model", "M1", "--reward", "R1", "--episodes", "20", "--runs", "3", "--sim",
                 "kinematic", "--out", str(out), "--workers", "1", "--no-baselines", "--no-progress",
                 "--eval-episodes", "1"]) == 0
    return out


def test_the_run_with_the_lowest_final_training_fitness_is_chosen(trained):
    runs = load_runs(trained, "M1-R1")
    finals = {r["dir"].rsplit("/", 1)[-1]: float(np.mean(r["fitness"][-final_window(20):])) for r in runs}
    chosen, scores = select_run(trained, "M1-R1")
    assert dict(scores) == pytest.approx(finals)
    assert chosen.name == min(finals, key=finals.get)
    assert len(set(finals.values())) == 3          # the runs differ, so the choice means something


def test_the_exported_file_is_the_chosen_q_table_and_says_where_it_came_from(trained, tmp_path):
    dest = tmp_path / "m1_r1.npz"
    meta = export_policy(trained, "M1-R1", dest, "dribble train ...", "abc123")
    chosen, _ = select_run(trained, "M1-R1")
    with np.load(chosen / "q_table.npz", allow_pickle=False) as f:
        q = np.asarray(f["Q"])
    policy = InterpolatedPolicy.load(dest)
    assert np.array_equal(policy.Q, q) and policy.model.name == "M1"
    assert meta["selected_run"] == chosen.name and meta["versions"]["git"] == "abc123"
    assert policy.metadata["command"] == "dribble train ..." and "lowest mean global fitness" in meta["selection"]
    assert json.loads(json.dumps(policy.metadata))["sarsa"]["alpha"] == 0.1
    assert not list(tmp_path.glob("*.partial*"))


def test_no_complete_run_is_one_clear_error(tmp_path):
    with pytest.raises(DribbleError, match="no complete training run"):
        export_policy(tmp_path, "M1-R1", tmp_path / "p.npz", "x", "y")
