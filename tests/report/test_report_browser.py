"""The report in a real browser: headless Chromium opens the file offline, logs no error,
shows every picture, loads nothing from outside the file, and draws a page worth looking at.

The report is written by ``rgc report`` in a fresh process (MuJoCo reads ``MUJOCO_GL`` once,
at import) from a real two-terrain search (so it has a Pareto plot and a time-lapse per
terrain), with small pictures and short time-lapses so the test stays lean. Without
Chromium the tests skip; under ``CI=true`` (where ``.ci/run`` installs Debian's ``chromium``)
its absence is a failure.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from report_browser import PageVisit, chromium, open_page
from report_stores import searched
from shared_data import in_ci


def _require_chromium() -> None:
    if chromium() is not None:
        return
    message = "no Chromium on PATH (Debian: apt-get install chromium)"
    if in_ci():
        pytest.fail(f"{message}; CI=true, so this is a failure, not a skip", pytrace=False)
    pytest.skip(message)


@pytest.fixture(scope="module")
def gl() -> str:
    from rgdsl.mjcf.render import GL_BACKENDS, _probe

    for backend in GL_BACKENDS:
        if _probe(backend):
            return backend
    pytest.skip("no offscreen OpenGL backend (install libegl1 libgl1-mesa-dri or libosmesa6)")


@pytest.fixture(scope="module")
def report(tmp_path_factory, gl: str) -> tuple[Path, str]:
    _require_chromium()
    folder = tmp_path_factory.mktemp("browser")
    store = searched(folder / "run.sqlite", iterations=3, seed=1, terrain="flat,ridged")
    out = folder / "report.html"
    command = [
        sys.executable, "-m", "rgdsl.cli.main", "report", str(store), "-o", str(out),
        "--top", "2", "--gaits", "1", "--frames", "3",
    ]  # fmt: skip
    env = {**os.environ, "MUJOCO_GL": gl}
    done = subprocess.run(command, env=env, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    return out, done.stderr


@pytest.fixture(scope="module")
def visit(report) -> PageVisit:
    return open_page(report[0])


def test_the_browser_check_sees_what_a_broken_page_does(tmp_path: Path) -> None:
    """The checks below can fail: a missing picture, a script error and an outside request
    are all caught."""
    _require_chromium()
    page = tmp_path / "broken.html"
    page.write_text(
        '<!DOCTYPE html><html><head><link rel="icon" href="data:,"><title>b</title></head>'
        '<body><img src="missing.png" alt="gone"><script>console.error("boom");'
        "undefinedFunction();</script></body></html>"
    )
    visit = open_page(page)
    assert any("boom" in e for e in visit.errors)
    assert any("undefinedFunction" in e or "exception" in e for e in visit.errors)
    assert any(e.startswith("failed load") or "missing.png" in e for e in visit.errors)
    (image,) = visit.images
    assert image["width"] == 0 and any(u.endswith("missing.png") for u in visit.requests)


def test_the_page_loads_without_console_errors(visit: PageVisit) -> None:
    assert visit.errors == ()
    assert visit.title == "rgdsl report: run.sqlite"


def test_every_picture_is_embedded_and_decodes(visit: PageVisit) -> None:
    # the reward curve, a still of each of the 2 top designs, the best one's gait on each of
    # the 2 terrains, and the Pareto plot
    assert len(visit.images) == 6
    for image in visit.images:
        assert image["scheme"] == "data" and image["complete"], image
        assert image["width"] > 0 and image["height"] > 0, image
    alts = [i["alt"] for i in visit.images]
    assert sum(a.startswith("Gait on flat") for a in alts) == 1
    assert sum(a.startswith("Gait on ridged") for a in alts) == 1
    assert sum(a.startswith("Start pose") for a in alts) == 2
    assert sum(a.startswith("Each pair of terrains") for a in alts) == 1


def test_the_page_loads_nothing_from_outside_the_file(report, visit: PageVisit) -> None:
    own = report[0].resolve().as_uri()[:120]
    assert visit.requests and visit.requests[0] == own
    assert all(url == own or url.startswith("data:") for url in visit.requests)


def test_the_screenshot_shows_a_drawn_page(visit: PageVisit, tmp_path: Path) -> None:
    import imageio.v3 as iio

    shot = iio.imread(visit.screenshot, extension=".png")
    assert shot.shape[1] >= 1000 and shot.shape[0] > 1500  # the whole page, not the viewport
    rows = shot[..., :3].astype(float).std(axis=(1, 2))
    assert np.mean(rows > 10) > 0.2  # text and pictures, not a blank or error page


def test_the_timelapses_replay_the_gaits_the_search_scored(visit: PageVisit, report) -> None:
    gaits = [i["alt"] for i in visit.images if i["alt"].startswith("Gait on")]
    assert len(gaits) == 2 and all("the same as stored" in g for g in gaits)
    assert "re-evaluating design 1 on ridged (tiny profile" in report[1]
