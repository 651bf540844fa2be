"""Detector dataset writer: images + Pascal VOC XML (LabelImg format) + YOLO txt.

Layout of DIR:
  images/NNNNNN.jpg          colour images (the D435 colour model, no depth needed)
  annotations/NNNNNN.xml     Pascal VOC, as LabelImg writes it
  labels/NNNNNN.txt          YOLO: "class cx cy w h" normalised to [0,1]
  classes.txt                one class name per line (default: "bag")
  index.json                 per image: seed, location, camera (view and pose), bags (size,
                             colour, facing), boxes
Camera per image: with probability `drawn_fraction` a pose drawn from physics.yaml's camera
spans by camera_pose.sample_pose (the rule every drawn scene uses), else a near-vertical
variation of the calibrated pose (near_vertical_pose), on a stream of its own
([seed, index, camera_pose.POSE_STREAM]), so the scenes do not depend on the fraction.
Box convention: xmin/ymin = first pixel column/row of the bag, xmax/ymax = last + 1
(pixel edges), so w = xmax - xmin; VOC and YOLO files describe the same box.
"""
import json
import os
from xml.sax.saxutils import escape

import numpy as np

from .camera import Camera, render, d435
from .camera_pose import POSE_STREAM, optical_pose, sample_pose
from .config import load_physics, load_extrinsics
from .geometry import make_T, rot_x, rot_y, rot_z
from .scene import random_spec, build_scene, LOCATIONS, BAG_COLOURS, WORKSPACE_CENTER


CAMERA_VIEWS = ("near_vertical", "drawn")


def near_vertical_pose(rng, base_T_opt):
    """Random variation of the calibrated pose: height 0.45-0.90 m above the table,
    +-10 deg tilt, any yaw, +-8 cm shift (viewpoint diversity for the detector)."""
    R = base_T_opt[:3, :3] @ rot_z(rng.uniform(0, 2 * np.pi)) @ rot_x(np.radians(rng.uniform(-10, 10))) \
        @ rot_y(np.radians(rng.uniform(-10, 10)))
    tgt = np.array([WORKSPACE_CENTER[0] + rng.uniform(-0.08, 0.08), rng.uniform(-0.08, 0.08), 0.0])
    h = rng.uniform(0.45, 0.90)
    z_axis = R[:, 2]
    pos = tgt - z_axis * (h / max(-z_axis[2], 0.5))
    return make_T(R, pos)


def image_camera(seed, index, rng, base_T_opt, drawn_fraction, physics=None):
    """(view, base_link -> optical 4x4, pose) of image `index`: `drawn` (camera_pose's spans,
    pose = its elevation/distance/yaw/look_at) with probability drawn_fraction, else
    `near_vertical` (near_vertical_pose with the image's scene rng, pose = None)."""
    if not 0.0 <= drawn_fraction <= 1.0:
        raise ValueError("drawn_fraction must be in [0, 1], got %r" % drawn_fraction)
    pose_rng = np.random.default_rng([int(seed), int(index), POSE_STREAM])
    if pose_rng.uniform() < drawn_fraction:
        pose = sample_pose(pose_rng, physics)
        return "drawn", optical_pose(**pose), pose
    return "near_vertical", near_vertical_pose(rng, base_T_opt), None


def elevation_deg(T_base_opt):
    """Angle of the optical axis above the table plane (90 = straight down)."""
    return float(np.degrees(np.arcsin(np.clip(-T_base_opt[2, 2], -1.0, 1.0))))


def voc_xml(filename, path, width, height, boxes, class_name, folder="images"):
    objs = []
    for b in boxes:
        objs.append(
            "\t<object>\n\t\t<name>%s</name>\n\t\t<pose>Unspecified</pose>\n\t\t<truncated>%d</truncated>\n"
            "\t\t<difficult>0</difficult>\n\t\t<bndbox>\n\t\t\t<xmin>%d</xmin>\n\t\t\t<ymin>%d</ymin>\n"
            "\t\t\t<xmax>%d</xmax>\n\t\t\t<ymax>%d</ymax>\n\t\t</bndbox>\n\t</object>\n"
            % (escape(class_name), int(b.get("truncated", 0)), b["xmin"], b["ymin"], b["xmax"], b["ymax"]))
    return ("<annotation>\n\t<folder>%s</folder>\n\t<filename>%s</filename>\n\t<path>%s</path>\n"
            "\t<source>\n\t\t<database>Unknown</database>\n\t</source>\n\t<size>\n\t\t<width>%d</width>\n"
            "\t\t<height>%d</height>\n\t\t<depth>3</depth>\n\t</size>\n\t<segmented>0</segmented>\n%s"
            "</annotation>\n" % (escape(folder), escape(filename), escape(path), width, height, "".join(objs)))


def yolo_txt(boxes, width, height, class_id=0):
    lines = []
    for b in boxes:
        cx = (b["xmin"] + b["xmax"]) / 2.0 / width
        cy = (b["ymin"] + b["ymax"]) / 2.0 / height
        lines.append("%d %.6f %.6f %.6f %.6f" % (class_id, cx, cy, (b["xmax"] - b["xmin"]) / width,
                                                  (b["ymax"] - b["ymin"]) / height))
    return "\n".join(lines) + ("\n" if lines else "")


