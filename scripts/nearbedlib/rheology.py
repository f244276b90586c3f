"""The grains' rheology in a bedload run against the mu(J), phi(J) laws of dense viscous
suspensions (Boyer, Guazzelli & Pouliquen 2011, Phys. Rev. Lett. 107, 188301), measured on
beads sheared in a viscous fluid under an imposed particle pressure: the frictional rheology of
the kind Aussillous et al. (2013, J. Fluid Mech. 736) modelled their laminar bedload
experiments' mobile layer with (docs/transport.md, "The grains' rheology").

In a steady, uniform bedload flow the stresses follow from the momentum balance alone, whatever
carries them (contacts, the film, the fluid):

    P(z)   = integral from z up of (rho_p - rho_f) g phi dz'     the grains' buoyant weight
                                                                  above z, their normal stress
    tau(z) = rho_f f (z_top - z) - tau_lid                       the mixture's shear stress: the
                                                                  drive above z, less the lid's
    mu     = tau / P,   J = rho_f nu (du_p/dz) / P               the stress ratio and the viscous
                                                                  number of the grains' shear

(f the driving acceleration: a pressure gradient drives the mixture by rho_f f per unit volume,
bedload_case; a slope is not handled here).  The laws of Boyer et al. (their fit to the
measured mu(J) and phi(J)):

    mu(J)  = mu_1 + (mu_2 - mu_1) / (1 + I_0 / J) + J + (5/2) phi_m J^(1/2)
    phi(J) = phi_m / (1 + J^(1/2)),   mu_1 = 0.32, mu_2 = 0.7, I_0 = 0.005, phi_m = 0.585.

Boyer et al. split mu(J) into the contacts' part mu_c(J) = mu_1 + (mu_2 - mu_1)/(1 + I_0/J) and
the hydrodynamic part J + (5/2) phi_m J^(1/2): J is the fluid's own viscous stress over P, and
(5/2) phi_m J^(1/2) is, with phi(J), eta_f gamma_dot (5/2) phi (1 - phi/phi_m)^-1 over P, the
stress of the disturbance flows between the beads (their effective viscosity beyond the fluid's).
A coupling on cells of a grain or more does not resolve those flows: its grains carry their
contacts' and films' stress, its cells the fluid's own.  So mu is also compared with
mu_c(J) + J, the law without the suspension's part (summary's rheology_mu_over_boyer_contacts),
and the suspension's share (5/2) phi_m J^(1/2) / mu(J) of the law is reported beside it
(rheology_suspension_share).

A run whose grains carry a smaller mu than mu(J) at the J they shear at is too easily sheared:
at the same stress its mobile layer moves faster.  The comparison holds where the laws were
measured, in the dense flowing layer: the mobile layer (bedload_case, u_p >= 1 % of u_p at the
bed surface) where phi >= 0.4.  Below it the bed creeps at mu < mu_1 (a non-local effect that a
local law does not have); above it the grains are dilute.
"""
import numpy as np

BOYER_2011 = {"mu_1": 0.32, "mu_2": 0.7, "I_0": 0.005, "phi_m": 0.585}
DENSE_SOLID_FRACTION = 0.4      # the compared layer: phi at least this
ROUND_OFF = 1e-9                # a velocity step between slabs below this share of the largest


def boyer_contact_friction(J, mu_1=0.32, mu_2=0.7, I_0=0.005):
    """mu_c(J) of Boyer et al. (2011): the contacts' part of mu(J)."""
    J = np.asarray(J, dtype=float)
    return mu_1 + (mu_2 - mu_1) / (1.0 + I_0 / J)


def boyer_friction_without_suspension(J, mu_1=0.32, mu_2=0.7, I_0=0.005):
    """mu_c(J) + J: mu(J) of Boyer et al. (2011) without the suspension's part, what the
    contacts and the fluid's own viscous stress carry."""
    J = np.asarray(J, dtype=float)
    return boyer_contact_friction(J, mu_1, mu_2, I_0) + J


def boyer_suspension_friction(J, phi_m=0.585):
    """(5/2) phi_m J^(1/2): the part of mu(J) that the disturbance flows between the beads carry
    beyond the fluid's own viscous stress J (Boyer et al. 2011)."""
    return 2.5 * phi_m * np.sqrt(np.asarray(J, dtype=float))


