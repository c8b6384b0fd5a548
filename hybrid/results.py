"""Result types common to every scene, and their JSON / VTU output.

A scene's result (e.g. :class:`hybrid.PunchResult`) extends :class:`Result`: the solved
problem, the final displacement, the state at the end of each load step
(:class:`StepState`), the load path and the statistics, with the stress recovery at any point.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass

import numpy as np

from .output import HYBRID_METHOD, meta as _meta, write_atomic
from .contact import PairState
from .recovery import stress_at
from .vtk import write_vtu

__all__ = ["StepState", "Result", "PlyReadout", "jsonable", "segment_lengths", "write_json", "closed_pair_offset",
           "STRAIN_LIMIT", "OFFSET_LIMIT"]

#: The largest principal strain that small-deformation theory (the linear strains, the
#: reference-state normals and gaps) is trusted with.
STRAIN_LIMIT = 1e-2
#: The largest tangential offset of a closed pair, in local pair spacings, that node-to-node
#: pairs are trusted with: beyond it a node faces another node's segment.
OFFSET_LIMIT = 1.0

#: PairState members indexed by value: one lookup per pair and step of a long history
#: (calling the enum per pair took 0.67 s of 10 000 steps of 45 pairs, the lookup 0.06 s)
_STATES = tuple(PairState)


def jsonable(v):
    """Plain JSON data from nested dicts/lists/tuples of numpy or Python scalars and arrays;
    non-finite floats become the strings 'inf', '-inf', 'nan'; other objects their str()."""
    if isinstance(v, dict):
        return {str(k): jsonable(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [jsonable(x) for x in v]
    if isinstance(v, np.ndarray):
        return jsonable(v.tolist())
    if isinstance(v, (float, np.floating)):
        v = float(v)
        return v if math.isfinite(v) else str(v)
    if isinstance(v, (bool, np.bool_)):
        return bool(v)
    if isinstance(v, np.integer):
        return int(v)
    if isinstance(v, (str, int)) or v is None:
        return v
    return str(v)


def write_json(path, data) -> None:
    """Write ``jsonable(data)`` as strict JSON (no NaN/Infinity tokens), atomically."""
    write_atomic(path, json.dumps(jsonable(data), indent=1, allow_nan=False))


def channel_data(channels: dict) -> dict:
    """Plain data of a result's load channels by name: ``{"u", "F"}`` of a driver's
    (:class:`hybrid.core.DriverChannel`, at the end of the path), ``{"p"}`` of a distributed
    load's (:class:`hybrid.core.LoadChannel`)."""
    return {n: {"u": ch.u, "F": ch.F} if hasattr(ch, "F") else {"p": ch.p}
            for n, ch in channels.items()}


def segment_lengths(s: np.ndarray, states: np.ndarray) -> tuple[float, float]:
    """Slide and stick lengths along the interface coordinate ``s``: a segment between two
    pairs slides if either end slides, sticks if neither slides and at least one end sticks."""
    h = np.diff(s)
    a, b = states[:-1], states[1:]
    slide = (a == PairState.SLIP) | (b == PairState.SLIP)
    stick = ~slide & ((a == PairState.STICK) | (b == PairState.STICK))
    return float(h[slide].sum()), float(h[stick].sum())


def closed_pair_offset(problem, u: np.ndarray, states) -> tuple[float, float]:
    """The largest relative tangential displacement of a closed pair of ``problem``'s
    interface under the displacement ``u`` (2N,): in local pair spacings and in length units
    (0, 0 if no pair is closed)."""
    itf = problem.interface
    closed = np.asarray([PairState(v) is not PairState.OPEN for v in states], bool)
    if not closed.any():
        return 0.0, 0.0
    du = np.asarray(u).reshape(-1, 2)
    rel = du[itf.pairs[:, 0]] - du[itf.pairs[:, 1]]
    tang = np.abs((rel * itf.tangent).sum(1))[closed]
    spacing = np.concatenate([np.abs(np.gradient(i.s)) for i in problem.interfaces])
    return float((tang / spacing[closed]).max()), float(tang.max())


