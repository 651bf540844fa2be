import os
import sys

# import the core from the source tree when the devel space is not sourced
SRC = os.path.join(os.path.dirname(__file__), "..", "..", "src")
if SRC not in sys.path:
    sys.path.insert(0, os.path.abspath(SRC))
