"""Which cases :mod:`verification` can solve: one check, before any work.

:func:`check_supported` refuses, with :class:`~verification.UnsupportedCase` naming what is
missing, every case the Nitsche solver does not model. Anything it does not know is refused
by default: a scene not in :data:`verification.scenes.SCENES` (the punch, the pin, the open
hole, the two-pin row), a load that is not one
:class:`hybrid.Load` or a history of :class:`hybrid.LoadStep` of the kinds listed below (punch
and pin), and any field of the case or of its geometry, load
or profile that this module does not list, unless it still has its default value. A new
hybrid feature therefore fails here at once until the solver and this list learn it.

What is supported for the punch: flat, rounded and cylinder profiles; displacement and force
control; mu = 0, finite Coulomb friction, mu = inf (tied for a flat punch, full stick where
in contact for curved profiles); any Material (plane strain or stress, any fiber angle); the
half model for mirror-symmetric materials and the full model otherwise. Punch load
histories: steps under displacement control (u_y and u_x of the platen; a tangential load
runs on the full model with the platen driven in x) or force control of both channels (the
platen's F_y and, with a tangential load, F_x: hybrid's force-controlled fretting) to a
positive normal load (at zero normal force the platen has no stiffness once the punch lifts
off). For the pin: any
radius, clearance (an interference fit too: clearance < 0), plate size and core, displacement
and force control, mu = 0 or finite Coulomb friction, rollers or a clamped reacted edge, a
bypass stress (``case.bypass``, tension or compression) applied in proportion to the bearing
load of the single Load (hybrid's proportional path), or first, then held while the bearing
load is applied (the history ``(LoadStep(0), LoadStep(s_b))`` under force control with one
bypass target, not with an interference fit), any Material of plate and pin (a
:class:`hybrid.Laminate` plate is solved as its smeared plate, ``case.plate``; verification
has no ply strains); pin load histories of steps under displacement control (the rigid core's
u_x = ``normal`` and u_y = ``tangential`` per step: bearing, transverse load, reversal,
unloading) or force control (both channels: the bearing force to a positive ``normal``, the
core then has stiffness in x, and the transverse force), without bypass. The half model, and
the full model (an off-axis plate, a transverse load, model "full"; the core's u_y a second
channel, force controlled with the first under force control) without an interference fit
or bypass (every other pin history is refused). For the open hole (:func:`verification.solve_open_hole`):
any plate Material (a Laminate as its smeared plate), size and bypass, on the quarter or the
full model as hybrid chooses (``case.full_model``). For the two-pin row (:func:`verification.solve_two_pin`): any radius, pitch, clearances,
plate size and core, a single Load under displacement or force control, each pin's mu = 0 or
finite Coulomb friction, any Material of plate and pins - on the half model only (a bonded
pin, mu = inf, and the full model are refused). The case's ``mesh`` and ``solver`` fields
are hybrid's own discretization settings and are ignored.
"""
from __future__ import annotations

import math
from dataclasses import MISSING, fields

import hybrid

from .errors import UnsupportedCase

__all__ = ["check_supported"]

#: the fields of each spec the solver models; ``mesh`` and ``solver`` are hybrid's own
_KNOWN_FIELDS = {
    "PunchCase": {"block", "punch", "mu", "geometry", "profile", "mesh", "load", "solver", "name"},
    "Geometry": {"half_width", "punch_height", "block_width", "block_depth", "model"},
    "Load": {"control", "value"},
    "LoadStep": {"normal", "tangential", "control"},
    "Profile": {"kind", "radius"},
    "PinCase": {"plate", "pin", "radius", "clearance", "mu", "width", "edge_distance", "length",
                "model", "reacted_edge", "core", "mesh", "load", "solver", "name", "laminate",
                "bypass"},
    "TwoPinCase": {"plate", "pin", "radius", "pitch", "clearance", "mu", "width", "edge_distance",
                   "length", "model", "core", "mesh", "load", "solver", "name"},
    "OpenHoleCase": {"plate", "radius", "width", "length", "bypass", "model", "mesh", "solver",
                     "name", "laminate"},
}
_KINDS = {"flat", "rounded", "cylinder"}
_CONTROLS = {"displacement", "force"}
_MODELS = {"auto", "half", "full"}
_EDGES = {"rollers", "clamped"}


