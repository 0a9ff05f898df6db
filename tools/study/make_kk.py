"""Write the kinematic-kinetic variants of the scenario system files into examples/study/.

    python3 tools/study/make_kk.py            (the same as `cargo xtask kk`)

The rewriting itself is tools/xtask/src/kk.rs: it reads examples/calm-disconnect.ssd and
examples/waves-2m.ssd as element trees (fmi2::xml), swaps the exchange direction (docs/model.md §1)
and writes examples/study/<name>-kk.ssd.
"""
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

if __name__ == "__main__":
    sys.exit(subprocess.call(["cargo", "xtask", "kk"], cwd=ROOT))
