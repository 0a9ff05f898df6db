"""The README's FMPy snippet runs as printed, from the repository root, in the venv the README
names, and prints what the README says it prints."""
import re
import subprocess
import sys

from conftest import ROOT, fmu_path


def readme_snippet():
    text = (ROOT / "README.md").read_text()
    section = text[text.index("## Using the tensioner FMU in other tools"):]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    printed = re.search(r"It prints `([^`]*)`", section).group(1)
    return code, printed


def test_readme_fmpy_snippet_runs_as_printed():
    fmu_path("dat_tensioner")  # built
    code, printed = readme_snippet()
    r = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == printed, (r.stdout, printed)
