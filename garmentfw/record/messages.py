"""Core records <-> Foxglove protobuf and JSON messages (the wire format of episode files).

Encoders turn arrays into message bytes; decoders give the arrays back bit for bit (float32 depth,
value maps and particles are stored raw, never rescaled).
"""

from __future__ import annotations

import base64
import json
import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from foxglove_schemas_protobuf.CameraCalibration_pb2 import CameraCalibration
from foxglove_schemas_protobuf.Color_pb2 import Color
from foxglove_schemas_protobuf.FrameTransforms_pb2 import FrameTransforms
from foxglove_schemas_protobuf.ImageAnnotations_pb2 import ImageAnnotations
from foxglove_schemas_protobuf.JointStates_pb2 import JointStates
from foxglove_schemas_protobuf.Log_pb2 import Log
from foxglove_schemas_protobuf.PackedElementField_pb2 import PackedElementField
from foxglove_schemas_protobuf.PointCloud_pb2 import PointCloud
from foxglove_schemas_protobuf.PointsAnnotation_pb2 import PointsAnnotation
from foxglove_schemas_protobuf.RawImage_pb2 import RawImage
from foxglove_schemas_protobuf.SceneUpdate_pb2 import SceneUpdate
from google.protobuf.timestamp_pb2 import Timestamp

from garmentfw.keys import SCHEMA
from garmentfw.types import ArmBase, CameraModel

__all__ = [
    "PROTOBUF_CLASSES",
    "WORLD_FRAME",
    "camera_frame_id",
    "decode_image",
    "decode_log",
    "decode_points",
    "dumps",
    "encode_calibration",
    "encode_pickers",
    "encode_image",
    "encode_action_3d",
    "encode_joint_states",
    "encode_keypoints_2d",
    "encode_keypoints_3d",
    "encode_log",
    "encode_points",
    "encode_transforms",
    "json_schema",
]

WORLD_FRAME = "world"
"""Foxglove frame id of the world (z up, table centre at the origin)."""

PROTOBUF_CLASSES: Mapping[str, Any] = {
    SCHEMA.RAW_IMAGE: RawImage,
    SCHEMA.CAMERA_CALIBRATION: CameraCalibration,
    SCHEMA.POINT_CLOUD: PointCloud,
    SCHEMA.FRAME_TRANSFORMS: FrameTransforms,
    SCHEMA.JOINT_STATES: JointStates,
    SCHEMA.IMAGE_ANNOTATIONS: ImageAnnotations,
    SCHEMA.SCENE_UPDATE: SceneUpdate,
    SCHEMA.LOG: Log,
}
"""Foxglove schema name -> generated protobuf class."""

_ENCODING_OF = {(np.dtype(np.uint8), 3): "rgb8", (np.dtype(np.uint8), 1): "mono8",
                (np.dtype(np.float32), 1): "32FC1"}
_DTYPE_OF = {"rgb8": (np.uint8, 3), "mono8": (np.uint8, 1), "32FC1": (np.float32, 1)}
_FLOAT32 = PackedElementField.NumericType.FLOAT32


def camera_frame_id(name: str = "top") -> str:
    """Foxglove frame id of a camera."""
    return f"camera_{name}"


def _stamp(time_ns: int) -> Timestamp:
    return Timestamp(seconds=time_ns // 1_000_000_000, nanos=time_ns % 1_000_000_000)


def _default(value: Any) -> Any:
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, Mapping):
        return dict(value)
    if isinstance(value, tuple | set):
        return list(value)
    raise TypeError(f"{type(value).__name__} is not JSON serialisable")


def _finite(value: Any) -> Any:
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_finite(v) for v in value]
    return value


def dumps(value: Any) -> bytes:
    """JSON bytes of plain containers; NumPy arrays become lists; NaN/inf become null."""
    try:
        return json.dumps(value, separators=(",", ":"), default=_default, allow_nan=False).encode()
    except ValueError:  # a NaN or infinity somewhere: take the slow, sanitising path
        plain = json.loads(json.dumps(value, default=_default))
        return json.dumps(_finite(plain), separators=(",", ":"), allow_nan=False).encode()