def pair_gaps(problem, u: np.ndarray) -> np.ndarray:
    """The nodal normal gaps ``g0 + n . (u_A - u_B)`` (m,) (length) of ``problem``'s interface
    under the displacement ``u`` (2N,): pointwise values, where the solution's ``d`` holds the
    hat-weighted ones (length^2)."""
    itf = problem.interface
    du = np.asarray(u).reshape(-1, 2)
    return itf.gap + ((du[itf.pairs[:, 0]] - du[itf.pairs[:, 1]]) * itf.normal).sum(1)


@dataclass(frozen=True, eq=False)
class StepState:
    """The interface at the end of a load step: ``pair_states`` (``PairState`` per pair),
    tractions ``t_n``, ``t_t`` on body B's surface (stress units; t_n < 0 in compression),
    ``gap`` (weighted normal gap, length^2, >= 0) and ``slip_direction`` (+-1 for slipping
    pairs along the interface tangent, else 0)."""

    pair_states: tuple
    t_n: np.ndarray
    t_t: np.ndarray
    gap: np.ndarray
    slip_direction: np.ndarray

    @classmethod
    def build(cls, end, m: int, **extra):
        """From a :class:`hybrid.contact.StepEnd` of an m-pair interface."""
        states = np.asarray(end.states)
        return cls(tuple(map(_STATES.__getitem__, states.tolist())), end.t[:m].copy(), end.t[m:].copy(),
                   end.d[:m].copy(), np.where(states == PairState.SLIP, end.xi, 0.0), **extra)

    def to_dict(self) -> dict:
        out = {}
        for name, v in self.__dict__.items():
            out[name] = [p.name for p in v] if name == "pair_states" else v
        return jsonable(out)


