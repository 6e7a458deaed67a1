"""The error classes of twofold: one base, a few kinds, each message naming the place."""

from __future__ import annotations


class TwofoldError(Exception):
    """Base class of every error twofold raises on purpose."""


class ProblemsError(TwofoldError):
    """A document that breaks rules of its format: one line per problem, each at its JSON pointer.

    ``problems`` lists ``(json_pointer, message)`` pairs; ``source`` names the file, if any.
    """

    #: what the document is, for a message without problems listed
    what = "document"

    def __init__(self, problems: list[tuple[str, str]], source: str | None = None) -> None:
        self.problems = list(problems)
        self.source = source
        where = f"{source}: " if source else ""
        lines = [f"{where}{ptr or '/'}: {msg}" for ptr, msg in self.problems]
        super().__init__("\n".join(lines) if lines else f"{where}invalid {self.what}")


class ModelError(ProblemsError):
    """A model that breaks a rule of the format or of 2.5D evaluation."""

    what = "model"


class FileFormatError(TwofoldError):
    """A file that cannot be read at all (not JSON, wrong format or version)."""


class OutputError(TwofoldError):
    """A file that cannot be written where it was asked for (its folder does not exist)."""


class RenderError(TwofoldError):
    """An output that cannot be rendered (unknown kind, bad size, bad colour)."""


class ViewError(TwofoldError):
    """A view or time that cannot be posed (pitch outside −90..90, a number that is not finite)."""


class SheetError(TwofoldError):
    """A double-sided sheet that cannot be built or operated on (no closed shape, a fold line that misses
    the shape, a degenerate region of interest)."""


class SheetFileError(ProblemsError):
    """A sheet document that breaks rules of the sheet format: one line per problem, at its JSON pointer."""

    what = "sheet"
