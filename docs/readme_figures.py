"""Regenerate (or check) the numbers README.md and the documentation pages quote.

Each generated block (``<!-- figures:NAME -->`` ... ``<!-- /figures:NAME -->``, in README.md
or a page ``docs/*.md``: :func:`readme_blocks.files`) has a generator here. ``python
docs/readme_figures.py`` rewrites every block it has a generator for; ``--check`` compares
instead and exits with status 1 (printing a diff) where the README and the computation
disagree; names select blocks. A block whose results still agree keeps its measured times
unless ``--times`` is given.

Blocks that hold measured times are written by the same runs, but a check ignores the times
(:func:`readme_blocks.timing`); rows that cost more than a few seconds are only compared
when written (``--full`` checks them too). ``tests/test_readme_figures.py`` runs the check
of :data:`CHECKED`. Timing-only tables are written by the benchmark scripts with
``--readme`` and never checked.

    python docs/readme_figures.py [--check] [--full] [--times] [BLOCK ...]
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
# the generators live in modules by README section; readme_blocks renders and checks
import readme_blocks as rb
from figures_agent import agent_behaviour, agent_reduction, agent_speed
from figures_analysis import analyze_json, tightness
from figures_design import (
    REPEAT,
    paving_notes,
    paving_table,
    resolution,
    tolerances,
)
from figures_interval import itf1788, itf1788_reverse

__all__ = ["CHECKED", "GENERATORS", "REPEAT", "main"]


GENERATORS: dict[str, Callable[[bool], str]] = {
    "itf1788": itf1788,
    "itf1788-reverse": itf1788_reverse,
    "analyze-json": analyze_json,
    "tightness": tightness,
    "resolution": resolution,
    "tolerances": tolerances,
    "paving": paving_table,
    "paving-notes": paving_notes,
    "agent-behaviour": agent_behaviour,
    "agent-speed": agent_speed,
    "agent-reduction": agent_reduction,
}

#: the blocks ``tests/test_readme_figures.py`` checks (all of them: times are masked)
CHECKED = tuple(GENERATORS)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("blocks", nargs="*", metavar="BLOCK", help=f"of {', '.join(GENERATORS)}")
    ap.add_argument("--check", action="store_true", help="compare instead of writing")
    ap.add_argument("--full", action="store_true", help="check the slow rows too")
    ap.add_argument(
        "--times",
        action="store_true",
        help="write blocks whose results still agree too (their measured times change)",
    )
    args = ap.parse_args(argv)
    unknown = sorted(set(args.blocks) - set(GENERATORS))
    if unknown:
        ap.error(f"unknown blocks {', '.join(unknown)}; known: {', '.join(GENERATORS)}")
    names = args.blocks or list(GENERATORS)
    REPEAT["value"] = 3 if not args.check else 1
    current = rb.every_block()
    generated = {}
    status = 0
    for name in names:
        if name not in current:
            print(f"neither README.md nor docs/*.md has a block {name}", file=sys.stderr)
            status = 1
            continue
        text = GENERATORS[name](args.full or not args.check)
        same = all(rb.matches(body, text) for _, body in current[name])
        if args.check and not same:
            for path, body in current[name]:
                if not rb.matches(body, text):
                    print(f"{path.relative_to(rb.ROOT)}:", file=sys.stderr)
                    print(rb.diff(body, text, name), end="")
            status = 1
        elif not args.check and (args.times or not same):
            generated[name] = text
    if not args.check:
        rb.write(generated)
        print(f"rewrote {', '.join(generated) or 'nothing'}", file=sys.stderr)
    return status


if __name__ == "__main__":
    raise SystemExit(main())
