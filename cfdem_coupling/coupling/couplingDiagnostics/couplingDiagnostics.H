/*---------------------------------------------------------------------------*\
  nearbed: CFD-DEM bedload in laminar channels

Class
    Foam::couplingDiagnostics

Description
    What the coupling reports of itself (CFDEM keeps these as its clock
    and IO models): the times of a coupling step's parts, the largest
    relaxation and Courant numbers, the volume balance and the clamped
    cells since the last print; the per-step record
    postProcessing/coupling/<start time>/coupling.dat (master only; a
    resumed run's earlier segments cut to its start, recordSegments.H), the
    progress line of every step, and the printed checks with their warnings
    beyond the limits of nearbed_exchange.h.

SourceFiles
    couplingDiagnostics.C

\*---------------------------------------------------------------------------*/

#ifndef couplingDiagnostics_H
#define couplingDiagnostics_H

#include "Time.H"
#include "clockTime.H"
#include "OFstream.H"
#include "autoPtr.H"

namespace Foam
{

class couplingDiagnostics
{
public:

    //- The values of the present coupling step
    struct stepValues
    {
        // times [s] on this rank
        scalar toParticles = 0, dem = 0, gather = 0, deposit = 0, fluid = 0;
        scalar volumeError = 0;
        label clamped = 0;
        scalar relaxation = 0, fluidRelaxation = 0, particleCourant = 0;
    };

    //- The coupling's state the printed checks report
    struct checkState
    {
        label particles;                //!< located, over all ranks
        vector target, applied, open;   //!< the momentum balance [N s]
        bool explicitSource;
        bool selfCorrection;
        label capped;                   //!< self-induced shares capped
        scalar aMax;                    //!< ... above this
    };

private:

    // Private Data

        const Time& runTime_;
        clockTime clock_;
        scalar wallStart_;
        const scalar simStart_;
        scalar fluidStart_;

        stepValues step_;

        // Since the last print
        label steps_;
        scalar maxVolumeError_;
        label clamped_;
        label clampedTotal_;
        scalar maxRelaxation_, maxFluidRelaxation_;
        scalar maxParticleCourant_, maxFluidCourant_;
        long long bytes_;
        scalar tDem_, tToParticles_, tGather_, tDeposit_, tFluid_;

        //- Per coupling step record (master only)
        autoPtr<OFstream> record_;


public:

    explicit couplingDiagnostics(const Time& runTime);


    // Member Functions

        //- Seconds on the wall clock
        scalar now() const { return clock_.elapsedTime(); }

        //- The record of this run (master; a resumed run's earlier segments
        //  cut to its start), and the start of the wall clock of the
        //  progress line
        void start();

        //- The present step's values
        const stepValues& step() const { return step_; }

        //- Steps since the last print
        label steps() const { return steps_; }

        // The present step, as it goes

            //- Cells whose solid fraction was limited (also in all)
            void clamped(const label n);

            //- The relative difference of the cells' and particles' volume
            void volumeError(const scalar e);

            //- The times of its parts before the fluid, and the bytes sent
            void times
            (
                const scalar toParticles,
                const scalar dem,
                const scalar gather,
                const scalar deposit,
                const long long bytes
            );

            //- The largest relaxation and particle Courant numbers
            void numbers
            (
                const scalar relaxation,
                const scalar fluidRelaxation,
                const scalar particleCourant
            );

            //- Around the fluid step
            void fluidStarts();
            void fluidEnds();

            //- The step's end: its fluid Courant number, its line of the
            //  record (the particles, the momentum sums, the extremes over
            //  the ranks: exchange time, bytes sent, particles held) and
            //  the progress line
            void endStep
            (
                const scalar fluidCourant,
                const label particles,
                const vector& impulse,
                const vector& fluid,
                const vector& open,
                const double extreme[5]
            );

        //- Print the checks and timings since the last print, warn beyond
        //  the limits, and start the next interval
        void printChecks(const checkState& s);
};

} // End namespace Foam

#endif
