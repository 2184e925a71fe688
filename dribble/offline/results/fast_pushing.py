"""results/fast_pushing.md (issue 20 item 3): pushing over the walk's speed range beside the paper's.

Two parts, both on the same seeds for every controller:

1. Training in the kinematic model: M1-fast-R1 (actions 20 .. the walk's forward maximum, `behaviour.speed_range:
   walk`) and M1-R1 (the paper's 20 .. 100 mm/s, paper range), K runs x N episodes each with the same seed, their
   greedy held-out evaluation (per-run means, Welch) and M1's constant-speed baselines.
2. Validation in pybullet (`dribble validate`, scenes 1-3, seeded and jittered runs): the shipped fast policy
   with the walk's range, the paper-range default policy, constant 100 mm/s (paper range) and constant at the
   walk's forward maximum (walk range); t_f, success, faults with 95 % intervals and pairwise tests (Welch on t_f
   of the successful runs and on the per-run faults, Fisher on success).

The verdict and the default of `behaviour.speed_range` follow from the tables by the rule in `verdict` (stated in
the file), not by hand.
"""

from __future__ import annotations

import math
from typing import Optional

from dribble.offline.stats import SIGNIFICANCE_NOTE, Difference, fisher, fmt_diff, fmt_p, welch

#: the validation's controllers, in this order (the first is the subject); `{vmax}` is the walk's forward maximum
CONTROLLERS = ("policy:m1fast_r1.npz@walk", "policy", "constant:100", "constant:{vmax}@walk")


def machine(cores: int, load_start: tuple, load_end: tuple, workers: int) -> str:
    """The machine line: cores, workers, the load averages (1, 5, 15 min) at start and end; a 1-minute load above
    this run's own workers at the start says the machine was shared."""
    def fmt(la):
        return "/".join(f"{x:.2f}" for x in la)
    shared = load_start[0] > workers + 0.5
    return (f"{cores} cores, --workers {workers}; load average (1/5/15 min) {fmt(load_start)} at the start, "
            f"{fmt(load_end)} at the end" + (" — shared with other jobs (the lead's campaign), so wall times are "
                                             "not this target's alone" if shared else ""))


def run_minutes(folders: list, pattern: str) -> float:
    """Sum of the `wall_s` of every timing file under `folders` matching `pattern` (minutes)."""
    import json
    from pathlib import Path
    return sum(json.loads(p.read_text())["wall_s"] for f in folders for p in Path(f).rglob(pattern)) / 60.0


def controllers(vmax: float) -> tuple[str, ...]:
    return tuple(c.format(vmax=f"{vmax:g}") for c in CONTROLLERS)


def _ci(d: Optional[dict], digits: int = 1, scale: float = 1.0) -> str:
    from dribble.offline.validation import _ci as ci
    return "–" if d is None else ci(d, digits, scale)


def _d(d: Difference, digits: int = 1, scale: float = 1.0) -> str:
    return fmt_diff(d, digits, scale)


def compare(a: dict, b: dict, runs_a: list[dict], runs_b: list[dict]) -> dict:
    """a − b: t_f (Welch, successful runs), faults (Welch, every run), success (Fisher)."""
    ta = [v for v in a["t_f_per_run_s"] if v is not None]
    tb = [v for v in b["t_f_per_run_s"] if v is not None]
    return {"t_f": welch(ta, tb), "faults": welch([r["faults_pct"] for r in runs_a], [r["faults_pct"] for r in runs_b]),
            "success": fisher(a["successes"], a["runs"], b["successes"], b["runs"])}


def _better(c: dict) -> bool:
    """a is faster than b at no more faults and no lower success: t_f significantly lower, the faults and success
    differences not significantly worse."""
    t, f, s = c["t_f"], c["faults"], c["success"]
    faster = math.isfinite(t.diff) and t.diff < 0.0 and t.significant
    faults_ok = not (math.isfinite(f.diff) and f.diff > 0.0 and f.significant)
    success_ok = not (math.isfinite(s.diff) and s.diff < 0.0 and s.significant)
    return faster and faults_ok and success_ok


