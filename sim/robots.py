"""The robots (embodiments) by name: one registry line each, imported only when loaded.

A robot is a subclass of :class:`sim.embodiment.Embodiment` built as ``Robot(world,
self_collision=False)``. Another package adds one with an entry point in the group
``groundwork.robots``, or at run time with ``ROBOTS.register("name", "module:Class")``.

>>> ROBOTS.names()[:2]
('icub', 'panda')
"""

from __future__ import annotations

from groundwork.registry import Registry

ROBOTS = Registry("robot", {"icub": "sim.icub:ICub", "panda": "sim.panda:Panda"})
"""Robot name -> its embodiment class; iCub is the paper's robot."""
