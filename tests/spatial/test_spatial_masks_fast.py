"""The cached masks (``action_masks``) equal the from-scratch oracle (``action_masks_reference``)."""

import dataclasses
import json

import numpy as np
import pytest

from garmentfw.camera import top_down_camera
from garmentfw.spatial import TransformSet, action_masks, observation_masks, reach_map, transform_set
from garmentfw.spatial.maskcache import LruCache, clear_mask_caches, mask_cache_info
from garmentfw.spatial.masks import action_masks_reference
from garmentfw.testing import FakeSimulatorConfig
from garmentfw.types import ArmBase, Observation

FAKE = FakeSimulatorConfig()
ARMS = ArmBase.facing_pair(FAKE.arm_base_x_m, reach_m=FAKE.arm_reach_m)  # the fake's arms
MODES = ("both", "ordered")


@pytest.fixture(autouse=True)
def _empty_caches():
    clear_mask_caches()
    yield
    clear_mask_caches()


def assert_masks_equal(fast, reference):
    for field in dataclasses.fields(fast):
        if field.name == "pick_place_arms":
            continue
        ours, theirs = getattr(fast, field.name), getattr(reference, field.name)
        assert ours.dtype == theirs.dtype and ours.shape == theirs.shape, field.name
        assert np.array_equal(ours, theirs), field.name
    assert list(fast.pick_place_arms) == list(reference.pick_place_arms)
    for arm, mask in reference.pick_place_arms.items():
        assert fast.pick_place_arms[arm].dtype == mask.dtype
        assert np.array_equal(fast.pick_place_arms[arm], mask), arm


def blob(size, rng, *, count=4):
    """A union of random ellipses, about garment-sized."""
    rows, cols = np.mgrid[:size, :size] / size
    mask = np.zeros((size, size), bool)
    for _ in range(count):
        (r, c), (a, b) = rng.uniform(0.25, 0.75, 2), rng.uniform(0.05, 0.25, 2)
        mask |= ((rows - r) / a) ** 2 + ((cols - c) / b) ** 2 <= 1
    return mask


