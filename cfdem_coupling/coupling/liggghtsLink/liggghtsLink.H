/*---------------------------------------------------------------------------*\
  nearbed: CFD-DEM bedload in laminar channels

Class
    nearbed::liggghtsLink

Description
    The coupled solver's only contact with LIGGGHTS: creates the fork's
    LIGGGHTS (libliggghts_nearbed.so) on a duplicated communicator of the
    same ranks, runs the DEM input script, advances the DEM by whole runs
    ("run N pre no post no") and reads and writes the per-atom data of the
    particles of the fix nearbed/drag group.

    Plain C++ and MPI: this header names neither OpenFOAM nor LIGGGHTS
    types, and its implementation (liggghtsLink.cpp) is the only file of
    the coupling that includes LIGGGHTS headers.

    LIGGGHTS runs in its own directory (the case's DEM/): the process works
    there for the duration of every call into LIGGGHTS, so the paths of the
    DEM script (data files, dumps, restarts) are relative to it wherever the
    solver was started from.

SourceFiles
    liggghtsLink.cpp

\*---------------------------------------------------------------------------*/

#ifndef nearbed_liggghtsLink_H
#define nearbed_liggghtsLink_H

#include <mpi.h>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace LAMMPS_NS
{
    class LAMMPS;
    class FixNearbedDrag;
    class FixPropertyAtom;
}

namespace nearbed
{

class liggghtsLink
{
public:

    //- How LIGGGHTS is started
    struct options
    {
        //- Called after the script, before LIGGGHTS' init (whose checks of
        //  the atoms stop at the first bad one without naming it)
        std::function<void(const liggghtsLink&)> afterScript;

        //- Directory LIGGGHTS works in (absolute)
        std::string directory;

        //- Input script, relative to directory
        std::string script;

        //- LIGGGHTS log file, relative to directory
        std::string log = "log.liggghts";

        //- Screen output during the coupled runs: all of it, or only the
        //  lines of errors and warnings (the log keeps everything)
        bool quietRuns = true;

        //- "processors" command issued before the script, empty for none
        std::string processors;

        //- Index-style variables defined before the script (-var name value)
        std::vector<std::pair<std::string, std::string>> variables;

        //- The script resumes from a restart: the dumps it appends to lose
        //  their frames from the restart's step on, which the resumed run
        //  writes again (a run killed after its last restart wrote them)
        bool resumed = false;
    };

    //- What the fix needs from the coupling
    struct fixInfo
    {
        std::string id;
        std::string group;
        std::string model;
        double rhoFluid;
        double nu;
        bool fluidCoupled;
        bool bedCoupled;
        bool usesVoidFraction;
        //- Another fix reads the void fraction at the particles (the
        //  suspension's dashpots of fix nearbed/lubrication)
        bool othersReadVoidFraction;
        bool usesBed;
        //- The fix reads the bed elevation (its law, or keyword buried)
        bool needsBed;
        //- none | plane | particles | coupled
        std::string bedSource;
    };


private:

    LAMMPS_NS::LAMMPS* lmp_;
    MPI_Comm comm_;
    options opts_;
    bool firstRun_;

    // Cached on every refresh(): the fix and the coupled per-atom properties
    LAMMPS_NS::FixNearbedDrag* fix_;
    std::vector<std::string> propertyNames_;
    std::vector<int> propertyWidths_;
    std::vector<LAMMPS_NS::FixPropertyAtom*> properties_;

    //- The screen stream of the quiet runs (errors and warnings only)
    void* quietScreen_;
    void* fullScreen_;

    //- Resumed: cut every dump appended to as one text file to its frames
    //  before the present step (rank 0, in the DEM directory)
    void cutAppendedDumps();

    //- Run f in the DEM directory
    template<class F> void inDirectory(F f);

    //- Find the drag fix and the properties again (atoms and fixes may
    //  have been re-created by commands)
    void refresh();


public:

