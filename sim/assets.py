"""Robot descriptions made ready for PyBullet, prepared once into a cache directory.

The iCub URDFs of ``icub-models`` are written for Gazebo: their meshes are ``package://`` URIs,
175 of their 214 links (sensor and skin frames) have no inertial block, for which PyBullet
assumes 1 kg each, and some joint axes are not unit vectors. :func:`prepared_icub_urdf`
writes a copy with absolute mesh paths, a negligible inertial on every massless link, unit
axes and no Gazebo plugins; the copy is keyed by the source's hash and
:data:`PREPARATION_VERSION`, so it is made once and reused.
"""

from __future__ import annotations

import hashlib
import math
import os
import xml.etree.ElementTree as ET
from pathlib import Path

from sim.errors import MissingPackageError, SimError

PREPARATION_VERSION = 1
"""Bump when the preparation changes: cached files of other versions are then ignored."""

ICUB_MODEL = "iCubGazeboV2_7"
"""The full-body iCub of ``icub-models`` used by default (32 joints, no finger joints)."""

CACHE_VARIABLE = "GROUNDWORK_CACHE"
"""Environment variable naming the cache directory (else ``$XDG_CACHE_HOME/groundwork``)."""

NEGLIGIBLE_MASS = "1e-4"
NEGLIGIBLE_INERTIA = "1e-9"


def cache_dir() -> Path:
    """Where prepared files go: ``$GROUNDWORK_CACHE``, else ``$XDG_CACHE_HOME/groundwork``,
    else ``~/.cache/groundwork``."""
    if os.environ.get(CACHE_VARIABLE):
        return Path(os.environ[CACHE_VARIABLE])
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "groundwork"


def icub_source(model: str = ICUB_MODEL) -> tuple[Path, Path]:
    """The source URDF of ``model`` and the directory that ``package://iCub/`` stands for."""
    try:
        import icub_models
    except ImportError:
        raise MissingPackageError("icub-models", "the iCub embodiment") from None
    if model not in icub_models.get_robot_names():
        raise SimError(f"icub-models has no robot {model!r}")
    urdf = Path(icub_models.get_model_file(model))
    return urdf, Path(icub_models.get_models_path()).parent


def prepared_icub_urdf(model: str = ICUB_MODEL) -> Path:
    """The path of ``model``'s URDF prepared for PyBullet, preparing it on first use.

    The file name holds a hash of the source, of where its meshes are and of the preparation
    version, so an upgraded ``icub-models`` or preparation gets a new file; writing goes
    through a temporary file and a rename, so concurrent runs never see a partial file.
    """
    source, package_root = icub_source(model)
    text = source.read_bytes()
    key = hashlib.sha256(
        text + str(package_root).encode() + f"v{PREPARATION_VERSION}".encode()
    ).hexdigest()[:16]
    target = cache_dir() / "icub" / f"{model}-{key}.urdf"
    if target.is_file():
        return target
    prepared = prepare_urdf(text.decode(), package_root)
    target.parent.mkdir(parents=True, exist_ok=True)
    partial = target.with_suffix(f".{os.getpid()}.partial")
    partial.write_text(prepared, encoding="utf-8")
    partial.replace(target)
    return target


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
        components = [float(value) for value in axis.get("xyz", "1 0 0").split()]
        norm = math.sqrt(sum(value * value for value in components))
        if norm > 0:  # fixed joints may carry a zero axis, which means nothing
            axis.set("xyz", " ".join(f"{value / norm:.17g}" for value in components))
    return ET.tostring(root, encoding="unicode")
