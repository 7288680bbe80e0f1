"""The README's set-up commands are the ones CI runs."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def readme_commands():
    text = (ROOT / "README.md").read_text()
    return re.findall(r"```(?:sh|bash)\n(.*?)\n```", text, flags=re.S)


def test_ci_runs_the_readme_test_command():
    tests = [c for c in readme_commands() if "pytest" in c]
    assert len(tests) == 1, "the README must give exactly one test command"
    ci = (ROOT / ".ci" / "run").read_text()
    assert tests[0].strip() in ci.splitlines(), ".ci/run must run the README's test command verbatim"


def test_readme_main_job_runs_bow_elevation():
    main = [c for c in readme_commands() if "aerotraj bow-elevation" in c]
    assert main and "pip install" in main[0]


def test_readme_library_example_runs(tmp_path, monkeypatch):
    """The README's Python example is kept true by running it."""
    text = (ROOT / "README.md").read_text()
    (code,) = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    monkeypatch.chdir(tmp_path)
    exec(compile(code, "README.md", "exec"), {"__name__": "readme"})
    assert (tmp_path / "arrow.csv").exists()
    assert sorted(p.suffix for p in (tmp_path / "out").iterdir()) == [".c", ".h", ".json", ".m", ".npz"]
    import matplotlib.pyplot as plt
    plt.close("all")
