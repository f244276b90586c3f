/*---------------------------------------------------------------------------*\
  nearbed: CFD-DEM bedload in laminar channels
\*---------------------------------------------------------------------------*/

#include "particleShares.H"
#include "error.H"

Foam::particleShares::particleShares(particleExchange& exchange)
:
    exchange_(exchange)
{
    clear();
}


void Foam::particleShares::clear()
{
    start_.clear();
    start_.append(0);
    cell_.clear();
    weight_.clear();
    sentParticle_.clear();
    sentWeight_.clear();
    receivedCell_.clear();
}


void Foam::particleShares::add(const voidFractionModel::parts& p)
{
    const label i = size();
    forAll(p.cell, k)
    {
        cell_.append(p.cell[k]);
        weight_.append(p.weight[k]);
    }
    start_.append(cell_.size());
    forAll(p.rank, k)
    {
        sentParticle_[p.rank[k]].append(i);
        sentWeight_[p.rank[k]].append(p.remoteWeight[k]);
    }
}


void Foam::particleShares::checkRecords
(
    const std::map<int, DynamicList<label>>& kept,
    const int rank,
    const size_t records,
    const char* what
)
{
    const auto parts = kept.find(rank);
    const size_t n = parts == kept.end() ? 0 : parts->second.size();
    if (n != records)
    {
        FatalErrorInFunction
            << "rank " << rank << " sent " << label(records)
            << " records for the " << label(n) << " particle parts "
            << what << abort(FatalError);
    }
}

// ************************************************************************* //
