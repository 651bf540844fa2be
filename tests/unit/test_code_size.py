"""Short files and short functions: no source file over 400 lines and no C++ function
over 80 lines in any package (the body, between its braces)."""
import re
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]  # tests/unit/ -> the repository
SRC = REPO / "catkin_ws" / "src"
MAX_CORE_FILE_LINES, MAX_FUNCTION_LINES = 400, 80
NOT_A_FUNCTION = re.compile(r"\b(class|struct|namespace|enum|union|if|for|while|switch|catch|do|else|try)\b|[=\[]\s*\(|\]\s*\(|=\s*\{")
OPENS_FUNCTION = re.compile(r"\)\s*(const)?\s*(override)?\s*(noexcept)?\s*(->\s*[\w:<>&*, ]+)?\s*(:\s*.*)?\{\s*$")


def code_lines(path):
    """Lines without comments or string literals (braces in them do not count)."""
    text = re.sub(r"/\*.*?\*/", lambda m: "\n" * m.group(0).count("\n"), path.read_text(), flags=re.S)
    return [re.sub(r'"(\\.|[^"\\])*"', '""', re.sub(r"//.*", "", line)) for line in text.splitlines()]


def function_lengths(path):
    """(body lines, first line, header) of every outermost function body in a C++ file."""
    stack, found = [], []
    for i, line in enumerate(code_lines(path)):
        for ch in line:
            if ch == "{":
                is_fn = bool(OPENS_FUNCTION.search(line)) and not NOT_A_FUNCTION.search(line)
                stack.append((is_fn, i))
            elif ch == "}" and stack:
                is_fn, start = stack.pop()
                if is_fn and not any(f for f, _ in stack):
                    found.append((i - start - 1, start + 1, line))
    return found


def cpp_sources():
    return [p for p in SRC.glob("*/**/*") if p.suffix in (".cpp", ".h") and "build" not in p.parts]


def test_the_scanner_measures_a_function_body(tmp_path):
    sample = tmp_path / "sample.cpp"
    sample.write_text("namespace a {\nstruct S { int v = 0; };\nint f(int x) {  // {\n  if (x) {\n    return 1;\n"
                      "  }\n  auto g = [](int y) { return y; };\n  return g(0);\n}\n}  // namespace a\n")
    assert [n for n, _, _ in function_lengths(sample)] == [5]


def test_no_core_source_file_is_longer_than_the_limit():
    core = [p for p in cpp_sources() if "core" in p.parts or p.parent.name == "src" and p.suffix == ".cpp"]
    assert core, "no core sources found"
    long_files = {str(p.relative_to(REPO)): n for p in core
                  if "test" not in p.parts and (n := len(p.read_text().splitlines())) > MAX_CORE_FILE_LINES}
    assert long_files == {}


def test_no_function_is_longer_than_the_limit():
    long_functions = [f"{p.relative_to(REPO)}:{line} ({n} lines)" for p in cpp_sources() if "test" not in p.parts
                      for n, line, _ in function_lengths(p) if n > MAX_FUNCTION_LINES]
    assert long_functions == []


def package_sources():
    """Every file under each package's src, include and scripts: cores, ROS wrappers, scripts."""
    return [p for pkg in SRC.iterdir() if pkg.is_dir() for d in ("src", "include", "scripts")
            for p in (pkg / d).rglob("*") if p.is_file() and "__pycache__" not in p.parts and p.suffix != ".pyc"]


def test_no_source_file_is_longer_than_the_limit():
    """The ROS wrappers (src/ros) and the scripts too, in every package."""
    files = package_sources()
    assert any(p.parent.name == "ros" for p in files), "no ROS wrapper sources found"
    long_files = {str(p.relative_to(REPO)): n for p in files if (n := len(p.read_bytes().splitlines())) > MAX_CORE_FILE_LINES}
    assert long_files == {}
