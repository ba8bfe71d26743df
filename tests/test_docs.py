"""The examples in the docstrings run and give what they say."""

import doctest
import importlib

import pytest

MODULES = ["vehicle_ss.presets", "vehicle_ss.covariance", "vehicle_ss.modal", "vehicle_ss.sweeps"]


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    result = doctest.testmod(importlib.import_module(name), optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.attempted > 0
    assert result.failed == 0


def test_model_spec_is_readable_when_shared_is_present(shared_dir):
    text = (shared_dir / "MODEL.md").read_text()
    # The numbers this package pins in its tests come from this file.
    assert "84.6, 95.6, 86.9" in text and "62.9, 54.4, 33.4" in text


def test_readme_code_blocks_run():
    import pathlib
    import re

    readme = pathlib.Path(__file__).resolve().parents[1] / "README.md"
    blocks = re.findall(r"```python\n(.*?)```", readme.read_text(), re.S)
    assert len(blocks) >= 3
    session = {}  # the README reads as one session: later blocks use earlier names
    for k, block in enumerate(blocks):
        exec(compile(block, f"README block {k}", "exec"), session)
