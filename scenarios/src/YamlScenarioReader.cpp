#include "stplan/scenarios/YamlScenarioReader.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <initializer_list>
#include <map>
#include <utility>
#include <vector>

#include "Text.h"
#include "YamlNesting.h"
#include "stplan/scenarios/InputLimits.h"
#include "stplan/world/Exception.h"

namespace stplan::scenarios
{
namespace
{
constexpr double DEFAULT_DURATION = 60.0;

using detail::formatNumber;
using detail::formatPoint;

/** The range a number must lie in: [minimum, maximum] in unit (" m", " s", " m/s"). */
struct Range
{
    double minimum;
    double maximum;
    const char *unit;
};

constexpr Range POSITION{-InputLimits::MAX_COORDINATE, InputLimits::MAX_COORDINATE, " m"};
constexpr Range VELOCITY{-InputLimits::MAX_SPEED, InputLimits::MAX_SPEED, " m/s"};
constexpr Range TIME{-InputLimits::MAX_TIME, InputLimits::MAX_TIME, " s"};
constexpr Range DURATION{0.0, InputLimits::MAX_TIME, " s"};
constexpr Range LENGTH{InputLimits::MIN_LENGTH, InputLimits::MAX_LENGTH, " m"};
constexpr Range V_MAX{InputLimits::MIN_V_MAX, InputLimits::MAX_SPEED, " m/s"};

/** "must be at least MIN UNIT" or "must be at most MAX UNIT", whichever value breaks, empty inside the range. */
std::string outOfRange(double value, const Range &range)
{
    if (value < range.minimum)
        return "must be at least " + formatNumber(range.minimum) + range.unit + ", got " + formatNumber(value);
    if (value > range.maximum)
        return "must be at most " + formatNumber(range.maximum) + range.unit + ", got " + formatNumber(value);
    return "";
}

/** A value in a mapping, with the line of its key (used when the value itself has no useful mark, e.g. null). */
struct Field
{
    YAML::Node key;
    YAML::Node value;
};

/** An obstacle as written in the file. */
struct ObstacleSpec
{
    Eigen::Vector2d start{0.0, 0.0};
    Eigen::Vector2d velocity{0.0, 0.0};
    double radius{0.0};
    double appear{0.0};
    double disappear{0.0};
    int line{0};
};

/** Reads one file; every error names the file and a 1-based line. */
class Parser
{
public:
    explicit Parser(std::string path) : path_(std::move(path)) {}

    [[noreturn]] void fail(int line, const std::string &reason) const
    {
        throw world::InputError(path_ + ":" + std::to_string(line) + ": " + reason);
    }

    static int lineOf(const YAML::Node &node)
    {
        const YAML::Mark mark = node.Mark();
        return mark.is_null() ? 1 : mark.line + 1;
    }

    static int lineOf(const Field &field)
    {
        if (field.value.IsNull() || field.value.Mark().is_null())
            return lineOf(field.key);
        return lineOf(field.value);
    }

    /** The entries of a mapping; fails on a non-mapping, a non-scalar, repeated or unknown key. */
    std::map<std::string, Field> mapping(const YAML::Node &node, int line, const std::string &what,
                                         std::initializer_list<const char *> allowed) const
    {
        if (!node.IsMap())
            fail(line, what + " must be a mapping");
        std::map<std::string, Field> fields;
        for (auto it = node.begin(); it != node.end(); ++it)
        {
            if (!it->first.IsScalar())
                fail(lineOf(it->first), what + ": a key must be a plain name");
            const std::string key = it->first.Scalar();
            bool known = false;
            std::string list;
            for (const char *name : allowed)
            {
                known = known || key == name;
                list += (list.empty() ? "" : ", ") + std::string(name);
            }
            if (!known)
                fail(lineOf(it->first), what + ": unknown key '" + key + "' (expected " + list + ")");
            if (fields.count(key) != 0)
                fail(lineOf(it->first), what + ": repeated key '" + key + "'");
            fields.emplace(key, Field{it->first, it->second});
        }
        return fields;
    }

    const Field &require(const std::map<std::string, Field> &fields, const std::string &key, int line,
                         const std::string &what) const
    {
        const auto it = fields.find(key);
        if (it == fields.end())
            fail(line, what + ": missing required key '" + key + "'");
        return it->second;
    }

