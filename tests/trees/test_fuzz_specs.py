"""Property test: ``tactree validate`` on mutated valid specs never crashes.

Starting from the shipped harness demo (with its ``lib/`` and ``cells/``) and
the Fig. 3.14 operation list, each example deletes or renames keys, retypes
values, breaks indentation, inserts huge numbers and hostile unicode,
truncates or duplicates lines, in the spec or in a file it reads. The CLI runs
in-process and must exit 0 (still valid) or 2 (user error, reported as
``FILE:LINE:COL: error: …`` lines), never with a traceback.
"""

from __future__ import annotations

import re
import shutil
import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from tactree.cli import app
from tests.conftest import FIXTURES, TASK_SPECS

BASES: dict[str, dict[str, Path]] = {
    "harness": {
        "harness_demo.yaml": TASK_SPECS / "harness_demo.yaml",
        "lib/harness_ops.yaml": TASK_SPECS / "lib" / "harness_ops.yaml",
        "cells/harness_3branch.yaml": TASK_SPECS / "cells" / "harness_3branch.yaml",
    },
    "fig3_14": {"fig3_14.yaml": FIXTURES / "fig3_14.yaml"},
}
MAIN = {"harness": "harness_demo.yaml", "fig3_14": "fig3_14.yaml"}

KEY_LINE = re.compile(r"^(\s*(?:-\s+)?)([^\s:#][^:#]*?)(\s*:)(.*)$")
NUMBER = re.compile(r"-?\d+(?:\.\d+)?")
DIAGNOSTIC = re.compile(r"^.+:\d+:\d+: error: ")
SUMMARY = re.compile(r"^\d+ errors?$")

HUGE = ["1e308", "1.0e+308", "-1.0e+308", "1e309", str(10**30), str(-(10**30)), str(10**400), ".inf", "-.inf", ".nan"]
HOSTILE_TEXT = [
    "\u202eevil\u202c",  # right-to-left override
    "\u200f\u05e9\u05dc\u05d5\u05dd",  # RLM + Hebrew
    "مرحبا",
    "🤖🔧👩‍🔬",
    "\x00",
    '"\\0"',
    '"\\u0000"',
    "\x01\x02",
    "\x7f",
    "\x85",  # NEL: a YAML line break
    "\u2028",  # line separator
    "\ufeff",
    "\u200b",
    "\ud800",  # lone surrogate: the file is not valid UTF-8
    "e\u0301\u0301\u0301",
]
VALUES = [
    "",
    "~",
    "null",
    "true",
    "no",
    "0",
    "-1",
    "3.5",
    "[]",
    "{}",
    "''",
    "[1, [2, {a: b}]]",
    "{skill: wait}",
    "!!str 3",
    "!!python/object:os.system {}",
    "*missing_anchor",
    "&anchor x",
    "${undefined}",
    "$never_written",
    "20kg",
    "1e308s",
    "-1e308mm",
    "clip99",
    "LU99",
    "2001-12-14",
    "<<: {a: 1}",
    "|\n  block",
    *HUGE,
    *HOSTILE_TEXT,
]
KEYS = ["tree", "sequence", "selector", "parallel", "skill", "type", "use", "include", "with", "params", "vars",
        "subtrees", "clips", "side", "timeout", "retry", "name", "tactree", "cell", "<<", "1", "~", "x y", "🤖"]

OPS = ["delete_key", "rename_key", "retype", "indent", "dedent", "huge", "unicode", "truncate", "duplicate"]

mutation = st.tuples(
    st.sampled_from(OPS),
    st.integers(0, 10_000),  # which line (modulo the line count) or where to cut
    st.one_of(st.sampled_from(VALUES), st.sampled_from(KEYS), st.text(max_size=8)),
)


def mutate(text: str, op: str, where: int, payload: str) -> str:
    """Apply one mutation to ``text``; ``where`` picks the line (or the cut for truncate)."""
    if op == "truncate":
        return text[: where % (len(text) + 1)]
    lines = text.split("\n")
    i = where % len(lines)
    line = lines[i]
    match = KEY_LINE.match(line)
    if op == "delete_key":
        del lines[i]
    elif op == "rename_key":
        lines[i] = f"{match.group(1)}{payload}{match.group(3)}{match.group(4)}" if match else payload + line
    elif op == "retype":
        lines[i] = f"{match.group(1)}{match.group(2)}: {payload}" if match else line[: len(line) - len(line.lstrip())] + payload
    elif op == "indent":
        lines[i] = " " * (1 + where % 3) + line
    elif op == "dedent":
        lines[i] = line[1 + where % 3:] if line.startswith(" ") else "  " + line.lstrip()
    elif op == "huge":
        big = HUGE[where % len(HUGE)]
        lines[i] = NUMBER.sub(big, line, count=1) if NUMBER.search(line) else (f"{match.group(1)}{match.group(2)}: {big}" if match else big)
    elif op == "unicode":
        chars = HOSTILE_TEXT[where % len(HOSTILE_TEXT)] + payload
        cut = where % (len(line) + 1)
        lines[i] = line[:cut] + chars + line[cut:]
    elif op == "duplicate":
        lines.insert(i, line)
    return "\n".join(lines)


