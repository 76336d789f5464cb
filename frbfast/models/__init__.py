"""Equations of motion: rotors carrying floating ring bearings (they know nothing of storage).

``contract`` is what every model gives the driver (:class:`~frbfast.models.contract.Model`);
``registry`` maps each kind of case to its model. ``frb`` couples one bearing's two films and ring
to any rotor's bearing DOF; ``point_mass`` is the thesis's point-mass shaft on one FRB,
``point_mass_thermal`` the same with the films' and the ring's temperatures as states; ``rotor_frb``
a matrix rotor on FRBs, ``rotor_frb_thermal`` the same with every FRB's temperatures.
"""

from .. import numba_cache  # noqa: F401  (numba's cache keyed on all of the package's source)