    static const Field *find(const std::map<std::string, Field> &fields, const std::string &key)
    {
        const auto it = fields.find(key);
        return it == fields.end() ? nullptr : &it->second;
    }

    double numberAt(const YAML::Node &node, int line, const std::string &what) const
    {
        if (!node.IsScalar())
            fail(line, what + " must be a number");
        double value = 0.0;
        try
        {
            value = node.as<double>();
        }
        catch (const YAML::Exception &)
        {
            fail(line, what + " must be a number, got '" + node.Scalar() + "'");
        }
        if (!std::isfinite(value))
            fail(line, what + " must be a finite number, got '" + node.Scalar() + "'");
        return value;
    }

    /** A number in range (its limit from InputLimits). */
    double numberAt(const YAML::Node &node, int line, const std::string &what, const Range &range) const
    {
        const double value = numberAt(node, line, what);
        const std::string reason = outOfRange(value, range);
        if (!reason.empty())
            fail(line, what + " " + reason);
        return value;
    }

    double numberOf(const Field &field, const std::string &what, const Range &range) const
    {
        return numberAt(field.value, lineOf(field), what, range);
    }

    /** A positive number in range. */
    double positive(const Field &field, const std::string &what, const Range &range) const
    {
        const double value = numberAt(field.value, lineOf(field), what);
        if (value <= 0.0)
            fail(lineOf(field), what + " must be positive, got " + formatNumber(value));
        const std::string reason = outOfRange(value, range);
        if (!reason.empty())
            fail(lineOf(field), what + " " + reason);
        return value;
    }

    /** [x, y] with both in range. */
    Eigen::Vector2d pair(const Field &field, const std::string &what, const Range &range) const
    {
        const int line = lineOf(field);
        if (!field.value.IsSequence() || field.value.size() != 2)
            fail(line, what + " must be a pair [x, y]");
        return Eigen::Vector2d(numberAt(field.value[0], line, what + "[0]", range),
                               numberAt(field.value[1], line, what + "[1]", range));
    }

    std::string text(const Field &field, const std::string &what) const
    {
        if (!field.value.IsScalar())
            fail(lineOf(field), what + " must be a string");
        return field.value.Scalar();
    }

    /** The scenario in the document root: the keys are read in the order of the file format's description, and
        every check runs as soon as what it needs has been read. */
    Scenario read(const YAML::Node &root, const YamlScenarioReader::Options &overrides) const
    {
        if (!root.IsMap())
            fail(lineOf(root), "expected a mapping with at least boundary, start and goal");
        const int rootLine = lineOf(root);
        const auto top = mapping(
            root, rootLine, "scenario",
            {"name", "boundary", "start", "goal", "limits", "duration", "trial_time", "obstacles", "static_obstacles"});

        std::string name = readName(top);
        const world::WorkspaceBoundary boundary = readBoundary(require(top, "boundary", rootLine, "scenario"));
        const Field &startField = require(top, "start", rootLine, "scenario");
        const Field &goalField = require(top, "goal", rootLine, "scenario");
        const Eigen::Vector2d start = pair(startField, "start", POSITION);
        const Eigen::Vector2d goal = pair(goalField, "goal", POSITION);
        if (!boundary.contains(start))
            fail(lineOf(startField),
                 "start " + formatPoint(start) + " is outside the boundary (" + boundary.describe() + ")");
        if (!boundary.contains(goal))
            fail(lineOf(goalField),
                 "goal " + formatPoint(goal) + " is outside the boundary (" + boundary.describe() + ")");

        const world::RobotLimits limits = readLimits(top, overrides);
        double duration = DEFAULT_DURATION;
        if (const Field *f = find(top, "duration"))
            duration = positive(*f, "duration", DURATION);
        const Eigen::Vector2d trial = readTrialTime(top);
        const std::vector<ObstacleSpec> specs = readObstacles(top, limits.safeDistance, duration);
        world::StaticObstacles staticObstacles = readStaticObstacles(top);
        checkClearOfStaticObstacles(staticObstacles, startField, start, goalField, goal);
        checkClearOfObstacles(specs, trial[0], startField, start, goalField, goal);

        std::string description = "YAML scenario " + path_ + ", " + std::to_string(specs.size()) + " obstacles";
        if (!staticObstacles.empty())
            description += ", " + std::to_string(staticObstacles.size()) + " static polygons";
        world::World world(boundary, movingObstacles(specs));
        world.setStaticObstacles(std::move(staticObstacles));
        return Scenario{std::move(name), std::move(world),       start, goal, limits, trial[0],
                        trial[1],        std::move(description), {}};
    }

private:
    /** name: the file's stem unless given; not empty. */
    std::string readName(const std::map<std::string, Field> &top) const
    {
        std::string name = std::filesystem::path(path_).stem().string();
        if (const Field *f = find(top, "name"))
        {
            name = text(*f, "name");
            if (name.empty())
                fail(lineOf(*f), "name must not be empty");
        }
        return name;
    }

