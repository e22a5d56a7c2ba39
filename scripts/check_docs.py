#!/usr/bin/env python3
"""Runs the CLI examples of README.md and docs/*.md and compares their output with the text.

Every line of a fenced block that starts with `$ build/bin/fxsmc ` or `$ fxsmc ` is a command;
the lines after it, up to the next `$ ` line or the end of the block, are its expected output.
Each command runs from the repository root with `fxsmc` = build/bin/fxsmc (or --fxsmc), on a
terminal (stdout and stderr interleaved as a user sees them). Rules (docs/design.md, "The docs
check"):

- `--out DIR` is replaced by a fresh temporary folder, and so is DIR at the start of any later
  argument of the same block; the temporary path is removed from the output again, so the output
  reads `wrote DIR/...` as in the docs.
- A non-zero exit status appends a line `(exit N)` to the output.
- Trailing spaces are ignored. In the expected output a line `...` stands for any number of lines
  and `...` inside a line for any text (for long or uninteresting output).
- `<!-- not-run: REASON -->` on the line before a block skips the block; `# not-run: REASON` at
  the end of a command skips that command. The blocks between `<!-- BEGIN GENERATED: NAME -->`
  and `<!-- END GENERATED: NAME -->` are skipped: `make docs` regenerates them.

`--update` rewrites the expected output of every command that does not match, in place.
Exit status: 0 all match, 1 a mismatch (a diff is printed), 2 bad usage.
"""
from __future__ import annotations

import argparse
import difflib
import os
import pty
import re
import select
import shlex
import subprocess
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
FENCE = re.compile(r"^\s*(```|~~~)")
BLOCK_TAG = re.compile(r"^\s*<!--\s*not-run:\s*(.*?)\s*-->\s*$")
CMD_TAG = re.compile(r"#\s*not-run:\s*(.*?)\s*$")
BEGIN_GEN = re.compile(r"^\s*<!--\s*BEGIN GENERATED:\s*([A-Za-z0-9_-]+)\s*-->\s*$")
END_GEN = re.compile(r"^\s*<!--\s*END GENERATED:")
FXSMC_CMD = re.compile(r"^\$ (?:build/bin/)?fxsmc(?:\s|$)")
TIMEOUT_S = 120


@dataclass
class Command:
    line: int  # 0-based index of the `$ ` line
    text: str
    expected: list[str]  # the output lines as written
    skip: str | None = None


@dataclass
class Block:
    file: Path
    line: int  # 0-based index of the opening fence (or of a GENERATED marker)
    commands: list[Command] = field(default_factory=list)
    skip: str | None = None


def parse(path: Path, lines: list[str]) -> list[Block]:
    """The blocks of one file that hold at least one fxsmc command, and the generated regions."""
    blocks: list[Block] = []
    i = 0
    while i < len(lines):
        m = BEGIN_GEN.match(lines[i])
        if m:
            blocks.append(Block(path, i, skip=f"generated block \"{m.group(1)}\" (make docs)"))
            while i < len(lines) and not END_GEN.match(lines[i]):
                i += 1
            i += 1
            continue
        if not FENCE.match(lines[i]):
            i += 1
            continue
        start = i
        prev = start - 1
        while prev >= 0 and not lines[prev].strip():
            prev -= 1
        tag = BLOCK_TAG.match(lines[prev]) if prev >= 0 else None
        i += 1
        body_start = i
        while i < len(lines) and not FENCE.match(lines[i]):
            i += 1
        body = range(body_start, i)
        i += 1  # closing fence
        block = Block(path, start, skip=tag.group(1) if tag else None)
        cur: Command | None = None
        for k in body:
            text = lines[k]
            if text.startswith("$ "):
                cur = None
                if FXSMC_CMD.match(text):
                    t = CMD_TAG.search(text)
                    cur = Command(k, text[2:], [], skip=t.group(1) if t else None)
                    block.commands.append(cur)
            elif cur is not None:
                cur.expected.append(text)
        if block.commands:
            blocks.append(block)
    return blocks


def run_on_terminal(argv: list[str], cwd: Path) -> tuple[str, int]:
    """Output (stdout and stderr as a terminal shows them) and exit status."""
    env = dict(os.environ, MPLBACKEND="Agg", COLUMNS="200", TERM="dumb")
    try:
        master, slave = pty.openpty()
    except OSError:  # no pseudo-terminals here: one pipe for both (stdout is then block-buffered)
        r = subprocess.run(argv, cwd=cwd, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, env=env, timeout=TIMEOUT_S, check=False)
        return r.stdout.decode("utf-8", "replace"), r.returncode
    proc = subprocess.Popen(argv, cwd=cwd, stdin=subprocess.DEVNULL, stdout=slave, stderr=slave,
                            env=env, close_fds=True)
    os.close(slave)
    chunks: list[bytes] = []
    try:
        while True:
            ready, _, _ = select.select([master], [], [], TIMEOUT_S)
            if not ready:
                proc.kill()
                raise TimeoutError(f"no output for {TIMEOUT_S} s")
            try:
                data = os.read(master, 65536)
            except OSError:  # EIO: the child closed the terminal
                break
            if not data:
                break
            chunks.append(data)
    finally:
        os.close(master)
    rc = proc.wait(timeout=TIMEOUT_S)
    return b"".join(chunks).decode("utf-8", "replace").replace("\r\n", "\n"), rc


