"""The ``YOLO`` class (keras-yolo3's yolo.py workflow): load a trained model once,
``detect_image`` on RGB numpy images. Timing of pre-processing, network and NMS is
kept per call in ``last_timing`` (seconds)."""
import os
import time

import numpy as np
import torch

from .anchors import read_anchors
from .augment import letterbox
from .model import TinyYolo, fuse_conv_bn
from .postprocess import decode, filter_detections, unletterbox
from .voc import read_classes


class WeightsError(RuntimeError):
    """The weights file is missing, unreadable or does not match the model."""


class InputImageError(ValueError):
    """The image given to detect_image cannot be used (empty, wrong shape or type)."""


def save_model(path, model, anchors, class_names, input_size, extra=None):
    """Deployable file: state dict + the config needed to rebuild the net (plain types)."""
    cfg = {"width": float(model.width), "input_size": int(input_size), "class_names": list(class_names),
           "anchors": np.asarray(anchors, float).reshape(-1, 2).tolist(),
           "anchors_per_scale": int(model.anchors_per_scale)}
    blob = {"format": "bag_detector_py/1", "config": cfg, "model": model.state_dict()}
    if extra:
        blob["extra"] = extra
    tmp = path + ".tmp"
    torch.save(blob, tmp)
    os.replace(tmp, path)


def load_model_file(path, device="cpu"):
    if not path or not os.path.isfile(path):
        raise WeightsError("weights file %r does not exist" % path)
    try:
        blob = torch.load(path, map_location=device, weights_only=True)
    except Exception as e:  # torch raises many types on corrupt files
        raise WeightsError("weights file %s is corrupt or not a bag_detector_py model (%s: %s)"
                           % (path, type(e).__name__, str(e).splitlines()[0] if str(e) else ""))
    if not isinstance(blob, dict) or "model" not in blob or "config" not in blob:
        raise WeightsError("weights file %s lacks 'model'/'config' entries; not written by bag_detector_py" % path)
    return blob


