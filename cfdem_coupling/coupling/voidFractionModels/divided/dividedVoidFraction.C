/*---------------------------------------------------------------------------*\
  nearbed: CFD-DEM bedload in laminar channels
\*---------------------------------------------------------------------------*/

#include "dividedVoidFraction.H"
#include "particleLocator.H"
#include "particleExchange.H"
#include "addToRunTimeSelectionTable.H"
#include "mathematicalConstants.H"
#include "entryChecks.H"

namespace Foam
{
    defineTypeNameAndDebug(dividedVoidFraction, 0);
    addToRunTimeSelectionTable(voidFractionModel, dividedVoidFraction, dictionary);
}


Foam::dividedVoidFraction::dividedVoidFraction
(
    const dictionary& dict,
    const particleLocator& locator,
    const particleExchange& exchange
)
:
    voidFractionModel(locator, exchange),
    nShells_
    (
        getWhole
        (
            dict, "nShells", 3, 1, 100,
            "a whole number in [1, 100] (the shells of equal volume a "
            "particle is cut into)"
        )
    ),
    nDirections_
    (
        getWhole
        (
            dict, "nDirections", 20, 2, 1000,
            "a whole number in [2, 1000] (the parts of each shell)"
        )
    ),
    caps_(false)
{
    // caps needs box cells at least a particle wide; the particles are not
    // known yet: the width is checked against each particle (splitCaps)
    const word method(dict.getOrDefault<word>("parts", "auto"));
    if (method != "auto" && method != "caps" && method != "points")
    {
        FatalIOErrorInFunction(dict)
            << "entry 'parts': expected caps | points, got " << method
            << exit(FatalIOError);
    }
    const fvMesh& mesh = locator.mesh();
    const bool boxes = boxCells(0);
    if (method == "caps" && !boxes)
    {
        FatalIOErrorInFunction(dict)
            << "entry 'parts' caps needs cells that are axis-aligned boxes"
            << exit(FatalIOError);
    }
    caps_ = method != "points" && boxes;
    if (caps_)
    {
        cellBox_.setSize(mesh.nCells());
        const labelListList& cellPoints = mesh.cellPoints();
        forAll(cellBox_, c)
        {
            boundBox bb;
            for (const label pt : cellPoints[c]) bb.add(mesh.points()[pt]);
            cellBox_[c] = bb;
        }
    }

    checkEntry
    (
        dict, "nDirections", nDirections_, [](label n) { return n % 2 == 0; },
        "even (the directions come in antipodal pairs)"
    );

    using constant::mathematical::pi;
    const scalar golden = pi*(3 - std::sqrt(5.0));
    const label half = nDirections_/2;
    unitPoints_.setSize(nShells_*nDirections_);
    label n = 0;
    for (label k = 0; k < nShells_; ++k)
    {
        const scalar r = std::cbrt((k + 0.5)/nShells_);
        for (label j = 0; j < half; ++j)
        {
            // Fibonacci spiral over the upper hemisphere, cos(theta) in (0,1)
            const scalar z = (j + 0.5)/half;
            const scalar rho = std::sqrt(1 - z*z);
            const scalar phi = golden*(j + k);
            const vector d(rho*std::cos(phi), rho*std::sin(phi), z);
            unitPoints_[n++] = r*d;
            unitPoints_[n++] = -r*d;
        }
    }
}


bool Foam::dividedVoidFraction::boxCells(const scalar width) const
{
    // Every face normal along an axis, every cell's volume its bounding
    // box's, and every cell at least width wide
    const fvMesh& mesh = locator_.mesh();
    bool boxes = true;
    const vectorField& Sf = mesh.faceAreas();
    forAll(Sf, f)
    {
        const vector n = Sf[f]/mag(Sf[f]);
        label axes = 0;
        for (direction d = 0; d < 3; ++d) axes += mag(n[d]) > 1e-12;
        if (axes != 1) { boxes = false; break; }
    }
    const labelListList& cellPoints = mesh.cellPoints();
    forAll(cellPoints, c)
    {
        if (!boxes) break;
        boundBox bb;
        for (const label pt : cellPoints[c]) bb.add(mesh.points()[pt]);
        boxes =
            mag(bb.volume() - mesh.cellVolumes()[c]) <= 1e-9*bb.volume()
         && cmptMin(bb.span()) >= width;
    }
    reduce(boxes, andOp<bool>());
    return boxes;
}


void Foam::dividedVoidFraction::split
(
    const coupledParticles& particles,
    const label i,
    parts& p
) const
{
    if (caps_) splitCaps(particles, i, p);
    else splitPoints(particles, i, p);
}


void Foam::dividedVoidFraction::addPart
(
    const point& at,
    const label home,
    const bool local,
    const scalar w,
    parts& p,
    scalar& inHome
) const
{
    if (local)
    {
        const label c = locator_.findCell(at, home);
        if (c >= 0 && c != home) p.addLocal(c, w);
        else inHome += w;
        return;
    }
    const point wrapped(exchange_.wrap(at));
    const label r = exchange_.owner(wrapped);
    if (r < 0)
    {
        inHome += w;                     // beyond a wall
    }
    else if (r == Pstream::myProcNo())
    {
        const label c = locator_.findCell(wrapped, wrapped == at ? home : -1);
        if (c >= 0 && c != home) p.addLocal(c, w);
        else inHome += w;
    }
    else
    {
        p.rank.append(r);
        p.at.append(wrapped);
        p.remoteWeight.append(w);
    }
}


