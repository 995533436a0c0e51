import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))                       # synthetic.py
sys.path.insert(0, str(HERE.parents[1] / "post"))   # meltable_post, when PYTHONPATH lacks it
