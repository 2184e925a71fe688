"""results/calibration.md from the files of the `calibration` results target (dribble/offline/results/
calibration_report.py): a miniature study made of fixture files (no simulator) gives the section-1 and section-2
tables, the measured verdict, no stale names, and one clear error when an input is missing; the target is
registered with its outputs; validate's summary carries the per-run figures the report compares."""

from __future__ import annotations

import json
import shutil

import pytest

from dribble.core.errors import DribbleError
from dribble.core.paths import PROJECT_ROOT
from dribble.offline.results import calibration_report as cr
from dribble.offline.stats import fmt_p, welch

STUDY = cr.Study(robot="acceptance_gap", fitted="fitted_acceptance_gap", pair_seeds=(11, 12), spread_seeds=(11, 12),
                 runs=4, seed_block=1)
#: the fixture's fitted values (the truth of acceptance_gap.yaml: 0.85, 100 ms, x2, 0.5 m/s^2); vy/vtheta at 1
FITTED = {"walk.speed_scale[0]": 0.86, "walk.speed_scale[1]": 0.99, "walk.speed_scale[2]": 1.0,
          "walk.request_latency_ms": 101.7, "walk.latency_ms[vx]": 104.0, "walk.latency_ms[vy]": 99.0,
          "walk.latency_ms[vtheta]": 101.0, "percept.ball_noise_scale": 2.01, "ball.deceleration_m_s2": 0.4998,
          "percept.latency_ms": 0.0}


def _fit(values: dict, scale: float = 1.0) -> dict:
    return {"values": {k: {"value": v * scale, "ci95": [v * scale * 0.98, v * scale * 1.02], "n": 100,
                           "residual_rms": 1.0} for k, v in values.items()},
            "not_identified": {"joint_offsets_deg": "not fitted"}}


def _validation(t_f: list, pct: list, pct_matched: list, t_walk: float) -> dict:
    n = len(t_f)
    entry = {"runs": n, "successes": sum(v is not None for v in t_f), "seeds": [1000 + i for i in range(n)],
             "t_walk_s": {"mean": t_walk, "ci95": [t_walk - 0.1, t_walk + 0.1], "n": n, "sd": 0.1},
             "t_f_per_run_s": t_f, "time_increased_per_run_pct": pct, "time_increased_matched_per_run_pct": pct_matched}
    return {"subject": "policy", "seed_block": 1, "scenes": {"scene1": {"controllers": {"policy": entry}}}}


NOMINAL = ([31.6, 31.8, 31.7, 31.9], [-3.6, -3.4, -3.5, -3.3], [1.0, 1.1, 0.9, 1.2])
PERTURBED = ([38.0, 38.2, 37.9, 38.1], [-1.2, -1.0, -1.4, -1.1], [2.0, 2.2, 2.1, 1.9])
COMPENSATED = ([31.9, 32.0, 31.8, 32.1], [-2.0, -1.9, -2.1, -1.8], [1.2, 1.3, 1.1, 1.4])


@pytest.fixture
def study_files(tmp_path):
    files = cr.StudyFiles(tmp_path / "work")
    files.work.mkdir()
    files.fit_pair.write_text(json.dumps(_fit(FITTED)))
    files.fit_nominal_walk.write_text(json.dumps(_fit(FITTED, 1.01)))
    for s in STUDY.spread_seeds:
        files.fit_single(s).write_text(json.dumps(_fit(FITTED, 1.0 + (s - 11) * 0.01)))
    for name in (STUDY.fitted, STUDY.tuned):
        shutil.copyfile(PROJECT_ROOT / "calibration" / "robots" / f"{name}.yaml", files.calibration(name))
    files.tune.write_text(json.dumps({
        "candidates": [{"gain": 1.0, "objective_s": 42.31, "runs": 3, "failures": 0, "scenes": {}},
                       {"gain": 1.5, "objective_s": 41.99, "runs": 3, "failures": 1, "scenes": {}}],
        "best_gain": 1.5, "best_objective_s": 41.99, "seed": 7, "runs": 1, "scenes": ["1", "2", "3"],
        "failure_penalty_s": 60.0}))
    for cond, (t_f, pct, matched) in zip(cr.CONDITIONS, (NOMINAL, PERTURBED, COMPENSATED)):
        files.validation(cond).write_text(json.dumps(_validation(t_f, pct, matched, 32.9)))
    return files


def test_report_tables_verdict_and_current_names(study_files):
    md, summary = cr.report(STUDY, study_files)
    # section 1: the known truth against the fitted values, with the tolerance check of fit.yaml
    assert "| walk speed scale vx | 0.850 | 0.860 | 0.843–0.877 | +1.2 % | yes (±10 %) |" in md
    assert "| ball deceleration | 0.500 m/s² | 0.500 m/s² |" in md
    assert summary["all_within_tolerance"] is True
    assert summary["recovery"]["walk.request_latency_ms"]["within_tolerance"] is True
    assert summary["fitted_same_as_shipped"] is True and summary["tuned_same_as_shipped"] is True
    assert "Seeds 11, 12: each robot log" in md
    # the tuning grid, best gain in bold, its own seed block (7000..7000) named
    assert "| FLC gain scale | 1 | **1.5** |" in md and "| failed runs | 0/3 | 1/3 |" in md
    assert "noise seeds\n   7000–7000 (tune-compensation's own seed block 7" in md
    # section 2: every condition with its CI, the differences with Welch p computed from the per-run lists
    assert "| nominal | nominal simulator (`--profile sim`) | plain | 4/4 | 31.8 [" in md
    assert ("| perturbed | `acceptance_gap` played by the simulator "
            "(`--profile calibration/robots/acceptance_gap.yaml`) | plain | 4/4 | 38.0 [") in md
    p = welch(COMPENSATED[1], PERTURBED[1]).p
    assert "| % time increased (paper) | -0.77 [" in md and f"| {fmt_p(p)} |" in md
    assert summary["comparisons"]["time_increased_pct"]["compensated_vs_perturbed"]["p"] == pytest.approx(p)
    assert summary["conditions"]["compensated"]["t_f_s"]["mean"] == pytest.approx(31.95)
    assert summary["verdict"] == {"metric": "time_increased_pct", "compensated_closer_to_nominal": True,
                                  "why": "nearer the nominal mean, and the change from perturbed is significant"}
    assert "compensated closer to nominal:\nyes**" in md
    assert "seed block\n1 (noise and start-jitter seeds 1000–1003)" in md
    # today's layout only
    for stale in ("robot_defaults.yaml", "compensation.calibration_file", "calibration/compensate_",
                  "calibration/acceptance_gap.yaml", "calibration/fitted_"):
        assert stale not in md
    assert "--robot NAME" in md and "calibration/experiments/" in md
    json.dumps(summary, allow_nan=False)        # the JSON summary is strict JSON


