/*---------------------------------------------------------------------------*\
  nearbed: CFD-DEM bedload in laminar channels
\*---------------------------------------------------------------------------*/

#include "solidVolume.H"
#include "sparseExchange.H"
#include "fvMesh.H"
#include "zeroGradientFvPatchFields.H"

// * * * * * * * * * * * * * * Static Data Members * * * * * * * * * * * * * //

namespace
{

// Conservation of the particle volume in the field is exact up to round-off;
// beyond this relative error it is a failure
const Foam::scalar kVolumeTolerance = 1e-9;

// Iterations of the spreading of solid volume above 1 - voidfractionMin
const Foam::label kSpreadIterations = 200;

// Record of a particle part sent to another rank:
// point[3], volume, drag[3], drag coefficient, volume x velocity[3]
const int kPartWidth = 11;

} // End anonymous namespace


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::solidVolume::solidVolume
(
    const fvMesh& mesh,
    const particleLocator& locator,
    const voidFractionModel& model,
    particleExchange& exchange,
    const scalar voidfractionMin,
    const particleFilter& filter,
    const bool ddtVoidfraction
)
:
    mesh_(mesh),
    locator_(locator),
    model_(model),
    exchange_(exchange),
    voidfractionMin_(voidfractionMin),
    filter_(filter),
    ddtVoidfraction_(ddtVoidfraction),
    volume_(mesh.nCells(), Zero),
    drag_(mesh.nCells(), Zero),
    dragCoeff_(mesh.nCells(), Zero),
    momentum_(mesh.nCells(), Zero),
    shares_(exchange),
    readCoeff_(mesh.nCells(), Zero),
    readDrag_(mesh.nCells(), Zero)
{}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

void Foam::solidVolume::deposit(const coupledParticles& particles)
{
    volume_ = Zero;
    drag_ = Zero;
    dragCoeff_ = Zero;
    momentum_ = Zero;

    shares_.clear();
    nearbed::sparseExchange::buffers send;
    voidFractionModel::parts moving;
    // the static particles' parts, split once
    const label nStatic = exchange_.nStatic();
    if (staticParts_.size() != nStatic)
    {
        staticParts_.setSize(nStatic);
        for (label i = 0; i < nStatic; ++i)
        {
            model_.split(particles, i, staticParts_[i]);
        }
    }
    forAll(particles.tag, i)
    {
        if (i >= nStatic) model_.split(particles, i, moving);
        const voidFractionModel::parts& parts =
            i < nStatic ? staticParts_[i] : moving;
        shares_.add(parts);
        const scalar V = particles.volume(i);
        const vector& F = particles.drag[i];
        const scalar b = particles.dragCoeff[i];
        const vector m = V*particles.velocity[i];
        forAll(parts.cell, k)
        {
            const label c = parts.cell[k];
            const scalar w = parts.weight[k];
            volume_[c] += w*V;
            drag_[c] += w*F;
            dragCoeff_[c] += w*b;
            momentum_[c] += w*m;
        }
        forAll(parts.rank, k)
        {
            const scalar w = parts.remoteWeight[k];
            const point& at = parts.at[k];
            const double rec[kPartWidth] =
            {
                at.x(), at.y(), at.z(), w*V, w*F.x(), w*F.y(), w*F.z(), w*b,
                w*m.x(), w*m.y(), w*m.z()
            };
            std::vector<double>& buf = send[parts.rank[k]];
            buf.insert(buf.end(), rec, rec + kPartWidth);
        }
    }

    const nearbed::sparseExchange::buffers recv = exchange_.exchange(send);
    for (const auto& from : recv)
    {
        const std::vector<double>& b = from.second;
        for (size_t k = 0; k + kPartWidth <= b.size(); k += kPartWidth)
        {
            const double* rec = &b[k];
            const label c = locator_.findCell(point(rec[0], rec[1], rec[2]), -1);
            if (c < 0)
            {
                FatalErrorInFunction
                    << "A part of a particle at " << point(rec[0], rec[1], rec[2])
                    << " is in this processor's box but in none of its cells"
                    << abort(FatalError);
            }
            shares_.received(from.first, c);
            volume_[c] += rec[3];
            drag_[c] += vector(rec[4], rec[5], rec[6]);
            dragCoeff_[c] += rec[7];
            momentum_[c] += vector(rec[8], rec[9], rec[10]);
        }
    }
}


