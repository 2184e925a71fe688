"""Issue 20: exporting the best training run as a shipped policy, and the fast-pushing verdict rule."""

import json

import numpy as np
import pytest

from behaviour.push_control import load_policy_controller
from dribble.cli import main
from dribble.core.errors import DribbleError
from dribble.offline.results import fast_pushing as fp
from dribble.offline.training.export import select_run


@pytest.fixture(scope="module")
def fast_training(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("fast")
    cfg = tmp / "untuned.yaml"
    cfg.write_text("behaviour:\n  flc_parameters: none\n")
    out, policy = tmp / "t", tmp / "fast.npz"
    code = main(["train", "--model", "M1-fast", "--scenario", "fast-walk", "--episodes", "10", "--runs", "2",
                 "--eval-episodes", "1", "--sim", "kinematic", "--seed", "5", "--out", str(out), "--workers", "1",
                 "--config", str(cfg), "--no-baselines", "--no-progress", "--export-policy", str(policy)])
    assert code == 0
    return out, policy


def test_export_writes_the_selected_run_with_provenance(fast_training):
    out, policy = fast_training
    best, figures = select_run(out, "M1-fast-R1")
    key = [(-f["final_success"], f["final_fitness"]) for f in figures]
    assert best == min(range(len(key)), key=key.__getitem__)
    with np.load(policy, allow_pickle=False) as f:
        Q, meta = np.asarray(f["Q"]), json.loads(str(f["metadata"]))
    with np.load(out / "M1-fast-R1" / figures[best]["run"] / "q_table.npz", allow_pickle=False) as f:
        assert np.array_equal(Q, f["Q"])
    assert meta["model"] == "M1-fast" and meta["vx_range"] == "walk" and meta["selected_run"] == figures[best]["run"]
    assert meta["actions_mm_s"][-1] == meta["vx_max_mm_s"] == 300.0 and meta["command"].startswith("dribble ")
    assert meta["agent_seed"] == 5000 + best and len(meta["runs"]) == 2
    # the exported file is a robot policy over the walk's range
    push = load_policy_controller(str(policy), walk_forward_max_mm_s=300.0)
    assert push.policy.model.name == "M1-fast"


def test_export_needs_a_policy_model(tmp_path, capsys):
    assert main(["train", "--model", "M2", "--episodes", "1", "--runs", "1", "--out", str(tmp_path / "x"),
                 "--export-policy", str(tmp_path / "p.npz"), "--no-baselines", "--workers", "1"]) != 0
    assert "no interpolated policy" in capsys.readouterr().err
    with pytest.raises(DribbleError, match="no complete run"):
        select_run(tmp_path, "M1-R1")


def _entry(times, successes, runs=10, timeout=60.0):
    per = list(times) + [None] * (runs - len(times))
    mean = (sum(times) + timeout * (runs - len(times))) / runs
    return {"t_f_per_run_s": per, "successes": successes, "runs": runs, "time_with_failures_s": {"mean": mean}}


def _runs(faults):
    return [{"faults_pct": f} for f in faults]


def test_verdict_needs_significantly_faster_without_more_faults():
    rng = np.random.default_rng(0)
    fast_t, slow_t = list(12 + rng.normal(0, 0.5, 10)), list(32 + rng.normal(0, 0.5, 10))
    low, high = list(rng.uniform(0, 2, 10)), list(rng.uniform(30, 40, 10))
    labels = {"fast": "f", "paper": "p", "const_paper": "c", "const_walk": "w"}
    table = {"scene1": {"controllers": {"f": _entry(fast_t, 10), "p": _entry(slow_t, 10), "c": _entry(slow_t, 10),
                                        "w": _entry(fast_t, 10)}}}
    runs = {"scene1": {"f": _runs(low), "p": _runs(low), "c": _runs(low), "w": _runs(low)}}
    v = fp.verdict(table, labels, runs)
    assert v["scenes"]["scene1"]["faster_than_paper"] and v["clearly_better"]
    assert not v["scenes"]["scene1"]["beats_best_constant"]          # equal to the walk-range constant
    runs["scene1"]["f"] = _runs(high)                                # faster, but many more faults
    assert not fp.verdict(table, labels, runs)["clearly_better"]
    runs["scene1"]["f"] = _runs(low)
    table["scene1"]["controllers"]["f"] = _entry(fast_t[:3], 3)      # faster when it succeeds, but fails mostly
    assert not fp.verdict(table, labels, runs)["clearly_better"]