def image_spec(seed, index, p_empty=0.06):
    """Scene spec and meta for image `index` of a dataset seeded with `seed`."""
    rng = np.random.default_rng([int(seed), int(index), 4242])
    loc = int(rng.integers(len(LOCATIONS)))
    n = 0 if rng.uniform() < p_empty else int(rng.integers(1, 5))
    facing = "down" if rng.uniform() < 0.35 else "up"
    mode = rng.uniform()
    sub_seed = int(rng.integers(1 << 30))
    if n == 1 and mode < 0.35:
        spec = random_spec(sub_seed, size=["small", "big"][rng.integers(2)],
                           colour=BAG_COLOURS[rng.integers(5)], tilt_deg=float(rng.choice([0, 10, 20, 30])),
                           orientation_deg=float(rng.uniform(0, 360)), facing=facing,
                           distractors=int(rng.integers(0, 3)), location=loc, resolution=0.004)
    elif n == 1 and mode < 0.55:
        spec = random_spec(sub_seed, size=["small", "big"][rng.integers(2)],
                           colour=BAG_COLOURS[rng.integers(5)], random_tilt=True, facing=facing,
                           distractors=int(rng.integers(0, 3)), location=loc, resolution=0.004)
    else:
        spec = random_spec(sub_seed, n_bags=max(n, 1) if n else 1, support="table", facing=facing,
                           sizes=("small", "big"), colours=BAG_COLOURS,
                           distractors=int(rng.integers(0, 4)), location=loc, resolution=0.004)
        if n == 0:
            spec["bags"] = []
            if not spec["distractors"] and rng.uniform() < 0.7:
                spec = random_spec(sub_seed, n_bags=1, distractors=int(rng.integers(1, 4)),
                                   location=loc, resolution=0.004)
                spec["bags"] = []
        else:
            for b in spec["bags"]:
                b["facing"] = "down" if rng.uniform() < 0.35 else "up"
    return spec, rng


def make_dataset(out, count, seed=0, width=424, height=240, class_name="bag", min_pixels=60,
                 jpeg_quality=92, progress=True, start=0, drawn_fraction=0.0):
    """Writes `count` images (indices start..start+count-1), a share `drawn_fraction` of them
    through a drawn camera (image_camera). Returns the index list."""
    import cv2
    if not 0.0 <= drawn_fraction <= 1.0:
        raise ValueError("drawn_fraction must be in [0, 1], got %r" % drawn_fraction)
    for sub in ("images", "annotations", "labels"):
        os.makedirs(os.path.join(out, sub), exist_ok=True)
    with open(os.path.join(out, "classes.txt"), "w") as f:
        f.write(class_name + "\n")
    phys = load_physics()
    ex = load_extrinsics()
    cam0 = d435(width, height, extrinsics=ex, physics=phys)
    index = []
    it = range(start, start + count)
    if progress:
        from .progress import progress
        it = progress(it, desc="bag_sim dataset", unit="img")
    for i in it:
        spec, rng = image_spec(seed, i)
        scene = build_scene(spec)
        cam = Camera(**{k: getattr(cam0, k) for k in cam0.__dataclass_fields__ if k != "_dirs"})
        view, cam.T_base_opt, pose = image_camera(seed, i, rng, ex["T_base_opt"], drawn_fraction, phys)
        fr = render(scene, cam, seed=i, noise=True, physics=phys, depth=False)
        boxes = []
        for b in fr.boxes:
            if b["pixels"] < min_pixels:
                continue
            bb = dict(b, xmax=b["xmax"] + 1, ymax=b["ymax"] + 1)
            bb["truncated"] = int(b["xmin"] == 0 or b["ymin"] == 0 or b["xmax"] == width - 1
                                  or b["ymax"] == height - 1)
            boxes.append(bb)
        name = "%06d" % i
        img_path = os.path.abspath(os.path.join(out, "images", name + ".jpg"))
        cv2.imwrite(img_path, np.ascontiguousarray(fr.rgb[..., ::-1]), [cv2.IMWRITE_JPEG_QUALITY, jpeg_quality])
        with open(os.path.join(out, "annotations", name + ".xml"), "w") as f:
            f.write(voc_xml(name + ".jpg", img_path, width, height, boxes, class_name))
        with open(os.path.join(out, "labels", name + ".txt"), "w") as f:
            f.write(yolo_txt(boxes, width, height))
        index.append(dict(image=name + ".jpg", seed=int(seed), index=int(i), location=int(spec["location"]),
                          location_name=LOCATIONS[spec["location"]]["name"],
                          camera=dict(view=view, elevation_deg=elevation_deg(cam.T_base_opt), pose=pose),
                          bags=[dict(size=b["size"], colour=b["colour"], facing=b["facing"]) for b in spec["bags"]],
                          boxes=[{k: b[k] for k in ("xmin", "ymin", "xmax", "ymax", "size", "colour", "facing")}
                                 for b in boxes]))
    with open(os.path.join(out, "index.json" if start == 0 else "index_%06d.json" % start), "w") as f:
        json.dump(dict(seed=int(seed), count=int(count), width=width, height=height, class_name=class_name,
                       drawn_fraction=float(drawn_fraction), images=index), f, indent=0)
    return index
