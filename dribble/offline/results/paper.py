"""results/paper_comparison.md and results/validation.md, generated from the published results (summary JSON
files in results/), so they are re-made with them and cannot go stale.

Each claim of the paper (paper-reconstruction.md §8; the issue's list) is set against our figure in the kinematic
model and in pybullet with its 95 % interval, and gets a verdict by a rule stated beside it:

- **reproduced** — our interval overlaps the paper's stated range (the range is given in the rule) and, for a
  claimed difference, excludes "no difference";
- **not reproduced** — it does not (the row shows why: outside the range, or no significant difference);
- **different** — the comparison cannot be like for like, for the stated reason (e.g. no physical robot here).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Optional

from dribble.offline.stats import MeanCI, bootstrap_ratio, mean_ci, welch

SOURCES = {"kin": "ball_pushing_kinematic.json", "kin_ball_out": "ball_pushing_kinematic_ball_out.json",
           "pyb": "ball_pushing_pybullet.json", "val_sim": "validation_sim/summary.json",
           "val_robot": "validation_robot_like/summary.json", "flc": "flc_tuning.json"}
TARGET_OF = {"kin": "ball_pushing_kinematic", "kin_ball_out": "ball_pushing_kinematic_ball_out",
             "pyb": "ball_pushing_pybullet", "val_sim": "validation_sim", "val_robot": "validation_robot_like",
             "flc": "flc_tuning"}


def _load(results: Path) -> dict:
    out = {}
    for k, rel in SOURCES.items():
        p = results / rel
        out[k] = json.loads(p.read_text()) if p.is_file() else None
    return out


def _ci(c: Optional[MeanCI], digits: int = 1, scale: float = 1.0, unit: str = "") -> str:
    if c is None or c.n == 0 or not math.isfinite(c.mean):
        return "–"
    s = f"{c.mean * scale:.{digits}f}"
    if math.isfinite(c.lo) and math.isfinite(c.hi):
        s += f" [{c.lo * scale:.{digits}f}, {c.hi * scale:.{digits}f}]"
    return s + unit


def _from(d: Optional[dict]) -> Optional[MeanCI]:
    if not d or d.get("mean") is None:
        return None
    lo, hi = d["ci95"]
    nan = float("nan")
    return MeanCI(d["mean"], nan if lo is None else lo, nan if hi is None else hi, d["n"],
                  nan if d["sd"] is None else d["sd"])


def _overlaps(c: Optional[MeanCI], lo: float, hi: float) -> Optional[bool]:
    if c is None or not math.isfinite(c.mean):
        return None
    a, b = (c.lo, c.hi) if math.isfinite(c.lo) and math.isfinite(c.hi) else (c.mean, c.mean)
    return a <= hi and b >= lo


def _verdict(ok: Optional[bool], missing: str = "") -> str:
    if ok is None:
        return f"– ({missing})" if missing else "–"
    return "reproduced" if ok else "not reproduced"


def _missing(key: str, data: Optional[dict] = None) -> str:
    """Why a claim has no figure: the results file is not made, or it is made without the combinations needed."""
    if data is not None:
        return (f"{TARGET_OF[key]} trains only {', '.join(data['combos'])}: this claim needs the other "
                "combinations")
    return f"not made: `dribble results --only {TARGET_OF[key]}`"


def _combo(data: Optional[dict], combo: str) -> Optional[dict]:
    return None if data is None else data["combos"].get(combo)


def _conv_runs(e: dict) -> list[float]:
    return [float(c) for c in e["convergence"]["per_run"] if c is not None]


# -- the claims -------------------------------------------------------------------------------------------------

def claim_m1_converges(data: Optional[dict], key: str) -> tuple[str, str]:
    """M1 converges in about 50 episodes (either reward). Rule: the per-run convergence interval overlaps
    [35, 65] episodes (±30 %) for both rewards, and every run converged."""
    if data is None:
        return "–", _verdict(None, _missing(key))
    parts, oks = [], []
    for combo in ("M1-R1", "M1-R2"):
        e = _combo(data, combo)
        if e is None:
            continue
        c = e["convergence"]
        ci = _from(c["per_run_ci"])
        parts.append(f"{combo}: {_ci(ci, 0)} ({c['per_run_converged']}/{e['runs']} runs converged; mean curve "
                     f"{c['mean_curve_episode'] or 'not converged'}; ε0/20 at episode "
                     f"{c['epsilon_decayed_episode']:g})")
        oks.append(bool(_overlaps(ci, 35, 65)) and c["per_run_converged"] == e["runs"])
        n = e["episodes"]
    text = "; ".join(parts)
    if n <= 65:
        return text, f"different: runs of {n} episodes cannot show convergence at ≈ 50 episodes"
    return text, _verdict(all(oks) if oks else None)


def claim_m2r1_slower(data: Optional[dict], key: str) -> tuple[str, str]:
    """M2-R1 converges about 75 % slower than M1-R1. Rule: the bootstrap interval of the ratio of mean per-run
    convergence episodes overlaps [1.5, 2.0] and lies above 1."""
    a, b = _combo(data, "M2-R1"), _combo(data, "M1-R1")
    if a is None or b is None:
        return "–", _verdict(None, _missing(key, data))
    ra, rb = _conv_runs(a), _conv_runs(b)
    if not ra or not rb:
        return (f"M2-R1 {len(ra)}/{a['runs']}, M1-R1 {len(rb)}/{b['runs']} runs converged"), "not reproduced"
    r = bootstrap_ratio(ra, rb)
    text = (f"ratio {_ci(r, 2)} (M2-R1 {_ci(mean_ci(ra), 0)}, M1-R1 {_ci(mean_ci(rb), 0)} episodes; converged runs "
            f"only: {len(ra)}/{a['runs']}, {len(rb)}/{b['runs']})")
    if a["episodes"] <= 100:
        return text, f"different: runs of {a['episodes']} episodes are too short to compare convergence"
    return text, _verdict(bool(_overlaps(r, 1.5, 2.0)) and r.lo > 1.0)


def claim_m2r1_better(data: Optional[dict], key: str) -> tuple[str, str]:
    """M2-R1 ends about 10 % better than M1-R1. Rule: 1 − F(M2-R1)/F(M1-R1) of the greedy held-out F has an
    interval overlapping [5 %, 15 %] and excluding 0."""
    a, b = _combo(data, "M2-R1"), _combo(data, "M1-R1")
    if a is None or b is None or "eval" not in a or "eval" not in b:
        return "–", _verdict(None, _missing(key, data))
    r = bootstrap_ratio(a["eval"]["per_run_fitness"], b["eval"]["per_run_fitness"])
    imp = MeanCI(1 - r.mean, 1 - r.hi, 1 - r.lo, r.n, r.sd)
    text = (f"{_ci(imp, 0, 100, ' %')} better (F {a['eval']['fitness']['mean']:.0f} vs "
            f"{b['eval']['fitness']['mean']:.0f})")
    return text, _verdict(bool(_overlaps(imp, 0.05, 0.15)) and imp.lo > 0)


def claim_m1_slower_than_m2(data: Optional[dict], key: str) -> tuple[str, str]:
    """M1 dribbles 15–20 % slower than M2. Rule: for both rewards t(M1)/t(M2) − 1 of the greedy held-out episode
    time has an interval overlapping [15 %, 20 %] and excluding 0."""
    if data is None:
        return "–", _verdict(None, _missing(key))
    parts, oks = [], []
    for r in ("R1", "R2"):
        a, b = _combo(data, f"M1-{r}"), _combo(data, f"M2-{r}")
        if a is None or b is None or "eval" not in a or "eval" not in b:
            continue
        ta = _per_run(a, "time_s")
        tb = _per_run(b, "time_s")
        q = bootstrap_ratio(ta, tb)
        slower = MeanCI(q.mean - 1, q.lo - 1, q.hi - 1, q.n, q.sd)
        parts.append(f"{r}: {_ci(slower, 0, 100, ' %')}")
        oks.append(bool(_overlaps(slower, 0.15, 0.20)) and slower.lo > 0)
    return "; ".join(parts) or "–", _verdict(all(oks) if oks else None, _missing(key, data) if not oks else "")


def _per_run(e: dict, key: str) -> list[float]:
    """Per-run means of an index over the greedy evaluation episodes."""
    return e["eval"][f"per_run_{key}"]


def claim_m1r1_faults(data: Optional[dict], key: str) -> tuple[str, str]:
    """M1-R1 has about half the fault time of the other three. Rule: faults(M1-R1) / mean faults(others), greedy
    held-out, has an interval overlapping [0.35, 0.65] and lying below 1."""
    if data is None or any(_combo(data, c) is None or "eval" not in _combo(data, c) for c in
                           ("M1-R1", "M1-R2", "M2-R1", "M2-R2")):
        return "–", _verdict(None, _missing(key, data))
    a = _per_run(_combo(data, "M1-R1"), "faults_pct")
    others = [v for c in ("M1-R2", "M2-R1", "M2-R2") for v in _per_run(_combo(data, c), "faults_pct")]
    if not others or sum(others) == 0.0:
        return (f"M1-R1 {sum(a) / len(a):.1f} %, others 0 %"), "different: the others have no faults to halve"
    r = bootstrap_ratio(a, others)
    return (f"ratio {_ci(r, 2)} (M1-R1 {sum(a) / len(a):.1f} %, others {sum(others) / len(others):.1f} % of the "
            "time)"), _verdict(bool(_overlaps(r, 0.35, 0.65)) and r.hi < 1.0)


def claim_push_speed(data: Optional[dict], key: str) -> tuple[str, str]:
    """The learned M1 policy has its minimum, ≈ 40 mm/s, at a biased ρ (≈ 100–150 mm, reconstruction §8). Rule:
    the per-run minimum speed's interval overlaps [30, 50] mm/s and that of its ρ overlaps [100, 150] mm."""
    e = _combo(data, "M1-R1")
    if e is None or not e.get("policy"):
        return "–", _verdict(None, _missing(key, data))
    p = e["policy"]
    vmin, rho = _from(p["min_vx_mm_s"]), _from(p["rho_at_min_mm"])
    text = f"minimum {_ci(vmin, 0)} mm/s at ρ {_ci(rho, 0)} mm (M1-R1, per run)"
    ok = bool(_overlaps(vmin, 30, 50)) and bool(_overlaps(rho, 100, 150))
    if not ok and data is not None and "constant-100" in data.get("baselines", {}):
        faults = data["baselines"]["constant-100"]["eval"]["faults_pct"]["mean"]
        if faults is not None and faults < 1.0:
            return text, (f"different: pushing at full speed never loses the ball here (constant 100 mm/s: "
                          f"{faults:.1f} % faults), so R1 rewards speed near the ball too")
    return text, _verdict(ok)


