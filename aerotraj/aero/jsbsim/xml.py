"""Reading JSBSim XML into a tree that remembers where each element came from.

Every :class:`Node` knows its file and line, so an importer error can say exactly
which element it could not translate (``c172p.xml:455: <function ...>``).
"""

from __future__ import annotations

import xml.parsers.expat
from dataclasses import dataclass, field
from pathlib import Path

from ..aircraft_data import AircraftDataError

__all__ = ["JSBSimError", "Node", "parse"]


class JSBSimError(AircraftDataError):
    """A JSBSim aircraft file cannot be read or translated.

    Parameters
    ----------
    where : str
        ``file:line`` of the offending element (or the file alone).
    element : str
        The element (``<function name="aero/coefficient/CLwbh">``), ``""`` for the file.
    problem : str
        What is wrong and what to do about it.
    """

    def __init__(self, where: str, element: str, problem: str):
        super().__init__(where, element, problem)


@dataclass
class Node:
    """One XML element: tag, attributes, text, children, and its file and line.

    Parameters
    ----------
    tag : str
        Element name.
    attrib : dict
        Attributes.
    file : str
        Path of the file the element was read from.
    line : int
        Line of its start tag.
    text : str
        Its text (the character data directly inside it).
    children : list of Node
        Its child elements, in file order.
    """

    tag: str
    attrib: dict
    file: str
    line: int
    text: str = ""
    children: list[Node] = field(default_factory=list)

    @property
    def where(self) -> str:
        """``file:line`` of the element."""
        return f"{self.file}:{self.line}"

    @property
    def label(self) -> str:
        """The element as written, ``<tag name="...">``."""
        name = self.attrib.get("name")
        return f"<{self.tag} name=\"{name}\">" if name is not None else f"<{self.tag}>"

    def error(self, problem: str) -> JSBSimError:
        """A :class:`JSBSimError` about this element.

        Parameters
        ----------
        problem : str
            What is wrong and what to do about it.
        """
        return JSBSimError(self.where, self.label, problem)

    def find(self, tag: str) -> Node | None:
        """The first child named ``tag``, or None.

        Parameters
        ----------
        tag : str
            Element name.
        """
        return next((c for c in self.children if c.tag == tag), None)

    def findall(self, tag: str) -> list[Node]:
        """All children named ``tag``.

        Parameters
        ----------
        tag : str
            Element name.
        """
        return [c for c in self.children if c.tag == tag]

    def elements(self) -> list[Node]:
        """Children that carry meaning (``description`` and ``documentation`` left out)."""
        return [c for c in self.children if c.tag not in ("description", "documentation")]

    def number(self) -> float:
        """The element's text as a number, or a :class:`JSBSimError`."""
        try:
            return float(self.text.strip())
        except ValueError:
            raise self.error(f"expected a number, got {self.text.strip()!r}") from None

    def iter(self):
        """This element and all its descendants, depth first."""
        yield self
        for c in self.children:
            yield from c.iter()


def parse(path: str | Path) -> Node:
    """Read an XML file into a :class:`Node` tree.

    Parameters
    ----------
    path : str or pathlib.Path
        The file.

    Raises
    ------
    JSBSimError
        If the file is missing or is not well-formed XML (with the line and column).
    """
    path = Path(path)
    if not path.is_file():
        raise JSBSimError(str(path), "", "no such file: give the path of a JSBSim aircraft XML file "
                                         "or of its folder, or 'jsbsim:NAME'")
    parser = xml.parsers.expat.ParserCreate()
    stack: list[Node] = []
    root: list[Node] = []
    name = str(path)

    def start(tag, attrib):
        node = Node(tag, dict(attrib), name, parser.CurrentLineNumber)
        (stack[-1].children if stack else root).append(node)
        stack.append(node)

    def end(tag):
        stack.pop()

    def data(text):
        if stack:
            stack[-1].text += text

    parser.StartElementHandler, parser.EndElementHandler = start, end
    parser.CharacterDataHandler = data
    try:
        parser.Parse(path.read_bytes(), True)
    except xml.parsers.expat.ExpatError as exc:
        raise JSBSimError(f"{name}:{exc.lineno}", "", f"not well-formed XML "
                                                      f"({xml.parsers.expat.ErrorString(exc.code)}, "
                                                      f"column {exc.offset + 1})") from None
    return root[0]
