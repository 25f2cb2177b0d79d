"""Robot descriptions made ready for PyBullet, prepared once into a cache directory.

The iCub URDFs of ``icub-models`` are written for Gazebo: their meshes are ``package://`` URIs,
175 of their 214 links (sensor and skin frames) have no inertial block, for which PyBullet
assumes 1 kg each, and some joint axes are not unit vectors. :func:`prepared_icub_urdf`
writes a copy with absolute mesh paths, a negligible inertial on every massless link, unit
axes and no Gazebo plugins; the copy is keyed by the source's hash and
:data:`PREPARATION_VERSION`, so it is made once and reused.

Loading is what a run waits for, so the cache also holds what PyBullet would otherwise compute
at every load: each collision mesh (up to 60,000 vertices of STL) is replaced by its convex
hull, computed once (PyBullet collides with the convex hull of a mesh anyway, so the shapes
are the same), visual meshes with more than 1,500 triangles are simplified to about that
many (quadric edge collapse), and the kinematic twin, which is never drawn, gets a copy without
visuals.

The full-body models have no finger joints (each hand is one rigid mesh). The iCub hand of
``icub-models`` that has them, ``left_hand_mk3`` (11 joints: thumb opposition and rotation,
index adduction, flexion of each finger's two phalanges), is a left hand; :func:`mirror_hand`
mirrors it into a right hand (its meshes mirrored into the cache too) and :func:`graft_hand`
puts it in place of the right hand's rigid mesh, palm on palm.
"""

from __future__ import annotations

import hashlib
import math
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from groundwork import files
from groundwork.cache import CACHE_VARIABLE as CACHE_VARIABLE  # the variable sim names
from groundwork.cache import cache_dir
from sim import exact
from sim.errors import MissingPackageError, SimError

PREPARATION_VERSION = 6
"""Bump when the preparation changes: cached files of other versions are then ignored."""

ICUB_MODEL = "iCubGazeboV2_7"
"""The full-body iCub of ``icub-models`` used by default (32 joints, no finger joints)."""

HAND_MODEL = "left_hand_mk3"
"""The iCub hand of ``icub-models`` with finger joints, grafted (mirrored) onto the right arm."""

HAND_PARENT = "r_hand"
"""The link of the full-body model the grafted hand is fixed to (its rigid mesh is dropped)."""

PALM_TO_DH = ((0.02, 0.0, 0.007), (math.pi, 0.0, 0.0))
"""The grafted palm's frame in iCub's palm frame ``r_hand_dh_frame`` (xyz, rpy): its fingers
along the palm frame's x, its palm facing the palm frame's z, the wrist end of its palm where
the rigid hand's was and its palm surface 1 cm out, as the rigid hand's."""

DH_IN_PARENT = (
    (-0.05765429784284365, -0.0055568, 0.013693832308330513),
    (-1.5707963267948963, -0.2617993198271562, 3.141592653589793),
)
"""iCub's palm frame ``r_hand_dh_frame`` in the ``r_hand`` link frame (xyz, rpy), from the URDF."""

SEATED = {
    "r_hip_pitch": 1.45, "r_hip_roll": 0.0, "r_hip_yaw": 0.0,
    "r_knee": -1.45, "r_ankle_pitch": 0.0, "r_ankle_roll": 0.0,
    "l_hip_pitch": 1.45, "l_hip_roll": 0.0, "l_hip_yaw": 0.0,
    "l_knee": -1.45, "l_ankle_pitch": 0.0, "l_ankle_roll": 0.0,
}  # fmt: skip
"""rad: the legs' joints, frozen (made fixed) at this seated posture by :func:`freeze_joints`:
iCub sits on a stool, its legs never move and touch nothing. As 12 motorised joints they were
a quarter of the physics step (every joint's motor is a row of the constraint solver, each row
costing in proportion to the body's degrees of freedom)."""

HAND_COLOURS = {"palm": "0.9 0.9 0.9 1", "finger": "0.35 0.35 0.38 1"}

VISUAL_TRIANGLES = 1500
"""Most triangles a visual mesh keeps in the cache (iCub's have up to 20,000): loading them is
most of a run's setup, and frames show the robot a few hundred pixels across."""

NEGLIGIBLE_MASS = "1e-4"
NEGLIGIBLE_INERTIA = "1e-9"


