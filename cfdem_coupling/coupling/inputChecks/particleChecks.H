/*---------------------------------------------------------------------------*\
  nearbed: CFD-DEM bedload in laminar channels

Description
    Start-up checks of what the DEM script left, before the first coupling
    step: the processor grid, and the atoms (their values and overlaps).

    checkParticles runs on every rank over its own atoms, O(N): every atom's
    position and velocity finite, radius and mass finite and > 0, position
    within the box's fixed (f) faces; with contacts (a pair style), no two
    atoms overlapping by more than maxOverlap of the smaller diameter (the
    centre of one inside the other: far beyond the overlap of a resting
    contact, which the contact forces would turn into a burst of velocity).
    The pairs are found with a cell list of each fluid rank's box and the
    atoms within a diameter of it from the other ranks (periodic images
    included). Every bad atom is named, with its value and the bound, and
    the run stops on every rank.

SourceFiles
    particleChecks.C

\*---------------------------------------------------------------------------*/

#ifndef nearbedParticleChecks_H
#define nearbedParticleChecks_H

#include "fvMesh.H"

#include <string>

namespace nearbed
{
    class liggghtsLink;
}

namespace Foam
{

class particleExchange;
class demScript;

//- The largest overlap of two atoms at start-up, in smaller diameters
constexpr scalar maxOverlap = 0.5;

//- Stop if the DEM script changed the processor grid the coupling gave
//  LIGGGHTS before it (given "Px Py Pz", demProcessors matchFluid)
void checkProcessorGrid
(
    const nearbed::liggghtsLink& dem,
    const std::string& given,
    const demScript& script
);

//- Stop, naming each atom and what is wrong with it, if an atom of the
//  DEM holds a value no run can start from (see above)
void checkParticles
(
    const fvMesh& mesh,
    const nearbed::liggghtsLink& dem,
    particleExchange& exchange,
    const demScript& script
);

} // End namespace Foam

#endif

// ************************************************************************* //
