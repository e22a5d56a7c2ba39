#!/usr/bin/env python3
"""Fails when an #include runs against the layer order (docs/design.md, "Layers").

    core <- plant, control, observer <- sim <- metrics <- io <- study <- apps, python

A file of a layer may include headers of its own layer and of the layers to its left only;
plant, control and observer are one rank (peers). Checked: every header under
include/fxsmc/<layer>/, every source and private header under src/<layer>/ (which must mirror
include/fxsmc/), and apps/, python/src/ and web/wasm/ (which may include every layer, but only
layers that exist). Installed headers (include/fxsmc/ less CMakeLists.txt's
FXSMC_IN_TREE_HEADERS) include only the standard library, Eigen and fmt: no implementation
library (nlohmann, toml++, muParser, DART, xsimd, ...) reaches a user of the installed package.
Exit 1 lists each problem as file:line.

    scripts/check_layers.py [ROOT]
"""
import re
import sys
from pathlib import Path

RANK = {"core": 0, "plant": 1, "control": 1, "observer": 1, "sim": 2, "metrics": 3, "io": 4,
        "study": 5}
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]fxsmc/([a-z_]+)/')
SYSTEM_INCLUDE = re.compile(r'^\s*#\s*include\s*<([^>]+)>')
INSTALLED_MAY_INCLUDE = ("Eigen/", "fmt/")


def main() -> int:
    root = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parent.parent)
    problems = []
    files = []
    for layer in RANK:
        files += [(p, layer) for p in sorted((root / "include" / "fxsmc" / layer).glob("*.hpp"))]
        files += [(p, layer) for p in sorted((root / "src" / layer).glob("*.cpp"))]
        files += [(p, layer) for p in sorted((root / "src" / layer).glob("*.hpp"))]
    # The front ends may include every layer.
    front = [p for d in ("apps", "python/src", "web/wasm") for p in sorted((root / d).glob("*.[ch]pp"))]
    m = re.search(r"set\(FXSMC_IN_TREE_HEADERS([^)]*)\)", (root / "CMakeLists.txt").read_text())
    in_tree = set(m.group(1).split()) if m else set()
    for h in sorted(in_tree):
        if not (root / "include" / "fxsmc" / h).is_file():
            problems.append(f"CMakeLists.txt: FXSMC_IN_TREE_HEADERS names {h}, not a header")
    for path in sorted((root / "include" / "fxsmc").rglob("*.hpp")):
        rel = path.relative_to(root / "include" / "fxsmc").as_posix()
        if rel in in_tree:
            continue
        for n, line in enumerate(path.read_text().splitlines(), 1):
            lib = SYSTEM_INCLUDE.match(line)
            if lib and ("/" in lib.group(1) or "." in lib.group(1)) and \
                    not lib.group(1).startswith(INSTALLED_MAY_INCLUDE):
                problems.append(f"{path.relative_to(root)}:{n}: {line.strip()} (an installed "
                                f"header includes only the standard library, Eigen and fmt; "
                                f"list in-tree headers in FXSMC_IN_TREE_HEADERS)")
    for path in front:
        for n, line in enumerate(path.read_text().splitlines(), 1):
            mm = INCLUDE.match(line)
            if mm and mm.group(1) not in RANK:
                problems.append(f"{path.relative_to(root)}:{n}: includes unknown layer "
                                f"{mm.group(1)!r}")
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
    print(f"check_layers: {len(files) + len(front)} files, {len(problems)} wrong-way includes, "
          f"misplaced files or installed headers with implementation libraries")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
