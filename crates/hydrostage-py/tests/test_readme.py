"""The README's Python session and the package docstring run as doctests."""

from __future__ import annotations

import doctest
import re

import hydrostage
from conftest import REPO

FLAGS = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE


def test_readme_python_session():
    text = (REPO / "README.md").read_text()
    section = text[text.index("## Python\n"):]
    blocks = re.findall(r"```python\n(.*?)```", section, flags=re.S)
    assert blocks, "no ```python block in the README's Python section"
    test = doctest.DocTestParser().get_doctest(blocks[0], {}, "README.md", "README.md", 0)
    assert len(test.examples) >= 10
    runner = doctest.DocTestRunner(optionflags=FLAGS)
    runner.run(test)
    result = runner.summarize(verbose=False)
    assert result.failed == 0, f"{result.failed} of {result.attempted} README examples failed"


def test_package_docstrings():
    for module, least in [(hydrostage, 3), (hydrostage._rocket, 2)]:
        result = doctest.testmod(module, optionflags=FLAGS)
        assert result.attempted >= least and result.failed == 0, (module.__name__, result)
