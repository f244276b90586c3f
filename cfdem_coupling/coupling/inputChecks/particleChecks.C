/*---------------------------------------------------------------------------*\
  nearbed: CFD-DEM bedload in laminar channels
\*---------------------------------------------------------------------------*/

#include "particleChecks.H"
#include "demScript.H"
#include "liggghtsLink.H"
#include "particleExchange.H"
#include "mathematicalConstants.H"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <cctype>
#include <set>
#include <unordered_map>
#include <vector>

#include "messageNumbers.H"
#include "stopIfAny.H"

namespace
{

// Lines of bad atoms listed per rank; the rest are counted
const int kMaxLines = 20;

using nearbed::g6;

bool finite3(const double* v)
{
    return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}




// Collects the lines of one rank, at most kMaxLines
struct report
{
    std::string text;
    int n = 0;

    void add(const std::string& line)
    {
        if (n++ < kMaxLines) text += "    " + line + "\n";
    }

    std::string str() const
    {
        if (n <= kMaxLines) return text;
        int me;
        MPI_Comm_rank(MPI_COMM_WORLD, &me);
        return text + "    ... and " + std::to_string(n - kMaxLines)
            + " more on rank " + std::to_string(me) + "\n";
    }
};


// An atom for the overlap search
struct ball
{
    double x[3];
    double r;
    int tag;
};


// Non-finite numbers in the Atoms and Velocities sections of a LIGGGHTS
// data file (read_data takes nan for a number, and puts an atom with a nan
// coordinate in a periodic direction on the box's lower face)
void checkDataFile(const std::string& dir, const std::string& file, report& bad)
{
    std::ifstream in(file[0] == '/' ? file : dir + "/" + file);
    // the columns of atom style sphere (granular), with image flags
    static const char* const atoms[] =
        {"id", "type", "diameter", "density", "x", "y", "z", "ix", "iy", "iz"};
    static const char* const velocities[] =
        {"id", "vx", "vy", "vz", "wx", "wy", "wz"};
    std::string line, section;
    for (int number = 1; std::getline(in, line); ++number)
    {
        std::istringstream words(line.substr(0, line.find('#')));
        std::vector<std::string> w;
        for (std::string x; words >> x;) w.push_back(x);
        if (w.empty()) continue;
        if (!std::isdigit(static_cast<unsigned char>(w[0][0])))
        {
            section = w[0];
            continue;
        }
        const bool isAtoms = section == "Atoms";
        if (!isAtoms && section != "Velocities") continue;
        const size_t named = isAtoms ? (w.size() == 7 || w.size() == 10 ? w.size() : 0)
                                     : (w.size() == 7 ? 7 : 0);
        for (size_t k = 1; k < w.size(); ++k)
        {
            char* end = nullptr;
            const double v = std::strtod(w[k].c_str(), &end);
            if (*end == '\0' && std::isfinite(v)) continue;
            const std::string column =
                k < named ? std::string(isAtoms ? atoms[k] : velocities[k])
              : "column " + std::to_string(k + 1);
            bad.add
            (
                "atom " + w[0] + " (" + file + " line " + std::to_string(number)
              + ", " + section + "): " + column + " = " + w[k]
              + " is not a finite number"
            );
        }
    }
}

} // End anonymous namespace


// * * * * * * * * * * * * * * * Global Functions  * * * * * * * * * * * * * //

void Foam::checkProcessorGrid
(
    const nearbed::liggghtsLink& dem,
    const std::string& given,
    const demScript& script
)
{
    if (given.empty()) return;
    int requested[3], used[3], want[3];
    dem.processorGrid(requested, used);
    if (std::sscanf(given.c_str(), "%d %d %d", &want[0], &want[1], &want[2]) != 3)
    {
        return;
    }
    if
    (
        requested[0] == want[0] && requested[1] == want[1]
     && requested[2] == want[2]
    )
    {
        return;
    }
    std::string asked;
    for (int d = 0; d < 3; ++d)
    {
        asked += (d ? " " : "")
            + (requested[d] ? std::to_string(requested[d]) : std::string("*"));
    }
    FatalErrorInFunction
        << "The DEM script " << script.describe().c_str() << " sets its own "
        << "processor grid (processors " << asked.c_str() << ", in use "
        << used[0] << " " << used[1] << " " << used[2] << "), but with "
        << "demProcessors matchFluid (couplingProperties, the default) the "
        << "coupling gives LIGGGHTS the fluid's grid " << given.c_str()
        << ": remove the processors command from the script, or set "
        << "demProcessors script" << exit(FatalError);
}


