/*---------------------------------------------------------------------------*\
  nearbed: CFD-DEM bedload in laminar channels

Class
    Foam::particleExchange

Description
    Who owns which particle, and the point-to-point traffic between the DEM
    side (LIGGGHTS' atoms on their ranks) and the fluid side (the rank whose
    mesh part contains the atom's centre).

    The fluid mesh must be decomposed into boxes (decomposePar's simple or
    hierarchical method on a box mesh): then every point of the domain lies
    in exactly one rank's box, taken half-open [lo, hi) with the domain's
    upper faces closed, so the owner of a point is known from its
    coordinates alone, on any rank, without asking. The boxes are gathered
    once at start-up (6 numbers per rank); per coupling step every rank
    sends only to the ranks that own its particles (sparseExchange), so no
    rank ever holds the particles of other ranks' regions.

    Positions are wrapped into the domain in the periodic directions before
    they are located (LIGGGHTS wraps its atoms only when it re-neighbours);
    a particle outside the domain in a wall-bounded direction stops the run
    with its id and position.

    Every coupling step the set of atom ids located on the fluid side is
    checked against the set the DEM holds (counts and a hash of the ids,
    one reduction); if they differ, the run stops naming the ids.

    Static particles (of the drag fix's group, moved by no time-integration
    fix) can be gathered once (gatherStatic) and kept by the fluid side as
    the first entries of its particles; the per-step gather then leaves them
    out, and checks in the same reduction that their count and a hash of
    their ids, positions and velocities are those of the first gather.

SourceFiles
    particleExchange.C

\*---------------------------------------------------------------------------*/

#ifndef particleExchange_H
#define particleExchange_H

#include "volFields.H"
#include "boundBox.H"
#include "coupledParticles.H"
#include "particleLocator.H"
#include "liggghtsLink.H"
#include "sparseExchange.H"

#include <cstdint>
#include <unordered_map>

namespace Foam
{

class particleExchange
{
    // Private Data

        const fvMesh& mesh_;

        //- The DEM, once attached
        nearbed::liggghtsLink* dem_;

        const particleLocator& locator_;

        //- Communicator of the exchanges (a duplicate of the world)
        MPI_Comm comm_;

        nearbed::sparseExchange exchange_;

        //- Domain: the global mesh bounds
        boundBox domain_;

        //- This rank's box
        boundBox myBox_;

        //- Periodic directions (cyclic patches of the mesh, and LIGGGHTS')
        FixedList<bool, 3> periodic_;

        //- Sorted cut coordinates of the rank boxes per direction, and the
        //  rank of each cell of the lattice they span
        FixedList<scalarList, 3> cuts_;
        labelList latticeRank_;

        //- Cell of each particle at the last step, by atom id (walk seeds)
        std::unordered_map<label, label> lastCell_;

        //- Particles the fluid side could not place in its cells (stop)
        DynamicList<label> unlocated_;

        //- Static particles kept by the fluid side (gatherStatic): how many
        //  on this rank (the first entries of the particles), and in all with
        //  the hash of their ids, positions and velocities
        label nStatic_;
        bool staticKept_;
        std::uint64_t staticCount_;
        std::uint64_t staticHash_;


    // Private Member Functions

        //- Rank boxes and their lattice; checks the decomposition
        void setDomain();

        //- Stop, on every rank, with the messages of all ranks (empty on
        //  most); does nothing if every rank's list is empty
        void stopIfAny(const std::string& local, const std::string& title) const;

        //- Compare the atom ids the DEM holds with those located here (from
        //  entry 'from' on), and, with static particles kept, the count and
        //  hash of the DEM's static particles with those of gatherStatic
        void checkIdSets
        (
            const DynamicList<label>& demTags,
            const coupledParticles& particles,
            const label from,
            const std::uint64_t staticLocal[2]
        ) const;

        //- The DEM's atoms to the fluid side: those of the fix's group
        //  that are static (or not), located and appended to particles;
        //  returns the tags sent
        DynamicList<label> send
        (
            coupledParticles& particles,
            const bool staticOnes,
            std::uint64_t staticLocal[2]
        );


public:

    //- From the fluid mesh alone (before the DEM exists)
    particleExchange(const fvMesh& mesh, const particleLocator& locator);

    ~particleExchange();

    //- Processor grid "Px Py Pz" of LIGGGHTS whose sub-domains are the
    //  fluid's boxes (if their lattice is a regular grid of the ranks with
    //  equal spacing), else empty
    std::string matchingProcessorGrid() const;

    //- Connect the DEM; checks its box and periodicity against the mesh
    void attach(nearbed::liggghtsLink& dem);


    // Geometry

        const boundBox& domain() const { return domain_; }

        bool periodic(const direction d) const { return periodic_[d]; }

        //- p wrapped into the domain in the periodic directions
        point wrap(const point& p) const;

        //- Rank owning (wrapped) p; -1 outside the domain
        label owner(const point& p) const;

        //- Whether the ball of radius r around c lies in this rank's box,
        //  away from its faces (then every point of it is this rank's and
        //  needs no wrap)
        bool ballInside(const point& c, const scalar r) const
        {
            for (direction d = 0; d < 3; ++d)
            {
                if (!(c[d] - r > myBox_.min()[d] && c[d] + r < myBox_.max()[d]))
                {
                    return false;
                }
            }
            return true;
        }


    // Exchange

        //- DEM to fluid: the coupled atoms with their mean drag over the
        //  impulse window, to the ranks that own their centres, located
        //  (after the static particles, if they are kept)
        void gather(coupledParticles& particles);

        //- DEM to fluid, once: the static particles alone, which become the
        //  first entries of particles and are kept (left out of gather and
        //  scatter from then on)
        void gatherStatic(coupledParticles& particles);

        //- The static particles kept on this rank (the first entries)
        label nStatic() const { return nStatic_; }

        //- Fluid to DEM: values[width*i ...] of particle i to its atom
        //  (setProperty of the given handles and widths, in order), for the
        //  particles after the static ones
        void scatter
        (
            const coupledParticles& particles,
            const scalarList& values,
            const labelList& handles,
            const labelList& widths
        );

        //- Point-to-point exchange of double buffers on this communicator
        nearbed::sparseExchange::buffers exchange
        (
            nearbed::sparseExchange::buffers& send
        )
        {
            return exchange_.exchange(send);
        }

        //- Bytes this rank has sent since the last reset
        long long bytesSent() const { return exchange_.bytesSent(); }

        //- Wall time in the exchanges since the last reset [s]
        double exchangeSeconds() const { return exchange_.seconds(); }

        void resetBytes() { exchange_.resetBytes(); }
};

} // End namespace Foam

#endif
