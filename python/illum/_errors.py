"""The package's exceptions and warnings."""

from __future__ import annotations

from typing import Optional

__all__ = ["InputError", "IllumWarning"]


class InputError(ValueError):
    """A problem in an input file (scene, spectrum, photometric file) or scene text.

    Attributes
    ----------
    path : str
        The file (for scene text given to :meth:`illum.Scene.from_toml`, the name it was
        given, ``"<string>"`` by default).
    line : int or None
        1-based line, ``None`` when the file as a whole is at fault.
    field : str or None
        The key, field or table concerned, when known (for a whole-table fault, such as an
        unknown table, the table as the file writes it: ``"[[boxes]]"``).
    table : str or None
        For a scene error, the table the fault is in (``"[[boxes]]"``); ``None`` otherwise.
    message : str
        What is wrong and what is expected (without the location).
    """

    def __init__(
        self,
        text: str,
        path: str,
        line: Optional[int] = None,
        field: Optional[str] = None,
        message: Optional[str] = None,
    ) -> None:
        super().__init__(text)
        self.path = path
        self.line = line
        self.field = field
        self.message = message if message is not None else text
        self.table: Optional[str] = None

    def __reduce__(self):  # keeps the attributes through pickling (multiprocessing, Dask)
        args = (str(self), self.path, self.line, self.field, self.message)
        return (type(self), args, {"table": self.table})


class IllumWarning(UserWarning):
    """A probable mistake or a caution from illum (a conversion made, a receiver in a
    luminaire's near field, an interreflection that did not converge)."""
