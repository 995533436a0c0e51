import os
import sys
from pathlib import Path

# fake_lmp.py, started by its #! line, re-runs itself with this interpreter if its own lacks numpy
os.environ.setdefault("MELTABLE_PYTHON", sys.executable)

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))                       # synthetic.py
sys.path.insert(0, str(HERE.parents[1] / "post"))   # meltable_post, when PYTHONPATH lacks it
