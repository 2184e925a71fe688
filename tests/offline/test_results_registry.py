"""`dribble results`: targets in dependency order, every published file carrying revision, commands and date,
the campaign resuming at the same revision and starting afresh at another, headline entries merged."""

import json

import pytest

from dribble.core.errors import DribbleError
from dribble.offline.results import campaign, registry
from dribble.offline.results.registry import Target, read_png_provenance, stamp


@pytest.fixture
def fake_targets(monkeypatch, tmp_path):
    calls = []

    def make_a(ctx):
        calls.append("a")
        (ctx.work / "a.md").write_text("# A\n")
        ctx.commands.append("dribble fake --a")
        ctx.publish(ctx.work / "a.md")
        ctx.headline("a_figure", {"metric": "m", "mean": 1.0})

    def make_b(ctx):
        calls.append("b")
        assert (ctx.results / "a.md").is_file()     # made after its dependency
        ctx.write("b.json", json.dumps({"x": 1}))

    targets = {"b": Target("b", make_b, ("b.json",), 0.1, False, "b", ("a",)),
               "a": Target("a", make_a, ("a.md",), 0.1, False, "a")}
    monkeypatch.setattr(registry, "TARGETS", targets)
    monkeypatch.setattr(campaign, "load_targets", lambda: targets)
    rev = {"value": "abc123"}
    monkeypatch.setattr(campaign, "code_revision", lambda: rev["value"])
    return targets, calls, rev, tmp_path / "results", tmp_path / "work"


def test_order_follows_dependencies_and_refuses_cycles(fake_targets):
    targets, *_ = fake_targets
    assert [t.name for t in campaign.ordered(targets, ["b", "a"])] == ["a", "b"]
    assert [t.name for t in campaign.ordered(targets, ["b"])] == ["b"]      # --only b reads a as published
    with pytest.raises(DribbleError, match="unknown results target"):
        campaign.ordered(targets, ["nope"])
    cyc = {"x": Target("x", None, (), 0, False, "", ("y",)), "y": Target("y", None, (), 0, False, "", ("x",))}
    with pytest.raises(DribbleError, match="cycle"):
        campaign.ordered(cyc, ["x", "y"])


def test_campaign_resumes_at_the_same_revision_and_redoes_at_another(fake_targets):
    _, calls, rev, results, work = fake_targets
    campaign.run(["a", "b"], workers=1, results=results, work_root=work)
    assert calls == ["a", "b"]
    text = (results / "a.md").read_text()
    assert text.startswith("> Made by `dribble results` (target `a`) at git revision `abc123` on ")
    assert "`dribble fake --a`" in text and text.endswith("# A\n")
    b = json.loads((results / "b.json").read_text())
    assert b["provenance"]["revision"] == "abc123" and b["x"] == 1
    hl = json.loads((results / "headline.json").read_text())["entries"]
    assert hl["a_figure"]["revision"] == "abc123" and hl["a_figure"]["target"] == "a"
    (work / "a" / "leftover").write_text("x")
    campaign.run(["a", "b"], workers=1, results=results, work_root=work)
    assert calls == ["a", "b"] and (work / "a" / "leftover").exists()   # nothing to redo at this revision
    rev["value"] = "def456"
    campaign.run(["a"], workers=1, results=results, work_root=work)
    assert calls == ["a", "b", "a"] and not (work / "a" / "leftover").exists()   # stale work wiped
    assert "`def456`" in (results / "a.md").read_text()
    assert campaign.State(work / "state.json").made_at("a") == "def456"
    campaign.run(["a"], workers=1, force=True, results=results, work_root=work)
    assert calls == ["a", "b", "a", "a"]


def test_every_file_kind_carries_its_provenance(tmp_path):
    prov = {"made_by": "dribble results", "target": "t", "revision": "r1", "date": "2027-01-01T00:00:00+00:00",
            "commands": ["dribble validate --runs 2"]}
    src = tmp_path / "x.csv"
    src.write_text("a,b\n1,2\n")
    stamp(src, tmp_path / "out.csv", prov)
    lines = (tmp_path / "out.csv").read_text().splitlines()
    assert "# revision: r1" in lines and "# command: dribble validate --runs 2" in lines and lines[-1] == "1,2"
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig = plt.figure()
    fig.savefig(tmp_path / "p.png")
    plt.close(fig)
    stamp(tmp_path / "p.png", tmp_path / "out.png", prov)
    meta = read_png_provenance(tmp_path / "out.png")
    assert meta["revision"] == "r1" and "dribble validate" in meta["commands"] and meta["date"] == prov["date"]


def test_the_registry_knows_every_headline_result():
    targets = campaign.load_targets()
    for name in ("ball_pushing_kinematic", "ball_pushing_pybullet", "validation_sim", "validation_robot_like",
                 "flc_tuning", "paper_comparison", "sim_walk_trials"):
        assert name in targets and targets[name].outputs and targets[name].minutes > 0
    assert set(targets["paper_comparison"].depends) <= set(targets)


def test_results_cli_lists_and_refuses_unknown_targets(capsys):
    from dribble.cli import main
    assert main(["results", "--list", "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert {t["name"] for t in info["targets"]} >= {"validation_sim", "paper_comparison"}
    assert main(["results", "--only", "nope"]) == 2
    assert "unknown results target(s) nope" in capsys.readouterr().err


def test_an_interrupted_campaign_interrupts_its_command_too(tmp_path):
    """Ctrl-C (or SIGTERM) of `dribble results` reaches the command it runs: the command stops (and cancels its
    sweep's workers) instead of being killed and leaving them computing."""
    import signal
    import subprocess
    import sys
    import time
    sock, pidfile = tmp_path / "lola.sock", tmp_path / "pid"
    probe = subprocess.Popen([sys.executable, "-m", "tests.support.results_interrupt", str(sock), str(pidfile)])
    deadline = time.monotonic() + 60
    while not sock.exists() and time.monotonic() < deadline:
        time.sleep(0.1)
    assert sock.exists(), "the command did not start"
    probe.send_signal(signal.SIGINT)
    assert probe.wait(timeout=60) == 130
    # the command shut down on its own (a killed fake-lola leaves its socket file behind) and nobody serves it
    assert not sock.exists()
