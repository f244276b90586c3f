/*---------------------------------------------------------------------------*\
  nearbed: CFD-DEM bedload in laminar channels

Class
    Foam::fluidVelocity

Description
    Quantity nearbed_uf of particleInput.H: the fluid velocity at the centre.

SourceFiles
    fluidVelocity.C

\*---------------------------------------------------------------------------*/

#ifndef fluidVelocity_H
#define fluidVelocity_H

#include "particleInput.H"
#include "particleFilter.H"
#include "Pair.H"
#include "selfDisturbance.H"

namespace Foam
{

//- U at the particle centre, through the particle filter (the kernel the
//  particle's drag went through, particleFilter.H), optionally without the
//  particle's own disturbance.
//
//  The particle's drag acts on the fluid of its cells, so the velocity
//  interpolated at its centre contains the particle's own wake: a settling
//  particle drags the fluid it is interpolated from along and falls too fast
//  (by 20 % with cells of 3 D, 60 % with 1.5 D). The drag laws need the
//  undisturbed velocity. With selfInducedVelocity stokeslet the disturbance is
//  estimated as the steady Stokes flow of the force the fluid receives from
//  the particle, -F, spread as a Gaussian of standard deviation sigma, at the
//  Gaussian's centre:
//      u_self = -F sqrt(2/pi)/(6 pi mu sigma) = -c F
//  (the regularised Stokeslet of Cortez 2001 with a Gaussian blob, as used
//  for this correction by Balachandar, Liu & Lakhote 2019, J. Comput. Phys.
//  376, 160, and Chandran, Evrard & van Wachem 2025, arXiv:2503.03467), with
//      sigma^2 = h^2/12 + h^2/6 + R^2/5
//  the variances per axis of the cell (h = V_cell^(1/3)) over which the
//  force is spread, of the linear interpolation that samples the velocity
//  (a hat of half-width h), and of the sphere's volume. With the particle's
//  drag F = b (u - v) at its drag coefficient b = 3 pi mu D A, the
//  undisturbed u solves u = U + c b (u - v):
//      u = (U - a v)/(1 - a),  a = c b
//  (the drag of the coming interval, not the lagged one of the last, which
//  oscillates at a of order 1). a is kept at most aMax = 0.5 (the velocity
//  sent at most twice the relative velocity interpolated: on finer cells, and
//  in a bed, a Stokeslet of the cell is no estimate of the disturbance).
//  No fitted constant; steady Stokes flow of an isolated particle, no wall
//  images (the correction is too large beside a no-slip wall, where the wall
//  takes up part of the disturbance). Off by default: in a bed the grains'
//  disturbances are collective (selfInducedVelocity in docs/coupling.md).
//
//  Through the particle filter the kernel is known: the force is spread by
//  the cell and the filter, and read back through the filter and the
//  interpolation, a Gaussian of variances per axis
//      s_i^2 = 2 sigma_i^2 + h^2/12 + h^2/6 + R^2/5
//  (sigma_i the filter's: given and read through it once each), wider along
//  x and y than along z with filterHeight 0. Its self-mobility along x (and
//  y) and along z, from the Stokeslet's Fourier form integrated over |k|:
//      c_h = 1/(4 pi^2 mu) int_0^1 (1 + t^2) sqrt(pi/(2 a(t))) dt
//      c_z = 1/(2 pi^2 mu) int_0^1 (1 - t^2) sqrt(pi/(2 a(t))) dt
//      a(t) = s_h^2 (1 - t^2) + s_z^2 t^2
//  (both sqrt(2/pi)/(6 pi mu s) for s_h = s_z = s; in closed form, through
//  arcsin or asinh), less the image of the no-slip floor at the height h of
//  the centre above it, times the Oseen factor at Re = |U - v| s_h/nu, and
//  handed over to none at the bed surface's void fraction
//  (selfDisturbance.H): a_i = b (c_i + c_image,i) f_Oseen chi(eps)/mu.
class fluidVelocity
:
    public particleInput
{
    const volVectorField& U_;
    const volScalarField& voidfraction_;
    const particleInterpolation& interp_;
    const particleFilter& filter_;

    //- The floor (the lowest z of the mesh), whose image the correction
    //  through the filter takes
    const scalar floor_;

    //- The interpolation's support of voidfraction, for the hand-over in a
    //  bed
    scalarField supportVoidFraction_;

    //- U through the filter, where it filters
    tmp<volVectorField> filteredU_;
    vectorField supportU_;

    //- Subtract the self-induced velocity
    const bool selfCorrection_;

    //- Dynamic viscosity rho_f nu [Pa s] and kinematic nu [m^2/s]
    const scalar mu_;
    const scalar nu_;

public:

    fluidVelocity
    (
        const volVectorField& U,
        const volScalarField& voidfraction,
        const particleInterpolation& interp,
        const particleFilter& filter,
        const bool selfCorrection,
        const scalar mu,
        const scalar nu
    );

    //- a = c b of particle i per axis (the share of the relative velocity
    //  its own disturbance takes), not capped; U the velocity read at it
    vector selfShare
    (
        const coupledParticles& particles,
        const label i,
        const vector& U
    ) const;


    //- U read at particle i through the filter and the interpolation,
    //  before any correction
    vector interpolated(const coupledParticles& particles, const label i) const;

    //- Largest accepted a
    static constexpr scalar aMax = 0.5;

    //- Particles whose a was capped since the last reset
    mutable label capped;

    virtual word property() const { return nearbed::exchange::kPropertyFluidVelocity; }
    virtual label width() const { return 3; }
    virtual void update(const coupledParticles&);
    virtual void evaluate(const coupledParticles&, const label, scalar*) const;
};


} // End namespace Foam

#endif
