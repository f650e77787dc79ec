#include "Conversions.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "stplan/benchmarks/EvalOptionTable.h"
#include "stplan/world/Exception.h"

#ifndef STPLAN_DATA_DIR
#define STPLAN_DATA_DIR "data"
#endif
#ifndef STPLAN_PYTHON_BUILD_DIR
#define STPLAN_PYTHON_BUILD_DIR ""
#endif
#ifndef STPLAN_PYTHON_TO_DATA
#define STPLAN_PYTHON_TO_DATA "../../../share/stplan"
#endif

namespace stplan::python
{
namespace
{
/** A short repr of value for a message (at most about 60 characters). */
std::string shortRepr(const py::handle &value)
{
    std::string text = py::repr(value).cast<std::string>();
    if (text.size() > 60)
        text = text.substr(0, 57) + "...";
    return text;
}

/** "(3,)", "(2, 4)": a numpy shape as Python prints it. */
std::string shapeText(const py::array &array)
{
    std::string text = "(";
    for (py::ssize_t i = 0; i < array.ndim(); ++i)
        text += (i > 0 ? ", " : "") + std::to_string(array.shape(i));
    return text + (array.ndim() == 1 ? ",)" : ")");
}

/** The int that value's __index__ gives (Python's operator.index); throws the Python error if it fails. */
py::int_ indexOf(const py::handle &value)
{
    PyObject *index = PyNumber_Index(value.ptr());
    if (index == nullptr)
        throw py::error_already_set();
    return py::reinterpret_steal<py::int_>(index);
}

/** Whether value is a number a setting can hold: an int, a float, a bool or a numpy scalar (not a string). */
bool isNumber(const py::handle &value)
{
    return !py::isinstance<py::str>(value) && (py::hasattr(value, "__index__") || py::hasattr(value, "__float__"));
}

/** value as a float64 array, or a null handle when numpy cannot convert it. */
DoubleArray asArray(const py::handle &value)
{
    return DoubleArray::ensure(value);
}
}  // namespace

Eigen::Vector2d toPoint(const py::handle &value, const std::string &what)
{
    const DoubleArray array = asArray(value);
    if (!array || array.ndim() != 1 || array.size() != 2)
        throw world::InputError(what + ": expected two numbers (x, y), got " + shortRepr(value));
    const Eigen::Vector2d point(array.at(0), array.at(1));
    if (!point.allFinite())
        throw world::InputError(what + ": expected two finite numbers (x, y), got " + shortRepr(value));
    return point;
}

DoubleArray toMatrix(const py::handle &value, py::ssize_t columns, const std::string &what, const std::string &layout)
{
    DoubleArray array = asArray(value);
    if (!array)
        throw world::InputError(what + ": expected " + layout + ", got " + shortRepr(value));
    // [] (shape (0,)) and np.empty((0, columns)) are no rows.
    const bool noRows = array.size() == 0 && (array.ndim() == 1 || (array.ndim() == 2 && array.shape(0) == 0));
    if (noRows)
        return DoubleArray(std::vector<py::ssize_t>{0, columns});
    if (array.ndim() != 2 || array.shape(1) != columns)
        throw world::InputError(what + ": expected " + layout + ", got shape " + shapeText(array));
    const double *data = array.data();
    for (py::ssize_t i = 0; i < array.size(); ++i)
        if (!std::isfinite(data[i]))
        {
            const py::ssize_t row = i / columns;
            throw world::InputError(what + " row " + std::to_string(row) + ": not a finite number in column " +
                                    std::to_string(i % columns));
        }
    return array;
}

DoubleArray newMatrix(std::size_t rows, std::size_t columns)
{
    return DoubleArray(std::vector<py::ssize_t>{static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(columns)});
}

DoubleArray pointArray(const Eigen::Vector2d &point)
{
    DoubleArray array(std::vector<py::ssize_t>{2});
    array.mutable_at(0) = point.x();
    array.mutable_at(1) = point.y();
    return array;
}

std::string settingText(const py::handle &value, const std::string &what)
{
    if (py::isinstance<py::bool_>(value))
        return value.cast<bool>() ? "1" : "0";
    if (py::isinstance<py::str>(value))
        return value.cast<std::string>();
    // A list, a tuple or an array of numbers: comma-separated (circle=cx,cy,r).
    if (py::isinstance<py::array>(value) || py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value))
    {
        std::string joined;
        for (const py::handle item : py::iter(value))
        {
            if (!isNumber(item))
                throw world::InputError(what + ": a sequence must hold numbers only, got " + shortRepr(value));
            joined += (joined.empty() ? "" : ",") + settingText(item, what);
        }
        return joined;
    }
    if (py::hasattr(value, "__index__"))
        return py::str(indexOf(value)).cast<std::string>();
    if (py::hasattr(value, "__float__"))
        return py::repr(py::float_(py::reinterpret_borrow<py::object>(value))).cast<std::string>();
    throw world::InputError(what + ": expected a number, a bool or a string, got " + shortRepr(value));
}

