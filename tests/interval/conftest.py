"""Shared fixtures of the interval tests: the ITF1788 tally printed at the end of the run."""

from __future__ import annotations

from collections import Counter
from typing import Any

import pytest

_TALLY = pytest.StashKey[dict[str, Any]]()


def _tally(config: pytest.Config) -> dict[str, Any]:
    if _TALLY not in config.stash:
        config.stash[_TALLY] = {"ops": {}, "skips": Counter(), "libm": {}}
    return config.stash[_TALLY]


@pytest.fixture(scope="session")
def itf_tally(pytestconfig: pytest.Config) -> dict[str, Any]:
    """Counts filled in by the ITF1788 and libm tests, printed in the terminal summary.

    ``ops[(op, mode)] = [run, sound, tightest]``, ``skips[reason] = n``, ``libm[name] = text``.
    """
    return _tally(pytestconfig)


def pytest_terminal_summary(terminalreporter: Any, config: pytest.Config) -> None:
    t = config.stash.get(_TALLY, None)
    if not t:
        return
    tr = terminalreporter
    if t["ops"]:
        tr.section("ITF1788 conformance (bare intervals)")
        modes = sorted({m for _, m in t["ops"]})
        head = f"{'operation':<14}" + "".join(f"{m + ': run/sound/tight':>28}" for m in modes)
        tr.write_line(head)
        total = {m: [0, 0, 0] for m in modes}
        for op in sorted({o for o, _ in t["ops"]}):
            cells = []
            for m in modes:
                run, sound, tight = t["ops"].get((op, m), (0, 0, 0))
                for i, v in enumerate((run, sound, tight)):
                    total[m][i] += v
                cells.append(f"{run:>12d}{sound:>8d}{tight:>8d}")
            tr.write_line(f"{op:<14}" + "".join(cells))
        tr.write_line(
            f"{'total':<14}"
            + "".join(f"{total[m][0]:>12d}{total[m][1]:>8d}{total[m][2]:>8d}" for m in modes)
        )
        for reason, n in sorted(t["skips"].items()):
            tr.write_line(f"skipped: {n:>5d}  {reason}")
    if t["libm"]:
        tr.section("libm error measured against Arb (ulps of the result)")
        for name, text in t["libm"].items():
            tr.write_line(f"{name:<34}{text}")