def icub_source(model: str = ICUB_MODEL) -> tuple[Path, Path]:
    """The source URDF of ``model`` and the directory that ``package://iCub/`` stands for."""
    try:
        import icub_models
    except ImportError:
        raise MissingPackageError("icub-models", "the iCub embodiment", "robot") from None
    if model not in icub_models.get_robot_names():
        raise SimError(f"icub-models has no robot {model!r}")
    urdf = Path(icub_models.get_model_file(model))
    return urdf, Path(icub_models.get_models_path()).parent


def prepared_icub_urdf(model: str = ICUB_MODEL, visuals: bool = True) -> Path:
    """The path of ``model``'s URDF prepared for PyBullet, with the fingered right hand of
    :func:`graft_hand`, preparing it (and the mirrored hand meshes) on first use.

    Collision meshes are their convex hulls and large visual meshes simplified copies (both
    cached beside the URDF); ``visuals=False`` gives the copy without visual meshes (for a
    kinematic twin, which is never drawn). The file name holds a hash of the sources, of where
    their meshes are and of the preparation version, so an upgraded ``icub-models`` or
    preparation gets a new file; the meshes are written before the URDF, each whole, so
    concurrent runs never see a partial file.
    """
    source, package_root = icub_source(model)
    hand_source, _ = icub_source(HAND_MODEL)
    text = source.read_bytes()
    hand_text = hand_source.read_bytes()
    key = hashlib.sha256(
        text + hand_text + str(package_root).encode() + f"v{PREPARATION_VERSION}".encode()
    ).hexdigest()[:16]
    folder = cache_dir() / "icub"
    target = folder / f"{model}-{key}{'' if visuals else '-collision'}.urdf"
    if target.is_file():
        return target
    hand, mirrored = mirror_hand(
        ET.fromstring(hand_text.decode()), package_root, folder / f"hand-{key}"
    )
    for path, data in mirrored.items():
        if not path.is_file():
            files.write_bytes(path, data)
    root = graft_hand(ET.fromstring(prepare_urdf(text.decode(), package_root)), hand)
    freeze_joints(root, SEATED)
    hull_collisions(root, folder / f"hulls-{key}")
    if visuals:
        simplified_visuals(root, folder / f"visuals-{key}")
    else:
        for link in root.findall("link"):
            for visual in link.findall("visual"):
                link.remove(visual)
    files.write_text(target, ET.tostring(root, encoding="unicode"))
    return target


def freeze_joints(root: ET.Element, posture: dict[str, float]) -> None:
    """Make each joint named in ``posture`` a fixed joint at that angle (rad) in the URDF tree
    ``root``, its child link's collision shapes dropped (a frozen part touches nothing; merged
    into its parent by PyBullet, it would otherwise collide as part of it).

    >>> urdf = '''<robot name="r"><link name="a"/><link name="b"><collision/></link>
    ... <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
    ... <origin xyz="0 0 1" rpy="0 0 0"/><axis xyz="0 0 1"/></joint></robot>'''
    >>> root = ET.fromstring(urdf)
    >>> freeze_joints(root, {"j": math.pi / 2})
    >>> joint = root.find("joint")
    >>> joint.get("type"), joint.find("axis"), root.find("link[@name='b']/collision")
    ('fixed', None, None)
    >>> [round(float(v), 6) for v in joint.find("origin").get("rpy").split()]
    [0.0, -0.0, 1.570796]
    """
    links = {link.get("name"): link for link in root.findall("link")}
    for joint in root.findall("joint"):
        name = joint.get("name", "")
        if name not in posture:
            continue
        origin = joint.find("origin")
        if origin is None:
            origin = ET.SubElement(joint, "origin")
        rpy = tuple(float(v) for v in origin.get("rpy", "0 0 0").split())
        axis_element = joint.find("axis")
        axis = [
            float(v)
            for v in (
                axis_element.get("xyz", "1 0 0") if axis_element is not None else "1 0 0"
            ).split()
        ]
        rotation = exact.matmul(_rotation(rpy), _axis_rotation(np.array(axis), posture[name]))  # type: ignore[arg-type]
        origin.set("rpy", " ".join(repr(float(v)) for v in _rpy(rotation)))
        joint.set("type", "fixed")
        for tag in ("axis", "limit", "dynamics"):
            for element in joint.findall(tag):
                joint.remove(element)
        child = links[joint.find("child").get("link")]  # type: ignore[union-attr]
        for collision in child.findall("collision"):
            child.remove(collision)


def _axis_rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    """The rotation by ``angle`` (rad) about unit ``axis`` (Rodrigues' formula)."""
    x, y, z = axis / exact.norm(axis)
    cross = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
    return (
        np.eye(3) + math.sin(angle) * cross + (1.0 - math.cos(angle)) * exact.matmul(cross, cross)
    )


