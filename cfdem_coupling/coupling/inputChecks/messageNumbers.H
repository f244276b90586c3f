/*---------------------------------------------------------------------------*\
  nearbed: CFD-DEM bedload in laminar channels

Description
    Numbers in the coupling's messages: six significant digits, whatever
    the precision of the stream they go to.

\*---------------------------------------------------------------------------*/

#ifndef messageNumbers_H
#define messageNumbers_H

#include <cstdio>
#include <string>

namespace nearbed
{

inline std::string g6(const double v)
{
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.6g", v);
    return buf;
}

//- A vector of three, as (x y z)
inline std::string g6(const double* v)
{
    return "(" + g6(v[0]) + " " + g6(v[1]) + " " + g6(v[2]) + ")";
}

} // End namespace nearbed

#endif
