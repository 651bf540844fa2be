"""Training script (keras-yolo3 ``train.py`` workflow in PyTorch).

    rosrun bag_detector_py train --data DIR [DIR ...] [--test DIR] [--epochs 250] ...

Source images are split 85/15 by image *before* augmentation (augmentation is applied
on-line to the training split only, so no augmented copy of a validation image is ever
trained on). Anchors come from IoU k-means on the training boxes. Adam, lr 1e-4 by
default (the paper), checkpoints every ``--save-every`` epochs, the lowest-validation-loss
model exported to ``--weights-out``, ``--resume`` continues from the last checkpoint,
``--init-weights`` starts from an exported model (fine-tuning on new data) instead of a
random initialisation.
"""
import argparse
import json
import os
import sys
import time

import numpy as np
import torch

from .anchors import avg_iou, kmeans_iou, read_anchors, write_anchors
from .augment import AugmentConfig
from .data import batches, load_samples, make_batch, split_by_source
from .loss import YoloLoss
from .metrics import evaluate
from .model import TinyYolo, count_parameters
from .postprocess import decode, filter_detections, unletterbox
from .voc import read_classes
from .yolo import save_model

PKG_DIR = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
MODEL_DATA = os.path.join(PKG_DIR, "model_data")


def pick_device(name):
    if name == "auto":
        return torch.device("cuda" if torch.cuda.is_available() else "cpu")
    if name.startswith("cuda") and not torch.cuda.is_available():
        raise SystemExit("--device %s: CUDA is not available" % name)
    return torch.device(name)


@torch.no_grad()
def predict_samples(model, samples, anchors, num_classes, device, score_thresh=0.01, nms_thresh=0.45,
                    batch_size=16):
    """Detections (original image pixels) for letterboxed samples, one (M,6) array each."""
    model.eval()
    out = []
    for i in range(0, len(samples), batch_size):
        chunk = samples[i:i + batch_size]
        x, _ = make_batch([(s.image, s.boxes, s.labels) for s in chunk])
        pred = decode(model(x.to(device)), anchors, num_classes).cpu().numpy()
        for s, p in zip(chunk, pred):
            d = filter_detections(p, score_thresh, nms_thresh)
            out.append(unletterbox(d, s.scale, s.pad, s.width, s.height))
    return out


def eval_map(model, samples, anchors, num_classes, device):
    if not samples:
        return {"map50": float("nan"), "map50_95": float("nan")}
    det = predict_samples(model, samples, anchors, num_classes, device)
    r = evaluate(det, [(s.orig_boxes, s.labels) for s in samples], num_classes)
    return {"map50": r["map50"], "map50_95": r["map50_95"]}


@torch.no_grad()
def eval_loss(model, samples, loss_fn, device, batch_size):
    model.eval()
    tot, n = 0.0, 0
    rng = np.random.default_rng(0)
    for x, t in batches(samples, batch_size, rng, augment=False, shuffle=False):
        loss, _ = loss_fn(model(x.to(device)), t)
        tot += float(loss) * x.shape[0]
        n += x.shape[0]
    return tot / max(n, 1)


