"""The Python examples of docs/python.md run as written (each page's blocks in order, in one
namespace, as a reader would paste them), so the guide cannot drift from the module."""

import pathlib
import re

import pytest

DOCS = pathlib.Path(__file__).resolve().parents[2] / "docs" / "python.md"


def python_blocks(text):
    return re.findall(r"```python\n(.*?)```", text, flags=re.S)


def test_the_guide_has_examples():
    assert len(python_blocks(DOCS.read_text())) >= 4


def test_the_guides_examples_run(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)  # an example that writes a file writes it here
    namespace = {}
    for i, block in enumerate(python_blocks(DOCS.read_text())):
        try:
            exec(compile(block, f"docs/python.md block {i}", "exec"), namespace)
        except Exception as error:  # noqa: BLE001 - the message names the block
            pytest.fail(f"docs/python.md block {i} failed: {error!r}\n{block}")
    assert capsys.readouterr().out  # the examples print what they show
