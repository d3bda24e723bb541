"""pytest configuration for analysis/: make `bpm_analysis` importable without installing.

Lets `.venv/bin/python -m pytest analysis -q` work from the repository root.
"""

import sys
from pathlib import Path

ANALYSIS_DIR = Path(__file__).resolve().parent
if str(ANALYSIS_DIR) not in sys.path:
    sys.path.insert(0, str(ANALYSIS_DIR))
