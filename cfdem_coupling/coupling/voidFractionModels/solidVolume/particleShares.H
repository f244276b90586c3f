/*---------------------------------------------------------------------------*\
  nearbed: CFD-DEM bedload in laminar channels

Class
    Foam::particleShares

Description
    The shares of each particle's volume among the cells (the parts of the
    void-fraction model), kept from the deposit that split the particles for
    what the next coupling step's particles read: with interpolation shares
    a particle reads a field as the mean of its cells' values weighted as
    its volume went to them, the kernel it gives through.

    Parts in another rank's cells were sent there by the deposit and located
    by that rank; it keeps their cells in the order received and sends back
    a field's values in that order (the reverse of the deposit's exchange:
    no search), while this rank keeps the particle and the weight of each
    part in the order sent. The same records carry per-particle values to
    the cells again (depositTotals): the deposit of the particles' parts
    without the split.

    Valid while the particles are those of the deposit: the coupling reads
    at the start of a step the particles the last step's deposit split.

SourceFiles
    particleShares.C

\*---------------------------------------------------------------------------*/

#ifndef particleShares_H
#define particleShares_H

#include "DynamicList.H"
#include "Field.H"
#include "volFields.H"
#include "voidFractionModel.H"
#include "particleExchange.H"

namespace Foam
{

class particleShares
{
    particleExchange& exchange_;

    //- Parts in this rank's cells, of particle i in [start_[i], start_[i+1])
    DynamicList<label> start_;
    DynamicList<label> cell_;
    DynamicList<scalar> weight_;

    //- Parts in other ranks' cells, by rank: the particle and the weight of
    //  each, in the order sent
    std::map<int, DynamicList<label>> sentParticle_;
    std::map<int, DynamicList<scalar>> sentWeight_;

    //- Other ranks' parts in this rank's cells, by rank: the cell of each,
    //  in the order received
    std::map<int, DynamicList<label>> receivedCell_;

    //- A buffer from rank holds one record per part kept for it (in
    //  kept); what: how those parts came to be kept, for the message
    static void checkRecords
    (
        const std::map<int, DynamicList<label>>& kept,
        const int rank,
        const size_t records,
        const char* what
    );

    //- A value's components onto a buffer, and the k-th value of one
    template<class Type>
    static void pack(std::vector<double>& buf, const Type& v)
    {
        for (direction d = 0; d < pTraits<Type>::nComponents; ++d)
        {
            buf.push_back(component(v, d));
        }
    }

    template<class Type>
    static Type unpack(const std::vector<double>& buf, const label k)
    {
        const direction n = pTraits<Type>::nComponents;
        Type v;
        for (direction d = 0; d < n; ++d) setComponent(v, d) = buf[n*k + d];
        return v;
    }

public:

    explicit particleShares(particleExchange& exchange);

    //- Forget the shares (a new deposit starts)
    void clear();

    //- The parts of the next particle (particles are added in order)
    void add(const voidFractionModel::parts& p);

    //- Another rank's part, in the order received from it, is in cell c
    void received(const int rank, const label c)
    {
        receivedCell_[rank].append(c);
    }

    //- Particles with shares
    label size() const { return start_.size() ? start_.size() - 1 : 0; }

    //- Sum over particle i's parts in this rank's cells of weight x value
    template<class Type>
    Type local(const UList<Type>& values, const label i) const
    {
        Type sum = Zero;
        for (label k = start_[i]; k < start_[i+1]; ++k)
        {
            sum += weight_[k]*values[cell_[k]];
        }
        return sum;
    }

    //- Per particle, the sum over its parts in other ranks' cells of
    //  weight x the field there (collective: every rank calls it)
    template<class Type>
    tmp<Field<Type>> remote(const UList<Type>& values) const;

    //- The cell totals of per-particle values shared as the volume was:
    //  totals[c] = sum over the particles' parts in c of weight x value
    //  (collective)
    template<class Type>
    void depositTotals(const UList<Type>& perParticle, Field<Type>& totals) const;
};

} // End namespace Foam


// * * * * * * * * * * * * * * * * Templates * * * * * * * * * * * * * * * * //

template<class Type>
Foam::tmp<Foam::Field<Type>> Foam::particleShares::remote
(
    const UList<Type>& values
) const
{
    const direction n = pTraits<Type>::nComponents;
    nearbed::sparseExchange::buffers send;
    for (const auto& from : receivedCell_)
    {
        std::vector<double>& buf = send[from.first];
        buf.reserve(n*from.second.size());
        for (const label c : from.second) pack(buf, values[c]);
    }
    const nearbed::sparseExchange::buffers recv = exchange_.exchange(send);

    tmp<Field<Type>> tsum(new Field<Type>(size(), Zero));
    Field<Type>& sum = tsum.ref();
    for (const auto& from : recv)
    {
        checkRecords(sentParticle_, from.first, from.second.size()/n, "sent to it");
        const DynamicList<label>& who = sentParticle_.at(from.first);
        const DynamicList<scalar>& w = sentWeight_.at(from.first);
        forAll(who, k) sum[who[k]] += w[k]*unpack<Type>(from.second, k);
    }
    return tsum;
}


template<class Type>
void Foam::particleShares::depositTotals
(
    const UList<Type>& perParticle,
    Field<Type>& totals
) const
{
    const direction n = pTraits<Type>::nComponents;
    totals = Zero;
    for (label i = 0; i < size(); ++i)
    {
        for (label k = start_[i]; k < start_[i+1]; ++k)
        {
            totals[cell_[k]] += weight_[k]*perParticle[i];
        }
    }
    nearbed::sparseExchange::buffers send;
    for (const auto& to : sentParticle_)
    {
        const DynamicList<scalar>& w = sentWeight_.at(to.first);
        std::vector<double>& buf = send[to.first];
        buf.reserve(n*to.second.size());
        forAll(to.second, k) pack(buf, Type(w[k]*perParticle[to.second[k]]));
    }
    const nearbed::sparseExchange::buffers recv = exchange_.exchange(send);
    for (const auto& from : recv)
    {
        checkRecords
        (
            receivedCell_, from.first, from.second.size()/n,
            "received from it in the deposit"
        );
        const DynamicList<label>& cells = receivedCell_.at(from.first);
        forAll(cells, k) totals[cells[k]] += unpack<Type>(from.second, k);
    }
}

#endif
