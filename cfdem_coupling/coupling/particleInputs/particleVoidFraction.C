/*---------------------------------------------------------------------------*\
  nearbed: CFD-DEM bedload in laminar channels
\*---------------------------------------------------------------------------*/

#include "particleVoidFraction.H"

// * * * * * * * * * * * * * * * * Members * * * * * * * * * * * * * * * * * //

Foam::particleVoidFraction::particleVoidFraction
(
    const volScalarField& voidfraction,
    const particleInterpolation& interp
)
:
    voidfraction_(voidfraction),
    interp_(interp)
{}


void Foam::particleVoidFraction::update(const coupledParticles&)
{
    support_ = interp_.support(voidfraction_);
}


void Foam::particleVoidFraction::evaluate
(
    const coupledParticles& particles,
    const label i,
    scalar* value
) const
{
    value[0] = interp_.interpolate(voidfraction_, support_, particles, i);
}


// ************************************************************************* //
