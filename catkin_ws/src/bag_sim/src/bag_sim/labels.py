"""Ground-truth labels of a rendered frame: the exact 2D box of each bag's visible pixels."""
import numpy as np

from .bag import PART_TUBE


def boxes_from_labels(scene, bag_id, part):
    """Exact 2D boxes of the visible pixels of each bag (tubing excluded)."""
    out = []
    m_all = (bag_id >= 0) & (part != PART_TUBE)
    for k, b in enumerate(scene.bags):
        m = m_all & (bag_id == k)
        cnt = int(m.sum())
        if cnt == 0:
            continue
        ys, xs = np.nonzero(m.any(1))[0], np.nonzero(m.any(0))[0]
        out.append(dict(bag_id=k, xmin=int(xs[0]), ymin=int(ys[0]), xmax=int(xs[-1]), ymax=int(ys[-1]),
                        size=b.mesh.size, colour=b.colour, facing=b.facing, pixels=cnt))
    return out
