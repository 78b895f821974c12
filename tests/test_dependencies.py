"""Every cv2 function the package calls exists in the installed cv2 (plain or contrib build)."""

import re
from pathlib import Path

import cv2

PACKAGE = Path(__file__).resolve().parents[1] / "floortopo"


def test_every_cv2_name_used_exists():
    names = set()
    for path in PACKAGE.rglob("*.py"):
        names |= set(re.findall(r"\bcv2\.([A-Za-z_][A-Za-z0-9_]*(?:\.[A-Za-z_][A-Za-z0-9_]*)*)", path.read_text()))
    assert names, "expected the package to use cv2"
    missing = []
    for name in sorted(names):
        obj = cv2
        for part in name.split("."):
            obj = getattr(obj, part, None)
            if obj is None:
                missing.append(name)
                break
    assert not missing, f"cv2 lacks {missing}"


def test_readme_commands_are_what_ci_runs():
    root = PACKAGE.parent
    readme = (root / "README.md").read_text()
    ci = (root / ".ci" / "run").read_text()
    block = re.search(r"```bash\n(.*?)```", readme, re.S).group(1).strip().splitlines()
    install, test = block[0], block[1]
    assert "pip install" in install and test.startswith("pytest")
    assert install in ci and test in ci.splitlines()
