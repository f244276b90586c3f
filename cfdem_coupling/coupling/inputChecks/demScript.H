/*---------------------------------------------------------------------------*\
  nearbed: CFD-DEM bedload in laminar channels

Class
    Foam::demScript

Description
    What a LIGGGHTS input script of the coupling defines, read from its text
    and that of the files it includes (include, jump to another file) after
    it has run: its index variables (variable NAME index ..., also within
    the quoted commands of an if) and the data files it reads (read_data,
    read_restart). Names with variables in them (include ${bed}.include)
    take the values the DEM holds after the script; a name that still holds
    one LIGGGHTS does not store ($(...), a variable of an equal style) is
    not followed, and listed.

    The start-up checks of the coupling (checkDemVariables, checkParticles)
    name these.

SourceFiles
    demScript.C

\*---------------------------------------------------------------------------*/

#ifndef nearbedDemScript_H
#define nearbedDemScript_H

#include "dictionary.H"

#include <string>
#include <vector>

namespace nearbed
{
    class liggghtsLink;
}

namespace Foam
{

class demScript
{
    //- The DEM directory
    std::string dir_;

    //- Files read: the script first, relative to the DEM directory
    std::vector<std::string> files_;

    //- Names of its index variables, in the order defined
    std::vector<std::string> index_;

    //- Data files (read_data) and restart files (read_restart) it names
    //  that exist
    std::vector<std::string> data_;
    std::vector<std::string> restarts_;

    //- File names not followed (variables of no stored value)
    std::vector<std::string> notFollowed_;

    //- Read file (relative to the DEM directory) and those it includes
    void scan(const std::string& file, const nearbed::liggghtsLink& dem);


public:

    //- Scan script (relative to dir) of the DEM that has run it
    demScript
    (
        const std::string& dir,
        const std::string& script,
        const nearbed::liggghtsLink& dem
    );

    const std::string& directory() const { return dir_; }
    const std::vector<std::string>& files() const { return files_; }
    const std::vector<std::string>& indexVariables() const { return index_; }
    const std::vector<std::string>& dataFiles() const { return data_; }
    const std::vector<std::string>& restartFiles() const { return restarts_; }
    const std::vector<std::string>& notFollowed() const { return notFollowed_; }

    //- "in.bedload (with grains.include, ...)": the files read, for messages
    std::string describe() const;

    //- Whether name is one of its index variables
    bool definesIndex(const std::string& name) const;
};


//- Stop unless every entry of demVariables (a sub-dictionary of
//  couplingProperties) is an index variable of the script: the DEM script
//  uses the value of any other name, if at all, not as given
void checkDemVariables(const dictionary& demVariables, const demScript& script);

} // End namespace Foam

#endif

// ************************************************************************* //
