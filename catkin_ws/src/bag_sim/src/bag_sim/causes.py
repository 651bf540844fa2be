"""The pick causes of bag_msgs/PickCause as names and codes, the one list that the
controller (C++) and Python share. A cause's name is its constant in lower case; NONE
is "" (success)."""
from bag_msgs.msg import PickCause


def _table():
    codes = {}
    for attr, value in vars(PickCause).items():
        if attr.isupper() and isinstance(value, int) and not attr.startswith("_"):
            codes["" if attr == "NONE" else attr.lower()] = value
    return codes


CODES = _table()                                  # name -> code
NAMES = {code: name for name, code in CODES.items()}  # code -> name
NONE, UNKNOWN = PickCause.NONE, PickCause.UNKNOWN


def code(name):
    """The code of a cause name; UNKNOWN for a name that is not listed."""
    return CODES.get(name, UNKNOWN)


def name(value):
    """The name of a cause code; "unknown" for a code that is not listed."""
    return NAMES.get(value, "unknown")


def names(*codes):
    """The names of `codes` (PickCause constants), in order: how a module lists the causes
    it can give. ValueError for a code that is not listed."""
    unknown = [c for c in codes if c not in NAMES or c == UNKNOWN]
    if unknown:
        raise ValueError(f"not bag_msgs/PickCause codes: {unknown}")
    return tuple(NAMES[c] for c in codes)