class YOLO:
    """Trained detector. ``anchors_path``/``classes_path`` may be None to use the ones
    stored in the weights file; when given they must agree with it."""

    def __init__(self, weights_path, anchors_path=None, classes_path=None, score_threshold=0.3,
                 nms_threshold=0.45, input_size=None, device="cpu", num_threads=None,
                 memory_format=torch.channels_last):
        if not 0.0 <= score_threshold <= 1.0:
            raise ValueError("score_threshold must be in [0, 1], got %r" % score_threshold)
        if not 0.0 < nms_threshold <= 1.0:
            raise ValueError("nms_threshold must be in (0, 1], got %r" % nms_threshold)
        if device.startswith("cuda") and not torch.cuda.is_available():
            raise ValueError("device %r requested but CUDA is not available" % device)
        if num_threads:
            torch.set_num_threads(int(num_threads))
        self.device = torch.device(device)
        blob = load_model_file(weights_path, self.device)
        cfg = blob["config"]
        self.class_names = list(cfg["class_names"])
        self.anchors = np.asarray(cfg["anchors"], np.float32).reshape(-1, 2)
        if classes_path:
            names = read_classes(classes_path)
            if names != self.class_names:
                raise WeightsError("classes file %s %s does not match the weights' classes %s"
                                   % (classes_path, names, self.class_names))
        if anchors_path:
            a = read_anchors(anchors_path)
            if a.shape != self.anchors.shape or not np.allclose(a, self.anchors, atol=0.51):
                raise WeightsError("anchors file %s does not match the anchors the weights were trained with %s"
                                   % (anchors_path, np.round(self.anchors).astype(int).tolist()))
        self.input_size = int(input_size or cfg["input_size"])
        if self.input_size % 32 or self.input_size < 64:
            raise ValueError("input_size must be a multiple of 32 and >= 64, got %r" % self.input_size)
        self.model = TinyYolo(len(self.class_names), cfg.get("anchors_per_scale", 3), cfg["width"])
        try:
            self.model.load_state_dict(blob["model"])
        except Exception as e:
            raise WeightsError("weights file %s does not fit the network (%s)" % (weights_path, str(e).splitlines()[0]))
        self.model.eval()
        fuse_conv_bn(self.model)  # BN folded into the convs: same output, a few % faster
        # Channels-last (NHWC) by default: PyTorch's CPU max-pool and 1x1 convolutions have
        # vectorized kernels only for it; on one core the net runs in about half the time
        # (outputs within 1e-5; `bench` times both formats side by side).
        self.memory_format = memory_format
        self.model.to(self.device, memory_format=memory_format).eval()
        self.score_threshold = float(score_threshold)
        self.nms_threshold = float(nms_threshold)
        self.last_timing = {"preprocess": 0.0, "network": 0.0, "nms": 0.0}

    @staticmethod
    def check_image(image):
        if not isinstance(image, np.ndarray):
            raise InputImageError("image must be a numpy array, got %s" % type(image).__name__)
        if image.ndim != 3 or image.shape[2] != 3:
            raise InputImageError("image must be HxWx3 RGB, got shape %s" % (image.shape,))
        if image.shape[0] == 0 or image.shape[1] == 0:
            raise InputImageError("image is empty (shape %s)" % (image.shape,))
        if image.dtype != np.uint8:
            raise InputImageError("image must be uint8, got %s" % image.dtype)

    @torch.inference_mode()
    def detect_array(self, image, score_threshold=None):
        """HxWx3 uint8 RGB -> (M,6) float array ``x1 y1 x2 y2 score cls`` in image pixels."""
        self.check_image(image)
        h, w = image.shape[:2]
        t0 = time.perf_counter()
        lb, s, pad = letterbox(image, self.input_size)
        x = torch.from_numpy(lb).to(self.device).permute(2, 0, 1).unsqueeze(0).float().div_(255.0)
        x = x.contiguous(memory_format=self.memory_format)
        t1 = time.perf_counter()
        pred = decode(self.model(x), self.anchors, len(self.class_names))[0]
        if self.device.type == "cuda":
            torch.cuda.synchronize()
        pred = pred.cpu().numpy()
        t2 = time.perf_counter()
        thr = self.score_threshold if score_threshold is None else score_threshold
        det = unletterbox(filter_detections(pred, thr, self.nms_threshold), s, pad, w, h)
        t3 = time.perf_counter()
        self.last_timing = {"preprocess": t1 - t0, "network": t2 - t1, "nms": t3 - t2}
        return det

    def detect_image(self, image):
        """image: HxWx3 uint8 RGB. Returns a list of dicts
        ``{xmin, ymin, xmax, ymax, probability, id, Class}`` in image pixels, best first."""
        out = []
        for x1, y1, x2, y2, score, c in self.detect_array(image):
            out.append({"xmin": int(round(x1)), "ymin": int(round(y1)), "xmax": int(round(x2)),
                        "ymax": int(round(y2)), "probability": float(score), "id": int(c),
                        "Class": self.class_names[int(c)]})
        return out


def draw_detections(image, detections, color=(255, 0, 0)):
    """Annotated copy of an RGB image: boxes, labels and the box centre (the grasp pixel)."""
    import cv2
    out = image.copy()
    for d in detections:
        cv2.rectangle(out, (d["xmin"], d["ymin"]), (d["xmax"], d["ymax"]), color, 2)
        cv2.putText(out, "%s %.2f" % (d["Class"], d["probability"]), (d["xmin"], max(12, d["ymin"] - 4)),
                    cv2.FONT_HERSHEY_SIMPLEX, 0.5, color, 1, cv2.LINE_AA)
        cx, cy = (d["xmin"] + d["xmax"]) // 2, (d["ymin"] + d["ymax"]) // 2
        cv2.circle(out, (cx, cy), 4, (255, 0, 0), -1)
    return out
