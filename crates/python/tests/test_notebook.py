"""The quickstart notebook runs from top to bottom without an error, and shows what it says."""

import pathlib
import shutil

import pytest

NOTEBOOK = pathlib.Path(__file__).resolve().parents[3] / "examples" / "quickstart.ipynb"


def test_quickstart_notebook_executes(tmp_path):
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    shutil.copy(NOTEBOOK, tmp_path / NOTEBOOK.name)
    nb = nbformat.read(tmp_path / NOTEBOOK.name, as_version=4)
    client = nbclient.NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}})
    client.execute()  # raises CellExecutionError on any error
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])]
    html = [o["data"]["text/html"] for o in outputs if "data" in o and "text/html" in o["data"]]
    assert any("data:image/gif;base64," in h for h in html), "the Trajectory shows its animation inline"
    images = [o for o in outputs if "data" in o and ("image/png" in o["data"] or "image/gif" in o["data"])]
    assert len(images) >= 4, "plots, the animation and the basin map are shown"
    text = "".join(o.get("text", "") for o in outputs)
    assert "critical spins (rad/s): [2.680114, 3.93898, 4.89123, 7.188671]" in text
    assert (tmp_path / "quickstart-pole.gif").is_file()