    /** boundary: a rectangle with lower < upper on both axes, or a circle with a positive radius. */
    world::WorkspaceBoundary readBoundary(const Field &boundaryField) const
    {
        const int boundaryLine = lineOf(boundaryField);
        if (!boundaryField.value.IsMap())
            fail(boundaryLine, "boundary must be a mapping");
        const auto any =
            mapping(boundaryField.value, boundaryLine, "boundary", {"shape", "lower", "upper", "center", "radius"});
        const Field *shapeField = find(any, "shape");
        if (shapeField == nullptr)
            fail(boundaryLine, "boundary: missing required key 'shape'");
        const std::string shape = text(*shapeField, "boundary shape");
        if (shape == "rectangle")
        {
            const auto fields =
                mapping(boundaryField.value, boundaryLine, "rectangle boundary", {"shape", "lower", "upper"});
            const Eigen::Vector2d lower =
                pair(require(fields, "lower", boundaryLine, "rectangle boundary"), "boundary lower", POSITION);
            const Eigen::Vector2d upper =
                pair(require(fields, "upper", boundaryLine, "rectangle boundary"), "boundary upper", POSITION);
            if (!(upper.x() > lower.x() && upper.y() > lower.y()))
                fail(boundaryLine, "boundary: upper " + formatPoint(upper) + " must exceed lower " +
                                       formatPoint(lower) + " on both axes");
            return world::WorkspaceBoundary::rectangle(lower, upper);
        }
        if (shape == "circle")
        {
            const auto fields =
                mapping(boundaryField.value, boundaryLine, "circle boundary", {"shape", "center", "radius"});
            const Eigen::Vector2d center =
                pair(require(fields, "center", boundaryLine, "circle boundary"), "boundary center", POSITION);
            const double radius =
                positive(require(fields, "radius", boundaryLine, "circle boundary"), "boundary radius", LENGTH);
            return world::WorkspaceBoundary::circle(center, radius);
        }
        fail(lineOf(*shapeField), "unknown boundary shape '" + shape + "' (expected rectangle or circle)");
    }

    /** limits: the file's v_max and safe_distance (positive), then the reader's overrides. */
    world::RobotLimits readLimits(const std::map<std::string, Field> &top,
                                  const YamlScenarioReader::Options &overrides) const
    {
        world::RobotLimits limits;
        if (const Field *f = find(top, "limits"))
        {
            const auto fields = mapping(f->value, lineOf(*f), "limits", {"v_max", "safe_distance"});
            if (const Field *g = find(fields, "v_max"))
                limits.vMax = positive(*g, "limits v_max", V_MAX);
            if (const Field *g = find(fields, "safe_distance"))
                limits.safeDistance = positive(*g, "limits safe_distance", LENGTH);
        }
        if (overrides.vMax)
            limits.vMax = *overrides.vMax;
        if (overrides.safeDistance)
            limits.safeDistance = *overrides.safeDistance;
        return limits;
    }

    /** trial_time: the window [begin, end] of trial start times, [0, 0] unless given. */
    Eigen::Vector2d readTrialTime(const std::map<std::string, Field> &top) const
    {
        Eigen::Vector2d trial(0.0, 0.0);
        if (const Field *f = find(top, "trial_time"))
        {
            trial = pair(*f, "trial_time", TIME);
            if (trial[1] < trial[0])
                fail(lineOf(*f), "trial_time [" + formatNumber(trial[0]) + ", " + formatNumber(trial[1]) +
                                     "] ends before it begins");
        }
        return trial;
    }

    /** The items of the optional list under key: none when the key is missing or null. */
    std::vector<YAML::Node> listItems(const std::map<std::string, Field> &top, const std::string &key) const
    {
        std::vector<YAML::Node> items;
        const Field *f = find(top, key);
        if (f == nullptr || f->value.IsNull())
            return items;
        if (!f->value.IsSequence())
            fail(lineOf(*f), key + " must be a list");
        for (std::size_t i = 0; i < f->value.size(); ++i)
            items.push_back(f->value[i]);
        return items;
    }

