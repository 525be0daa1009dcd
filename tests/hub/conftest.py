"""The hub tests import their account helpers as ``hub_accounts``, whichever import mode pytest uses."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
