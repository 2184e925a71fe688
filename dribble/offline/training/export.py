"""The shipped pushing policy from a `dribble train` folder: one run's Q-table with its provenance.

The run is chosen by its *training* curve — the lowest mean global fitness F over the last 10 % of its episodes
(runner.final_window) — so that the greedy held-out evaluation of the chosen run (eval.csv) and every validation of
the shipped file stay unbiased by the choice. The file is an InterpolatedPolicy .npz (behaviour/rl/policy.py)
whose metadata says where it came from: the training command, the run, the rule and every run's figure, the SARSA
parameters, the versions and the git revision.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from behaviour.rl.models import DiscreteModel, load_mdp
from behaviour.rl.policy import InterpolatedPolicy
from dribble.core.errors import DribbleError
from dribble.core.provenance import versions
from dribble.offline.training.runner import final_window, load_runs


def select_run(out: Path, combo: str) -> tuple[Path, list[tuple[str, float]]]:
    """The run folder of `combo` (e.g. "M1-R1") with the lowest mean F over its last 10 % training episodes, and
    every complete run's (name, figure)."""
    runs = load_runs(out, combo)
    if not runs:
        raise DribbleError(f"{out}/{combo}: no complete training run to export a policy from")
    scores = []
    for r in runs:
        f = np.asarray(r["fitness"], dtype=float)
        scores.append((Path(r["dir"]).name, float(np.mean(f[-final_window(len(f)):]))))
    best = min(range(len(runs)), key=lambda i: scores[i][1])
    return Path(runs[best]["dir"]), scores


def export_policy(out: Path, combo: str, dest: Path, command: str, revision: str) -> dict:
    """Write the chosen run's Q-table of `combo` from the training folder `out` as the policy file `dest`;
    returns the metadata written."""
    run_dir, scores = select_run(out, combo)
    with np.load(run_dir / "q_table.npz", allow_pickle=False) as f:
        model_name, Q, q_meta = str(f["model"]), np.asarray(f["Q"]), json.loads(str(f["metadata"]))
    meta_run = json.loads((run_dir / "meta.json").read_text(encoding="utf-8"))
    chosen = dict(scores)[run_dir.name]
    metadata = {
        "model": model_name,
        "reward": q_meta.get("reward"),
        "q0": q_meta.get("q0", 0.0),
        "simulator": meta_run["spec"]["sim"],
        "command": command,
        "training_folder": str(out),
        "selected_run": run_dir.name,
        "selection": (f"lowest mean global fitness F over the last {final_window(meta_run['spec']['episodes'])} "
                      f"training episodes among {len(scores)} runs ({chosen:.1f}; "
                      + ", ".join(f"{n} {s:.1f}" for n, s in scores if n != run_dir.name) + ")"),
        "agent_seed": meta_run["agent_seed"],
        "episodes": meta_run["spec"]["episodes"],
        "sarsa": meta_run["sarsa"],
        "episode_settings": meta_run.get("episode_settings"),
        "versions": {**versions(), "git": revision},
        "training_curves": "results/ball_pushing_" + meta_run["spec"]["sim"] + ".md",
    }
    policy = InterpolatedPolicy(DiscreteModel.named(model_name, load_mdp()), Q, metadata)
    tmp = dest.with_name(dest.stem + ".partial.npz")
    policy.save(tmp)
    InterpolatedPolicy.load(tmp)          # what the robot will load: refuse to ship a file that does not
    tmp.replace(dest)
    return metadata
