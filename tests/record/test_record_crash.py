"""Crash safety: SIGKILL mid-episode, recovery, truncation at every size, bad inputs, the CLI."""

from __future__ import annotations

import os
import signal
import struct
import subprocess
import sys
import textwrap

import numpy as np
import pytest
from mcap.reader import make_reader
from mcap.writer import Writer

from garmentfw.cli.main import main
from garmentfw.errors import RecordingError
from garmentfw.record.config import McapSinkConfig
from garmentfw.record.reader import read_episode, scan
from garmentfw.record.recover import recover
from garmentfw.record.sink import McapSink
from garmentfw.testing.compare import step_differences
from garmentfw.testing.episodes import demo_episode

STEPS = 12

CHILD = textwrap.dedent("""
    import sys, time
    from pathlib import Path
    from garmentfw.testing.episodes import demo_episode
    from garmentfw.record.config import McapSinkConfig
    from garmentfw.record.sink import McapSink

    episode = demo_episode(steps={steps}, seed=5)
    sink = McapSink(McapSinkConfig(dense_rate_hz=0))
    sink.open(episode.meta, Path(sys.argv[1]))
    for step in episode.steps:
        for frame in step.frames:
            sink.frame(frame)
        sink.write(step)
        print(step.index, flush=True)
    for frame in episode.steps[0].frames:  # a next primitive that never finishes
        sink.frame(frame)
    time.sleep(60)
""")


@pytest.fixture(scope="module")
def episode():
    return demo_episode(steps=STEPS, seed=5)


def _kill_after(tmp_path, acknowledged: int) -> int:
    child = subprocess.Popen([sys.executable, "-c", CHILD.format(steps=STEPS), str(tmp_path)],
                             stdout=subprocess.PIPE, text=True)
    try:
        seen = -1
        assert child.stdout is not None
        while seen < acknowledged - 1:
            line = child.stdout.readline()
            assert line, "the recorder exited before it was killed"
            seen = int(line)
        os.kill(child.pid, signal.SIGKILL)  # while it may be writing the next step
    finally:
        child.wait(timeout=30)
    assert child.returncode == -signal.SIGKILL
    return seen + 1


@pytest.mark.parametrize("acknowledged", [3, STEPS])
def test_sigkill_mid_episode_then_recover_keeps_every_finished_step(tmp_path, episode,
                                                                   acknowledged, capsys):
    written = _kill_after(tmp_path, acknowledged)
    path = tmp_path / "demo-0000.mcap"
    with pytest.raises(RecordingError, match=r"truncated.*--recover"):
        read_episode(path)
    assert main(["inspect", "--recover", str(path), str(tmp_path / "fixed.mcap")]) == 0
    assert "complete steps" in capsys.readouterr().out
    fixed = read_episode(tmp_path / "fixed.mcap")  # a valid, finished file now
    assert fixed.complete and fixed.meta == episode.meta
    assert written <= len(fixed.steps) <= STEPS
    if acknowledged == STEPS:
        assert len(fixed.steps) == STEPS
    for original, back in zip(episode.steps, fixed.steps, strict=False):
        assert step_differences(original, back, wall_time=False) == []