std::map<std::string, std::string> settingsMap(const py::handle &settings, const std::string &what)
{
    std::map<std::string, std::string> map;
    if (settings.is_none())
        return map;
    if (!py::hasattr(settings, "items"))
        throw world::InputError(what + ": expected a dict of key: value, got " + shortRepr(settings));
    for (const py::handle item : settings.attr("items")())
    {
        const py::tuple pair = py::reinterpret_borrow<py::tuple>(item);
        if (!py::isinstance<py::str>(pair[0]))
            throw world::InputError(what + ": keys must be strings, got " + shortRepr(pair[0]));
        const std::string key = pair[0].cast<std::string>();
        map[key] = settingText(pair[1], what + "['" + key + "']");
    }
    return map;
}

bool isClosedLoopKey(const std::string &key)
{
    if (key.rfind("planner.", 0) == 0)
        return true;
    for (const auto &row : benchmarks::EvalOptionTable::rows())
        if (key == row.key)
            return true;
    return false;
}

void splitSettings(const std::map<std::string, std::string> &settings, benchmarks::EvalOptions &options,
                   scenarios::ScenarioOptions &scenario)
{
    for (const auto &[key, value] : settings)
        if (!benchmarks::EvalOptionTable::set(key, value, options))
            scenario.overrides[key] = value;  // checked by the scenario that reads it
}

long long toInteger(const py::handle &value, const std::string &what, long long minimum, long long maximum)
{
    const std::string range = "[" + std::to_string(minimum) + ", " + std::to_string(maximum) + "]";
    if (py::isinstance<py::bool_>(value) || !py::hasattr(value, "__index__"))
        throw world::InputError(what + ": must be a whole number in " + range + ", got " + shortRepr(value));
    const py::int_ index = indexOf(value);
    int overflow = 0;
    const long long number = PyLong_AsLongLongAndOverflow(index.ptr(), &overflow);
    if (overflow != 0 || number < minimum || number > maximum)
        throw world::InputError(what + ": must be a whole number in " + range + ", got " + shortRepr(value));
    return number;
}

std::vector<std::string> toNameList(const py::handle &value, const std::string &what)
{
    std::vector<std::string> names;
    if (py::isinstance<py::str>(value))
    {
        std::stringstream text(value.cast<std::string>());
        std::string name;
        while (std::getline(text, name, ','))
            names.push_back(name);
        if (!value.cast<std::string>().empty() && value.cast<std::string>().back() == ',')
            names.emplace_back();
    }
    else if (py::isinstance<py::sequence>(value))
    {
        for (const py::handle item : value)
        {
            if (!py::isinstance<py::str>(item))
                throw world::InputError(what + ": expected names (strings), got " + shortRepr(item));
            names.push_back(item.cast<std::string>());
        }
    }
    else
        throw world::InputError(what + ": expected a name, a comma-separated list or a list of names, got " +
                                shortRepr(value));
    if (names.empty())
        throw world::InputError(what + ": needs at least one name");
    for (const auto &name : names)
        if (name.empty())
            throw world::InputError(what + ": empty name in " + shortRepr(value));
    return names;
}

std::string dataDirectory()
{
    if (const char *environment = std::getenv("STPLAN_DATA_DIR"))
        return environment;
    namespace fs = std::filesystem;
    const fs::path module = py::module_::import("stplan").attr("__file__").cast<std::string>();
    const fs::path folder = module.parent_path();
    std::error_code error;
    if (!fs::equivalent(folder, STPLAN_PYTHON_BUILD_DIR, error))
    {
        const fs::path installed = (folder / STPLAN_PYTHON_TO_DATA).lexically_normal();
        if (fs::is_directory(installed / "eth_ucy", error))
            return installed.string();
    }
    return STPLAN_DATA_DIR;
}
}  // namespace stplan::python
