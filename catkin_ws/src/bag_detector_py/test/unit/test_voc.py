import os

import numpy as np
import pytest

from bag_detector_py.voc import (AnnotationError, annotation_line, load_voc_folder, parse_annotation_line,
                                 parse_voc_xml, read_classes, write_voc_xml, yolo_txt_lines)

LABELIMG_XML = """<annotation>
	<folder>photos</folder>
	<filename>IMG_0001.jpg</filename>
	<path>/home/user/photos/IMG_0001.jpg</path>
	<source><database>Unknown</database></source>
	<size><width>640</width><height>480</height><depth>3</depth></size>
	<segmented>0</segmented>
	<object><name>bag</name><pose>Unspecified</pose><truncated>0</truncated><difficult>0</difficult>
		<bndbox><xmin>100</xmin><ymin>50</ymin><xmax>300</xmax><ymax>200</ymax></bndbox></object>
	<object><name>bag</name><pose>Unspecified</pose><truncated>0</truncated><difficult>0</difficult>
		<bndbox><xmin>400</xmin><ymin>220</ymin><xmax>520</xmax><ymax>460</ymax></bndbox></object>
</annotation>
"""


def test_parse_labelimg_xml(tmp_path):
    (tmp_path / "IMG_0001.xml").write_text(LABELIMG_XML)
    (tmp_path / "IMG_0001.jpg").write_bytes(b"x")
    a = parse_voc_xml(str(tmp_path / "IMG_0001.xml"))
    assert a.image_path == str(tmp_path / "IMG_0001.jpg")  # found next to the XML, not at <path>
    assert (a.width, a.height) == (640, 480)
    assert a.names == ["bag", "bag"]
    np.testing.assert_array_equal(a.boxes, [[100, 50, 300, 200], [400, 220, 520, 460]])
    assert annotation_line(a, ["bag"]) == str(tmp_path / "IMG_0001.jpg") + " 100,50,300,200,0 400,220,520,460,0"
    path, boxes, cls = parse_annotation_line(annotation_line(a, ["bag"]))
    np.testing.assert_array_equal(boxes, a.boxes)
    np.testing.assert_array_equal(cls, [0, 0])
    lines = yolo_txt_lines(a, ["bag"])
    assert lines[0] == "0 0.312500 0.260417 0.312500 0.312500"


def test_write_then_load_folder(tmp_path):
    boxes = np.array([[10, 20, 110, 90], [150, 30, 200, 200]], np.float32)
    img = tmp_path / "a.png"
    img.write_bytes(b"x")
    write_voc_xml(str(tmp_path / "a.xml"), str(img), 320, 240, ["bag", "bag"], boxes)
    anns = load_voc_folder(str(tmp_path))
    assert len(anns) == 1
    np.testing.assert_array_equal(anns[0].boxes, boxes)
    assert anns[0].names == ["bag", "bag"]


def test_errors(tmp_path):
    (tmp_path / "bad.xml").write_text("<annotation><size>")
    with pytest.raises(AnnotationError, match="not valid XML"):
        parse_voc_xml(str(tmp_path / "bad.xml"))
    (tmp_path / "IMG_0001.xml").write_text(LABELIMG_XML.replace("<name>bag</name>", "<name>box</name>", 1))
    a = parse_voc_xml(str(tmp_path / "IMG_0001.xml"))
    with pytest.raises(AnnotationError, match="box"):
        a.class_ids(["bag"])
    with pytest.raises(AnnotationError, match="does not exist"):
        load_voc_folder(str(tmp_path / "nope"))
    with pytest.raises(FileNotFoundError):
        read_classes(str(tmp_path / "none.txt"))


def test_package_classes_file():
    here = os.path.dirname(os.path.abspath(__file__))
    assert read_classes(os.path.join(here, "..", "..", "model_data", "bag_classes.txt")) == ["bag"]


def test_bag_sim_layout(tmp_path):
    """make_dataset writes annotations/ and images/ side by side."""
    (tmp_path / "annotations").mkdir()
    (tmp_path / "images").mkdir()
    (tmp_path / "images" / "000000.jpg").write_bytes(b"x")
    (tmp_path / "annotations" / "000000.xml").write_text(
        LABELIMG_XML.replace("IMG_0001.jpg", "000000.jpg").replace("/home/user/photos/", "/elsewhere/"))
    anns = load_voc_folder(str(tmp_path))
    assert anns[0].image_path == str(tmp_path / "images" / "000000.jpg")
    assert len(anns[0].boxes) == 2
