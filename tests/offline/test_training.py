"""Training the ball-pushing agent in the kinematic model; the gymnasium environment."""

import csv
import json
import warnings

import numpy as np
import pytest

from dribble.offline.executor import make_executor
from dribble.offline.training.runner import TrainSpec, run_complete, train, train_one

UNTUNED = None


@pytest.fixture(scope="module")
def overlay(tmp_path_factory):
    """Tests do not depend on the shipped tuned FLC file: the rule bases' own (untuned) values."""
    p = tmp_path_factory.mktemp("cfg") / "untuned.yaml"
    p.write_text("behaviour:\n  flc_parameters: none\n")
    return str(p)


def test_short_kinematic_run_improves_fitness(tmp_path, overlay):
    spec = TrainSpec(model="M1", reward="R1", episodes=40, runs=1, sim="kinematic", seed=3, out=str(tmp_path),
                     config=(overlay,))
    train_one(spec, 0)
    rows = list(csv.DictReader(open(spec.run_dir(0) / "episodes.csv")))
    fitness = np.array([float(r["fitness"]) for r in rows])
    faults = np.array([float(r["faults_pct"]) for r in rows])
    assert len(rows) == 40
    assert fitness[-10:].mean() < 0.7 * fitness[:10].mean()
    assert faults[-10:].mean() < faults[:10].mean()
    meta = json.loads((spec.run_dir(0) / "meta.json").read_text())
    assert meta["complete"] and meta["agent_seed"] == 3000
    with np.load(spec.run_dir(0) / "q_table.npz", allow_pickle=False) as f:
        assert f["Q"].shape == (11, 5)


def test_training_is_reproducible_and_resumable(tmp_path, overlay):
    a = TrainSpec(model="M2", reward="R2", episodes=6, runs=2, sim="kinematic", seed=1, out=str(tmp_path / "a"),
                  config=(overlay,))
    b = TrainSpec(**{**a.__dict__, "out": str(tmp_path / "b")})
    with make_executor("local", 1, progress=False) as ex:
        train([a], ex)
        train([b], ex)
    for k in range(2):
        qa = np.load(a.run_dir(k) / "q_table.npz")["Q"]
        qb = np.load(b.run_dir(k) / "q_table.npz")["Q"]
        assert np.array_equal(qa, qb)
    assert run_complete(a.run_dir(1))
    with make_executor("local", 1, progress=False) as ex:
        assert train([a], ex) == []   # nothing left to do


def test_train_cli_writes_results(tmp_path, overlay):
    from dribble.cli import main
    out = tmp_path / "t"
    code = main(["train", "--all", "--episodes", "4", "--runs", "2", "--sim", "kinematic", "--out", str(out),
                 "--workers", "2", "--config", overlay, "--no-progress"])
    assert code == 0
    for combo in ("M1-R1", "M1-R2", "M2-R1", "M2-R2"):
        assert run_complete(out / combo / "run00") and run_complete(out / combo / "run01")
    assert (out / "learning_curves.png").stat().st_size > 10_000
    assert (out / "policy_M1-R1.png").is_file()
    md = (out / "results.md").read_text()
    assert "| M2-R1 | 2 | 4 |" in md
    # the constant-speed sweep ran on the same seeds, and the report sets the learned policies against the best
    summary = json.loads((out / "summary.json").read_text())
    assert set(summary["baselines"]) == {f"constant-{v}" for v in (20, 40, 60, 80, 100)}
    assert summary["best_constant"] in summary["baselines"] and "(best)" in md and "p (Welch)" not in md
    assert "eval_fitness" in summary["combos"]["M1-R1"]["vs_best_constant"]
    for k in range(2):
        learned = [r["seed"] for r in csv.DictReader(open(out / "M1-R1" / f"run0{k}" / "eval.csv"))]
        const = [r["seed"] for r in csv.DictReader(open(out / "baselines" / "constant-60" / f"run0{k}" / "eval.csv"))]
        assert learned == const and len(learned) == 10
        final = [r["seed"] for r in csv.DictReader(open(out / "baselines" / "constant-60" / f"run0{k}" / "final.csv"))]
        trained = [r["seed"] for r in csv.DictReader(open(out / "M1-R1" / f"run0{k}" / "episodes.csv"))]
        assert final == trained[-1:]                             # the last 10 % (here one) of the training seeds


@pytest.mark.parametrize("sim", ["kinematic", "pybullet"])
@pytest.mark.parametrize("observation", ["discrete", "continuous"])
def test_gymnasium_env_passes_the_checker(sim, observation, overlay):
    from gymnasium.utils.env_checker import check_env

    from dribble.offline.training.gym_env import BallPushingEnv
    from dribble.robot.configuration import load_settings
    env = BallPushingEnv(sim=sim, observation=observation, settings=load_settings(extra=[overlay]).settings,
                         timeout_s=5.0)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")   # the checker's warnings count as failures
            check_env(env, skip_render_check=True)
        obs, info = env.reset(seed=1)
        assert env.observation_space.contains(obs)
        steps = 0
        while True:
            obs, r, term, trunc, info = env.step(4 if observation == "discrete" else 1)
            steps += 1
            assert env.observation_space.contains(obs) and np.isfinite(r)
            if term or trunc:
                break
        assert steps <= 5.0 / 0.2 + 1 and (trunc or term)
    finally:
        env.close()
