"""examples/tutorial.ipynb: kept without outputs, and every cell runs (with
nbclient, in a kernel of this interpreter, in a temporary folder)."""

import sys
import time
from pathlib import Path

import pytest

NOTEBOOK = Path(__file__).resolve().parents[2] / "examples" / "tutorial.ipynb"
#: Seconds the whole notebook may take (it takes about 10 on two cores).
BUDGET_S = 120


def read_notebook():
    nbformat = pytest.importorskip("nbformat", reason="the notebook tests need nbformat (pip install nbformat)")
    return nbformat.read(NOTEBOOK, as_version=4)


def test_the_notebook_is_kept_without_outputs():
    nb = read_notebook()
    code = [c for c in nb.cells if c.cell_type == "code"]
    assert code, f"{NOTEBOOK} has no code cells"
    for i, cell in enumerate(code):
        assert cell.get("outputs") == [], f"code cell {i} has outputs: clear them before committing"
        assert cell.get("execution_count") is None, f"code cell {i} has an execution count"


def test_the_notebook_links_nothing_outside_the_repository():
    text = NOTEBOOK.read_text(encoding="utf-8")
    for scheme in ("http://", "https://", "www."):
        assert scheme not in text


def test_the_notebook_runs(tmp_path):
    nb = read_notebook()
    for module in ("nbclient", "ipykernel", "matplotlib"):
        pytest.importorskip(module, reason=f"executing the notebook needs {module} (pip install {module})")
    import nbformat
    from jupyter_client.kernelspec import KernelSpecManager
    from jupyter_client.manager import KernelManager
    from nbclient import NotebookClient

    class ThisPython(KernelSpecManager):
        """The python3 kernel, run by this very interpreter whatever
        kernels are installed."""

        def get_kernel_spec(self, kernel_name):
            spec = super().get_kernel_spec(kernel_name)
            spec.argv = [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"]
            return spec

    code = [c for c in nb.cells if c.cell_type == "code"]
    check = nbformat.v4.new_code_cell("import sys; print(sys.executable)")
    nb.cells.append(check)
    km = KernelManager(kernel_name="python3", kernel_spec_manager=ThisPython())
    client = NotebookClient(nb, km=km, timeout=BUDGET_S, resources={"metadata": {"path": str(tmp_path)}})
    start = time.perf_counter()
    client.execute()
    took = time.perf_counter() - start
    assert took < BUDGET_S, f"the notebook took {took:.0f} s"
    assert check.outputs[0]["text"].strip() == sys.executable
    assert all(c.execution_count for c in code)
    errors = [o for c in code for o in c.outputs if o.output_type == "error"]
    assert not errors, errors
    # Every plotting cell draws a picture; nothing is written where it runs.
    pictures = [c for c in code if any("image/png" in o.get("data", {}) for o in c.outputs)]
    assert len(pictures) == sum("plot." in c.source for c in code)
    assert list(tmp_path.iterdir()) == []
