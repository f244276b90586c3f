/*---------------------------------------------------------------------------*\
  nearbed: CFD-DEM bedload in laminar channels

Class
    Foam::particleVoidFraction

Description
    Quantity nearbed_voidfraction of particleInput.H: the void fraction at the centre.

SourceFiles
    particleVoidFraction.C

\*---------------------------------------------------------------------------*/

#ifndef particleVoidFraction_H
#define particleVoidFraction_H

#include "particleInput.H"

namespace Foam
{

//- voidfraction at the particle centre
class particleVoidFraction
:
    public particleInput
{
    const volScalarField& voidfraction_;
    const particleInterpolation& interp_;
    scalarField support_;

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


} // End namespace Foam

#endif
