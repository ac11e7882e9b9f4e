"""A checked, sequential read of an MCAP file: every CRC verified, damage located.

:func:`scan` reads a file record by record and says precisely what is wrong with a bad one: the
byte offset where the damaged record starts, and its section (data, summary, footer). The
reader (:mod:`garmentfw.record.reader`) rebuilds core records from the :class:`Scan`.
"""

from __future__ import annotations

import io
import struct
import zlib
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

from mcap.data_stream import ReadDataStream
from mcap.exceptions import McapError
from mcap.opcode import Opcode
from mcap.records import Channel, Chunk, DataEnd, Footer, Header, Message, Metadata, Schema
from mcap.stream_reader import CRCValidationError, StreamReader

from garmentfw.errors import RecordingError

__all__ = ["Scan", "scan"]

_MAGIC = b"\x89MCAP0\r\n"
_RECOVER_HINT = "keep its complete steps with `garmentfw inspect --recover IN OUT`"


@dataclass
class Scan:
    """Everything a sequential read of one MCAP file found."""

    path: Path
    header: Header | None = None
    schemas: dict[int, Schema] = field(default_factory=dict)
    channels: dict[int, Channel] = field(default_factory=dict)
    messages: list[Message] = field(default_factory=list)
    metadata: list[Metadata] = field(default_factory=list)
    chunks: int = 0
    complete: bool = False
    """True when the file ends with a footer (the writer finished it) and nothing is damaged."""
    problem: str = ""
    """Why the read stopped early (truncated or corrupt), empty for a complete file."""
    checks: list[str] = field(default_factory=list)
    """The integrity checks the file passed, e.g. ``["12 chunk CRCs", "data section CRC",
    "summary CRC"]`` (only for a complete file)."""

    def topic(self, message: Message) -> str:
        """Topic of a message."""
        return self.channels[message.channel_id].topic

    def metadata_named(self, name: str) -> Mapping[str, str]:
        """The metadata record ``name`` (empty when missing)."""
        return next((m.metadata for m in self.metadata if m.name == name), {})


def scan(path: Path | str, *, allow_incomplete: bool = False) -> Scan:
    """Read every record of ``path`` in file order, validating every CRC the file carries.

    Checked: each chunk's CRC, the data section's CRC (when the writer stored one) and the
    summary section's CRC (stored in the footer). A problem names the byte offset where the
    damaged record starts and the section it lies in; a damaged summary leaves the data intact
    (``--recover`` rebuilds the summary). Records of the summary section are only checked, never
    used: everything the reader needs is in the data section.

    Args:
        path: The MCAP file.
        allow_incomplete: Return what was read before a truncation or corruption (every complete
            chunk) instead of raising.

    Raises:
        RecordingError: Not a file, not MCAP, or (unless ``allow_incomplete``) truncated/corrupt.

    """
    path = Path(path)
    if not path.is_file():
        raise RecordingError(f"{path}: no such file; pass an episode .mcap file or a run directory")
    with path.open("rb") as stream:
        if stream.read(len(_MAGIC)) != _MAGIC:
            raise RecordingError(f"{path}: not an MCAP file (bad magic bytes); pass a .mcap episode")
        result = Scan(path=path)
        sections = _sections(stream, path.stat().st_size)
        stream.seek(0)
        _read_records(stream, result, sections)
    if not result.complete and not result.problem:
        result.problem = "truncated (no footer)"
    if result.problem and not allow_incomplete:
        raise RecordingError(f"{path}: {result.problem}, {result.chunks} complete chunks; "
                             f"{_RECOVER_HINT}")
    return result


_FOOTER = struct.Struct("<BQQQI")  # opcode, record length, summary start, offsets start, CRC
_FOOTER_CRC_PREFIX = _FOOTER.size - 4  # the summary CRC covers the footer up to itself


@dataclass(frozen=True)
class _Sections:
    """Where the sections of a finished file lie, as its footer says (read before the scan)."""

    summary_start: int
    """Offset of the summary section (0: the file has none)."""
    footer_start: int
    """Offset of the footer record."""
    summary_crc_ok: bool | None
    """The summary section and footer match the footer's CRC (None: no CRC stored)."""
    footer_ok: bool = True
    """The file ends with magic bytes after a well-formed footer record."""

    def of(self, offset: int) -> str:
        """Name of the section holding ``offset``."""
        if offset >= self.footer_start:
            return "footer"
        if self.summary_start and offset >= self.summary_start:
            return "summary section"
        return "data section"

    def damage(self) -> str:
        """The problem of a summary that fails its CRC, or of a malformed footer."""
        if not self.footer_ok:
            return (f"corrupt: the footer (byte {self.footer_start}) is malformed; the data "
                    f"section may be intact")
        begin = self.summary_start or self.footer_start
        where = f" (bytes {begin}-{self.footer_start})" if begin <= self.footer_start else ""
        return (f"corrupt: the summary section{where} or the footer fails its CRC; the data "
                f"section is intact")