def to_argv(cmd: str, fxsmc: str, tmp: Path, outs: dict[str, str]) -> list[str]:
    argv = shlex.split(cmd, comments=True)
    shell_ops = [a for a in argv if a in ("|", "||", "&&", ";", ">", ">>", "<", "2>", "2>&1", "&")]
    if shell_ops:
        raise ValueError(f"{shell_ops[0]!r} needs a shell, which the check does not use: write the "
                         "command alone, or tag it `# not-run: REASON`")
    argv[0] = fxsmc
    res = [argv[0]]
    k = 1
    while k < len(argv):
        a = argv[k]
        if a == "--out" and k + 1 < len(argv):
            d = argv[k + 1].rstrip("/")
            outs[d] = str(tmp / d)
            res += [a, outs[d]]
            k += 2
            continue
        if a.startswith("--out="):
            d = a[len("--out="):].rstrip("/")
            outs[d] = str(tmp / d)
            res.append("--out=" + outs[d])
            k += 1
            continue
        for d, t in outs.items():  # a folder an earlier command of the block wrote
            if a == d or a.startswith(d + "/"):
                a = t + a[len(d):]
                break
        res.append(a)
        k += 1
    return res


def normalise(out: str, rc: int, tmp: Path) -> list[str]:
    out = out.replace(str(tmp) + "/", "")
    lines = [ln.rstrip() for ln in out.split("\n")]
    while lines and not lines[-1]:
        lines.pop()
    if rc != 0:
        lines.append(f"(exit {rc})")
    return lines


def line_matches(pattern: str, actual: str) -> bool:
    if "..." not in pattern:
        return pattern == actual
    rx = ".*".join(re.escape(p) for p in pattern.split("..."))
    return re.fullmatch(rx, actual) is not None


def matches(expected: list[str], actual: list[str]) -> bool:
    """expected against actual, a line `...` matching any number of lines."""
    memo: dict[tuple[int, int], bool] = {}

    def go(i: int, j: int) -> bool:
        if (i, j) in memo:
            return memo[(i, j)]
        if i == len(expected):
            r = j == len(actual)
        elif expected[i] == "...":
            r = go(i + 1, j) or (j < len(actual) and go(i, j + 1))
        else:
            r = j < len(actual) and line_matches(expected[i], actual[j]) and go(i + 1, j + 1)
        memo[(i, j)] = r
        return r

    return go(0, 0)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--fxsmc", default=str(ROOT / "build/bin/fxsmc"), help="the CLI to run")
    ap.add_argument("--update", action="store_true",
                    help="rewrite the expected output of the commands that do not match")
    ap.add_argument("files", nargs="*", help="default: README.md docs/*.md")
    args = ap.parse_args()
    if not os.access(args.fxsmc, os.X_OK):
        print(f"check_docs: error: {args.fxsmc} is not an executable (build first or pass --fxsmc)",
              file=sys.stderr)
        return 2
    files = [Path(f).resolve() for f in args.files] or \
        [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
    ran = commands = failed = updated = 0
    skipped: list[str] = []
    for path in files:
        rel = path.relative_to(ROOT) if path.is_relative_to(ROOT) else path
        lines = path.read_text(encoding="utf-8").split("\n")
        replacements: list[tuple[Command, list[str]]] = []
        for block in parse(path, lines):
            where = f"{rel}:{block.line + 1}"
            if block.skip is not None:
                skipped.append(f"{where}: {block.skip}")
                continue
            block_ran = False
            with tempfile.TemporaryDirectory(prefix="fxsmc_docs_") as tmpname:
                tmp = Path(tmpname)
                outs: dict[str, str] = {}
                for c in block.commands:
                    cwhere = f"{rel}:{c.line + 1}"
                    if c.skip is not None:
                        skipped.append(f"{cwhere} (one command): {c.skip}")
                        continue
                    block_ran = True
                    commands += 1
                    try:
                        out, rc = run_on_terminal(to_argv(c.text, args.fxsmc, tmp, outs), ROOT)
                        actual = normalise(out, rc, tmp)
                    except (TimeoutError, ValueError, OSError, subprocess.TimeoutExpired) as e:
                        print(f"{cwhere}: `{c.text}` could not be run: {e}")
                        failed += 1
                        continue
                    expected = [ln.rstrip() for ln in c.expected]
                    if matches(expected, actual):
                        continue
                    if args.update:
                        replacements.append((c, actual))
                        continue
                    failed += 1
                    print(f"{cwhere}: the output of `{c.text}` no longer matches the text:")
                    sys.stdout.writelines(
                        ln + "\n" for ln in difflib.unified_diff(
                            expected, actual, f"{rel} (expected)", "actual", lineterm=""))
            ran += block_ran
        if replacements:
            for c, actual in sorted(replacements, key=lambda r: -r[0].line):
                lines[c.line + 1:c.line + 1 + len(c.expected)] = actual
            path.write_text("\n".join(lines), encoding="utf-8")
            updated += len(replacements)
            print(f"check_docs: updated {len(replacements)} command output(s) in {rel}")
    print(f"check_docs: ran {ran} block(s) ({commands} command(s)), skipped {len(skipped)}:")
    for s in skipped:
        print(f"  skipped {s}")
    if failed:
        print(f"check_docs: {failed} command(s) FAILED; fix the docs, tag them `not-run: REASON`, "
              "or rewrite the expected output with scripts/check_docs.py --update")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
