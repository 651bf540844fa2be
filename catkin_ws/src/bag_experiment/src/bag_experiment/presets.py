"""bag_perception's per-method presets (bag_perception/config/<name>.yaml), the files the
nodelets (~preset) and grasp_cli (--preset) read: Python takes a method's values from them
instead of restating them."""
from pathlib import Path

import yaml

PRESET_DIR = Path(__file__).resolve().parents[3] / "bag_perception" / "config"


def load_preset(name):
    """The preset's keys and values; KeyError naming the file when there is none."""
    path = PRESET_DIR / f"{name}.yaml"
    if not path.is_file():
        raise KeyError(f"no bag_perception preset {path}")
    return yaml.safe_load(path.read_text()) or {}


def fusion_frames(name):
    """Frames the method fuses per pixel before preprocessing (1 = none)."""
    return int(load_preset(name).get("fusion_frames", 1))
