/*---------------------------------------------------------------------------*\
  nearbed: CFD-DEM bedload in laminar channels

    liggghtsLink: LIGGGHTS in-process on the coupled solver's ranks (see
    liggghtsLink.H). The only file of the coupling with LIGGGHTS headers.

\*---------------------------------------------------------------------------*/

#include "liggghtsLink.H"

#include <cstdio>
#include <cstdlib>
#include <cerrno>
#include <cstring>
#include <fenv.h>
#include <stdexcept>
#include <unistd.h>

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "fix_gravity.h"
#include "fix_nearbed_drag.h"
#include "fix_nearbed_lubrication.h"
#include "fix_property_atom.h"
#include "force.h"
#include "group.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"
#include "neighbor.h"
#include "output.h"
#include "dump.h"
#include "update.h"
#include "variable.h"

using namespace LAMMPS_NS;

namespace nearbed
{

namespace
{

static_assert(sizeof(tagint) == sizeof(int), "atom tags are handled as int");

// A screen stream for the quiet coupled runs: LIGGGHTS writes its screen
// output line by line; the lines of errors and warnings go to stderr, the
// rest is dropped (the log file has all of it).
struct lineFilter
{
    std::string line;
};

ssize_t filterWrite(void* cookie, const char* buf, size_t size)
{
    lineFilter& f = *static_cast<lineFilter*>(cookie);
    for (size_t k = 0; k < size; ++k)
    {
        f.line += buf[k];
        if (buf[k] == '\n')
        {
            if (f.line.compare(0, 5, "ERROR") == 0 || f.line.compare(0, 7, "WARNING") == 0)
            {
                fputs(f.line.c_str(), stderr);
                fflush(stderr);
            }
            f.line.clear();
        }
    }
    return size;
}

int filterClose(void* cookie)
{
    lineFilter* f = static_cast<lineFilter*>(cookie);
    if (!f->line.empty()) filterWrite(cookie, "\n", 1);
    delete f;
    return 0;
}

FILE* openLineFilter()
{
    cookie_io_functions_t io = {nullptr, filterWrite, nullptr, filterClose};
    return fopencookie(new lineFilter, "w", io);
}

FixPropertyAtom* findProperty(LAMMPS* lmp, const char* name, bool vector)
{
    return static_cast<FixPropertyAtom*>
    (
        lmp->modify->find_fix_property
        (
            name, "property/atom", vector ? "vector" : "scalar",
            vector ? 3 : 0, 0, "nearbedFoam", false
        )
    );
}

} // End anonymous namespace


// LIGGGHTS is run with the floating-point traps of the host (OpenFOAM's
// FOAM_SIGFPE) off: its code relies on IEEE arithmetic (an infinity where a
// bound is absent, 0/0 tested afterwards); the traps are restored, with
// clear flags, when it returns.
template<class F>
void liggghtsLink::inDirectory(F f)
{
    const int traps = fegetexcept();
    fedisableexcept(FE_ALL_EXCEPT);

    char here[4096];
    if (!getcwd(here, sizeof(here)))
    {
        throw std::runtime_error("liggghtsLink: cannot read the working directory");
    }
    if (chdir(opts_.directory.c_str()) != 0)
    {
        throw std::runtime_error
        (
            "cannot enter the DEM directory " + opts_.directory
        );
    }
    f();
    feclearexcept(FE_ALL_EXCEPT);
    if (traps != -1) feenableexcept(traps);
    if (chdir(here) != 0)
    {
        throw std::runtime_error(std::string("cannot return to ") + here);
    }
}


liggghtsLink::liggghtsLink(MPI_Comm comm, const options& opts)
:
    lmp_(nullptr),
    comm_(MPI_COMM_NULL),
    opts_(opts),
    firstRun_(true),
    fix_(nullptr),
    quietScreen_(nullptr),
    fullScreen_(nullptr)
{
    MPI_Comm_dup(comm, &comm_);

    // a resumed run appends to the log of the runs before it (the command
    // line's -log starts it afresh)
    std::vector<std::string> args =
        {"liggghts", "-log", opts_.resumed ? "none" : opts_.log, "-echo", "log"};
    for (const auto& v : opts_.variables)
    {
        args.push_back("-var");
        args.push_back(v.first);
        args.push_back(v.second);
    }
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(&a[0]);

    inDirectory([&]()
    {
        lmp_ = new LAMMPS(static_cast<int>(argv.size()), argv.data(), comm_);
        if (opts_.resumed) lmp_->input->one(("log " + opts_.log + " append").c_str());
        if (!opts_.processors.empty())
        {
            lmp_->input->one(("processors " + opts_.processors).c_str());
        }
        lmp_->input->file(opts_.script.c_str());
        // before init, which opens the dumps
        if (opts_.resumed) cutAppendedDumps();
        // settle the fixes' derived settings (gravity vector, property
        // fixes) before the coupling reads them
        if (opts_.afterScript) opts_.afterScript(*this);
        lmp_->init();
    });

    fullScreen_ = lmp_->screen;
    if (opts_.quietRuns && lmp_->screen) quietScreen_ = openLineFilter();

    refresh();
}


void liggghtsLink::cutAppendedDumps()
{
    if (lmp_->comm->me != 0) return;
    const bigint step = lmp_->update->ntimestep;
    for (int d = 0; d < lmp_->output->ndump; ++d)
    {
        const char* file = lmp_->output->dump[d]->appended_text_file();
        if (!file) continue;
        FILE* fp = fopen(file, "r+");
        if (!fp) continue;      // nothing written yet
        // the offset of the first frame at or after step
        char line[4096];
        long cut = -1, at = 0;
        long frames = 0, dropped = 0;
        bool stepNext = false;
        while (fgets(line, sizeof(line), fp))
        {
            if (stepNext)
            {
                stepNext = false;
                ++frames;
                if (std::atoll(line) >= step)
                {
                    ++dropped;
                    if (cut < 0) cut = at;
                }
            }
            else if (std::strncmp(line, "ITEM: TIMESTEP", 14) == 0)
            {
                stepNext = true;
                at = ftell(fp) - long(std::strlen(line));
            }
        }
        const int failed = (cut >= 0) ? ftruncate(fileno(fp), cut) : 0;
        fclose(fp);
        if (failed != 0)
        {
            throw std::runtime_error
            (
                std::string("cannot cut the dump ") + file + " to the frames "
                "before the restart's step: " + std::strerror(errno)
            );
        }
        if (dropped == 0) continue;
        for (FILE* out : {lmp_->screen, lmp_->logfile})
        {
            if (!out) continue;
            fprintf
            (
                out, "Coupling: resumed at step %lld: %ld of the %ld frames of "
                "%s were at or after it; they are written again\n",
                static_cast<long long>(step), dropped, frames, file
            );
        }
    }
}


liggghtsLink::~liggghtsLink()
{
    if (lmp_)
    {
        if (fullScreen_) lmp_->screen = static_cast<FILE*>(fullScreen_);
        inDirectory([&]() { delete lmp_; });
    }
    if (quietScreen_) fclose(static_cast<FILE*>(quietScreen_));
    if (comm_ != MPI_COMM_NULL) MPI_Comm_free(&comm_);
}


void liggghtsLink::refresh()
{
    const int nFix = lmp_->modify->n_fixes_style("nearbed/drag");
    if (nFix != 1)
    {
        throw std::runtime_error
        (
            "the DEM script must define exactly one fix nearbed/drag, found "
          + std::to_string(nFix)
        );
    }
    fix_ = static_cast<FixNearbedDrag*>(lmp_->modify->find_fix_style("nearbed/drag", 0));
    for (size_t h = 0; h < properties_.size(); ++h)
    {
        properties_[h] =
            findProperty(lmp_, propertyNames_[h].c_str(), propertyWidths_[h] == 3);
        if (!properties_[h])
        {
            throw std::runtime_error
            (
                "the DEM has no per-atom property " + propertyNames_[h]
              + " any more (deleted by a command?)"
            );
        }
    }
}


void liggghtsLink::command(const std::string& line)
{
    inDirectory([&]() { lmp_->input->one(line.c_str()); });
    refresh();
    // a command may move atoms between ranks or reorder them (write_restart
    // does): the forces and neighbour lists of the last run no longer hold,
    // so the next run sets up again
    firstRun_ = true;
}


void liggghtsLink::output(const std::string& line)
{
    inDirectory([&]() { lmp_->input->one(line.c_str()); });
    refresh();
}


void liggghtsLink::writeRestart(const std::string& file)
{
    inDirectory([&]()
    {
        fix_->hold_forces();
        lmp_->input->one(("write_restart " + file).c_str());
    });
    refresh();
    firstRun_ = true;
}


void liggghtsLink::run(long nSteps)
{
    // Every run writes its first and last step to the log: the coupling's runs of a few steps
    // would fill it with them (about 700 bytes a fluid step). The log keeps the runs that set
    // up (the first, and the first after a restart) and those that reach a thermo step of the
    // script (thermo N, N > 0; every run with a thermo of another kind)
    FILE* log = lmp_->logfile;
    const long long every = lmp_->output->thermo_every;
    const long long from = lmp_->update->ntimestep;
    if (!firstRun_ && every > 0 && from/every == (from + nSteps)/every) lmp_->logfile = nullptr;
    if (quietScreen_) lmp_->screen = static_cast<FILE*>(quietScreen_);
    if (firstRun_ && fix_->forces_held())
    {
        // the setup rebuilds what the restart's exchange of atoms left
        // stale (neighbour lists, ghosts); its forces are replaced by the
        // held ones, which the run that went on would have used
        inDirectory([&]()
        {
            lmp_->input->one("run 0 post no");
            fix_->restore_forces();
        });
        firstRun_ = false;
    }
    const std::string cmd =
        "run " + std::to_string(nSteps) + (firstRun_ ? "" : " pre no post no");
    inDirectory([&]() { lmp_->input->one(cmd.c_str()); });
    lmp_->logfile = log;
    if (quietScreen_)
    {
        fflush(lmp_->screen);
        lmp_->screen = static_cast<FILE*>(fullScreen_);
    }
    firstRun_ = false;
}


void liggghtsLink::beginInputs()
{
    if (!firstRun_) inDirectory([&]() { fix_->begin_input_update(); });
}


void liggghtsLink::endInputs()
{
    if (!firstRun_) inDirectory([&]() { fix_->end_input_update(); });
}


double liggghtsLink::timeStep() const { return lmp_->update->dt; }

long long liggghtsLink::step() const { return lmp_->update->ntimestep; }

double liggghtsLink::time() const { return lmp_->update->get_cur_time(); }


void liggghtsLink::box(double lo[3], double hi[3], int periodic[3]) const
{
    for (int d = 0; d < 3; ++d)
    {
        lo[d] = lmp_->domain->boxlo[d];
        hi[d] = lmp_->domain->boxhi[d];
        periodic[d] = lmp_->domain->periodicity[d];
    }
}


void liggghtsLink::subDomain(double lo[3], double hi[3]) const
{
    for (int d = 0; d < 3; ++d)
    {
        lo[d] = lmp_->domain->sublo[d];
        hi[d] = lmp_->domain->subhi[d];
    }
}


bool liggghtsLink::gravity(double g[3]) const
{
    FixGravity* fg = static_cast<FixGravity*>(lmp_->modify->find_fix_style("gravity", 0));
    if (!fg) return false;
    fg->get_gravity(g);
    return true;
}


double liggghtsLink::skin() const { return lmp_->neighbor->skin; }


liggghtsLink::fixInfo liggghtsLink::dragFix() const
{
    fixInfo info;
    info.id = fix_->id;
    info.group = lmp_->group->names[fix_->igroup];
    info.model = fix_->model_name();
    info.rhoFluid = fix_->fluid_density();
    info.nu = fix_->kinematic_viscosity();
    info.fluidCoupled = fix_->fluid_is_coupled();
    info.bedCoupled = fix_->bed_is_coupled();
    info.usesVoidFraction = fix_->uses_void_fraction();
    info.othersReadVoidFraction = false;
    for (int k = 0; k < lmp_->modify->nfix; ++k)
    {
        const FixNearbedLubrication* lub =
            dynamic_cast<const FixNearbedLubrication*>(lmp_->modify->fix[k]);
        if (lub && lub->reads_void_fraction()) info.othersReadVoidFraction = true;
    }
    info.usesBed = fix_->uses_bed();
    info.needsBed = fix_->needs_bed();
    info.bedSource = fix_->bed_source_name();
    return info;
}


int liggghtsLink::nLocal() const { return lmp_->atom->nlocal; }

bool liggghtsLink::coupled(int i) const
{
    return lmp_->atom->mask[i] & fix_->groupbit;
}

int liggghtsLink::tag(int i) const { return lmp_->atom->tag[i]; }

const double* liggghtsLink::position(int i) const { return lmp_->atom->x[i]; }

const double* liggghtsLink::velocity(int i) const { return lmp_->atom->v[i]; }

double liggghtsLink::radius(int i) const { return lmp_->atom->radius[i]; }

double liggghtsLink::mass(int i) const { return lmp_->atom->rmass[i]; }

double liggghtsLink::impulse(int i, int d) const { return fix_->impulse(i, d); }

double liggghtsLink::dragCorrection(int i) const
{
    return fix_->array_atom[i][FixNearbedDrag::ACORR];
}

bool liggghtsLink::isStatic(int i) const { return fix_->is_static(i); }

bool liggghtsLink::dragHeld(int i) const
{
    return fix_->array_atom[i][FixNearbedDrag::HELD] != 0.0;
}

void liggghtsLink::leaveStaticToCoupling()
{
    inDirectory([&]() { fix_->leave_static_to_coupling(); });
}

void liggghtsLink::dragOf
(
    int n, const double* diameter, const double* z, const double* uf,
    const double* v, const double* eps, const double* zbed,
    double* force, double* coeff
)
{
    inDirectory([&]() { fix_->coupled_drag(n, diameter, z, uf, v, eps, zbed, force, coeff); });
}

double liggghtsLink::impulseWindow() const { return fix_->window_time(); }

void liggghtsLink::resetImpulse() { fix_->reset_impulse(); }


int liggghtsLink::property(const std::string& name, int width)
{
    FixPropertyAtom* p = findProperty(lmp_, name.c_str(), width == 3);
    if (!p)
    {
        throw std::runtime_error
        (
            "the DEM has no per-atom " + std::string(width == 3 ? "vector" : "scalar")
          + " property " + name + " (fix property/atom), which the coupling sets"
        );
    }
    // The first run's setup gives a property fix created since the last run
    // its default values (Modify::setup, "just_created"): the values the
    // coupling sets before that run must stay
    p->just_created = 0;
    propertyNames_.push_back(name);
    propertyWidths_.push_back(width);
    properties_.push_back(p);
    return static_cast<int>(properties_.size()) - 1;
}


void liggghtsLink::setProperty(int handle, int i, const double* value)
{
    FixPropertyAtom* p = properties_[handle];
    if (propertyWidths_[handle] == 1)
    {
        p->vector_atom[i] = value[0];
    }
    else
    {
        double* a = p->array_atom[i];
        a[0] = value[0]; a[1] = value[1]; a[2] = value[2];
    }
}


bool liggghtsLink::variable(const std::string& name, std::string& value) const
{
    Variable& v = *lmp_->input->variable;
    std::vector<char> n(name.begin(), name.end());
    n.push_back('\0');
    const int ivar = v.find(n.data());
    if (ivar < 0 || v.equalstyle(ivar) || v.atomstyle(ivar)) return false;
    const char* s = v.retrieve(n.data());
    if (!s) return false;
    value = s;
    return true;
}


void liggghtsLink::processorGrid(int requested[3], int used[3]) const
{
    for (int d = 0; d < 3; ++d)
    {
        requested[d] = lmp_->comm->user_procgrid[d];
        used[d] = lmp_->comm->procgrid[d];
    }
}


void liggghtsLink::boundary(char style[3][2]) const
{
    static const char names[] = "pfsm";
    for (int d = 0; d < 3; ++d)
    {
        for (int side = 0; side < 2; ++side)
        {
            style[d][side] = names[lmp_->domain->boundary[d][side]];
        }
    }
}


bool liggghtsLink::contacts() const { return lmp_->force->pair != nullptr; }

} // End namespace nearbed