def _default(f):
    if f.default is not MISSING:
        return f.default
    if f.default_factory is not MISSING:
        return f.default_factory()
    return MISSING


def _unknown_fields(obj, spec: str, label: str) -> list[str]:
    """Fields of the dataclass ``obj`` not in the known list of ``spec`` and not at their
    default."""
    known = _KNOWN_FIELDS[spec]
    out = []
    for f in fields(obj):
        if f.name not in known and getattr(obj, f.name) != _default(f):
            out.append(f"{label}.{f.name} = {getattr(obj, f.name)!r}")
    return out


def _value(x) -> str:
    return str(getattr(x, "value", x))


def check_supported(case) -> None:
    """Raise :class:`~verification.UnsupportedCase` if ``case`` uses anything the Nitsche
    solver does not model (see the module docstring); return ``None`` otherwise."""
    if isinstance(case, hybrid.PinCase):
        missing = _pin_missing(case)
    elif isinstance(case, hybrid.PunchCase):
        missing = _punch_missing(case)
    elif isinstance(case, hybrid.OpenHoleCase):
        missing = _open_hole_missing(case)
    elif isinstance(case, hybrid.TwoPinCase):
        missing = _two_pin_missing(case)
    else:
        from .scenes import SCENES
        names = ", ".join(f"hybrid.{s.case.__name__}" for s in SCENES.values())
        raise UnsupportedCase([f"scenes other than {names} (got {type(case).__name__})"],
                              what="this scene")
    if missing:
        raise UnsupportedCase(missing, what=f"case {case.name or case.key()}")


def _fields_missing(case, spec: str, materials: tuple) -> list[str]:
    """Unknown fields and materials that are not hybrid.Material."""
    missing = _unknown_fields(case, spec, "case")
    for name in materials:
        m = getattr(case, name)
        if not isinstance(m, hybrid.Material):
            missing.append(f"{name} materials other than hybrid.Material (got {type(m).__name__})")
    return missing


def _common_missing(case, spec: str, materials: tuple, histories: bool = False) -> list[str]:
    """:func:`_fields_missing`, loads other than one Load (or a punch history,
    ``histories``)."""
    missing = _fields_missing(case, spec, materials)
    load = case.load
    if histories and type(load) is tuple:
        missing += _history_missing(case)
    elif type(load) is not hybrid.Load:
        missing.append(f"loads other than a single hybrid.Load (load histories; got "
                       f"{type(load).__name__})")
    else:
        missing += _unknown_fields(load, "Load", "load")
        if _value(getattr(load, "control", None)) not in _CONTROLS:
            missing.append(f"load control {_value(load.control)!r}")
    return missing


def _history_missing(case) -> list[str]:
    """What a punch history holds that the path solver does not follow, step by step."""
    missing = []
    for i, st in enumerate(case.load, 1):
        if type(st) is not hybrid.LoadStep:
            missing.append(f"load step {i}: {type(st).__name__} (not a hybrid.LoadStep)")
            continue
        missing += [f"load step {i}: {m}" for m in _unknown_fields(st, "LoadStep", "step")]
        if st.control is not hybrid.Control.FORCE:
            continue
        if st.normal <= 0.0:
            missing.append(f"load step {i}: force control to a normal load {st.normal:.6g} <= 0 "
                           "(the platen has no stiffness once the punch lifts off)")
    return missing


def _bypass_first(case) -> bool:
    """Whether a pin case's load is the bypass-first history: ``(LoadStep(0), LoadStep(s_b))``
    under force control, no transverse load, ``s_b > 0``, the same nonzero bypass target of
    both steps (the bypass applied, then held while the bearing load is)."""
    load = case.load
    if type(load) is not tuple or len(load) != 2 or any(type(s) is not hybrid.LoadStep for s in load):
        return False
    targets = case.bypass_targets
    return (all(s.control is hybrid.Control.FORCE and s.tangential == 0.0 for s in load)
            and load[0].normal == 0.0 and load[1].normal > 0.0
            and targets[0] == targets[1] != 0.0)


