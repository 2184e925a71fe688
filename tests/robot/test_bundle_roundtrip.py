"""dribble bundle: build -> verify -> inspect -> verified_bundle with the shipped policy, FLC and calibration."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import pytest

from behaviour.rl.policy import InterpolatedPolicy
from dribble.cli import main
from dribble.core.nao_model import JOINT_ORDER_VERSION
from dribble.offline.bundle_build import build_bundle
from dribble.robot.bundle import BundleError, verified_bundle, verify_bundle

ROOT = Path(__file__).resolve().parents[2]
POLICY = ROOT / "behaviour" / "rl" / "policies" / "m1_r1.npz"
FLC = ROOT / "behaviour" / "flc" / "tuned.yaml"
CAL = ROOT / "calibration" / "sim" / "sim_default.yaml"
VALIDATION = ROOT / "results" / "validation_sim" / "validation.csv"


def _sha(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def test_cli_round_trip(tmp_path, capsys):
    out = tmp_path / "m1.tar.gz"
    assert main(["bundle", "build", "--policy", str(POLICY), "--flc", str(FLC), "--calibration", str(CAL),
                 "--validation", str(VALIDATION), "-o", str(out), "--json"]) == 0
    built = json.loads(capsys.readouterr().out)
    manifest = built["manifest"]
    assert manifest["format_version"] == 1
    assert manifest["joint_order_version"] == JOINT_ORDER_VERSION
    assert manifest["git_revision"]
    assert {e["role"]: e["sha256"] for e in manifest["files"]} == {"policy": _sha(POLICY), "flc": _sha(FLC),
                                                                   "calibration": _sha(CAL)}
    assert manifest["policy"]["metadata"] == InterpolatedPolicy.load(POLICY).metadata
    rows = manifest["policy"]["validation"]["rows"]
    import csv
    with VALIDATION.open(newline="") as f:      # the published table: provenance `#` lines, then the CSV
        table = list(csv.DictReader(line for line in f if not line.startswith("#")))
    assert [(r["scene"], r["pushing"]) for r in rows] == [(r["scene"], r["pushing"]) for r in table]
    assert {r["scene"] for r in rows} == {"scene1", "scene2", "scene3"}
    assert [r["runs"] for r in rows] == [int(r["runs"]) for r in table]
    assert manifest["requires"]["python"] and "numpy" in manifest["requires"]["packages"]

    assert main(["bundle", "verify", str(out), "--json"]) == 0
    verified = json.loads(capsys.readouterr().out)
    assert verified["ok"] is True and verified["files"] == 3

    assert main(["bundle", "inspect", str(out)]) == 0
    text = capsys.readouterr().out
    assert "policy/m1_r1.npz" in text and JOINT_ORDER_VERSION in text and "scene3" in text

    assert main(["bundle", "inspect", str(out), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["manifest"] == manifest

    files = verified_bundle(out, tmp_path / "work")
    assert files.policy == (tmp_path / "work" / "policy" / "m1_r1.npz").resolve()
    assert _sha(files.policy) == _sha(POLICY) and _sha(files.flc) == _sha(FLC) and _sha(files.calibration) == _sha(CAL)
    assert files.manifest == manifest
    assert InterpolatedPolicy.load(files.policy).metadata["model"] == "M1"
    assert sorted(p.relative_to(tmp_path / "work").as_posix() for p in (tmp_path / "work").rglob("*")
                  if p.is_file()) == ["calibration/sim_default.yaml", "flc/tuned.yaml", "manifest.json",
                                      "policy/m1_r1.npz"]


def test_build_is_reproducible_and_calibration_optional(tmp_path):
    a, b = tmp_path / "a.tar.gz", tmp_path / "b.tar.gz"
    build_bundle(a, POLICY, FLC)
    build_bundle(b, POLICY, FLC)
    assert a.read_bytes() == b.read_bytes()
    assert verify_bundle(a).manifest["policy"]["validation"] is None
    files = verified_bundle(a, tmp_path / "w")
    assert files.calibration is None


def test_build_refusals(tmp_path, capsys):
    with pytest.raises(BundleError, match="must end in .tar.gz"):
        build_bundle(tmp_path / "x.zip", POLICY, FLC)
    with pytest.raises(BundleError, match="file not found \\(--flc\\)"):
        build_bundle(tmp_path / "x.tar.gz", POLICY, tmp_path / "missing.yaml")
    with pytest.raises(Exception, match="not a policy file"):
        build_bundle(tmp_path / "x.tar.gz", FLC, FLC)
    build_bundle(tmp_path / "x.tar.gz", POLICY, FLC)
    assert main(["bundle", "build", "--policy", str(POLICY), "--flc", str(FLC), "-o", str(tmp_path / "x.tar.gz")]) == 2
    assert "exists already" in capsys.readouterr().err


def test_target_folder_must_be_empty(tmp_path):
    out = tmp_path / "b.tar.gz"
    build_bundle(out, POLICY, FLC)
    work = tmp_path / "work"
    work.mkdir()
    (work / "keep.txt").write_text("mine")
    with pytest.raises(BundleError, match="not empty"):
        verified_bundle(out, work)
    assert [p.name for p in work.iterdir()] == ["keep.txt"]


def test_a_validation_table_with_provenance_lines_reads_and_a_ragged_one_is_one_clear_error(tmp_path):
    from dribble.offline.bundle_build import BundleError, read_validation
    good = tmp_path / "v.csv"
    good.write_text("# revision: abc\n# command: dribble validate\nscene,runs,t_f_mean_s\nscene1,25,31.9\n")
    assert read_validation(good)["rows"] == [{"scene": "scene1", "runs": 25, "t_f_mean_s": 31.9}]
    bad = tmp_path / "bad.csv"
    bad.write_text("scene,runs,t_f_mean_s\nscene1,25\n")
    with pytest.raises(BundleError, match="row 2 has another number of columns"):
        read_validation(bad)
