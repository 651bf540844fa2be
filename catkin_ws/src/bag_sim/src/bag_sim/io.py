"""Writers: organized PCD (PCL-readable), PNG pictures and JSON ground truth."""
import json
import os

import numpy as np

from .bag import PART_NAMES


def pack_rgb(rgb):
    """(H,W,3) uint8 -> (H,W) float32 with PCL's packed 0x00RRGGBB layout."""
    r = rgb[..., 0].astype(np.uint32)
    g = rgb[..., 1].astype(np.uint32)
    b = rgb[..., 2].astype(np.uint32)
    return ((r << 16) | (g << 8) | b).view(np.float32)


def write_pcd(path, points, rgb, binary=True):
    """Organized XYZRGB PCD v0.7 (WIDTH x HEIGHT = image size, NaN = invalid)."""
    H, W = points.shape[:2]
    rec = np.empty((H, W), dtype=[("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("rgb", "<f4")])
    rec["x"], rec["y"], rec["z"] = points[..., 0], points[..., 1], points[..., 2]
    rec["rgb"] = pack_rgb(rgb)
    header = ("# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z rgb\n"
              "SIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH %d\nHEIGHT %d\n"
              "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS %d\nDATA %s\n" % (W, H, W * H, "binary" if binary else "ascii"))
    with open(path, "wb") as f:
        f.write(header.encode("ascii"))
        if binary:
            f.write(rec.tobytes())
        else:
            rgbu = pack_rgb(rgb).view(np.uint32).ravel()
            P = points.reshape(-1, 3)
            lines = []
            for i in range(len(P)):
                x, y, z = P[i]
                if np.isfinite(z):
                    lines.append("%.6f %.6f %.6f %d" % (x, y, z, rgbu[i]))
                else:
                    lines.append("nan nan nan %d" % rgbu[i])
            f.write(("\n".join(lines) + "\n").encode("ascii"))


def read_pcd(path):
    """Reads what write_pcd wrote: returns (points (H,W,3), rgb (H,W,3))."""
    with open(path, "rb") as f:
        hdr = {}
        while True:
            line = f.readline().decode("ascii").strip()
            if line.startswith("#"):
                continue
            k, _, v = line.partition(" ")
            hdr[k] = v
            if k == "DATA":
                break
        W, H = int(hdr["WIDTH"]), int(hdr["HEIGHT"])
        if hdr["DATA"] == "binary":
            rec = np.frombuffer(f.read(W * H * 16), dtype=[("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("rgb", "<u4")])
            xyz = np.stack([rec["x"], rec["y"], rec["z"]], 1)
            c = rec["rgb"]
        else:
            rows = [ln.split() for ln in f.read().decode("ascii").strip().split("\n")]
            xyz = np.array([[float(v) for v in r[:3]] for r in rows], np.float32)
            c = np.array([int(r[3]) for r in rows], np.uint32)
    rgb = np.stack([(c >> 16) & 255, (c >> 8) & 255, c & 255], 1).astype(np.uint8)
    return xyz.reshape(H, W, 3), rgb.reshape(H, W, 3)


def depth_colormap(depth, zmin=None, zmax=None):
    import cv2
    d = np.nan_to_num(depth, nan=0.0)
    valid = d > 0
    if zmin is None:
        zmin = float(np.percentile(d[valid], 1)) if valid.any() else 0.0
    if zmax is None:
        zmax = float(np.percentile(d[valid], 99)) if valid.any() else 1.0
    g = (np.clip((d - zmin) / max(zmax - zmin, 1e-6), 0, 1) * 255).astype(np.uint8)
    c = cv2.applyColorMap(255 - g, cv2.COLORMAP_JET)[..., ::-1].copy()
    c[~valid] = 0
    return c


PART_COLOURS = {0: (0, 0, 0), 1: (90, 90, 90), 2: (150, 110, 60), 3: (40, 200, 40), 4: (250, 200, 0),
                5: (255, 0, 255), 6: (0, 200, 255), 7: (255, 80, 0), 8: (120, 120, 255), 9: (120, 100, 90)}


def part_overlay(rgb, part, boxes=None, alpha=0.55):
    import cv2
    lut = np.array([PART_COLOURS.get(i, (255, 255, 255)) for i in range(256)], np.uint8)
    col = lut[part]
    out = (rgb * (1 - alpha) + col * alpha).astype(np.uint8)
    for b in boxes or []:
        cv2.rectangle(out, (b["xmin"], b["ymin"]), (b["xmax"], b["ymax"]), (255, 255, 255), 1)
    y = 14
    for i, name in PART_NAMES.items():
        if i == 0:
            continue
        cv2.putText(out, name, (4, y), cv2.FONT_HERSHEY_SIMPLEX, 0.4, tuple(int(v) for v in PART_COLOURS[i]), 1)
        y += 14
    return out


def write_png(path, rgb):
    import cv2
    if rgb.ndim == 3:
        ok = cv2.imwrite(str(path), np.ascontiguousarray(rgb[..., ::-1]))
    else:
        ok = cv2.imwrite(str(path), rgb)
    if not ok:
        raise IOError("could not write %s" % path)


def frame_truth(scene, frame):
    """JSON-serialisable ground truth of one frame."""
    cam = frame.camera
    bags = []
    for k, b in enumerate(scene.bags):
        bags.append(dict(index=k, size=b.mesh.size, colour=b.colour, facing=b.facing, mass_kg=b.mesh.mass,
                         ice_volume_m3=b.mesh.ice_volume, com_base_link=b.com_world.tolist(),
                         pose_base_link=b.T.tolist(), support=b.support, tilt_deg=b.tilt_deg,
                         orientation_deg=b.orientation_deg))
    return dict(scene_spec=scene.spec, camera=dict(width=cam.width, height=cam.height, fx=cam.fx, fy=cam.fy,
                                                   cx=cam.cx, cy=cam.cy, frame_id=cam.frame_id,
                                                   T_base_optical=cam.T_base_opt.tolist()),
                bags=bags, boxes=frame.boxes, part_names=PART_NAMES)


def write_frame(out_dir, name, scene, frame, binary=True):
    """PCD + colour PNG + depth PNG (16-bit mm) + labels + JSON for one frame."""
    import cv2
    os.makedirs(out_dir, exist_ok=True)
    base = os.path.join(out_dir, name)
    write_pcd(base + ".pcd", frame.points, frame.rgb, binary=binary)
    write_png(base + "_color.png", frame.rgb)
    mm = np.nan_to_num(frame.depth * 1000.0, nan=0.0)
    cv2.imwrite(base + "_depth.png", np.clip(mm, 0, 65535).astype(np.uint16))
    cv2.imwrite(base + "_part.png", frame.part)
    cv2.imwrite(base + "_bagid.png", (frame.bag_id + 1).astype(np.uint16))
    np.save(base + "_normal.npy", frame.normal.astype(np.float16))
    with open(base + ".json", "w") as f:
        json.dump(frame_truth(scene, frame), f, indent=1)
    return base
