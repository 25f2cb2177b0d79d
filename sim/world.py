"""The physical world: floor, table and objects in one PyBullet client, and what can be asked of
the object the robot acts on (where it is, whether it rests on the table)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from sim import exact
from sim.physics import TIMESTEP, connect, import_pybullet
from sim.scene import FLOOR, Point, Scene, SceneObject

ON_TABLE_GAP = 0.005
"""m: an object whose lowest point is this close above the table top lies on it."""

TABLE_COLOUR = (0.62, 0.45, 0.28, 1.0)


class World:
    """A PyBullet client holding the floor, a table and the scene's objects.

    ``starts`` are the objects' centres by name (:meth:`sim.scene.Scene.arrange`, from a
    seeded generator, so the same seed builds the same world); ``target`` names the one the
    robot acts on (None: the first), :attr:`object` its body, :attr:`others` the rest's. A
    world can be used for many episodes: :meth:`remember` keeps its state (bodies, joints,
    contacts) once the robot is loaded, and :meth:`restart` returns to it with new objects,
    exactly as if everything was built anew.
    """

    def __init__(
        self,
        scene: Scene,
        starts: dict[str, Point] | None,
        target: str | None = None,
        gui: bool = False,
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
        self._remembered: int | None = None
        self._place(scene, starts, target)

    def _place(self, scene: Scene, starts: dict[str, Point] | None, target: str | None) -> None:
        self.target: SceneObject | None = scene.named(target) if starts is not None else None
        self.bodies: dict[str, int] = {
            str(spec.name): build_object(self.client, spec, starts[str(spec.name)])
            for spec in (scene.placed if starts is not None else ())
        }
        self.target_name = None if self.target is None else str(self.target.name)
        self.object = None if self.target_name is None else self.bodies[self.target_name]
        self.others = {name: body for name, body in self.bodies.items() if body != self.object}
        self.support = scene.table.height
        """The height of the surface the target rested on at the start (m)."""
        self.support_name = "the table"
        """What the target rested on at the start: the table, the floor, or 'NAME'."""
        if self.target is not None and self.target.on is not None and starts is not None:
            below = scene.named(self.target.on) if self.target.on != FLOOR else None
            on = starts[self.target.on][2] + below.extents[2] / 2 if below is not None else 0.0
            self.support = on
            self.support_name = f"{self.target.on!r}" if below is not None else "the floor"

    def remember(self) -> None:
        """Keep the state now, without objects, as the start of every :meth:`restart`."""
        assert not self.bodies, "remember the world before the objects are placed"
        self._remembered = self.client.saveState()

    def restart(
        self, scene: Scene, starts: dict[str, Point] | None, target: str | None = None
    ) -> None:
        """Back to the remembered state, clock at 0, with ``scene``'s objects at ``starts``
        (built last, as in a new world). The table must be the one the world was built with."""
        assert self._remembered is not None, "restart needs a remembered state"
        assert scene.table == self.scene.table, "a world keeps its table"
        for body in self.bodies.values():
            self.client.removeBody(body)
        self.client.restoreState(self._remembered)
        self.scene = scene
        self.steps = 0
        self._place(scene, starts, target)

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
        return exact.norm(self.client.getBaseVelocity(self.object)[0])

    def object_on_table(self) -> bool:
        """Whether the object lies on the table top (or, stacked, on the surface it started
        on): above it, its lowest point within ``ON_TABLE_GAP`` of the top (a held object set
        down counts, as it should)."""
        assert self.object is not None
        x, y, _ = self.object_position()
        bottom = self.client.getAABB(self.object)[0][2]
        gap = bottom - self.support
        return (self.scene.table.covers(x, y) or self.support != self.scene.table.height) and (
            gap < ON_TABLE_GAP
        )

    def neighbours_top(self) -> float:
        """The height of the highest point of the objects other than the target (m; the
        table's height when there are none)."""
        tops = [self.client.getAABB(body)[1][2] for body in self.others.values()]
        return max(tops, default=self.scene.table.height)

    def distance_from(self, origin: tuple[float, float]) -> float:
        """Horizontal distance of the object's centre from ``origin`` (x, y)."""
        x, y, _ = self.object_position()
        return math.hypot(x - origin[0], y - origin[1])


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


def build_object(client: Any, spec: SceneObject, centre: Point) -> int:
    """The object ``spec`` with its centre at ``centre``, upright, in ``client``."""
    pybullet = import_pybullet()
    half = spec.size / 2
    if spec.shape in ("cube", "box"):
        shapes = _box(client, tuple(side / 2 for side in spec.extents), spec.colour)
    elif spec.shape == "sphere":
        shapes = (
            client.createCollisionShape(pybullet.GEOM_SPHERE, radius=half),
            client.createVisualShape(pybullet.GEOM_SPHERE, radius=half, rgbaColor=spec.colour),
        )
    else:
        height = spec.extents[2]
        shapes = (
            client.createCollisionShape(pybullet.GEOM_CYLINDER, radius=half, height=height),
            client.createVisualShape(
                pybullet.GEOM_CYLINDER, radius=half, length=height, rgbaColor=spec.colour
            ),
        )
    body = client.createMultiBody(
        baseMass=spec.mass,
        baseCollisionShapeIndex=shapes[0],
        baseVisualShapeIndex=shapes[1],
        basePosition=centre,
    )
    client.changeDynamics(
        body,
        -1,
        lateralFriction=spec.friction,
        spinningFriction=0.001,
        rollingFriction=0.0 if spec.shape in ("cube", "box") else 0.0005,
    )
    return body
