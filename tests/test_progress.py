"""Progress on long work: shown on a terminal after 2 s, silent otherwise."""

import io

import vehicle_ss as vs
from vehicle_ss import _progress


class Terminal(io.StringIO):
    def isatty(self):
        return True


def test_automatic_progress_follows_the_terminal(monkeypatch):
    assert _progress.Progress(10, "x", None, stream=io.StringIO()).enabled is False
    assert _progress.Progress(10, "x", None, stream=Terminal()).enabled is True


def test_progress_is_quiet_for_short_work_and_reports_long_work(monkeypatch):
    clock = [0.0]
    monkeypatch.setattr(_progress.time, "monotonic", lambda: clock[0])
    stream = Terminal()
    with _progress.Progress(4, "sweep", True, stream=stream) as meter:
        meter.advance()
        assert stream.getvalue() == ""  # under 2 s: nothing
        clock[0] = 3.0
        meter.advance()
        assert "sweep: 2/4 (50 %)" in stream.getvalue()
        clock[0] = 3.1
        meter.advance()  # within 0.5 s of the last line: no new one
        assert stream.getvalue().count("\r") == 1
    assert stream.getvalue().endswith("sweep: 3/4 done in 3.1 s\n")


def test_long_work_takes_a_progress_argument(capsys):
    truck = vs.tractor_semitrailer()
    vs.sweep(truck, vs.paper_road(), 25.0, c2=[2e4, 3e4], progress=True)
    vs.simulate_ensemble(truck, vs.paper_road(), 25.0, 0.5, 2, seed=1, progress=False)
    # Short work prints nothing even when asked (nothing before 2 s).
    assert capsys.readouterr().err == ""