def hull_collisions(root: ET.Element, folder: Path) -> None:
    """Point every STL collision mesh of the URDF tree ``root`` at its convex hull, an OBJ file
    in ``folder`` (computed once, kept for the next load)."""
    for mesh in [mesh for collision in root.iter("collision") for mesh in collision.iter("mesh")]:
        filename = mesh.get("filename", "")
        if not filename.lower().endswith(".stl"):
            continue
        hull = folder / f"{Path(filename).stem}.obj"
        if not hull.is_file():
            files.write_text(hull, convex_hull_obj(read_stl(Path(filename))))
        mesh.set("filename", str(hull))


def simplified_visuals(root: ET.Element, folder: Path) -> None:
    """Point every STL visual mesh of the URDF tree ``root`` that has more than
    :data:`VISUAL_TRIANGLES` triangles at a simplified copy in ``folder`` (made once)."""
    for mesh in [mesh for visual in root.iter("visual") for mesh in visual.iter("mesh")]:
        filename = mesh.get("filename", "")
        if not filename.lower().endswith(".stl"):
            continue
        simple = folder / Path(filename).name
        if not simple.is_file():
            points = read_stl(Path(filename))
            if len(points) // 3 <= VISUAL_TRIANGLES:
                continue
            files.write_bytes(simple, simplified_stl(points, VISUAL_TRIANGLES))
        mesh.set("filename", str(simple))


_STL_RECORD = np.dtype([("normal", "<f4", 3), ("vertices", "<f4", (3, 3)), ("extra", "<u2")])


def read_stl(path: Path) -> np.ndarray:
    """The vertices (3n, 3) of the n triangles of a binary STL file."""
    data = path.read_bytes()
    count = int(np.frombuffer(data, dtype="<u4", count=1, offset=80)[0])
    triangles = np.frombuffer(data, dtype=_STL_RECORD, count=count, offset=84)
    return triangles["vertices"].reshape(-1, 3).astype(float)


def simplified_stl(points: np.ndarray, triangles: int) -> bytes:
    """A binary STL of the triangles ``points`` (three rows each) reduced to about
    ``triangles`` by quadric edge collapse (``fast-simplification``), its outline kept.

    >>> grid = np.stack(np.meshgrid(np.linspace(0, 1, 31), np.linspace(0, 1, 31), [0.0]), -1)
    >>> grid = grid.reshape(31, 31, 3)
    >>> quads = [(grid[i, j], grid[i + 1, j], grid[i, j + 1], grid[i + 1, j + 1])
    ...          for i in range(30) for j in range(30)]
    >>> points = np.array([v for a, b, c, d in quads for v in (a, b, c, b, d, c)])
    >>> data = simplified_stl(points, 200)
    >>> import tempfile
    >>> path = Path(tempfile.mkdtemp()) / "grid.stl"
    >>> _ = path.write_bytes(data)
    >>> simple = read_stl(path)
    >>> len(points) // 3, len(simple) // 3 <= 220
    (1800, True)
    >>> simple.min(axis=0).tolist(), simple.max(axis=0).tolist()
    ([0.0, 0.0, 0.0], [1.0, 1.0, 0.0])
    """
    import fast_simplification

    vertices, index = np.unique(points, axis=0, return_inverse=True)
    faces = index.reshape(-1, 3).astype(np.int32)
    vertices, faces = fast_simplification.simplify(
        vertices.astype(np.float32), faces, target_reduction=1.0 - triangles / len(faces)
    )
    corners = vertices[faces]
    normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    lengths = np.linalg.norm(normals, axis=1, keepdims=True)
    record = np.zeros(len(faces), dtype=_STL_RECORD)
    record["vertices"] = corners
    record["normal"] = normals / np.where(lengths > 0, lengths, 1.0)  # the renderer shades by it
    return bytes(80) + np.uint32(len(faces)).tobytes() + record.tobytes()


def convex_hull_obj(points: np.ndarray) -> str:
    """The convex hull of ``points`` as the text of a Wavefront OBJ file.

    >>> cube = np.array([(x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
    >>> obj = convex_hull_obj(np.vstack([cube, [(0.5, 0.5, 0.5)]]))
    >>> obj.count("v "), obj.count("f ")
    (8, 12)
    """
    from scipy.spatial import ConvexHull

    hull = ConvexHull(points)
    used = np.unique(hull.simplices)
    number = np.zeros(len(points), dtype=int)
    number[used] = np.arange(1, len(used) + 1)
    lines = [f"v {x:.9g} {y:.9g} {z:.9g}" for x, y, z in points[used]]
    lines += [f"f {a} {b} {c}" for a, b, c in number[hull.simplices]]
    return "\n".join(lines) + "\n"