@dataclass(frozen=True, eq=False)
class Result:
    """A solved case: the ``case``, its ``problem`` (:class:`hybrid.problem.ContactProblem`),
    the ``assembly`` (element data for the stress recovery), the final displacement ``u``
    (2N,), ``steps`` (one :class:`StepState` per load step), ``load_path`` (one row at the
    start and one per increment, the scene says its columns), ``path_step`` (the load step,
    0-based, that each row of ``load_path`` ends; 0 for the start) and ``stats`` (sizes,
    counts, wall time per phase)."""

    case: object
    problem: object
    assembly: object
    u: np.ndarray
    steps: tuple
    load_path: np.ndarray
    path_step: np.ndarray
    stats: dict

    @staticmethod
    def finish_stats(stats: dict, times: dict) -> dict:
        out = dict(stats)
        out["times"] = dict(times)
        out["time_total"] = float(sum(times.values()))
        return out

    def stresses_in(self, points: np.ndarray, body: np.ndarray) -> np.ndarray:
        """Stresses (n, 3) ``[s_x, s_y, t_xy]`` at points (n, 2), point i taken in body
        ``body[i]`` (0 = A, 1 = B); the mean of the cells containing it."""
        points = np.atleast_2d(np.asarray(points, float))
        body = np.asarray(body)
        out = np.empty((len(points), 3))
        for b in np.unique(body):
            sel = np.flatnonzero(body == b)
            out[sel] = stress_at(self.problem.mesh, self.assembly, self.u, points[sel],
                                 self.problem.body == b)
        return out

    def max_strain(self) -> float:
        """The largest principal strain magnitude (engineering strains from the cell-centre
        stresses and each cell's compliance)."""
        sig = self.assembly.stresses(self.u)[:, 0, :]
        C = np.empty((len(sig), 3, 3))
        for b in self.assembly.blocks.values():
            C[b.cell_ids] = b.compliances()
        ex, ey, gxy = np.einsum("cij,cj->ci", C, sig).T
        return float(np.max(np.abs(ex + ey) / 2 + np.hypot((ex - ey) / 2, gxy / 2)))

    def range_checks(self) -> list[tuple[str, float, float]]:
        """(quantity, value, limit) of the model's validity range at the end of the path (the
        pair offset only with a contact interface)."""
        checks = [("max principal strain", self.max_strain(), STRAIN_LIMIT)]
        if self.problem.interface is not None:
            offset, _ = closed_pair_offset(self.problem, self.u, self.steps[-1].pair_states)
            checks.append(("max tangential offset of a closed pair (pair spacings)", offset,
                           OFFSET_LIMIT))
        return checks

    def validity(self) -> dict:
        """Whether the result lies within the small-deformation, node-to-node model's range:
        ``within_range`` and one warning per quantity above its limit (or not finite)."""
        warnings = [f"{name} {value:.3g} exceeds {limit:g}: outside the small-deformation, "
                    "node-to-node model's range" for name, value, limit in self.range_checks()
                    if not value <= limit]
        return {"within_range": not warnings, "warnings": warnings}

    #: What the numbers of :meth:`to_dict` mean (units, signs, normalization); scenes extend it.
    DESCRIPTION = {
        "units": "lengths and moduli in the case's units; stresses in the moduli's unit; forces "
                 "per unit thickness (force / length)",
        "signs": "stresses tension positive; t_n, t_t: traction on body B's surface along its "
                 "outward normal and the interface tangent (t_n < 0 in compression)",
        "validity": "within_range false and one warning per exceeded limit of the "
                    "small-deformation, node-to-node model at the end of the path: max principal "
                    "strain 1e-2, tangential offset of a closed pair 1 pair spacing (the pin: "
                    "also the linearised gap's error bound 0.1 of the clearance)",
    }

    def meta(self) -> dict:
        """Provenance and the meaning of the output: code and version, case key, method
        (:data:`hybrid.output.HYBRID_METHOD`), description."""
        return _meta(self.case.key(), HYBRID_METHOD, self.DESCRIPTION)

    def to_dict(self) -> dict:
        return {"meta": self.meta(), "case": self.case.to_dict(),
                "steps": [s.to_dict() for s in self.steps],
                "load_path": self.load_path,
                "path_step": self.path_step,
                "stats": self.stats,
                "validity": self.validity()}

    def to_json(self, path) -> None:
        """Write :meth:`to_dict` as strict JSON (atomically)."""
        write_json(path, self.to_dict())

    def write_vtu(self, path) -> None:
        """Write the mesh with displacements, cell-centre stresses and body ids (.vtu)."""
        write_vtu(path, self.problem.mesh, self.u, self.assembly.stresses(self.u)[:, 0, :],
                  self.problem.body)


class PlyReadout:
    """Ply strains and stresses of a scene's result whose case may have a laminate plate
    (``case.laminate``, a :class:`hybrid.Laminate`) and whose ``stress_at(points)`` gives the
    plate's stresses."""

    def ply_strains_at(self, points: np.ndarray) -> np.ndarray:
        """Ply strains (n, plies, 3) ``[e1, e2, g12]`` in ply axes at points (n, 2) of the plate
        whose ``case.laminate`` is set: the mid-plane strain ``(A/h)^-1 stress_at(points)``
        rotated to each ply (:meth:`hybrid.Laminate.ply_strains_at`)."""
        return self._laminate().ply_strains_at(self.stress_at, points)

    def ply_stresses_at(self, points: np.ndarray) -> np.ndarray:
        """Ply stresses (n, plies, 3) ``[s1, s2, t12]`` in ply axes (see :meth:`ply_strains_at`)."""
        return self._laminate().ply_stresses_at(self.stress_at, points)

    def _laminate(self):
        if self.case.laminate is None:
            raise ValueError(f"ply strains need a laminate plate: give {type(self.case).__name__}"
                             "(plate=hybrid.Laminate(...))")
        return self.case.laminate
