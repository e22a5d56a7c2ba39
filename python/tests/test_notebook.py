"""The example notebook runs (nbclient + ipykernel from Debian) and prints Table 2."""
import os

import nbclient
import nbformat

import fxsmc
from conftest import ROOT


def test_example_notebook_executes_and_prints_table2(monkeypatch):
    nb = nbformat.read(ROOT / "examples" / "python" / "table2_fig9.ipynb", as_version=4)
    # The kernel spec runs /usr/bin/python3, which does not see the venv: it inherits PYTHONPATH,
    # pointed at the folder this session's fxsmc was imported from (the venv's site-packages).
    monkeypatch.setenv("PYTHONPATH", os.path.dirname(os.path.dirname(fxsmc.__file__)))
    nbclient.NotebookClient(nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(ROOT)}}).execute()
    text = "".join(o.get("text", "") for c in nb.cells if c.cell_type == "code" for o in c.outputs)
    rep = fxsmc.reproduce(t_final=10.0)
    iae = f"{rep.table2['ffsmc']['IAE_e1']:>14.5g}"
    assert [ln for ln in text.splitlines() if ln.startswith("IAE_e1")][0].startswith("IAE_e1      " + iae)
    images = [o for o in nb.cells[3].outputs if "image/png" in o.get("data", {})]
    assert len(images) == 2  # Fig. 9 and its zoom
