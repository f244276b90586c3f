/*---------------------------------------------------------------------------*\
  nearbed: CFD-DEM bedload in laminar channels

Class
    Foam::particleInput

Description
    One quantity the fluid gives the particles: evaluated for each particle
    on the rank that owns its centre, sent to the particle's DEM rank and
    stored in the LIGGGHTS per-atom property that fix nearbed/drag reads.
    Adding a quantity is adding one class and one line where the coupling
    lists them (nearbedCoupling::selectInputs).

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

    Each quantity has its own file (fluidVelocity, particleVoidFraction,
    pressureGradientForce; bedElevationModels/): the coupling lists them and
    keeps each one's offset in the row of values sent per particle.

\*---------------------------------------------------------------------------*/

#ifndef particleInput_H
#define particleInput_H

#include "volFields.H"
#include "particleInterpolation.H"
#include "coupledParticles.H"
#include "nearbed_exchange.h"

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

    //- Where its values start in the row of a particle's values (the sum
    //  of the widths of the quantities listed before it)
    label offset() const { return offset_; }
    void setOffset(const label offset) { offset_ = offset; }

private:

    label offset_ = -1;
};


} // End namespace Foam

#endif
