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

/** The q-quantile (0 <= q <= 1) of values by linear interpolation between order statistics (numpy's default). */
double percentile(std::vector<double> values, double q)
{
    std::sort(values.begin(), values.end());
    const double h = q * static_cast<double>(values.size() - 1);
    const std::size_t lo = static_cast<std::size_t>(std::floor(h));
    const std::size_t hi = std::min(lo + 1, values.size() - 1);
    return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

bool endsWithYaml(const std::string &path)
{
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    return ext == ".yaml" || ext == ".yml";
}

/** A pedestrian scenario: tracks, a boundary circle and start and goal on its horizontal diameter. */
Scenario datasetScenario(std::string name, const EthUcyReader &reader,
                         const std::vector<EthUcyReader::Annotation> &annotations, const std::string &source,
                         const Eigen::Vector2d &center, double radius, double vMax, std::string description)
{
    world::World world(world::WorkspaceBoundary::circle(center, radius), reader.resample(annotations, source));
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

/** A boundary circle, m. */
struct Circle
{
    Eigen::Vector2d center;
    double radius;
};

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
    return datasetScenario(s.name, reader, reader.parse(file), file, circle.center, circle.radius, vMax,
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

/** The walkability rule's thresholds (docs/SEQUENCES.md): at least WALKED_BY distinct pedestrians pass within
    WALKED_WITHIN of a start or goal, and one is within DATASET_SAFE_DISTANCE of it in at most BUSY_SHARE of the
    10 Hz frames; radii are tried in steps of RADIUS_STEP. */
constexpr int WALKED_BY = 10;
constexpr double WALKED_WITHIN = 0.5;
constexpr double BUSY_SHARE = 0.2;
constexpr double RADIUS_STEP = 0.1;

/** How a point is used by the pedestrians: the distinct pedestrians whose 10 Hz samples pass within WALKED_WITHIN
    of it, and the share of the sequence's 10 Hz frames in which one is within DATASET_SAFE_DISTANCE. */
struct PointUse
{
    int pedestrians{0};
    double busyShare{0.0};
    bool acceptable() const { return pedestrians >= WALKED_BY && busyShare <= BUSY_SHARE; }
};

/** The samples of resampled tracks (all on the DATASET_SAMPLE_RATE grid) by frame number, with their pedestrians. */
class Frames
{
public:
    explicit Frames(const world::MovingObstacles &tracks)
    {
        for (const world::ObstacleTrack &track : tracks.tracks())
            for (std::size_t i = 0; i < track.times().size(); ++i)
            {
                const long long frame = std::llround(track.times()[i] * DATASET_SAMPLE_RATE);
                first_ = std::min(first_, frame);
                last_ = std::max(last_, frame);
                samples_.push_back({track.positions()[i], frame, track.id()});
            }
    }

    PointUse use(const Eigen::Vector2d &p) const
    {
        PointUse use;
        if (samples_.empty())
            return use;
        std::vector<int> passing;
        std::vector<long long> busy;
        for (const Sample &s : samples_)
        {
            const double d = (s.position - p).norm();
            if (d < WALKED_WITHIN)
                passing.push_back(s.id);
            if (d < DATASET_SAFE_DISTANCE)
                busy.push_back(s.frame);
        }
        std::sort(passing.begin(), passing.end());
        std::sort(busy.begin(), busy.end());
        use.pedestrians = static_cast<int>(std::unique(passing.begin(), passing.end()) - passing.begin());
        const auto busyFrames = static_cast<double>(std::unique(busy.begin(), busy.end()) - busy.begin());
        use.busyShare = busyFrames / static_cast<double>(last_ - first_ + 1);
        return use;
    }

private:
    struct Sample
    {
        Eigen::Vector2d position;
        long long frame;
        int id;
    };
    std::vector<Sample> samples_;
    long long first_{std::numeric_limits<long long>::max()};
    long long last_{std::numeric_limits<long long>::min()};
};

/** The boundary circle of a dataset by the shipped sequences' rule (docs/SEQUENCES.md): centred on the box of the
    2nd-98th percentiles of the annotated positions (rounded to 1 cm), with the largest radius, a multiple of 0.1 m
    and at most half the box's width, for which the start (centre - (R, 0)) and the goal (centre + (R, 0)) are
    walkable and mostly free. *why gets the figures behind the choice. */
Circle sequenceCircle(const std::vector<EthUcyReader::Annotation> &annotations, const world::MovingObstacles &tracks,
                      const std::string &path, std::string *why)
{
    std::vector<double> xs;
    std::vector<double> ys;
    xs.reserve(annotations.size());
    ys.reserve(annotations.size());
    for (const EthUcyReader::Annotation &a : annotations)
    {
        xs.push_back(a.position.x());
        ys.push_back(a.position.y());
    }
    const Eigen::Vector2d lower(percentile(xs, 0.02), percentile(ys, 0.02));
    const Eigen::Vector2d upper(percentile(xs, 0.98), percentile(ys, 0.98));
    const Eigen::Vector2d center = (0.5 * (lower + upper) * 100.0).array().round() / 100.0;
    const double halfWidth = 0.5 * (upper.x() - lower.x());
    const std::string box = "[" + formatNumber(lower.x()) + ", " + formatNumber(upper.x()) + "] x [" +
                            formatNumber(lower.y()) + ", " + formatNumber(upper.y()) + "]";
    const Frames frames(tracks);
    for (int k = static_cast<int>(std::floor(halfWidth / RADIUS_STEP + 1e-9)); k >= 1; --k)
    {
        const double radius = k * RADIUS_STEP;
        const PointUse start = frames.use(center - Eigen::Vector2d(radius, 0.0));
        if (!start.acceptable())
            continue;
        const PointUse goal = frames.use(center + Eigen::Vector2d(radius, 0.0));
        if (!goal.acceptable())
            continue;
        const auto figures = [](const PointUse &u)
        {
            return std::to_string(u.pedestrians) + " pedestrians within " + formatNumber(WALKED_WITHIN) + " m, " +
                   formatNumber(100.0 * u.busyShare, "%.0f") + " % of frames within " +
                   formatNumber(DATASET_SAFE_DISTANCE) + " m";
        };
        *why = "the shipped sequences' rule (docs/SEQUENCES.md): centre of the 2nd-98th percentile box " + box +
               ", the largest radius up to half its width (" + formatNumber(halfWidth) +
               " m) with a walkable, mostly free start (" + figures(start) + ") and goal (" + figures(goal) + ")";
        return Circle{center, radius};
    }
    throw world::InputError(path +
                            ": no boundary circle by the sequences' rule: no radius up to half the width of the "
                            "2nd-98th percentile box " +
                            box + " has a start and a goal that at least " + std::to_string(WALKED_BY) +
                            " pedestrians pass and that are free in " +
                            formatNumber(100.0 * (1.0 - BUSY_SHARE), "%.0f") +
                            " % of the frames; give one with --set circle=cx,cy,r");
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
    std::string why = "given by --set circle";
    const Circle circle = given ? *given : sequenceCircle(annotations, reader.resample(annotations, path), path, &why);
    std::string description = "dataset " + path + ", " + formatNumber(reader.options().period, "%.3g") +
                              " s per annotation, boundary circle centre " + formatPoint(circle.center) + " radius " +
                              formatNumber(circle.radius) + " m, " + why;
    return datasetScenario(std::filesystem::path(path).stem().string(), reader, annotations, path, circle.center,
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