def _sections(stream: IO[bytes], size: int) -> _Sections | None:
    """The sections of a file that ends with a footer and magic (None: truncated or damaged)."""
    tail = _FOOTER.size + len(_MAGIC)
    if size < 2 * len(_MAGIC) + tail:
        return None
    footer_start = size - tail
    stream.seek(footer_start)
    data = stream.read(tail)
    opcode, length, summary_start, _, crc = _FOOTER.unpack_from(data)
    if data[-len(_MAGIC):] != _MAGIC:
        return None  # truncated (or not finished)
    if opcode != Opcode.FOOTER or length != _FOOTER.size - 9:
        return _Sections(summary_start=0, footer_start=footer_start, summary_crc_ok=False,
                         footer_ok=False)
    ok: bool | None = None
    if crc:
        begin = summary_start or footer_start
        if begin <= footer_start:
            stream.seek(begin)
            ok = zlib.crc32(stream.read(footer_start + _FOOTER_CRC_PREFIX - begin)) == crc
        else:  # a summary after the footer: the footer itself is damaged
            ok = False
    return _Sections(summary_start=summary_start, footer_start=footer_start, summary_crc_ok=ok)


def _read_records(stream: IO[bytes], result: Scan, sections: _Sections | None) -> None:
    """Fill ``result`` from ``stream``; on damage set ``result.problem`` and stop."""
    records = StreamReader(stream, emit_chunks=True, validate_crcs=True).records
    start, in_summary = 0, False

    def where(offset: int) -> str:
        return f" in the {sections.of(offset)}" if sections is not None else ""

    try:
        while True:
            start = stream.tell()  # where the next record begins
            record = next(records, None)
            if record is None:
                break
            if isinstance(record, Chunk):
                _add_chunk(result, record)
            elif isinstance(record, DataEnd):
                in_summary = True
                if record.data_section_crc:
                    result.checks.append("data section CRC")
            elif isinstance(record, Footer):
                result.complete = True
            elif not in_summary:  # the summary repeats schemas and channels: checked, not used
                _add_record(result, record)
    except CRCValidationError as error:
        if isinstance(error.record, DataEnd):
            result.problem = (f"corrupt: the data section fails its CRC (checked at its end, byte "
                              f"{start}): a record outside the chunks (header, metadata or a "
                              f"message index) is damaged")
        else:
            result.problem = (f"corrupt: CRC mismatch in the chunk at byte {start} (chunk "
                              f"{result.chunks + 1} of the data section)")
    except (McapError, struct.error, EOFError, ValueError, zlib.error) as error:
        if _is_truncation(error) and sections is None:
            size = stream.seek(0, io.SEEK_END)
            result.problem = f"truncated: the record at byte {start} of {size} is incomplete"
        else:
            result.problem = (f"corrupt: the record at byte {start}{where(start)} is unreadable "
                              f"({_reason(error)})")
    except Exception as error:  # zstd/lz4 raise their own types
        result.problem = (f"corrupt: the record at byte {start}{where(start)} is unreadable "
                          f"({_reason(error)})")
    if sections is not None and sections.summary_crc_ok is False and (
            not result.problem or in_summary):
        # a damaged summary can derail the parse anywhere after the data: blame the summary
        result.problem = sections.damage()
    if result.problem:
        result.complete = False
        return
    if result.complete:
        result.checks.insert(0, f"{result.chunks} chunk CRCs")
        if sections is not None and sections.summary_crc_ok:
            result.checks.append("summary CRC")


def _reason(error: Exception) -> str:
    return str(error) or type(error).__name__


def _is_truncation(error: Exception) -> bool:
    return type(error).__name__ == "EndOfFile" or isinstance(error, EOFError | struct.error)


def _add_chunk(result: Scan, chunk: Chunk) -> None:
    for record in _chunk_records(chunk):  # parsed whole before any is used: all or nothing
        _add_record(result, record)
    result.chunks += 1


_MESSAGE_HEAD = struct.Struct("<HIQQ")
_OPCODE_LENGTH = struct.Struct("<BQ")


def _chunk_records(chunk: Chunk) -> list[Any]:
    """The records of a chunk, CRC-checked (a faster equivalent of mcap's ``breakup_chunk``)."""
    if chunk.compression == "zstd":
        import zstandard

        data = zstandard.decompress(chunk.data, chunk.uncompressed_size)
    elif chunk.compression == "lz4":
        import lz4.frame

        data = lz4.frame.decompress(chunk.data)
    elif chunk.compression == "":
        data = chunk.data
    else:
        raise ValueError(f"unknown chunk compression {chunk.compression!r}")
    if chunk.uncompressed_crc and zlib.crc32(data) != chunk.uncompressed_crc:
        raise CRCValidationError(expected=chunk.uncompressed_crc, actual=zlib.crc32(data),
                                 record=chunk)
    records: list[Any] = []
    position, size = 0, len(data)
    while position < size:
        opcode, length = _OPCODE_LENGTH.unpack_from(data, position)
        start, end = position + 9, position + 9 + length
        if end > size:
            raise ValueError("a record overruns its chunk")
        if opcode == Opcode.MESSAGE:
            channel_id, sequence, log_time, publish_time = _MESSAGE_HEAD.unpack_from(data, start)
            records.append(Message(channel_id=channel_id, sequence=sequence, log_time=log_time,
                                   publish_time=publish_time, data=data[start + 22:end]))
        elif opcode in (Opcode.SCHEMA, Opcode.CHANNEL):
            kind = Schema if opcode == Opcode.SCHEMA else Channel
            records.append(kind.read(ReadDataStream(io.BytesIO(data[start:end]))))
        position = end
    return records


def _add_record(result: Scan, record: Any) -> None:
    if isinstance(record, Header):
        result.header = record
    elif isinstance(record, Schema):
        result.schemas[record.id] = record
    elif isinstance(record, Channel):
        result.channels[record.id] = record
    elif isinstance(record, Message):
        if record.channel_id in result.channels:
            result.messages.append(record)
    elif isinstance(record, Metadata) and all(m.name != record.name for m in result.metadata):
        result.metadata.append(record)