    /** obstacles: each with its life span [appear, disappear] (default [0, duration]) and its radius (default
        defaultRadius, limits.safe_distance). */
    std::vector<ObstacleSpec> readObstacles(const std::map<std::string, Field> &top, double defaultRadius,
                                            double duration) const
    {
        std::vector<ObstacleSpec> specs;
        const std::vector<YAML::Node> items = listItems(top, "obstacles");
        if (items.size() > InputLimits::MAX_TRACKS)
            fail(lineOf(items[InputLimits::MAX_TRACKS]),
                 "obstacle " + std::to_string(InputLimits::MAX_TRACKS + 1) + ": more than the limit of " +
                     std::to_string(InputLimits::MAX_TRACKS) + " obstacles for one input");
        for (std::size_t i = 0; i < items.size(); ++i)
        {
            const std::string what = "obstacle " + std::to_string(i + 1);
            const int line = lineOf(items[i]);
            const auto fields = mapping(items[i], line, what, {"start", "velocity", "radius", "appear", "disappear"});
            ObstacleSpec spec;
            spec.line = line;
            spec.start = pair(require(fields, "start", line, what), what + " start", POSITION);
            spec.velocity = pair(require(fields, "velocity", line, what), what + " velocity", VELOCITY);
            spec.radius = defaultRadius;
            if (const Field *g = find(fields, "radius"))
                spec.radius = positive(*g, what + " radius", LENGTH);
            spec.appear = 0.0;
            if (const Field *g = find(fields, "appear"))
                spec.appear = numberOf(*g, what + " appear", TIME);
            spec.disappear = duration;
            if (const Field *g = find(fields, "disappear"))
                spec.disappear = numberOf(*g, what + " disappear", TIME);
            if (spec.disappear < spec.appear)
                fail(line, what + ": disappear (" + formatNumber(spec.disappear) + " s) is before appear (" +
                               formatNumber(spec.appear) + " s)");
            specs.push_back(spec);
        }
        return specs;
    }

    /** static_obstacles: simple polygons with an optional margin. */
    world::StaticObstacles readStaticObstacles(const std::map<std::string, Field> &top) const
    {
        world::StaticObstacles staticObstacles;
        const std::vector<YAML::Node> items = listItems(top, "static_obstacles");
        std::size_t vertexCount = 0;
        for (std::size_t i = 0; i < items.size(); ++i)
        {
            const std::string what = "static obstacle " + std::to_string(i + 1);
            const int line = lineOf(items[i]);
            const auto fields = mapping(items[i], line, what, {"polygon", "margin"});
            const Field &polygonField = require(fields, "polygon", line, what);
            if (!polygonField.value.IsSequence() || polygonField.value.size() < 3)
                fail(lineOf(polygonField), what + " polygon must be a list of at least three [x, y] pairs");
            vertexCount += polygonField.value.size();
            if (vertexCount > InputLimits::MAX_POLYGON_VERTICES)
                fail(lineOf(polygonField), what + ": the static polygons have more than the limit of " +
                                               std::to_string(InputLimits::MAX_POLYGON_VERTICES) +
                                               " vertices for one input");
            std::vector<Eigen::Vector2d> vertices;
            for (std::size_t k = 0; k < polygonField.value.size(); ++k)
                vertices.push_back(pair(Field{polygonField.key, polygonField.value[k]},
                                        what + " vertex " + std::to_string(k + 1), POSITION));
            double margin = 0.0;
            if (const Field *g = find(fields, "margin"))
            {
                margin = numberAt(g->value, lineOf(*g), what + " margin");
                if (margin < 0.0)
                    fail(lineOf(*g), what + " margin must not be negative, got " + formatNumber(margin));
                if (margin > InputLimits::MAX_LENGTH)
                    fail(lineOf(*g), what + " margin " + outOfRange(margin, LENGTH));
            }
            try
            {
                staticObstacles.add(world::StaticPolygon(std::move(vertices), margin));
            }
            catch (const world::Exception &e)
            {
                // "StaticPolygon: the polygon intersects itself" -> "static obstacle 2: ..."
                std::string reason = e.what();
                const std::string prefix = "StaticPolygon: ";
                if (reason.rfind(prefix, 0) == 0)
                    reason = reason.substr(prefix.size());
                fail(lineOf(polygonField), what + ": " + reason);
            }
        }
        return staticObstacles;
    }