def line_of(base: str, name: str, fragment: str) -> int:
    """0-based index of the first line of a base file containing ``fragment`` (for explicit examples)."""
    return next(i for i, line in enumerate(BASES[base][name].read_text().split("\n")) if fragment in line)


runner = CliRunner()


def check_validate(folder: Path, base: str, target: int, mutations: list[tuple[str, int, str]]) -> None:
    """Copy ``base`` into ``folder``, mutate one of its files, run ``tactree validate`` and check the outcome."""
    files = BASES[base]
    for name, source in files.items():
        (folder / name).parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(source, folder / name)
    victim = folder / list(files)[target % len(files)]  # 0: the spec itself
    text = victim.read_text(encoding="utf-8")
    for op, where, payload in mutations:
        text = mutate(text, op, where, payload)
    victim.write_bytes(text.encode("utf-8", errors="surrogatepass"))

    result = runner.invoke(app, ["validate", str(folder / MAIN[base])])

    assert result.exception is None or isinstance(result.exception, SystemExit), repr(result.exception)
    assert result.exit_code in (0, 2), result.output
    assert "Traceback" not in result.output
    if result.exit_code == 0:
        assert result.stdout.startswith("ok: "), result.output
    else:
        lines = result.stderr.splitlines()
        assert any(DIAGNOSTIC.match(line) for line in lines), result.stderr
        # every line is a diagnostic or the closing count: no stray text from a library
        assert all(DIAGNOSTIC.match(line) or SUMMARY.match(line) for line in lines), result.stderr


# Shrinking is left out: a failing example is at most three edits, readable as it is,
# and shrinking one (each try a CLI run) would take the file far past a minute.
@settings(
    max_examples=150,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
    phases=[Phase.explicit, Phase.reuse, Phase.generate],
)
@given(
    base=st.sampled_from(sorted(BASES)),
    target=st.integers(0, 2),
    mutations=st.lists(mutation, min_size=1, max_size=3),
)
def test_validate_never_crashes_on_mutated_specs(tmp_path: Path, base: str, target: int, mutations: list[tuple[str, int, str]]) -> None:
    check_validate(Path(tempfile.mkdtemp(dir=tmp_path)), base, target, mutations)


TIMEOUT_LINE = line_of("harness", "harness_demo.yaml", "timeout: 20s")
FIG_NAME_LINE = line_of("fig3_14", "fig3_14.yaml", "name: Place LU11 connector")


@pytest.mark.parametrize(
    ("base", "target", "mutations"),
    [
        pytest.param("harness", 0, [("retype", TIMEOUT_LINE, "1e308")], id="timeout-1e308"),
        pytest.param("harness", 0, [("retype", TIMEOUT_LINE, str(10**30))], id="timeout-10**30"),
        pytest.param("harness", 0, [("retype", TIMEOUT_LINE, str(10**400))], id="timeout-400-digits"),
        pytest.param("harness", 1, [("retype", line_of("harness", "lib/harness_ops.yaml", "search_step"), str(10**400))], id="lib-quantity-400-digits"),
        pytest.param("fig3_14", 0, [("retype", FIG_NAME_LINE, "Place \x00 connector")], id="nul-character"),
        pytest.param("fig3_14", 0, [("retype", FIG_NAME_LINE, "\u202eevil\u202c 🤖")], id="rtl-override-emoji"),
        pytest.param("harness", 0, [("retype", TIMEOUT_LINE, "\ud800")], id="lone-surrogate"),
        pytest.param("harness", 2, [("truncate", 700, "")], id="truncated-cell"),
        pytest.param("harness", 0, [("dedent", 14, ""), ("duplicate", 15, "")], id="broken-indent"),
    ],
)
def test_chosen_hostile_edits(tmp_path: Path, base: str, target: int, mutations: list[tuple[str, int, str]]) -> None:
    check_validate(tmp_path, base, target, mutations)


@pytest.mark.parametrize("base", sorted(BASES))
def test_unmutated_bases_are_valid(tmp_path: Path, base: str) -> None:
    for name, source in BASES[base].items():
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(source, tmp_path / name)
    result = runner.invoke(app, ["validate", str(tmp_path / MAIN[base])])
    assert result.exit_code == 0, result.output
    assert result.stdout.startswith(f"ok: {tmp_path / MAIN[base]}")


def test_mutations_change_the_text() -> None:
    text = (TASK_SPECS / "harness_demo.yaml").read_text()
    i = line_of("harness", "harness_demo.yaml", "timeout: 20s")
    assert "timeout: 1e308" in mutate(text, "retype", i, "1e308")
    assert "timeout" not in mutate(text, "delete_key", i, "").split("\n")[i]
    assert mutate(text, "rename_key", i, "timeot").split("\n")[i].strip() == "timeot: 20s"
    assert mutate(text, "truncate", 10, "") == text[:10]
    assert mutate(text, "duplicate", i, "").count("timeout: 20s") == 2