def claim_scene1_time_increased(val: Optional[dict], key: str) -> tuple[str, str]:
    """Scene 1 on the physical NAO: % time increased 38 % with t_walk ≈ 33 s."""
    if val is None:
        return "–", _verdict(None, _missing(key))
    e = val["scenes"]["scene1"]["controllers"][val["subject"]]
    text = (f"% time increased {_ci(_from(e['time_increased_pct']))} (paper's reading), "
            f"{_ci(_from(e['time_increased_matched_pct']))} (matched endpoints); t_walk {_ci(_from(e['t_walk_s']))} s")
    return text, ("different: a simulated robot, not the physical NAO; and t_walk ≈ 33 s holds by construction "
                  "(the reconstructed scene coordinates were chosen to give a 3.3 m path)")


def claim_sim_better(sim: Optional[dict], robot: Optional[dict]) -> tuple[str, str]:
    """Simulation is better than the robot, especially in scene 3. Rule (simulation against the robot-like
    profile): t_f significantly shorter in simulation in every scene (Welch p < 0.05), with the largest relative
    gap in scene 3."""
    if sim is None or robot is None:
        return "–", _verdict(None, _missing("val_sim" if sim is None else "val_robot"))
    parts, sig, gaps = [], [], {}
    for name in sim["scenes"]:
        if name not in robot["scenes"]:
            continue
        a = [v for v in sim["scenes"][name]["controllers"][sim["subject"]]["t_f_per_run_s"] if v is not None]
        b = [v for v in robot["scenes"][name]["controllers"][robot["subject"]]["t_f_per_run_s"] if v is not None]
        d = welch(b, a)
        gaps[name] = d.diff / (sum(a) / len(a)) if a else float("nan")
        sig.append(d.significant and d.diff > 0)
        parts.append(f"{name}: robot-like {d.diff:+.1f} s [{d.lo:+.1f}, {d.hi:+.1f}] ({100 * gaps[name]:+.0f} %)")
    largest = max(gaps, key=lambda k: gaps[k]) if gaps else None
    ok = bool(sig) and all(sig) and largest == "scene3"
    note = f"; largest gap: {largest}" if largest else ""
    return "; ".join(parts) + note, (_verdict(ok) + " (the robot-like profile stands in for the physical NAO: "
                                     "different in kind)")


