#pragma once

// Conversions between Python values and the C++ types of stplan, shared by the binding files. Every conversion
// that meets bad input throws stplan::world::InputError with one line naming the argument, which the module turns into
// a Python ValueError (Module.cpp).

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "stplan/benchmarks/EvalOptions.h"
#include "stplan/scenarios/ScenarioOptions.h"

namespace stplan::python
{
namespace py = pybind11;

/** \brief A C-contiguous float64 array, as the module hands arrays to Python and reads them from it. */
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

/** \brief (x, y) from any sequence of two finite numbers (a tuple, a list, a numpy array); what names the argument
    in the message ("start: expected two finite numbers (x, y), got ..."). */
Eigen::Vector2d toPoint(const py::handle &value, const std::string &what);

/** \brief value as a float64 array of shape (rows, columns) with every entry finite; an empty sequence is (0,
    columns). what names the argument and layout names the columns in the message ("tracks: expected an (m, 4)
    array of id, t, x, y, got shape (3,)"). */
DoubleArray toMatrix(const py::handle &value, py::ssize_t columns, const std::string &what, const std::string &layout);

/** \brief A new float64 array of shape (rows, columns), filled by the caller through data(). */
DoubleArray newMatrix(std::size_t rows, std::size_t columns);

/** \brief A point as a float64 array of shape (2,). */
DoubleArray pointArray(const Eigen::Vector2d &point);

/** \brief A setting's value as `--set key=value` would spell it: a bool as 1 or 0 (what the flags, the planner
    parameters and world_per_trial all accept), an integer in full, a float in Python's shortest round-trip form, a
    string as it is, a sequence of numbers joined by commas (circle=cx,cy,r). Throws world::InputError naming what for
    anything else. */
std::string settingText(const py::handle &value, const std::string &what);

/** \brief A dict of settings (or None) as key -> text (settingText); what names the argument. */
std::map<std::string, std::string> settingsMap(const py::handle &settings, const std::string &what);

/** \brief The --set settings of `stplan eval`, sorted as the command line sorts them: the closed-loop keys and
    planner.NAME into options (checked by EvalOptionTable), the rest into scenario (checked by the scenario that
    reads them). */
void splitSettings(const std::map<std::string, std::string> &settings, benchmarks::EvalOptions &options,
                   scenarios::ScenarioOptions &scenario);

/** \brief Whether key is a closed-loop setting (a row of EvalOptionTable) or a planner parameter (planner.NAME). */
bool isClosedLoopKey(const std::string &key);

/** \brief A whole number in [minimum, maximum] from a Python int (or any object with __index__); throws
    world::InputError "what: must be a whole number in [minimum, maximum], got VALUE" otherwise. */
long long toInteger(const py::handle &value, const std::string &what, long long minimum, long long maximum);

/** \brief A list of names from a comma-separated string ("ST,VO") or a sequence of strings; what names the
    argument. At least one name, none empty. */
std::vector<std::string> toNameList(const py::handle &value, const std::string &what);

/** \brief The folder that holds eth_ucy/ (the shipped sequences): $STPLAN_DATA_DIR when set, else the installed
    copy beside an installed module (PREFIX/share/stplan), else the source tree's data/. Needs the GIL. */
std::string dataDirectory();
}  // namespace stplan::python
