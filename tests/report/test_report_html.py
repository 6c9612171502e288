"""report.html in a real browser: a short run's report opened in headless Chromium draws (a
screenshot that is not blank), has one element per stop, runs its script (the slider shows the
first stop alone) and logs nothing to the console. OMNINAV_CLI: the omninav binary; CHROMIUM: the
browser."""

import html.parser
import os
import shutil
import subprocess

import numpy as np
import pytest

import omninav

CLI = os.environ.get("OMNINAV_CLI", "omninav")
CHROMIUM = os.environ.get("CHROMIUM") or shutil.which("chromium") or "chromium"
STOPS = 3


def chromium(page, *args):
    """Runs headless Chromium on `page`; returns (stdout, the console lines it logged)."""
    done = subprocess.run(
        [CHROMIUM, "--headless=new", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
         "--no-first-run", "--user-data-dir=" + os.path.join(os.path.dirname(page), "profile"),
         "--enable-logging=stderr", "--v=0", *args, "file://" + page],
        capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]
    return done.stdout, [l for l in done.stderr.splitlines() if ":CONSOLE" in l]


class Stops(html.parser.HTMLParser):
    """The stop articles of a page: their data-stop, whether hidden, what they hold."""

    def __init__(self):
        super().__init__()
        self.stops, self.label, self._in_label, self._open = [], None, False, None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "article" and "data-stop" in a:
            self._open = {"stop": int(a["data-stop"]), "hidden": "hidden" in a, "images": 0,
                          "svgs": 0}
            self.stops.append(self._open)
        elif self._open and tag == "img" and a.get("src", "").startswith("data:image/jpeg;base64,"):
            self._open["images"] += 1
        elif self._open and tag == "svg":
            self._open["svgs"] += 1
        self._in_label = a.get("id") == "stop-label"

    def handle_endtag(self, tag):
        if tag == "article":
            self._open = None

    def handle_data(self, data):
        if self._in_label:
            self.label = data.strip()
            self._in_label = False


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("run")
    done = subprocess.run([CLI, "run", "--world", "corridor_20m", "--max-stops", str(STOPS),
                           "--out", str(out)], capture_output=True, text=True)
    assert done.returncode in (0, 1), done.stderr
    page = out / "report.html"
    assert page.is_file()
    return str(page)


def test_the_report_is_self_contained(report):
    text = open(report, encoding="utf-8").read()
    for remote in ("http://", "https://", "//cdn", "src=\"/"):
        # the SVG namespace is a name, not a fetch
        assert text.replace('xmlns="http://www.w3.org/2000/svg"', "").count(remote) == 0, remote


def test_the_report_has_a_stop_each_and_its_script_runs(report):
    dom, console = chromium(report, "--dump-dom")
    assert console == []
    stops = Stops()
    stops.feed(dom)
    assert [s["stop"] for s in stops.stops] == list(range(STOPS))
    for s in stops.stops:
        assert s["images"] == 1 and s["svgs"] == 1, s  # the overlaid image, the polar plot
    # The slider's script ran: the first stop is shown, the others hidden.
    assert [s["hidden"] for s in stops.stops] == [False] + [True] * (STOPS - 1)
    assert stops.label == f"stop 0 of {STOPS - 1}"


def drawn_share(page, tmp_path):
    """The share of a 1280x1600 screenshot's pixels that stand out from the page's background."""
    shot = tmp_path / (os.path.basename(page) + ".png")
    _, console = chromium(page, "--window-size=1280,1600", "--screenshot=" + str(shot))
    assert console == []
    grey = omninav.read_image(shot).astype(float)
    assert grey.shape == (1600, 1280)
    background = np.bincount(grey.astype(int).ravel()).argmax()
    return (np.abs(grey - background) > 30).mean()


def test_the_report_draws(report, tmp_path):
    blank = tmp_path / "blank.html"
    blank.write_text("<!DOCTYPE html><html><body style='background:#fafafa'></body></html>")
    assert drawn_share(str(blank), tmp_path) < 0.001  # the measure sees a blank page as blank
    assert drawn_share(report, tmp_path) > 0.02  # text, the top view, the charts, the image


def test_a_script_error_is_caught(report, tmp_path):
    """The console check can fail: the same page with a broken script logs to the console."""
    broken = tmp_path / "broken.html"
    text = open(report, encoding="utf-8").read()
    broken.write_text(text.replace("<script>", "<script>no_such_function();", 1),
                      encoding="utf-8")
    dom, console = chromium(str(broken), "--dump-dom")
    assert any("no_such_function" in l for l in console), console
    stops = Stops()
    stops.feed(dom)
    assert not any(s["hidden"] for s in stops.stops)  # the script never ran
