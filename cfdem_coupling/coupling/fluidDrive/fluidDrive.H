/*---------------------------------------------------------------------------*\
  nearbed: CFD-DEM bedload in laminar channels

Class
    Foam::fluidDrive

Description
    What the coupling needs of the force that drives the flow, which the
    solver owns (nearbedFoam's channelDrive implements it): how the flow is
    driven, the driving acceleration f of the present step (the fluid's mean
    pressure gradient or slope, in the pressure-gradient force on the
    particles and the check of the DEM's gravity) and the direction of the
    flow. The coupling includes no file of the solver.

\*---------------------------------------------------------------------------*/

#ifndef fluidDrive_H
#define fluidDrive_H

#include "vector.H"

namespace Foam
{

class fluidDrive
{
public:

    //- How the flow is driven
    enum class kind
    {
        slope,              //!< body force g S along the bed
        pressureGradient,   //!< fixed mean kinematic pressure gradient
        flowRate            //!< mean gradient that holds the fluid flux
    };

    virtual ~fluidDrive() = default;

    virtual kind driveKind() const = 0;

    //- Driving acceleration f [m/s^2] of the present step (with flowRate
    //  it follows the flux, step by step)
    virtual vector drivingAcceleration() const = 0;

    //- Unit direction of the flow
    virtual const vector& flowDirection() const = 0;
};

} // End namespace Foam

#endif