def test_truncation_at_any_size_recovers_a_prefix_of_the_steps(tmp_path, episode):
    sink = McapSink(McapSinkConfig(dense_rate_hz=0))
    sink.open(episode.meta, tmp_path)
    for step in episode.steps[:6]:
        sink.write(step)
    data = sink.close().read_bytes()
    counts = []
    for size in range(len(data) // 10, len(data), len(data) // 10):
        (tmp_path / "cut.mcap").write_bytes(data[:size])
        try:
            recover(tmp_path / "cut.mcap", tmp_path / "out.mcap")
        except RecordingError as error:
            assert "no complete chunk" in str(error)
            counts.append(0)
            continue
        steps = read_episode(tmp_path / "out.mcap").steps
        for original, back in zip(episode.steps, steps, strict=False):
            assert step_differences(original, back) == []
        counts.append(len(steps))
    assert counts == sorted(counts) and counts[-1] >= 4 and counts[0] <= 1


def test_recovering_a_complete_file_keeps_everything(tmp_path, episode):
    sink = McapSink(McapSinkConfig(dense_rate_hz=0))
    sink.open(episode.meta, tmp_path)
    for step in episode.steps[:3]:
        sink.write(step)
    path = sink.close()
    done = recover(path, tmp_path / "copy.mcap")
    assert done.problem == "" and done.messages == len(scan(path).messages)
    assert len(read_episode(tmp_path / "copy.mcap").steps) == 3
    with pytest.raises(RecordingError, match="into the input"):
        recover(path, path)


def _error_line(capsys, argv) -> str:
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and err.startswith("garmentfw: error: ")
    return err


def test_bad_inputs_give_one_clear_line(tmp_path, capsys, episode):
    (tmp_path / "notes.txt").write_text("not a recording\n")
    (tmp_path / "empty.mcap").write_bytes(b"")
    sink = McapSink(McapSinkConfig(dense_rate_hz=0))
    sink.open(episode.meta, tmp_path)
    sink.write(episode.steps[0])
    good = sink.close()
    data = bytearray(good.read_bytes())
    data[len(data) // 2] ^= 0xFF
    (tmp_path / "flipped.mcap").write_bytes(bytes(data))
    with (tmp_path / "foreign.mcap").open("wb") as stream:  # valid MCAP, not a garmentfw episode
        writer = Writer(stream)
        writer.start()
        writer.finish()

    assert "not an MCAP file" in _error_line(capsys, ["inspect", str(tmp_path / "notes.txt")])
    assert "not an MCAP file" in _error_line(capsys, ["inspect", str(tmp_path / "empty.mcap")])
    assert "no such file" in _error_line(capsys, ["inspect", str(tmp_path / "missing.mcap")])
    assert "corrupt" in _error_line(capsys, ["inspect", str(tmp_path / "flipped.mcap")])
    with pytest.raises(RecordingError, match="not a garmentfw episode"):
        read_episode(tmp_path / "foreign.mcap")
    assert "no complete chunk" in _error_line(
        capsys, ["inspect", "--recover", str(tmp_path / "foreign.mcap"), str(tmp_path / "x.mcap")])
    assert not (tmp_path / "x.mcap").exists()


def test_inspect_prints_topics_counts_duration_and_metadata(tmp_path, capsys, episode):
    sink = McapSink(McapSinkConfig(dense_rate_hz=0))
    sink.open(episode.meta, tmp_path)
    for step in episode.steps[:2]:
        sink.write(step)
    path = sink.close()
    assert main(["inspect", str(path)]) == 0
    out = capsys.readouterr().out
    duration = episode.steps[1].after.sim_time_s - episode.steps[0].before.sim_time_s
    assert f"2 steps, {duration:.3f} s of simulated time" in out
    assert "/camera/top/depth" in out and "foxglove.RawImage" in out
    line = next(x for x in out.splitlines() if "/camera/top/rgb" in x)
    assert line.split()[1] == "3"
    assert f"garmentfw.episode.task_id: {episode.meta.task.task_id}" in out


def _finished(episode, directory, config=None):
    sink = McapSink(config or McapSinkConfig(dense_rate_hz=0))
    sink.open(episode.meta, directory)
    for step in episode.steps[:3]:
        sink.write(step)
    return sink.close()


def _flipped(path, offset, name, mask=0xFF):
    data = bytearray(path.read_bytes())
    data[offset] ^= mask
    out = path.with_name(name)
    out.write_bytes(bytes(data))
    return out


def _layout(path):
    """The summary and the footer's summary start offset."""
    with path.open("rb") as stream:
        summary = make_reader(stream).get_summary()
    data = path.read_bytes()
    (summary_start,) = struct.unpack_from("<Q", data, len(data) - 37 + 9)
    return summary, summary_start


def test_a_clean_file_passes_every_check(tmp_path, episode):
    found = scan(_finished(episode, tmp_path))
    assert found.complete and found.problem == ""
    assert found.checks == [f"{found.chunks} chunk CRCs", "data section CRC", "summary CRC"]


def test_a_flipped_byte_in_the_summary_is_reported_as_the_summary(tmp_path, episode, capsys):
    path = _finished(episode, tmp_path)
    summary_start = _layout(path)[1]
    footer_start = path.stat().st_size - 37
    assert 0 < summary_start < footer_start
    # every byte of the summary is covered, whichever record it hits (lengths, ids, counts)
    offsets = np.linspace(summary_start, footer_start - 1, 25).astype(int)
    for k, offset in enumerate(offsets):
        damaged = _flipped(path, int(offset), f"summary-{k}.mcap")
        found = scan(damaged, allow_incomplete=True)
        assert "summary section" in found.problem, (offset, found.problem)
        assert not found.complete
    for k, offset in enumerate(range(footer_start, footer_start + 29, 4)):  # the footer record
        found = scan(_flipped(path, offset, f"footer-{k}.mcap"), allow_incomplete=True)
        assert "summary section" in found.problem or "footer" in found.problem, found.problem
        assert found.problem.startswith("corrupt: ")
    error = _error_line(capsys, ["inspect", str(damaged)])
    assert f"the summary section (bytes {summary_start}-{footer_start})" in error
    assert "data section is intact" in error and "--recover" in error
    # the data is intact: recovery rebuilds the summary and keeps every step
    assert main(["inspect", "--recover", str(damaged), str(tmp_path / "fixed.mcap")]) == 0
    fixed = read_episode(tmp_path / "fixed.mcap")
    assert fixed.complete and len(fixed.steps) == 3
    for original, back in zip(episode.steps, fixed.steps, strict=False):
        assert step_differences(original, back) == []


def test_a_crc_error_gives_the_offset_of_the_damaged_chunk(tmp_path, episode, capsys):
    path = _finished(episode, tmp_path, McapSinkConfig(compression="none"))
    summary, _ = _layout(path)
    chunk = sorted(summary.chunk_indexes, key=lambda c: c.chunk_start_offset)[1]
    middle = chunk.chunk_start_offset + chunk.chunk_length // 2
    damaged = _flipped(path, middle, "chunk.mcap")
    error = _error_line(capsys, ["inspect", str(damaged)])
    assert f"CRC mismatch in the chunk at byte {chunk.chunk_start_offset} (chunk 2 " in error
    found = scan(damaged, allow_incomplete=True)
    assert found.chunks == 1  # the chunk before the damaged one is kept
    assert len(read_episode(damaged, allow_incomplete=True).steps) == 0  # step 0 spans chunk 2


def test_a_flipped_byte_outside_the_chunks_fails_the_data_section_crc(tmp_path, episode):
    path = _finished(episode, tmp_path)
    data = path.read_bytes()
    offset = data.index(b'"task_id"')  # in the metadata record; a valid UTF-8 change
    found = scan(_flipped(path, offset + 2, "metadata.mcap", mask=0x01), allow_incomplete=True)
    assert found.problem.startswith("corrupt: the data section fails its CRC")
    with pytest.raises(RecordingError, match="data section fails its CRC"):
        read_episode(tmp_path / "metadata.mcap")
