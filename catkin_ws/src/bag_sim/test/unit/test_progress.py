"""progress(): tqdm on a terminal, plain periodic lines (no carriage returns) elsewhere."""
import io

from bag_sim import progress as progress_mod
from bag_sim.progress import progress


class FakeTerminal(io.StringIO):
    def isatty(self):
        return True


def test_not_a_terminal_gives_plain_lines_and_a_closing_total():
    out = io.StringIO()
    assert list(progress(range(50), file=out, desc="scenes")) == list(range(50))
    text = out.getvalue()
    assert "\r" not in text
    lines = text.splitlines()
    assert lines[0].startswith("scenes:   0%")
    assert "50/50" in lines[-1]
    # 50 fast steps within one 10 s interval: the opening and the closing line only.
    assert len(lines) == 2, lines


def test_not_a_terminal_prints_one_line_per_interval(monkeypatch):
    monkeypatch.setattr(progress_mod, "PLAIN_INTERVAL_S", 0.0)
    out = io.StringIO()
    bar = progress(total=4, file=out, desc="frames", miniters=1)
    for _ in range(4):
        bar.update(1)
    bar.close()
    lines = out.getvalue().splitlines()
    assert "\r" not in out.getvalue()
    # One line per refresh (the closing line repeats the total).
    assert [line.split("|")[-1].split()[0] for line in lines] == ["0/4", "1/4", "2/4", "3/4", "4/4", "4/4"]


def test_terminal_keeps_the_live_bar():
    out = FakeTerminal()
    list(progress(range(3), file=out, desc="live"))
    assert "\r" in out.getvalue()
