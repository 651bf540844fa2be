"""Synthetic test fixtures (NOT training data): coloured rounded rectangles on a
textured background, with exact boxes, written as a LabelImg folder."""
import os

import cv2
import numpy as np

from bag_detector_py.voc import write_voc_xml

COLORS = [(200, 30, 40), (230, 120, 170), (40, 70, 200), (210, 210, 200), (230, 210, 40)]


def draw_scene(rng, width=320, height=240, n=(1, 3), sizes=((60, 40), (90, 60))):
    img = np.full((height, width, 3), 90, np.uint8)
    img = np.clip(img + rng.normal(0, 6, img.shape), 0, 255).astype(np.uint8)
    boxes = []
    for _ in range(rng.integers(n[0], n[1] + 1)):
        for _try in range(30):
            w, h = sizes[rng.integers(len(sizes))]
            if rng.random() < 0.5:
                w, h = h, w
            x0 = int(rng.integers(0, width - w)); y0 = int(rng.integers(0, height - h))
            b = [x0, y0, x0 + w, y0 + h]
            if all(b[2] < o[0] - 4 or b[0] > o[2] + 4 or b[3] < o[1] - 4 or b[1] > o[3] + 4 for o in boxes):
                break
        else:
            continue
        c = COLORS[rng.integers(len(COLORS))]
        cv2.rectangle(img, (b[0], b[1]), (b[2] - 1, b[3] - 1), c, -1)
        cv2.rectangle(img, (b[0] + 4, b[1] + 4), (b[2] - 5, b[3] - 5), tuple(int(v * 0.8) for v in c), 2)
        boxes.append(b)
    return img, np.array(boxes, np.float32).reshape(-1, 4)


def write_folder(folder, count, seed=0, **kw):
    os.makedirs(folder, exist_ok=True)
    rng = np.random.default_rng(seed)
    for i in range(count):
        img, boxes = draw_scene(rng, **kw)
        p = os.path.join(folder, "img_%04d.png" % i)
        cv2.imwrite(p, cv2.cvtColor(img, cv2.COLOR_RGB2BGR))
        write_voc_xml(os.path.join(folder, "img_%04d.xml" % i), p, img.shape[1], img.shape[0],
                      ["bag"] * len(boxes), boxes)
    return folder
