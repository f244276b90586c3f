/*---------------------------------------------------------------------------*\
  nearbed: CFD-DEM bedload in laminar channels
\*---------------------------------------------------------------------------*/

#include "particleExchange.H"
#include "coupledPolyPatch.H"
#include "mathematicalConstants.H"
#include "stopIfAny.H"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <set>

namespace
{

// Record of one atom from the DEM to the fluid side:
// tag, local index, x[3], v[3], radius, mean drag[3], drag coefficient, mass
const int kGatherWidth = 14;

// First of the two tags of this class's exchanges (sparseExchange)
const int kExchangeTag = 7100;

// Ids named in a message about mismatched id sets
const int kIdsShown = 20;

// Mixing of an atom id into the id-set hash (splitmix64 finaliser)
std::uint64_t mixId(std::uint64_t x)
{
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30))*0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27))*0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}

// A static atom's id, position and velocity, bit for bit, mixed into one word
std::uint64_t mixState(const int tag, const double x[3], const double v[3])
{
    std::uint64_t h = mixId(std::uint64_t(tag));
    for (const double* a : {x, v})
    {
        for (int d = 0; d < 3; ++d)
        {
            std::uint64_t bits;
            std::memcpy(&bits, &a[d], sizeof(bits));
            h = mixId(h ^ bits);
        }
    }
    return h;
}

std::string pointText(const double p[3])
{
    char buf[128];
    std::snprintf(buf, sizeof(buf), "(%.9g %.9g %.9g)", p[0], p[1], p[2]);
    return buf;
}

MPI_Comm duplicateWorld()
{
    MPI_Comm c;
    MPI_Comm_dup(MPI_COMM_WORLD, &c);
    return c;
}

} // End anonymous namespace


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::particleExchange::particleExchange
(
    const fvMesh& mesh,
    const particleLocator& locator
)
:
    mesh_(mesh),
    dem_(nullptr),
    locator_(locator),
    comm_(duplicateWorld()),
    exchange_(comm_, kExchangeTag),
    domain_(),
    periodic_(false),
    nStatic_(0),
    staticKept_(false),
    staticCount_(0),
    staticHash_(0)
{
    setDomain();
}


Foam::particleExchange::~particleExchange()
{
    MPI_Comm_free(&comm_);
}


// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

void Foam::particleExchange::stopIfAny
(
    const std::string& local,
    const std::string& title
) const
{
    nearbed::stopIfAny(comm_, local, title);
}