def encode_array(array: np.ndarray) -> dict[str, Any]:
    """A JSON-ready, bit-exact form of an array: dtype, shape and base64 of its bytes."""
    a = np.ascontiguousarray(array)
    return {"dtype": a.dtype.str, "shape": list(a.shape),
            "data": base64.b64encode(a.tobytes()).decode("ascii")}


def decode_array(value: Mapping[str, Any]) -> np.ndarray:
    """The array of :func:`encode_array`'s form."""
    data = base64.b64decode(value["data"])
    return np.frombuffer(data, dtype=np.dtype(value["dtype"])).reshape(value["shape"]).copy()


def json_schema(title: str) -> bytes:
    """A permissive JSON schema (Foxglove shows the fields it finds)."""
    return json.dumps({"title": title, "type": "object"}).encode()


def encode_image(image: np.ndarray, time_ns: int, *, frame_id: str) -> bytes:
    """RawImage bytes of an (H, W, 3) uint8, (H, W) uint8 or (H, W) float32 image."""
    array = np.ascontiguousarray(image)
    channels = 1 if array.ndim == 2 else array.shape[2]
    encoding = _ENCODING_OF.get((array.dtype, channels))
    if encoding is None:
        raise ValueError(f"no RawImage encoding for dtype {array.dtype} with {channels} channels")
    height, width = array.shape[:2]
    message = RawImage(
        timestamp=_stamp(time_ns), frame_id=frame_id, width=width, height=height,
        encoding=encoding, step=width * channels * array.dtype.itemsize, data=array.tobytes(),
    )
    return message.SerializeToString()


def decode_image(data: bytes) -> np.ndarray:
    """The array of RawImage bytes: (H, W, 3) uint8, (H, W) uint8 or (H, W) float32."""
    message = RawImage.FromString(data)
    if message.encoding not in _DTYPE_OF:
        raise ValueError(f"unsupported RawImage encoding {message.encoding!r}")
    dtype, channels = _DTYPE_OF[message.encoding]
    array = np.frombuffer(message.data, dtype=dtype).reshape(message.height, message.width, channels)
    return array.copy() if channels == 3 else array[:, :, 0].copy()


def encode_calibration(camera: CameraModel, time_ns: int, *, frame_id: str) -> bytes:
    """CameraCalibration bytes (plumb bob, no distortion) of a pinhole camera."""
    k = np.asarray(camera.intrinsics, dtype=np.float64)
    projection = np.zeros((3, 4))
    projection[:, :3] = k
    message = CameraCalibration(
        timestamp=_stamp(time_ns), frame_id=frame_id, width=camera.width, height=camera.height,
        distortion_model="plumb_bob", D=[0.0] * 5, K=k.ravel().tolist(),
        R=np.eye(3).ravel().tolist(), P=projection.ravel().tolist(),
    )
    return message.SerializeToString()


def encode_points(points: np.ndarray, time_ns: int, *, velocities: np.ndarray | None = None) -> bytes:
    """PointCloud bytes of (N, 3) world points (float32 x, y, z [, vx, vy, vz])."""
    columns = [np.asarray(points, np.float32).reshape(-1, 3)]
    names = ["x", "y", "z"]
    if velocities is not None:
        columns.append(np.asarray(velocities, np.float32).reshape(-1, 3))
        names += ["vx", "vy", "vz"]
    packed = np.ascontiguousarray(np.concatenate(columns, axis=1))
    message = PointCloud(
        timestamp=_stamp(time_ns), frame_id=WORLD_FRAME, point_stride=4 * len(names),
        fields=[PackedElementField(name=n, offset=4 * i, type=_FLOAT32) for i, n in enumerate(names)],
        data=packed.tobytes(),
    )
    message.pose.orientation.w = 1.0
    return message.SerializeToString()