def learned_vs_baseline(data: dict, val: dict) -> list[str]:
    rows = []
    for key, label in (("kin", "kinematic training"), ("kin_ball_out", "kinematic training, ball-out ending"),
                       ("pyb", "pybullet training")):
        d = data[key]
        if d is None or not d.get("best_constant"):
            continue
        for combo, e in d["combos"].items():
            v = e.get("vs_best_constant", {}).get("eval_fitness")
            s = e.get("vs_best_constant", {}).get("eval_success")
            if v:
                rows.append(f"| {label} | {combo} vs {d['best_constant']} | ΔF {v['diff']:+.0f} "
                            f"[{_num(v['ci95'][0])}, {_num(v['ci95'][1])}], p {_p(v['p'])} | Δ success "
                            f"{100 * s['diff']:+.0f} %, p {_p(s['p'])} |")
    for key, label in (("val_sim", "validation, sim"), ("val_robot", "validation, robot-like")):
        d = val[key]
        if d is None:
            continue
        for name, e in d["scenes"].items():
            c = e.get("subject_vs_best")
            if c:
                t, s = c["t_f"], c["success"]
                rows.append(f"| {label} | {name}: {d['subject']} vs {e['best_baseline']} | Δt_f {_num(t['diff'], 1)} s "
                            f"[{_num(t['ci95'][0], 1)}, {_num(t['ci95'][1], 1)}], p {_p(t['p'])} | Δ success "
                            f"{100 * s['diff']:+.0f} %, p {_p(s['p'])} |")
    return rows