void Foam::particleExchange::setDomain()
{
    int me, nProcs;
    MPI_Comm_rank(comm_, &me);
    MPI_Comm_size(comm_, &nProcs);
    if (Pstream::parRun() && me != Pstream::myProcNo())
    {
        FatalErrorInFunction
            << "MPI rank " << me << " is OpenFOAM processor "
            << Pstream::myProcNo() << ": the coupling needs them equal"
            << exit(FatalError);
    }

    // This rank's box: its cells must fill it
    const boundBox local(mesh_.points(), false);
    myBox_ = local;
    const scalar boxVolume = local.volume();
    const scalar cellVolume = Foam::sum(mesh_.V().field());   // this rank only
    std::string problem;
    if (mesh_.nCells() == 0)
    {
        problem = "processor " + std::to_string(me) + " has no cells\n";
    }
    else if (mag(cellVolume - boxVolume) > 1e-9*boxVolume)
    {
        char buf[256];
        std::snprintf
        (
            buf, sizeof(buf), "processor %d: its cells fill %.6g of its "
            "bounding box\n", me, cellVolume/boxVolume
        );
        problem = buf;
    }
    stopIfAny
    (
        problem,
        "The coupling needs the fluid mesh decomposed into boxes (a box mesh "
        "and decomposePar's simple or hierarchical method):"
    );

    // Every rank's box
    std::vector<double> mine(6), all(6*nProcs);
    for (direction d = 0; d < 3; ++d)
    {
        mine[d] = local.min()[d];
        mine[3 + d] = local.max()[d];
    }
    MPI_Allgather(mine.data(), 6, MPI_DOUBLE, all.data(), 6, MPI_DOUBLE, comm_);

    point lo(all[0], all[1], all[2]), hi(all[3], all[4], all[5]);
    for (int r = 1; r < nProcs; ++r)
    {
        for (direction d = 0; d < 3; ++d)
        {
            lo[d] = min(lo[d], all[6*r + d]);
            hi[d] = max(hi[d], all[6*r + 3 + d]);
        }
    }
    domain_ = boundBox(lo, hi);

    // Cut lattice: the boxes' faces; coordinates within round-off of one
    // another are one cut
    labelList latticeSize(3);
    for (direction d = 0; d < 3; ++d)
    {
        std::vector<double> c;
        for (int r = 0; r < nProcs; ++r)
        {
            c.push_back(all[6*r + d]);
            c.push_back(all[6*r + 3 + d]);
        }
        std::sort(c.begin(), c.end());
        const scalar tol = 1e-10*(hi[d] - lo[d]);
        std::vector<double> u;
        for (const double x : c)
        {
            if (u.empty() || x - u.back() > tol) u.push_back(x);
        }
        cuts_[d] = scalarList(u.begin(), u.end());
        latticeSize[d] = cuts_[d].size() - 1;
    }
    latticeRank_.setSize(latticeSize[0]*latticeSize[1]*latticeSize[2], -1);
    bool overlap = false;
    forAll(latticeRank_, k)
    {
        const label i = k % latticeSize[0];
        const label j = (k/latticeSize[0]) % latticeSize[1];
        const label l = k/(latticeSize[0]*latticeSize[1]);
        const point mid
        (
            0.5*(cuts_[0][i] + cuts_[0][i+1]),
            0.5*(cuts_[1][j] + cuts_[1][j+1]),
            0.5*(cuts_[2][l] + cuts_[2][l+1])
        );
        for (int r = 0; r < nProcs; ++r)
        {
            bool in = true;
            for (direction d = 0; d < 3; ++d)
            {
                in = in && mid[d] > all[6*r + d] && mid[d] < all[6*r + 3 + d];
            }
            if (!in) continue;
            if (latticeRank_[k] >= 0) overlap = true;
            latticeRank_[k] = r;
        }
    }
    if (overlap || latticeRank_.found(-1))
    {
        FatalErrorInFunction
            << "The processor boxes of the fluid mesh "
            << (overlap ? "overlap" : "leave gaps")
            << ": the coupling needs a decomposition into boxes (a box mesh "
            << "and decomposePar's simple or hierarchical method)"
            << exit(FatalError);
    }

}


void Foam::particleExchange::attach(nearbed::liggghtsLink& dem)
{
    dem_ = &dem;
    const point& lo = domain_.min();
    const point& hi = domain_.max();

    // Periodic directions: no boundary face (other than coupled ones)
    // normal to them; they must be LIGGGHTS' periodic directions, with the
    // same extent
    FixedList<bool, 3> bounded(false);
    for (const polyPatch& pp : mesh_.boundaryMesh())
    {
        if (pp.coupled()) continue;
        const vectorField n(pp.faceAreas()/mag(pp.faceAreas()));
        for (const vector& v : n)
        {
            for (direction d = 0; d < 3; ++d)
            {
                if (mag(v[d]) > 0.999) bounded[d] = true;
            }
        }
    }
    for (direction d = 0; d < 3; ++d)
    {
        reduce(bounded[d], orOp<bool>());
    }

    double demLo[3], demHi[3];
    int demPeriodic[3];
    dem_->box(demLo, demHi, demPeriodic);
    const char* axis = "xyz";
    for (direction d = 0; d < 3; ++d)
    {
        periodic_[d] = !bounded[d];
        if (periodic_[d] != bool(demPeriodic[d]))
        {
            FatalErrorInFunction
                << "The fluid mesh is " << (periodic_[d] ? "" : "not ")
                << "periodic in " << axis[d] << " but the DEM box is "
                << (demPeriodic[d] ? "" : "not ")
                << "(boundary of the DEM script): they must agree"
                << exit(FatalError);
        }
        const scalar tol = 1e-9*(hi[d] - lo[d]);
        if
        (
            periodic_[d]
         && (mag(demLo[d] - lo[d]) > tol || mag(demHi[d] - hi[d]) > tol)
        )
        {
            FatalErrorInFunction
                << "Periodic in " << axis[d] << ": the DEM box spans "
                << demLo[d] << " to " << demHi[d] << ", the fluid mesh "
                << lo[d] << " to " << hi[d] << ": they must be equal"
                << exit(FatalError);
        }
    }
}


