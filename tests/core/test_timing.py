"""The loop's timing spans: nested paths, counts, exclusive time, taken once."""

from __future__ import annotations

import time

from garmentfw import timing


def test_spans_nest_into_paths_and_are_taken_once():
    timing.take()
    with timing.span("decision"):
        with timing.span("network"):
            time.sleep(0.02)
        with timing.span("network"):
            pass
        timing.add("builds", 0.0, 7)
    with timing.span("primitive"):
        time.sleep(0.01)
    totals = timing.take()
    assert totals["decision.network#"] == 2 and totals["decision#"] == 1
    assert totals["decision.builds#"] == 7 and totals["decision.builds"] == 0.0
    assert totals["decision.network"] >= 0.02
    assert totals["decision"] >= totals["decision.network"]
    assert 0.01 <= totals["primitive"] < 0.5
    assert timing.take() == {}


def test_exclusive_time_leaves_out_direct_children_only():
    totals = {"a": 10.0, "a.b": 4.0, "a.b.c": 1.0, "a.d": 3.0, "e": 2.0, "a#": 1.0}
    own = timing.exclusive(totals)
    assert own == {"a": 3.0, "a.b": 3.0, "a.b.c": 1.0, "a.d": 3.0, "e": 2.0}


def test_merge_adds_totals():
    into = {"a": 1.0, "a#": 1.0}
    assert timing.merge({"a": 2.0, "a#": 1.0, "b": 0.5}, into) == {"a": 3.0, "a#": 2.0, "b": 0.5}
