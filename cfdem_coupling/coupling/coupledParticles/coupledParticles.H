/*---------------------------------------------------------------------------*\
  nearbed: CFD-DEM bedload in laminar channels

Class
    Foam::coupledParticles

Description
    The particles whose centre lies in this rank's part of the fluid mesh,
    as the fluid side sees them in one coupling step: where they are, how
    they move, the drag they received over the DEM steps of the interval,
    and where on the DEM side each came from (for the answer).

\*---------------------------------------------------------------------------*/

#ifndef coupledParticles_H
#define coupledParticles_H

#include "DynamicList.H"
#include "point.H"
#include "mathematicalConstants.H"

namespace Foam
{

struct coupledParticles
{
    //- LIGGGHTS atom id
    DynamicList<label> tag;

    //- DEM rank that owns the atom, and its local index there
    DynamicList<label> origin;
    DynamicList<label> index;

    //- Centre, wrapped into the domain in the periodic directions [m]
    DynamicList<point> position;

    //- Velocity [m/s]
    DynamicList<vector> velocity;

    //- Radius [m]
    DynamicList<scalar> radius;

    //- Mean drag over the coupling interval, impulse/window [N]
    DynamicList<vector> drag;

    //- Linear drag coefficient 3 pi mu D A [kg/s] at the last DEM step
    DynamicList<scalar> dragCoeff;

    //- Mass [kg]
    DynamicList<scalar> mass;

    //- Mesh cell of the centre
    DynamicList<label> cell;

    label size() const { return tag.size(); }

    scalar volume(const label i) const
    {
        return 4.0/3.0*constant::mathematical::pi*pow3(radius[i]);
    }

    void clear() { truncate(0); }

    //- Keep the first n particles
    void truncate(const label n)
    {
        tag.setSize(n); origin.setSize(n); index.setSize(n);
        position.setSize(n); velocity.setSize(n); radius.setSize(n);
        drag.setSize(n); dragCoeff.setSize(n); mass.setSize(n);
        cell.setSize(n);
    }
};

} // End namespace Foam

#endif