std::string Foam::particleExchange::matchingProcessorGrid() const
{
    int nProcs;
    MPI_Comm_size(comm_, &nProcs);
    label n[3];
    for (direction d = 0; d < 3; ++d)
    {
        n[d] = cuts_[d].size() - 1;
        const scalar len = cuts_[d].last() - cuts_[d].first();
        for (label k = 1; k < n[d]; ++k)
        {
            const scalar uniform = cuts_[d].first() + len*k/n[d];
            if (mag(cuts_[d][k] - uniform) > 1e-9*len) return std::string();
        }
    }
    if (n[0]*n[1]*n[2] != nProcs) return std::string();
    return std::to_string(n[0]) + " " + std::to_string(n[1]) + " " + std::to_string(n[2]);
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

Foam::point Foam::particleExchange::wrap(const point& p) const
{
    point w(p);
    for (direction d = 0; d < 3; ++d)
    {
        if (!periodic_[d]) continue;
        const scalar lo = domain_.min()[d];
        const scalar len = domain_.max()[d] - lo;
        if (w[d] >= lo && w[d] < lo + len) continue;
        w[d] = lo + (w[d] - lo) - len*std::floor((w[d] - lo)/len);
        if (w[d] >= lo + len) w[d] = lo;   // round-off of the floor
    }
    return w;
}


Foam::label Foam::particleExchange::owner(const point& p) const
{
    label index[3];
    for (direction d = 0; d < 3; ++d)
    {
        const scalarList& c = cuts_[d];
        if (!(p[d] >= c.first() && p[d] <= c.last())) return -1;
        const label n = c.size() - 1;
        index[d] = label(std::upper_bound(c.begin(), c.end(), p[d]) - c.begin()) - 1;
        if (index[d] >= n) index[d] = n - 1;   // the closed upper face
    }
    const label nx = cuts_[0].size() - 1, ny = cuts_[1].size() - 1;
    return latticeRank_[index[0] + nx*(index[1] + ny*index[2])];
}


void Foam::particleExchange::checkIdSets
(
    const DynamicList<label>& demTags,
    const coupledParticles& particles,
    const label from,
    const std::uint64_t staticLocal[2]
) const
{
    std::uint64_t local[6] = {std::uint64_t(demTags.size()), 0,
                              std::uint64_t(particles.size() - from), 0,
                              staticLocal[0], staticLocal[1]};
    for (const label t : demTags) local[1] += mixId(t);
    for (label i = from; i < particles.size(); ++i) local[3] += mixId(particles.tag[i]);
    std::uint64_t total[6];
    MPI_Allreduce(local, total, 6, MPI_UINT64_T, MPI_SUM, comm_);
    if (staticKept_ && (total[4] != staticCount_ || total[5] != staticHash_))
    {
        FatalErrorInFunction
            << "The static particles of the DEM (of the drag fix's group, moved by "
            << "no time-integration fix) are not those kept since the start: "
            << label(total[4]) << " now, " << label(staticCount_) << " then"
            << (total[4] == staticCount_ ? ", with other ids, positions or velocities" : "")
            << ": a command or fix moved, created or deleted them; with "
            << "staticParticles exchanged the coupling gathers them every step"
            << exit(FatalError);
    }
    if (total[0] == total[2] && total[1] == total[3]) return;

    // Which ids differ: gathered to the master, only on this error path
    int me, nProcs;
    MPI_Comm_rank(comm_, &me);
    MPI_Comm_size(comm_, &nProcs);
    auto gatherTags = [&](const DynamicList<label>& tags)
    {
        int n = tags.size();
        std::vector<int> counts(nProcs), offsets(nProcs, 0), mine(tags.begin(), tags.end());
        MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm_);
        std::vector<int> out;
        if (me == 0)
        {
            for (int r = 1; r < nProcs; ++r) offsets[r] = offsets[r-1] + counts[r-1];
            out.resize(offsets[nProcs-1] + counts[nProcs-1]);
        }
        MPI_Gatherv
        (
            mine.data(), n, MPI_INT, out.data(), counts.data(),
            offsets.data(), MPI_INT, 0, comm_
        );
        return std::multiset<int>(out.begin(), out.end());
    };
    DynamicList<label> locatedTags;
    for (label i = from; i < particles.size(); ++i) locatedTags.append(particles.tag[i]);
    const std::multiset<int> held = gatherTags(demTags);
    const std::multiset<int> located = gatherTags(locatedTags);
    if (me == 0)
    {
        std::vector<int> missing, extra;
        std::set_difference(held.begin(), held.end(), located.begin(),
                            located.end(), std::back_inserter(missing));
        std::set_difference(located.begin(), located.end(), held.begin(),
                            held.end(), std::back_inserter(extra));
        auto first = [](const std::vector<int>& v)
        {
            std::string s;
            for (size_t k = 0; k < v.size() && k < size_t(kIdsShown); ++k)
            {
                s += " " + std::to_string(v[k]);
            }
            if (v.size() > size_t(kIdsShown)) s += " ...";
            return s;
        };
        FatalErrorInFunction
            << "The particles located in the fluid mesh are not those the "
            << "DEM holds (" << label(total[0]) << " held, " << label(total[2])
            << " located)." << nl
            << "    held, not located (" << label(missing.size()) << "):"
            << first(missing).c_str() << nl
            << "    located, not held or twice (" << label(extra.size()) << "):"
            << first(extra).c_str()
            << exit(FatalError);
    }
    MPI_Barrier(comm_);
    ::exit(1);
}


