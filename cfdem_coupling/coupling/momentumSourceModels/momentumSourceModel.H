/*---------------------------------------------------------------------------*\
  nearbed: CFD-DEM bedload in laminar channels

Class
    Foam::momentumSourceModel

Description
    The particles' momentum source of nearbedFoam, exactly minus the drag
    impulse the particles received in the DEM over the coupling interval.

    Per cell of volume V, with S = -(sum of the particles' mean drag over
    the interval, shared like their volume, plus what interpolation shares
    moves between a particle's cells)/(rho_f V) the source the fluid
    must receive, the solver takes Ksl (Us - U) + fExplicit, Ksl (Us - U)
    with -Ksl U implicit. The model sets

        Ksl       >= 0, the implicit part (model-dependent),
        Us        the particles' cell velocity (volume-weighted mean),
        fExplicit = S - Ksl (Us - U*) + c/dt

    with U* the fluid velocity the particles were given (the start of the
    step). So with U = U* the source is S; with the new U the implicit part
    gave Ksl (U* - U) more than assumed, in the direction of the slip (not
    only its magnitude). That difference, times dt, is carried as c into the
    next step's explicit part: over a run the fluid receives minus what the
    particles received, to round-off, but for the last step's open part
    Ksl (U* - U) dt, which is reported.

    Models (entry momentumSource):
      - explicit:     Ksl = 0: S fully explicit (no carry needed)
      - semiImplicit: Ksl = sum(3 pi mu D A)/(rho_f V), the drag's
                      derivative with respect to the fluid velocity: the
                      implicit part is the linearised drag, which keeps
                      the exchange stable at large particle loading.

SourceFiles
    momentumSourceModel.C

\*---------------------------------------------------------------------------*/

#ifndef momentumSourceModel_H
#define momentumSourceModel_H

#include "volFields.H"
#include "runTimeSelectionTables.H"

namespace Foam
{

class momentumSourceModel
{
protected:

    volScalarField& Ksl_;
    volVectorField& Us_;
    volVectorField& fExplicit_;

    //- Momentum per unit volume over rho_f carried into the next step [m/s]
    volVectorField carry_;

    //- U* of this step (cells)
    vectorField Uassumed_;

    const scalar rhoFluid_;

    //- Running totals [N s]: what the fluid was to receive (minus the
    //  particles' impulse) and what it received
    vector target_;
    vector applied_;

    //- This step's target
    vector stepTarget_;

    //- Open part of the last step [N s]
    vector open_;

    //- Ksl from the summed drag coefficients [kg/s] per cell
    virtual tmp<scalarField> implicitCoeff(const scalarField& dragCoeff) const = 0;

public:

    TypeName("momentumSourceModel");

    declareRunTimeSelectionTable
    (
        autoPtr,
        momentumSourceModel,
        dictionary,
        (
            volScalarField& Ksl,
            volVectorField& Us,
            volVectorField& fExplicit,
            const scalar rhoFluid
        ),
        (Ksl, Us, fExplicit, rhoFluid)
    );

    momentumSourceModel
    (
        volScalarField& Ksl,
        volVectorField& Us,
        volVectorField& fExplicit,
        const scalar rhoFluid
    );

    static autoPtr<momentumSourceModel> New
    (
        const dictionary& couplingDict,
        volScalarField& Ksl,
        volVectorField& Us,
        volVectorField& fExplicit,
        const scalar rhoFluid
    );

    virtual ~momentumSourceModel() = default;


    //- Set Ksl, Us, fExplicit from the particles' sums per cell: drag [N],
    //  drag coefficient [kg/s], solid volume [m^3] and solid volume times
    //  velocity [m^4/s], with U the fluid velocity they were given;
    //  moved [N], if valid, is drag the fluid receives in a cell besides
    //  the particles' (zero in sum: solidVolume::ownCellDrag)
    void set
    (
        const vectorField& drag,
        const scalarField& dragCoeff,
        const scalarField& solidVolume,
        const vectorField& solidMomentum,
        const volVectorField& U,
        const scalar deltaT,
        const tmp<vectorField>& moved = tmp<vectorField>()
    );

    //- After the fluid step: the carry, and the running totals
    void close(const volVectorField& U, const scalar deltaT);

    const vector& target() const { return target_; }
    const vector& applied() const { return applied_; }
    const vector& open() const { return open_; }

    virtual word name() const = 0;
};


class explicitMomentumSource
:
    public momentumSourceModel
{
protected:

    virtual tmp<scalarField> implicitCoeff(const scalarField& dragCoeff) const;

public:

    TypeName("explicit");

    explicitMomentumSource
    (
        volScalarField& Ksl,
        volVectorField& Us,
        volVectorField& fExplicit,
        const scalar rhoFluid
    );

    virtual word name() const { return typeName; }
};


class semiImplicitMomentumSource
:
    public momentumSourceModel
{
protected:

    virtual tmp<scalarField> implicitCoeff(const scalarField& dragCoeff) const;

public:

    TypeName("semiImplicit");

    semiImplicitMomentumSource
    (
        volScalarField& Ksl,
        volVectorField& Us,
        volVectorField& fExplicit,
        const scalar rhoFluid
    );

    virtual word name() const { return typeName; }
};

} // End namespace Foam

#endif
