#include "stplan/scenarios/ScenarioCatalog.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <map>
#include <optional>
#include <string_view>
#include <system_error>
#include <utility>

#include "BoundaryCircleRule.h"
#include "Text.h"
#include "stplan/scenarios/EthUcyReader.h"
#include "stplan/scenarios/InputLimits.h"
#include "stplan/scenarios/SimulationGenerator.h"
#include "stplan/scenarios/YamlScenarioReader.h"
#include "stplan/world/Exception.h"

namespace stplan::scenarios
{
namespace
{
/** One shipped ETH/UCY sequence: its file under DATA/eth_ucy/, its default annotation period and its boundary
    circle.

    The circles were derived once from the data (docs/SEQUENCES.md): the centre is the centre of the box spanned by
    the 2nd and 98th percentiles of all annotated positions (per axis, rounded to 1 cm); the radius R is the largest
    multiple of 0.1 m, not above half the box's width, for which both the start (centre - (R, 0)) and the goal
    (centre + (R, 0)) lie in walkable, mostly free space: at least 10 distinct pedestrians pass within 0.5 m of the
    point, and a pedestrian is within 0.4 m (C_s) of it at most 20% of the time (10 Hz resampling). */
struct Sequence
{
    const char *name;
    /** Default time per annotation, s. */
    double period;
    /** Boundary circle centre and radius, m. */
    double centerX;
    double centerY;
    double radius;
    /** Extra words about the period for the description. */
    const char *periodNote;
};

/** biwi_eth's annotations are 6 video frames apart, not 10: data/eth_ucy/README.md. */
constexpr double BIWI_ETH_PERIOD = 0.4 * 10.0 / 6.0;
constexpr double DEFAULT_PERIOD = 0.4;

const Sequence SEQUENCES[] = {
    {"students001", DEFAULT_PERIOD, 7.82, 6.88, 5.5, ""},
    {"students003", DEFAULT_PERIOD, 7.73, 7.05, 7.1, ""},
    {"crowds_zara01", DEFAULT_PERIOD, 7.59, 5.36, 7.2, ""},
    {"crowds_zara02", DEFAULT_PERIOD, 7.50, 6.36, 7.3, ""},
    {"crowds_zara03", DEFAULT_PERIOD, 7.53, 6.42, 7.4, ""},
    {"biwi_eth", BIWI_ETH_PERIOD, 4.69, 4.83, 8.5, "rescaled, see data/eth_ucy/README.md"},
    {"biwi_hotel", DEFAULT_PERIOD, 1.06, -2.83, 2.2, ""},
};

/** The robot's limits on the pedestrian sequences (docs/DESIGN.md Section 7). */
constexpr double DATASET_V_MAX = 1.5;
constexpr double DATASET_SAFE_DISTANCE = 0.4;
/** A trial on a sequence starts no later than this long before its last annotation, s. */
constexpr double DATASET_TRIAL_MARGIN = 30.0;
/** The rate the sequences are resampled at, Hz. */
constexpr double DATASET_SAMPLE_RATE = 10.0;

const char *const SIM_KEYS[] = {"obstacles", "speed_min", "speed_max", "safe_distance",
                                "v_max",     "size",      "duration",  "world_per_trial"};
const char *const DATASET_KEYS[] = {"period", "safe_distance", "v_max", "circle"};  // circle: circleOverride
const char *const YAML_KEYS[] = {"safe_distance", "v_max"};

using detail::Circle;
using detail::formatNumber;
using detail::formatPoint;

/** text as a finite number, with the spaces around it and a leading '+' allowed; nullopt otherwise. */
std::optional<double> finiteNumber(std::string_view text)
{
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front())))
        text.remove_prefix(1);
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back())))
        text.remove_suffix(1);
    if (!text.empty() && text.front() == '+')
        text.remove_prefix(1);
    double value = 0.0;
    const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
    if (text.empty() || result.ec != std::errc() || result.ptr != text.data() + text.size() || !std::isfinite(value))
        return std::nullopt;
    return value;
}

/** The overrides, checked against the keys a scenario knows and parsed as finite numbers. */
template <std::size_t N>
std::map<std::string, double> parseOverrides(const ScenarioOptions &options, const char *const (&known)[N],
                                             const std::string &scenario)
{
    std::string list;
    for (const char *key : known)
        list += (list.empty() ? "" : ", ") + std::string(key);
    for (const auto &entry : options.overrides)
    {
        if (std::find_if(std::begin(known), std::end(known), [&](const char *k) { return entry.first == k; }) ==
            std::end(known))
            throw world::SettingError(entry.first, "not an option of scenario " + scenario + " (known: " + list + ")");
    }
    std::map<std::string, double> values;
    for (const auto &[key, raw] : options.overrides)
    {
        const std::optional<double> value = finiteNumber(raw);
        if (!value)
            throw world::SettingError(key, "'" + raw + "' is not a finite number");
        values[key] = *value;
    }
    return values;
}

double valueOr(const std::map<std::string, double> &values, const std::string &key, double fallback)
{
    const auto it = values.find(key);
    return it == values.end() ? fallback : it->second;
}