    liggghtsLink(MPI_Comm comm, const options& opts);

    ~liggghtsLink();

    liggghtsLink(const liggghtsLink&) = delete;
    void operator=(const liggghtsLink&) = delete;


    // Commands

        //- One LIGGGHTS command, in the DEM directory; the next run sets up
        //  again (a command may move, create or reorder atoms)
        void command(const std::string& line);

        //- A command that writes output and leaves the atoms as they are
        //  (write_dump): the next run goes on without a setup
        void output(const std::string& line);

        //- write_restart, with the forces of the present step (fix
        //  nearbed/drag hold_forces), so that the next run, here or in a
        //  resumed process, goes on with them rather than with a setup's
        void writeRestart(const std::string& file);

        //- Advance the DEM by nSteps (the first run sets up, the others
        //  continue with "pre no post no"; a first run with forces held
        //  sets up with "run 0" and goes on with the held forces)
        void run(long nSteps);

        //- Around a change of the drag fix's inputs between runs: the
        //  fix's share of the forces is replaced by the one of the new
        //  inputs, as a setup would (see fix nearbed/drag's doc page)
        void beginInputs();
        void endInputs();


    // The DEM's state

        double timeStep() const;
        long long step() const;
        double time() const;

        //- Global box and periodicity
        void box(double lo[3], double hi[3], int periodic[3]) const;

        //- This rank's sub-domain
        void subDomain(double lo[3], double hi[3]) const;

        //- Gravity of fix gravity; false if there is none
        bool gravity(double g[3]) const;

        //- Neighbour skin distance
        double skin() const;

        //- The drag fix (exactly one is required)
        fixInfo dragFix() const;


    // Local atoms of the drag fix's group

        //- Number of local atoms (of every group)
        int nLocal() const;

        //- Whether local atom i belongs to the drag fix's group
        bool coupled(int i) const;

        int tag(int i) const;
        const double* position(int i) const;
        const double* velocity(int i) const;
        double radius(int i) const;
        double mass(int i) const;

        //- Drag impulse of atom i over the window since the last reset
        double impulse(int i, int d) const;

        //- Drag correction A of atom i at the last step
        double dragCorrection(int i) const;

        //- Whether atom i is static: of the drag fix's group, moved by no
        //  time-integration fix
        bool isStatic(int i) const;

        //- Whether atom i's drag is held (fix keyword buried)
        bool dragHeld(int i) const;

        //- From now on the drag fix leaves the static atoms to the coupling
        void leaveStaticToCoupling();

        //- The drag fix's drag of n particles at rest in the given inputs
        //  (see FixNearbedDrag::coupled_drag): diameter, centre height z,
        //  fluid velocity, velocity (3 each), eps and zbed (may be null);
        //  gives the force (3 each) and the linear coefficient 3 pi mu D A
        void dragOf
        (
            int n, const double* diameter, const double* z, const double* uf,
            const double* v, const double* eps, const double* zbed,
            double* force, double* coeff
        );

        //- Length of the impulse window
        double impulseWindow() const;

        //- Start a new impulse window
        void resetImpulse();

        //- Handle of the per-atom property (fix property/atom) of that
        //  name and width (1 scalar, 3 vector); throws if there is none
        int property(const std::string& name, int width);

        //- Set property handle of local atom i to value[0 .. width-1]
        void setProperty(int handle, int i, const double* value);


    // What the DEM script left (the coupling's start-up checks)

        //- The value of variable name (index, string, loop: those that
        //  need no evaluation); false if there is none
        bool variable(const std::string& name, std::string& value) const;

        //- The processor grid of the last processors command (0 for *)
        //  and the grid in use
        void processorGrid(int requested[3], int used[3]) const;

        //- The boundary of each face of the box: p, f, s or m
        void boundary(char style[3][2]) const;

        //- Whether a pair style acts between the atoms (not pair_style none)
        bool contacts() const;
};

} // End namespace nearbed

#endif
