"""Pascal VOC (LabelImg) annotations: read, write, and keras-yolo3 / YOLO-txt conversion.

A LabelImg folder holds images and one ``<stem>.xml`` per image (``<annotation>`` with
``<filename>``, ``<size>`` and ``<object><name/><bndbox><xmin/>...</bndbox></object>``).
Boxes are pixel corners ``[xmin, ymin, xmax, ymax]`` as LabelImg writes them (1-based
VOC convention is not corrected for: LabelImg itself writes the pixel it was given).
"""
import os
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from typing import List

import numpy as np

IMAGE_EXTS = (".png", ".jpg", ".jpeg", ".bmp")


class AnnotationError(ValueError):
    pass


@dataclass
class Annotation:
    image_path: str
    width: int
    height: int
    names: List[str] = field(default_factory=list)
    boxes: np.ndarray = field(default_factory=lambda: np.zeros((0, 4), np.float32))  # xmin ymin xmax ymax

    def class_ids(self, class_names):
        index = {n: i for i, n in enumerate(class_names)}
        missing = sorted(set(self.names) - set(index))
        if missing:
            raise AnnotationError("%s: class(es) %s not in the classes file %s"
                                  % (self.image_path, missing, list(class_names)))
        return np.array([index[n] for n in self.names], np.int64)


def _text(node, tag, path):
    child = node.find(tag)
    if child is None or child.text is None:
        raise AnnotationError("%s: missing <%s>" % (path, tag))
    return child.text.strip()


def parse_voc_xml(xml_path, image_dir=None):
    """Parse one LabelImg XML file. The image is looked up by its ``<filename>`` in
    ``image_dir``, next to the XML, in a sibling ``images``/``JPEGImages`` folder, then at
    ``<path>``; finally by the XML's stem with a usual image extension."""
    try:
        root = ET.parse(xml_path).getroot()
    except ET.ParseError as e:
        raise AnnotationError("%s: not valid XML (%s)" % (xml_path, e))
    if root.tag != "annotation":
        raise AnnotationError("%s: root element is <%s>, expected <annotation>" % (xml_path, root.tag))
    xml_dir = os.path.dirname(os.path.abspath(xml_path))
    parent = os.path.dirname(xml_dir)
    folders = ([image_dir] if image_dir else []) + [xml_dir, os.path.join(parent, "images"),
                                                    os.path.join(parent, "JPEGImages")]
    stem = os.path.splitext(os.path.basename(xml_path))[0]
    fname = (root.findtext("filename") or "").strip()
    candidates = [os.path.join(d, os.path.basename(fname)) for d in folders] if fname else []
    path_tag = (root.findtext("path") or "").strip()
    if path_tag:
        candidates.append(path_tag)
    candidates += [os.path.join(d, stem + e) for d in folders for e in IMAGE_EXTS]
    image_path = next((c for c in candidates if os.path.isfile(c)), candidates[0])
    size = root.find("size")
    if size is None:
        raise AnnotationError("%s: missing <size>" % xml_path)
    w, h = int(float(_text(size, "width", xml_path))), int(float(_text(size, "height", xml_path)))
    names, boxes = [], []
    for obj in root.findall("object"):
        bb = obj.find("bndbox")
        if bb is None:
            raise AnnotationError("%s: <object> without <bndbox>" % xml_path)
        box = [float(_text(bb, t, xml_path)) for t in ("xmin", "ymin", "xmax", "ymax")]
        if not (box[2] > box[0] and box[3] > box[1]):
            raise AnnotationError("%s: degenerate box %s" % (xml_path, box))
        names.append(_text(obj, "name", xml_path))
        boxes.append(box)
    return Annotation(image_path, w, h, names, np.array(boxes, np.float32).reshape(-1, 4))


def load_voc_folder(folder, image_dir=None):
    """All annotations of a LabelImg folder, sorted by file name. XML files may sit in
    ``folder`` itself, in ``folder/Annotations`` (VOC: images in ``JPEGImages``) or in
    ``folder/annotations`` (bag_sim's make_dataset: images in ``images``)."""
    if not os.path.isdir(folder):
        raise AnnotationError("annotation folder %s does not exist" % folder)
    xml_dir = folder
    for sub in ("Annotations", "annotations"):
        if os.path.isdir(os.path.join(folder, sub)):
            xml_dir = os.path.join(folder, sub)
            break
    files = sorted(f for f in os.listdir(xml_dir) if f.endswith(".xml"))
    if not files:
        raise AnnotationError("no .xml annotations in %s" % xml_dir)
    anns = [parse_voc_xml(os.path.join(xml_dir, f), image_dir) for f in files]
    for a in anns:
        if not os.path.isfile(a.image_path):
            raise AnnotationError("image %s of an annotation is missing" % a.image_path)
    return anns