def _step_history(case) -> bool:
    """Whether a pin case's load is a history of :class:`hybrid.LoadStep` (the core's u_x and
    u_y, or its forces, per step)."""
    load = case.load
    return type(load) is tuple and all(type(s) is hybrid.LoadStep for s in load)


def _pin_missing(case) -> list[str]:
    if _bypass_first(case):
        missing = _fields_missing(case, "PinCase", ("plate", "pin"))
        if case.clearance < 0.0:
            missing.append(f"bypass first with an interference fit (clearance {case.clearance!r})")
    elif _step_history(case):
        missing = _fields_missing(case, "PinCase", ("plate", "pin"))
        missing += [f"load step {i}: {m}" for i, st in enumerate(case.load, 1)
                    for m in _unknown_fields(st, "LoadStep", "step")]
        missing += [f"load step {i}: force control to a bearing load {st.normal:.6g} <= 0 (the "
                    "core has no stiffness once it lifts off)" for i, st in enumerate(case.load, 1)
                    if st.control is hybrid.Control.FORCE and st.normal <= 0.0]
        if any(case.bypass_targets):
            missing.append(f"a bypass in a load history (bypass {case.bypass!r}; only bypass "
                           "first, then the bearing force, is modelled)")
    else:
        missing = _common_missing(case, "PinCase", ("plate", "pin"))
    if _value(getattr(case, "model", None)) not in _MODELS:
        missing.append(f"model {_value(case.model)!r}")
    elif case.full_model:
        if case.clearance < 0.0:
            missing.append(f"an interference fit on the full pin model (clearance "
                           f"{case.clearance!r})")
        if any(case.bypass_targets):
            missing.append(f"a bypass on the full pin model (bypass {case.bypass!r})")
    if math.isinf(case.mu):
        missing.append("a bonded pin (mu = inf)")
    if _value(getattr(case, "reacted_edge", None)) not in _EDGES:
        missing.append(f"reacted edge {_value(case.reacted_edge)!r}")
    return missing


def _two_pin_missing(case) -> list[str]:
    missing = _common_missing(case, "TwoPinCase", ("plate", "pin"))
    if _value(getattr(case, "model", None)) not in _MODELS:
        missing.append(f"model {_value(case.model)!r}")
    elif case.full_model:
        missing.append("the full two-pin model (an off-axis plate or model 'full'; here plate "
                       f"angle {case.plate.angle} deg, model {_value(case.model)!r}): only the "
                       "half model is modelled")
    if any(math.isinf(m) for m in case.mu):
        missing.append(f"a bonded pin (mu = {case.mu!r})")
    return missing


def _open_hole_missing(case) -> list[str]:
    missing = _fields_missing(case, "OpenHoleCase", ("plate",))
    if not isinstance(getattr(case, "model", None), hybrid.HoleModel):
        missing.append(f"model {_value(case.model)!r}")
    return missing


def _punch_missing(case) -> list[str]:
    missing = _common_missing(case, "PunchCase", ("block", "punch"), histories=True)
    profile = case.profile
    if type(profile) is not hybrid.Profile or _value(getattr(profile, "kind", None)) not in _KINDS:
        missing.append(f"punch profile {_value(getattr(profile, 'kind', profile))!r}")
    else:
        missing += _unknown_fields(profile, "Profile", "profile")
    geometry = case.geometry
    if type(geometry) is not hybrid.Geometry:
        missing.append(f"geometry {type(geometry).__name__}")
    else:
        missing += _unknown_fields(geometry, "Geometry", "geometry")
        if _value(getattr(geometry, "model", None)) not in _MODELS:
            missing.append(f"geometry model {_value(geometry.model)!r}")
    return missing
