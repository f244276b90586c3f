/* ----------------------------------------------------------------------
   nearbed: printf-style formatting into a std::string, for the messages of fix nearbed/drag
   and of its stability checks (nearbed_stability.h)
---------------------------------------------------------------------- */

#ifndef NEARBED_FORMAT_H
#define NEARBED_FORMAT_H

#include <cstdarg>
#include <cstdio>
#include <string>

namespace nearbed {

//- The text of fmt with its arguments, cut at 1023 characters (every message is shorter).
__attribute__((format(printf, 1, 2))) inline std::string format(const char *fmt, ...)
{
  char buf[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof(buf), fmt, ap);
  va_end(ap);
  return buf;
}

}  // namespace nearbed

#endif