def garment_masks(size):
    rng = np.random.default_rng(size)
    edge = np.zeros((size, size), bool)
    edge[: size // 3, : size // 4] = True  # a garment in the corner, cut by two edges
    edge[:, -2:] = True  # and a strip along the right edge
    return {
        "empty": np.zeros((size, size), bool),
        "full": np.ones((size, size), bool),
        "blob": blob(size, rng),
        "blob2": blob(size, rng, count=7),
        "noise": rng.random((size, size)) < 0.5,
        "edge": edge,
    }


def noisy_reach_maps(camera, arms, seed):
    """The arms' discs with holes: exact maps that are not the discs the masks would draw."""
    rng = np.random.default_rng(seed)
    return {name: disc & (rng.random(disc.shape) < 0.9)
            for name, disc in reach_map(camera, arms).items()}


def reach_cases(camera):
    maps = noisy_reach_maps(camera, ARMS, 0)
    return {
        "discs": None,
        "maps": maps,
        "mixed": {"right": maps["right"]},  # left: its disc
    }


@pytest.mark.parametrize("preset", ["standard", "cloth_funnels", "flingbot"])
def test_masks_equal_the_reference_on_every_preset(preset):
    size = 48  # every preset's rotations and scales, on a small image (the oracle is slow)
    ts = transform_set(preset, image_size=(size, size))
    camera = top_down_camera(width=size, height=size, height_m=FAKE.camera_height_m)
    for reach_maps in reach_cases(camera).values():
        for garment in garment_masks(size).values():
            for mode in MODES:
                kwargs = dict(arms=ARMS, reach_maps=reach_maps, fling_assignments=mode)
                assert_masks_equal(action_masks(ts, garment, camera, **kwargs),
                                   action_masks_reference(ts, garment, camera, **kwargs))
    assert mask_cache_info()["reach"].misses == 3  # one per reach case, both modes share it


@pytest.mark.parametrize("reach", ["discs", "maps"])
def test_masks_equal_the_reference_on_the_full_apsnet_set(reach):
    ts = transform_set("standard")
    camera = top_down_camera(height_m=FAKE.camera_height_m)
    masks = garment_masks(128)
    reach_maps = reach_cases(camera)[reach]
    for name, mode in (("blob", "both"), ("edge", "both"), ("blob2", "ordered")):
        kwargs = dict(arms=ARMS, reach_maps=reach_maps, fling_assignments=mode)
        fast = action_masks(ts, masks[name], camera, **kwargs)
        assert_masks_equal(fast, action_masks_reference(ts, masks[name], camera, **kwargs))
    assert fast.fling.any() and fast.pick_place.any()  # a case with something to compare
    assert mask_cache_info()["reach"].hits == 2


def test_one_or_no_arm_equals_the_reference():
    ts = transform_set("standard", image_size=(32, 32))
    camera = top_down_camera(width=32, height=32)
    garment = blob(32, np.random.default_rng(1))
    for arms in (ARMS[:1], ()):
        fast = action_masks(ts, garment, camera, arms=arms)
        assert_masks_equal(fast, action_masks_reference(ts, garment, camera, arms=arms))
        assert not fast.fling.any()


SMALL = TransformSet(rotations_rad=(-1.0, 0.0, 0.5, 2.0), scales=(1.0, 1.7), image_size=(32, 32),
                     fling_half_width_px=5.0, place_distance_px=3.0)
SMALL_CAMERA = top_down_camera(width=32, height=32)


def misses():
    return mask_cache_info()["reach"].misses


def check(garment, camera=SMALL_CAMERA, arms=ARMS, reach_maps=None, ts=SMALL):
    fast = action_masks(ts, garment, camera, arms=arms, reach_maps=reach_maps)
    assert_masks_equal(fast, action_masks_reference(ts, garment, camera, arms=arms,
                                                    reach_maps=reach_maps))
    return fast


def test_a_changed_camera_arm_or_reach_map_misses_the_cache():
    rng = np.random.default_rng(2)
    garment = lambda: blob(32, rng)  # noqa: E731 - a new garment mask every step
    check(garment())
    assert misses() == 1
    check(garment())  # a new garment mask, same camera and arms: a hit
    assert misses() == 1 and mask_cache_info()["reach"].hits == 1
    check(garment(), camera=top_down_camera(width=32, height=32, height_m=2.1))
    assert misses() == 2
    moved = (ARMS[0], dataclasses.replace(ARMS[1], position_m=(0.70, 0.0, 0.0)))
    check(garment(), arms=moved)
    assert misses() == 3
    check(garment(), arms=(ARMS[0], dataclasses.replace(ARMS[1], reach_m=0.6)))
    assert misses() == 4
    check(garment(), arms=ARMS[::-1])  # the same arms in another order
    assert misses() == 5
    maps = noisy_reach_maps(SMALL_CAMERA, ARMS, 3)
    check(garment(), reach_maps=maps)
    assert misses() == 6
    flipped = {name: reach.copy() for name, reach in maps.items()}
    flipped["left"][16, 10] = ~flipped["left"][16, 10]  # one pixel of one map
    check(garment(), reach_maps=flipped)
    assert misses() == 7
    check(garment(), reach_maps={name: reach.astype(np.uint8) for name, reach in maps.items()})
    assert misses() == 7  # the same content in a new array (and dtype) hits
    check(garment(), ts=dataclasses.replace(SMALL, place_distance_px=4.0))
    assert misses() == 8 and mask_cache_info()["source"].misses == 2


def test_a_map_for_an_arm_that_is_not_there_is_ignored():
    garment = blob(32, np.random.default_rng(4))
    check(garment, reach_maps={"third": np.zeros((32, 32), bool)})
    check(garment)
    assert misses() == 1


def test_observation_masks_use_the_cache():
    garment = blob(32, np.random.default_rng(5))
    obs = Observation(rgb=np.zeros((32, 32, 3), np.uint8), depth=np.ones((32, 32), np.float32),
                      mask=garment, camera=SMALL_CAMERA, arms=ARMS)
    for _ in range(2):
        assert_masks_equal(observation_masks(SMALL, obs),
                           action_masks_reference(SMALL, garment, SMALL_CAMERA, arms=ARMS))
    assert misses() == 1


def test_the_callers_masks_are_their_own():
    garment = blob(32, np.random.default_rng(6))
    first = check(garment)
    for field in dataclasses.fields(first):
        value = getattr(first, field.name)
        for array in value.values() if isinstance(value, dict) else (value,):
            assert array.flags.writeable
            array[...] = ~array  # scribbling on a result ...
    check(garment)  # ... leaves the cached part intact
    assert misses() == 1


def test_the_reach_cache_is_bounded():
    garment = blob(32, np.random.default_rng(7))
    maxsize = mask_cache_info()["reach"].maxsize
    for k in range(maxsize + 2):
        arms = (ARMS[0], dataclasses.replace(ARMS[1], position_m=(0.7 + 0.01 * k, 0.0, 0.0)))
        action_masks(SMALL, garment, SMALL_CAMERA, arms=arms)
    info = mask_cache_info()["reach"]
    assert (info.size, info.misses) == (maxsize, maxsize + 2)
    action_masks(SMALL, garment, SMALL_CAMERA, arms=(ARMS[0], dataclasses.replace(
        ARMS[1], position_m=(0.7, 0.0, 0.0))))  # the first one was dropped
    assert mask_cache_info()["reach"].misses == maxsize + 3


def test_lru_cache_drops_the_least_recently_used():
    cache: LruCache[int] = LruCache(2)
    cache.put("a", 1)
    cache.put("b", 2)
    assert cache.get("a") == 1  # "b" is now the least recently used
    cache.put("c", 3)
    assert (cache.get("b"), cache.get("a"), cache.get("c")) == (None, 1, 3)
    info = cache.info()
    assert (info.hits, info.misses, info.size, info.maxsize) == (3, 1, 2, 2)
    with pytest.raises(ValueError, match="maxsize"):
        LruCache(0)


def test_the_masks_benchmark_is_registered_and_reports_json(capsys):
    from garmentfw import registry
    from garmentfw.registry import ComponentKind

    main = registry.get(ComponentKind.BENCHMARK, "masks").factory.load()
    assert main(["--json", "--observations", "1", "--reference", "1", "--cold", "1"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert (result["preset"], result["transforms"], result["image_size"]) == ("standard", 80, [128, 128])
    for row in result["reach"].values():  # the run checked every timed result against the reference
        assert row["ratio"] == pytest.approx(row["reference_ms"] / row["warm_ms"])
        assert min(row["cold_ms"], row["warm_ms"], row["reference_ms"]) > 0
