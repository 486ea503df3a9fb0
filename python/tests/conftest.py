"""Shared fixtures of the pytest suite."""

import numpy as np
import pytest

import humanoid_balance as hb


@pytest.fixture
def foot() -> hb.ConvexPolygon:
    """HOAP-2 foot BoS about the ankle, (58, -40, 31.5, -31.5) mm (section 5.10.4)."""
    return hb.ConvexPolygon.rectangle(-0.040, 0.058, -0.0315, 0.0315)


@pytest.fixture
def flat_feet(foot):
    """The two HOAP-2 feet flat on z = 0, ankles at y = -/+0.044 m, as a
    ``ContactSet`` in the order (right, left); a function of the friction
    coefficient ``mu`` and the torsional friction ``gamma`` (m, (3.11))."""

    def make(mu: float, gamma: float = 0.01) -> hb.contact.ContactSet:
        r, l = (  # noqa: E741
            hb.contact.Contact.plane([0.0, y, 0.0], np.eye(3), foot, mu, gamma) for y in (-0.044, 0.044)
        )
        return hb.contact.ContactSet([r, l])

    return make
