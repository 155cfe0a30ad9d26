"""The notebook of docs/python.md, run block by block as one session, and the README's
`python3 -c "import crashlab; ..."` line as the README gives it."""
import os
import re
import shlex
import subprocess
import sys

from conftest import ROOT


def python_blocks(markdown):
    return re.findall(r"^```python\n(.*?)^```", markdown, flags=re.S | re.M)


def test_the_notebook_of_docs_python_md_runs(capsys):
    blocks = python_blocks((ROOT / "docs" / "python.md").read_text())
    assert len(blocks) >= 7
    session = {"__name__": "docs_python_md"}
    for i, block in enumerate(blocks):
        exec(compile(block, f"docs/python.md, python block {i + 1}", "exec"), session)
    printed = capsys.readouterr().out
    assert "best: explorer" in printed
    assert "file 'scenario (a dict)', line 0, field 'duration_s'" in printed


def test_the_readme_line_runs():
    lines = [line for line in (ROOT / "README.md").read_text().splitlines()
             if 'python3 -c "import crashlab' in line]
    assert len(lines) == 1, lines
    words = shlex.split(lines[0])
    env = dict(os.environ)
    while "=" in words[0]:  # PYTHONPATH=build/python
        name, value = words.pop(0).split("=", 1)
        env[name] = str(ROOT / value)
    assert words[0] == "/usr/bin/python3"  # Debian's, where python3-numpy is
    if not os.path.exists(words[0]):
        words[0] = sys.executable  # not Debian: the interpreter of this suite
    result = subprocess.run(words, cwd=ROOT, env=env, text=True, capture_output=True,
                            check=True)
    assert re.fullmatch(r"impact at 1\.889 s: delta-v red 0\.238 m/s, blue 0\.238 m/s\n",
                        result.stdout), result.stdout