def decode_points(data: bytes) -> tuple[np.ndarray, np.ndarray | None]:
    """(N, 3) float32 points and (N, 3) velocities (or None) of PointCloud bytes."""
    message = PointCloud.FromString(data)
    width = message.point_stride // 4
    packed = np.frombuffer(message.data, dtype=np.float32).reshape(-1, width)
    names = [f.name for f in message.fields]
    points = packed[:, [names.index(n) for n in ("x", "y", "z")]].copy()
    velocities = None
    if "vx" in names:
        velocities = packed[:, [names.index(n) for n in ("vx", "vy", "vz")]].copy()
    return points, velocities


def encode_mesh(positions: np.ndarray, triangles: np.ndarray, time_ns: int) -> bytes:
    """SceneUpdate bytes: the cloth as one triangle-list entity (id ``cloth``), world frame."""
    message = SceneUpdate()
    entity = message.entities.add()
    entity.timestamp.CopyFrom(_stamp(time_ns))
    entity.frame_id, entity.id = WORLD_FRAME, "cloth"
    primitive = entity.triangles.add()
    primitive.pose.orientation.w = 1.0
    primitive.color.r, primitive.color.g, primitive.color.b, primitive.color.a = 0.85, 0.3, 0.25, 1.0
    corners = np.asarray(positions, np.float64)[np.asarray(triangles, np.int64).reshape(-1)]
    primitive.MergeFromString(_points_field(corners))
    return message.SerializeToString()


_POINT = np.dtype([("key", "u1"), ("size", "u1"), ("kx", "u1"), ("x", "<f8"), ("ky", "u1"),
                   ("y", "<f8"), ("kz", "u1"), ("z", "<f8")])
"""One ``points`` entry of a TriangleListPrimitive on the wire: the field key, the length and
the Point3 message (keys of x, y, z, each a little-endian double): 29 bytes."""


def _points_field(corners: np.ndarray) -> bytes:
    """The wire bytes of a TriangleListPrimitive's repeated ``points`` field, (K, 3) metres.

    Made in one NumPy pass instead of one protobuf message per point; parsed back with
    ``MergeFromString``, it gives the same points as adding them one by one.
    """
    from foxglove_schemas_protobuf.Point3_pb2 import Point3
    from foxglove_schemas_protobuf.TriangleListPrimitive_pb2 import TriangleListPrimitive

    fields = Point3.DESCRIPTOR.fields_by_name
    number = TriangleListPrimitive.DESCRIPTOR.fields_by_name["points"].number
    wire = np.empty(len(corners), _POINT)
    wire["key"], wire["size"] = (number << 3) | 2, _POINT.itemsize - 2  # length-delimited
    for axis, name in enumerate("xyz"):
        wire[f"k{name}"] = (fields[name].number << 3) | 1  # 64-bit
        wire[name] = corners[:, axis]
    return wire.tobytes()


def encode_transforms(
    time_ns: int, *, camera: CameraModel | None, grippers: Mapping[str, np.ndarray],
    static: bool = True, links: Mapping[str, np.ndarray] | None = None,
    arms: Sequence[ArmBase] = (),
) -> bytes:
    """FrameTransforms bytes: world -> pickers and robot links (4x4 world poses).

    With ``static`` also the table and the arm bases (``<arm>_base``, from the observation's
    :attr:`~garmentfw.types.Observation.arms`); the camera when given.
    """
    message = FrameTransforms()

    def add(child: str, translation: Any, rotation: np.ndarray | None = None) -> None:
        transform = message.transforms.add()
        transform.timestamp.CopyFrom(_stamp(time_ns))
        transform.parent_frame_id = WORLD_FRAME
        transform.child_frame_id = child
        x, y, z = (float(v) for v in translation)
        transform.translation.x, transform.translation.y, transform.translation.z = x, y, z
        qx, qy, qz, qw = _quaternion(np.eye(3) if rotation is None else rotation)
        q = transform.rotation
        q.x, q.y, q.z, q.w = qx, qy, qz, qw

    if static:
        add("table", (0.0, 0.0, 0.0))
        for base in arms:
            mount = base.world_from_base()
            add(f"{base.name}_base", mount[:3, 3], mount[:3, :3])
    if camera is not None:
        pose = np.asarray(camera.world_from_camera, dtype=np.float64)
        add(camera_frame_id(), pose[:3, 3], pose[:3, :3])
    for arm, position in sorted(grippers.items()):
        add(f"{arm}_picker", np.asarray(position, np.float64).ravel()[:3])
    for name, pose in sorted((links or {}).items()):
        matrix = np.asarray(pose, np.float64)
        add(name, matrix[:3, 3], matrix[:3, :3])
    return message.SerializeToString()


