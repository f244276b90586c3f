/*---------------------------------------------------------------------------*\
  =========                 |
  \\      /  F ield         | nearbed: CFD-DEM bedload in laminar channels
   \\    /   O peration     |
    \\  /    A nd           | Built against OpenFOAM v1912
     \\/     M anipulation  |
-------------------------------------------------------------------------------
Description
    Checks of nearbedFoam's input: dictionary entries (entryChecks.H, shared
    with the coupling) and fields.

    Each check stops the run with a FatalIOError (an entry: its name, value
    and what is allowed, at its line) or a FatalError (a field: its name, the
    number of bad values, the first of them, its cell or patch face and
    position, and the time).  Nothing is clipped.  Every value is tested
    with std::isfinite before it is compared, so a NaN is reported instead
    of raising a floating-point exception in the comparison.

    docs/nearbedFoam.md lists every check of the solver.

\*---------------------------------------------------------------------------*/

#ifndef nearbedInputChecks_H
#define nearbedInputChecks_H

#include "entryChecks.H"
#include "volFields.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

namespace Foam
{

//- Number of values of f for which valid() is false; first is set to the
//  index of the first of them
template<class Type, class Predicate>
label countInvalid(const UList<Type>& f, const Predicate& valid, label& first)
{
    label nBad = 0;
    forAll(f, i)
    {
        if (!valid(f[i]) && nBad++ == 0)
        {
            first = i;
        }
    }
    return nBad;
}


//- Stop with a FatalError naming the field unless valid(value) holds for
//  every cell value and every value of a non-coupled patch (coupled patch
//  values are interpolated from cells, which are checked).  `problem` says
//  what a rejected value is, e.g. "not finite".  Local to a processor: the
//  processor that finds a bad value stops the run, and the positions come
//  from the primitive mesh (fvMesh::C() would exchange processor values).
template<class Type, class Predicate>
void checkFieldValues
(
    const GeometricField<Type, fvPatchField, volMesh>& vf,
    const Predicate& valid,
    const string& problem
)
{
    const fvMesh& mesh = vf.mesh();
    const string processor
    (
        Pstream::parRun()
      ? " of processor " + Foam::name(Pstream::myProcNo())
      : ""
    );
    label first = -1;

    const Field<Type>& cells = vf.primitiveField();
    const label nBadCells = countInvalid(cells, valid, first);
    if (nBadCells)
    {
        FatalErrorInFunction
            << vf.name() << ' ' << problem.c_str() << " in " << nBadCells
            << " of " << cells.size() << " cells at time "
            << mesh.time().timeName()
            << ": " << cells[first] << " in cell " << first
            << processor.c_str() << " at " << mesh.cellCentres()[first]
            << exit(FatalError);
    }

    for (const fvPatchField<Type>& pf : vf.boundaryField())
    {
        if (pf.coupled())
        {
            continue;
        }
        const label nBadFaces = countInvalid(pf, valid, first);
        if (nBadFaces)
        {
            FatalErrorInFunction
                << vf.name() << ' ' << problem.c_str() << " on " << nBadFaces
                << " of " << pf.size() << " faces of patch '"
                << pf.patch().name() << "' at time "
                << mesh.time().timeName() << ": " << pf[first]
                << " on face " << first << processor.c_str() << " at "
                << pf.patch().patch().faceCentres()[first]
                << exit(FatalError);
        }
    }
}


//- Stop unless every cell and patch value of vf is finite
template<class Type>
void checkFinite(const GeometricField<Type, fvPatchField, volMesh>& vf)
{
    checkFieldValues(vf, isFinite<Type>, "not finite");
}


//- Stop unless every cell and patch value of vf is finite and in
//  [lower, upper]; `range` names the interval in the message
inline void checkBounded
(
    const volScalarField& vf,
    const scalar lower,
    const scalar upper,
    const string& range
)
{
    checkFinite(vf);
    checkFieldValues
    (
        vf,
        [=](const scalar v) { return v >= lower && v <= upper; },
        "out of range " + range
    );
}


//- Stop unless vf has the dimensions `expected`; `units` says what they are
template<class Type>
void checkDimensions
(
    const GeometricField<Type, fvPatchField, volMesh>& vf,
    const dimensionSet& expected,
    const string& units
)
{
    if (vf.dimensions() != expected)
    {
        FatalErrorInFunction
            << "field " << vf.name() << " ("
            << (vf.instance()/vf.name()).c_str() << ") has dimensions "
            << vf.dimensions() << ", expected " << expected
            << " (" << units.c_str() << ")"
            << exit(FatalError);
    }
}

} // End namespace Foam

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

#endif

// ************************************************************************* //
