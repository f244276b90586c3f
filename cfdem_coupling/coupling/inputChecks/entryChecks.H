/*---------------------------------------------------------------------------*\
  nearbed: CFD-DEM bedload in laminar channels

Description
    The checked entries of nearbedFoam's dictionaries (controlDict,
    transportProperties, channelProperties) and of the coupling's
    (couplingProperties and its models' sub-dictionaries).

    A value that is not allowed stops the run with a FatalIOError that names
    the entry, the value given and what is allowed, e.g.
        entry 'checkInterval' = -3: must be a whole number >= 0 (...)
    with the file and line of the entry.  Nothing is clipped.  Every value is
    tested with std::isfinite before it is compared, so a NaN is reported
    instead of raising a floating-point exception in the comparison.

\*---------------------------------------------------------------------------*/

#ifndef nearbedEntryChecks_H
#define nearbedEntryChecks_H

#include "dictionary.H"

#include <cmath>

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

namespace Foam
{

//- True if every component of v is finite (neither NaN nor infinite)
template<class Type>
inline bool isFinite(const Type& v)
{
    for (direction d = 0; d < pTraits<Type>::nComponents; ++d)
    {
        if (!std::isfinite(component(v, d)))
        {
            return false;
        }
    }
    return true;
}


//- True if v is finite and > 0
inline bool isPositiveFinite(const scalar v)
{
    return std::isfinite(v) && v > 0;
}


//- The value of entry `key` of `dict`, returned if valid(value); otherwise
//  stop with a FatalIOError naming the entry, its value and `requirement`,
//  at the entry's line (the dictionary's when it has no such entry: a
//  default or a value derived from it)
template<class Type, class Predicate>
inline Type checkEntry
(
    const dictionary& dict,
    const word& key,
    const Type& value,
    const Predicate& valid,
    const string& requirement
)
{
    if (!valid(value))
    {
        const entry* e = dict.findEntry(key, keyType::LITERAL);
        if (e && e->isStream())
        {
            FatalIOErrorInFunction(e->stream())
                << "entry '" << key << "' = " << value << ": must be "
                << requirement.c_str() << exit(FatalIOError);
        }
        FatalIOErrorInFunction(dict)
            << "entry '" << key << "' = " << value << ": must be "
            << requirement.c_str() << exit(FatalIOError);
    }
    return value;
}


//- Entry `key` of `dict` (`deflt` when absent), checked by checkEntry
template<class Type, class Predicate>
inline Type getChecked
(
    const dictionary& dict,
    const word& key,
    const Type& deflt,
    const Predicate& valid,
    const string& requirement
)
{
    return checkEntry
    (
        dict, key, dict.getOrDefault<Type>(key, deflt), valid, requirement
    );
}


//- A whole-number entry in [lower, upper] (`deflt` when absent), read as a
//  number so that 2.5 is reported as such; `requirement` as in checkEntry
inline label getWhole
(
    const dictionary& dict,
    const word& key,
    const label deflt,
    const label lower,
    const label upper,
    const string& requirement
)
{
    return label
    (
        getChecked<scalar>
        (
            dict, key, deflt,
            [=](const scalar v)
            {
                return v == std::round(v) && v >= lower && v <= upper;
            },
            requirement
        )
    );
}

} // End namespace Foam

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

#endif

// ************************************************************************* //
