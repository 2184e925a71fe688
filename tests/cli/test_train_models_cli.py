"""`dribble train --model`: the choices come from the MDP file, and a fast model asks for the walk's range."""

import subprocess
import sys

from behaviour.rl.models import model_names
from dribble.cli import build_parser


def test_model_choices_are_the_mdp_file_models():
    parser = build_parser()
    sub = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    model = next(a for a in sub.choices["train"]._actions if a.dest == "model")
    assert tuple(model.choices) == model_names() and "M1-fast" in model.choices and "M2-fast" in model.choices


def test_fast_model_with_the_paper_range_is_one_clear_error(tmp_path):
    p = subprocess.run([sys.executable, "-m", "dribble.cli", "train", "--model", "M1-fast", "--episodes", "1",
                        "--runs", "1", "--out", str(tmp_path / "t"), "--no-baselines", "--workers", "1"],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode != 0 and "Traceback" not in p.stderr
    assert "needs behaviour.speed_range: walk" in p.stderr and "--scenario fast-walk" in p.stderr
    assert not (tmp_path / "t").exists()


def test_fast_model_trains_with_the_walk_range(tmp_path):
    out = tmp_path / "t"
    p = subprocess.run([sys.executable, "-m", "dribble.cli", "train", "--model", "M1-fast", "--scenario",
                        "fast-walk", "--episodes", "2", "--runs", "1", "--eval-episodes", "1", "--out", str(out),
                        "--no-baselines", "--workers", "1", "--no-progress"],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    assert "M1-fast-R1: 1 runs x 2 episodes" in p.stdout and (out / "M1-fast-R1" / "run00" / "q_table.npz").is_file()
