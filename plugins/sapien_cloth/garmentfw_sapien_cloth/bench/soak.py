"""``garmentfw bench soak --primitives N``: random valid primitives on the SAPIEN simulator.

Episode ``i`` runs on training task ``i // C`` of category ``i % C`` (the C categories in
:class:`garmentfw.types.GarmentCategory` order, or ``--category``), with the random policy
(uniform over the valid flings and pick-and-places of the standard transform set) seeded from
``(--seed, i)``, for ``--steps`` primitives or until it stops. A simulation that diverges (NaN,
explosion: :class:`garmentfw.errors.SimulationError`) ends its episode and is listed with its
task id, its seed and the command that replays it (``--replay i``); any other error of ours is
listed the same way. Nothing is recorded but the log.

Every finished episode is appended to ``OUT/soak.jsonl`` (default ``runs/soak``), so a soak
stopped at any point continues where it was with the same command; its wall time sums over
the sessions.
"""

from __future__ import annotations

import argparse
import json
import os
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from garmentfw.types import GarmentCategory

__all__ = ["EpisodeLine", "Settings", "main", "run_one", "summarize"]

LOG = "soak.jsonl"
"""The soak's log inside ``--out``: a settings line, then one line per finished episode."""


@dataclass(frozen=True)
class Settings:
    """What decides every episode of a soak (a resumed soak must match)."""

    seed: int
    steps: int
    categories: tuple[str, ...]


@dataclass(frozen=True)
class EpisodeLine:
    """One finished episode of a soak."""

    episode: int
    task_id: str
    category: str
    policy_seed: int
    primitives: int
    """Primitives executed (the diverged one not counted)."""
    outcome: str
    """``ok``, ``stopped`` (no valid action), ``diverged`` or ``error``."""
    message: str
    """The error or the reason it stopped; empty when ``ok``."""
    wall_s: float


