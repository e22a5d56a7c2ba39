#!/usr/bin/env bash
# Install.DrawsFigures: `cmake --install` of the build into a temporary prefix, then the installed
# fxsmc, run from a folder outside the source and build trees, draws its figures with the
# plotting scripts it installed (P/share/fxsmc/scripts; apps/data_dir.hpp): `fxsmc plot` (Figs
# 3-9), `fxsmc settle` and `fxsmc tune`, and `fxsmc reproduce` finds the paper's configurations
# it installed (P/share/fxsmc/configs/paper). The prefix is then moved: the lookup is relative to
# the executable, not the configured prefix. Last, a removed installed script is the error that
# names it. Skipped (77) when PYTHON has no matplotlib.
# Usage: install_plot.sh CMAKE BUILD_DIR SOURCE_DIR PYTHON (the CLI's FXSMC_DEFAULT_PYTHON).
set -euo pipefail
cmake_bin=$1 build=$2 src=$3 python=$4
"$python" -c 'import matplotlib, numpy' > /dev/null 2>&1 ||
  { echo "install_plot.sh: $python has no matplotlib/numpy: skipped"; exit 77; }
unset FXSMC_PYTHON FXSMC_PLOT_SCRIPT FXSMC_MODULE_DIR
tmp=$(mktemp -d "${TMPDIR:-/tmp}/fxsmc_install_plot_XXXXXX")
trap 'rm -rf "$tmp"' EXIT
prefix=$tmp/prefix

# The default component: the library, the CLI and their files (the Python package, component
# python, is python_install's to check and need not be built for this test).
"$cmake_bin" --install "$build" --prefix "$prefix" --component Unspecified > "$tmp/install.log" ||
  { cat "$tmp/install.log"; exit 1; }
for f in bin/fxsmc share/fxsmc/scripts/fxsmc_plot.py share/fxsmc/scripts/plot_settle.py \
         share/fxsmc/scripts/plot_tune.py share/fxsmc/configs/paper/ffsmc.toml \
         share/fxsmc/configs/paper/ftsmc.toml share/fxsmc/configs/paper/ofsmc.toml; do
  [ -f "$prefix/$f" ] || { echo "install_plot.sh: $prefix/$f was not installed"; exit 1; }
done

# `cmd LOG ARGS...`: runs ARGS with stdout and stderr to LOG; on failure prints LOG and fails.
cmd() {
  local log=$1
  shift
  "$@" > "$log" 2>&1 || { echo "install_plot.sh: failed ($?): $*"; cat "$log"; exit 1; }
}
# `nonempty FILE...`: each FILE exists and is not empty.
nonempty() {
  for f in "$@"; do
    [ -s "$f" ] || { echo "install_plot.sh: $f is missing or empty"; ls -lR "$work"; exit 1; }
  done
}

work=$tmp/work
mkdir -p "$work"
cd "$work"  # not the source tree: nothing may be found from the current folder
cp "$src/configs/paper/ffsmc.toml" .
fxsmc=$prefix/bin/fxsmc
cmd sim.log "$fxsmc" simulate ffsmc.toml --set simulation.t_final=2 --out run
cmd plot.log "$fxsmc" plot run --formats png --dpi 40
for n in 3 4 5 6 7 8 9; do nonempty "run/figures/fig$n.png"; done

cat > settle.toml << 'EOF'
methods = ["ffsmc.toml"]
set = ["simulation.t_final=2"]
e1 = { from = 0.1, to = 1.0, num = 2 }
EOF
cmd settle.log "$fxsmc" settle settle.toml --out settle --threads 2
nonempty settle/settle.csv settle/settle.png settle/settle.svg

cat > tune.toml << 'EOF'
base = "ffsmc.toml"
seed = 5
[optimizer]
algorithm = "nsga2"
population = 8
generations = 2
[parameters]
"gains.a[0]" = [1.0, 60.0]
[[scenario]]
"simulation.t_final" = 0.5
[objectives]
IAE_e1 = "mean"
ISV_u = "max"
EOF
cmd tune.log "$fxsmc" tune tune.toml --out tune --threads 2
nonempty tune/pareto.csv tune/pareto.png tune/pareto.svg

# Moved elsewhere, the installed CLI still finds its data beside itself; reproduce (no
# --configs) runs the installed paper configurations and draws Figs 3-9 with the installed script.
mv "$prefix" "$tmp/moved"
prefix=$tmp/moved fxsmc=$tmp/moved/bin/fxsmc
cmd rep.log "$fxsmc" reproduce --out rep --tf 0.5 --at 0.25 --no-mat
nonempty rep/table2.json rep/report.md rep/figures/fig3.png rep/figures/fig9.png

# The script found is the installed one: without it, `fxsmc plot` fails naming that file.
rm "$prefix/share/fxsmc/scripts/fxsmc_plot.py"
if "$fxsmc" plot run --force > noscript.log 2>&1; then
  echo "install_plot.sh: fxsmc plot succeeded without its installed script"; cat noscript.log; exit 1
fi
grep -qF "$prefix/share/fxsmc/scripts/fxsmc_plot.py" noscript.log ||
  { echo "install_plot.sh: the error does not name the installed script:"; cat noscript.log; exit 1; }
echo "install_plot.sh: the installed fxsmc drew plot, settle, tune and reproduce figures"
