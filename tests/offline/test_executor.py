"""Executors (dribble/offline/executor): same bytes on local and Ray, retries, failures reported by name, Ctrl-C,
DE over both, Ray on loopback only, a cluster node with other code refused.

The Ray tests use a local Ray of 2 CPUs started by the executor (loopback only); they are skipped, with the
reason, only when Ray is not installed (it is in the test extra, so CI runs them)."""

from __future__ import annotations

import filecmp
import importlib.util
import io
import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from dribble.core.errors import DribbleError
from dribble.offline.executor import ExecutorError, RetryPolicy, TaskFailed, make_executor
from dribble.offline.executor.local import LocalExecutor
from dribble.offline.progress import Progress
from tests.support import executor_units as toy

ROOT = Path(__file__).resolve().parents[2]

_ENV_AT_IMPORT = dict(os.environ)
HAVE_RAY = importlib.util.find_spec("ray") is not None
needs_ray = pytest.mark.skipif(not HAVE_RAY, reason="ray is not installed (pip install 'nao-dribble[cluster]')")

EXECUTORS = ["local", pytest.param("ray", marks=needs_ray)]


@pytest.fixture(scope="module")
def ray_executor():
    """One local Ray of 2 CPUs for the module (start-up costs seconds)."""
    if not HAVE_RAY:
        pytest.skip("ray is not installed (pip install 'nao-dribble[cluster]')")
    ex = make_executor("ray", 2, policy=RetryPolicy(retries=2, no_retry=(toy.BadInput,)), progress=False)
    ex.start()
    yield ex
    ex.close()


@pytest.fixture
def local_executor():
    ex = LocalExecutor(2, policy=RetryPolicy(retries=2, no_retry=(toy.BadInput,)), progress=False)
    yield ex
    ex.close()


@pytest.fixture
def executor(request, local_executor):
    if request.param == "local":
        return local_executor
    return request.getfixturevalue("ray_executor")


def items(n: int, seed: int = 7) -> list[dict]:
    return [{"name": f"scene1-{seed * 1000 + i:06d}", "seed": seed * 1000 + i} for i in range(n)]


def same_tree(a: Path, b: Path) -> None:
    fa = sorted(p.relative_to(a) for p in a.rglob("*") if p.is_file())
    fb = sorted(p.relative_to(b) for p in b.rglob("*") if p.is_file())
    assert fa == fb and fa
    _, mismatch, errors = filecmp.cmpfiles(a, b, [str(p) for p in fa], shallow=False)
    assert not mismatch and not errors, mismatch


# -- same seeds, same bytes -------------------------------------------------------------------------------------

@needs_ray
def test_sweep_files_are_byte_identical_local_and_ray(tmp_path, local_executor, ray_executor):
    its = items(8)
    assert toy.sweep(local_executor, tmp_path / "local", its) == 8
    assert toy.sweep(ray_executor, tmp_path / "ray", its) == 8
    same_tree(tmp_path / "local", tmp_path / "ray")


@needs_ray
def test_sweep_interrupted_on_one_executor_resumes_on_the_other(tmp_path, local_executor, ray_executor):
    its = items(8, seed=3)
    toy.sweep(local_executor, tmp_path / "full", its)
    assert toy.sweep(local_executor, tmp_path / "mixed", its[:3]) == 3   # "interrupted" after 3 runs
    assert toy.sweep(ray_executor, tmp_path / "mixed", its) == 5         # resumed on Ray: only the missing 5
    assert toy.sweep(local_executor, tmp_path / "mixed", its) == 0
    same_tree(tmp_path / "full", tmp_path / "mixed")