Foam::DynamicList<Foam::label> Foam::particleExchange::send
(
    coupledParticles& particles,
    const bool staticOnes,
    std::uint64_t staticLocal[2]
)
{
    const nearbed::liggghtsLink::fixInfo fix = dem_->dragFix();
    const scalar stokes = 3*constant::mathematical::pi*fix.rhoFluid*fix.nu;
    const scalar window = dem_->impulseWindow();
    const scalar perWindow = window > 0 ? 1/window : 0;

    // DEM side: every coupled atom (of the kind asked for) to the rank that
    // owns its centre; static atoms kept by the fluid side are only counted
    // and hashed
    nearbed::sparseExchange::buffers sendBufs;
    DynamicList<label> demTags;
    std::string outside;
    staticLocal[0] = staticLocal[1] = 0;
    const int n = dem_->nLocal();
    for (int i = 0; i < n; ++i)
    {
        if (!dem_->coupled(i)) continue;
        if (staticKept_ || staticOnes)
        {
            const bool isStatic = dem_->isStatic(i);
            if (isStatic)
            {
                ++staticLocal[0];
                staticLocal[1] += mixState(dem_->tag(i), dem_->position(i), dem_->velocity(i));
            }
            if (isStatic != staticOnes) continue;
        }
        const double* x = dem_->position(i);
        const point p = wrap(point(x[0], x[1], x[2]));
        const label r = owner(p);
        demTags.append(dem_->tag(i));
        if (r < 0)
        {
            outside += "    atom " + std::to_string(dem_->tag(i)) + " at "
                     + pointText(x) + "\n";
            continue;
        }
        const double* v = dem_->velocity(i);
        const double rad = dem_->radius(i);
        std::vector<double>& b = sendBufs[r];
        const double rec[kGatherWidth] =
        {
            double(dem_->tag(i)), double(i), p[0], p[1], p[2], v[0], v[1], v[2],
            rad, dem_->impulse(i, 0)*perWindow, dem_->impulse(i, 1)*perWindow,
            dem_->impulse(i, 2)*perWindow, stokes*2*rad*dem_->dragCorrection(i),
            dem_->mass(i)
        };
        b.insert(b.end(), rec, rec + kGatherWidth);
    }
    stopIfAny
    (
        outside,
        "Particles outside the fluid domain (they left it through a wall):"
    );

    nearbed::sparseExchange::buffers recv = exchange_.exchange(sendBufs);

    // Fluid side: locate
    std::string unlocated;
    for (const auto& from : recv)
    {
        const std::vector<double>& b = from.second;
        for (size_t k = 0; k + kGatherWidth <= b.size(); k += kGatherWidth)
        {
            const double* rec = &b[k];
            const label tag = label(rec[0]);
            const point p(rec[2], rec[3], rec[4]);
            const auto seed = lastCell_.find(tag);
            const label c =
                locator_.findCell(p, seed == lastCell_.end() ? -1 : seed->second);
            if (c < 0)
            {
                unlocated += "    atom " + std::to_string(tag) + " at "
                           + pointText(rec + 2) + "\n";
                continue;
            }
            particles.tag.append(tag);
            particles.origin.append(from.first);
            particles.index.append(label(rec[1]));
            particles.position.append(p);
            particles.velocity.append(vector(rec[5], rec[6], rec[7]));
            particles.radius.append(rec[8]);
            particles.drag.append(vector(rec[9], rec[10], rec[11]));
            particles.dragCoeff.append(rec[12]);
            particles.mass.append(rec[13]);
            particles.cell.append(c);
        }
    }
    stopIfAny
    (
        unlocated,
        "Particles in a processor's box but in none of its cells:"
    );
    return demTags;
}


