"""`dribble run` on the in-memory robot and against fake-lola; `--bundle` errors."""

from __future__ import annotations

import json
import subprocess
import sys

from tests.support.lola import FakeLolaProcess


def _dribble(*args, timeout=60):
    return subprocess.run([sys.executable, "-m", "dribble.cli", *args], capture_output=True, timeout=timeout)


def test_run_memory_stand_json():
    r = _dribble("run", "--backend", "memory", "--cognition", "look_around", "--frames", "200", "--json")
    assert r.returncode == 0, r.stderr.decode()
    out = json.loads(r.stdout.decode())          # exactly one JSON object
    assert out["backend"] == "memory" and out["clock"] == "lockstep" and out["stopped_by"] == "frames"
    assert out["motion_frames"] >= 200 and out["final_safe"] is True
    assert out["final_posture"] == "rest (stiffness released)"   # it sat down and released stiffness at stop
    assert set(out["motion_timing"]) >= {"p50_us", "p99_us", "max_us", "deadline_misses", "late_frames"}
    assert [e["source"] for e in out["safety_events"]] == ["lifecycle"]


def test_run_lola_against_fake_lola_with_record(tmp_path):
    sock = tmp_path / "robocup"
    server = FakeLolaProcess(sock, frames=2000)
    log = tmp_path / "run.mcap"
    r = _dribble("run", "--backend", "lola", "--lola-socket", str(sock), "--cognition", "look_around", "--frames",
                 "120", "--record", str(log), "--json")
    server.stop()
    assert r.returncode == 0, r.stderr.decode()
    out = json.loads(r.stdout.decode())
    assert out["clock"] == "realtime" and out["motion_frames"] >= 120 and out["final_safe"] is True
    assert out["backend_stats"]["frames"] >= 120 and out["backend_stats"].get("bad_malformed", 0) == 0
    assert 10_000 < out["motion_timing"]["period_p50_us"] < 14_000          # paced by LoLA's 12 ms
    assert log.stat().st_size > 1000


def test_run_lola_without_server_is_one_clear_error(tmp_path):
    r = _dribble("run", "--backend", "lola", "--lola-socket", str(tmp_path / "none"), "--frames", "10",
                 "--config", str(_fast_connect(tmp_path)))
    assert r.returncode == 2
    assert b"cannot connect to LoLA" in r.stderr and b"Traceback" not in r.stderr


def test_run_bundle_missing_file_is_a_clear_error(tmp_path):
    r = _dribble("run", "--backend", "memory", "--frames", "10", "--bundle", str(tmp_path / "nope.tar.gz"))
    assert r.returncode == 2 and b"Traceback" not in r.stderr
    assert b"dribble: error:" in r.stderr


def _fast_connect(tmp_path):
    p = tmp_path / "fast.yaml"
    p.write_text("backend:\n  lola:\n    connect_timeout_ms: 100.0\n")
    return p


def test_run_lola_sigterm_stops_in_a_safe_stand(tmp_path):
    import signal
    import time
    sock = tmp_path / "robocup"
    server = FakeLolaProcess(sock, frames=5000)
    proc = subprocess.Popen([sys.executable, "-m", "dribble.cli", "run", "--backend", "lola", "--lola-socket",
                             str(sock), "--cognition", "look_around", "--duration", "30", "--json"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    first = proc.stderr.readline().decode()   # the stack is built and the signal handlers are in place
    assert first.startswith("dribble run: stack built"), first
    time.sleep(1.5)                             # it runs (a signal during start-up is tested in tests/cli)
    proc.send_signal(signal.SIGTERM)
    out, err = proc.communicate(timeout=20)
    server.stop()
    assert proc.returncode == 130, first + err.decode()
    d = json.loads(out.decode())
    assert d["stopped_by"] == "signal" and d["final_safe"] is True and d["motion_frames"] > 10


def test_run_with_percept_socket_receives_ball_percepts(tmp_path):
    import socket
    import time
    path = tmp_path / "percepts"
    cfg = tmp_path / "p.yaml"
    cfg.write_text(f"backend:\n  percept_socket:\n    socket_path: {path}\n")
    proc = subprocess.Popen([sys.executable, "-m", "dribble.cli", "run", "--backend", "memory", "--clock",
                             "realtime", "--percepts", "socket", "--config", str(cfg), "--duration", "3", "--json"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    tx = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
    tx.setblocking(False)
    sent = 0
    t_end = time.monotonic() + 2.5
    while time.monotonic() < t_end:
        try:
            tx.sendto(json.dumps({"type": "ball", "t_ns": time.monotonic_ns(), "x": 600.0, "y": 0.0,
                                  "distance_std": 20.0}).encode(), str(path))
            tx.sendto(b"{broken", str(path))
            sent += 1
        except OSError:  # not bound yet, or queue full
            pass
        time.sleep(0.03)
    tx.close()
    out, err = proc.communicate(timeout=20)
    assert proc.returncode == 0, err.decode()
    st = json.loads(out.decode())["percept_stats"]
    assert sent > 10 and st.get("ball", 0) > 10 and st.get("malformed", 0) > 10
