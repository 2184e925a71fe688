"""A shipped pushing policy from a training folder (`dribble train --export-policy FILE`).

Selection (the rule of the shipped m1_r1.npz, made a function): of the complete runs of the combo, the run with the
highest success rate over its last 10 % training episodes, then the lowest mean global fitness F over them (F counts
no failure, so success comes first; with every run succeeding it is m1_r1.npz's "lowest mean F over the last
episodes"). Its Q-table is written as a policy file (behaviour/rl/policy.py) with the provenance in the metadata:
model, reward, simulator, the training command, the selected run, the rule and every run's figures, the agent seed,
episodes, SARSA parameters, the model's speed range and actions, the versions.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from dribble.core.errors import DribbleError
from dribble.core.provenance import versions
from dribble.offline.training.runner import final_window, load_runs, q_tables

SELECTION = ("highest success rate over the last 10 % training episodes, then the lowest mean global fitness F "
             "over them")


def select_run(out: Path, combo: str) -> tuple[int, list[dict]]:
    """The index (into the complete runs) of the best run and every run's final-window figures."""
    runs = load_runs(out, combo)
    if not runs:
        raise DribbleError(f"{out}: no complete run of {combo} to export a policy from")
    figures = []
    for r in runs:
        w = final_window(len(r["fitness"]))
        figures.append({"run": Path(r["dir"]).name, "final_success": float(np.mean(r["success"][-w:])),
                        "final_fitness": float(np.mean(r["fitness"][-w:])), "final_episodes": w})
    best = min(range(len(runs)), key=lambda i: (-figures[i]["final_success"], figures[i]["final_fitness"], i))
    return best, figures


def export_policy(out: Path, combo: str, dest: Path, command: str, simulator: str) -> dict:
    """Write the selected run's Q-table of `combo` as the policy file `dest`; returns its metadata."""
    from behaviour.rl.models import DiscreteModel
    from behaviour.rl.policy import InterpolatedPolicy
    best, figures = select_run(out, combo)
    name, Q, meta = q_tables(out, combo)[best]
    run_meta = json.loads((Path(load_runs(out, combo)[best]["dir"]) / "meta.json").read_text())
    model = DiscreteModel.named(name, walk_forward_max_mm_s=meta.get("vx_max_mm_s"))
    metadata = {"model": name, "reward": meta["reward"], "simulator": simulator, "command": command,
                "selected_run": figures[best]["run"], "selection": SELECTION, "runs": figures,
                "agent_seed": meta["agent_seed"], "episodes": meta["episodes"], "sarsa": run_meta["sarsa"],
                "q0": meta["q0"], "vx_range": model.spec.vx_range, "vx_max_mm_s": model.spec.vx_max_mm_s,
                "actions_mm_s": list(model.spec.actions), "versions": versions()}
    policy = InterpolatedPolicy(model, Q, metadata)
    policy.save(dest)
    return {"format": 1, **metadata}