def write_voc_xml(xml_path, image_path, width, height, names, boxes, depth=3):
    """Write a LabelImg-style XML file."""
    root = ET.Element("annotation")
    ET.SubElement(root, "folder").text = os.path.basename(os.path.dirname(os.path.abspath(image_path)))
    ET.SubElement(root, "filename").text = os.path.basename(image_path)
    ET.SubElement(root, "path").text = os.path.abspath(image_path)
    src = ET.SubElement(root, "source")
    ET.SubElement(src, "database").text = "Unknown"
    size = ET.SubElement(root, "size")
    for tag, v in (("width", width), ("height", height), ("depth", depth)):
        ET.SubElement(size, tag).text = str(int(v))
    ET.SubElement(root, "segmented").text = "0"
    for name, box in zip(names, np.asarray(boxes).reshape(-1, 4)):
        obj = ET.SubElement(root, "object")
        ET.SubElement(obj, "name").text = name
        ET.SubElement(obj, "pose").text = "Unspecified"
        ET.SubElement(obj, "truncated").text = "0"
        ET.SubElement(obj, "difficult").text = "0"
        bb = ET.SubElement(obj, "bndbox")
        for tag, v in zip(("xmin", "ymin", "xmax", "ymax"), box):
            ET.SubElement(bb, tag).text = str(int(round(float(v))))
    ET.ElementTree(root).write(xml_path)


def annotation_line(ann, class_names):
    """keras-yolo3 ``voc_annotation.py`` line: ``path x1,y1,x2,y2,cls ...``."""
    ids = ann.class_ids(class_names)
    parts = [ann.image_path] + ["%d,%d,%d,%d,%d" % (*np.round(b).astype(int), c)
                                for b, c in zip(ann.boxes, ids)]
    return " ".join(parts)


def parse_annotation_line(line):
    parts = line.split()
    if not parts:
        raise AnnotationError("empty annotation line")
    vals = np.array([[float(v) for v in p.split(",")] for p in parts[1:]], np.float32).reshape(-1, 5)
    return parts[0], vals[:, :4], vals[:, 4].astype(np.int64)


def yolo_txt_lines(ann, class_names):
    """Darknet/Ultralytics label lines ``cls cx cy w h`` normalised to [0, 1]."""
    ids = ann.class_ids(class_names)
    out = []
    for b, c in zip(ann.boxes, ids):
        cx, cy = (b[0] + b[2]) / 2 / ann.width, (b[1] + b[3]) / 2 / ann.height
        w, h = (b[2] - b[0]) / ann.width, (b[3] - b[1]) / ann.height
        out.append("%d %.6f %.6f %.6f %.6f" % (c, cx, cy, w, h))
    return out


def read_lines_file(path, what):
    if not os.path.isfile(path):
        raise FileNotFoundError("%s file %s does not exist" % (what, path))
    with open(path) as f:
        return [l.strip() for l in f if l.strip()]


def read_classes(path):
    names = read_lines_file(path, "classes")
    if not names:
        raise ValueError("classes file %s is empty" % path)
    return names


def convert_main(argv=None):
    """CLI: LabelImg folder -> keras-yolo3 annotation txt (one line per image)."""
    import argparse
    p = argparse.ArgumentParser(description="Convert a LabelImg/VOC folder into a keras-yolo3 annotation file.")
    p.add_argument("folder", help="folder with images and LabelImg .xml files (or VOC layout)")
    p.add_argument("--classes", required=True, help="classes file, one name per line")
    p.add_argument("--out", required=True, help="output annotation .txt")
    a = p.parse_args(argv)
    names = read_classes(a.classes)
    anns = load_voc_folder(a.folder)
    with open(a.out, "w") as f:
        for ann in anns:
            f.write(annotation_line(ann, names) + "\n")
    print("wrote %d lines to %s" % (len(anns), a.out))
    return 0
