/*---------------------------------------------------------------------------*\
  nearbed: CFD-DEM bedload in laminar channels

Class
    Foam::bedElevationModel

Description
    The bed elevation below each particle (LIGGGHTS property nearbed_zbed,
    read by fix nearbed/drag with "bed coupled"), from the fluid side.
    Selected by the entry bedElevation of constant/couplingProperties; it
    is needed, and only evaluated, when the DEM's fix has "bed coupled".

    \verbatim
        bedElevation    voidFractionCrossing;
    \endverbatim

SourceFiles
    bedElevationModel.C

\*---------------------------------------------------------------------------*/

#ifndef bedElevationModel_H
#define bedElevationModel_H

#include "particleInput.H"
#include "runTimeSelectionTables.H"

namespace Foam
{

class particleExchange;

class bedElevationModel
:
    public particleInput
{
public:

    TypeName("bedElevationModel");

    declareRunTimeSelectionTable
    (
        autoPtr,
        bedElevationModel,
        dictionary,
        (
            const dictionary& dict,
            const volScalarField& voidfraction,
            const particleExchange& exchange
        ),
        (dict, voidfraction, exchange)
    );

    static autoPtr<bedElevationModel> New
    (
        const dictionary& couplingDict,
        const volScalarField& voidfraction,
        const particleExchange& exchange
    );

    virtual ~bedElevationModel() = default;

    virtual word property() const { return nearbed::exchange::kPropertyBedElevation; }
    virtual label width() const { return 1; }

    //- Settings, for the echo at start-up
    virtual void describe(Ostream& os) const = 0;
};

} // End namespace Foam

#endif
