/*---------------------------------------------------------------------------*\
  nearbed: CFD-DEM bedload in laminar channels
\*---------------------------------------------------------------------------*/

#include "pressureGradientForce.H"
#include "fvcGrad.H"

// * * * * * * * * * * * * * * * * Members * * * * * * * * * * * * * * * * * //

Foam::pressureGradientForce::pressureGradientForce
(
    const volScalarField& p,
    const particleInterpolation& interp,
    const scalar rhoFluid,
    const vector& gravity,
    const fluidDrive& drive
)
:
    p_(p),
    interp_(interp),
    rhoFluid_(rhoFluid),
    gravity_(gravity),
    drive_(drive),
    gMinusDrive_(gravity - drive.drivingAcceleration())
{}


void Foam::pressureGradientForce::update(const coupledParticles&)
{
    gMinusDrive_ = gravity_ - drive_.drivingAcceleration();
    gradp_.reset(new volVectorField("nearbed:gradp", fvc::grad(p_)));
    support_ = interp_.support(gradp_());
}


void Foam::pressureGradientForce::evaluate
(
    const coupledParticles& particles,
    const label i,
    scalar* value
) const
{
    const vector gradP =
        interp_.interpolate(gradp_(), support_, particles, i) + gMinusDrive_;
    const vector f = -particles.volume(i)*rhoFluid_*gradP;
    value[0] = f.x(); value[1] = f.y(); value[2] = f.z();
}


// ************************************************************************* //
