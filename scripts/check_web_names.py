#!/usr/bin/env python3
"""Lint of the browser page (issue 18): the page's code types no configuration key, gain name or
rule again. Everything it shows about a key comes from the schema the WebAssembly module exports
(io/schema.hpp schema_json(), the same table as `fxsmc config-reference --json`).

Fails when a string literal in web/src/*.js (or text in web/index.html) is
  - a key's dotted name ("gains.beta1") or ends with one (".beta1" built into a name),
  - a key's last part of three or more characters ("beta1", "iota", "t_final"), unless it is a
    signal the page plots (timeseries.csv columns) or a DOM word listed below,
  - or holds a key's rule text ("0 < beta1 < 1").
Usage: check_web_names.py BUILD/bin/fxsmc [web dir]
"""
import json
import pathlib
import re
import subprocess
import sys
import tempfile

# Words that are also the last part of some key but mean something else in a page: HTML
# attributes and input types, and the preset names' parts.
DOM_WORDS = {"step", "type", "value", "name", "model", "min", "max", "log", "seed", "every",
             "order", "noise", "paper"}

LITERAL = re.compile(r"""'((?:[^'\\\n]|\\.)*)'|"((?:[^"\\\n]|\\.)*)"|`((?:[^`\\]|\\.)*)`""")


def literals(js):
    # Comments out first: they may name keys.
    js = re.sub(r"/\*.*?\*/", " ", js, flags=re.S)
    js = re.sub(r"(^|[^:\\'\"`])//[^\n]*", r"\1", js)
    for m in LITERAL.finditer(js):
        yield next(g for g in m.groups() if g is not None)


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    cli = sys.argv[1]
    web = pathlib.Path(sys.argv[2] if len(sys.argv) > 2 else "web")
    keys = json.loads(subprocess.run([cli, "config-reference", "--json"], check=True,
                                     capture_output=True, text=True).stdout)
    # The signals the page may name: the timeseries.csv columns, from a 0.01 s run.
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([cli, "simulate", str(pathlib.Path(__file__).resolve().parent.parent / "configs/paper/ffsmc.toml"), "--set",
                        "simulation.t_final=0.01", "--out", tmp, "--force"], check=True,
                       capture_output=True)
        signals = set((pathlib.Path(tmp) / "timeseries.csv").read_text().split("\n", 1)[0]
                      .split(","))
    names = {k["name"] for k in keys}
    leaves = {n.rsplit(".", 1)[-1] for n in names}
    forbidden_leaves = {x for x in leaves if len(x) >= 3 and x not in signals | DOM_WORDS}
    rules = {k["rule"] for k in keys if len(k["rule"]) >= 6}
    problems = []
    files = sorted(web.glob("src/**/*.js")) + [web / "index.html"]
    for f in files:
        if not f.exists():
            continue
        text = f.read_text()
        items = list(literals(text)) if f.suffix == ".js" else [text]
        for lit in items:
            for n in names:
                if lit == n or (f.suffix == ".js" and lit.endswith("." + n.rsplit(".", 1)[-1])
                                and "." in lit and lit.rsplit(".", 1)[-1] in forbidden_leaves):
                    problems.append(f"{f}: the key {n!r} is typed in the page (\"{lit[:60]}\")")
                elif f.suffix == ".html" and re.search(r"\b" + re.escape(n) + r"\b", lit) and "." in n:
                    problems.append(f"{f}: the key {n!r} is typed in the page")
            if f.suffix == ".js" and lit in forbidden_leaves:
                problems.append(f"{f}: the key name {lit!r} is typed in the page; take it from "
                                "the schema")
            for r in rules:
                if r in lit:
                    problems.append(f"{f}: the rule {r!r} is typed in the page; take it from the "
                                    "schema")
    problems = sorted(set(problems))
    for p in problems:
        print("check_web_names:", p, file=sys.stderr)
    if problems:
        sys.exit(1)
    print(f"check_web_names: ok ({len(files)} files, {len(names)} keys, no key, gain name or "
          "rule typed in the page)")


if __name__ == "__main__":
    main()
