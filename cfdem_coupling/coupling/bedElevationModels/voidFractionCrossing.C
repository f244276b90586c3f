/*---------------------------------------------------------------------------*\
  nearbed: CFD-DEM bedload in laminar channels
\*---------------------------------------------------------------------------*/

#include "voidFractionCrossing.H"
#include "particleExchange.H"
#include "addToRunTimeSelectionTable.H"
#include "entryChecks.H"

#include <algorithm>

namespace Foam
{
    defineTypeNameAndDebug(voidFractionCrossing, 0);
    addToRunTimeSelectionTable(bedElevationModel, voidFractionCrossing, dictionary);
}


Foam::voidFractionCrossing::voidFractionCrossing
(
    const dictionary& dict,
    const volScalarField& voidfraction,
    const particleExchange& exchange
)
:
    voidfraction_(voidfraction),
    exchange_(exchange),
    solidFraction_
    (
        getChecked<scalar>
        (
            dict, "solidFraction", 0.3, [](scalar v) { return v > 0 && v < 1; },
            "in (0, 1) (the solid fraction whose crossing, going up, is the "
            "bed surface)"
        )
    ),
    columnWidth_
    (
        getChecked<scalar>
        (
            dict, "columnWidth", 2, isPositiveFinite,
            "finite and > 0 (the smallest column width in largest particle "
            "diameters)"
        )
    )
{
    nCol_[0] = nCol_[1] = 0;
    colWidth_[0] = colWidth_[1] = 0;
    findLayers();
}


void Foam::voidFractionCrossing::findLayers()
{
    const fvMesh& mesh = voidfraction_.mesh();
    const boundBox& dom = exchange_.domain();
    const scalar tol = 1e-9*dom.mag();

    // Unique centre elevations of every rank
    std::vector<double> mine;
    {
        std::vector<double> z(mesh.C().primitiveField().size());
        for (size_t c = 0; c < z.size(); ++c) z[c] = mesh.C()[c].z();
        std::sort(z.begin(), z.end());
        for (const double v : z)
        {
            if (mine.empty() || v - mine.back() > tol) mine.push_back(v);
        }
    }
    int n = mine.size(), nProcs;
    MPI_Comm_size(MPI_COMM_WORLD, &nProcs);
    std::vector<int> counts(nProcs), offsets(nProcs, 0);
    MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
    for (int r = 1; r < nProcs; ++r) offsets[r] = offsets[r-1] + counts[r-1];
    std::vector<double> all(offsets[nProcs-1] + counts[nProcs-1]);
    MPI_Allgatherv
    (
        mine.data(), n, MPI_DOUBLE, all.data(), counts.data(), offsets.data(),
        MPI_DOUBLE, MPI_COMM_WORLD
    );
    std::sort(all.begin(), all.end());
    std::vector<double> layers;
    for (const double v : all)
    {
        if (layers.empty() || v - layers.back() > tol) layers.push_back(v);
    }
    layerZ_ = scalarList(layers.begin(), layers.end());

    cellLayer_.setSize(mesh.nCells());
    forAll(cellLayer_, c)
    {
        const scalar z = mesh.C()[c].z();
        const label k =
            label(std::lower_bound(layers.begin(), layers.end(), z - tol) - layers.begin());
        cellLayer_[c] = k;
    }
}


void Foam::voidFractionCrossing::setColumns(const scalar diameter)
{
    const fvMesh& mesh = voidfraction_.mesh();
    const boundBox& dom = exchange_.domain();
    for (direction d = 0; d < 2; ++d)
    {
        const scalar len = dom.max()[d] - dom.min()[d];
        nCol_[d] = max(label(1), label(std::floor(len/(columnWidth_*diameter))));
        colWidth_[d] = len/nCol_[d];
    }
    cellColumn_.setSize(mesh.nCells());
    forAll(cellColumn_, c)
    {
        label idx[2];
        for (direction d = 0; d < 2; ++d)
        {
            const scalar s = (mesh.C()[c][d] - dom.min()[d])/colWidth_[d];
            idx[d] = min(nCol_[d] - 1, max(label(0), label(std::floor(s))));
        }
        cellColumn_[c] = idx[0] + nCol_[0]*idx[1];
    }
    zb_.setSize(nCol_[0]*nCol_[1], dom.min().z());
}


