/*---------------------------------------------------------------------------*\
  nearbed: CFD-DEM bedload in laminar channels

Description
    A check that every rank makes of its own part (its atoms, its particles):
    the run stops on every rank if any rank found something, and the master
    prints the lines of all ranks under the title. Collective on comm.

\*---------------------------------------------------------------------------*/

#ifndef stopIfAny_H
#define stopIfAny_H

#include <mpi.h>
#include <string>

namespace nearbed
{

//- Stop if local (this rank's lines) is not empty on some rank
void stopIfAny(MPI_Comm comm, const std::string& local, const std::string& title);

} // End namespace nearbed

#endif