def _num(v, digits: int = 0) -> str:
    return "–" if v is None else f"{v:+.{digits}f}"


def _p(p) -> str:
    return "–" if p is None else ("< 0.001" if p < 0.001 else f"{p:.3f}")


def paper_comparison_markdown(results: Path) -> str:
    d = _load(results)
    rows = [
        ("M1 converges in about 50 episodes (either reward)", claim_m1_converges(d["kin"], "kin"),
         claim_m1_converges(d["pyb"], "pyb"), claim_m1_converges.__doc__),
        ("M2-R1 converges about 75 % slower than M1-R1", claim_m2r1_slower(d["kin"], "kin"),
         claim_m2r1_slower(d["pyb"], "pyb"), claim_m2r1_slower.__doc__),
        ("M2-R1 ends about 10 % better than M1-R1", claim_m2r1_better(d["kin"], "kin"),
         claim_m2r1_better(d["pyb"], "pyb"), claim_m2r1_better.__doc__),
        ("M1 dribbles 15–20 % slower than M2", claim_m1_slower_than_m2(d["kin"], "kin"),
         claim_m1_slower_than_m2(d["pyb"], "pyb"), claim_m1_slower_than_m2.__doc__),
        ("M1-R1 has about half the faults of the other three", claim_m1r1_faults(d["kin"], "kin"),
         claim_m1r1_faults(d["pyb"], "pyb"), claim_m1r1_faults.__doc__),
        ("learned push speed ≈ 40 mm/s at a biased ρ", claim_push_speed(d["kin"], "kin"),
         claim_push_speed(d["pyb"], "pyb"), claim_push_speed.__doc__),
    ]
    lines = ["# The paper's claims against ours", "",
             "Each claim of Leottau, Celemin and Ruiz-del-Solar (RoboCup 2014) as reconstructed in "
             "paper-reconstruction.md §8, against this project in the kinematic model and in pybullet, with 95 % "
             "intervals (t-intervals over runs; ratios and percentages: seeded percentile bootstrap over runs; "
             "dribble/offline/stats.py). Training figures: the greedy policy of each run on its held-out evaluation "
             "seeds; convergence per run. Verdict rules are in the last column; the sources are the results files "
             "beside this one, made at the revisions their first lines state.", "",
             "## Ball pushing (training, paper §3.1, Figs. 4–5)", "",
             "| claim | ours, kinematic model | verdict | ours, pybullet | verdict | rule |",
             "|---|---|---|---|---|---|"]
    for claim, (kt, kv), (pt, pv), rule in rows:
        lines.append(f"| {claim} | {kt} | **{kv}** | {pt} | **{pv}** | {' '.join(rule.split())} |")
    if d["kin_ball_out"] is not None:
        lines += ["", "With a ball-out ending instead of the paper's episode (the ball leaving the field ends the "
                  "episode as a failure with the worst-case failure reward; `ball_pushing_kinematic_ball_out.md`):",
                  "", "| claim | ours, kinematic model, ball-out ending | verdict |", "|---|---|---|"]
        for claim, fn in (("M1 converges in about 50 episodes", claim_m1_converges),
                          ("M2-R1 converges about 75 % slower", claim_m2r1_slower),
                          ("M2-R1 ends about 10 % better", claim_m2r1_better),
                          ("M1 dribbles 15–20 % slower than M2", claim_m1_slower_than_m2),
                          ("M1-R1 has about half the faults", claim_m1r1_faults),
                          ("push speed ≈ 40 mm/s at a biased ρ", claim_push_speed)):
            t, v = fn(d["kin_ball_out"], "kin_ball_out")
            lines.append(f"| {claim} | {t} | **{v}** |")
    lines += ["", "## The dribbling engine (validation, paper §3.2, Table 5)", "",
              "| claim | ours, pybullet | verdict | rule |", "|---|---|---|---|"]
    for prof, key in (("sim", "val_sim"), ("robot-like", "val_robot")):
        t, v = claim_scene1_time_increased(d[key], key)
        lines.append(f"| scene 1 on the physical NAO: % time increased 38 % with t_walk ≈ 33 s | {prof}: {t} | "
                     f"**{v}** | paper 38 % and 33 s; ours in both readings of t_walk (validation.md) |")
    t, v = claim_sim_better(d["val_sim"], d["val_robot"])
    lines.append(f"| simulation better than the robot, especially in scene 3 | {t} | **{v}** | "
                 f"{' '.join(claim_sim_better.__doc__.split())} |")
    rows = learned_vs_baseline(d, d)
    if rows:
        lines += ["", "## Does the learned or tuned part beat the obvious controller?", "",
                  "Not a claim of the paper, but what each of its results needs: the learned pushing policy against "
                  "the best constant speed on the same seeds (training: greedy held-out F; validation: dribbling "
                  "time), learned minus baseline; Welch's t, Fisher's exact test for success.", "",
                  "| where | comparison | difference | success |", "|---|---|---|---|"] + rows
    f = d["flc"]
    if f is not None:
        lines += ["", "Tuned FLC against its best baseline on held-out scenes (flc_tuning.md):", ""]
        for sim, s in (f.get("significance") or {}).items():
            if s:
                lines.append(f"- {sim}: against {s['best']}, time to alignment {s['time']['diff']:+.1f} s (p "
                             f"{_p(s['time']['p'])}), F of Eq. (2) {s['fitness']['diff']:+.2f} s/m (p "
                             f"{_p(s['fitness']['p'])}).")
    missing = [TARGET_OF[k] for k, v in d.items() if v is None]
    if missing:
        lines += ["", "Not made yet (their rows say so): " + ", ".join(f"`{m}`" for m in missing) + "."]
    return "\n".join(lines) + "\n"


