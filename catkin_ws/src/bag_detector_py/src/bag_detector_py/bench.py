"""Benchmark: median per-frame CPU latency (pre-processing, network, NMS measured
separately) at the model's input size on ONE thread, and mAP50 / mAP50-95 on a
held-out LabelImg test folder.

    rosrun bag_detector_py bench --test DIR [--weights model_data/bag_yolo.pt] [--json OUT]
"""
import argparse
import json
import os
import sys
import time

import numpy as np
import torch

from .data import read_rgb
from .metrics import evaluate, recall
from .train import MODEL_DATA
from .voc import load_voc_folder
from .yolo import YOLO


def max_detection_difference(a, b, images):
    """Largest |difference| (px, score) of two detectors' outputs over images; inf when
    they find a different number of boxes on one."""
    worst = 0.0
    for im in images:
        da, db = a.detect_array(im), b.detect_array(im)
        if da.shape != db.shape:
            return float("inf")
        if da.size:
            worst = max(worst, float(np.abs(da - db).max()))
    return worst


def main(argv=None):
    p = argparse.ArgumentParser(prog="bench", description="latency and test mAP of a trained model")
    p.add_argument("--test", nargs="+", required=True, help="LabelImg test folder(s)")
    p.add_argument("--weights", default=os.path.join(MODEL_DATA, "bag_yolo.pt"))
    p.add_argument("--threads", type=int, default=1, help="torch threads (the goal is stated for one core)")
    p.add_argument("--score-threshold", type=float, default=0.3, help="deployment threshold (latency run)")
    p.add_argument("--eval-threshold", type=float, default=0.01, help="score threshold for mAP")
    p.add_argument("--repeat", type=int, default=3, help="latency passes over the test images")
    p.add_argument("--max-images", type=int, default=100, help="images used for the latency run")
    p.add_argument("--device", default="cpu")
    p.add_argument("--json", help="write the numbers to this file")
    a = p.parse_args(argv)
    torch.set_num_threads(a.threads)
    yolo = YOLO(a.weights, score_threshold=a.score_threshold, device=a.device)
    anns = [x for f in a.test for x in load_voc_folder(f)]
    images = [read_rgb(x.image_path) for x in anns]
    ids = [x.class_ids(yolo.class_names) for x in anns]

    dets = [yolo.detect_array(im, score_threshold=a.eval_threshold) for im in images]
    gts = [(x.boxes, c) for x, c in zip(anns, ids)]
    m = evaluate(dets, gts, len(yolo.class_names))
    m["recall"] = recall(dets, gts, a.score_threshold)

    # The same weights in PyTorch's default NCHW layout, timed image by image in turn with
    # the deployed channels-last one (the machine's load is shared alike).
    nchw = YOLO(a.weights, score_threshold=a.score_threshold, device=a.device,
                memory_format=torch.contiguous_format)
    for im in images[:5]:  # warm-up
        yolo.detect_array(im)
        nchw.detect_array(im)
    t = {"preprocess": [], "network": [], "nms": [], "total": []}
    t_nchw = []
    lat_images = images[:a.max_images]
    for _ in range(a.repeat):
        for im in lat_images:
            t0 = time.perf_counter()
            yolo.detect_array(im)
            total = time.perf_counter() - t0
            for k, v in yolo.last_timing.items():
                t[k].append(v)
            t["total"].append(total)
            t0 = time.perf_counter()
            nchw.detect_array(im)
            t_nchw.append(time.perf_counter() - t0)
    med = {k: 1e3 * float(np.median(v)) for k, v in t.items()}
    p90 = {k: 1e3 * float(np.percentile(v, 90)) for k, v in t.items()}
    nchw_med = 1e3 * float(np.median(t_nchw))
    same = max_detection_difference(yolo, nchw, lat_images)
    h, w = images[0].shape[:2]
    res = {"weights": os.path.abspath(a.weights), "input_size": yolo.input_size, "image_size": [w, h],
           "threads": a.threads, "device": a.device, "frames_timed": len(t["total"]),
           "median_ms": med, "p90_ms": p90, "nchw_median_total_ms": nchw_med,
           "nchw_max_detection_difference_px": same, "test_images": len(images),
           "test_boxes": int(sum(len(x.boxes) for x in anns)),
           "map50": m["map50"], "map50_95": m["map50_95"], "recall": m["recall"],
           "recall_score_threshold": a.score_threshold}
    print("bag_detector_py bench: %d test images (%dx%d) -> input %d, %d thread(s), %s"
          % (len(images), w, h, yolo.input_size, a.threads, a.device))
    print("  median latency  preprocess %.2f ms  network %.2f ms  NMS %.2f ms  total %.2f ms  (p90 total %.2f ms)"
          % (med["preprocess"], med["network"], med["nms"], med["total"], p90["total"]))
    print("  NCHW layout, same images in turn: total %.2f ms median (channels-last %.2fx faster); "
          "largest detection difference %s" % (nchw_med, nchw_med / med["total"],
                                               "none" if same == 0 else "%.2g px" % same))
    print("  test mAP50 %.4f  mAP50-95 %.4f  (%d boxes); recall %.4f (score >= %.2f, IoU >= 0.5)"
          % (m["map50"], m["map50_95"], res["test_boxes"], m["recall"], a.score_threshold))
    goals = {"map50>=0.95": m["map50"] >= 0.95, "median_total<30ms": med["total"] < 30.0}
    print("  goals: " + ", ".join("%s %s" % (k, "met" if v else "NOT met") for k, v in goals.items()))
    res["goals"] = goals
    if a.json:
        os.makedirs(os.path.dirname(os.path.abspath(a.json)), exist_ok=True)
        with open(a.json, "w") as f:
            json.dump(res, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
