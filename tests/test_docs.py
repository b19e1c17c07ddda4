"""Every code block of the documentation (``docs/*.md`` and ``README.md``) runs.

A fenced block says what it is, and that says how it is checked:

- ``python``: executed; the blocks of a page run in order in one namespace. Blocks with
  ``>>>`` prompts are doctests: their printed output must match.
- ``console``: lines starting with ``$ `` are commands (``\\`` continues a line), the other
  lines their output. ``premo ...`` (or ``python -m premo ...``) runs in this process, with
  the exit status 0, or 2 where the output shown is a ``premo: error:`` line, which must then
  be the line printed. ``python SCRIPT`` runs the repository's script. Installation
  commands (``pip``, ``apt-get``) are not run: they need the network; nor is ``python -m
  pytest`` (the suite would run itself).
- ``yaml``: parsed; a complete model file (``name``, ``units``, ``joints``, ``tool``) must
  also load with :func:`premo.load_model`. ``json``: parsed.
- ``text``: output or a table, shown as it is (nothing to run).

Any other fence (or none), and any indented code block, fails the test, so that no block
goes unchecked. The commands run
in a temporary folder that holds a link to the repository's ``examples``.
"""

from __future__ import annotations

import contextlib
import doctest
import io
import json
import os
import re
import shlex
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
import yaml

import premo
from premo.cli.main import main

ROOT = Path(__file__).resolve().parents[1]
PAGES = sorted((ROOT / "docs").glob("*.md"))
#: the pages whose code blocks run: the site and the README
RUN = [*PAGES, ROOT / "README.md"]
FENCE = re.compile(
    r"^(?P<indent> *)```(?P<lang>[^\n`]*)\n(?P<body>.*?)^(?P=indent)```[ \t]*$", re.S | re.M
)
#: installation needs the network, and the suite does not run itself
NOT_RUN = ("pip ", "python -m pip ", "python3 -m pip ", "apt-get ", "sudo ", "python -m pytest")
KINDS = ("python", "console", "yaml", "json", "text")


def blocks(text: str) -> list[tuple[str, str, int]]:
    """(language, body, line number) of each fenced block, indentation removed."""
    out = []
    for m in FENCE.finditer(text):
        indent = len(m["indent"])
        body = "".join(line[indent:] for line in m["body"].splitlines(keepends=True))
        out.append((m["lang"].strip(), body, text.count("\n", 0, m.start()) + 1))
    return out


LIST_ITEM = re.compile(r"^\s*([-*+]|\d+\.)\s")


def indented_blocks(text: str) -> list[int]:
    """Line numbers where an indented (unfenced) code block starts: four spaces after a
    blank line, outside a fence and a list."""
    found, fence, in_list, blank = [], False, False, True
    for number, line in enumerate(text.splitlines(), start=1):
        if line.lstrip().startswith("```"):
            fence, blank = not fence, False
            continue
        if fence:
            continue
        if not line.strip():
            blank = True
            continue
        if LIST_ITEM.match(line):
            in_list = True
        elif not line.startswith(" "):
            in_list = False
        elif line.startswith("    ") and blank and not in_list:
            found.append(number)
        blank = False
    return found


def commands(body: str) -> list[tuple[str, list[str]]]:
    """The ``$ `` commands of a console block with the output lines shown after each."""
    out: list[tuple[str, list[str]]] = []
    lines = body.splitlines()
    i = 0
    while i < len(lines):
        line = lines[i]
        if not line.startswith("$ "):
            if out:
                out[-1][1].append(line)
            i += 1
            continue
        command = line[2:]
        while command.endswith("\\") and i + 1 < len(lines):
            i += 1
            command = command[:-1] + " " + lines[i].strip()
        out.append((command.strip(), []))
        i += 1
    return out


def run_command(command: str, shown: list[str], where: str) -> None:
    if command.startswith(NOT_RUN):
        return
    argv = shlex.split(command, comments=True)
    if argv[:3] == ["python", "-m", "premo"]:
        argv = ["premo", *argv[3:]]
    errors = [s for s in shown if s.startswith("premo: error:")]
    if argv[0] == "premo":
        out, err = io.StringIO(), io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                status = main(argv[1:])
            except SystemExit as exc:  # --help
                status = int(exc.code or 0)
        stderr = err.getvalue()
    elif argv[0] in ("python", "python3"):
        argv[1] = str(ROOT / argv[1]) if not argv[1].startswith("-") else argv[1]
        proc = subprocess.run(
            [sys.executable, *argv[1:]], capture_output=True, text=True, check=False
        )
        status, stderr = proc.returncode, proc.stderr
    else:
        pytest.fail(f"{where}: {command!r}: only premo and python commands can run")
    expected = 2 if errors else 0
    assert status == expected, f"{where}: {command!r} exited {status}: {stderr[-2000:]}"
    if errors:
        assert stderr.strip().splitlines() == errors, f"{where}: {command!r}"


def run_python(body: str, namespace: dict[str, Any], where: str) -> None:
    if ">>>" in body:
        test = doctest.DocTestParser().get_doctest(body, namespace, where, where, 0)
        runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
        report = io.StringIO()
        runner.run(test, out=report.write, clear_globs=False)
        assert runner.failures == 0, report.getvalue()
        return
    exec(compile(body, where, "exec"), namespace)


def run_yaml(body: str, where: str) -> None:
    data = yaml.safe_load(body)
    if isinstance(data, dict) and {"name", "units", "joints", "tool"} <= set(data):
        premo.load_model(data)


def test_there_are_pages() -> None:
    assert {"index.md", "model-format.md", "guarantee.md"} <= {p.name for p in PAGES}


def _listed(nav: Any) -> set[str]:
    if isinstance(nav, str):
        return {nav}
    items = nav if isinstance(nav, list) else list(nav.values())
    return set().union(*(_listed(i) for i in items)) if items else set()


def test_the_site_reaches_every_page() -> None:
    """mkdocs.yml lists the pages, and its hook adds those it does not (a guide another
    change just wrote), so that no page is built and then reachable from nowhere."""
    config = yaml.safe_load((ROOT / "mkdocs.yml").read_text(encoding="utf-8"))
    sys.path.insert(0, str(ROOT / "docs" / "site_hooks"))
    try:
        import nav as hook
    finally:
        sys.path.pop(0)
    listed = _listed(config["nav"])
    assert all((ROOT / "docs" / page).is_file() for page in listed)
    hook.on_config({"nav": config["nav"], "docs_dir": str(ROOT / "docs")})
    assert {p.name for p in PAGES} <= _listed(config["nav"])


@pytest.mark.parametrize("page", RUN, ids=lambda p: p.name)
def test_every_code_block_runs(page: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    (tmp_path / "examples").symlink_to(ROOT / "examples")
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("MPLBACKEND", "Agg")
    namespace: dict[str, Any] = {"__name__": "__docs__"}
    text = page.read_text(encoding="utf-8")
    assert indented_blocks(text) == [], f"{page.relative_to(ROOT)}: fence these code blocks"
    for lang, body, line in blocks(text):
        where = f"{page.relative_to(ROOT)}:{line}"
        assert lang in KINDS, f"{where}: a code block must say one of {', '.join(KINDS)}"
        if lang == "python":
            run_python(body, namespace, where)
        elif lang == "console":
            found = commands(body)
            assert found, f"{where}: a console block shows commands as '$ premo ...'"
            for command, shown in found:
                run_command(command, shown, where)
        elif lang == "yaml":
            run_yaml(body, where)
        elif lang == "json":
            json.loads(body)
    assert os.getcwd() == str(tmp_path)
