"""A user's text file (a CSV of motion, RAOs, sea states, a hindcast), read as people save
them: UTF-8 with or without the byte-order mark that spreadsheets write, any line endings; a
file that is too large, not a regular file or not UTF-8 is refused naming it."""

from __future__ import annotations

import codecs
from pathlib import Path


def read_user_text(path, max_bytes: int, what: str = "file") -> str:
    """The text of ``path`` (its UTF-8 byte-order mark dropped), at most ``max_bytes`` bytes;
    ``ValueError`` naming the ``what`` and the path otherwise (the first byte that is not
    UTF-8 named by its offset)."""
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"{what} {path}: not a regular file")
    with path.open("rb") as f:
        data = f.read(max_bytes + 1)
    if len(data) > max_bytes:
        raise ValueError(f"{what} {path}: larger than {max_bytes} bytes")
    if data.startswith(codecs.BOM_UTF8):
        data = data[len(codecs.BOM_UTF8) :]
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ValueError(
            f"{what} {path}: not UTF-8 text (byte {exc.start}); save it as UTF-8 CSV"
        ) from None