void Foam::voidFractionCrossing::update(const coupledParticles& particles)
{
    if (cellColumn_.empty())
    {
        scalar rMax = 0;
        forAll(particles.radius, i) rMax = max(rMax, particles.radius[i]);
        reduce(rMax, maxOp<scalar>());
        if (rMax <= 0)
        {
            FatalErrorInFunction
                << "bedElevation voidFractionCrossing: no particles to size "
                << "the columns from" << exit(FatalError);
        }
        setColumns(2*rMax);
    }

    const fvMesh& mesh = voidfraction_.mesh();
    const label nCol = nCol_[0]*nCol_[1];
    const label nLayer = layerZ_.size();
    std::vector<double> local(2*nCol*nLayer, 0.0), sums(2*nCol*nLayer);
    forAll(cellColumn_, c)
    {
        const label k = 2*(cellColumn_[c]*nLayer + cellLayer_[c]);
        local[k] += (1 - voidfraction_[c])*mesh.V()[c];
        local[k + 1] += mesh.V()[c];
    }
    MPI_Allreduce
    (
        local.data(), sums.data(), int(local.size()), MPI_DOUBLE, MPI_SUM,
        MPI_COMM_WORLD
    );

    const scalar t = solidFraction_;
    for (label col = 0; col < nCol; ++col)
    {
        auto phi = [&](const label k)
        {
            const double v = sums[2*(col*nLayer + k) + 1];
            return v > 0 ? sums[2*(col*nLayer + k)]/v : 0.0;
        };
        scalar z = exchange_.domain().min().z();
        for (label k = nLayer - 1; k >= 0; --k)
        {
            const scalar pk = phi(k);
            if (pk < t) continue;
            if (k + 1 < nLayer)
            {
                const scalar above = phi(k + 1);
                z = layerZ_[k] + (layerZ_[k+1] - layerZ_[k])*(pk - t)/(pk - above);
            }
            else
            {
                z = layerZ_[k];
            }
            break;
        }
        zb_[col] = z;
    }
}


void Foam::voidFractionCrossing::tent
(
    const direction dim,
    scalar x,
    label& i0,
    label& i1,
    scalar& w1
) const
{
    const label n = nCol_[dim];
    const scalar s = (x - exchange_.domain().min()[dim])/colWidth_[dim] - 0.5;
    const scalar fl = std::floor(s);
    if (exchange_.periodic(dim))
    {
        label base = label(fl) % n;
        if (base < 0) base += n;
        i0 = base;
        i1 = (i0 + 1 == n) ? 0 : i0 + 1;
        w1 = s - fl;
    }
    else if (s <= 0)
    {
        i0 = i1 = 0; w1 = 0;
    }
    else if (s >= n - 1)
    {
        i0 = i1 = n - 1; w1 = 0;
    }
    else
    {
        i0 = label(fl); i1 = i0 + 1; w1 = s - fl;
    }
}


Foam::scalar Foam::voidFractionCrossing::elevation(const scalar x, const scalar y) const
{
    label ix0, ix1, iy0, iy1;
    scalar wx, wy;
    tent(0, x, ix0, ix1, wx);
    tent(1, y, iy0, iy1, wy);
    return
        (1 - wy)*((1 - wx)*columnElevation(ix0, iy0) + wx*columnElevation(ix1, iy0))
      + wy*((1 - wx)*columnElevation(ix0, iy1) + wx*columnElevation(ix1, iy1));
}


void Foam::voidFractionCrossing::evaluate
(
    const coupledParticles& particles,
    const label i,
    scalar* value
) const
{
    value[0] = elevation(particles.position[i].x(), particles.position[i].y());
}


void Foam::voidFractionCrossing::describe(Ostream& os) const
{
    os  << "voidFractionCrossing (solid fraction " << solidFraction_
        << ", columns of at least " << columnWidth_ << " D_max, "
        << layerZ_.size() << " layers of cells)";
}

// ************************************************************************* //
