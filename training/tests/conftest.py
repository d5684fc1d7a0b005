"""pytest set-up of the training suite: the package is imported from training/ without installing."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