def _episode_setup(settings: Settings, index: int) -> tuple[Any, int]:
    from garmentfw.core import seeded_rng
    from garmentfw.tasks import make_task
    from garmentfw.types import Split

    category = settings.categories[index % len(settings.categories)]
    task = make_task(category, Split.TRAIN, index // len(settings.categories))
    return task, int(seeded_rng(settings.seed, index).integers(2**31))


def run_one(sim: Any, settings: Settings, index: int) -> EpisodeLine:
    """Episode ``index`` of the soak on ``sim`` (deterministic: the same line every time)."""
    from garmentfw.core import Primitive
    from garmentfw.errors import GarmentfwError
    from garmentfw.policies import RandomPolicy
    from garmentfw.primitives import Fling, PickPlace
    from garmentfw.rollout import run_episode
    from garmentfw.types import EpisodeMeta, PrimitiveKind

    task, policy_seed = _episode_setup(settings, index)
    started = time.perf_counter()
    meta = EpisodeMeta(episode_id=f"soak_{index:05d}", task=task, seed=policy_seed)
    primitives: dict[PrimitiveKind, Primitive] = {PrimitiveKind.FLING: Fling(),
                                                  PrimitiveKind.PICK_PLACE: PickPlace()}
    try:
        result = run_episode(sim=sim, policy=RandomPolicy(), primitives=primitives, meta=meta,
                             metrics=[], reward=None, sink=None, max_steps=settings.steps,
                             stop_on_divergence=True)
    except GarmentfwError as error:
        first = (str(error).splitlines() or [type(error).__name__])[0]
        return EpisodeLine(index, task.task_id, str(task.garment.category), policy_seed, -1,
                           "error", f"{type(error).__name__}: {first}",
                           time.perf_counter() - started)
    stopped = result.stopped or ""
    outcome = ("diverged" if stopped.startswith("diverged") else "stopped" if stopped else "ok")
    return EpisodeLine(index, task.task_id, str(task.garment.category), policy_seed,
                       len(result.primitives), outcome, stopped, time.perf_counter() - started)


def _read_log(path: Path, settings: Settings) -> list[EpisodeLine]:
    """The episodes already run by a soak with these settings (a torn last line dropped)."""
    if not path.is_file():
        return []
    lines = path.read_text().splitlines()
    try:
        saved = Settings(**{**json.loads(lines[0])["settings"],
                            "categories": tuple(json.loads(lines[0])["settings"]["categories"])})
    except (IndexError, ValueError, KeyError, TypeError):
        raise SystemExit(f"garmentfw bench soak: error: {path} is not a soak log; give another "
                         "--out folder") from None
    if saved != settings:
        raise SystemExit(f"garmentfw bench soak: error: {path} holds a soak with other settings "
                         f"({asdict(saved)}); give another --out folder or the same settings")
    done = []
    for line in lines[1:]:
        try:
            done.append(EpisodeLine(**json.loads(line)))
        except (ValueError, TypeError):
            break  # the line being written when the soak was stopped
    return done


def summarize(settings: Settings, lines: list[EpisodeLine]) -> dict[str, Any]:
    """The soak's report: counts per category, every divergence and error named."""
    per: dict[str, dict[str, int]] = {}
    for line in lines:
        row = per.setdefault(line.category, {"episodes": 0, "primitives": 0, "diverged": 0,
                                             "errors": 0, "stopped": 0})
        row["episodes"] += 1
        row["primitives"] += max(0, line.primitives)
        row["diverged"] += line.outcome == "diverged"
        row["errors"] += line.outcome == "error"
        row["stopped"] += line.outcome == "stopped"
    wall = sum(line.wall_s for line in lines)
    primitives = sum(row["primitives"] for row in per.values())
    named = [{"episode": line.episode, "task_id": line.task_id, "policy_seed": line.policy_seed,
              "outcome": line.outcome, "after_primitives": line.primitives,
              "message": line.message,
              "replay": f"garmentfw bench soak --replay {line.episode} --seed {settings.seed} "
                        f"--steps {settings.steps}"}
             for line in lines if line.outcome in ("diverged", "error")]
    return {"episodes": len(lines), "primitives": primitives,
            "diverged": sum(row["diverged"] for row in per.values()),
            "errors": sum(row["errors"] for row in per.values()),
            "stopped": sum(row["stopped"] for row in per.values()),
            "wall_s": round(wall, 1), "primitives_per_s": round(primitives / wall, 3) if wall else 0.0,
            "categories": per, "faults": named}


def main(argv: list[str]) -> int:
    """Entry point of ``garmentfw bench soak``."""
    parser = argparse.ArgumentParser(prog="garmentfw bench soak", description=__doc__.split("\n")[0])
    parser.add_argument("--primitives", type=int, default=1000,
                        help="run episodes until this many primitives are done (default 1000)")
    parser.add_argument("--steps", type=int, default=10, help="primitives per episode (default 10)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--category", action="append", choices=[c.value for c in GarmentCategory],
                        help="only these categories (repeatable; default all)")
    parser.add_argument("--out", type=Path, default=Path("runs/soak"),
                        help="folder of the soak's log (default runs/soak)")
    parser.add_argument("--replay", type=int, metavar="EPISODE",
                        help="run only this episode again and print its line")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    args = parser.parse_args(argv)
    if args.primitives < 1 or args.steps < 1:
        raise SystemExit("garmentfw bench soak: error: --primitives and --steps must be >= 1")
    os.environ.setdefault("NUMBA_NUM_THREADS", "1")
    from tqdm import tqdm

    from garmentfw_sapien_cloth.simulator import SapienClothSimulator

    settings = Settings(args.seed, args.steps,
                        tuple(args.category or [c.value for c in GarmentCategory]))
    sim = SapienClothSimulator()
    try:
        if args.replay is not None:
            print(json.dumps(asdict(run_one(sim, settings, args.replay))))
            return 0
        args.out.mkdir(parents=True, exist_ok=True)
        path = args.out / LOG
        lines = _read_log(path, settings)
        if not lines:
            path.write_text(json.dumps({"settings": asdict(settings)}) + "\n")
        else:  # rewrite without a torn last line
            path.write_text("\n".join([path.read_text().splitlines()[0],
                                       *(json.dumps(asdict(line)) for line in lines)]) + "\n")
        done = sum(max(0, line.primitives) for line in lines)
        with path.open("a") as log, tqdm(total=args.primitives, initial=min(done, args.primitives),
                                         unit="primitive", desc="soak", disable=None) as bar:
            while done < args.primitives:
                line = run_one(sim, settings, len(lines))
                lines.append(line)
                log.write(json.dumps(asdict(line)) + "\n")
                log.flush()
                done += max(0, line.primitives)
                bar.update(max(0, line.primitives))
                if line.outcome in ("diverged", "error"):
                    tqdm.write(f"episode {line.episode} ({line.task_id}): {line.message}")
    finally:
        sim.close()
    report = summarize(settings, lines)
    if args.json:
        print(json.dumps(report))
        return 0
    for key in ("episodes", "primitives", "diverged", "errors", "stopped", "wall_s",
                "primitives_per_s"):
        print(f"{key:16s} {report[key]}")
    for category, row in report["categories"].items():
        print(f"  {category:12s} " + ", ".join(f"{k} {v}" for k, v in row.items()))
    for fault in report["faults"]:
        print(f"{fault['outcome']}: episode {fault['episode']} ({fault['task_id']}, policy seed "
              f"{fault['policy_seed']}) after {fault['after_primitives']} primitives: "
              f"{fault['message']}; replay: {fault['replay']}")
    return 0
