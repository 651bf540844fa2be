"""Training data: LabelImg folders -> letterboxed samples, split by source image,
on-line augmentation, batches."""
import os

import cv2
import numpy as np
import torch

from .augment import AugmentConfig, letterbox, random_augment
from .voc import load_voc_folder


class Sample:
    """One source image letterboxed to the input size (RGB uint8) with boxes in input pixels."""

    __slots__ = ("name", "image", "boxes", "labels", "orig_boxes", "scale", "pad", "width", "height")

    def __init__(self, name, image, boxes, labels, orig_boxes, scale, pad, width, height):
        self.name, self.image, self.boxes, self.labels = name, image, boxes, labels
        self.orig_boxes, self.scale, self.pad, self.width, self.height = orig_boxes, scale, pad, width, height


def read_rgb(path):
    img = cv2.imread(path, cv2.IMREAD_COLOR)
    if img is None:
        raise IOError("cannot read image %s" % path)
    return cv2.cvtColor(img, cv2.COLOR_BGR2RGB)


def load_samples(folders, class_names, input_size):
    """All annotated images of one or more LabelImg folders, letterboxed once."""
    if isinstance(folders, str):
        folders = [folders]
    out = []
    for folder in folders:
        for ann in load_voc_folder(folder):
            img = read_rgb(ann.image_path)
            h, w = img.shape[:2]
            lb, s, pad = letterbox(img, input_size)
            boxes = ann.boxes * s + np.array([pad[0], pad[1], pad[0], pad[1]], np.float32)
            out.append(Sample(os.path.relpath(ann.image_path, folder) if len(folders) == 1 else ann.image_path,
                              lb, boxes.astype(np.float32), ann.class_ids(class_names), ann.boxes.copy(),
                              s, pad, w, h))
    return out


def split_by_source(samples, val_fraction=0.15, seed=0):
    """85/15 split of source images (before any augmentation)."""
    idx = np.random.default_rng(seed).permutation(len(samples))
    n_val = max(1, int(round(val_fraction * len(samples)))) if len(samples) > 1 else 0
    val = sorted(idx[:n_val].tolist())
    train = sorted(idx[n_val:].tolist())
    return [samples[i] for i in train], [samples[i] for i in val]


def to_tensor(images):
    """list of HxWx3 uint8 RGB -> float tensor B,3,H,W in [0,1]."""
    a = np.stack(images).astype(np.float32) / 255.0
    return torch.from_numpy(a).permute(0, 3, 1, 2).contiguous()


def make_batch(items):
    """items: list of (image, boxes, labels) -> (images tensor, targets (T,6))."""
    imgs, rows = [], []
    for i, (img, boxes, labels) in enumerate(items):
        imgs.append(img)
        for b, c in zip(np.asarray(boxes).reshape(-1, 4), np.asarray(labels).reshape(-1)):
            rows.append([i, c, *b])
    t = torch.tensor(rows, dtype=torch.float32) if rows else torch.zeros((0, 6))
    return to_tensor(imgs), t


def batches(samples, batch_size, rng, augment=True, aug_cfg=None, shuffle=True):
    order = rng.permutation(len(samples)) if shuffle else np.arange(len(samples))
    cfg = aug_cfg or AugmentConfig()
    for start in range(0, len(order), batch_size):
        items = []
        for i in order[start:start + batch_size]:
            s = samples[i]
            if augment:
                items.append(random_augment(s.image, s.boxes, s.labels, rng, cfg))
            else:
                items.append((s.image, s.boxes, s.labels))
        yield make_batch(items)