bool endsWithYaml(const std::string &path)
{
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    return ext == ".yaml" || ext == ".yml";
}

/** A pedestrian scenario: tracks, a boundary circle and start and goal on its horizontal diameter. */
Scenario datasetScenario(std::string name, const EthUcyReader &reader, world::MovingObstacles tracks,
                         const Eigen::Vector2d &center, double radius, double vMax, std::string description)
{
    world::World world(world::WorkspaceBoundary::circle(center, radius), std::move(tracks));
    const double begin = world.timeBegin();
    const double end = std::max(begin, world.timeEnd() - DATASET_TRIAL_MARGIN);
    return Scenario{std::move(name),
                    std::move(world),
                    center - Eigen::Vector2d(radius, 0.0),
                    center + Eigen::Vector2d(radius, 0.0),
                    world::RobotLimits{vMax, reader.options().radius},
                    begin,
                    end,
                    std::move(description),
                    {}};
}

double checkedVMax(const std::map<std::string, double> &values, double fallback)
{
    const double vMax = valueOr(values, "v_max", fallback);
    if (vMax <= 0.0)
        throw world::SettingError("v_max", "must be a positive number (m/s), got " + formatNumber(vMax));
    if (vMax < InputLimits::MIN_V_MAX || vMax > InputLimits::MAX_SPEED)
        throw world::SettingError("v_max", "must be between " + formatNumber(InputLimits::MIN_V_MAX) + " and " +
                                               formatNumber(InputLimits::MAX_SPEED) + " (m/s), got " +
                                               formatNumber(vMax));
    return vMax;
}

/** The simulation, with its settings (obstacles and world_per_trial as whole numbers, 0 or 1 for the latter). */
Scenario loadSimulation(const ScenarioOptions &options)
{
    const auto values = parseOverrides(options, SIM_KEYS, "sim");
    SimulationGenerator::Options o;
    if (const auto it = values.find("obstacles"); it != values.end())
    {
        if (it->second != std::floor(it->second) || it->second < 0.0 || it->second > 1e9)
            throw world::SettingError("obstacles",
                                      "must be a whole number >= 0, got '" + options.overrides.at("obstacles") + "'");
        o.obstacles = static_cast<int>(it->second);
    }
    o.speedMin = valueOr(values, "speed_min", o.speedMin);
    o.speedMax = valueOr(values, "speed_max", o.speedMax);
    o.safeDistance = valueOr(values, "safe_distance", o.safeDistance);
    o.vMax = valueOr(values, "v_max", o.vMax);
    o.size = valueOr(values, "size", o.size);
    o.duration = valueOr(values, "duration", o.duration);
    if (const auto it = values.find("world_per_trial"); it != values.end())
    {
        if (it->second != 0.0 && it->second != 1.0)
            throw world::SettingError("world_per_trial",
                                      "must be 1 (an obstacle process per trial) or 0 (one for all trials), got '" +
                                          options.overrides.at("world_per_trial") + "'");
        o.worldPerTrial = it->second == 1.0;
    }
    o.seed = options.seed;
    return SimulationGenerator(o).generate();
}

/** The reader of a dataset with the settings period and safe_distance, defaultPeriod s per annotation unless set. */
EthUcyReader datasetReader(const std::map<std::string, double> &values, double defaultPeriod)
{
    EthUcyReader::Options o;
    o.period = valueOr(values, "period", defaultPeriod);
    o.sampleRate = DATASET_SAMPLE_RATE;
    o.radius = valueOr(values, "safe_distance", DATASET_SAFE_DISTANCE);
    return EthUcyReader(o);
}

/** The timing part of a shipped sequence's description: the period, and a word when it is not the default or the
    default has a note. */
std::string describePeriod(const Sequence &s, double period, bool periodSet)
{
    std::string text = formatNumber(period, "%.3g") + " s per annotation";
    const bool noted = *s.periodNote != '\0';
    if (periodSet)
        text += std::string(" (period overridden") +
                (noted ? std::string("; the default ") + formatNumber(s.period, "%.3g") + " s is " + s.periodNote
                       : std::string()) +
                ")";
    else if (noted)
        text += std::string(" (") + s.periodNote + ")";
    return text;
}

/** The circle of --set circle=cx,cy,r (m), checked; the key is taken out of *overrides. */
std::optional<Circle> circleOverride(std::map<std::string, std::string> *overrides)
{
    const auto it = overrides->find("circle");
    if (it == overrides->end())
        return std::nullopt;
    const std::string raw = it->second;
    overrides->erase(it);
    std::vector<double> values;
    std::size_t from = 0;
    while (true)
    {
        const std::size_t comma = raw.find(',', from);
        const std::optional<double> value =
            finiteNumber(std::string_view(raw.data() + from, (comma == std::string::npos ? raw.size() : comma) - from));
        if (!value)
            throw world::SettingError("circle", "'" + raw + "' is not cx,cy,r (three finite numbers, m)");
        values.push_back(*value);
        if (comma == std::string::npos)
            break;
        from = comma + 1;
    }
    if (values.size() != 3)
        throw world::SettingError("circle", "'" + raw + "' is not cx,cy,r (three finite numbers, m)");
    if (std::abs(values[0]) > InputLimits::MAX_COORDINATE || std::abs(values[1]) > InputLimits::MAX_COORDINATE)
        throw world::SettingError("circle", "the centre's coordinates must be within +-" +
                                                formatNumber(InputLimits::MAX_COORDINATE) + " m, got '" + raw + "'");
    if (!(values[2] > 0.0) || values[2] > InputLimits::MAX_LENGTH)
        throw world::SettingError("circle", "the radius must be positive and at most " +
                                                formatNumber(InputLimits::MAX_LENGTH) + " m, got " +
                                                formatNumber(values[2]));
    return Circle{Eigen::Vector2d(values[0], values[1]), values[2]};
}

