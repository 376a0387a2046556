"""The progress bar of a run: it appears only once the run has taken its delay, and counts what came before."""
import io

from shipsym.solvers.simulate import DelayedBar


def test_a_short_run_shows_no_bar():
    bar = DelayedBar(100, "short", delay=3600.0)
    for _ in range(100):
        bar.update(1)
    bar.close()
    assert bar.bar is None and bar.done == 100


def test_a_long_run_shows_a_bar_counting_from_what_was_done(monkeypatch):
    import tqdm

    stream = io.StringIO()
    monkeypatch.setattr(tqdm.tqdm, "__init__", _into(tqdm.tqdm.__init__, stream))
    bar = DelayedBar(100, "long", delay=0.0)
    bar.update(30)
    assert bar.bar is not None and bar.bar.n == 30 and bar.bar.total == 100
    bar.update(20)
    assert bar.bar.n == 50
    bar.close()
    assert "long" in stream.getvalue()


def test_a_disabled_bar_never_appears():
    bar = DelayedBar(10, "quiet", enabled=False, delay=0.0)
    bar.update(10)
    assert bar.bar is None


def _into(init, stream):
    def wrapped(self, *args, **kwargs):
        init(self, *args, file=stream, **kwargs)
    return wrapped