Foam::label Foam::solidVolume::limitSolidFraction()
{
    const scalarField& V = mesh_.V();
    const scalar keep = 1 - voidfractionMin_;

    // Nothing to spread in most steps: one pass and a reduction
    label over = 0;
    forAll(V, c)
    {
        if (volume_[c] > keep*V[c]) ++over;
    }
    reduce(over, sumOp<label>());
    const label clamped = over;
    if (!over) return clamped;

    const scalarField cap(keep*V);
    volScalarField room
    (
        IOobject("nearbed:room", mesh_.time().timeName(), mesh_),
        mesh_, dimensionedScalar(dimVolume, Zero), "zeroGradient"
    );
    volScalarField share
    (
        IOobject("nearbed:share", mesh_.time().timeName(), mesh_),
        mesh_, dimensionedScalar(dimless, Zero), "zeroGradient"
    );

    for (label iter = 0; iter < kSpreadIterations; ++iter)
    {
        over = 0;
        forAll(V, c)
        {
            if (volume_[c] > cap[c]) ++over;
            room[c] = max(scalar(0), cap[c] - volume_[c]);
        }
        reduce(over, sumOp<label>());
        if (!over) break;

        room.correctBoundaryConditions();

        // Rooms of the face neighbours, then each over-full cell's share
        scalarField nbrRoom(V.size(), Zero);
        const labelUList& own = mesh_.owner();
        const labelUList& nei = mesh_.neighbour();
        forAll(own, f)
        {
            nbrRoom[own[f]] += room[nei[f]];
            nbrRoom[nei[f]] += room[own[f]];
        }
        forAll(room.boundaryField(), patchi)
        {
            const fvPatchScalarField& rp = room.boundaryField()[patchi];
            if (!rp.coupled()) continue;
            const scalarField rn(rp.patchNeighbourField());
            const labelUList& fc = rp.patch().faceCells();
            forAll(fc, k) nbrRoom[fc[k]] += rn[k];
        }
        forAll(V, c)
        {
            const scalar excess = volume_[c] - cap[c];
            share[c] = (excess > 0 && nbrRoom[c] > 0) ? min(scalar(1), excess/nbrRoom[c]) : 0;
        }
        share.correctBoundaryConditions();

        // Face transfers share_from room_to, the same numbers on both sides
        scalarField delta(V.size(), Zero);
        forAll(own, f)
        {
            const scalar t = share[own[f]]*room[nei[f]] - share[nei[f]]*room[own[f]];
            delta[own[f]] -= t;
            delta[nei[f]] += t;
        }
        forAll(share.boundaryField(), patchi)
        {
            const fvPatchScalarField& sp = share.boundaryField()[patchi];
            if (!sp.coupled()) continue;
            const scalarField sn(sp.patchNeighbourField());
            const scalarField rn(room.boundaryField()[patchi].patchNeighbourField());
            const labelUList& fc = sp.patch().faceCells();
            forAll(fc, k)
            {
                delta[fc[k]] += sn[k]*room[fc[k]] - share[fc[k]]*rn[k];
            }
        }
        volume_ += delta;

        if (iter == kSpreadIterations - 1)
        {
            FatalErrorInFunction
                << over << " cells still have a solid fraction above 1 - "
                << "voidfractionMin = " << 1 - voidfractionMin_ << " after "
                << kSpreadIterations << " spreading iterations: the particles "
                << "overlap more than the cells around them can hold"
                << exit(FatalError);
        }
    }
    return clamped;
}


void Foam::solidVolume::filter(const bool report)
{
    if (!filter_.active()) return;

    scalar before = sum(volume_);
    reduce(before, sumOp<scalar>());

    // One pass for the four: packed into the components of a tensor (the
    // filter acts on each component alike)
    tensorField packed(volume_.size());
    forAll(packed, c)
    {
        const vector& F = drag_[c];
        const vector& m = momentum_[c];
        packed[c] = tensor
        (
            volume_[c], dragCoeff_[c], 0, F.x(), F.y(), F.z(), m.x(), m.y(), m.z()
        );
    }
    filter_.filterTotals(packed);
    forAll(packed, c)
    {
        const tensor& t = packed[c];
        volume_[c] = t.xx();
        dragCoeff_[c] = t.xy();
        drag_[c] = vector(t.yx(), t.yy(), t.yz());
        momentum_[c] = vector(t.zx(), t.zy(), t.zz());
    }

    scalar after = sum(volume_);
    reduce(after, sumOp<scalar>());
    if (report)
    {
        Info<< "    filter: " << filter_.nSub() << " diffusion sub-steps over "
            << filter_.sigma() << " m, solid volume " << before
            << " m^3 before, " << after << " m^3 after" << endl;
    }
}


void Foam::solidVolume::readTotals
(
    const UList<scalar>& k,
    const UList<vector>& u
)
{
    // k and k u in the components of a tensor: one exchange and one filter
    // pass for both (as filter() does for the deposit)
    tensorField perParticle(k.size());
    forAll(perParticle, i)
    {
        const vector ku = k[i]*u[i];
        perParticle[i] = tensor(k[i], 0, 0, ku.x(), ku.y(), ku.z(), 0, 0, 0);
    }
    tensorField totals(mesh_.nCells());
    shares_.depositTotals(perParticle, totals);
    filter_.filterTotals(totals);
    forAll(totals, c)
    {
        const tensor& t = totals[c];
        readCoeff_[c] = t.xx();
        readDrag_[c] = vector(t.yx(), t.yy(), t.yz());
    }
}


Foam::tmp<Foam::vectorField> Foam::solidVolume::ownCellDrag
(
    const volVectorField& U
) const
{
    return readCoeff_*U.primitiveField() - readDrag_;
}


Foam::scalar Foam::solidVolume::setVoidFraction
(
    volScalarField& voidfraction,
    const coupledParticles& particles
) const
{
    const scalarField& V = mesh_.V();
    voidfraction.primitiveFieldRef() = 1 - volume_/V;
    voidfraction.correctBoundaryConditions();
    if (!ddtVoidfraction_)
    {
        voidfraction.oldTime() == voidfraction;
    }

    scalar inField = sum(volume_);
    scalar ofParticles = 0;
    forAll(particles.radius, i) ofParticles += particles.volume(i);
    reduce(inField, sumOp<scalar>());
    reduce(ofParticles, sumOp<scalar>());
    const scalar err =
        ofParticles > 0 ? mag(inField - ofParticles)/ofParticles : mag(inField);
    if (err > kVolumeTolerance)
    {
        FatalErrorInFunction
            << "The solid volume in the cells, " << inField << " m^3, is not "
            << "the particles' volume " << ofParticles << " m^3 (relative "
            << "difference " << err << ")" << exit(FatalError);
    }
    return err;
}


// ************************************************************************* //