void Foam::checkParticles
(
    const fvMesh& mesh,
    const nearbed::liggghtsLink& dem,
    particleExchange& exchange,
    const demScript& script
)
{
    double lo[3], hi[3];
    int periodic[3];
    dem.box(lo, hi, periodic);
    char style[3][2];
    dem.boundary(style);
    const char* const axis = "xyz";

    // The numbers of the data files, then each atom's own values
    report bad;
    if (Pstream::master())
    {
        for (const std::string& f : script.dataFiles())
        {
            checkDataFile(script.directory(), f, bad);
        }
    }
    std::vector<ball> home;
    double rMax = 0;
    for (int i = 0; i < dem.nLocal(); ++i)
    {
        const std::string atom = "atom " + std::to_string(dem.tag(i)) + ": ";
        const double* x = dem.position(i);
        const double* v = dem.velocity(i);
        const double r = dem.radius(i);
        const double m = dem.mass(i);
        bool ok = true;
        if (!finite3(x))
        {
            bad.add(atom + "position " + g6(x) + " is not finite");
            ok = false;
        }
        if (!finite3(v))
        {
            bad.add(atom + "velocity " + g6(v) + " is not finite");
        }
        if (!(std::isfinite(r) && r > 0))
        {
            bad.add
            (
                atom + "radius " + g6(r) + ": must be finite and > 0 (a "
                "particle of the coupling has a volume)"
            );
            ok = false;
        }
        if (!(std::isfinite(m) && m > 0))
        {
            bad.add
            (
                atom + "mass " + g6(m) + ": must be finite and > 0 (density "
              + (r > 0 ? g6(m/(4.0/3*constant::mathematical::pi*r*r*r)) : std::string("?")) + ")"
            );
        }
        for (int d = 0; ok && d < 3; ++d)
        {
            if
            (
                (x[d] < lo[d] && style[d][0] == 'f')
             || (x[d] > hi[d] && style[d][1] == 'f')
            )
            {
                bad.add
                (
                    atom + axis[d] + " = " + g6(x[d]) + " is outside the DEM "
                    "box (" + g6(lo[d]) + " to " + g6(hi[d]) + ", boundary f)"
                );
                ok = false;
            }
        }
        if (ok)
        {
            home.push_back({{x[0], x[1], x[2]}, r, dem.tag(i)});
            rMax = std::max(rMax, r);
        }
    }

    // Overlaps: only contacts make them forces
    MPI_Allreduce(MPI_IN_PLACE, &rMax, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    if (dem.contacts() && rMax > 0)
    {
        // any two atoms overlapping beyond the bound are closer than h
        const scalar h = 2*rMax;

        // positions in the DEM box's periodic directions (the mesh's are
        // those, checked when the DEM is attached, after these checks)
        scalar len[3];
        for (direction d = 0; d < 3; ++d) len[d] = hi[d] - lo[d];
        const auto wrap = [&](point p)
        {
            for (direction d = 0; d < 3; ++d)
            {
                if (periodic[d]) p[d] -= len[d]*std::floor((p[d] - lo[d])/len[d]);
            }
            return p;
        };

        // the atoms to the ranks of their centres, and to those of every
        // box within h of them (points of the cube around the centre at
        // a spacing below every rank's box width)
        const boundBox mine(mesh.points(), false);
        scalar width = cmptMin(mine.span());
        reduce(width, minOp<scalar>());
        const int m = std::max(2, int(std::ceil(2*h/std::min(width, h))));
        nearbed::sparseExchange::buffers send;
        for (const ball& b : home)
        {
            const point c(b.x[0], b.x[1], b.x[2]);
            const label at = exchange.owner(wrap(c));
            if (at < 0) continue;   // outside the fluid domain: the gather says so
            std::set<label> ranks{at};
            for (int i = 0; i <= m && !exchange.ballInside(c, h); ++i)
            for (int j = 0; j <= m; ++j)
            for (int k = 0; k <= m; ++k)
            {
                const point p = c + vector(-h + 2*h*i/m, -h + 2*h*j/m, -h + 2*h*k/m);
                const label r = exchange.owner(wrap(p));
                if (r >= 0) ranks.insert(r);
            }
            for (const label r : ranks)
            {
                std::vector<double>& buf = send[r];
                buf.insert(buf.end(), {b.x[0], b.x[1], b.x[2], b.r, double(b.tag), double(r == at)});
            }
        }
        const nearbed::sparseExchange::buffers recv = exchange.exchange(send);

        std::vector<ball> all;
        std::vector<bool> isHome;
        for (const auto& from : recv)
        {
            const std::vector<double>& buf = from.second;
            for (size_t k = 0; k + 6 <= buf.size(); k += 6)
            {
                const point w = wrap(point(buf[k], buf[k+1], buf[k+2]));
                all.push_back({{w.x(), w.y(), w.z()}, buf[k+3], int(buf[k+4])});
                isHome.push_back(buf[k+5] > 0);
            }
        }

        // a cell list over the DEM box, cells at least h wide
        label n[3];
        for (direction d = 0; d < 3; ++d)
        {
            n[d] = std::max(label(1), label(std::floor(len[d]/h)));
        }
        const auto cellOf = [&](const double* x, label c[3])
        {
            for (direction d = 0; d < 3; ++d)
            {
                c[d] = label(std::floor((x[d] - lo[d])/len[d]*n[d]));
                c[d] = std::min(std::max(c[d], label(0)), n[d] - 1);
            }
        };
        std::unordered_map<long long, std::vector<label>> cells;
        for (size_t a = 0; a < all.size(); ++a)
        {
            label c[3];
            cellOf(all[a].x, c);
            cells[c[0] + n[0]*(c[1] + n[1]*static_cast<long long>(c[2]))].push_back(a);
        }

        for (size_t a = 0; a < all.size(); ++a)
        {
            if (!isHome[a]) continue;
            const ball& A = all[a];
            label c[3];
            cellOf(A.x, c);
            std::set<long long> near;
            for (int dx = -1; dx <= 1; ++dx)
            for (int dy = -1; dy <= 1; ++dy)
            for (int dz = -1; dz <= 1; ++dz)
            {
                const int off[3] = {dx, dy, dz};
                label e[3];
                bool inside = true;
                for (direction d = 0; d < 3; ++d)
                {
                    e[d] = c[d] + off[d];
                    if (periodic[d]) e[d] = (e[d] + n[d]) % n[d];
                    else if (e[d] < 0 || e[d] >= n[d]) inside = false;
                }
                if (inside) near.insert(e[0] + n[0]*(e[1] + n[1]*static_cast<long long>(e[2])));
            }
            for (const long long key : near)
            {
                const auto found = cells.find(key);
                if (found == cells.end()) continue;
                for (const label b : found->second)
                {
                    const ball& B = all[b];
                    if (B.tag <= A.tag) continue;   // each pair once, from A's rank
                    double d2 = 0;
                    for (direction d = 0; d < 3; ++d)
                    {
                        double dd = B.x[d] - A.x[d];
                        if (periodic[d]) dd -= len[d]*std::round(dd/len[d]);
                        d2 += dd*dd;
                    }
                    const double overlap = A.r + B.r - std::sqrt(d2);
                    const double dSmall = 2*std::min(A.r, B.r);
                    if (overlap > maxOverlap*dSmall)
                    {
                        bad.add
                        (
                            "atoms " + std::to_string(A.tag) + " and "
                          + std::to_string(B.tag) + " overlap by " + g6(overlap)
                          + " = " + g6(overlap/dSmall) + " of the smaller "
                            "diameter " + g6(dSmall) + ", more than "
                          + g6(maxOverlap) + " (the centre of one inside the "
                            "other: a contact at rest overlaps by far less)"
                        );
                    }
                }
            }
        }
    }

    std::string from;
    for (const auto& files : {script.dataFiles(), script.restartFiles()})
    {
        for (const std::string& f : files) from += (from.empty() ? "" : ", ") + f;
    }
    nearbed::stopIfAny
    (
        MPI_COMM_WORLD,
        bad.str(),
        "Atoms of the DEM that no run can start from: correct them in the DEM "
        "script " + script.describe()
      + (from.empty() ? std::string() : " or the file it reads (" + from + ")")
    );
}

// ************************************************************************* //
