// stplan.Scenario: scenarios by name or path (ScenarioCatalog, with the --set keys of `stplan eval` as a dict) and
// from numpy arrays (tracks, radii, static polygons, a boundary), with their contents as arrays.

#include <pybind11/stl.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <vector>

#include "Bindings.h"
#include "Conversions.h"
#include "stplan/benchmarks/ClosedLoopRunner.h"
#include "stplan/scenarios/InputLimits.h"
#include "stplan/scenarios/ScenarioCatalog.h"
#include "stplan/world/Exception.h"

namespace stplan::python
{
namespace
{
using scenarios::InputLimits;
using scenarios::Scenario;

/** A number as a message gives it: up to 10 significant digits. */
std::string number(double value)
{
    char buffer[32];
    std::snprintf(buffer, sizeof(buffer), "%.10g", value);
    return buffer;
}

std::string pointText(const Eigen::Vector2d &p)
{
    return "(" + number(p.x()) + ", " + number(p.y()) + ")";
}

/** value in [minimum, maximum], or SettingError(what, "must be a number in [minimum, maximum] UNIT, got value"). */
double requireIn(double value, double minimum, double maximum, const std::string &what, const std::string &unit)
{
    if (!(std::isfinite(value) && value >= minimum && value <= maximum))
        throw world::SettingError(what, "must be a number in [" + number(minimum) + ", " + number(maximum) + "] " +
                                            unit + ", got " + number(value));
    return value;
}

Eigen::Vector2d coordinate(const py::handle &value, const std::string &what)
{
    const Eigen::Vector2d p = toPoint(value, what);
    if (p.cwiseAbs().maxCoeff() > InputLimits::MAX_COORDINATE)
        throw world::SettingError(
            what, "coordinates must be within +-" + number(InputLimits::MAX_COORDINATE) + " m, got " + pointText(p));
    return p;
}

/** {"lower": (x0, y0), "upper": (x1, y1)} or {"center": (x, y), "radius": r} ("centre" also; "shape" optional). */
world::WorkspaceBoundary toBoundary(const py::handle &value)
{
    if (!py::isinstance<py::dict>(value))
        throw world::InputError(
            "boundary: expected a dict {'lower': (x0, y0), 'upper': (x1, y1)} or {'center': (x, y), "
            "'radius': r}");
    const py::dict fields = py::reinterpret_borrow<py::dict>(value);
    for (const auto &item : fields)
    {
        const std::string key = py::str(item.first).cast<std::string>();
        if (key != "shape" && key != "lower" && key != "upper" && key != "center" && key != "centre" && key != "radius")
            throw world::InputError("boundary: unknown key '" + key + "' (known: shape, lower, upper, center, radius)");
    }
    const bool rectangle = fields.contains("lower") || fields.contains("upper");
    const bool circle = fields.contains("center") || fields.contains("centre") || fields.contains("radius");
    std::string shape = rectangle && !circle ? "rectangle" : (circle && !rectangle ? "circle" : "");
    if (fields.contains("shape"))
    {
        const std::string given = py::str(fields["shape"]).cast<std::string>();
        if (given != "rectangle" && given != "circle")
            throw world::InputError("boundary: unknown shape '" + given + "' (expected rectangle or circle)");
        if (!shape.empty() && given != shape)
            throw world::InputError("boundary: shape " + given + " does not match its keys");
        shape = given;
    }
    if (shape == "rectangle")
    {
        if (!fields.contains("lower") || !fields.contains("upper"))
            throw world::InputError("boundary: a rectangle needs 'lower' and 'upper'");
        const Eigen::Vector2d lower = coordinate(fields["lower"], "boundary lower");
        const Eigen::Vector2d upper = coordinate(fields["upper"], "boundary upper");
        if (!(upper.x() > lower.x() && upper.y() > lower.y()))
            throw world::InputError("boundary: upper " + pointText(upper) + " must exceed lower " + pointText(lower) +
                                    " on both axes");
        return world::WorkspaceBoundary::rectangle(lower, upper);
    }
    if (shape == "circle")
    {
        const char *centerKey = fields.contains("centre") ? "centre" : "center";
        if (!fields.contains(centerKey) || !fields.contains("radius"))
            throw world::InputError("boundary: a circle needs 'center' and 'radius'");
        const Eigen::Vector2d center = coordinate(fields[centerKey], "boundary center");
        const double radius = requireIn(py::float_(fields["radius"]), InputLimits::MIN_LENGTH, InputLimits::MAX_LENGTH,
                                        "boundary radius", "m");
        return world::WorkspaceBoundary::circle(center, radius);
    }
    throw world::InputError("boundary: give either lower and upper (a rectangle) or center and radius (a circle)");
}

py::dict boundaryDict(const world::WorkspaceBoundary &boundary)
{
    py::dict dict;
    if (boundary.shape() == world::WorkspaceBoundary::Shape::RECTANGLE)
    {
        dict["shape"] = "rectangle";
        dict["lower"] = pointArray(boundary.lowerCorner());
        dict["upper"] = pointArray(boundary.upperCorner());
    }
    else
    {
        dict["shape"] = "circle";
        dict["center"] = pointArray(boundary.center());
        dict["radius"] = boundary.radius();
    }
    return dict;
}

/** The radius of each track id: one number for all, or a dict {id: radius} (ids it leaves out get the default). */
std::map<int, double> toRadii(const py::handle &value, const std::vector<int> &ids, double defaultRadius)
{
    std::map<int, double> radii;
    for (const int id : ids)
        radii[id] = defaultRadius;
    if (value.is_none())
        return radii;
    if (py::isinstance<py::dict>(value))
    {
        for (const auto &item : py::reinterpret_borrow<py::dict>(value))
        {
            const int id = static_cast<int>(
                toInteger(item.first, "radius key", std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
            if (radii.count(id) == 0)
                throw world::InputError("radius: no track has id " + std::to_string(id));
            radii[id] = requireIn(py::float_(py::reinterpret_borrow<py::object>(item.second)), InputLimits::MIN_LENGTH,
                                  InputLimits::MAX_LENGTH, "radius of id " + std::to_string(id), "m");
        }
        return radii;
    }
    const double radius = requireIn(py::float_(py::reinterpret_borrow<py::object>(value)), InputLimits::MIN_LENGTH,
                                    InputLimits::MAX_LENGTH, "radius", "m");
    for (auto &entry : radii)
        entry.second = radius;
    return radii;
}

/** The tracks of an (m, 4) array of id, t, x, y: one track per id, in the order of its first row, its samples in
    time order (rows of equal time keep their order: a jump). */
world::MovingObstacles toTracks(const DoubleArray &rows, const py::handle &radiusValue, double defaultRadius)
{
    const auto table = rows.unchecked<2>();
    std::vector<int> ids;
    std::map<int, std::vector<py::ssize_t>> rowsOf;
    for (py::ssize_t i = 0; i < table.shape(0); ++i)
    {
        const double id = table(i, 0);
        if (id != std::floor(id) || std::abs(id) > std::numeric_limits<int>::max())
            throw world::InputError("tracks row " + std::to_string(i) + ": the id " + number(id) +
                                    " is not a whole number");
        if (std::abs(table(i, 1)) > InputLimits::MAX_TIME)
            throw world::InputError("tracks row " + std::to_string(i) + ": the time " + number(table(i, 1)) +
                                    " s is outside +-" + number(InputLimits::MAX_TIME) + " s");
        if (std::max(std::abs(table(i, 2)), std::abs(table(i, 3))) > InputLimits::MAX_COORDINATE)
            throw world::InputError("tracks row " + std::to_string(i) + ": the position is outside +-" +
                                    number(InputLimits::MAX_COORDINATE) + " m");
        auto &list = rowsOf[static_cast<int>(id)];
        if (list.empty())
            ids.push_back(static_cast<int>(id));
        list.push_back(i);
    }
    if (ids.size() > InputLimits::MAX_TRACKS)
        throw world::InputError("tracks: " + std::to_string(ids.size()) + " ids, more than the limit of " +
                                std::to_string(InputLimits::MAX_TRACKS));
    if (static_cast<std::size_t>(table.shape(0)) > InputLimits::MAX_SAMPLES)
        throw world::InputError("tracks: " + std::to_string(table.shape(0)) + " rows, more than the limit of " +
                                std::to_string(InputLimits::MAX_SAMPLES));
    const std::map<int, double> radii = toRadii(radiusValue, ids, defaultRadius);
    world::MovingObstacles obstacles;
    for (const int id : ids)
    {
        std::vector<py::ssize_t> &list = rowsOf[id];
        std::stable_sort(list.begin(), list.end(),
                         [&](py::ssize_t a, py::ssize_t b) { return table(a, 1) < table(b, 1); });
        world::ObstacleTrack track(id, radii.at(id));
        for (std::size_t k = 0; k < list.size(); ++k)
        {
            const py::ssize_t i = list[k];
            const Eigen::Vector2d position(table(i, 2), table(i, 3));
            if (k > 0)
            {
                const py::ssize_t previous = list[k - 1];
                const double dt = table(i, 1) - table(previous, 1);
                const Eigen::Vector2d step = position - Eigen::Vector2d(table(previous, 2), table(previous, 3));
                if (dt > 0.0 && step.norm() / dt > InputLimits::MAX_SPEED)
                    throw world::InputError(
                        "tracks: id " + std::to_string(id) + " moves at " + number(step.norm() / dt) +
                        " m/s between t = " + number(table(previous, 1)) + " and " + number(table(i, 1)) +
                        " s, more than " + number(InputLimits::MAX_SPEED) + " m/s");
            }
            track.addSample(table(i, 1), position);
        }
        obstacles.add(std::move(track));
    }
    return obstacles;
}

/** Static polygons from a list of (k, 2) vertex arrays, each with its margin (one number for all, or a list). */
world::StaticObstacles toPolygons(const py::handle &polygonsValue, const py::handle &marginsValue)
{
    world::StaticObstacles polygons;
    if (polygonsValue.is_none())
        return polygons;
    if (!py::isinstance<py::sequence>(polygonsValue) || py::isinstance<py::array>(polygonsValue))
        throw world::InputError("polygons: expected a list of (k, 2) arrays of x, y vertices");
    const py::sequence list = py::reinterpret_borrow<py::sequence>(polygonsValue);
    const bool perPolygon = !marginsValue.is_none() && py::isinstance<py::sequence>(marginsValue);
    if (perPolygon && py::len(marginsValue) != py::len(list))
        throw world::InputError("margins: " + std::to_string(py::len(marginsValue)) + " margins for " +
                                std::to_string(py::len(list)) + " polygons");
    std::size_t vertexCount = 0;
    for (std::size_t i = 0; i < py::len(list); ++i)
    {
        const std::string what = "polygons[" + std::to_string(i) + "]";
        const DoubleArray array = toMatrix(list[i], 2, what, "a (k, 2) array of x, y vertices, k >= 3");
        const auto table = array.unchecked<2>();
        vertexCount += static_cast<std::size_t>(table.shape(0));
        if (vertexCount > InputLimits::MAX_POLYGON_VERTICES)
            throw world::InputError("polygons: more than the limit of " +
                                    std::to_string(InputLimits::MAX_POLYGON_VERTICES) + " vertices in all");
        std::vector<Eigen::Vector2d> vertices;
        for (py::ssize_t k = 0; k < table.shape(0); ++k)
            vertices.emplace_back(table(k, 0), table(k, 1));
        double margin = 0.0;
        if (perPolygon)
            margin = py::float_(py::reinterpret_borrow<py::sequence>(marginsValue)[i]);
        else if (!marginsValue.is_none())
            margin = py::float_(py::reinterpret_borrow<py::object>(marginsValue));
        requireIn(margin, 0.0, InputLimits::MAX_LENGTH, "margin of " + what, "m");
        try
        {
            polygons.add(world::StaticPolygon(std::move(vertices), margin));
        }
        catch (const world::Exception &e)
        {
            // "StaticPolygon: the polygon intersects itself" -> "polygons[2]: the polygon intersects itself"
            std::string reason = e.what();
            const std::string prefix = "StaticPolygon: ";
            if (reason.rfind(prefix, 0) == 0)
                reason = reason.substr(prefix.size());
            throw world::InputError(what + ": " + reason);
        }
    }
    return polygons;
}

Scenario scenarioFromArrays(const py::object &tracks, const py::object &radius, const py::object &boundaryValue,
                            const py::object &startValue, const py::object &goalValue, double vMax, double safeDistance,
                            const py::object &polygonsValue, const py::object &margins, const py::object &trialTime,
                            const std::string &name)
{
    if (name.empty())
        throw world::InputError("name: must not be empty");
    requireIn(vMax, InputLimits::MIN_V_MAX, InputLimits::MAX_SPEED, "v_max", "m/s");
    requireIn(safeDistance, InputLimits::MIN_LENGTH, InputLimits::MAX_LENGTH, "safe_distance", "m");
    const world::WorkspaceBoundary boundary = toBoundary(boundaryValue);
    const Eigen::Vector2d start = coordinate(startValue, "start");
    const Eigen::Vector2d goal = coordinate(goalValue, "goal");
    if (!boundary.contains(start))
        throw world::InputError("start " + pointText(start) + " is outside the boundary (" + boundary.describe() + ")");
    if (!boundary.contains(goal))
        throw world::InputError("goal " + pointText(goal) + " is outside the boundary (" + boundary.describe() + ")");
    const Eigen::Vector2d window = toPoint(trialTime, "trial_time");
    if (window.cwiseAbs().maxCoeff() > InputLimits::MAX_TIME || window[1] < window[0])
        throw world::InputError("trial_time: expected (begin, end) with begin <= end, within +-" +
                                number(InputLimits::MAX_TIME) + " s, got " + pointText(window));

    const DoubleArray rows = toMatrix(tracks, 4, "tracks", "an (m, 4) array of id, t, x, y");
    world::MovingObstacles obstacles = toTracks(rows, radius, safeDistance);
    world::StaticObstacles polygons = toPolygons(polygonsValue, margins);
    for (std::size_t i = 0; i < polygons.size(); ++i)
    {
        if (polygons.polygons()[i].clearance(start) < 0.0)
            throw world::InputError("start " + pointText(start) + " is inside polygons[" + std::to_string(i) + "]");
        if (polygons.polygons()[i].clearance(goal) < 0.0)
            throw world::InputError("goal " + pointText(goal) + " is inside polygons[" + std::to_string(i) + "]");
    }

    std::string description =
        "arrays scenario " + name + ", " + std::to_string(obstacles.size()) + " obstacles, " + boundary.describe();
    if (!polygons.empty())
        description += ", " + std::to_string(polygons.size()) + " static polygons";
    world::World world(boundary, std::move(obstacles));
    world.setStaticObstacles(std::move(polygons));
    return Scenario{name,      std::move(world),       start, goal, world::RobotLimits{vMax, safeDistance}, window[0],
                    window[1], std::move(description), {}};
}

Scenario loadScenario(const std::string &name, const py::object &settings, const py::object &seedValue)
{
    scenarios::ScenarioOptions options;
    options.seed = static_cast<std::uint64_t>(toInteger(seedValue, "seed", 0, std::numeric_limits<long long>::max()));
    for (const auto &[key, value] : settingsMap(settings, "settings"))
    {
        if (isClosedLoopKey(key))
            throw world::InputError(key +
                                    ": a closed-loop setting, not a scenario's (give it to plan() or evaluate())");
        options.overrides[key] = value;
    }
    const std::string directory = dataDirectory();
    const py::gil_scoped_release release;
    return scenarios::ScenarioCatalog(directory).load(name, options);
}

/** (m, 4) id, t, x, y: every sample of every true track, track by track. */
DoubleArray trackRows(const Scenario &scenario)
{
    std::size_t count = 0;
    for (const auto &track : scenario.world.groundTruth().tracks())
        count += track.sampleCount();
    DoubleArray rows = newMatrix(count, 4);
    double *out = rows.mutable_data();
    for (const auto &track : scenario.world.groundTruth().tracks())
        for (std::size_t k = 0; k < track.sampleCount(); ++k)
        {
            *out++ = track.id();
            *out++ = track.times()[k];
            *out++ = track.positions()[k].x();
            *out++ = track.positions()[k].y();
        }
    return rows;
}

py::dict radii(const Scenario &scenario)
{
    py::dict dict;
    for (const auto &track : scenario.world.groundTruth().tracks())
        dict[py::int_(track.id())] = track.radius();
    return dict;
}

/** (k, 4) id, x, y, radius of the obstacles present at t (the truth). */
DoubleArray obstaclesAt(const Scenario &scenario, double t)
{
    std::vector<std::array<double, 4>> present;
    for (const auto &track : scenario.world.groundTruth().tracks())
    {
        Eigen::Vector2d p;
        if (track.positionAt(t, &p))
            present.push_back({static_cast<double>(track.id()), p.x(), p.y(), track.radius()});
    }
    DoubleArray rows = newMatrix(present.size(), 4);
    double *out = rows.mutable_data();
    for (const auto &row : present)
        out = std::copy(row.begin(), row.end(), out);
    return rows;
}

/** (k, 6) id, x, y, vx, vy, radius: what the robot observes at t (the planner's input before prediction). */
DoubleArray observe(const Scenario &scenario, double t, double period)
{
    if (!std::isfinite(t))
        throw world::InputError("t: must be a finite time, s");
    requireIn(period, 1e-3, 3600.0, "period", "s");
    const world::Observation observation = scenario.world.observe(t, period);
    DoubleArray rows = newMatrix(observation.obstacles.size(), 6);
    double *out = rows.mutable_data();
    for (const auto &o : observation.obstacles)
    {
        *out++ = o.id;
        *out++ = o.position.x();
        *out++ = o.position.y();
        *out++ = o.velocity.x();
        *out++ = o.velocity.y();
        *out++ = o.radius;
    }
    return rows;
}

std::vector<double> snapshotTimes(const Scenario &scenario, const py::object &countValue, const py::object &seedValue)
{
    const int count = static_cast<int>(toInteger(countValue, "count", 1, 100000));
    const auto seed =
        static_cast<std::uint64_t>(toInteger(seedValue, "seed", 0, std::numeric_limits<long long>::max()));
    const planners::PlannerRegistry registry;
    const benchmarks::ClosedLoopRunner runner(scenario, registry, benchmarks::EvalOptions());
    std::vector<double> times;
    for (int i = 0; i < count; ++i)
        times.push_back(runner.drawStartTime(benchmarks::ClosedLoopRunner::trialSeed(seed, i)));
    return times;
}

py::list polygonArrays(const Scenario &scenario)
{
    py::list list;
    for (const auto &polygon : scenario.world.staticObstacles().polygons())
    {
        DoubleArray vertices = newMatrix(polygon.vertices().size(), 2);
        double *out = vertices.mutable_data();
        for (const auto &v : polygon.vertices())
        {
            *out++ = v.x();
            *out++ = v.y();
        }
        list.append(vertices);
    }
    return list;
}
}  // namespace

const Scenario &scenarioArgument(const py::handle &value, std::optional<Scenario> &holder)
{
    if (py::isinstance<Scenario>(value))
        return value.cast<const Scenario &>();
    if (py::isinstance<py::str>(value))
    {
        holder = loadScenario(value.cast<std::string>(), py::none(), py::int_(1));
        return *holder;
    }
    throw world::InputError("scenario: expected a stplan.Scenario, or a scenario name or path");
}

void defineScenario(py::module_ &module)
{
    py::class_<Scenario>(module, "Scenario",
                         "A navigation task among moving obstacles: the workspace boundary, the true obstacle tracks,\n"
                         "static polygons, the robot's start, goal and limits, and the window of trial start times.\n"
                         "Made by load_scenario() (a name or path) or scenario_from_arrays() (numpy arrays).")
        .def_readonly("name", &Scenario::name, "Short name: 'sim', a sequence name, a file's stem, or the given one.")
        .def_readonly("description", &Scenario::description,
                      "One line on where it came from (what `stplan eval` prints).")
        .def_property_readonly(
            "start", [](const Scenario &s) { return pointArray(s.start); }, "The robot's start position (x, y), m.")
        .def_property_readonly(
            "goal", [](const Scenario &s) { return pointArray(s.goal); }, "The goal position (x, y), m.")
        .def_property_readonly(
            "v_max", [](const Scenario &s) { return s.limits.vMax; }, "The robot's speed limit per axis, m/s.")
        .def_property_readonly(
            "safe_distance", [](const Scenario &s) { return s.limits.safeDistance; },
            "The centre-to-centre safe distance C_s to an obstacle, m (tracks may have their own radii).")
        .def_property_readonly(
            "trial_time", [](const Scenario &s) { return py::make_tuple(s.trialTimeBegin, s.trialTimeEnd); },
            "(begin, end): the window trial start times are drawn from, s.")
        .def_property_readonly(
            "world_per_trial", [](const Scenario &s) { return static_cast<bool>(s.trialWorld); },
            "True when every eval trial draws an obstacle process of its own (the simulation's default); the\n"
            "tracks here are then those of the scenario's seed, which plan() uses.")
        .def_property_readonly(
            "boundary", [](const Scenario &s) { return boundaryDict(s.world.boundary()); },
            "The workspace: {'shape': 'rectangle', 'lower', 'upper'} or {'shape': 'circle', 'center', 'radius'}.")
        .def_property_readonly("tracks", &trackRows,
                               "The true obstacle tracks as an (m, 4) array of id, t, x, y (linear between\n"
                               "samples of one id; two samples at one time are a jump).")
        .def_property_readonly("radii", &radii, "A dict of obstacle id -> safe distance (radius), m.")
        .def_property_readonly("polygons", &polygonArrays,
                               "The static polygons, a list of (k, 2) arrays of x, y vertices (counter-clockwise).")
        .def_property_readonly(
            "margins",
            [](const Scenario &s)
            {
                std::vector<double> margins;
                for (const auto &polygon : s.world.staticObstacles().polygons())
                    margins.push_back(polygon.margin());
                return margins;
            },
            "The clearance the robot must keep from each static polygon, m.")
        .def("obstacles_at", &obstaclesAt, py::arg("t"),
             "The obstacles present at time t (the truth), as a (k, 4) array of id, x, y, radius.")
        .def("observe", &observe, py::arg("t"), py::arg("period") = 0.1,
             "What the robot observes at time t: a (k, 6) array of id, x, y, vx, vy, radius, the velocity\n"
             "estimated from the positions at t and t - period (zero for an obstacle absent then or that\n"
             "jumped). plan() predicts these at constant velocity.")
        .def("snapshot_times", &snapshotTimes, py::arg("count") = 1, py::arg("seed") = 1,
             "The start times of eval trials 0..count-1 of a run with this seed, in this scenario's world:\n"
             "`stplan bench`'s snapshot times (the start is clear of every obstacle then).")
        .def(
            "__repr__", [](const Scenario &s) { return "<stplan.Scenario " + s.name + ": " + s.description + ">"; },
            "The name and the description.");

    module.def("load_scenario", &loadScenario, py::arg("name"), py::arg("settings") = py::none(), py::arg("seed") = 1,
               "Loads a scenario by name ('sim', 'students003', ...; see scenario_names()) or path (an ETH/UCY\n"
               "dataset .txt or a .yaml scenario), as `stplan eval --scenario NAME` does.\n\n"
               "settings: a dict of the scenario keys of `--set` (sim: obstacles, speed_min, speed_max,\n"
               "safe_distance, v_max, size, duration, world_per_trial; sequences and datasets: period,\n"
               "safe_distance, v_max, circle; .yaml: safe_distance, v_max), values as numbers, bools or text.\n"
               "seed: the simulation's obstacle process. Raises ValueError for an unknown key or a bad value.");
    module.def("scenario_from_arrays", &scenarioFromArrays, py::arg("tracks"), py::arg("radius") = py::none(),
               py::kw_only(), py::arg("boundary"), py::arg("start"), py::arg("goal"), py::arg("v_max") = 1.8,
               py::arg("safe_distance") = 0.3, py::arg("polygons") = py::none(), py::arg("margins") = py::none(),
               py::arg("trial_time") = py::make_tuple(0.0, 0.0), py::arg("name") = "arrays",
               "Builds a scenario from numpy arrays.\n\n"
               "tracks: an (m, 4) array of id, t, x, y, the true obstacle positions, linear between the samples of\n"
               "  one id (rows in any order; two samples of one id at one time are a jump). An obstacle exists\n"
               "  from its first sample to its last; it is observed at rest at its first sample (plan at least one\n"
               "  observation period later, or with oracle=True).\n"
               "radius: the obstacles' safe distance, m: one number, or a dict {id: radius}; default safe_distance.\n"
               "boundary: {'lower': (x0, y0), 'upper': (x1, y1)} or {'center': (x, y), 'radius': r}.\n"
               "start, goal: (x, y) inside the boundary. v_max: the robot's speed limit per axis, m/s.\n"
               "polygons: a list of (k, 2) arrays of static polygon vertices; margins: one number or one per\n"
               "  polygon, m. trial_time: (begin, end) of the trial start times (evaluate()).\n"
               "Raises ValueError naming the argument and row for bad input.");
}
}  // namespace stplan::python
