#!/usr/bin/env python3
"""Fails when an #include runs against the layer order (docs/design.md, "Layers").

    core <- plant, control, observer <- sim <- metrics <- io <- study <- apps, python

A file of a layer may include headers of its own layer and of the layers to its left only;
plant, control and observer are one rank (peers). Checked: every header under
include/fxsmc/<layer>/, every source under src/<layer>/ (which must mirror include/fxsmc/), and
apps/ and python/src/ (which may include everything). Exit 1 lists each wrong-way include as
file:line: "fxsmc/<layer>/..." (<layer> is above <own layer>).

    scripts/check_layers.py [ROOT]
"""
import re
import sys
from pathlib import Path

RANK = {"core": 0, "plant": 1, "control": 1, "observer": 1, "sim": 2, "metrics": 3, "io": 4,
        "study": 5}
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]fxsmc/([a-z_]+)/')


def main() -> int:
    root = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parent.parent)
    problems = []
    files = []
    for layer in RANK:
        files += [(p, layer) for p in sorted((root / "include" / "fxsmc" / layer).glob("*.hpp"))]
        files += [(p, layer) for p in sorted((root / "src" / layer).glob("*.cpp"))]
    for d in ("include/fxsmc", "src"):
        for p in sorted((root / d).iterdir()):
            if p.is_dir() and p.name not in RANK:
                problems.append(f"{p.relative_to(root)}: not a layer ({', '.join(RANK)})")
            elif p.is_file():
                problems.append(f"{p.relative_to(root)}: outside every layer folder")
    for path, layer in files:
        for n, line in enumerate(path.read_text().splitlines(), 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            dep = m.group(1)
            if dep not in RANK:
                problems.append(f"{path.relative_to(root)}:{n}: includes unknown layer {dep!r}")
            elif RANK[dep] > RANK[layer]:
                problems.append(f"{path.relative_to(root)}:{n}: {line.strip()} ({dep} is above "
                                f"{layer}: arrows run core <- plant/control/observer <- sim <- "
                                f"metrics <- io <- study)")
    for p in problems:
        print(f"check_layers: {p}", file=sys.stderr)
    print(f"check_layers: {len(files)} files, {len(problems)} wrong-way includes or misplaced "
          f"files")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
