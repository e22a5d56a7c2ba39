#!/usr/bin/env python3
"""No wider instruction outside the batch kernels (issue 14): every function of BINARY that uses a
VEX/EVEX instruction (AVX, AVX2, FMA, AVX-512: mnemonics v*, registers ymm/zmm) must come from one
of the per-ISA objects (src/study/batch_avx2.cpp, batch_avx512.cpp, and the single-run SIMD
engine's onerun_avx2.cpp, onerun_avx512.cpp), and must not be a global or weak symbol that a baseline object also defines (the linker keeps one copy of such a symbol for
the whole program, so a baseline caller could end up in the AVX copy).

usage: check_isa.py BUILD_DIR [BINARY ...]   (default binary: BUILD_DIR/bin/fxsmc)
"""
import glob
import os
import re
import subprocess
import sys

# The batch kernels and the single-run SIMD engine's packed powers (src/study/onerun_*.cpp).
ARCH_OBJECTS = ("batch_avx2.cpp.o", "batch_avx512.cpp.o", "onerun_avx2.cpp.o",
                "onerun_avx512.cpp.o")


def symbols(obj):
    out = subprocess.run(["nm", "--defined-only", obj], capture_output=True, text=True, check=True)
    syms = {}
    for line in out.stdout.splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[1] in "TtWw":
            syms[parts[2]] = parts[1]
    return syms


def vex_functions(binary):
    out = subprocess.run(["objdump", "-d", "--no-show-raw-insn", binary], capture_output=True,
                         text=True, check=True)
    funcs, cur = set(), None
    head = re.compile(r"^[0-9a-f]+ <(.+)>:$")
    for line in out.stdout.splitlines():
        m = head.match(line)
        if m:
            cur = m.group(1)
            continue
        if cur is None or "\t" not in line:
            continue
        insn = line.split("\t", 1)[1].strip()
        if not insn:
            continue
        mnem = insn.split()[0]
        if mnem.startswith("v") or "%ymm" in insn or "%zmm" in insn:
            funcs.add(cur)
    return funcs


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    build = sys.argv[1]
    binaries = sys.argv[2:] or [os.path.join(build, "bin", "fxsmc")]
    objs = glob.glob(os.path.join(build, "CMakeFiles", "fxsmc.dir", "src", "**", "*.o"),
                     recursive=True)
    arch, base = {}, {}
    for o in objs:
        target = arch if o.endswith(ARCH_OBJECTS) else base
        for s, kind in symbols(o).items():
            target.setdefault(s, set()).add(kind)
    if not any(o.endswith(ARCH_OBJECTS) for o in objs):
        sys.exit(f"check_isa: no batch_avx2/avx512 objects under {build}")
    bad = []
    for b in binaries:
        for f in sorted(vex_functions(b)):
            name = f.split("@")[0]
            if name not in arch:
                bad.append((b, f, "not from a per-ISA object"))
            elif name in base and (arch[name] | base[name]) & set("TW"):
                bad.append((b, f, "global/weak symbol also defined by a baseline object"))
        print(f"check_isa: {b}: {len(vex_functions(b))} functions with AVX/AVX-512 instructions, "
              f"all inside the batch kernels" if not bad else f"check_isa: {b}: LEAKS")
    for b, f, why in bad:
        demangled = subprocess.run(["c++filt", f], capture_output=True, text=True).stdout.strip()
        print(f"  {b}: {demangled[:200]} ({why})")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
