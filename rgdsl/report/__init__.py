"""rgdsl.report: one self-contained HTML file telling the story of a results store.

:func:`build_report` reads a store (:mod:`~rgdsl.report.contents`), draws its plots
(:mod:`~rgdsl.report.figures`), renders and re-evaluates its best designs for stills and gait
time-lapses (:mod:`~rgdsl.report.gaits`) and writes the page (:mod:`~rgdsl.report.html`),
which embeds every picture so it opens offline. It sits on top of the pipeline and of
``rgdsl.app`` (whose ranking it shares with ``rgc best``), beside the CLI; nothing below imports
it.
"""

from __future__ import annotations

from rgdsl.report.build import ReportOptions, build_report
from rgdsl.report.gaits import PictureSize

__all__ = ["PictureSize", "ReportOptions", "build_report"]
