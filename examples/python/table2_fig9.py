"""Table 2 and Fig. 9 of the paper from Python (run from the repository root after `make build`):
    PYTHONPATH=build/python /usr/bin/python3 examples/python/table2_fig9.py [OUT_DIR]
"""
import sys

import fxsmc
import fxsmc.plot

out = sys.argv[1] if len(sys.argv) > 1 else "."
rep = fxsmc.reproduce(t_final=10.0)  # FFSMC, FTSMC, OFSMC with Table 1 gains (configs/paper)
keys = ["ISV_u", "IAE_e1", "IAE_e2", "IAE_ehat1", "IAE_ehat2", "IAE_xtilde1", "IAE_xtilde2", "IAE_Z"]
print(f"{'index':<12}" + "".join(f"{m + ' ours':>14}{'paper':>12}" for m in fxsmc.PAPER_METHODS))
for k in keys:
    pk = "ISV_u_printed_row_x1e6" if k == "ISV_u" else k  # the paper's printed number, as printed
    print(f"{k:<12}" + "".join(f"{rep.table2[m][k]:>14.5g}{rep.table2['paper_as_printed'][m][pk]:>12.5g}"
                                for m in fxsmc.PAPER_METHODS))
fxsmc.plot.fig9(rep).savefig(f"{out}/fig9.png", dpi=150)
fxsmc.plot.fig9(rep, xlim=(4.0, 4.2)).savefig(f"{out}/fig9_zoom.png", dpi=150)
print(f"wrote {out}/fig9.png and {out}/fig9_zoom.png")
