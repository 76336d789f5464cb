"""Equations of motion: rotors carrying floating ring bearings (they know nothing of storage).

``frb`` couples one bearing's two films and ring to any rotor's bearing DOF; ``point_mass`` is
the thesis's point-mass shaft on one FRB.
"""
