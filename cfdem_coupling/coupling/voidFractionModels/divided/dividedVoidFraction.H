/*---------------------------------------------------------------------------*\
  nearbed: CFD-DEM bedload in laminar channels

Class
    Foam::dividedVoidFraction

Description
    The sphere's volume shared among the cells it overlaps (on this rank or
    another), with one of two methods (entry parts):

    caps (the default where every cell is an axis-aligned box at least a
    particle diameter wide, as in the channel meshes): along each axis the
    sphere is split by the home cell's two face planes into at most three
    slabs, whose shares are exact spherical-cap fractions,
        F(t) = (R + t)^2 (2R - t)/(4 R^3)   (volume below a plane at t),
    and the share of the cell at offset (i, j, k) is the product of the
    three slab shares. Exact wherever one face cuts the sphere, a product
    at edges and corners; the shares sum to one exactly and change smoothly
    as the particle moves.

    points (any mesh): the sphere cut into equal-volume parts, each going to
    the cell its representative point lies in.

    Parts: nShells spherical shells of equal volume, each cut into
    nDirections sectors; the point of a sector is at the shell's mid-volume
    radius R ((k + 1/2)/nShells)^(1/3), k = 0 .. nShells-1, in one of
    nDirections directions: a Fibonacci spiral over a hemisphere and its
    antipodes (so the points' centroid is the sphere's centre), turned by
    the golden angle from one shell to the next (so that their projections
    on any axis spread, and the share of a cell changes in small steps as
    a face sweeps through the sphere). All parts weigh
    1/(nShells nDirections).

    A sphere that lies wholly in its centre's cell (every face plane at
    least R away) is not cut: most particles cost one distance test per
    face. A part beyond a wall (a contact overlap) goes to the centre's
    cell, so no volume is lost.

    \verbatim
        voidFraction    divided;
        dividedCoeffs
        {
            parts           caps;   // caps | points; default caps where the
                                    // mesh allows it, else points
            nShells         3;      // points: default 3
            nDirections     20;     // points: even; default 20
        }
    \endverbatim

\*---------------------------------------------------------------------------*/

#ifndef dividedVoidFraction_H
#define dividedVoidFraction_H

#include "voidFractionModel.H"
#include "boundBox.H"

namespace Foam
{

class dividedVoidFraction
:
    public voidFractionModel
{
    label nShells_;
    label nDirections_;

    //- Points of the parts for a unit sphere at the origin
    List<vector> unitPoints_;

    //- Cutting faces tested one by one (more: every face of the cell)
    static const label maxCuttingPlanes_ = 8;

    //- Shares from spherical caps (box cells)
    bool caps_;

    //- Bounds of every cell (caps)
    List<boundBox> cellBox_;

    //- Whether every cell is an axis-aligned box at least width wide
    bool boxCells(const scalar width) const;

    void splitCaps(const coupledParticles&, const label i, parts&) const;
    void splitPoints(const coupledParticles&, const label i, parts&) const;

    //- A share of particle i at point at, which lies in the cell of home
    //  or beyond it (found from home), on this rank or another
    void addPart
    (
        const point& at,
        const label home,
        const bool local,
        const scalar w,
        parts& p,
        scalar& inHome
    ) const;

public:

    TypeName("divided");

    dividedVoidFraction
    (
        const dictionary& dict,
        const particleLocator& locator,
        const particleExchange& exchange
    );

    //- The part points of a unit sphere (for tests and plots)
    const List<vector>& unitPoints() const { return unitPoints_; }

    //- The share of a sphere of radius R below a plane at t from its
    //  centre: the spherical cap F(t) = (R + t)^2 (2R - t)/(4 R^3)
    static scalar shareBelow(const scalar t, const scalar R)
    {
        if (t <= -R) return 0;
        if (t >= R) return 1;
        return (R + t)*(R + t)*(2*R - t)/(4*R*R*R);
    }

    virtual void split
    (
        const coupledParticles& particles,
        const label i,
        parts& p
    ) const;

    virtual void describe(Ostream& os) const;
};

} // End namespace Foam

#endif
