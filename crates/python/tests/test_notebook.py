"""The quick-start notebook (examples/python_quickstart.ipynb) runs as it stands: its code
cells are executed in order from the repository root, as a reader would run them."""

import json
import os

import pytest

from conftest import EXAMPLES, REPO


def test_quickstart_notebook_runs(tmp_path, monkeypatch):
    pytest.importorskip("pandas")
    nb = json.loads((EXAMPLES / "python_quickstart.ipynb").read_text())
    monkeypatch.chdir(REPO)
    namespace = {}
    for cell in nb["cells"]:
        if cell["cell_type"] != "code":
            continue
        assert not cell.get("outputs"), "commit the notebook with its outputs stripped"
        source = "".join(cell["source"])
        # Write files where the test can drop them, not into the repository.
        source = source.replace('"torus.png"', repr(str(tmp_path / "torus.png")))
        exec(compile(source, "python_quickstart.ipynb", "exec"), namespace)
    assert (tmp_path / "torus.png").read_bytes().startswith(b"\x89PNG")
    img = namespace["img"]
    assert img.shape == (400, 400, 4) and img._repr_png_().startswith(b"\x89PNG")