def verdict(table: dict, labels: dict, runs: dict) -> dict:
    """Per scene: the fast pairing against the paper-range policy and against the best constant (the constant
    with the lowest mean time, a failed run at the scene's timeout); `clearly_better` when it wins in every
    scene by `_better`."""
    out: dict = {"scenes": {}}
    fast, paper = labels["fast"], labels["paper"]
    for scene, entry in table.items():
        c = entry["controllers"]
        consts = [lab for lab in (labels["const_paper"], labels["const_walk"]) if c[lab]["runs"]]
        best = min(consts, key=lambda lab: (c[lab]["time_with_failures_s"]["mean"] or math.inf))
        vs_paper = compare(c[fast], c[paper], runs[scene][fast], runs[scene][paper])
        vs_const = compare(c[fast], c[best], runs[scene][fast], runs[scene][best])
        paper_vs_const = compare(c[paper], c[labels["const_paper"]], runs[scene][paper],
                                 runs[scene][labels["const_paper"]])
        range_vs_paper = compare(c[labels["const_walk"]], c[paper], runs[scene][labels["const_walk"]],
                                 runs[scene][paper])
        out["scenes"][scene] = {"best_constant": best, "fast_vs_paper": vs_paper, "fast_vs_best_constant": vs_const,
                                "paper_vs_constant_100": paper_vs_const, "walk_constant_vs_paper": range_vs_paper,
                                "walk_constant_beats_paper": _better(range_vs_paper),
                                "faster_than_paper": _better(vs_paper), "beats_best_constant": _better(vs_const)}
    scenes = out["scenes"].values()
    out["fast_beats_paper_everywhere"] = all(s["faster_than_paper"] for s in scenes)
    out["fast_beats_constants_everywhere"] = all(s["beats_best_constant"] for s in scenes)
    out["walk_constant_beats_paper_everywhere"] = all(s["walk_constant_beats_paper"] for s in scenes)
    out["clearly_better"] = out["fast_beats_paper_everywhere"]
    return out


def _train_rows(summary: dict, combo: str) -> dict:
    return summary["combos"][combo]


