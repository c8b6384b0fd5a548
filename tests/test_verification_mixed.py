"""The mixed displacement-pressure formulation of the dolfinx cross-check
(``NitscheOptions(mixed=True)``: Taylor-Hood P2-P1, see :mod:`verification.forms`) on the
catalogue's nearly incompressible block, where P2 displacements lock."""
from __future__ import annotations

import pytest

pytest.importorskip("dolfinx")

import hybrid  # noqa: E402
from hybrid.paper.stability import scenarios  # noqa: E402

from verification import solve_punch  # noqa: E402
from verification.paper.compare import X_MAX, surface_difference  # noqa: E402

pytestmark = pytest.mark.dolfinx

#: a rigid flat punch on a nu = 0.4999 block (Dundurs beta ~ 0), frictionless
INCOMPRESSIBLE = {s.id: s for s in scenarios()}["incompressible-block-ps4"].case


@pytest.fixture(scope="module")
def reference():
    return hybrid.solve_punch(INCOMPRESSIBLE.with_(mesh={"level": 2}))


def test_taylor_hood_closes_the_locking_gap(reference):
    # Max |d sigma_y / sigma_AV| over |x|/w <= 0.8 against hybrid level 2, verification level
    # 0. Measured: Taylor-Hood 0.0121, P2 displacements 2.31 (levels 1 / 2: 1.29 / 0.65, the
    # catalogue's disagreement: the pressure of a locked element oscillates from node to
    # node). Tolerance 3x the measured value, as the catalogue's reduced CI set; the P2 bound
    # shows the case does lock. The flat punch's normalized pressure does not depend on nu;
    # the stiffness does: sigma_AV at the same platen displacement, measured -0.18 % from
    # hybrid (without the pressure in the stress, -59 %), tolerance 3x.
    mixed = solve_punch(INCOMPRESSIBLE, degree=2, level=0, mixed=True)
    assert surface_difference(reference, mixed.surface, "sigma_y", X_MAX) < 0.04
    assert mixed.sigma_av == pytest.approx(reference.sigma_av, rel=0.006)
    locked = solve_punch(INCOMPRESSIBLE, degree=2, level=0)
    assert surface_difference(reference, locked.surface, "sigma_y", X_MAX) > 1.0
    # six components (u_p, u_b, p_p, p_b): 4 x P2 + 2 x P1 nodes
    assert mixed.stats["dofs"] > locked.stats["dofs"]
