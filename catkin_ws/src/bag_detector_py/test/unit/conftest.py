import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
# the core is importable from the devel space; fall back to the source tree
sys.path.append(os.path.join(HERE, "..", "..", "src"))
