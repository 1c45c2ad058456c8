"""Shared fixtures. Tests run from the checkout with the venv of scripts/setup.sh."""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
for p in (os.path.join(ROOT, "src"), os.path.join(ROOT, "gen")):
    if p not in sys.path:
        sys.path.insert(0, p)
