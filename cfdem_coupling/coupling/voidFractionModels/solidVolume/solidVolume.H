/*---------------------------------------------------------------------------*\
  nearbed: CFD-DEM bedload in laminar channels

Class
    Foam::solidVolume

Description
    The particles in the cells: the sums over each cell of the parts of the
    particles that the void-fraction model gives it (solid volume, drag,
    drag coefficient, volume times velocity), the parts on other ranks sent
    to them; solid above 1 - voidfractionMin moved to the face neighbours,
    conservatively; the particle filter (particleFilter: conservative, no
    flux through walls); and the void fraction
    from the solid volume, with the check that the cells hold the particles'
    volume. The shares are kept (particleShares) for what the particles of
    the next step read with interpolation shares, and for the drag's
    shares at their own cells' velocity (readTotals).

SourceFiles
    solidVolume.C

\*---------------------------------------------------------------------------*/

#ifndef solidVolume_H
#define solidVolume_H

#include "volFields.H"
#include "surfaceFields.H"
#include "coupledParticles.H"
#include "particleLocator.H"
#include "particleExchange.H"
#include "voidFractionModel.H"
#include "particleFilter.H"
#include "particleShares.H"

namespace Foam
{

class solidVolume
{
    // Private Data

        const fvMesh& mesh_;
        const particleLocator& locator_;
        const voidFractionModel& model_;
        particleExchange& exchange_;
        const scalar voidfractionMin_;

        //- The kernel the cell sums go through
        const particleFilter& filter_;

        //- Keep d(voidfraction)/dt in the equations
        const bool ddtVoidfraction_;

        // Cell sums of the particles' parts
        scalarField volume_;
        vectorField drag_;
        scalarField dragCoeff_;
        vectorField momentum_;

        //- The parts of the static particles (the first nStatic of the
        //  particles), split once
        List<voidFractionModel::parts> staticParts_;

        //- Every particle's parts of the last deposit
        particleShares shares_;

        //- Cell totals of the particles' drag coefficients k and of k times
        //  the velocity they read, through the shares and the filter
        scalarField readCoeff_;
        vectorField readDrag_;


public:

    solidVolume
    (
        const fvMesh& mesh,
        const particleLocator& locator,
        const voidFractionModel& model,
        particleExchange& exchange,
        const scalar voidfractionMin,
        const particleFilter& filter,
        const bool ddtVoidfraction
    );


    // Member Functions

        //- The parts of every particle into the cell sums (remote parts
        //  sent)
        void deposit(const coupledParticles& particles);

        //- Move solid volume above 1 - voidfractionMin to neighbours; the
        //  number of cells that were above it
        label limitSolidFraction();

        //- The cell sums through the filter (conservatively); report
        //  prints the volumes before and after
        void filter(const bool report);

        //- voidfraction from the solid volume; the relative difference of
        //  the cells' solid volume and the particles' (a failure beyond
        //  round-off)
        scalar setVoidFraction
        (
            volScalarField& voidfraction,
            const coupledParticles& particles
        ) const;

        const scalarField& volume() const { return volume_; }
        const vectorField& drag() const { return drag_; }
        const scalarField& dragCoeff() const { return dragCoeff_; }
        const vectorField& momentum() const { return momentum_; }

        //- The shares of the last deposit
        const particleShares& shares() const { return shares_; }

        //- Per particle of the last deposit, its drag coefficient k and k
        //  times the velocity u it read, into cell totals through the
        //  shares and the filter (collective)
        void readTotals(const UList<scalar>& k, const UList<vector>& u);

        //- Per cell, the drag of the particles' shares at the cell's own
        //  velocity U less that at the velocities the particles read:
        //  sum_p W_pc k_p (U_c - u_p) [N], from readTotals. Zero in sum
        //  where u_p = sum_c W_pc U_c (interpolation shares), so that it
        //  moves the fluid's drag between a particle's cells and nowhere else
        tmp<vectorField> ownCellDrag(const volVectorField& U) const;
};

} // End namespace Foam

#endif
