"""An MCAP file read record by record, without its index: what a truncated or unfinished file still holds."""

from __future__ import annotations

import struct
from collections.abc import Iterator
from pathlib import Path

from mcap.exceptions import McapError
from mcap.records import Channel, Message, Schema
from mcap.stream_reader import StreamReader


def whole_messages(path: Path, where: dict | None = None) -> Iterator[tuple[str, str, int, bytes]]:
    """(topic, schema name, log time [ns], data) of every whole message of the file, in file order, up to the
    first broken record; ``where["read_to"]`` is then the byte offset reached and ``where["schemas"]`` the
    message definitions the file embeds (type name -> text)."""
    schemas: dict[int, str] = {}
    texts: dict[str, str] = {}
    channels: dict[int, tuple[str, str]] = {}
    with open(path, "rb") as f:
        try:
            for rec in StreamReader(f, skip_magic=False).records:
                if isinstance(rec, Schema):
                    schemas[rec.id] = rec.name
                    texts[rec.name] = bytes(rec.data).decode(errors="replace")
                elif isinstance(rec, Channel):
                    channels[rec.id] = (rec.topic, schemas.get(rec.schema_id, ""))
                elif isinstance(rec, Message) and rec.channel_id in channels:
                    topic, msgtype = channels[rec.channel_id]
                    yield topic, msgtype, int(rec.log_time), bytes(rec.data)
        except (McapError, EOFError, ValueError, AssertionError, struct.error):
            pass                    # the file ends mid-record (a header cut short: struct.error): stop at the last
            #                         whole one (the caller says so)
        finally:
            if where is not None:
                where["read_to"] = f.tell()
                where["schemas"] = texts
