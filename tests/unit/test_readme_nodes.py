"""The root README's node table stays in sync with the nodes: every nodelet plugin and
every node executable has a row, and every topic or service a node advertises is named
in its row."""
import re
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]  # tests/unit/ -> the repository
SRC = REPO / "catkin_ws" / "src"
ADVERTISED = [re.compile(r'advertise(?:Service)?(?:<[^>]*>)?\(\s*"([^"]+)"'),
              re.compile(r'rospy\.(?:Publisher|Service)\(\s*"([^"]+)"')]


def node_rows():
    text = (REPO / "README.md").read_text()
    table = text.split("## Nodes", 1)[1].split("\n\n", 2)[1]
    return [line for line in table.splitlines() if line.startswith("| `")]


def nodes_and_sources():
    """{name as the table's first column spells it: [source files]}"""
    found = {}
    for xml in SRC.glob("*/nodelet_plugins.xml"):
        for name in re.findall(r'class name="([^"]+)"', xml.read_text()):
            cls = name.split("/")[1]
            found[name] = [f for f in (xml.parent / "src").rglob("*.cpp")
                           if re.search(r"PLUGINLIB_EXPORT_CLASS\([^)]*\b%s(Nodelet)?\b" % cls, f.read_text())]
    for script in SRC.glob("*/scripts/*"):
        if script.is_file() and ("rospy.init_node" in script.read_text(errors="ignore")
                                 or script.name == "run_session"):
            found[script.name] = [script]
    for cmake in SRC.glob("*/CMakeLists.txt"):
        for name, sources in re.findall(r"add_executable\((\w+)\s+(src/ros/[^)]*)\)", cmake.read_text()):
            found[name] = [cmake.parent / f for f in sources.split() if f.endswith(".cpp")]
    return found


def test_every_node_has_a_row_naming_what_it_advertises():
    rows = node_rows()
    nodes = nodes_and_sources()
    assert {"bag_perception/Preprocess", "bag_perception/Grasp", "controller_node", "oracle_node"} <= set(nodes)
    for name, sources in nodes.items():
        row = [r for r in rows if re.search(r"\b%s\b" % re.escape(name), r.split("|")[1])]
        assert len(row) == 1, "README node table: %d rows for %s" % (len(row), name)
        assert sources, "no source found for %s" % name
        for source in sources:
            for pattern in ADVERTISED:
                for topic in pattern.findall(source.read_text()):
                    assert "`%s`" % topic in row[0] or "`~%s`" % topic.lstrip("~") in row[0], \
                        "README node table: %s's row lacks `%s` (advertised in %s)" % (name, topic, source.name)
