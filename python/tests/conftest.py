"""Shared fixtures of the pytest suite."""

import pytest

import humanoid_balance as hb


@pytest.fixture
def foot() -> hb.ConvexPolygon:
    """HOAP-2 foot BoS about the ankle, (58, -40, 31.5, -31.5) mm (section 5.10.4)."""
    return hb.ConvexPolygon.rectangle(-0.040, 0.058, -0.0315, 0.0315)