def test_verdict_is_measured_not_asserted():
    nominal, perturbed = [-3.6, -3.4, -3.5, -3.3], [-1.2, -1.0, -1.4, -1.1]
    assert cr.closer_verdict(nominal, perturbed, [-2.0, -1.9, -2.1, -1.8])["closer"] is True
    farther = cr.closer_verdict(nominal, perturbed, [-0.5, -0.4, -0.6, -0.3])
    assert farther["closer"] is False and farther["why"].startswith("not nearer")
    noisy = cr.closer_verdict(nominal, perturbed, [-6.0, 2.0, -4.0, 3.0])   # mean -1.25: nearer, but spread
    assert noisy["nearer_nominal_mean"] is True and noisy["closer"] is False and "not significant" in noisy["why"]
    few = cr.closer_verdict(nominal, perturbed, [-3.0])
    assert few["closer"] is False and "too few runs" in few["why"]


def test_a_missing_or_old_input_is_one_clear_error(study_files):
    study_files.validation("compensated").unlink()
    with pytest.raises(DribbleError, match=r"validate-compensated\.json is missing .*--only calibration"):
        cr.report(STUDY, study_files)
    study_files.validation("compensated").write_text(json.dumps({"subject": "policy", "scenes": {"scene1": {
        "controllers": {"policy": {"t_f_per_run_s": [1.0, 2.0]}}}}}))
    with pytest.raises(DribbleError, match="no per-run list 'time_increased_per_run_pct'"):
        cr.report(STUDY, study_files)
    study_files.validation("compensated").write_text("{not json")
    with pytest.raises(DribbleError, match="not readable JSON"):
        cr.report(STUDY, study_files)
    study_files.calibration(STUDY.tuned).unlink()
    with pytest.raises(DribbleError, match="fitted_acceptance_gap_tuned.yaml is missing"):
        cr.report(STUDY, study_files)


def test_a_fit_that_differs_from_the_shipped_file_says_so(study_files):
    path = study_files.calibration(STUDY.fitted)
    path.write_text(path.read_text().replace("request_latency_ms: 101.7", "request_latency_ms: 90.0"))
    md, summary = cr.report(STUDY, study_files)
    assert summary["fitted_same_as_shipped"] is False
    assert "**Differs** from the shipped `calibration/robots/fitted_acceptance_gap.yaml`: this run vx scale" in md


def test_the_target_is_registered_with_its_outputs_and_conditions():
    from dribble.offline.results import campaign, targets
    registered = campaign.load_targets()
    t = registered["calibration"]
    assert t.outputs == ("calibration.md", "calibration.json") and t.pybullet and 0 < t.minutes <= 25
    ship = registered["fitted_calibration"]           # ships the fitted files, like default_policy the policy
    assert ship.depends == ("calibration",) and ship.outputs == ("fitted_calibration.md",)
    study = targets.CALIBRATION_STUDY
    assert study.seed_block == targets.VALIDATION_SEED_BLOCK and study.runs >= 20
    files = cr.StudyFiles(PROJECT_ROOT / "w")
    assert cr.condition_options(study, files, "nominal") == ("--profile", "sim")
    assert cr.condition_options(study, files, "compensated") == (
        "--profile", "calibration/robots/acceptance_gap.yaml", "--config", str(files.calibration(study.tuned)))
    with pytest.raises(DribbleError, match="unknown condition"):
        cr.condition_options(study, files, "nope")


def test_validate_summary_lists_time_increased_per_run():
    from dribble.offline.validation import controller_summary
    trace = [[0.0, -2000.0, 0.0], [30.0, 3000.0, 0.0]]
    walks = {1: {"reason": "reached", "t_walk_s": 30.0, "trace": trace}, 2: {"reason": "reached", "t_walk_s": 30.0,
                                                                            "trace": trace}}
    runs = [{"seed": 1, "success": True, "reason": "goal", "time_s": 33.0, "robot_final_x_mm": 3000.0,
             "faults_pct": 0.0},
            {"seed": 2, "success": False, "reason": "timeout", "time_s": 90.0, "robot_final_x_mm": 0.0,
             "faults_pct": 5.0}]
    s = controller_summary(runs, walks, 90.0)
    assert s["time_increased_per_run_pct"] == [pytest.approx(10.0), None]
    assert s["time_increased_matched_per_run_pct"] == [pytest.approx(10.0), None]
    assert s["t_f_per_run_s"] == [33.0, None]