def plot_curves(history, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    ep = [h["epoch"] for h in history]
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    ax[0].plot(ep, [h["train_loss"] for h in history], label="training loss")
    ax[0].plot(ep, [h["val_loss"] for h in history], label="validation loss")
    ax[0].set_xlabel("epoch"), ax[0].set_ylabel("YOLOv3 loss"), ax[0].set_yscale("log")
    ax[0].legend(), ax[0].grid(alpha=0.3), ax[0].set_title("Training and validation loss")
    m = [h for h in history if h.get("val_map50") is not None]
    if m:
        ax[1].plot([h["epoch"] for h in m], [h["val_map50"] for h in m], "o-", label="val mAP50")
        ax[1].plot([h["epoch"] for h in m], [h["val_map50_95"] for h in m], "s-", label="val mAP50-95")
        ax[1].legend()
    ax[1].set_xlabel("epoch"), ax[1].set_ylim(0, 1), ax[1].grid(alpha=0.3)
    ax[1].set_title("Validation mAP")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def initial_model(path, a, class_names):
    """The exported model `path` (yolo.load_model_file) to fine-tune, refused unless its
    width, input size and classes are the run's."""
    from .yolo import load_model_file
    blob = load_model_file(path)
    cfg = blob["config"]
    if (float(cfg["width"]), int(cfg["input_size"]), list(cfg["class_names"])) != (a.width, a.input_size, class_names):
        raise SystemExit("--init-weights %s: width %s, input size %s, classes %s do not match the run's %s, %s, %s"
                         % (path, cfg["width"], cfg["input_size"], cfg["class_names"], a.width, a.input_size,
                            class_names))
    return blob


def build_parser():
    p = argparse.ArgumentParser(prog="train", description=__doc__.split("\n\n")[0])
    p.add_argument("--data", nargs="+", required=True, help="LabelImg folder(s): the train+validation pool")
    p.add_argument("--test", nargs="*", default=[], help="held-out LabelImg folder(s) (other seeds/locations)")
    p.add_argument("--classes", default=os.path.join(MODEL_DATA, "bag_classes.txt"))
    p.add_argument("--anchors", default=os.path.join(MODEL_DATA, "bag_anchors.txt"),
                   help="anchors file, (re)written by IoU k-means on the training boxes unless --keep-anchors")
    p.add_argument("--keep-anchors", action="store_true", help="read --anchors instead of running k-means")
    p.add_argument("--weights-out", default=os.path.join(MODEL_DATA, "bag_yolo.pt"),
                   help="the best-validation model is exported here")
    p.add_argument("--log-dir", default="logs/bag_yolo", help="checkpoints, curves, history")
    p.add_argument("--epochs", type=int, default=250)
    p.add_argument("--batch-size", type=int, default=16)
    p.add_argument("--lr", type=float, default=1e-4, help="Adam learning rate (paper: 1e-4)")
    p.add_argument("--lr-schedule", choices=("constant", "cosine"), default="constant",
                   help="constant (paper) or cosine decay to lr/20 over --epochs")
    p.add_argument("--input-size", type=int, default=320)
    p.add_argument("--width", type=float, default=0.375, help="channel multiplier of tiny-YOLOv3")
    p.add_argument("--val-fraction", type=float, default=0.15)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--save-every", type=int, default=50)
    p.add_argument("--eval-every", type=int, default=5, help="validation mAP every N epochs (and the last)")
    p.add_argument("--resume", action="store_true", help="continue from LOG_DIR/last.pt")
    p.add_argument("--init-weights", default=None,
                   help="start from this exported model (its network weights and anchors; --width, "
                        "--input-size and the classes must match it) instead of a random initialisation")
    p.add_argument("--device", default="auto", help="auto, cpu, cuda, cuda:0")
    p.add_argument("--threads", type=int, default=2, help="torch CPU threads")
    p.add_argument("--max-minutes", type=float, default=0, help="stop after this wall time (0 = no limit)")
    p.add_argument("--no-augment", action="store_true")
    return p


def main(argv=None):
    a = build_parser().parse_args(argv)
    for name in ("epochs", "batch_size", "input_size", "save_every", "eval_every", "threads"):
        if getattr(a, name) <= 0:
            raise SystemExit("--%s must be positive" % name.replace("_", "-"))
    if a.input_size % 32:
        raise SystemExit("--input-size must be a multiple of 32")
    if not 0 < a.val_fraction < 1:
        raise SystemExit("--val-fraction must be in (0, 1)")
    torch.set_num_threads(a.threads)
    torch.manual_seed(a.seed)
    device = pick_device(a.device)
    os.makedirs(a.log_dir, exist_ok=True)
    class_names = read_classes(a.classes)
    nc = len(class_names)

    t_load = time.time()
    pool = load_samples(a.data, class_names, a.input_size)
    train_s, val_s = split_by_source(pool, a.val_fraction, a.seed)
    test_s = load_samples(a.test, class_names, a.input_size) if a.test else []
    print("data: %d source images -> %d train / %d val (split by source image), %d test; %.1fs"
          % (len(pool), len(train_s), len(val_s), len(test_s), time.time() - t_load))
    with open(os.path.join(a.log_dir, "split.json"), "w") as f:
        json.dump({"train": [s.name for s in train_s], "val": [s.name for s in val_s]}, f, indent=0)

    ckpt_last = os.path.join(a.log_dir, "last.pt")
    state, init = None, None
    if a.init_weights and a.resume:
        raise SystemExit("--init-weights and --resume exclude each other (a resumed run has its own weights)")
    if a.resume:
        if not os.path.isfile(ckpt_last):
            raise SystemExit("--resume: %s does not exist" % ckpt_last)
        state = torch.load(ckpt_last, map_location=device, weights_only=False)
        anchors = np.asarray(state["anchors"], np.float32)
        print("resuming from %s at epoch %d" % (ckpt_last, state["epoch"]))
    elif a.init_weights:
        init = initial_model(a.init_weights, a, class_names)
        anchors = np.asarray(init["config"]["anchors"], np.float32).reshape(-1, 2)
        write_anchors(a.anchors, anchors)
        print("initialised from %s (its anchors %s -> %s)" % (a.init_weights, anchors.astype(int).tolist(), a.anchors))
    elif a.keep_anchors:
        anchors = read_anchors(a.anchors)
    else:
        wh = np.concatenate([s.boxes[:, 2:] - s.boxes[:, :2] for s in train_s], 0)
        anchors = kmeans_iou(wh, 6, seed=a.seed)
        write_anchors(a.anchors, anchors)
        anchors = read_anchors(a.anchors)  # the rounded values that are deployed
        print("k-means anchors %s (mean IoU %.3f) -> %s" % (anchors.astype(int).tolist(), avg_iou(wh, anchors), a.anchors))

    model = TinyYolo(nc, 3, a.width).to(device)
    if init:
        model.load_state_dict(init["model"])
    opt = torch.optim.Adam(model.parameters(), lr=a.lr)
    loss_fn = YoloLoss(anchors, nc, a.input_size)

    def lr_at(ep):
        if a.lr_schedule == "constant":
            return a.lr
        f = (ep - 1) / max(1, a.epochs - 1)
        return a.lr * (0.05 + 0.95 * 0.5 * (1 + np.cos(np.pi * f)))
    history, best_val, start_epoch = [], float("inf"), 0
    if state:
        model.load_state_dict(state["model"])
        opt.load_state_dict(state["optimizer"])
        history, best_val, start_epoch = state["history"], state["best_val"], state["epoch"]
    print("model: tiny-YOLOv3 x%.3f, %d parameters, input %d, device %s"
          % (a.width, count_parameters(model), a.input_size, device))
    rng = np.random.default_rng(a.seed + 1000 * start_epoch)
    aug = AugmentConfig()
    from bag_sim.progress import progress
    t0 = time.time()
    prior_time = history[-1]["time_s"] if history else 0.0
    epoch = start_epoch
    for epoch in range(start_epoch + 1, a.epochs + 1):
        model.train()
        for g in opt.param_groups:
            g["lr"] = lr_at(epoch)
        tot, n, parts_sum = 0.0, 0, {}
        nb = (len(train_s) + a.batch_size - 1) // a.batch_size
        bar = progress(batches(train_s, a.batch_size, rng, augment=not a.no_augment, aug_cfg=aug), total=nb,
                   desc="epoch %d/%d" % (epoch, a.epochs), leave=False, file=sys.stdout, mininterval=2.0)
        for x, t in bar:
            loss, parts = loss_fn(model(x.to(device)), t)
            opt.zero_grad(set_to_none=True)
            loss.backward()
            opt.step()
            tot += loss.item() * x.shape[0]
            n += x.shape[0]
            for k, v in parts.items():
                parts_sum[k] = parts_sum.get(k, 0.0) + v * x.shape[0]
            bar.set_postfix(loss="%.3f" % (tot / n))
        train_loss = tot / max(n, 1)
        val_loss = eval_loss(model, val_s, loss_fn, device, a.batch_size)
        rec = {"epoch": epoch, "lr": lr_at(epoch), "train_loss": train_loss, "val_loss": val_loss,
               "train_parts": {k: v / max(n, 1) for k, v in parts_sum.items()},
               "time_s": prior_time + time.time() - t0, "val_map50": None, "val_map50_95": None}
        out_of_time = a.max_minutes > 0 and (time.time() - t0) / 60.0 >= a.max_minutes
        last = epoch == a.epochs or out_of_time
        if epoch % a.eval_every == 0 or last:
            m = eval_map(model, val_s, anchors, nc, device)
            rec["val_map50"], rec["val_map50_95"] = m["map50"], m["map50_95"]
        history.append(rec)
        is_best = val_loss < best_val
        if is_best:
            best_val = val_loss
            save_model(a.weights_out, model, anchors, class_names, a.input_size,
                       extra={"epoch": epoch, "val_loss": val_loss, "seed": a.seed})
        print("epoch %3d  train %.4f  val %.4f%s%s  %.0fs" % (
            epoch, train_loss, val_loss,
            "  mAP50 %.3f mAP50-95 %.3f" % (rec["val_map50"], rec["val_map50_95"]) if rec["val_map50"] is not None else "",
            "  *best" if is_best else "", rec["time_s"]), flush=True)
        state = {"model": model.state_dict(), "optimizer": opt.state_dict(), "epoch": epoch, "history": history,
                 "best_val": best_val, "anchors": anchors.tolist(), "args": vars(a)}
        torch.save(state, ckpt_last + ".tmp")
        os.replace(ckpt_last + ".tmp", ckpt_last)
        if epoch % a.save_every == 0:
            torch.save(state, os.path.join(a.log_dir, "ep%03d.pt" % epoch))
        plot_curves(history, os.path.join(a.log_dir, "loss_curves.png"))
        if out_of_time:
            print("--max-minutes %.1f reached after epoch %d" % (a.max_minutes, epoch))
            break

    # final report on the exported best model
    from .yolo import load_model_file
    blob = load_model_file(a.weights_out, device)
    best = TinyYolo(nc, 3, blob["config"]["width"]).to(device)
    best.load_state_dict(blob["model"])
    summary = {"best_epoch": blob.get("extra", {}).get("epoch"), "best_val_loss": best_val,
               "last_epoch": epoch, "final_train_loss": history[-1]["train_loss"] if history else None,
               "final_val_loss": history[-1]["val_loss"] if history else None,
               "val": eval_map(best, val_s, anchors, nc, device),
               "test": eval_map(best, test_s, anchors, nc, device) if test_s else None,
               "n_train": len(train_s), "n_val": len(val_s), "n_test": len(test_s),
               "parameters": count_parameters(best), "train_time_s": history[-1]["time_s"] if history else 0,
               "anchors": anchors.tolist(), "args": vars(a)}
    with open(os.path.join(a.log_dir, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)
    with open(os.path.join(a.log_dir, "history.json"), "w") as f:
        json.dump(history, f, indent=0)
    print("best epoch %s: val mAP50 %.3f mAP50-95 %.3f%s" % (
        summary["best_epoch"], summary["val"]["map50"], summary["val"]["map50_95"],
        "; test mAP50 %.3f mAP50-95 %.3f" % (summary["test"]["map50"], summary["test"]["map50_95"]) if test_s else ""))
    print("model -> %s  curves -> %s" % (a.weights_out, os.path.join(a.log_dir, "loss_curves.png")))
    return 0


if __name__ == "__main__":
    sys.exit(main())
