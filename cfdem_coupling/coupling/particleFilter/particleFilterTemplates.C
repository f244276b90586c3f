/*---------------------------------------------------------------------------*\
  nearbed: CFD-DEM bedload in laminar channels
\*---------------------------------------------------------------------------*/

#include "particleFilter.H"

// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

template<class Type>
void Foam::particleFilter::pairFluxes
(
    const direction d,
    const Field<Type>& q,
    Field<Type>& change
) const
{
    // Face fluxes: the same number added on one side, taken on the other
    const labelList& pa = pairA_[d];
    const labelList& pb = pairB_[d];
    const scalarList& pc = pairCoeff_[d];
    forAll(pc, f)
    {
        const label a = pa[f], b = pb[f];
        const Type flux = pc[f]*(q[b] - q[a]);
        change[a] += flux;
        change[b] -= flux;
    }
}


template<class Type>
void Foam::particleFilter::patchFluxes
(
    const direction d,
    const GeometricField<Type, fvPatchField, volMesh>& q,
    const bool walls,
    Field<Type>& change
) const
{
    const surfaceScalarField& c = coeff_();
    const scalar share = 1.0/nSub_[d];
    for (const label patchi : patchFlux_[d])
    {
        const fvPatchField<Type>& qp = q.boundaryField()[patchi];
        const labelUList& fc = qp.patch().faceCells();
        const scalarField& cp = c.boundaryField()[patchi];
        if (qp.coupled())
        {
            // the neighbour's side takes the same flux with the sign turned
            const Field<Type> qn(qp.patchNeighbourField());
            forAll(fc, k) change[fc[k]] += share*cp[k]*(qn[k] - q[fc[k]]);
        }
        else if (walls)
        {
            forAll(fc, k) change[fc[k]] += share*cp[k]*(qp[k] - q[fc[k]]);
        }
    }
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

template<class Type>
void Foam::particleFilter::filterTotals(Field<Type>& total) const
{
    if (!coeff_.valid()) return;
    const scalarField& V = mesh_.V();
    Field<Type> q(total/V);
    Field<Type> change(V.size());
    // boundary values only where a processor (or rotational cyclic) face
    // takes a flux; none through walls
    autoPtr<GeometricField<Type, fvPatchField, volMesh>> qf;
    if (coupledFlux_[0] || coupledFlux_[1] || coupledFlux_[2])
    {
        qf.reset
        (
            new GeometricField<Type, fvPatchField, volMesh>
            (
                IOobject("nearbed:filterDensity", mesh_.time().timeName(), mesh_),
                mesh_, dimensioned<Type>(dimless, Zero), "zeroGradient"
            )
        );
    }
    for (direction d = 0; d < 3; ++d)
    {
        for (label s = 0; s < nSub_[d]; ++s)
        {
            change = Zero;
            pairFluxes(d, q, change);
            if (coupledFlux_[d])
            {
                qf->primitiveFieldRef() = q;
                qf->correctBoundaryConditions();
                patchFluxes(d, qf(), false, change);
            }
            forAll(q, ci) q[ci] += change[ci]/V[ci];
        }
    }
    total = q*V;
}


template<class Type>
Foam::tmp<Foam::GeometricField<Type, Foam::fvPatchField, Foam::volMesh>>
Foam::particleFilter::filtered
(
    const GeometricField<Type, fvPatchField, volMesh>& field,
    const bool wallValues
) const
{
    tmp<GeometricField<Type, fvPatchField, volMesh>> tq
    (
        new GeometricField<Type, fvPatchField, volMesh>
        (
            IOobject("nearbed:filtered:" + field.name(), field.instance(), mesh_),
            field
        )
    );
    if (!coeff_.valid()) return tq;
    GeometricField<Type, fvPatchField, volMesh>& qf = tq.ref();
    const scalarField& V = mesh_.V();
    Field<Type> q(field.primitiveField());
    Field<Type> change(V.size());
    // the walls at the field's values (an odd image where they hold zero)
    // unless not wallValues; the axes in the reverse order of filterTotals (its adjoint)
    for (direction k = 3; k-- > 0;)
    {
        const bool boundary = coupledFlux_[k] || (wallValues && wallFlux_[k]);
        for (label s = 0; s < nSub_[k]; ++s)
        {
            change = Zero;
            pairFluxes(k, q, change);
            if (boundary)
            {
                qf.primitiveFieldRef() = q;
                qf.correctBoundaryConditions();
                patchFluxes(k, qf, wallValues, change);
            }
            forAll(q, ci) q[ci] += change[ci]/V[ci];
        }
    }
    qf.primitiveFieldRef() = q;
    qf.correctBoundaryConditions();
    return tq;
}


// ************************************************************************* //
