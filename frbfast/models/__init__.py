"""Equations of motion: rotors carrying floating ring bearings (they know nothing of storage).

``frb`` couples one bearing's two films and ring to any rotor's bearing DOF; ``point_mass`` is
the thesis's point-mass shaft on one FRB, ``point_mass_thermal`` the same with the films' and the ring's
temperatures as states; ``rotor_frb`` a matrix rotor on FRBs, ``rotor_frb_thermal`` the same with every
FRB's temperatures.
"""

RUNUP_STATE_NAMES = ("x_s", "y_s", "x_r", "y_r", "vx_s", "vy_s", "vx_r", "vy_r", "w_r")


def model_of(case):
    """(case, model module, state layout, state names) of a run-up case: a point-mass case, a
    rotor case, or a finite-element or rotor case spec (built into its rotor case with its defaults)."""
    from .. import params
    from ..cases import BeamCaseSpec, RotorSpec
    # import only the model this case runs (a model's kernels compile when a run first needs them)
    if isinstance(case, params.PointMassCase) and case.thermal is not None:
        from . import point_mass_thermal
        return case, point_mass_thermal, tuple(range(9)), point_mass_thermal.STATE_NAMES
    if isinstance(case, params.PointMassCase):
        from . import point_mass
        return case, point_mass, tuple(range(9)), RUNUP_STATE_NAMES
    from . import rotor_case, rotor_frb
    if isinstance(case, BeamCaseSpec):
        case = rotor_frb.from_spec(case)
    if isinstance(case, RotorSpec):
        case = rotor_case.build(case)
    if isinstance(case, rotor_frb.RotorCase) and case.frb.thermal is not None:
        from . import rotor_frb_thermal
        return case, rotor_frb_thermal, case.layout, rotor_frb_thermal.state_names(case)
    if isinstance(case, rotor_frb.RotorCase):
        return case, rotor_frb, case.layout, case.state_names()
    raise params.ParameterError(f"case = {getattr(case, 'name', case)!r}: a run-up needs a point-mass or rotor case, "
                           f"got {type(case).__name__}")
