"""A driver for the cancellation test: `python -m tests.support.executor_cancel EXECUTOR OUT` (from the repository
root).

Two short units, then six long ones; the driver writes each result as it comes. On Ctrl-C it reports how many
results it kept and exits with 130, as the project's commands do."""

import json
import sys
from pathlib import Path

from dribble.offline.executor import make_executor
from tests.support.executor_units import slow_unit


def main() -> int:
    name, out = sys.argv[1], Path(sys.argv[2])
    (out / "runs").mkdir(parents=True, exist_ok=True)
    items = [{"name": f"short{i}", "seconds": 0.3, "dir": str(out)} for i in range(2)] + \
            [{"name": f"long{i}", "seconds": 60.0, "dir": str(out)} for i in range(6)]
    kept = 0
    try:
        with make_executor(name, 2) as ex:
            for i, r in ex.map_unordered(slow_unit, items, names=[it["name"] for it in items], label="cancel"):
                (out / "runs" / f"{items[i]['name']}.json").write_text(json.dumps(r))
                kept += 1
    except KeyboardInterrupt:
        print(f"interrupted: {kept} results kept", file=sys.stderr, flush=True)
        return 130
    return 0


if __name__ == "__main__":
    sys.exit(main())