def markdown(*, vmax: float, train_fast: dict, train_paper: dict, validation: dict, runs: dict, commands: dict,
             shipped_policy: dict, shipped_greedy: list, reproduced: Optional[bool], minutes: dict,
             load: str) -> str:
    """The whole results file (without the provenance paragraph, which `publish` stamps)."""
    labels = {"fast": "policy-m1fast_r1-walk", "paper": "policy", "const_paper": "constant-100",
              "const_walk": f"constant-{vmax:g}-walk"}
    v = verdict(validation["scenes"], labels, runs)
    L: list[str] = []
    L += ["# Fast-walk pushing: M1-fast (20 mm/s .. the walk's maximum) beside the paper's 20-100 mm/s",
          "",
          f"Issue 20 item 3. The walk's forward maximum is `motion.walking.max_speed_forward_mm_s` = {vmax:g} mm/s "
          "(dribble/conf/defaults.yaml, measured in results/sim_walk_trials.md). M1-fast (behaviour/rl/mdp.yaml) "
          "keeps M1's 11 ρ-states and 5 actions and stretches the speeds onto [20, walk maximum]: actions "
          f"{', '.join(f'{a:g}' for a in shipped_policy['actions_mm_s'])} mm/s (M2-fast alike: its vx feature on "
          "these speeds, Δvx scaled by the same factor). A fast policy runs only with `behaviour.speed_range: walk` "
          "(the alignment's vy, vθ and its vx outside the zone from the walk's maxima); with the paper range it is "
          "a ConfigError (behaviour/push_control.py). Scenario `fast-walk` sets both.",
          "",
          f"Machine: {load}. "
          f"Run time (sum of the runs' own wall times, timing files, so a resumed call counts every run): training "
          f"{minutes['train']:.1f} min, validation {minutes['validate']:.1f} min (dribbles; reference walks not "
          f"timed); this call: {minutes['call']:.1f} min.",
          "",
          "## 1. Training in the kinematic model (same seeds)", "",
          "Commands:", "", *[f"- `{c}`" for c in commands["train"]], "",
          "| model | range | runs x episodes | final time (s) | final faults (%) | final F | held-out eval F "
          "(per-run means) | held-out success (%) | converged at |", "|" + "---|" * 9]
    for name, summ, combo, rng in (("M1-fast-R1", train_fast, "M1-fast-R1", "walk"),
                                   ("M1-R1", train_paper, "M1-R1", "paper")):
        e = _train_rows(summ, combo)
        conv = e["convergence"]["mean_curve_episode"]
        ev = e.get("eval") or {}
        succ = ev.get("success_pooled")
        L.append(f"| {name} | {rng} | {e['runs']} x {e['episodes']} | {_ci(e['final']['time_s'])} | "
                 f"{_ci(e['final']['faults_pct'])} | {_ci(e['final']['fitness'], 0)} | "
                 f"{_ci(ev.get('fitness'), 0)} | {_ci(succ, 0, 100)} | "
                 f"{'not converged' if conv is None else conv} |")
    ef, ep = _train_rows(train_fast, "M1-fast-R1").get("eval"), _train_rows(train_paper, "M1-R1").get("eval")
    if ef and ep:
        dt = welch(ef["per_run_time_s"], ep["per_run_time_s"]) if "per_run_time_s" in ef else None
        dfit = welch(ef["per_run_fitness"], ep["per_run_fitness"])
        L += ["", f"M1-fast-R1 − M1-R1, held-out greedy evaluation, per-run means (n = runs): F {_d(dfit, 0)} "
              f"(p {fmt_p(dfit.p)})" + (f"; time {_d(dt)} s (p {fmt_p(dt.p)})" if dt else "") + "."]
    bc = train_paper.get("best_constant")
    if bc:
        b = train_paper["baselines"][bc]
        L += ["", f"Best constant of M1's action set on the same seeds (kinematic, paper range): `{bc}`, held-out "
              f"eval F {_ci(b['eval'].get('fitness'), 0)}, success {_ci(b['eval'].get('success_pooled'), 0, 100)} %."]
    L += ["", "Validity of the kinematic model over the walk's range: its speed limits now follow the range "
          "(`for_speed_range`, dribble/offline/kinematic_model.py: vx, vy, vθ maxima from the walk's with "
          "`speed_range: walk`; before, it clipped at 100 mm/s, 40 mm/s, 40°/s). Its contact law is the authors' "
          "(reconstruction §9c) and not valid there: the kick grows with |v_r|² (1010 mm/s ball speed at 100 mm/s, "
          "about 9000 mm/s at 300 mm/s) where pybullet's kick test measures about 3.3 times the walking speed "
          "(367 mm/s at 100, 827 mm/s at 254; results/ball_contact.md). So the kinematic model punishes fast "
          "pushing near the ball (the ball runs away: faults) far more than the simulator does, and the training "
          "part compares the two action sets in a model that favours slow pushing; the pybullet validation "
          "below is the comparison that counts.", ""]
    L += ["## 2. Shipped fast policy", "",
          f"`behaviour/rl/policies/m1fast_r1.npz`: run `{shipped_policy['selected_run']}` of "
          f"`{shipped_policy['command']}` (selection: {shipped_policy['selection']}); per run: " +
          ", ".join(f"{r['run']} success {100 * r['final_success']:.0f} %, F {r['final_fitness']:.0f}"
                    for r in shipped_policy["runs"]) + ". "
          + ("Re-exported from this target's training: identical Q-table." if reproduced else
             "This target's re-training gave a different Q-table (the shipped file is what was validated)."
             if reproduced is False else ""),
          "", "Its greedy speed per visited ρ-state (the robot interpolates between them): "
          + ", ".join(f"ρ {r:g} mm: {vx:g}" for r, vx in shipped_greedy) + " mm/s.", ""]
    L += ["## 3. Validation in pybullet (scenes 1-3, same seeds and jittered starts for every controller)", "",
          "Command:", "", f"- `{commands['validate']}`", "",
          f"Seed block {validation['seed_block']} (noise seeds {validation['seeds'][0]}-{validation['seeds'][1]}), "
          f"sim profile. Controllers: `{labels['fast']}` = the fast policy with the walk's range; `policy` = the "
          f"paper-range default policy (dribbling.policy m1_r1.npz, paper range); `constant-100` (paper range); "
          f"`{labels['const_walk']}` = constant at the walk's forward maximum (walk range).", "",
          "| scene | pushing | runs | success (%) | t_f (s) | faults (%) | failures |", "|" + "---|" * 7]
    for scene, entry in validation["scenes"].items():
        for lab, e in entry["controllers"].items():
            L.append(f"| {scene} | {lab} | {e['runs']} | {_ci(e['success'], 0, 100)} | {_ci(e['t_f_s'])} | "
                     f"{_ci(e['faults_pct'])} | {', '.join(e['failures']) or '–'} |")
    L += ["", "Dribbling times t_f of scenes 1-3 (mean over successful runs, s):", "",
          "| pushing | " + " | ".join(validation["scenes"]) + " |", "|---|" + "---|" * len(validation["scenes"])]
    for lab in labels.values():
        L.append(f"| {lab} | " + " | ".join(_ci(validation['scenes'][s]['controllers'][lab]['t_f_s'])
                                          for s in validation["scenes"]) + " |")
    L += ["", "Pairwise (a − b): Δ t_f (s, Welch, successful runs), Δ faults (percentage points, Welch, per run), "
          "Δ success (%, Fisher):", "",
          "| scene | a − b | Δ t_f (s) | p | Δ faults (pp) | p | Δ success (%) | p | a better? |", "|" + "---|" * 9]
    for scene, s in v["scenes"].items():
        for key, name, flag in (("fast_vs_paper", f"{labels['fast']} − policy", s["faster_than_paper"]),
                                ("fast_vs_best_constant", f"{labels['fast']} − {s['best_constant']}",
                                 s["beats_best_constant"]),
                                ("walk_constant_vs_paper", f"{labels['const_walk']} − policy",
                                 s["walk_constant_beats_paper"]),
                                ("paper_vs_constant_100", "policy − constant-100", None)):
            c = s[key]
            L.append(f"| {scene} | {name} | {_d(c['t_f'])} | {fmt_p(c['t_f'].p)} | {_d(c['faults'])} | "
                     f"{fmt_p(c['faults'].p)} | {_d(c['success'], 0, 100)} | {fmt_p(c['success'].p)} | "
                     f"{'–' if flag is None else ('yes' if flag else 'no')} |")
    L += ["", "\"a better\": t_f significantly lower (p < 0.05) with neither significantly more faults nor a "
          "significantly lower success rate. The best constant of a scene: the lower mean time with a failed run "
          "counted at the scene's timeout. " + SIGNIFICANCE_NOTE, ""]
    L += ["## 4. Verdict", ""]
    per = [(scene, s) for scene, s in v["scenes"].items()]

    def how_many(key: str) -> str:
        k = sum(1 for _, s in per if s[key])
        return "in every scene" if k == len(per) else "in no scene" if k == 0 else f"in {k} of {len(per)} scenes"

    L.append("- Faster than the paper range at equal or fewer faults: " + (
        "**yes, in every scene**." if v["fast_beats_paper_everywhere"] else
        f"**{how_many('faster_than_paper')}** ("
        + "; ".join(f"{sc}: {'yes' if s['faster_than_paper'] else 'no'}, Δ t_f "
                                              f"{_d(s['fast_vs_paper']['t_f'])} s, Δ faults "
                                              f"{_d(s['fast_vs_paper']['faults'])} pp" for sc, s in per) + ")."))
    L.append("- Beats the best constant: " + (
        "**yes, in every scene**." if v["fast_beats_constants_everywhere"] else
        f"**{how_many('beats_best_constant')}** ("
        + "; ".join(f"{sc}: {'yes' if s['beats_best_constant'] else 'no'} against "
                                              f"{s['best_constant']}, Δ t_f "
                                              f"{_d(s['fast_vs_best_constant']['t_f'])} s"
                                              for sc, s in per) + ")."))
    L.append("- The walk's range itself (constant at the walk's maximum, walk range) against the paper-range "
             "policy: " + ("**faster in every scene** at no significant cost in faults or success." if
                           v["walk_constant_beats_paper_everywhere"] else
                           f"**better {how_many('walk_constant_beats_paper')}** (" + "; ".join(
                               f"{sc}: Δ t_f {_d(s['walk_constant_vs_paper']['t_f'])} s, Δ faults "
                               f"{_d(s['walk_constant_vs_paper']['faults'])} pp" for sc, s in per) + ")."))
    if v["walk_constant_beats_paper_everywhere"] and not v["fast_beats_paper_everywhere"]:
        slow = sum(1 for _, vx in shipped_greedy if vx <= 100.0)
        L.append(f"- So the range pays, and the learned fast policy does not use it: trained in the kinematic model "
                 f"(section 1), whose contact law over-kicks above ≈ 60 mm/s, it pushes at ≤ 100 mm/s in {slow} of "
                 f"its {len(shipped_greedy)} visited ρ-states (section 2). Training M1-fast where the contact is "
                 f"valid (pybullet, `--sim pybullet`) is the next step.")
    L += ["", "## 5. The default of `behaviour.speed_range`", "",
          "Rule (fixed before the runs): switch the default to `walk` (with the fast policy) only if the fast "
          "pairing is clearly better, i.e. better than the paper-range policy in every scene by the rule above. "
          + ("It is: the default becomes `walk` with `dribbling.policy: m1fast_r1.npz`." if v["clearly_better"]
             else "It is not, so the default stays `paper` (the fast pairing is `--scenario fast-walk`)."), ""]
    L += ["t_walk and % time increased are left out here: the reference walk runs at the configured range's "
          "maximum (paper: 100 mm/s), which is no reference for the walk's range; t_f is the comparison. "
          "faults = share of the run with ρ > 500 mm (ground truth), approach included.", ""]
    return "\n".join(L) + "\n"


