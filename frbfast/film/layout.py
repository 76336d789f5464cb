"""The packed parameter vector of one film: what each index holds, and the integer codes of the
formulation's names (the wedge, the shear, the torque and the film method; :mod:`frbfast.film.packing`
maps the names to them). Read by the compiled film functions (:mod:`frbfast.film.dispatch`,
:mod:`frbfast.film.kernels`) and the models.
"""

# P_C clearance (m), P_L length (m), P_R mean radius (m), P_MU viscosity (Pa s), P_PA edge pressure (Pa),
# P_DPC the cavitation margin dp_c (Pa), P_WEDGE / P_SHEAR / P_TORQUE / P_METHOD codes below, P_NRECT the
# rectangle rule's points, P_FOFF the film's finite-table section (offset into tdata; finite films), P_SEAL the
# end-seal resistance 1 / c_s (Pa s / m^2: sealed ends, frbfast.film.sealed; 0 for open ends)
P_C, P_L, P_R, P_MU, P_PA, P_DPC, P_WEDGE, P_SHEAR, P_METHOD, P_NRECT, P_FOFF, P_TORQUE, P_SEAL = range(13)
N_FILM_PARAMS = 13
WEDGE_MEAN, WEDGE_THESIS = 0, 1
SHEAR_CAVITATED, SHEAR_FULL = 0, 1
TORQUE_FULL, TORQUE_COUETTE = 0, 1
METHOD_EXACT, METHOD_TABLE, METHOD_RECTANGLE, METHOD_FINITE = 0, 1, 2, 3  # FINITE: the finite table
METHOD_RECTANGLE_FC = 4  # the rectangle rule with the flux-continuous width profile (film_model "short_flux_continuous")
