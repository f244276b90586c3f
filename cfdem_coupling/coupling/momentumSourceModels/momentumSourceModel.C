/*---------------------------------------------------------------------------*\
  nearbed: CFD-DEM bedload in laminar channels
\*---------------------------------------------------------------------------*/

#include "momentumSourceModel.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
    defineTypeNameAndDebug(momentumSourceModel, 0);
    defineRunTimeSelectionTable(momentumSourceModel, dictionary);

    defineTypeNameAndDebug(explicitMomentumSource, 0);
    addToRunTimeSelectionTable(momentumSourceModel, explicitMomentumSource, dictionary);

    defineTypeNameAndDebug(semiImplicitMomentumSource, 0);
    addToRunTimeSelectionTable(momentumSourceModel, semiImplicitMomentumSource, dictionary);
}


Foam::momentumSourceModel::momentumSourceModel
(
    volScalarField& Ksl,
    volVectorField& Us,
    volVectorField& fExplicit,
    const scalar rhoFluid
)
:
    Ksl_(Ksl),
    Us_(Us),
    fExplicit_(fExplicit),
    carry_
    (
        IOobject
        (
            "couplingCarry",
            Ksl.time().timeName(),
            Ksl.mesh(),
            IOobject::READ_IF_PRESENT,
            IOobject::AUTO_WRITE
        ),
        Ksl.mesh(),
        dimensionedVector(dimVelocity, Zero)
    ),
    Uassumed_(Ksl.mesh().nCells(), Zero),
    rhoFluid_(rhoFluid),
    target_(Zero),
    applied_(Zero),
    stepTarget_(Zero),
    open_(Zero)
{}


Foam::autoPtr<Foam::momentumSourceModel> Foam::momentumSourceModel::New
(
    const dictionary& couplingDict,
    volScalarField& Ksl,
    volVectorField& Us,
    volVectorField& fExplicit,
    const scalar rhoFluid
)
{
    const word name
    (
        couplingDict.getOrDefault<word>("momentumSource", "semiImplicit")
    );

    auto cstrIter = dictionaryConstructorTablePtr_->cfind(name);
    if (!cstrIter.found())
    {
        FatalIOErrorInFunction(couplingDict)
            << "Unknown momentumSource " << name << nl
            << "Valid momentumSource models: "
            << dictionaryConstructorTablePtr_->sortedToc()
            << exit(FatalIOError);
    }
    return cstrIter()(Ksl, Us, fExplicit, rhoFluid);
}


void Foam::momentumSourceModel::set
(
    const vectorField& drag,
    const scalarField& dragCoeff,
    const scalarField& solidVolume,
    const vectorField& solidMomentum,
    const volVectorField& U,
    const scalar deltaT,
    const tmp<vectorField>& moved
)
{
    const scalarField& V = Ksl_.mesh().V();

    scalarField& Ksl = Ksl_.primitiveFieldRef();
    vectorField& Us = Us_.primitiveFieldRef();
    vectorField& fe = fExplicit_.primitiveFieldRef();

    Ksl = implicitCoeff(dragCoeff)/(rhoFluid_*V);
    Uassumed_ = U.primitiveField();
    stepTarget_ = Zero;
    forAll(Ksl, c)
    {
        Us[c] = solidVolume[c] > 0 ? solidMomentum[c]/solidVolume[c] : Zero;
        const vector F = moved.valid() ? drag[c] + moved()[c] : drag[c];
        const vector S = -F/(rhoFluid_*V[c]);
        fe[c] = S - Ksl[c]*(Us[c] - Uassumed_[c]) + carry_[c]/deltaT;
        stepTarget_ -= drag[c]*deltaT;
    }
    reduce(stepTarget_, sumOp<vector>());

    Ksl_.correctBoundaryConditions();
    Us_.correctBoundaryConditions();
    fExplicit_.correctBoundaryConditions();
}


void Foam::momentumSourceModel::close(const volVectorField& U, const scalar deltaT)
{
    const scalarField& V = Ksl_.mesh().V();
    const scalarField& Ksl = Ksl_.primitiveField();
    const vectorField& Us = Us_.primitiveField();
    const vectorField& fe = fExplicit_.primitiveField();
    vectorField& carry = carry_.primitiveFieldRef();

    vector applied(Zero), open(Zero);
    forAll(Ksl, c)
    {
        applied += (Ksl[c]*(Us[c] - U[c]) + fe[c])*V[c];
        carry[c] = -Ksl[c]*(Uassumed_[c] - U[c])*deltaT;
        open -= carry[c]*V[c];
    }
    reduce(applied, sumOp<vector>());
    reduce(open, sumOp<vector>());
    applied_ += rhoFluid_*deltaT*applied;
    target_ += stepTarget_;
    open_ = rhoFluid_*open;
    carry_.correctBoundaryConditions();
}


// * * * * * * * * * * * * * * * * * Models  * * * * * * * * * * * * * * * * //

Foam::explicitMomentumSource::explicitMomentumSource
(
    volScalarField& Ksl,
    volVectorField& Us,
    volVectorField& fExplicit,
    const scalar rhoFluid
)
:
    momentumSourceModel(Ksl, Us, fExplicit, rhoFluid)
{}


Foam::tmp<Foam::scalarField>
Foam::explicitMomentumSource::implicitCoeff(const scalarField& dragCoeff) const
{
    return tmp<scalarField>::New(dragCoeff.size(), Zero);
}


Foam::semiImplicitMomentumSource::semiImplicitMomentumSource
(
    volScalarField& Ksl,
    volVectorField& Us,
    volVectorField& fExplicit,
    const scalar rhoFluid
)
:
    momentumSourceModel(Ksl, Us, fExplicit, rhoFluid)
{}


Foam::tmp<Foam::scalarField>
Foam::semiImplicitMomentumSource::implicitCoeff(const scalarField& dragCoeff) const
{
    return tmp<scalarField>::New(dragCoeff);
}

// ************************************************************************* //
