"""The long explanation of each diagnostic code (``rgc explain CODE``), as rustc's ``--explain``.

One Markdown page per code, shipped as package data (``rgdsl/lang/explanations/CODE.md``):
what the code means, a minimal bad example, and the fix. A page's example is a fenced block
whose info string says how to check it: ``rg`` (a ``.rg`` file), ``dot`` (an original DOT
grammar, through ``rgc import-dot``) or ``rg-bytes`` (a ``.rg`` file given as bytes, with
``\\xNN`` escapes). The tests compile every example and require exactly its page's code, and
require a page for every code the front end and the DOT importer can emit.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources

__all__ = ["Example", "Page", "all_pages", "page"]

_CODE = re.compile(r"RG\d{3}\Z")
_FENCE = re.compile(r"^```([\w-]*)\n(.*?)^```", re.M | re.S)


@dataclass(frozen=True)
class Example:
    """A fenced block of a page: ``lang`` is its info string (``rg``, ``dot``, ...)."""

    lang: str
    source: str


@dataclass(frozen=True)
class Page:
    code: str
    title: str
    text: str

    @property
    def examples(self) -> tuple[Example, ...]:
        """The blocks under the page's ``## Example`` heading."""
        part = self.text.split("\n## Example", 1)
        if len(part) < 2:
            return ()
        body = part[1].split("\n## ", 1)[0]
        return tuple(Example(m.group(1), m.group(2)) for m in _FENCE.finditer(body))


def _parse(code: str, text: str) -> Page:
    first = text.splitlines()[0] if text else ""
    title = first.removeprefix("#").strip().removeprefix(f"{code}:").strip()
    return Page(code, title, text)


@lru_cache(maxsize=1)
def all_pages() -> dict[str, Page]:
    """Every page, by code, in code order."""
    folder = resources.files("rgdsl.lang").joinpath("explanations")
    found = {}
    for entry in folder.iterdir():
        name = entry.name
        if name.endswith(".md") and _CODE.match(name[:-3]):
            found[name[:-3]] = _parse(name[:-3], entry.read_text(encoding="utf-8"))
    return dict(sorted(found.items()))


def page(code: str) -> Page | None:
    """The page of ``code`` (case-insensitive, ``"201"`` means ``RG201``), if there is one."""
    code = code.strip().upper()
    if code.isdigit():
        code = f"RG{code}"
    return all_pages().get(code)
