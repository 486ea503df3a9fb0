"""Contacts (sections 3.x, 5.9): point and plane contacts with Coulomb
friction (3.9), torsional friction (3.11) and a CoP-in-BoS condition
(4.32); contact sets with the contact map (5.117), the net wrench (5.118)
and the net CoP; a consistency check of a body wrench against linearized
contact constraints.

Wrenches are ``[force; moment]`` ``(6,)`` arrays: reactions on the robot,
world axes, moments about the contact origin. A :class:`ContactSet` holds
at most ``MAX_CONTACTS`` (4) contacts; per-contact arrays have one row per
contact, in the order given.

Example::

    >>> import numpy as np
    >>> from humanoid_balance import ConvexPolygon
    >>> from humanoid_balance.contact import Contact
    >>> foot = ConvexPolygon.rectangle(-0.040, 0.058, -0.0315, 0.0315)
    >>> c = Contact.plane([0.0, -0.04, 0.0], np.eye(3), foot, mu=0.8)
    >>> c.is_admissible([0.0, 0.0, 50.0, 0.0, 0.0, 0.0])
    True
"""

from ._native import (
    MAX_CONTACTS as MAX_CONTACTS,
    Contact as Contact,
    ContactSet as ContactSet,
    contact_map_block as contact_map_block,
    cop_of_wrench as cop_of_wrench,
    shift_wrench as shift_wrench,
    skew as skew,
)