def as_json(vmax: float, validation: dict, runs: dict) -> dict:
    labels = {"fast": "policy-m1fast_r1-walk", "paper": "policy", "const_paper": "constant-100",
              "const_walk": f"constant-{vmax:g}-walk"}
    v = verdict(validation["scenes"], labels, runs)
    out = {"walk_forward_max_mm_s": vmax, "labels": labels, "clearly_better": v["clearly_better"],
           "walk_constant_beats_paper_everywhere": v["walk_constant_beats_paper_everywhere"],
           "fast_beats_paper_everywhere": v["fast_beats_paper_everywhere"],
           "fast_beats_constants_everywhere": v["fast_beats_constants_everywhere"], "scenes": {}}
    for scene, s in v["scenes"].items():
        out["scenes"][scene] = {
            "best_constant": s["best_constant"], "faster_than_paper": s["faster_than_paper"],
            "beats_best_constant": s["beats_best_constant"],
            "walk_constant_beats_paper": s["walk_constant_beats_paper"],
            **{k: {m: s[k][m].as_dict() for m in ("t_f", "faults", "success")}
               for k in ("fast_vs_paper", "fast_vs_best_constant", "walk_constant_vs_paper",
                         "paper_vs_constant_100")},
            "t_f_s": {lab: validation["scenes"][scene]["controllers"][lab]["t_f_s"] for lab in labels.values()}}
    return out