/** A shipped sequence, read from dataDirectory/eth_ucy/NAME.txt with its tabled boundary circle. */
Scenario loadSequence(const Sequence &s, const std::string &dataDirectory, const ScenarioOptions &options)
{
    ScenarioOptions rest = options;
    const std::optional<Circle> given = circleOverride(&rest.overrides);
    const auto values = parseOverrides(rest, DATASET_KEYS, s.name);
    const EthUcyReader reader = datasetReader(values, s.period);
    const double vMax = checkedVMax(values, DATASET_V_MAX);
    const std::string file =
        (std::filesystem::path(dataDirectory) / "eth_ucy" / (std::string(s.name) + ".txt")).string();
    const Circle circle = given ? *given : Circle{Eigen::Vector2d(s.centerX, s.centerY), s.radius};
    std::string description = std::string(s.name) + ", " +
                              describePeriod(s, reader.options().period, values.count("period") != 0) +
                              ", boundary circle centre " + formatPoint(circle.center) + " radius " +
                              formatNumber(circle.radius) + " m" + (given ? ", given by --set circle" : "");
    return datasetScenario(s.name, reader, reader.read(file), circle.center, circle.radius, vMax,
                           std::move(description));
}

/** A hand-written YAML scenario, with the settings safe_distance and v_max replacing the file's limits. */
Scenario loadYamlFile(const std::string &path, const ScenarioOptions &options)
{
    const auto values = parseOverrides(options, YAML_KEYS, path);
    YamlScenarioReader::Options o;
    if (const auto it = values.find("safe_distance"); it != values.end())
        o.safeDistance = it->second;
    if (const auto it = values.find("v_max"); it != values.end())
        o.vMax = it->second;
    return YamlScenarioReader(o).read(path);
}

/** A dataset file in the ETH/UCY layout, with its boundary circle chosen now by the sequences' rule (or given). */
Scenario loadDatasetFile(const std::string &path, const ScenarioOptions &options)
{
    ScenarioOptions rest = options;
    const std::optional<Circle> given = circleOverride(&rest.overrides);
    const auto values = parseOverrides(rest, DATASET_KEYS, path);
    const EthUcyReader reader = datasetReader(values, DEFAULT_PERIOD);
    const double vMax = checkedVMax(values, DATASET_V_MAX);
    const std::vector<EthUcyReader::Annotation> annotations = reader.parse(path);
    world::MovingObstacles tracks = reader.resample(annotations, path);
    std::string why = "given by --set circle";
    const Circle circle = given ? *given
                                : detail::BoundaryCircleRule(DATASET_SAFE_DISTANCE, DATASET_SAMPLE_RATE)
                                      .choose(annotations, tracks, path, &why);
    std::string description = "dataset " + path + ", " + formatNumber(reader.options().period, "%.3g") +
                              " s per annotation, boundary circle centre " + formatPoint(circle.center) + " radius " +
                              formatNumber(circle.radius) + " m, " + why;
    return datasetScenario(std::filesystem::path(path).stem().string(), reader, std::move(tracks), circle.center,
                           circle.radius, vMax, std::move(description));
}
}  // namespace

ScenarioCatalog::ScenarioCatalog(std::string dataDirectory) : dataDirectory_(std::move(dataDirectory)) {}

std::vector<std::string> ScenarioCatalog::names()
{
    std::vector<std::string> names{"sim"};
    for (const Sequence &s : SEQUENCES)
        names.emplace_back(s.name);
    return names;
}

Scenario ScenarioCatalog::load(const std::string &nameOrPath, const ScenarioOptions &options) const
{
    if (nameOrPath == "sim")
        return loadSimulation(options);
    for (const Sequence &s : SEQUENCES)
        if (nameOrPath == s.name)
            return loadSequence(s, dataDirectory_, options);

    std::error_code error;
    if (!std::filesystem::exists(nameOrPath, error))
    {
        std::string known;
        for (const std::string &n : names())
            known += (known.empty() ? "" : ", ") + n;
        throw world::InputError("--scenario " + nameOrPath + ": unknown scenario (known: " + known +
                                ") and no such file");
    }
    if (endsWithYaml(nameOrPath))
        return loadYamlFile(nameOrPath, options);
    return loadDatasetFile(nameOrPath, options);
}
}  // namespace stplan::scenarios
