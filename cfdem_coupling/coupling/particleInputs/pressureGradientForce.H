/*---------------------------------------------------------------------------*\
  nearbed: CFD-DEM bedload in laminar channels

Class
    Foam::pressureGradientForce

Description
    Quantity nearbed_fpg of particleInput.H: the force of the fluid's pressure.

SourceFiles
    pressureGradientForce.C

\*---------------------------------------------------------------------------*/

#ifndef pressureGradientForce_H
#define pressureGradientForce_H

#include "particleInput.H"
#include "fluidDrive.H"

namespace Foam
{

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
    const fluidDrive& drive_;

    //- g - f, uniform, at the last update
    vector gMinusDrive_;

    autoPtr<volVectorField> gradp_;
    vectorField support_;

public:

    pressureGradientForce
    (
        const volScalarField& p,
        const particleInterpolation& interp,
        const scalar rhoFluid,
        const vector& gravity,
        const fluidDrive& drive
    );

    virtual word property() const { return nearbed::exchange::kPropertyPressureForce; }
    virtual label width() const { return 3; }
    virtual void update(const coupledParticles&);
    virtual void evaluate(const coupledParticles&, const label, scalar*) const;
};

} // End namespace Foam

#endif
