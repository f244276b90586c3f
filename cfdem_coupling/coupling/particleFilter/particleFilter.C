/*---------------------------------------------------------------------------*\
  nearbed: CFD-DEM bedload in laminar channels
\*---------------------------------------------------------------------------*/

#include "particleFilter.H"
#include "boundBox.H"
#include "messageNumbers.H"
#include "cyclicFvPatch.H"

// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::particleFilter::particleFilter(const fvMesh& mesh, const vector& widths)
:
    mesh_(mesh),
    widths_(widths),
    coupledFlux_{false, false, false},
    wallFlux_{false, false, false},
    nSub_{0, 0, 0},
    sigma_(Zero),
    smallestKernel_(GREAT)
{}


// * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

Foam::direction Foam::particleFilter::axis(const vector& n)
{
    direction d = 0;
    for (direction i = 1; i < vector::nComponents; ++i)
    {
        if (mag(n[i]) > mag(n[d])) d = i;
    }
    return d;
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

void Foam::particleFilter::scale(const scalar dMax)
{
    if (coeff_.valid() || !active()) return;
    sigma_ = dMax*widths_;

    // The kernel is the filter's only where it is wider than the cells: a
    // cell spreads what it holds over its own width whatever the filter.
    // What shares a grain's volume is the cell widened by the Gaussian: per
    // axis the variance h^2/12 + sigma^2, of the width sqrt(h^2 + 12 sigma^2).
    // Below sigma = h/2 the cell's part h^2/12 is more than a third of the
    // filter's
    vector largest(Zero);
    smallestKernel_ = GREAT;
    const pointField& pts = mesh_.points();
    for (const labelList& cp : mesh_.cellPoints())
    {
        const vector h = boundBox(pts, cp, false).span();
        largest = max(largest, h);
        scalar kernel = 1;
        for (direction d = 0; d < vector::nComponents; ++d)
        {
            kernel *= std::sqrt(sqr(h[d]) + 12*sqr(sigma_[d]));
        }
        smallestKernel_ = min(smallestKernel_, kernel);
    }
    reduce(largest, maxOp<vector>());
    reduce(smallestKernel_, minOp<scalar>());
    for (direction d = 0; d < vector::nComponents; ++d)
    {
        if (widths_[d] > 0 && sigma_[d] < 0.5*largest[d])
        {
            WarningInFunction
                << "the filter's standard deviation along "
                << vector::componentNames[d] << ", " << nearbed::g6(sigma_[d]).c_str()
                << " m, is below half the largest cell's width "
                << nearbed::g6(largest[d]).c_str() << " m: there the cells, not the filter, set "
                << "the kernel (its variance is the cell's h^2/12 and the filter's sigma^2: "
                << "docs/coupling.md, \"The particle filter\")" << endl;
        }
    }
    const vector halfVariance = 0.5*cmptMultiply(sigma_, sigma_);

    // D T along the face normal n: n . Sigma n / 2 for a diagonal Sigma
    const surfaceVectorField n(mesh_.Sf()/mesh_.magSf());
    coeff_.reset
    (
        new surfaceScalarField
        (
            IOobject("nearbed:filterCoeff", mesh_.time().timeName(), mesh_),
            mesh_.magSf()*mesh_.deltaCoeffs()
           *(cmptMultiply(n, n) & halfVariance)
        )
    );
    const surfaceScalarField& c = coeff_();

    // Per axis, sub-steps that keep every cell's diagonal at least 1/2: the
    // sum of its coefficients of faces normal to the axis (walls included)
    // times 1/nSub at most V/2
    const scalarField& V = mesh_.V();
    const labelUList& own = mesh_.owner();
    const labelUList& nei = mesh_.neighbour();
    const vectorField& Sf = mesh_.Sf().primitiveField();
    List<direction> faceAxis(own.size());
    forAll(own, f) faceAxis[f] = axis(Sf[f]);
    List<scalarField> sumCoeff(3, scalarField(V.size(), Zero));
    forAll(own, f)
    {
        sumCoeff[faceAxis[f]][own[f]] += c[f];
        sumCoeff[faceAxis[f]][nei[f]] += c[f];
    }
    forAll(c.boundaryField(), patchi)
    {
        const fvPatch& fp = mesh_.boundary()[patchi];
        const labelUList& fc = fp.faceCells();
        const vectorField& pSf = fp.Sf();
        forAll(fc, k) sumCoeff[axis(pSf[k])][fc[k]] += c.boundaryField()[patchi][k];
    }
    scalar share[3];
    for (direction d = 0; d < 3; ++d)
    {
        scalar most = 0;
        forAll(V, ci) most = max(most, 2*sumCoeff[d][ci]/V[ci]);
        reduce(most, maxOp<scalar>());
        nSub_[d] = most > 0 ? max(label(1), label(std::ceil(most))) : 0;
        share[d] = nSub_[d] > 0 ? 1.0/nSub_[d] : 0;
    }

    DynamicList<label> a[3], b[3];
    DynamicList<scalar> coeff[3];
    forAll(own, f)
    {
        if (c[f] <= 0) continue;
        const direction d = faceAxis[f];
        a[d].append(own[f]);
        b[d].append(nei[f]);
        coeff[d].append(share[d]*c[f]);
    }
    DynamicList<label> patches[3];
    bool coupled[3] = {false, false, false}, walls[3] = {false, false, false};
    forAll(c.boundaryField(), patchi)
    {
        const scalarField& cp = c.boundaryField()[patchi];
        if (cp.empty() || max(cp) <= 0) continue;
        const fvPatch& fp = mesh_.boundary()[patchi];
        // a patch is planar (the channel's blocks): its first face's axis
        const direction d = axis(fp.Sf()[0]);
        const cyclicFvPatch* cyc = isA<cyclicFvPatch>(fp);
        if (cyc && cyc->parallel())
        {
            // a translational cyclic face joins two cells as an internal
            // face does: the pair once, from the owner side
            if (!cyc->owner()) continue;
            const labelUList& mine = fp.faceCells();
            const labelUList& theirs = cyc->neighbFvPatch().faceCells();
            forAll(cp, k)
            {
                if (cp[k] <= 0) continue;
                a[d].append(mine[k]);
                b[d].append(theirs[k]);
                coeff[d].append(share[d]*cp[k]);
            }
            continue;
        }
        patches[d].append(patchi);
        (fp.coupled() ? coupled[d] : walls[d]) = true;
    }
    for (direction d = 0; d < 3; ++d)
    {
        pairA_[d].transfer(a[d]);
        pairB_[d].transfer(b[d]);
        pairCoeff_[d].transfer(coeff[d]);
        patchFlux_[d].transfer(patches[d]);
        coupledFlux_[d] = returnReduce(coupled[d], orOp<bool>());
        wallFlux_[d] = returnReduce(walls[d], orOp<bool>());
    }
}


void Foam::particleFilter::describe(Ostream& os) const
{
    if (!active())
    {
        os << "none";
        return;
    }
    os << "Gaussian of standard deviation " << widths_.x() << " x "
       << widths_.y() << " x " << widths_.z() << " D_max";
    if (coeff_.valid())
    {
        os << " (" << sigma_.x() << ' ' << sigma_.y() << ' ' << sigma_.z()
           << " m, " << nSub_[0] << " + " << nSub_[1] << " + " << nSub_[2]
           << " diffusion sub-steps along x, y, z)";
    }
}


// ************************************************************************* //
