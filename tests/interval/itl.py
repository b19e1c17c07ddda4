"""A reader for the ITL test files of the IEEE 1788 Interval Test Framework (ITF1788).

An ITL file holds ``testcase NAME { ... }`` blocks of statements ``OP ARG ... = RESULT ...
[signal EXC ...];``. Values are interval literals (``[lo,hi]``, ``[x]``, ``[empty]``,
``[entire]``, ``[nai]``, optionally followed by a decoration ``_com``/``_dac``/...), numbers
(decimal or C99 hexadecimal floats, ``infinity``), booleans and strings.

Numbers are kept exact (:class:`fractions.Fraction`, or a float infinity) so that each user
decides how to round them: an interval literal denotes the tightest binary64 interval that
contains the real interval written (:meth:`ItlInterval.bounds` rounds outward), a number is
taken as the nearest binary64 (:func:`to_float`, which also says whether that was exact).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path

Real = Fraction | float  # float only for +-inf

_COMMENT = re.compile(r"/\*.*?\*/|//[^\n]*", re.DOTALL)
_TESTCASE = re.compile(r"testcase\s+([\w.]+)\s*\{(.*?)\}", re.DOTALL)
_TOKEN = re.compile(
    r"""\s*(?:
        (?P<interval>\[[^\]]*\])(?P<idec>_[a-z]+)? |
        (?P<string>"[^"]*") |
        (?P<eq>=) |
        (?P<word>[^\s\[\]=";]+)
    )""",
    re.VERBOSE,
)
_HEX = re.compile(r"([+-]?)0x([0-9a-f]*)(?:\.([0-9a-f]*))?(?:p([+-]?\d+))?$", re.IGNORECASE)


class ItlSyntaxError(ValueError):
    """A statement of an ITL file that this reader does not understand."""


def parse_number(text: str) -> Real:
    """The exact value of an ITL number literal (decimal, hex float, or +-infinity)."""
    t = text.strip().lower()
    if t in ("infinity", "+infinity", "inf", "+inf"):
        return math.inf
    if t in ("-infinity", "-inf"):
        return -math.inf
    if t.startswith("-") and re.fullmatch(r"-(0x)?[0.]+(p[+-]?\d+|e[+-]?\d+)?", t):
        return -0.0  # keep the sign of a negative zero (inf and sup return one)
    m = _HEX.match(t)
    if m:
        sign, whole, frac, exp = m.groups()
        frac = frac or ""
        digits = int((whole or "0") + frac, 16) if (whole or frac) else 0
        value = Fraction(digits) / Fraction(16) ** len(frac)
        e = int(exp or 0)
        value = value * 2**e if e >= 0 else value / 2**-e
        return -value if sign == "-" else value
    try:
        return Fraction(t)
    except ValueError as exc:
        raise ItlSyntaxError(f"not an ITL number: {text!r}") from exc


def _round(x: Real, direction: int) -> float:
    """``x`` rounded to binary64: to nearest (0), down (-1) or up (+1)."""
    if isinstance(x, float):
        return x
    try:
        f = float(x)  # correctly rounded to nearest
    except OverflowError:
        f = math.inf if x > 0 else -math.inf
    if direction == 0:
        return f
    if math.isinf(f):
        if (f > 0) == (direction > 0):
            return f
        return math.copysign(1.7976931348623157e308, f)
    fx = Fraction(f)
    if direction < 0 and fx > x:
        return math.nextafter(f, -math.inf)
    if direction > 0 and fx < x:
        return math.nextafter(f, math.inf)
    return f


def to_float(x: Real) -> tuple[float, bool]:
    """The binary64 nearest ``x`` and whether it equals ``x`` exactly."""
    f = _round(x, 0)
    exact = isinstance(x, float) or (math.isfinite(f) and Fraction(f) == x)
    return f, exact


@dataclass(frozen=True)
class ItlInterval:
    """An interval literal: ``kind`` is ``"empty"``, ``"entire"``, ``"nai"`` or ``"bounds"``."""

    kind: str
    lo: Real = 0.0
    hi: Real = 0.0
    decoration: str | None = None

    def bounds(self) -> tuple[float, float]:
        """Tightest binary64 enclosure ``(lo, hi)``; NaN, NaN for the empty set."""
        if self.kind == "empty":
            return math.nan, math.nan
        if self.kind == "entire":
            return -math.inf, math.inf
        if self.kind == "nai":
            raise ItlSyntaxError("NaI has no bounds")
        return _round(self.lo, -1), _round(self.hi, +1)

    @property
    def is_exact(self) -> bool:
        """Whether the bounds are binary64 numbers (the literal needs no rounding)."""
        if self.kind != "bounds":
            return True
        return to_float(self.lo)[1] and to_float(self.hi)[1]


def parse_interval(text: str, decoration: str | None = None) -> ItlInterval:
    """Parse ``[lo,hi]``, ``[x]``, ``[empty]``, ``[entire]`` or ``[nai]``."""
    body = text.strip()[1:-1].strip().lower()
    dec = decoration[1:] if decoration else None
    if body in ("empty", "entire", "nai"):
        return ItlInterval(body, decoration=dec)
    parts = [p.strip() for p in body.split(",")]
    if len(parts) == 1:
        v = parse_number(parts[0])
        return ItlInterval("bounds", v, v, dec)
    if len(parts) != 2:
        raise ItlSyntaxError(f"not an ITL interval: {text!r}")
    lo, hi = parse_number(parts[0]), parse_number(parts[1])
    if lo == -math.inf and hi == math.inf:
        return ItlInterval("entire", decoration=dec)
    return ItlInterval("bounds", lo, hi, dec)


Value = ItlInterval | Real | bool | str


def _value(m: re.Match[str]) -> Value:
    if m.group("interval"):
        return parse_interval(m.group("interval"), m.group("idec"))
    if m.group("string"):
        return m.group("string")[1:-1]
    w = m.group("word")
    if w.lower() in ("true", "false"):
        return w.lower() == "true"
    if re.match(r"[+-]?(?:\d|\.\d|0x|inf)", w, re.IGNORECASE):
        return parse_number(w)
    return w  # an enumeration value such as an overlap state


@dataclass(frozen=True)
class ItlCase:
    """One statement ``op args = results`` of a testcase."""

    file: str
    testcase: str
    line: int
    op: str
    args: tuple[Value, ...]
    results: tuple[Value, ...]
    signals: tuple[str, ...] = field(default=())
    text: str = ""

    @property
    def decorated(self) -> bool:
        """Whether the case belongs to the decorated flavour (skipped by premo)."""
        vals = (*self.args, *self.results)
        if any(isinstance(v, ItlInterval) and v.decoration for v in vals):
            return True
        if any(isinstance(v, ItlInterval) and v.kind == "nai" for v in vals):
            return True
        return "_dec" in self.testcase or self.op in ("isNaI", "newDec", "decorationPart")

    def where(self) -> str:
        """``file:line`` and the statement, for messages."""
        return f"{self.file}:{self.line}: {self.text}"


def _parse_statement(stmt: str, file: str, testcase: str, line: int) -> ItlCase:
    text = " ".join(stmt.split())
    head, sep, tail = stmt.partition("=")
    if not sep:
        raise ItlSyntaxError(f"{file}:{line}: no '=' in {text!r}")
    signals: list[str] = []
    sig = re.search(r"\bsignal\b(.*)$", tail, re.DOTALL)
    if sig:
        signals = sig.group(1).split()
        tail = tail[: sig.start()]
    m = re.match(r"\s*(\w+)", head)
    if not m:
        raise ItlSyntaxError(f"{file}:{line}: no operation in {text!r}")
    op = m.group(1)
    args = tuple(_value(t) for t in _TOKEN.finditer(head[m.end() :]) if t.group().strip())
    results = tuple(_value(t) for t in _TOKEN.finditer(tail) if t.group().strip())
    return ItlCase(file, testcase, line, op, args, results, tuple(signals), text)


def parse_itl(text: str, file: str = "<itl>") -> list[ItlCase]:
    """All statements of an ITL document, in order."""
    # blank out comments but keep the newlines, so line numbers stay right
    clean = _COMMENT.sub(lambda m: re.sub(r"[^\n]", " ", m.group()), text)
    cases: list[ItlCase] = []
    for tc in _TESTCASE.finditer(clean):
        name, body = tc.group(1), tc.group(2)
        offset = tc.start(2)
        pos = 0
        for stmt in body.split(";"):
            start = offset + pos
            pos += len(stmt) + 1
            if not stmt.strip():
                continue
            lead = len(stmt) - len(stmt.lstrip())
            line = clean.count("\n", 0, start + lead) + 1
            cases.append(_parse_statement(stmt, file, name, line))
    return cases


def load_dir(directory: Path) -> list[ItlCase]:
    """Every case of every ``*.itl`` file of ``directory`` (sorted by file name).

    Raises ``FileNotFoundError`` when the folder holds no ITL file: an empty result would
    let the conformance tests pass on nothing.
    """
    paths = sorted(directory.glob("*.itl"))
    if not paths:
        raise FileNotFoundError(f"no ITF1788 *.itl files in {directory} (see tests/data/README.md)")
    cases: list[ItlCase] = []
    for path in paths:
        cases.extend(parse_itl(path.read_text(encoding="utf-8"), path.name))
    return cases
