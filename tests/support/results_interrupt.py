"""A results campaign's command interrupted: run by tests/offline/test_results_registry.py as its own process.

argv: SOCKET PIDFILE — runs `dribble fake-lola --socket SOCKET` (a command that runs until interrupted) through a
results Context and writes this process's pid first, so the test can interrupt it like Ctrl-C of a campaign."""

import os
import sys
from pathlib import Path

from dribble.offline.results.registry import Context, Target

socket, pidfile = sys.argv[1], Path(sys.argv[2])
t = Target("interrupt_probe", lambda ctx: None, (), 0.1, False, "probe")
ctx = Context(target=t, revision="test", date="now", workers=1, work_root=pidfile.parent)
pidfile.write_text(str(os.getpid()))
try:
    ctx.dribble("fake-lola", "--socket", socket)
except KeyboardInterrupt:
    sys.exit(130)
