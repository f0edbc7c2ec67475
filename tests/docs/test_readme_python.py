"""The README's Python example runs as written, and prints what its comments say."""

import contextlib
import io
import pathlib
import re

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_the_readme_python_example_runs_and_says_what_it_claims():
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    (block,) = re.findall(r"```python\n(.*?)```", readme, flags=re.S)
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(block, "README.md", "exec"), {})
    text = out.getvalue()
    assert "rvcomp compensate: paper_case" in text and " km" in text   # summary(units="si")
    assert re.search(r"^1\.684", text, flags=re.M)                     # the K its comment gives
    assert "angular_rate" in text
