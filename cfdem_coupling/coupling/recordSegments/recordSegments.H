/*---------------------------------------------------------------------------*\
  nearbed: CFD-DEM bedload in laminar channels

Description
    The records of a run (one line per step, the time first) are written
    as OpenFOAM writes the output of function objects: a run that starts at
    t0 opens postProcessing/<name>/<t0>/<file>. When a run resumes at t0,
    the segments of the runs before it keep their lines up to t0 only (a
    run killed after its last write went on past it), and segments that
    start at or after t0 (of a run that resumed from a later write, since
    removed) are deleted: the segments, read in order, hold every step
    once. Each file is replaced whole (written beside it, then renamed).

\*---------------------------------------------------------------------------*/

#ifndef recordSegments_H
#define recordSegments_H

#include "fileName.H"
#include "scalar.H"

namespace Foam
{

//- Cut the segments of the record base/<t>/file to the steps up to t0
//  (times within tolerance of t0 are t0's); master only
void resumeRecordSegments
(
    const fileName& base,
    const word& file,
    const scalar t0,
    const scalar tolerance
);

} // End namespace Foam

#endif