void Foam::particleExchange::gather(coupledParticles& particles)
{
    particles.truncate(nStatic_);
    std::uint64_t staticLocal[2];
    const DynamicList<label> demTags = send(particles, false, staticLocal);
    dem_->resetImpulse();

    // the seeds of the next step: assigned in place; the ids of particles
    // that moved to other ranks are dropped when they outnumber the present
    const label moving = particles.size() - nStatic_;
    if (lastCell_.size() > 2*size_t(moving) + 64) lastCell_.clear();
    for (label i = nStatic_; i < particles.size(); ++i)
    {
        lastCell_[particles.tag[i]] = particles.cell[i];
    }

    checkIdSets(demTags, particles, nStatic_, staticLocal);
}


void Foam::particleExchange::gatherStatic(coupledParticles& particles)
{
    particles.clear();
    nStatic_ = 0;
    staticKept_ = false;
    std::uint64_t staticLocal[2];
    const DynamicList<label> demTags = send(particles, true, staticLocal);
    checkIdSets(demTags, particles, 0, staticLocal);
    std::uint64_t total[2];
    MPI_Allreduce(staticLocal, total, 2, MPI_UINT64_T, MPI_SUM, comm_);
    staticCount_ = total[0];
    staticHash_ = total[1];
    nStatic_ = particles.size();
    staticKept_ = true;
}


void Foam::particleExchange::scatter
(
    const coupledParticles& particles,
    const scalarList& values,
    const labelList& handles,
    const labelList& widths
)
{
    const label width = sum(widths);
    nearbed::sparseExchange::buffers send;
    for (label i = nStatic_; i < particles.size(); ++i)
    {
        std::vector<double>& b = send[particles.origin[i]];
        b.push_back(particles.index[i]);
        b.insert(b.end(), values.begin() + width*i, values.begin() + width*(i + 1));
    }
    nearbed::sparseExchange::buffers recv = exchange_.exchange(send);

    const label stride = width + 1;
    for (const auto& from : recv)
    {
        const std::vector<double>& b = from.second;
        for (size_t k = 0; k + stride <= b.size(); k += stride)
        {
            const int i = int(b[k]);
            label offset = k + 1;
            forAll(handles, h)
            {
                dem_->setProperty(handles[h], i, &b[offset]);
                offset += widths[h];
            }
        }
    }
}

// ************************************************************************* //
