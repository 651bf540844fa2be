"""Select images of a bag_sim ``make_dataset`` folder by location (from its index.json),
so that whole locations (background/lighting sets) can be held out for testing.

    python -m bag_detector_py.simdata SRC DST --locations 0 1 2 3 4 5

DST gets ``annotations/`` and ``images/`` with symbolic links to SRC's files.
"""
import argparse
import glob
import json
import os
import sys


def select_locations(src, dst, locations):
    index = {}
    for p in sorted(glob.glob(os.path.join(src, "index*.json"))):
        with open(p) as f:
            for im in json.load(f)["images"]:
                index[im["image"]] = im
    if not index:
        raise FileNotFoundError("no index*.json in %s (not a bag_sim make_dataset folder)" % src)
    keep = set(int(l) for l in locations)
    for sub in ("annotations", "images"):
        os.makedirs(os.path.join(dst, sub), exist_ok=True)
    n = 0
    for name, im in sorted(index.items()):
        if im["location"] not in keep:
            continue
        stem = os.path.splitext(name)[0]
        for sub, fname in (("images", name), ("annotations", stem + ".xml")):
            target = os.path.abspath(os.path.join(src, sub, fname))
            link = os.path.join(dst, sub, fname)
            if not os.path.lexists(link):
                os.symlink(target, link)
        n += 1
    return n


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("src")
    p.add_argument("dst")
    p.add_argument("--locations", type=int, nargs="+", required=True)
    a = p.parse_args(argv)
    n = select_locations(a.src, a.dst, a.locations)
    print("%d images of locations %s -> %s" % (n, a.locations, a.dst))
    return 0


if __name__ == "__main__":
    sys.exit(main())
