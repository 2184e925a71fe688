"""The training report: learning curves with 95 % confidence intervals and a success-rate panel (the paper's Fig. 4),
the constant-speed baselines beside them, the convergence episode with the ε schedule, the greedy evaluation on
held-out seeds against the best constant with a significance test, the policy plot (Fig. 5), `results.md` and the
machine-readable `summary.json`.

- Curves: the mean over the K runs per episode with mean ± t_{0.975, K−1}·s/√K.
- "First"/"final": the first/last 10 % of the episodes; per run the mean over those episodes, then the mean over
  runs with its 95 % interval (n = K).
- Convergence episode (training.yaml `convergence`): the first episode from which, for every later window of
  `window` episodes, the moving average of F stays within `fitness_tolerance` of the final level **and** the
  moving-average success rate is at least `min_success`. Reported on the run-averaged curves and per run (mean
  and interval over the runs that converged; "not converged" when a run never does), with ε at that episode and
  the episode N/D where ε has decayed to ε0/20 — when the two are close, the decay schedule and not the learning
  sets the convergence episode.
- Baselines: constant vx ∈ training.yaml `baselines` played on exactly the runs' last-10 % training seeds and
  held-out evaluation seeds (runner.py). The best constant: the highest evaluation success rate, then the lowest
  mean F (F does not count a failure, so a constant that loses the ball early could otherwise look good).
- Significance (dribble/offline/stats.py): learned minus best constant, Welch's t on the per-run means (n = K
  each), Fisher's exact test on the pooled success counts.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Optional, Sequence

import numpy as np

from dribble.offline.training.runner import final_window, load_baselines, load_runs, mean_q_table, q_tables

INDICES = (("time_s", "episode time (s)"), ("faults_pct", "faults (% of time, rho > 500 mm)"),
           ("fitness", "global fitness F (lower is better)"))


def t_quantile(k: int) -> float:
    from dribble.offline.stats import t_quantile as tq
    return tq(k - 1) if k >= 2 else float("nan")


def curve(runs: list[dict], key: str) -> tuple[np.ndarray, np.ndarray]:
    n = min(len(r[key]) for r in runs)
    a = np.stack([np.asarray(r[key][:n], dtype=float) for r in runs])
    mean = a.mean(axis=0)
    if len(runs) < 2:
        return mean, np.zeros_like(mean)
    half = t_quantile(len(runs)) * a.std(axis=0, ddof=1) / np.sqrt(len(runs))
    return mean, half


def moving_average(x: np.ndarray, window: int) -> np.ndarray:
    return np.convolve(np.asarray(x, dtype=float), np.ones(window) / window, mode="valid")


def convergence_episode(fitness: Sequence[float], success: Sequence[float], window: int, tolerance: float,
                        min_success: float) -> Optional[int]:
    """The number of episodes after which F's moving average stays within `tolerance` of the final level (mean
    of the last 10 %) and the moving-average success rate at least `min_success`, for every later window;
    None when that never happens."""
    f = np.asarray(fitness, dtype=float)
    s = np.asarray(success, dtype=float)
    n = len(f)
    if n < window or len(s) != n:
        return None
    final = float(np.mean(f[-final_window(n):]))
    ok = (np.abs(moving_average(f, window) - final) <= tolerance * abs(final)) & \
         (moving_average(s, window) >= min_success)
    if not ok[-1]:
        return None
    bad = np.flatnonzero(~ok)
    first = 0 if bad.size == 0 else int(bad[-1]) + 1
    return first + window   # episodes played when the first good window is complete


def _per_run_mean(runs: list[dict], key: str, part: Optional[str], sl: slice) -> list[float]:
    out = []
    for r in runs:
        cols = r if part is None else r[part]
        if cols is None or len(cols[key][sl]) == 0:
            continue
        out.append(float(np.mean(np.asarray(cols[key][sl], dtype=float))))
    return out


def _block(runs: list[dict], part: Optional[str], sl: slice) -> dict:
    """Per-run means of the indices over episodes `sl` of `part` (None: training episodes) with CIs."""
    from dribble.offline.stats import mean_ci, proportion_ci
    out = {key: mean_ci(_per_run_mean(runs, key, part, sl)).as_dict() for key, _ in INDICES}
    for key, _ in INDICES:
        out[f"per_run_{key}"] = _per_run_mean(runs, key, part, sl)
    cols = [r if part is None else r[part] for r in runs]
    succ = [float(np.mean(c["success"][sl])) for c in cols if c is not None and len(c["success"][sl])]
    out["per_run_success"] = succ
    k = sum(int(np.sum(c["success"][sl])) for c in cols if c is not None)
    n = sum(len(c["success"][sl]) for c in cols if c is not None)
    out["success_pooled"] = {"successes": k, "episodes": n, **proportion_ci(k, n).as_dict()}
    return out


def policy_model(model_name: str, meta: dict):
    """The model of a run's Q-table on the range it was trained on (a fast model: the walk maximum its metadata
    records), or None for a model without an interpolated policy (not rho-only with vx actions: M2)."""
    from behaviour.rl.models import DiscreteModel
    model = DiscreteModel.named(model_name, walk_forward_max_mm_s=meta.get("vx_max_mm_s"))
    s = model.spec
    if s.action_kind != "vx" or [f.name for f in s.features] != ["rho"]:
        return None
    return model


def policy_shape(Q: np.ndarray, model_name: str, interpolation: str = "visited",
                 meta: Optional[dict] = None) -> Optional[dict]:
    """Greedy vx per visited ρ-state and the minimum speed with its ρ (the rho-only models M1, M1-fast)."""
    from behaviour.rl.policy import InterpolatedPolicy
    from dribble.core.errors import ConfigError
    model = policy_model(model_name, meta or {})
    if model is None:
        return None
    try:
        p = InterpolatedPolicy(model, Q, interpolation=interpolation)
    except ConfigError:   # a Q-table never updated has no policy
        return None
    i = int(np.argmin(p.vx_greedy))
    return {"rho_mm": [float(x) for x in p.rho_centres], "vx_mm_s": [float(v) for v in p.vx_greedy],
            "min_vx_mm_s": float(p.vx_greedy[i]), "rho_at_min_mm": float(p.rho_centres[i])}


def summarise(out: Path, combos: list[str]) -> dict:
    from dribble.offline.stats import fisher, mean_ci, welch
    from dribble.offline.training.sarsa import load_training_setup
    setup = load_training_setup()
    cv = setup.convergence
    sp = setup.sarsa
    baselines = load_baselines(out)
    base_summary = {}
    for label, bruns in baselines.items():
        base_summary[label] = {"runs": len(bruns), "final": _block(bruns, "final", slice(None)),
                               "eval": _block(bruns, "eval", slice(None))}
    summary: dict = {"combos": {}, "baselines": base_summary,
                     "convergence_rule": {"window": cv.window, "fitness_tolerance": cv.fitness_tolerance,
                                          "min_success": cv.min_success},
                     "epsilon": {"epsilon0": sp.epsilon0, "decay": sp.decay}}
    best = None
    if base_summary:
        def key(lab):
            e = base_summary[lab]["eval"]
            rate = e.get("success_pooled", {}).get("mean")
            f = e["fitness"]["mean"]
            return (-(rate if rate is not None else -1.0), f if f is not None else math.inf)
        best = min(base_summary, key=key)
        summary["best_constant"] = best
    for combo in combos:
        runs = load_runs(out, combo)
        if not runs:
            continue
        n = min(len(r["fitness"]) for r in runs)
        tail = final_window(n)
        entry: dict = {"runs": len(runs), "episodes": n, "final_window": tail,
                       "first": _block(runs, None, slice(0, tail)), "final": _block(runs, None, slice(n - tail, n))}
        if all(r["eval"] is not None and len(r["eval"]["fitness"]) for r in runs):
            entry["eval"] = _block(runs, "eval", slice(None))
        mean_f, _ = curve(runs, "fitness")
        mean_s, _ = curve([{"success": r["success"].astype(float)} for r in runs], "success")
        conv_mean = convergence_episode(mean_f, mean_s, cv.window, cv.fitness_tolerance, cv.min_success)
        per_run = [convergence_episode(r["fitness"][:n], r["success"][:n].astype(float), cv.window,
                                       cv.fitness_tolerance, cv.min_success) for r in runs]
        conv_ok = [c for c in per_run if c is not None]
        eps = runs[0]["epsilon"]
        entry["convergence"] = {
            "mean_curve_episode": conv_mean, "per_run": per_run, "per_run_converged": len(conv_ok),
            "per_run_ci": mean_ci(conv_ok).as_dict(),
            "epsilon_at_mean_curve_episode": None if conv_mean is None else float(eps[min(conv_mean, n) - 1]),
            "epsilon_decayed_episode": n / sp.decay if sp.decay > 0 else None}
        if best is not None:
            b = base_summary[best]
            cmp_final = welch(entry["final"]["per_run_fitness"], b["final"]["per_run_fitness"]).as_dict()
            entry["vs_best_constant"] = {"final_fitness": cmp_final}
            if "eval" in entry:
                le, be = entry["eval"], b["eval"]
                entry["vs_best_constant"]["eval_fitness"] = welch(le["per_run_fitness"],
                                                                  be["per_run_fitness"]).as_dict()
                ls, bs = le["success_pooled"], be["success_pooled"]
                entry["vs_best_constant"]["eval_success"] = fisher(ls["successes"], ls["episodes"], bs["successes"],
                                                                   bs["episodes"]).as_dict()
        tables = q_tables(out, combo)
        shapes = [policy_shape(Q, m, meta=meta) for m, Q, meta in tables]
        shapes = [s for s in shapes if s is not None]
        if shapes:
            entry["policy"] = {"per_run": shapes,
                               "min_vx_mm_s": mean_ci([s["min_vx_mm_s"] for s in shapes]).as_dict(),
                               "rho_at_min_mm": mean_ci([s["rho_at_min_mm"] for s in shapes]).as_dict()}
            mq = mean_q_table(out, combo)
            entry["policy"]["mean_q"] = policy_shape(mq[1], mq[0], meta=mq[2]) if mq is not None else None
        summary["combos"][combo] = entry
    return summary


def plot_learning_curves(out: Path, combos: list[str], path: Path, summary: Optional[dict] = None) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(2, 2, figsize=(13, 8.4))
    ax_t, ax_f, ax_F, ax_s = axes[0][0], axes[0][1], axes[1][0], axes[1][1]
    panels = {"time_s": ax_t, "faults_pct": ax_f, "fitness": ax_F}
    eps = None
    n_max = 0
    for combo in combos:
        runs = load_runs(out, combo)
        if not runs:
            continue
        for key, label in INDICES:
            ax = panels[key]
            mean, half = curve(runs, key)
            x = np.arange(1, len(mean) + 1)
            n_max = max(n_max, len(mean))
            line, = ax.plot(x, mean, label=f"{combo} ({len(runs)} runs)")
            ax.fill_between(x, mean - half, mean + half, color=line.get_color(), alpha=0.2)
            ax.set_ylabel(label)
        mean, half = curve([{"success": r["success"].astype(float)} for r in runs], "success")
        x = np.arange(1, len(mean) + 1)
        line, = ax_s.plot(x, 100.0 * mean, label=combo)
        ax_s.fill_between(x, 100.0 * np.clip(mean - half, 0.0, 1.0), 100.0 * np.clip(mean + half, 0.0, 1.0),
                          color=line.get_color(), alpha=0.2)
        eps = runs[0]["epsilon"]
    best = (summary or {}).get("best_constant")
    if best and n_max:
        b = summary["baselines"][best]["final"]
        for key, ax in panels.items():
            m, (lo, hi) = b[key]["mean"], b[key]["ci95"]
            if m is None:
                continue
            ax.axhline(m, color="k", ls="--", lw=1.0, label=f"best constant ({best}, last-10 % seeds)")
            if lo is not None and hi is not None:
                ax.axhspan(lo, hi, color="k", alpha=0.08)
        s = b["success_pooled"]["mean"]
        if s is not None:
            ax_s.axhline(100.0 * s, color="k", ls="--", lw=1.0, label=f"best constant ({best})")
    ax_s.set_ylabel("success rate (% of runs, robot crossed the line)")
    ax_s.set_ylim(-5, 105)
    if eps is not None:
        ax_e = ax_s.twinx()
        ax_e.plot(np.arange(1, len(eps) + 1), eps, color="0.5", ls=":", lw=1.2, label="ε (exploration)")
        ax_e.set_ylabel("ε")
        ax_e.legend(loc="lower right", fontsize=8)
    for ax in (ax_t, ax_f, ax_F, ax_s):
        ax.set_xlabel("episode")
        ax.grid(alpha=0.3)
    ax_t.legend(fontsize=8)
    ax_s.legend(loc="lower left", fontsize=8)
    fig.suptitle("Ball-pushing learning curves, mean and 95 % confidence interval; dashed: best constant speed")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_policy(out: Path, combo: str, path: Path) -> bool:
    """vx against ρ of the mean Q-table's interpolated greedy policy (M1, M1-fast), both interpolation modes."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from behaviour.rl.policy import InterpolatedPolicy
    found = mean_q_table(out, combo)
    model = policy_model(found[0], found[2]) if found is not None else None
    if model is None:
        return False
    policy = InterpolatedPolicy(model, found[1])
    plain = InterpolatedPolicy(model, found[1], interpolation="argmax")
    rho = np.linspace(0.0, 600.0, 601)
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(rho, [policy.vx(r) for r in rho], label="visited states, tried actions (shipped)")
    ax.plot(policy.rho_centres, policy.vx_greedy, "o")
    ax.plot(rho, [plain.vx(r) for r in rho], ls="--", label="plain argmax of every state (paper)")
    ax.set_xlabel("rho, robot-ball distance (mm)")
    ax.set_ylabel("vx (mm/s)")
    ax.set_title(f"Learned pushing policy ({combo}, mean Q over runs)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


def _ci(d: Optional[dict], digits: int = 1, scale: float = 1.0) -> str:
    from dribble.offline.validation import _ci as ci
    return "–" if d is None else ci(d, digits, scale)


def _diff(d: dict, digits: int = 1, scale: float = 1.0) -> str:
    from dribble.offline.validation import _diff as df
    return df(d, digits, scale)


def _p(d: dict) -> str:
    from dribble.offline.validation import _p as p
    return p(d)


def markdown(summary: dict, command: str, policy_plots: list[str]) -> str:
    from dribble.offline.stats import SIGNIFICANCE_NOTE
    cr = summary["convergence_rule"]
    e0, dec = summary["epsilon"]["epsilon0"], summary["epsilon"]["decay"]
    lines = ["# Ball-pushing training results", "", f"Command: `{command}`", "",
             "| model-reward | runs | episodes | first F | final F | final time (s) | final faults (%) | "
             "final success (%) | convergence episode (mean curve) | per run | ε there | ε0/20 reached at |",
             "|" + "---|" * 12]
    for combo, e in summary["combos"].items():
        c = e["convergence"]
        conv = "not converged" if c["mean_curve_episode"] is None else str(c["mean_curve_episode"])
        per = f"{_ci(c['per_run_ci'], 0)} ({c['per_run_converged']}/{e['runs']} converged)"
        eps_at = "–" if c["epsilon_at_mean_curve_episode"] is None else f"{c['epsilon_at_mean_curve_episode']:.3f}"
        lines.append(f"| {combo} | {e['runs']} | {e['episodes']} | {_ci(e['first']['fitness'], 0)} | "
                     f"{_ci(e['final']['fitness'], 0)} | {_ci(e['final']['time_s'])} | "
                     f"{_ci(e['final']['faults_pct'])} | {_ci(e['final']['success_pooled'], 0, 100)} | {conv} | "
                     f"{per} | {eps_at} | {c['epsilon_decayed_episode']:g} |")
    lines += ["", f"First/final: per run the mean over the first/last 10 % of the episodes, then the mean over runs "
              f"[95 % CI]; success pooled over those episodes of all runs (Wilson). "
              f"Convergence: the first episode from which every {cr['window']}-episode moving average "
              f"of F stays within {100 * cr['fitness_tolerance']:.0f} % of the final level and the moving-average "
              f"success rate is at least {100 * cr['min_success']:.0f} %. ε_k = {e0:g}·exp(−k·ln20·{dec:g}/N) "
              f"reaches ε0/20 at episode N/{dec:g}: a convergence episode near it is set by the schedule as much "
              "as by learning.", ""]
    best = summary.get("best_constant")
    if summary["baselines"]:
        lines += ["## Greedy policy on held-out seeds against constant speeds", "",
                  "Each run's final greedy policy (ε = 0, no learning) on its held-out evaluation seeds; every "
                  "constant speed on exactly the same seeds and starts. Per run the mean over its evaluation "
                  "episodes, then the mean over runs [95 % CI]; success pooled over all episodes.", "",
                  "| controller | runs | F | time (s) | faults (%) | success (%) |", "|---|---|---|---|---|---|"]
        for combo, e in summary["combos"].items():
            if "eval" in e:
                v = e["eval"]
                lines.append(f"| {combo} (learned) | {e['runs']} | {_ci(v['fitness'], 0)} | {_ci(v['time_s'])} | "
                             f"{_ci(v['faults_pct'])} | {_ci(v['success_pooled'], 0, 100)} |")
        for lab, b in summary["baselines"].items():
            v = b["eval"]
            mark = " **(best)**" if lab == best else ""
            lines.append(f"| {lab}{mark} | {b['runs']} | {_ci(v['fitness'], 0)} | {_ci(v['time_s'])} | "
                         f"{_ci(v['faults_pct'])} | {_ci(v['success_pooled'], 0, 100)} |")
        lines += ["", f"Learned minus the best constant ({best}: the highest evaluation success rate, then the "
                  "lowest mean F):", "",
                  "| model-reward | Δ final F (training seeds) | p | Δ F (held-out) | p | Δ success (held-out, %) "
                  "| p |",
                  "|---|---|---|---|---|---|---|"]
        for combo, e in summary["combos"].items():
            v = e.get("vs_best_constant")
            if not v:
                continue
            ef, es = v.get("eval_fitness"), v.get("eval_success")
            lines.append(f"| {combo} | {_diff(v['final_fitness'], 0)} | {_p(v['final_fitness'])} | "
                         f"{_diff(ef, 0) if ef else '–'} | {_p(ef) if ef else '–'} | "
                         f"{_diff(es, 0, 100) if es else '–'} | {_p(es) if es else '–'} |")
        lines += ["", SIGNIFICANCE_NOTE, ""]
    pol = [(c, e["policy"]) for c, e in summary["combos"].items() if e.get("policy")]
    if pol:
        lines += ["## Learned policies (M1)", "",
                  "| model-reward | minimum vx (mm/s), per run | ρ at the minimum (mm), per run | mean-Q policy vx at "
                  "ρ = 0, 50, … (visited states) |", "|---|---|---|---|"]
        for c, p in pol:
            mq = p.get("mean_q")
            shape = "–" if not mq else ", ".join(f"{r:g}: {v:g}" for r, v in zip(mq["rho_mm"], mq["vx_mm_s"]))
            lines.append(f"| {c} | {_ci(p['min_vx_mm_s'], 0)} | {_ci(p['rho_at_min_mm'], 0)} | {shape} |")
        lines.append("")
    lines += ["![learning curves](learning_curves.png)", ""]
    lines += [f"![policy {c}](policy_{c}.png)" for c in policy_plots]
    return "\n".join(lines) + "\n"


def write_report(out: Path, combos: list[str], command: str) -> dict:
    summary = summarise(out, combos)
    plot_learning_curves(out, combos, out / "learning_curves.png", summary)
    policy_plots = [c for c in combos if plot_policy(out, c, out / f"policy_{c}.png")]
    (out / "results.md").write_text(markdown(summary, command, policy_plots))
    (out / "summary.json").write_text(json.dumps({"command": command, **summary}, indent=1, allow_nan=False))
    return summary
