"""hybrid's reading of a :class:`hybrid.description.SceneDescription`: its supports, rigid
drivers, tractions and load path as the core's :class:`hybrid.problem.Support`,
:class:`~hybrid.problem.Driver`, :class:`~hybrid.problem.DistributedLoad` and
:class:`hybrid.contact.PathStep` s, on a scene's mesh.

A scene meshes the description's geometry and hands over ``sites``: ``{boundary or core name:
node indices}`` (a traction's boundary with its nodes in order along it, as the consistent
edge loads need).
Every name the description uses must be there (else ``ValueError`` naming it); a
:class:`~hybrid.description.Site` with a ``point`` takes the site's node nearest the point.
"""
from __future__ import annotations

import math
from typing import Mapping

import numpy as np

from .assembly import edge_load
from .case import Control
from .contact import PathStep
from .description import SceneDescription, Site
from .mesh import Mesh
from .problem import ContactProblem, DistributedLoad, Driver, Support

__all__ = ["site_nodes", "supports", "drivers", "loads", "load_path"]


def site_nodes(site: Site, sites: Mapping, mesh: Mesh) -> np.ndarray:
    """The nodes of ``site`` (see the module docstring)."""
    if site.part not in sites:
        raise ValueError(f"the mesh has no nodes for {site.part!r}; it has {sorted(sites)}")
    nodes = np.asarray(sites[site.part], np.int64)
    if site.point is None:
        return nodes
    d = np.hypot(*(mesh.nodes[nodes] - np.array(site.point)).T)
    return nodes[[np.argmin(d)]]


def supports(desc: SceneDescription, sites: Mapping, mesh: Mesh) -> tuple[Support, ...]:
    """One :class:`Support` per held component of each of the description's supports."""
    return tuple(Support(f"{s.name} {axis.name.lower()}", site_nodes(s.site, sites, mesh), axis)
                 for s in desc.supports for axis in s.kind.axes)


def drivers(desc: SceneDescription, sites: Mapping, mesh: Mesh) -> tuple[Driver, ...]:
    """One :class:`Driver` per channel of each rigid driver, named as the channel."""
    out = []
    for d in desc.drivers:
        nodes = np.concatenate([site_nodes(s, sites, mesh) for s in d.sites])
        out += [Driver(c.name, nodes, c.axis) for c in d.channels]
    return tuple(out)


def loads(desc: SceneDescription, sites: Mapping, mesh: Mesh) -> tuple[DistributedLoad, ...]:
    """One :class:`DistributedLoad` per traction channel: the consistent nodal forces of its
    tractions of unit amplitude, summed in their order."""
    out = []
    for name in dict.fromkeys(t.channel for t in desc.tractions):
        vec = None
        for t in desc.tractions_of(name):
            f = edge_load(mesh, site_nodes(Site(t.boundary), sites, mesh), t.direction)
            vec = f if vec is None else vec + f
        out.append(DistributedLoad(name, vec))
    return tuple(out)


def load_path(desc: SceneDescription, problem: ContactProblem) -> list[PathStep]:
    """The description's load steps in the problem's channels (a channel a step does not
    name is at zero; a driver channel of fixed control keeps it)."""
    control = {c.name: c.control for d in desc.drivers for c in d.channels}
    missing = [d.name for d in problem.drivers if d.name not in control]
    if missing:
        raise ValueError(f"the problem's drivers {missing} are not channels of the description")
    out = []
    for st in desc.path:
        force = tuple((control[d.name] or st.control) is Control.FORCE for d in problem.drivers)
        out.append(PathStep(force, tuple(st.target(d.name) for d in problem.drivers),
                            tuple(st.target(ld.name) for ld in problem.loads)))
    return out


#: A pair is left out of the contact solve (:attr:`ContactProblem.may_close`, checked by the
#: core) when a rigid translation of the indenter in the direction of every load step opens
#: it, by more than this angle (radians) from its normal. Contact arcs of pins in clearance
#: and neat-fit holes end short of 90 deg from the load (the frictionless neat fit at 82-85
#: deg, :mod:`hybrid.theory.pin`); the 20 deg beyond keep the pairs next to the unsolved
#: ones open.
MAY_CLOSE_CONE = math.radians(110.0)


def may_close(problem: ContactProblem, paths: list[list[PathStep]],
              cone: float = MAY_CLOSE_CONE) -> np.ndarray | None:
    """The pairs of ``problem`` that the load ``paths`` may close: those with
    ``-n . d >= cos(cone)`` for the direction ``d`` of some step's driver targets (the gap
    ``g0 + n . (u_A - u_B)`` closes under a translation ``d`` of the indenter A when
    ``n . d < 0``). None (all pairs) unless every driver moves one rigid body (the same nodes)
    and every step's nonzero targets share one control; also None if a step has a
    distributed load (it deforms the target all round) or none moves the drivers."""
    itf, drivers = problem.interface, problem.drivers
    if itf is None or not drivers or any(not np.array_equal(d.nodes, drivers[0].nodes)
                                         for d in drivers):
        return None
    axes = np.eye(2)[[int(d.axis) for d in drivers]]
    directions = []
    for st in (st for path in paths for st in path):
        target = np.asarray(st.target, float)
        moved = target != 0.0
        if any(st.loads) or len({f for f, m in zip(st.force, moved) if m}) > 1:
            return None
        if moved.any():
            v = target @ axes
            directions.append(v / np.linalg.norm(v))
    if not directions:
        return None
    return (-itf.normal @ np.array(directions).T >= math.cos(cone)).any(axis=1)
