/*---------------------------------------------------------------------------*\
  nearbed: CFD-DEM bedload in laminar channels
\*---------------------------------------------------------------------------*/

#include "stopIfAny.H"
#include "error.H"

#include <cstdlib>
#include <vector>

// * * * * * * * * * * * * * * * Global Functions  * * * * * * * * * * * * * //

void nearbed::stopIfAny
(
    MPI_Comm comm,
    const std::string& local,
    const std::string& title
)
{
    int me, nProcs;
    MPI_Comm_rank(comm, &me);
    MPI_Comm_size(comm, &nProcs);

    int len = static_cast<int>(local.size());
    int any = 0;
    MPI_Allreduce(&len, &any, 1, MPI_INT, MPI_MAX, comm);
    if (!any) return;

    std::vector<int> lens(nProcs), offsets(nProcs, 0);
    MPI_Gather(&len, 1, MPI_INT, lens.data(), 1, MPI_INT, 0, comm);
    std::string all;
    if (me == 0)
    {
        for (int r = 1; r < nProcs; ++r) offsets[r] = offsets[r-1] + lens[r-1];
        all.resize(offsets[nProcs-1] + lens[nProcs-1]);
    }
    MPI_Gatherv
    (
        local.data(), len, MPI_CHAR, &all[0], lens.data(), offsets.data(),
        MPI_CHAR, 0, comm
    );
    if (me == 0)
    {
        FatalErrorInFunction
            << title.c_str() << Foam::nl << all.c_str() << Foam::exit(Foam::FatalError);
    }
    MPI_Barrier(comm);  // the master's FatalError ends the run
    ::exit(1);
}


// ************************************************************************* //
