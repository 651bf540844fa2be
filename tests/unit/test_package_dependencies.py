"""Dependencies go one way: bag_experiment uses perception, the simulator and the rest,
never the reverse. Nothing under bag_perception (C++, Python, CMake, package.xml, tests,
rostest and launch files, READMEs) names bag_experiment, and bag_sim uses neither
bag_perception nor bag_experiment (no import, declared dependency, find_package, launch
`pkg=`/`$(find)`, rosrun or rospack)."""
import re
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
SRC = REPO / "catkin_ws" / "src"

EXPERIMENT_NAME = re.compile(rb"bag_experiment", re.IGNORECASE)


def package_files(package):
    """Every file of the package on disk (tracked or not), bytecode caches left out."""
    root = SRC / package
    return [p for p in sorted(root.rglob("*")) if p.is_file() and "__pycache__" not in p.parts]


def names_experiment(data):
    return EXPERIMENT_NAME.search(data) is not None


def uses_of(data, packages):
    """The lines of `data` (bytes) that import or otherwise use one of `packages`."""
    alt = "|".join(re.escape(p) for p in packages)
    patterns = [
        rf"^\s*(?:from|import)\s+(?:{alt})\b",                      # Python import
        rf"(?:import_module|__import__)\(\s*['\"](?:{alt})\b",      # dynamic import
        rf"<(?:\w+_)?depend>\s*(?:{alt})\s*</",                     # package.xml
        rf"find_package\([^)]*\b(?:{alt})\b",                        # CMake
        rf"\bpkg\s*=\s*['\"](?:{alt})['\"]",                         # roslaunch / rostest
        rf"\$\(find\s+(?:{alt})\)",
        rf"\b(?:rosrun|rospack\s+find|roslaunch)\s+(?:{alt})\b",
        rf"['\"](?:rosrun|rospack|roslaunch)['\"]\s*,\s*(?:['\"]find['\"]\s*,\s*)?['\"](?:{alt})['\"]",
    ]
    text = data.decode("utf-8", errors="replace")
    return [line.strip() for line in text.splitlines()
            if any(re.search(p, line) for p in patterns)]


def test_the_scan_sees_the_packages_and_flags_offenders():
    perception = {p.relative_to(SRC).as_posix() for p in package_files("bag_perception")}
    assert {"bag_perception/package.xml", "bag_perception/CMakeLists.txt", "bag_perception/README.md",
            "bag_perception/scripts/bench_perception.py", "bag_perception/src/ros/conversions.cpp",
            "bag_perception/test/nodelets_pipeline.test", "bag_perception/test/nodes/pose_matches_cli.py"} <= perception
    sim = {p.relative_to(SRC).as_posix() for p in package_files("bag_sim")}
    assert {"bag_sim/package.xml", "bag_sim/CMakeLists.txt", "bag_sim/scripts/oracle_node"} <= sim
    assert names_experiment(b"    from bag_experiment.grid import paper_grid\n")
    assert names_experiment(b"rosrun BAG_EXPERIMENT seal_aware_check")
    offending = [b"from bag_perception.x import y", b"import bag_experiment", b"  <exec_depend>bag_perception</exec_depend>",
                 b"find_package(catkin REQUIRED COMPONENTS bag_msgs bag_experiment)",
                 b'<node pkg="bag_perception" type="x"/>', b"$(find bag_experiment)/config",
                 b'subprocess.run(["rosrun", "bag_perception", "grasp_cli"])', b"rospack find bag_experiment",
                 b'importlib.import_module("bag_experiment.grid")']
    for line in offending:
        assert uses_of(line, ("bag_perception", "bag_experiment")), line
    # Naming is not using: bag_sim's fitted calibration says which tool wrote it.
    assert uses_of(b"description: Fitted by `make calibrate` (bag_experiment/scripts/calibrate)",
                   ("bag_perception", "bag_experiment")) == []


def test_bag_perception_does_not_name_bag_experiment():
    offenders = [p.relative_to(SRC).as_posix() for p in package_files("bag_perception")
                 if names_experiment(p.read_bytes())]
    assert offenders == [], f"bag_perception names bag_experiment in {offenders}"


def test_bag_sim_uses_neither_perception_nor_the_experiment():
    uses = {p.relative_to(SRC).as_posix(): uses_of(p.read_bytes(), ("bag_perception", "bag_experiment"))
            for p in package_files("bag_sim")}
    uses = {path: lines for path, lines in uses.items() if lines}
    assert uses == {}, f"bag_sim uses bag_perception/bag_experiment: {uses}"
