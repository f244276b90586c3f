/*---------------------------------------------------------------------------*\
  nearbed: CFD-DEM bedload in laminar channels

Class
    Foam::particleInterpolation

Description
    Interpolation of cell fields to the particle centres, with the weights
    computed once per coupling step for every field:

      - cell:      the value of the particle's cell.
      - shares:    the mean of the values of the cells the particle's volume
                   went to in the last deposit, weighted by its shares
                   (particleShares, through the filter when there is one):
                   what a particle reads is what it gives, so that its drag
                   can be moved to its cells' own velocities without a
                   momentum error (solidVolume::ownCellDrag). The parts in
                   other ranks' cells are read there (an exchange per field).
      - cellPoint: linear in the tetrahedron of the cell's face-centre
                   decomposition that holds the centre: cell centre, face
                   centre and two consecutive points of the face. A point's
                   value is the inverse-distance mean of the cells around it,
                   or, on a wall (a boundary patch that is not coupled), of
                   the patch faces around it; a face centre's value is the
                   mean of the face's points. Continuous across faces, exact
                   for linear fields.

    Why not OpenFOAM's own cellPoint interpolation: it splits the faces at a
    base point that the decomposition into processors chooses
    (tetBasePtIs), and its point values (volPointInterpolation, v1912) are
    not the same on the copies of a point where two periodic directions
    meet when one of them is split between processors; either makes the
    particles' fluid velocity change with the number of ranks by the
    interpolation error. Here the split is geometric and a point's sums are
    combined over all its copies (syncTools), so the result does not depend
    on the decomposition beyond round-off.

SourceFiles
    particleInterpolation.C

\*---------------------------------------------------------------------------*/

#ifndef particleInterpolation_H
#define particleInterpolation_H

#include "volFields.H"
#include "pointFields.H"
#include "emptyFvPatch.H"
#include "coupledParticles.H"
#include "particleShares.H"

namespace Foam
{

class particleInterpolation
{
    const fvMesh& mesh_;

    const bool cellPoint_;
    const bool shares_;

    //- The shares of the deposit (for shares)
    const particleShares& particleShares_;

    //- Point values as weighted sums, weights normalised over every copy of
    //  the point (processor and periodic), fixed with the mesh: of cells for
    //  inner points, of wall faces (patch, face) for points on walls
    labelList pointStart_;
    labelList sourceCell_;
    labelList sourcePatch_;
    scalarList sourceWeight_;

    void setPointWeights();

    //- Per particle: the face and two points of its tetrahedron, and the
    //  weights of cell centre, face centre and the two points
    DynamicList<label> face_;
    DynamicList<label> pointA_;
    DynamicList<label> pointB_;
    DynamicList<FixedList<scalar, 4>> weight_;

public:

    //- scheme: cell | cellPoint | shares
    particleInterpolation
    (
        const fvMesh& mesh,
        const word& scheme,
        const particleShares& shares
    );

    //- The schemes, for the messages
    static const wordList schemes;

    bool usesPoints() const { return cellPoint_; }
    bool usesShares() const { return shares_; }

    //- Weights for every particle (once per coupling step), from particle
    //  'from' on: those before keep the weights of an earlier update (the
    //  static particles, whose positions do not change)
    void update(const coupledParticles& particles, const label from = 0);

    //- What interpolate() needs of a cell field besides its cell values:
    //  its point values (cellPoint), the sums over each particle's parts in
    //  other ranks' cells (shares: collective), nothing (cell)
    template<class Type>
    tmp<Field<Type>> support
    (
        const GeometricField<Type, fvPatchField, volMesh>& vf
    ) const;

    //- The field at particle i (support: of the same field)
    template<class Type>
    Type interpolate
    (
        const GeometricField<Type, fvPatchField, volMesh>& vf,
        const Field<Type>& support,
        const coupledParticles& particles,
        const label i
    ) const;
};

} // End namespace Foam


// * * * * * * * * * * * * * * * * Templates * * * * * * * * * * * * * * * * //

#include "syncTools.H"

template<class Type>
Foam::tmp<Foam::Field<Type>> Foam::particleInterpolation::support
(
    const GeometricField<Type, fvPatchField, volMesh>& vf
) const
{
    if (shares_) return particleShares_.remote(vf.primitiveField());
    if (!cellPoint_) return tmp<Field<Type>>::New();

    tmp<Field<Type>> tvalues(new Field<Type>(mesh_.nPoints(), Zero));
    Field<Type>& values = tvalues.ref();
    forAll(values, p)
    {
        for (label k = pointStart_[p]; k < pointStart_[p+1]; ++k)
        {
            const Type& v = sourcePatch_[k] < 0
              ? vf[sourceCell_[k]]
              : vf.boundaryField()[sourcePatch_[k]][sourceCell_[k]];
            values[p] += sourceWeight_[k]*v;
        }
    }

    // Every copy of a point (processor and periodic) gets the sum of all
    syncTools::syncPointList(mesh_, values, plusEqOp<Type>(), Type(Zero));
    return tvalues;
}


template<class Type>
Type Foam::particleInterpolation::interpolate
(
    const GeometricField<Type, fvPatchField, volMesh>& vf,
    const Field<Type>& support,
    const coupledParticles& particles,
    const label i
) const
{
    if (shares_) return particleShares_.local(vf.primitiveField(), i) + support[i];
    const label c = particles.cell[i];
    if (!cellPoint_) return vf[c];
    const Field<Type>& pointValues = support;

    const face& f = mesh_.faces()[face_[i]];
    Type faceValue = Zero;
    for (const label p : f) faceValue += pointValues[p];
    faceValue /= f.size();

    const FixedList<scalar, 4>& w = weight_[i];
    return
        w[0]*vf[c] + w[1]*faceValue
      + w[2]*pointValues[pointA_[i]] + w[3]*pointValues[pointB_[i]];
}

#endif
