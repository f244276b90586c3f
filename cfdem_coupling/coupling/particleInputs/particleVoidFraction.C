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
    pointValues_ = interp_.pointValues(voidfraction_);
}


void Foam::particleVoidFraction::evaluate
(
    const coupledParticles& particles,
    const label i,
    scalar* value
) const
{
    value[0] = interp_.interpolate(voidfraction_, pointValues_, particles, i);
}


// ************************************************************************* //