    /** Start and goal must keep every static polygon's margin. */
    void checkClearOfStaticObstacles(const world::StaticObstacles &staticObstacles, const Field &startField,
                                     const Eigen::Vector2d &start, const Field &goalField,
                                     const Eigen::Vector2d &goal) const
    {
        for (std::size_t i = 0; i < staticObstacles.size(); ++i)
        {
            const std::string obstacle = "static obstacle " + std::to_string(i + 1);
            if (staticObstacles.polygons()[i].clearance(start) < 0.0)
                fail(lineOf(startField), "start " + formatPoint(start) + " is inside " + obstacle);
            if (staticObstacles.polygons()[i].clearance(goal) < 0.0)
                fail(lineOf(goalField), "goal " + formatPoint(goal) + " is inside " + obstacle);
        }
    }

    /** Start and goal must be outside every obstacle alive at the first trial start time t0. */
    void checkClearOfObstacles(const std::vector<ObstacleSpec> &specs, double t0, const Field &startField,
                               const Eigen::Vector2d &start, const Field &goalField, const Eigen::Vector2d &goal) const
    {
        for (std::size_t i = 0; i < specs.size(); ++i)
        {
            const ObstacleSpec &s = specs[i];
            if (t0 < s.appear || t0 > s.disappear)
                continue;
            const Eigen::Vector2d o = s.start + s.velocity * (t0 - s.appear);
            const std::string obstacle = "obstacle " + std::to_string(i + 1) + " (line " + std::to_string(s.line) +
                                         ", at " + formatPoint(o) + " with radius " + formatNumber(s.radius) + ")";
            if ((start - o).norm() < s.radius)
                fail(lineOf(startField),
                     "start " + formatPoint(start) + " is inside " + obstacle + " at time " + formatNumber(t0) + " s");
            if ((goal - o).norm() < s.radius)
                fail(lineOf(goalField),
                     "goal " + formatPoint(goal) + " is inside " + obstacle + " at time " + formatNumber(t0) + " s");
        }
    }

    /** The tracks: an obstacle's track runs straight from its start at appear to its position at disappear. */
    static world::MovingObstacles movingObstacles(const std::vector<ObstacleSpec> &specs)
    {
        world::MovingObstacles obstacles;
        for (std::size_t i = 0; i < specs.size(); ++i)
        {
            const ObstacleSpec &s = specs[i];
            world::ObstacleTrack track(static_cast<int>(i + 1), s.radius);
            track.addSample(s.appear, s.start);
            if (s.disappear > s.appear)
                track.addSample(s.disappear, s.start + s.velocity * (s.disappear - s.appear));
            obstacles.add(std::move(track));
        }
        return obstacles;
    }

    std::string path_;
};
}  // namespace

YamlScenarioReader::YamlScenarioReader(const Options &options) : options_(options)
{
    if (options_.safeDistance && (!std::isfinite(*options_.safeDistance) || *options_.safeDistance <= 0.0))
        throw world::SettingError("safe_distance",
                                  "must be a positive number (m), got " + formatNumber(*options_.safeDistance));
    if (options_.safeDistance && !outOfRange(*options_.safeDistance, LENGTH).empty())
        throw world::SettingError("safe_distance", outOfRange(*options_.safeDistance, LENGTH));
    if (options_.vMax && (!std::isfinite(*options_.vMax) || *options_.vMax <= 0.0))
        throw world::SettingError("v_max", "must be a positive number (m/s), got " + formatNumber(*options_.vMax));
    if (options_.vMax && !outOfRange(*options_.vMax, V_MAX).empty())
        throw world::SettingError("v_max", outOfRange(*options_.vMax, V_MAX));
}

Scenario YamlScenarioReader::read(const std::string &path) const
{
    const std::string text = detail::readFile(path);
    Parser parser(path);
    try
    {
        detail::checkYamlNesting(text, path);
        return parser.read(YAML::Load(text), options_);
    }
    catch (const YAML::Exception &e)
    {
        if (e.mark.is_null())
            throw world::InputError(path + ": " + e.msg);
        throw world::InputError(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
    }
}
}  // namespace stplan::scenarios
