/*---------------------------------------------------------------------------*\
  nearbed: CFD-DEM bedload in laminar channels

Class
    Foam::particleInput

Description
    One quantity the fluid gives the particles: evaluated for each particle
    on the rank that owns its centre, sent to the particle's DEM rank and
    stored in the LIGGGHTS per-atom property that fix nearbed/drag reads.
    Adding a quantity is adding one class and one line where the coupling
    lists them (nearbedCoupling.C).

    The quantities:
      - fluidVelocity (nearbed_uf): U at the centre, by the interpolation
        of the entry interpolation (cell | cellPoint, particleInterpolation.H),
        less the particle's own disturbance of the field with
        selfInducedVelocity stokeslet (below).
      - particleVoidFraction (nearbed_voidfraction): voidfraction at the
        centre, same scheme.
      - pressureGradientForce (nearbed_fpg): -V_p rho_f (grad p + g - f),
        the force of the fluid's pressure on the particle, with p the
        solver's kinematic pressure, g the DEM's gravity and f the drive of
        channelProperties at this coupling step (the hydrostatic part and
        the mean gradient are not in p; drive flowRate changes f every
        step). A particle at rest in fluid at rest feels -rho_f V_p g,
        which with its weight makes (rho_p - rho_f) V_p g.
      - bedElevationModel (nearbed_zbed): see bedElevationModel.H.

SourceFiles
    particleInputs.C

\*---------------------------------------------------------------------------*/

#ifndef particleInput_H
#define particleInput_H

#include "volFields.H"
#include "particleInterpolation.H"
#include "coupledParticles.H"
#include "nearbed_exchange.h"
#include "channelDrive.H"

namespace Foam
{

class particleInput
{
public:

    virtual ~particleInput() = default;

    //- The LIGGGHTS per-atom property it fills
    virtual word property() const = 0;

    //- Values per particle: 1 (scalar) or 3 (vector)
    virtual label width() const = 0;

    //- Once per coupling step, before evaluate
    virtual void update(const coupledParticles& particles) {}

    //- The value for particle i
    virtual void evaluate
    (
        const coupledParticles& particles,
        const label i,
        scalar* value
    ) const = 0;
};


//- U at the particle centre, optionally without the particle's own
//  disturbance.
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
class fluidVelocity
:
    public particleInput
{
    const volVectorField& U_;
    const particleInterpolation& interp_;
    vectorField pointU_;

    //- Subtract the self-induced velocity
    const bool selfCorrection_;

    //- Dynamic viscosity rho_f nu [Pa s]
    const scalar mu_;

public:

    fluidVelocity
    (
        const volVectorField& U,
        const particleInterpolation& interp,
        const bool selfCorrection,
        const scalar mu
    );

    //- a = c b of particle i (the share of the relative velocity its own
    //  disturbance takes), not capped
    scalar selfShare(const coupledParticles& particles, const label i) const;

    //- Largest accepted a
    static constexpr scalar aMax = 0.5;

    //- Particles whose a was capped since the last reset
    mutable label capped;

    virtual word property() const { return nearbed::exchange::kPropertyFluidVelocity; }
    virtual label width() const { return 3; }
    virtual void update(const coupledParticles&);
    virtual void evaluate(const coupledParticles&, const label, scalar*) const;
};


//- voidfraction at the particle centre
class particleVoidFraction
:
    public particleInput
{
    const volScalarField& voidfraction_;
    const particleInterpolation& interp_;
    scalarField pointValues_;

public:

    particleVoidFraction
    (
        const volScalarField& voidfraction,
        const particleInterpolation& interp
    );

    virtual word property() const { return nearbed::exchange::kPropertyVoidFraction; }
    virtual label width() const { return 1; }
    virtual void update(const coupledParticles&);
    virtual void evaluate(const coupledParticles&, const label, scalar*) const;
};


//- -V_p rho_f (grad p + g - f)
class pressureGradientForce
:
    public particleInput
{
    const volScalarField& p_;
    const particleInterpolation& interp_;
    const scalar rhoFluid_;

    //- The DEM's gravity g
    const vector gravity_;

    //- The drive, whose f is read at every update
    const channelDrive& drive_;

    //- g - f, uniform, at the last update
    vector gMinusDrive_;

    autoPtr<volVectorField> gradp_;
    vectorField pointValues_;

public:

    pressureGradientForce
    (
        const volScalarField& p,
        const particleInterpolation& interp,
        const scalar rhoFluid,
        const vector& gravity,
        const channelDrive& drive
    );

    virtual word property() const { return nearbed::exchange::kPropertyPressureForce; }
    virtual label width() const { return 3; }
    virtual void update(const coupledParticles&);
    virtual void evaluate(const coupledParticles&, const label, scalar*) const;
};

} // End namespace Foam

#endif