def validation_overview(results: Path) -> str:
    d = _load(results)
    lines = ["# Validation of the full dribbling engine (the paper's Table 5, in the simulator)", "",
             "Per profile the full tables (every pushing controller, both readings of t_walk, CIs and the subject "
             "against its best baseline) are in `validation_sim/validation.md` and "
             "`validation_robot_like/validation.md`; this page puts the two profiles side by side.", "",
             "| scene | profile | pushing | runs | success (%) | t_f (s) | % time increased (paper) | "
             "% time increased (matched) | faults (%) |", "|---|---|---|---|---|---|---|---|---|"]
    for key, prof in (("val_sim", "sim"), ("val_robot", "robot-like")):
        v = d[key]
        if v is None:
            lines.append(f"| – | {prof} | – | – | {_missing(key)} | | | | |")
            continue
        for name, e in v["scenes"].items():
            for lab, c in e["controllers"].items():
                lines.append(f"| {name} | {prof} | {lab} | {c['runs']} | {_ci(_from(c['success']), 0, 100)} | "
                             f"{_ci(_from(c['t_f_s']))} | {_ci(_from(c['time_increased_pct']))} | "
                             f"{_ci(_from(c['time_increased_matched_pct']))} | {_ci(_from(c['faults_pct']))} |")
    t, v = claim_sim_better(d["val_sim"], d["val_robot"])
    lines += ["", f"Robot-like against simulation, the subject's t_f (Welch): {t}.", ""]
    return "\n".join(lines) + "\n"