def boyer_friction(J, mu_1=0.32, mu_2=0.7, I_0=0.005, phi_m=0.585):
    """mu(J) of Boyer et al. (2011): the contacts' part, the fluid's and the suspension's."""
    return boyer_friction_without_suspension(J, mu_1, mu_2, I_0) + boyer_suspension_friction(J, phi_m)


def boyer_solid_fraction(J, phi_m=0.585):
    """phi(J) of Boyer et al. (2011)."""
    return phi_m / (1.0 + np.sqrt(np.asarray(J, dtype=float)))


def particle_pressure(edges, phi, rho_p, rho_f, g):
    """P at the slab centres: the buoyant weight of the grains above each centre per unit area,
    phi taken uniform in each slab (edges ascending, phi per slab)."""
    edges = np.asarray(edges, dtype=float)
    w = (rho_p - rho_f) * g * np.asarray(phi, dtype=float) * np.diff(edges)
    return np.cumsum(w[::-1])[::-1] - 0.5 * w


def mixture_shear_stress(z, rho_f, f, z_top, tau_lid):
    """tau(z): the drive of the mixture above z less the stress the lid takes."""
    return rho_f * f * (z_top - np.asarray(z, dtype=float)) - tau_lid


def profile(edges, phi, u_p, rho_p, rho_f, nu, g, f, z_top, tau_lid):
    """The rheology per slab (centres of edges): P, tau, the shear rate, J, mu and the laws'
    mu(J), phi(J); NaN where there are no grains or they do not shear forward."""
    edges = np.asarray(edges, dtype=float)
    zc = 0.5 * (edges[1:] + edges[:-1])
    u_p = np.asarray(u_p, dtype=float)
    pressure = particle_pressure(edges, phi, rho_p, rho_f, g)
    tau = mixture_shear_stress(zc, rho_f, f, z_top, tau_lid)
    shear = np.gradient(u_p, zc)
    # a shear of the velocities' round-off is none
    still = np.abs(np.gradient(u_p)) <= ROUND_OFF * np.nanmax(np.abs(u_p), initial=0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        J = np.where((shear > 0) & ~still & (pressure > 0), rho_f * nu * shear / pressure,
                     np.nan)
        mu = np.where(pressure > 0, tau / pressure, np.nan)
    return {"z_m": zc, "phi": np.asarray(phi, dtype=float), "P_Pa": pressure, "tau_Pa": tau,
            "shear_rate": shear, "J": J, "mu": mu, "mu_boyer": boyer_friction(J),
            "mu_boyer_contacts": boyer_friction_without_suspension(J),
            "phi_boyer": boyer_solid_fraction(J)}


def compared_layer(prof, z_bed, h_mobile):
    """The slabs compared with the laws: in the mobile layer, phi >= 0.4, a forward shear."""
    z = prof["z_m"]
    return ((z >= z_bed - h_mobile) & (z <= z_bed) & (prof["phi"] >= DENSE_SOLID_FRACTION)
            & np.isfinite(prof["J"]) & np.isfinite(prof["mu"]))


def summary(prof, z_bed, h_mobile):
    """The summary's keys: the mean of mu / mu(J), of mu / (mu_c(J) + J), of the suspension's
    share of mu(J) and of phi / phi(J) over the compared layer, its J range and slab count (None
    without such slabs)."""
    layer = compared_layer(prof, z_bed, h_mobile)
    if not layer.any():
        return {"rheology_slabs": 0, "rheology_mu_over_boyer": None,
                "rheology_mu_over_boyer_contacts": None, "rheology_suspension_share": None,
                "rheology_phi_over_boyer": None, "rheology_J_min": None, "rheology_J_max": None}
    J = prof["J"][layer]
    return {"rheology_slabs": int(layer.sum()),
            "rheology_mu_over_boyer": float(np.mean(prof["mu"][layer] / prof["mu_boyer"][layer])),
            "rheology_mu_over_boyer_contacts": float(np.mean(prof["mu"][layer]
                                                             / prof["mu_boyer_contacts"][layer])),
            "rheology_suspension_share": float(np.mean(boyer_suspension_friction(J)
                                                       / prof["mu_boyer"][layer])),
            "rheology_phi_over_boyer": float(np.mean(prof["phi"][layer]
                                                     / prof["phi_boyer"][layer])),
            "rheology_J_min": float(J.min()),
            "rheology_J_max": float(J.max())}