def test_local_results_equal_a_plain_loop_in_this_process(tmp_path, local_executor):
    """The worker environment (one BLAS thread) is also what a single-threaded loop computes."""
    its = items(4, seed=11)
    got = dict(local_executor.map_unordered(toy.simulate, its, names=[i["name"] for i in its]))
    want = subprocess.run([sys.executable, "-c", (
        "import json, sys; from tests.support import executor_units as toy; "
        "print(json.dumps([toy.simulate(i) for i in json.loads(sys.argv[1])]))"),
        json.dumps(its)], capture_output=True, text=True, check=True, cwd=ROOT,
        env={**os.environ, "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}).stdout
    assert [got[i] for i in range(4)] == json.loads(want)


# -- retries ----------------------------------------------------------------------------------------------------

@pytest.mark.parametrize("executor", EXECUTORS, indirect=True)
@pytest.mark.parametrize("mode", ["raise", "kill"])
def test_a_unit_that_fails_once_is_retried_and_succeeds(tmp_path, executor, mode):
    its = [{"name": f"run{i}", "dir": str(tmp_path), "mode": mode if i == 1 else "none"} for i in range(3)]
    out = dict(executor.map_unordered(toy.flaky, its, names=[i["name"] for i in its]))
    assert sorted(out) == [0, 1, 2]
    assert out[1]["attempt"] == 2                       # ran twice: failed, then succeeded
    assert out[0]["attempt"] == out[2]["attempt"] == 1
    assert len(list((tmp_path / "run1").glob("attempt-*"))) == 2


@pytest.mark.parametrize("executor", EXECUTORS, indirect=True)
@pytest.mark.parametrize("mode,attempts,reason", [
    ("raise", 3, "ValueError: seed 5 is cursed (at support/executor_units.py:"), ("kill", 3, ""),
    ("bad-input", 1, "BadInput: scene u1 does not")])
def test_units_failing_for_good_are_reported_by_name_after_the_others_finished(tmp_path, executor, mode, attempts,
                                                                              reason):
    its = [{"name": f"u{i}", "seed": 4 + i, "dir": str(tmp_path), "mode": mode, "fail": i == 1} for i in range(4)]
    got = []
    with pytest.raises(TaskFailed) as err:
        for i, r in executor.map_unordered(toy.ok_or_fail, its, names=[i["name"] for i in its], label="toy"):
            got.append(i)
    assert sorted(got) == [0, 2, 3]                     # every other unit finished and came back
    (f,) = err.value.failures
    assert f.name == "u1" and f.attempts == attempts
    assert len(list((tmp_path / "u1").glob("attempt-*"))) == attempts
    msg = str(err.value)
    assert msg.startswith("toy: 1 of 4 tasks failed (3 finished; their results are kept):")
    assert "  u1: " in msg and reason in msg
    if mode == "kill":
        assert ("killed by SIGKILL" in msg) if executor.name == "local" else ("Ray task lost" in msg)
    assert "Traceback" not in msg


def test_fail_fast_stops_at_the_first_failure(tmp_path, local_executor):
    its = [{"name": f"u{i}", "seed": i, "dir": str(tmp_path), "mode": "bad-input", "fail": i == 0}
           for i in range(2)] + [{"name": f"slow{i}", "seconds": 30, "dir": str(tmp_path)} for i in range(2)]
    t = time.perf_counter()
    with pytest.raises(TaskFailed, match="u0"):
        list(local_executor.map_unordered(_mixed, its, names=[i["name"] for i in its], fail_fast=True))
    assert time.perf_counter() - t < 15


def _mixed(item):
    return toy.slow_unit(item) if "seconds" in item else toy.ok_or_fail(item)


def test_the_pool_works_again_after_a_failed_map(tmp_path, local_executor):
    bad = [{"name": "u0", "seed": 1, "dir": str(tmp_path), "mode": "kill", "fail": True}]
    with pytest.raises(TaskFailed):
        list(local_executor.map_unordered(toy.ok_or_fail, bad, names=["u0"], fail_fast=True))
    its = items(3)
    assert len(list(local_executor.map_unordered(toy.simulate, its, names=[i["name"] for i in its]))) == 3


# -- differential evolution -------------------------------------------------------------------------------------

def _de(workers):
    from scipy.optimize import differential_evolution
    return differential_evolution(toy.Rastrigin(0.7), [(-5.12, 5.12)] * 4, popsize=6, maxiter=6, rng=42,
                                  polish=False, updating="deferred", workers=workers, tol=0.0, atol=0.0)


@needs_ray
def test_differential_evolution_gives_identical_results_on_both_executors(local_executor, ray_executor):
    pytest.importorskip("scipy")
    serial = _de(map)
    loc = _de(local_executor.ordered_map("tune-flc"))
    ray = _de(ray_executor.ordered_map("tune-flc"))
    for r in (loc, ray):
        assert r.x.tobytes() == serial.x.tobytes() and r.fun == serial.fun and r.nfev == serial.nfev
        assert np.asarray(r.population_energies).tobytes() == np.asarray(serial.population_energies).tobytes()


def test_ordered_map_keeps_order_and_fails_fast(tmp_path, local_executor):
    m = local_executor.ordered_map("de")
    assert m(toy.Rastrigin(0.0), [np.zeros(3), np.ones(3)]) == [toy.Rastrigin(0.0)(np.zeros(3)),
                                                                  toy.Rastrigin(0.0)(np.ones(3))]
    its = [{"name": f"u{i}", "seed": i, "dir": str(tmp_path), "mode": "bad-input", "fail": i == 1} for i in range(3)]
    with pytest.raises(TaskFailed, match=r"de 2\.1: BadInput"):
        m(toy.ok_or_fail, its)


# -- Ctrl-C -----------------------------------------------------------------------------------------------------

def _descendants(pid: int) -> set[int]:
    children: dict[int, list[int]] = {}
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                ppid = int((d / "stat").read_text().rsplit(")", 1)[1].split()[1])
            except (OSError, IndexError, ValueError):
                continue
            children.setdefault(ppid, []).append(int(d.name))
    out, todo = set(), [pid]
    while todo:
        for c in children.get(todo.pop(), []):
            if c not in out:
                out.add(c)
                todo.append(c)
    return out


def _alive(pid: int) -> bool:
    try:
        st = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return st != "Z"


@pytest.mark.parametrize("name", EXECUTORS)
def test_ctrl_c_stops_the_remaining_units_and_keeps_finished_results(tmp_path, name):
    out = tmp_path / "out"
    env = _clean_env()
    proc = subprocess.Popen([sys.executable, "-m", "tests.support.executor_cancel", name, str(out)], cwd=ROOT, env=env,
                            stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        deadline = time.time() + 90
        while time.time() < deadline:
            started = list((out / "started").glob("long*")) if (out / "started").is_dir() else []
            done = list((out / "runs").glob("*.json")) if (out / "runs").is_dir() else []
            if len(done) == 2 and len(started) == 2:
                break
            assert proc.poll() is None, proc.stderr.read()
            time.sleep(0.2)
        else:
            pytest.fail("the two short units did not finish in time")
        tree = _descendants(proc.pid)
        assert tree, "the driver has worker processes"
        t = time.perf_counter()
        os.killpg(proc.pid, signal.SIGINT)           # what a terminal does on Ctrl-C: the whole process group
        _, err = proc.communicate(timeout=30)
        stop_s = time.perf_counter() - t
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert proc.returncode == 130, err
    assert "interrupted: 2 results kept" in err
    assert sorted(p.name for p in (out / "runs").glob("*.json")) == ["short0.json", "short1.json"]
    assert stop_s < 20                                 # the long units (60 s) were stopped, not waited for
    time.sleep(1.0)
    left = [p for p in tree | {int(f.name.rsplit("-", 1)[1]) for f in (out / "started").iterdir()} if _alive(p)]
    assert not left, f"processes left running after Ctrl-C: {left}"


# -- contract and errors ----------------------------------------------------------------------------------------

def test_bad_arguments_give_one_clear_error():
    with pytest.raises(ExecutorError, match="--executor 'dask': expected one of local, ray"):
        make_executor("dask", 2)
    with pytest.raises(ExecutorError, match="--ray-address is only for --executor ray"):
        make_executor("local", 2, address="10.0.0.1:6379")
    with pytest.raises(ExecutorError, match="workers must be a whole number >= 1"):
        make_executor("local", 0)
    with pytest.raises(ExecutorError, match="retries must be a whole number >= 0"):
        RetryPolicy(retries=-1)
    ex = make_executor("local", 1, progress=False)
    with pytest.raises(ExecutorError, match="task names must be unique, repeated: a"):
        ex.map_unordered(toy.simulate, [1, 2], names=["a", "a"])
    with pytest.raises(ExecutorError, match="2 items but 1 names"):
        ex.map_unordered(toy.simulate, [1, 2], names=["a"])
    with pytest.raises(ExecutorError, match="cannot send a task to a worker process"):
        list(ex.map_unordered(lambda x: x, [1], names=["a"]))
    ex.close()


def test_without_ray_the_ray_executor_says_how_to_install_it(tmp_path):
    """Run where `import ray` fails (a stub that raises ImportError shadows it)."""
    (tmp_path / "ray").mkdir()
    (tmp_path / "ray" / "__init__.py").write_text("raise ImportError('no ray here')\n")
    code = ("import sys; sys.path.insert(0, %r)\n"
            "from dribble.offline.executor import make_executor, ExecutorError\n"
            "import dribble.offline.executor.local\n"
            "assert 'ray' not in sys.modules\n"
            "ex = make_executor('ray', 2)\n"
            "try:\n    ex.start()\nexcept ExecutorError as e:\n    print(e)\n") % str(tmp_path)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT).stdout
    from dribble.offline.executor.ray_backend import RAY_MISSING
    assert out.strip() == RAY_MISSING
    assert RAY_MISSING.startswith("Ray is not installed: pip install 'nao-dribble[cluster]'")


def test_importing_and_using_the_local_executor_does_not_import_ray():
    code = ("import sys\nfrom dribble.offline.executor import make_executor\n"
            "from tests.support.executor_units import simulate\n"
            "if __name__ == '__main__':\n"
            "    with make_executor('local', 1, progress=False) as ex:\n"
            "        list(ex.map_unordered(simulate, [{'name': 'a', 'seed': 1}], names=['a']))\n"
            "    print('ray' in sys.modules)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT)
    assert out.stdout.strip() == "False"


def test_executor_errors_are_user_errors():
    """The CLI prints a DribbleError as one line (no traceback): every executor error is one."""
    assert issubclass(ExecutorError, DribbleError) and issubclass(TaskFailed, DribbleError)


def _clean_env() -> dict:
    return {k: v for k, v in os.environ.items() if not k.startswith("RAY_")}


@needs_ray
def test_a_wrong_cluster_address_is_one_clear_error():
    code = ("from dribble.offline.executor import make_executor, ExecutorError\n"
            "for a in ('127.0.0.1:1', 'no-port', '10.0.0.5:x'):\n"
            "    try:\n        make_executor('ray', 2, address=a).start()\n"
            "    except ExecutorError as e:\n        print(e)\n")
    t = time.perf_counter()
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, env=_clean_env(),
                         cwd=ROOT)
    assert time.perf_counter() - t < 30
    lines = out.stdout.splitlines()
    assert lines[0] == ("--ray-address 127.0.0.1:1: cannot reach it (Connection refused); is the Ray head running "
                        "(`ray start --head --port=PORT`) and its port open to this machine?"), out.stderr
    assert lines[1] == ("--ray-address no-port: expected HOST:PORT of the Ray head (e.g. 10.0.0.5:6379) or "
                        "'auto'")
    assert lines[2].startswith("--ray-address 10.0.0.5:x: expected HOST:PORT")


@needs_ray
def test_starting_a_local_ray_leaves_no_ray_flag_in_the_environment(ray_executor):
    assert "RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER" not in os.environ or \
        "RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER" in _ENV_AT_IMPORT
    from ray._private import ray_constants
    assert ray_constants.ENABLE_RAY_CLUSTER is True     # a later executor of this process may join a cluster


def test_a_script_without_main_guard_gets_a_clear_error(tmp_path):
    script = tmp_path / "sweep.py"
    script.write_text("from dribble.offline.executor import make_executor, ExecutorError\n"
                      "def f(x):\n    return x\n"
                      "try:\n    list(make_executor('local', 1, progress=False).map_unordered(f, [1], names=['a']))\n"
                      "except ExecutorError as e:\n    print('ERROR', e)\n")
    out = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=60, cwd=ROOT)
    assert "ERROR a worker process exited while starting (exit code 1)" in out.stdout
    assert "if __name__ == '__main__':" in out.stdout


@needs_ray
def test_local_ray_listens_on_loopback_only(ray_executor):
    """Every TCP socket a process of our Ray listens on is bound to 127.0.0.1 (ss -ltnp)."""
    import shutil
    if shutil.which("ss") is None:
        pytest.skip("ss (iproute2) is not installed")
    ours = _descendants(os.getpid()) | {os.getpid()}
    lines = subprocess.run(["ss", "-ltnpH"], capture_output=True, text=True, check=True).stdout.splitlines()
    seen = []
    for line in lines:
        pids = {int(p) for p in re.findall(r"pid=(\d+)", line)}
        if pids & ours:
            local = line.split()[3]
            seen.append(local)
            assert local.startswith(("127.0.0.1:", "[::ffff:127.0.0.1]:", "[::1]:")), line
    assert len(seen) >= 3, "expected the GCS, raylet and workers of our Ray to listen"


@needs_ray
def test_a_node_with_other_code_is_refused(ray_executor):
    """The fingerprint differs between the driver and the node (a process id here): refused, naming the node."""
    with pytest.raises(ExecutorError, match=r"Ray nodes run other code than this machine \(\d+\): .*\(127\.0\.0\.1\)"
                       r": \d+\. Install the same revision"):
        ray_executor._check_fingerprint(toy.pid_fingerprint)
    from dribble.offline.executor.fingerprint import code_fingerprint
    ray_executor._check_fingerprint(code_fingerprint)   # the same code: accepted


@needs_ray
def test_a_second_command_joins_a_ray_on_this_machine_by_its_loopback_address(ray_executor, tmp_path):
    """`--ray-address 127.0.0.1:PORT` of a Ray started on this machine: the driver joins it in loopback mode."""
    gcs = ray_executor._ray.get_runtime_context().gcs_address
    assert gcs.startswith("127.0.0.1:")
    code = ("import json, sys\nfrom dribble.offline.executor import make_executor\n"
            "from tests.support.executor_units import simulate\n"
            "its = [{'name': f'j{i}', 'seed': i} for i in range(3)]\n"
            "with make_executor('ray', 1, address=sys.argv[1], progress=False) as ex:\n"
            "    got = dict(ex.map_unordered(simulate, its, names=[i['name'] for i in its]))\n"
            "    print(json.dumps([got[i]['trace'] for i in range(3)]))\n")
    out = subprocess.run([sys.executable, "-c", code, gcs], capture_output=True, text=True, timeout=180, cwd=ROOT,
                         env=_clean_env())
    assert out.returncode == 0, out.stderr[-3000:]
    want = [toy.simulate({"name": f"j{i}", "seed": i})["trace"] for i in range(3)]
    assert json.loads(out.stdout.strip().splitlines()[-1]) == want


def test_progress_line_counts_tasks_and_names_retries():
    s = io.StringIO()
    clock = iter(range(0, 1000, 20)).__next__
    p = Progress("validate", 3, True, s, clock=lambda: float(clock()))
    p.finished("scene1-001000")
    p.retry("scene1-001001", 2, 3, "worker process died (killed by SIGKILL)")
    p.failure("scene1-001001")
    p.finished("scene1-001002")
    p.close()
    lines = s.getvalue().splitlines()
    assert lines[0].startswith("validate: [##########") and "1/3 tasks" in lines[0] and "scene1-001000" in lines[0]
    assert lines[1] == ("validate: scene1-001001 failed (worker process died (killed by SIGKILL)); running it "
                        "again (attempt 2 of 3)")
    assert "3/3 tasks, 1 failed" in lines[-1]


@needs_ray
def test_a_sigterm_handler_of_the_command_survives_starting_ray():
    code = ("import sys, signal\nfrom dribble.offline.executor import make_executor\n"
            "def h(signum, frame):\n    raise KeyboardInterrupt\n"
            "signal.signal(signal.SIGTERM, h)\n"
            "ex = make_executor('ray', 1, progress=False)\nex.start()\n"
            "print(signal.getsignal(signal.SIGTERM) is h)\nex.close()\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=180, cwd=ROOT,
                         env=_clean_env())
    assert out.stdout.strip() == "True", out.stderr[-2000:]