def prepare_urdf(text: str, package_root: Path) -> str:
    """``text`` (a URDF) with absolute mesh paths, inertials, unit axes and no Gazebo tags.

    >>> urdf = '''<robot name="r"><link name="frame"/>
    ... <link name="arm"><visual><geometry><mesh filename="package://iCub/m.stl"/></geometry>
    ... </visual><inertial><mass value="1"/></inertial></link>
    ... <joint name="j" type="revolute"><parent link="frame"/><child link="arm"/>
    ... <axis xyz="0 0 2"/></joint><gazebo/></robot>'''
    >>> out = prepare_urdf(urdf, Path("/share/iCub"))
    >>> '/share/iCub/m.stl' in out, '<axis xyz="0 0 1"' in out, 'gazebo' in out
    (True, True, False)
    >>> out.count("<inertial>")
    2
    """
    root = ET.fromstring(text)
    for gazebo in root.findall("gazebo"):
        root.remove(gazebo)
    for mesh in root.iter("mesh"):
        filename = mesh.get("filename", "")
        if filename.startswith("package://iCub/"):
            mesh.set("filename", str(package_root / filename.removeprefix("package://iCub/")))
    for link in root.findall("link"):
        if link.find("inertial") is None:
            inertial = ET.SubElement(link, "inertial")
            ET.SubElement(inertial, "mass", value=NEGLIGIBLE_MASS)
            ET.SubElement(
                inertial,
                "inertia",
                ixx=NEGLIGIBLE_INERTIA,
                iyy=NEGLIGIBLE_INERTIA,
                izz=NEGLIGIBLE_INERTIA,
                ixy="0",
                ixz="0",
                iyz="0",
            )
    for axis in root.iter("axis"):
        _set_axis(axis, [float(value) for value in axis.get("xyz", "1 0 0").split()])
    return ET.tostring(root, encoding="unicode")


def _set_axis(axis: ET.Element, components: list[float]) -> None:
    """Set ``axis``'s xyz to ``components`` made a unit vector."""
    norm = math.sqrt(sum(value * value for value in components))
    if norm > 0:  # fixed joints may carry a zero axis, which means nothing
        axis.set("xyz", " ".join(f"{value / norm:.17g}" for value in components))


# The fingered hand: mirrored from left to right, then grafted.


def mirrored_stl(data: bytes) -> bytes:
    """A binary STL mesh mirrored in its y = 0 plane (triangles turned to keep them outward).

    >>> import struct
    >>> one = bytes(80) + struct.pack("<I", 1) + struct.pack("<12fH", 0, 0, 1, 0, 1, 0,
    ...                                                      1, 2, 0, 0, 3, 0, 0)
    >>> struct.unpack("<12f", mirrored_stl(one)[84:132])[3:]
    (0.0, -3.0, 0.0, 1.0, -2.0, 0.0, 0.0, -1.0, 0.0)
    """
    count = int(np.frombuffer(data, "<u4", 1, 80)[0])
    triangles = np.frombuffer(data, _STL_RECORD, count, 84).copy()
    triangles["normal"][:, 1] *= -1
    triangles["vertices"][:, :, 1] *= -1
    triangles["vertices"] = triangles["vertices"][:, ::-1]  # a mirror turns the winding over
    return data[:84] + triangles.tobytes()


def _mirror_origin(element: ET.Element | None) -> None:
    """An ``<origin>`` mirrored in y: the position's y and the roll and yaw change sign."""
    if element is None:
        return
    x, y, z = (float(v) for v in element.get("xyz", "0 0 0").split())
    roll, pitch, yaw = (float(v) for v in element.get("rpy", "0 0 0").split())
    element.set("xyz", f"{x!r} {-y!r} {z!r}")
    element.set("rpy", f"{-roll!r} {pitch!r} {-yaw!r}")


