/*---------------------------------------------------------------------------*\
  nearbed: CFD-DEM bedload in laminar channels
\*---------------------------------------------------------------------------*/

#include "demScript.H"
#include "liggghtsLink.H"
#include "error.H"

#include <algorithm>
#include <cctype>
#include <fstream>

namespace
{

// The words of a command line as LIGGGHTS splits them, the quotes of
// quoted arguments removed and their words split too (the commands of an
// if); the comment from # outside quotes dropped
std::vector<std::string> words(const std::string& line)
{
    std::vector<std::string> out;
    std::string w;
    char quote = 0;
    for (const char c : line)
    {
        if (!quote && c == '#') break;
        if (c == '"' || c == '\'')
        {
            if (!quote) quote = c;
            else if (quote == c) quote = 0;
        }
        if (c == '"' || c == '\'' || std::isspace(static_cast<unsigned char>(c)))
        {
            if (!w.empty()) out.push_back(w);
            w.clear();
        }
        else
        {
            w += c;
        }
    }
    if (!w.empty()) out.push_back(w);
    return out;
}


// s with ${name} and $c replaced by the DEM's values; false if one has
// none that is stored, or s holds $(...)
bool substitute(std::string& s, const nearbed::liggghtsLink& dem)
{
    std::string out;
    for (size_t k = 0; k < s.size(); ++k)
    {
        if (s[k] != '$' || k + 1 == s.size())
        {
            out += s[k];
            continue;
        }
        std::string name;
        if (s[k + 1] == '{')
        {
            const size_t end = s.find('}', k + 2);
            if (end == std::string::npos) return false;
            name = s.substr(k + 2, end - k - 2);
            k = end;
        }
        else if (s[k + 1] == '(')
        {
            return false;
        }
        else
        {
            name = s.substr(k + 1, 1);
            ++k;
        }
        std::string value;
        if (!dem.variable(name, value)) return false;
        out += value;
    }
    s = out;
    return true;
}

} // End anonymous namespace


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::demScript::demScript
(
    const std::string& dir,
    const std::string& script,
    const nearbed::liggghtsLink& dem
)
:
    dir_(dir)
{
    scan(script, dem);
}


// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

void Foam::demScript::scan
(
    const std::string& file,
    const nearbed::liggghtsLink& dem
)
{
    if (std::find(files_.begin(), files_.end(), file) != files_.end()) return;
    std::ifstream in(file[0] == '/' ? file : dir_ + "/" + file);
    if (!in) return;
    files_.push_back(file);

    const auto path = [&](const std::string& name, std::string& result)
    {
        result = name;
        if (substitute(result, dem)) return true;
        notFollowed_.push_back(file + ": " + name);
        return false;
    };

    std::string line, part;
    while (std::getline(in, part))
    {
        // a line ending in & goes on in the next
        const size_t last = part.find_last_not_of(" \t\r");
        if (last != std::string::npos && part[last] == '&')
        {
            line += part.substr(0, last) + ' ';
            continue;
        }
        line += part;
        const std::vector<std::string> w = words(line);
        line.clear();
        for (size_t k = 0; k + 1 < w.size(); ++k)
        {
            std::string name;
            if (w[k] == "variable" && k + 2 < w.size() && w[k + 2] == "index")
            {
                if (path(w[k + 1], name)
                 && std::find(index_.begin(), index_.end(), name) == index_.end())
                {
                    index_.push_back(name);
                }
            }
            else if ((w[k] == "include" && k == 0) || (w[k] == "jump" && w[k + 1] != "SELF"))
            {
                if (path(w[k + 1], name)) scan(name, dem);
            }
            else if (w[k] == "read_data" || w[k] == "read_restart")
            {
                std::vector<std::string>& list =
                    w[k] == "read_data" ? data_ : restarts_;
                if
                (
                    path(w[k + 1], name)
                 && std::ifstream(name[0] == '/' ? name : dir_ + "/" + name)
                 && std::find(list.begin(), list.end(), name) == list.end()
                )
                {
                    list.push_back(name);
                }
            }
        }
    }
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

std::string Foam::demScript::describe() const
{
    std::string s = files_.empty() ? std::string("?") : files_[0];
    if (files_.size() > 1)
    {
        s += " (with";
        for (size_t k = 1; k < files_.size(); ++k)
        {
            s += (k > 1 ? ", " : " ") + files_[k];
        }
        s += ")";
    }
    return s;
}


bool Foam::demScript::definesIndex(const std::string& name) const
{
    return std::find(index_.begin(), index_.end(), name) != index_.end();
}


// * * * * * * * * * * * * * * * Global Functions  * * * * * * * * * * * * * //

void Foam::checkDemVariables
(
    const dictionary& demVariables,
    const demScript& script
)
{
    for (const entry& e : demVariables)
    {
        if (script.definesIndex(e.keyword())) continue;
        std::string known;
        for (const std::string& name : script.indexVariables())
        {
            if (name.compare(0, 8, "nearbed_") == 0) continue;
            known += (known.empty() ? "" : " ") + name;
        }
        std::string unread;
        for (const std::string& name : script.notFollowed())
        {
            unread += (unread.empty() ? "" : ", ") + name;
        }
        // at the entry's line (a sub-dictionary has none of its own)
        if (e.isStream()) FatalIOErrorInFunction(e.stream());
        else FatalIOErrorInFunction(demVariables);
        FatalIOError
            << "entry 'demVariables' " << e.keyword() << ": the DEM script "
            << script.describe().c_str() << " defines no index variable "
            << e.keyword() << ", so the value given is not used as such: "
            << "give one of its index variables ("
            << (known.empty() ? std::string("none") : known).c_str()
            << "), or define it in the script (variable " << e.keyword()
            << " index <default>)";
        if (!unread.empty())
        {
            FatalIOError
                << " (files not read, their names hold variables of no "
                << "stored value: " << unread.c_str() << ")";
        }
        FatalIOError << exit(FatalIOError);
    }
}

// ************************************************************************* //
