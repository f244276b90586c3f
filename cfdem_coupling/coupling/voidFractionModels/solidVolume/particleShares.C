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


void Foam::particleShares::checkReceived(const int rank, const size_t records) const
{
    const auto sent = sentParticle_.find(rank);
    const size_t n = sent == sentParticle_.end() ? 0 : sent->second.size();
    if (n != records)
    {
        FatalErrorInFunction
            << "rank " << rank << " returned " << label(records)
            << " values for the " << label(n) << " particle parts sent to it"
            << abort(FatalError);
    }
}

// ************************************************************************* //