void Foam::dividedVoidFraction::splitCaps
(
    const coupledParticles& particles,
    const label i,
    parts& p
) const
{
    p.clear();
    const label home = particles.cell[i];
    const point& x = particles.position[i];
    const scalar R = particles.radius[i];
    const boundBox& box = cellBox_[home];

    // Per axis the slabs below, in and above the home cell: share and a
    // coordinate inside the slab's part of the sphere
    scalar share[3][3], at[3][3];
    bool cut = false;
    for (direction d = 0; d < 3; ++d)
    {
        const scalar lo = box.min()[d], hi = box.max()[d];
        if (hi - lo < R)
        {
            splitPoints(particles, i, p);    // a neighbour may not hold its slab
            return;
        }
        auto below = [R](const scalar t) { return shareBelow(t, R); };
        share[d][0] = below(lo - x[d]);
        share[d][2] = 1 - below(hi - x[d]);
        share[d][1] = 1 - share[d][0] - share[d][2];
        at[d][0] = 0.5*(x[d] - R + lo);
        at[d][2] = 0.5*(hi + x[d] + R);
        at[d][1] = 0.5*(max(lo, x[d] - R) + min(hi, x[d] + R));
        cut = cut || share[d][0] > 0 || share[d][2] > 0;
    }
    if (!cut)
    {
        p.cell.append(home);
        p.weight.append(1);
        return;
    }

    const bool local = exchange_.ballInside(x, R);
    scalar inHome = 0;
    for (label a = 0; a < 3; ++a)
    {
        if (share[0][a] <= 0) continue;
        for (label b = 0; b < 3; ++b)
        {
            if (share[1][b] <= 0) continue;
            for (label c = 0; c < 3; ++c)
            {
                if (share[2][c] <= 0) continue;
                const scalar w = share[0][a]*share[1][b]*share[2][c];
                if (a == 1 && b == 1 && c == 1)
                {
                    inHome += w;
                    continue;
                }
                addPart(point(at[0][a], at[1][b], at[2][c]), home, local, w, p, inHome);
            }
        }
    }
    if (inHome > 0) p.addLocal(home, inHome);
}


void Foam::dividedVoidFraction::splitPoints
(
    const coupledParticles& particles,
    const label i,
    parts& p
) const
{
    p.clear();
    const label home = particles.cell[i];
    const point& centre = particles.position[i];
    const scalar R = particles.radius[i];

    // The faces of the home cell that cut the sphere; none: it is whole
    const particleLocator::plane* cutting[maxCuttingPlanes_];
    label nCutting = 0;
    for (auto pl = locator_.begin(home); pl != locator_.end(home); ++pl)
    {
        if (pl->beyond(centre) > -R)
        {
            if (nCutting == maxCuttingPlanes_)
            {
                nCutting = -1;           // a cell with more: test every face
                break;
            }
            cutting[nCutting++] = pl;
        }
    }
    if (nCutting == 0)
    {
        p.cell.append(home);
        p.weight.append(1);
        return;
    }

    const label me = Pstream::myProcNo();
    const bool local = exchange_.ballInside(centre, R);
    const scalar w = 1.0/unitPoints_.size();

    // Cells the parts that leave the home cell are looked for in first: the
    // face neighbours behind the cutting faces, then those found so far
    label candidate[maxCuttingPlanes_];
    label nCandidate = 0;
    for (label k = 0; k < nCutting; ++k)
    {
        if (cutting[k]->next >= 0) candidate[nCandidate++] = cutting[k]->next;
    }

    scalar inHome = 0;
    for (const vector& u : unitPoints_)
    {
        const point at(centre + R*u);

        // In the home cell unless beyond one of the cutting faces
        bool out = false;
        scalar s;
        if (nCutting > 0)
        {
            for (label k = 0; k < nCutting && !out; ++k)
            {
                out = cutting[k]->leaves(at, s);
            }
        }
        else
        {
            out = !locator_.inCell(at, home);
        }
        if (!out)
        {
            inHome += w;
            continue;
        }

        if (local)
        {
            label c = -1;
            for (label k = 0; k < nCandidate && c < 0; ++k)
            {
                if (locator_.inCell(at, candidate[k])) c = candidate[k];
            }
            if (c < 0) c = locator_.findCell(at, home);
            if (c >= 0 && c != home) p.addLocal(c, w);
            else inHome += w;
            continue;
        }

        const point wrapped(exchange_.wrap(at));
        const label r = exchange_.owner(wrapped);
        if (r < 0)
        {
            inHome += w;                 // beyond a wall
        }
        else if (r == me)
        {
            const label c = locator_.findCell(wrapped, wrapped == at ? home : -1);
            if (c >= 0 && c != home) p.addLocal(c, w);
            else inHome += w;
        }
        else
        {
            p.rank.append(r);
            p.at.append(wrapped);
            p.remoteWeight.append(w);
        }
    }
    if (inHome > 0) p.addLocal(home, inHome);
}


void Foam::dividedVoidFraction::describe(Ostream& os) const
{
    if (caps_)
    {
        os  << "divided (caps: shares of the spherical caps cut by the box "
            << "cells' faces)";
    }
    else
    {
        os  << "divided (points: " << nShells_ << " shells x " << nDirections_
            << " directions = " << unitPoints_.size() << " parts)";
    }
}

// ************************************************************************* //