def mirror_hand(
    hand: ET.Element, package_root: Path, mesh_dir: Path
) -> tuple[ET.Element, dict[Path, bytes]]:
    """The left hand ``hand`` (a URDF root) mirrored into a right hand, and the mirrored meshes
    to write (path -> bytes).

    Every frame is reflected in its y = 0 plane: origins as in :func:`_mirror_origin`, a joint
    axis ``a`` becomes ``(-ax, ay, -az)`` (a rotation axis is a pseudo-vector), so each joint's
    positive direction is the mirror image of the left hand's and its limits stay. Names
    ``l_hand_*`` become ``r_hand_*``.
    """
    meshes: dict[Path, bytes] = {}
    for gazebo in hand.findall("gazebo"):
        hand.remove(gazebo)
    for element in hand.iter():
        for attribute in ("name", "link"):
            value = element.get(attribute, "")
            if value.startswith("l_hand_"):
                element.set(attribute, "r_" + value.removeprefix("l_"))
    for link in hand.findall("link"):
        for part in (*link.findall("visual"), *link.findall("collision"), link.find("inertial")):
            if part is not None:
                _mirror_origin(part.find("origin"))
        inertia = link.find("inertial/inertia")
        if inertia is not None:
            for product in ("ixy", "iyz"):
                inertia.set(product, repr(-float(inertia.get(product, "0"))))
        for mesh in link.iter("mesh"):
            source = package_root / mesh.get("filename", "").removeprefix("package://iCub/")
            target = mesh_dir / f"mirrored_{source.name}"
            if target not in meshes:
                meshes[target] = mirrored_stl(source.read_bytes())
            mesh.set("filename", str(target))
        colour = HAND_COLOURS["palm" if link.get("name", "").endswith("palm_link") else "finger"]
        for material in link.iter("material"):
            material.set("name", f"{link.get('name')}_colour")
            for child in list(material):
                material.remove(child)
            ET.SubElement(material, "color", rgba=colour)
    for joint in hand.findall("joint"):
        _mirror_origin(joint.find("origin"))
        axis = joint.find("axis")
        if axis is not None:
            ax, ay, az = (float(v) for v in axis.get("xyz", "1 0 0").split())
            _set_axis(axis, [-ax, ay, -az])
    return hand, meshes


def graft_hand(body: ET.Element, hand: ET.Element) -> ET.Element:
    """``body`` (a prepared full-body URDF) with ``hand``'s links and joints fixed to
    :data:`HAND_PARENT` at :data:`PALM_TO_DH` from iCub's palm frame, the parent's rigid
    mesh (palm and fingers in one piece) dropped; its inertial stays (the wrist's)."""
    parent = next(link for link in body.findall("link") if link.get("name") == HAND_PARENT)
    for part in (*parent.findall("visual"), *parent.findall("collision")):
        parent.remove(part)
    palm = hand.find("link")
    assert palm is not None
    position, rotation = _compose(DH_IN_PARENT, PALM_TO_DH)
    joint = ET.SubElement(body, "joint", name=f"{HAND_PARENT}_palm_fixed_joint", type="fixed")
    ET.SubElement(
        joint,
        "origin",
        xyz=" ".join(repr(float(v)) for v in position),
        rpy=" ".join(repr(float(v)) for v in _rpy(rotation)),
    )
    ET.SubElement(joint, "parent", link=HAND_PARENT)
    ET.SubElement(joint, "child", link=palm.get("name", ""))
    for element in hand:
        body.append(element)
    return body


def _rotation(rpy: tuple[float, float, float]) -> np.ndarray:
    """URDF's roll-pitch-yaw (fixed axes x, y, z) as a rotation matrix."""
    (cr, cp, cy), (sr, sp, sy) = (math.cos(a) for a in rpy), (math.sin(a) for a in rpy)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def _rpy(rotation: np.ndarray) -> tuple[float, float, float]:
    """The roll-pitch-yaw of a rotation matrix (the inverse of :func:`_rotation`).

    >>> [round(v, 6) for v in _rpy(_rotation((0.3, -0.2, 1.1)))]
    [0.3, -0.2, 1.1]
    """
    pitch = math.asin(-max(-1.0, min(1.0, rotation[2, 0])))
    roll = math.atan2(rotation[2, 1], rotation[2, 2])
    yaw = math.atan2(rotation[1, 0], rotation[0, 0])
    return roll, pitch, yaw


Frame = tuple[tuple[float, float, float], tuple[float, float, float]]


def _compose(first: Frame, second: Frame) -> tuple[np.ndarray, np.ndarray]:
    """Frame ``second`` (given in frame ``first``) in the frame ``first`` is given in."""
    rotation = _rotation(first[1])
    return np.array(first[0]) + exact.matmul(rotation, second[0]), exact.matmul(
        rotation, _rotation(second[1])
    )