def _quaternion(r: np.ndarray) -> tuple[float, float, float, float]:
    """(x, y, z, w) of a rotation matrix (Shepperd's method, robust near 180 degrees)."""
    m = np.asarray(r, dtype=np.float64)
    trace = m[0, 0] + m[1, 1] + m[2, 2]
    if trace > 0:
        s = 2.0 * math.sqrt(trace + 1.0)
        q = (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s, 0.25 * s
    else:
        i = int(np.argmax(np.diag(m)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * math.sqrt(max(1.0 + m[i, i] - m[j, j] - m[k, k], 1e-12))
        v = [0.0, 0.0, 0.0]
        v[i] = 0.25 * s
        v[j] = (m[j, i] + m[i, j]) / s
        v[k] = (m[k, i] + m[i, k]) / s
        q = v[0], v[1], v[2], (m[k, j] - m[j, k]) / s
    norm = math.sqrt(sum(c * c for c in q))
    return tuple(float(c / norm) for c in q)  # type: ignore[return-value]


def encode_joint_states(joints: Mapping[str, np.ndarray], time_ns: int) -> bytes:
    """JointStates bytes; joints are named ``<arm>_joint_<i>``, radians."""
    message = JointStates(timestamp=_stamp(time_ns))
    for arm, angles in sorted(joints.items()):
        for i, angle in enumerate(np.asarray(angles, np.float64).ravel()):
            joint = message.joints.add()
            joint.name, joint.position = f"{arm}_joint_{i}", float(angle)
    return message.SerializeToString()


_KEYPOINT_RGBA = {"privileged": (0.1, 0.9, 0.2, 1.0), "detected": (1.0, 0.55, 0.0, 1.0)}
"""Keypoint colour by source: green for the simulator's, orange for a detector's."""


def encode_keypoints_2d(pixels: Mapping[str, np.ndarray], time_ns: int, *,
                        source: str = "privileged") -> bytes:
    """ImageAnnotations bytes: a point and a label ``name (source)`` per keypoint.

    Pixel centres, row/col -> x/y; ``source`` is ``privileged`` (green) or a detector's
    (orange).
    """
    message = ImageAnnotations()
    r, g, b, a = _KEYPOINT_RGBA.get(source, _KEYPOINT_RGBA["detected"])
    points = PointsAnnotation(timestamp=_stamp(time_ns), type=PointsAnnotation.Type.POINTS,
                              thickness=6.0, outline_color=Color(r=r, g=g, b=b, a=a))
    for name, pixel in sorted(pixels.items()):
        row, col = (float(v) for v in np.asarray(pixel).ravel()[:2])
        point = points.points.add()
        point.x, point.y = col + 0.5, row + 0.5  # Foxglove: (0, 0) is the corner of pixel (0, 0)
        text = message.texts.add()
        text.timestamp.CopyFrom(_stamp(time_ns))
        text.position.x, text.position.y = col + 4.5, row + 0.5
        text.text, text.font_size = f"{name} ({source})", 8.0
        text.text_color.r = text.text_color.g = text.text_color.b = text.text_color.a = 1.0
    message.points.append(points)
    return message.SerializeToString()


def _spheres(points: Mapping[str, np.ndarray], time_ns: int, *, prefix: str, size_m: float,
             rgba: tuple[float, float, float, float]) -> bytes:
    """SceneUpdate bytes: one sphere entity of diameter ``size_m`` per point, id ``prefix/name``."""
    message = SceneUpdate()
    r, g, b, a = rgba
    for name, position in sorted(points.items()):
        entity = message.entities.add()
        entity.timestamp.CopyFrom(_stamp(time_ns))
        entity.frame_id, entity.id = WORLD_FRAME, f"{prefix}/{name}"
        sphere = entity.spheres.add()
        x, y, z = (float(v) for v in np.asarray(position).ravel()[:3])
        sphere.pose.position.x, sphere.pose.position.y, sphere.pose.position.z = x, y, z
        sphere.pose.orientation.w = 1.0
        sphere.size.x = sphere.size.y = sphere.size.z = size_m
        sphere.color.r, sphere.color.g, sphere.color.b, sphere.color.a = r, g, b, a
    return message.SerializeToString()


def encode_keypoints_3d(points: Mapping[str, np.ndarray], time_ns: int, *,
                        source: str = "privileged") -> bytes:
    """SceneUpdate bytes: one 2 cm sphere entity per keypoint, id ``source/name``."""
    return _spheres(points, time_ns, prefix=source, size_m=0.02,
                    rgba=_KEYPOINT_RGBA.get(source, _KEYPOINT_RGBA["detected"]))


_PICKER_RGBA = (0.15, 0.35, 0.85, 1.0)


def encode_pickers(positions: Mapping[str, np.ndarray], time_ns: int) -> bytes:
    """SceneUpdate bytes: a 4 cm blue sphere per picker (arm name -> position, metres), id ``picker/<arm>``."""
    return _spheres(positions, time_ns, prefix="picker", size_m=0.04, rgba=_PICKER_RGBA)


_REACHABLE_RGBA = (0.1, 0.8, 0.2, 1.0)
_UNREACHABLE_RGBA = (0.95, 0.1, 0.1, 1.0)


def encode_action_3d(picks: np.ndarray, places: np.ndarray | None, time_ns: int, *,
                     reachable: bool) -> bytes:
    """SceneUpdate bytes: entity ``action``, a 3 cm sphere per pick and a 3 cm cube per place.

    Green when the arms could follow the action; red with the label ``unreachable`` when not.
    """
    message = SceneUpdate()
    entity = message.entities.add()
    entity.timestamp.CopyFrom(_stamp(time_ns))
    entity.frame_id, entity.id = WORLD_FRAME, "action"
    r, g, b, a = _REACHABLE_RGBA if reachable else _UNREACHABLE_RGBA
    for points, shapes in ((picks, entity.spheres), (places, entity.cubes)):
        if points is None:
            continue
        for x, y, z in np.asarray(points, np.float64).reshape(-1, 3).tolist():
            shape = shapes.add()
            shape.pose.position.x, shape.pose.position.y, shape.pose.position.z = x, y, z
            shape.pose.orientation.w = 1.0
            shape.size.x = shape.size.y = shape.size.z = 0.03
            shape.color.r, shape.color.g, shape.color.b, shape.color.a = r, g, b, a
    if not reachable:
        text = entity.texts.add()
        x, y, z = np.asarray(picks, np.float64).reshape(-1, 3).mean(axis=0).tolist()
        text.pose.position.x, text.pose.position.y, text.pose.position.z = x, y, z + 0.05
        text.pose.orientation.w = 1.0
        text.billboard, text.scale_invariant, text.font_size = True, True, 14.0
        text.text = "unreachable"
        text.color.r, text.color.g, text.color.b, text.color.a = r, g, b, a
    return message.SerializeToString()


def encode_log(message: str, time_ns: int, *, warning: bool = False) -> bytes:
    """foxglove.Log bytes (level WARNING or INFO, name ``garmentfw``)."""
    level = Log.Level.WARNING if warning else Log.Level.INFO
    return Log(timestamp=_stamp(time_ns), level=level, message=message,
               name="garmentfw").SerializeToString()


def decode_log(data: bytes) -> tuple[bool, str]:
    """(is a warning, text) of foxglove.Log bytes."""
    log = Log.FromString(data)
    return log.level == Log.Level.WARNING, log.message
