"""The top README's rosrun session is the session description expanded for every method
(scripts/session_readme.py writes it): a README that differs fails, naming the script."""
import importlib.util
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
SCRIPT = REPO / "scripts" / "session_readme.py"
spec = importlib.util.spec_from_file_location("session_readme", SCRIPT)
session_readme = importlib.util.module_from_spec(spec)
spec.loader.exec_module(session_readme)


def readme_session():
    text = (REPO / "README.md").read_text()
    start, end = session_readme.block_span(text)
    return text[start:end].splitlines()


def test_the_readme_session_is_the_expanded_description():
    lines = session_readme.session_lines()
    assert readme_session() == lines
    assert lines[0] == "roscore" and lines[-1].startswith("rosrun ur5_suction_control controller_node __ns:=ur5")


def test_the_check_fails_on_a_readme_that_differs(tmp_path):
    stale = (REPO / "README.md").read_text().replace("__name:=grasp_ne _preset:=normal_error",
                                                     "__name:=grasp_ne _preset:=z_error")
    (tmp_path / "README.md").write_text(stale)
    check = subprocess.run([sys.executable, str(SCRIPT), "--check", "--readme", str(tmp_path / "README.md")],
                           capture_output=True, text=True)
    assert check.returncode == 1 and "run session_readme.py" in check.stdout
    subprocess.run([sys.executable, str(SCRIPT), "--readme", str(tmp_path / "README.md")], check=True)
    assert (tmp_path / "README.md").read_text() == (REPO / "README.md").read_text()
