/*---------------------------------------------------------------------------*\
  nearbed: CFD-DEM bedload in laminar channels
\*---------------------------------------------------------------------------*/

#include "recordSegments.H"
#include "OSspecific.H"
#include "error.H"

#include <cstdlib>
#include <fstream>
#include <string>

void Foam::resumeRecordSegments
(
    const fileName& base,
    const word& file,
    const scalar t0,
    const scalar tolerance
)
{
    for (const fileName& d : readDir(base, fileName::DIRECTORY))
    {
        char* end = nullptr;
        const double t = std::strtod(d.c_str(), &end);
        if (end == d.c_str() || *end != '\0') continue;     // not a time
        if (t >= t0 - tolerance)
        {
            rmDir(base/d);
            continue;
        }
        const fileName path = base/d/file;
        std::ifstream in(path);
        if (!in) continue;
        const fileName cut = path + ".cut";
        std::ofstream out(cut);
        std::string line;
        bool dropped = false;
        while (std::getline(in, line))
        {
            if (!line.empty() && line[0] != '#')
            {
                const double time = std::strtod(line.c_str(), nullptr);
                if (time > t0 + tolerance)
                {
                    dropped = true;
                    continue;
                }
            }
            out << line << '\n';
        }
        out.close();
        if (!out)
        {
            FatalErrorInFunction
                << "Cannot write " << cut << " (is the disk full?)"
                << exit(FatalError);
        }
        if (!dropped) rm(cut);
        else if (!mv(cut, path))
        {
            FatalErrorInFunction
                << "Cannot rename " << cut << " to " << path << exit(FatalError);
        }
    }
}

// ************************************************************************* //
