"""Recovering a truncated or damaged episode file: every complete chunk, rewritten validly."""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from mcap.writer import Writer

from garmentfw.errors import RecordingError
from garmentfw.record.reader import scan
from garmentfw.validation import check_output_dir

__all__ = ["Recovery", "recover"]


@dataclass(frozen=True)
class Recovery:
    """What :func:`recover` kept."""

    output: Path
    chunks: int
    """Complete chunks read from the input."""
    messages: int
    """Messages written to the output."""
    problem: str
    """What was wrong with the input (empty when it was already complete)."""


def recover(source: Path | str, output: Path | str) -> Recovery:
    """Write every complete chunk of ``source`` (schemas, channels, messages, metadata) to ``output``.

    The output is written to a temporary sibling and renamed, so a failed recovery leaves nothing.

    Raises:
        RecordingError: ``source`` is not MCAP, has no complete chunk, or ``output`` is ``source``,
            a folder, or cannot be written.
        ConfigError: ``output``'s folder cannot be created or written (under a file, ``/proc``).

    """
    source, output = Path(source), Path(output)
    if output.exists() and output.resolve() == source.resolve():
        raise RecordingError(f"{output}: recovering into the input file; choose another OUT path")
    if output.is_dir():
        raise RecordingError(f"{output} is a folder; give OUT as the path of the .mcap file to write")
    check_output_dir(output.parent, what="the folder of OUT", hint="choose another OUT path")
    found = scan(source, allow_incomplete=True)
    if not found.messages:
        raise RecordingError(f"{source}: {found.problem or 'empty'}, and no complete chunk with "
                             f"messages to recover")
    output.parent.mkdir(parents=True, exist_ok=True)
    partial = output.with_name(f".{output.name}.partial-{os.getpid()}")
    try:
        with partial.open("wb") as stream:
            writer = Writer(stream)
            header = found.header
            writer.start(profile=header.profile if header else "",
                         library=header.library if header else "garmentfw recover")
            schema_ids = {sid: writer.register_schema(s.name, s.encoding, s.data)
                          for sid, s in sorted(found.schemas.items())}
            channel_ids = {cid: writer.register_channel(c.topic, c.message_encoding,
                                                        schema_ids.get(c.schema_id, 0),
                                                        dict(c.metadata))
                           for cid, c in sorted(found.channels.items())}
            for record in found.metadata:
                writer.add_metadata(record.name, dict(record.metadata))
            for message in found.messages:
                writer.add_message(channel_ids[message.channel_id], log_time=message.log_time,
                                   data=message.data, publish_time=message.publish_time,
                                   sequence=message.sequence)
            writer.finish()
        partial.replace(output)
    except OSError as error:
        raise RecordingError(f"{output}: cannot write the recovered file ({error.strerror or error}); "
                             "choose another OUT path") from None
    finally:
        partial.unlink(missing_ok=True)
    return Recovery(output=output, chunks=found.chunks, messages=len(found.messages),
                    problem=found.problem)
