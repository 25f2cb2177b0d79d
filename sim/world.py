"""The physical world: floor, table and object in one PyBullet client, and what can be asked of
the object (where it is, whether it rests on the table)."""

from __future__ import annotations

from typing import Any

import numpy as np

from sim.physics import TIMESTEP, connect, import_pybullet
from sim.scene import Scene

ON_TABLE_GAP = 0.005
"""m: an object whose lowest point is this close above the table top lies on it."""

TABLE_COLOUR = (0.62, 0.45, 0.28, 1.0)


class World:
    """A PyBullet client holding the floor, a table and the scene's object.

    ``object_start`` is the object's (x, y) on the table: drawn by the caller from a seeded
    generator, so the same seed builds the same world. A world can be used for many episodes:
    :meth:`remember` keeps its state (bodies, joints, contacts) once the robot is loaded, and
    :meth:`restart` returns to it with a new object, exactly as if everything was built anew.
    """

    def __init__(
        self, scene: Scene, object_start: tuple[float, float] | None, gui: bool = False
    ) -> None:
        self.scene = scene
        self.client: Any = connect(gui)
        self.steps = 0
        pybullet = import_pybullet()
        import pybullet_data

        self.client.setAdditionalSearchPath(pybullet_data.getDataPath())
        if gui:
            self.client.configureDebugVisualizer(pybullet.COV_ENABLE_GUI, 0)
        self.floor = self.client.loadURDF("plane.urdf")
        self.table = build_table(self.client, scene)
        self.object: int | None = None
        self._remembered: int | None = None
        if scene.object is not None and object_start is not None:
            self.object = build_object(self.client, scene, object_start)

    def remember(self) -> None:
        """Keep the state now, without the object, as the start of every :meth:`restart`."""
        assert self.object is None, "remember the world before the object is placed"
        self._remembered = self.client.saveState()

    def restart(self, scene: Scene, object_start: tuple[float, float] | None) -> None:
        """Back to the remembered state, clock at 0, with ``scene``'s object at ``object_start``
        (built last, as in a new world). The table must be the one the world was built with."""
        assert self._remembered is not None, "restart needs a remembered state"
        assert scene.table == self.scene.table, "a world keeps its table"
        if self.object is not None:
            self.client.removeBody(self.object)
            self.object = None
        self.client.restoreState(self._remembered)
        self.scene = scene
        self.steps = 0
        if scene.object is not None and object_start is not None:
            self.object = build_object(self.client, scene, object_start)

    @property
    def time(self) -> float:
        """Simulated seconds since the world was built."""
        return self.steps * TIMESTEP

    def step(self) -> None:
        """Advance the physics by one 240 Hz step."""
        self.client.stepSimulation()
        self.steps += 1

    def close(self) -> None:
        """Disconnect from PyBullet; the world cannot be used afterwards."""
        self.client.disconnect()

    # What can be asked of the object.

    def object_position(self) -> np.ndarray:
        """The object's centre (x, y, z)."""
        assert self.object is not None
        return np.array(self.client.getBasePositionAndOrientation(self.object)[0])

    def object_speed(self) -> float:
        """The object's linear speed (m/s)."""
        assert self.object is not None
        return float(np.linalg.norm(self.client.getBaseVelocity(self.object)[0]))

    def object_on_table(self) -> bool:
        """Whether the object lies on the table top: above it, its lowest point within
        ``ON_TABLE_GAP`` of the top (a held object set down counts, as it should)."""
        assert self.object is not None
        x, y, _ = self.object_position()
        bottom = self.client.getAABB(self.object)[0][2]
        gap = bottom - self.scene.table.height
        return self.scene.table.covers(x, y) and gap < ON_TABLE_GAP

    def distance_from(self, origin: tuple[float, float]) -> float:
        """Horizontal distance of the object's centre from ``origin`` (x, y)."""
        x, y, _ = self.object_position()
        return float(np.hypot(x - origin[0], y - origin[1]))


def _box(
    client: Any, half: tuple[float, float, float], colour: tuple[float, ...]
) -> tuple[int, int]:
    pybullet = import_pybullet()
    return (
        client.createCollisionShape(pybullet.GEOM_BOX, halfExtents=half),
        client.createVisualShape(pybullet.GEOM_BOX, halfExtents=half, rgbaColor=colour),
    )


def build_table(client: Any, scene: Scene) -> int:
    """The table of ``scene`` (top and four legs, static) in ``client``."""
    table = scene.table
    half_x, half_y = table.size[0] / 2, table.size[1] / 2
    top = _box(client, (half_x, half_y, table.thickness / 2), TABLE_COLOUR)
    leg_height = table.height - table.thickness
    leg = _box(client, (0.02, 0.02, leg_height / 2), TABLE_COLOUR)
    centre = table.centre
    corners = [(sx * (half_x - 0.03), sy * (half_y - 0.03)) for sx in (-1, 1) for sy in (-1, 1)]
    # The legs hang from the top: frames relative to the top's centre.
    return client.createMultiBody(
        baseMass=0,
        baseCollisionShapeIndex=top[0],
        baseVisualShapeIndex=top[1],
        basePosition=centre,
        linkMasses=[0] * 4,
        linkCollisionShapeIndices=[leg[0]] * 4,
        linkVisualShapeIndices=[leg[1]] * 4,
        linkPositions=[(x, y, -table.thickness / 2 - leg_height / 2) for x, y in corners],
        linkOrientations=[(0, 0, 0, 1)] * 4,
        linkInertialFramePositions=[(0, 0, 0)] * 4,
        linkInertialFrameOrientations=[(0, 0, 0, 1)] * 4,
        linkParentIndices=[0] * 4,
        linkJointTypes=[import_pybullet().JOINT_FIXED] * 4,
        linkJointAxis=[(0, 0, 1)] * 4,
    )


def build_object(client: Any, scene: Scene, start: tuple[float, float]) -> int:
    """The object of ``scene``, resting on the table at ``start``, in ``client``."""
    pybullet = import_pybullet()
    spec = scene.object
    assert spec is not None
    half = spec.size / 2
    if spec.shape == "cube":
        shapes = _box(client, (half, half, half), spec.colour)
    elif spec.shape == "sphere":
        shapes = (
            client.createCollisionShape(pybullet.GEOM_SPHERE, radius=half),
            client.createVisualShape(pybullet.GEOM_SPHERE, radius=half, rgbaColor=spec.colour),
        )
    else:
        shapes = (
            client.createCollisionShape(pybullet.GEOM_CYLINDER, radius=half, height=spec.size),
            client.createVisualShape(
                pybullet.GEOM_CYLINDER, radius=half, length=spec.size, rgbaColor=spec.colour
            ),
        )
    body = client.createMultiBody(
        baseMass=spec.mass,
        baseCollisionShapeIndex=shapes[0],
        baseVisualShapeIndex=shapes[1],
        basePosition=(start[0], start[1], scene.table.height + half),
    )
    client.changeDynamics(
        body,
        -1,
        lateralFriction=spec.friction,
        spinningFriction=0.001,
        rollingFriction=0.0005 if spec.shape != "cube" else 0.0,
    )
    return body
