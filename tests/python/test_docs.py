"""docs/python.md's example runs as shown."""

import re

from conftest import REPO


def test_the_python_page_example_runs(capsys):
    page = (REPO / "docs" / "python.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", page, re.S)
    assert blocks, "docs/python.md has no ```python block"
    exec(compile(blocks[0], "docs/python.md", "exec"), {"__name__": "__docs__"})
    out = capsys.readouterr().out
    assert "springs cut" in out
    assert "TOFU_E_INVALID_ARGUMENT" in out
