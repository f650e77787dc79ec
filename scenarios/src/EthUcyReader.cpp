#include "stplan/scenarios/EthUcyReader.h"

#include <algorithm>
#include <charconv>
#include <climits>
#include <cmath>
#include <map>
#include <string_view>
#include <system_error>
#include <utility>

#include "Text.h"
#include "stplan/scenarios/InputLimits.h"
#include "stplan/world/Exception.h"

namespace stplan::scenarios
{
namespace
{
using detail::formatNumber;

/** Grid times closer than this (s) to a track's first or last annotation time are left out: the annotation time
    itself is a sample. */
constexpr double TIME_EPSILON = 1e-9;

const char *const FIELD_NAMES[4] = {"frame", "pedestrian id", "x", "y"};

/** The largest |value| each field may have (the id's range is that of int). */
const double FIELD_LIMITS[4] = {InputLimits::MAX_FRAME, 0.0, InputLimits::MAX_COORDINATE, InputLimits::MAX_COORDINATE};
const char *const FIELD_UNITS[4] = {"", "", " m", " m"};

bool isBlank(char c)
{
    return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

/** Parses the whole of text as a double (an optional leading '+' allowed); false unless it is a finite number. */
bool parseDouble(std::string_view text, double *value, bool *finite)
{
    if (!text.empty() && text.front() == '+')
    {
        text.remove_prefix(1);
        if (!text.empty() && (text.front() == '+' || text.front() == '-'))
            return false;
    }
    if (text.empty())
        return false;
    const auto result = std::from_chars(text.data(), text.data() + text.size(), *value);
    if (result.ptr != text.data() + text.size())
        return false;
    if (result.ec == std::errc::result_out_of_range)
    {
        *finite = false;
        return true;
    }
    if (result.ec != std::errc())
        return false;
    *finite = std::isfinite(*value);
    return true;
}

/** A pedestrian's annotations as times (s) and positions (m). */
struct TimedPositions
{
    std::vector<double> times;
    std::vector<Eigen::Vector2d> positions;
};

/** The times and positions of one pedestrian's annotations (sorted by frame), each checked: no second line for a
    frame, a time within InputLimits::MAX_TIME and a speed since the previous line within InputLimits::MAX_SPEED. */
TimedPositions timedPositions(int id, const std::vector<const EthUcyReader::Annotation *> &list, double firstFrame,
                              double step, double period, const std::string &source)
{
    TimedPositions timed;
    timed.times.reserve(list.size());
    timed.positions.reserve(list.size());
    for (std::size_t i = 0; i < list.size(); ++i)
    {
        const std::string where = source + ":" + std::to_string(list[i]->line) + ": ";
        if (i > 0 && list[i]->frame == list[i - 1]->frame)
            throw world::InputError(where + "pedestrian " + std::to_string(id) + " already has a line for frame " +
                                    formatNumber(list[i]->frame) + " (line " + std::to_string(list[i - 1]->line) + ")");
        const double t = (list[i]->frame - firstFrame) / step * period;
        if (!(t <= InputLimits::MAX_TIME))
            throw world::InputError(where + "frame " + formatNumber(list[i]->frame) + " gives the time " +
                                    formatNumber(t) + " s, beyond the limit of " + formatNumber(InputLimits::MAX_TIME) +
                                    " s (frame step " + formatNumber(step) + " from the first frame " +
                                    formatNumber(firstFrame) + ")");
        if (i > 0)
        {
            const double distance = (list[i]->position - timed.positions.back()).norm();
            const double duration = t - timed.times.back();
            if (distance > InputLimits::MAX_SPEED * duration)
                throw world::InputError(where + "pedestrian " + std::to_string(id) + " moves " +
                                        formatNumber(distance) + " m in " + formatNumber(duration) + " s since line " +
                                        std::to_string(list[i - 1]->line) + ", faster than the limit of " +
                                        formatNumber(InputLimits::MAX_SPEED) + " m/s");
        }
        timed.times.push_back(t);
        timed.positions.push_back(list[i]->position);
    }
    return timed;
}
}  // namespace

EthUcyReader::EthUcyReader(const Options &options) : options_(options)
{
    if (!std::isfinite(options_.period) || options_.period <= 0.0)
        throw world::SettingError("period",
                                  "must be a positive number (s per annotation), got " + formatNumber(options_.period));
    if (options_.period < InputLimits::MIN_PERIOD || options_.period > InputLimits::MAX_PERIOD)
        throw world::SettingError("period", "must be between " + formatNumber(InputLimits::MIN_PERIOD) + " and " +
                                                formatNumber(InputLimits::MAX_PERIOD) + " (s per annotation), got " +
                                                formatNumber(options_.period));
    if (!std::isfinite(options_.radius) || options_.radius <= 0.0)
        throw world::SettingError("safe_distance",
                                  "must be a positive number (m), got " + formatNumber(options_.radius));
    if (options_.radius < InputLimits::MIN_LENGTH || options_.radius > InputLimits::MAX_LENGTH)
        throw world::SettingError("safe_distance", "must be between " + formatNumber(InputLimits::MIN_LENGTH) +
                                                       " and " + formatNumber(InputLimits::MAX_LENGTH) + " (m), got " +
                                                       formatNumber(options_.radius));
    if (!std::isfinite(options_.sampleRate) || options_.sampleRate <= 0.0 ||
        options_.sampleRate > InputLimits::MAX_SAMPLE_RATE)
        throw world::Exception("EthUcyReader: the sample rate must be a positive number (Hz) up to " +
                               formatNumber(InputLimits::MAX_SAMPLE_RATE) + ", got " +
                               formatNumber(options_.sampleRate));
}

std::vector<EthUcyReader::Annotation> EthUcyReader::parse(const std::string &path) const
{
    const std::string text = detail::readFile(path);

    std::vector<Annotation> annotations;
    std::size_t lineNumber = 0;
    std::size_t begin = 0;
    if (text.compare(0, 3, "\xEF\xBB\xBF") == 0)
        begin = 3;  // a UTF-8 byte order mark
    while (begin < text.size())
    {
        std::size_t end = text.find('\n', begin);
        if (end == std::string::npos)
            end = text.size();
        const std::string_view line(text.data() + begin, end - begin);
        begin = end + 1;
        ++lineNumber;

        std::string_view fields[4];
        std::size_t count = 0;
        std::size_t i = 0;
        while (i < line.size())
        {
            while (i < line.size() && isBlank(line[i]))
                ++i;
            if (i == line.size())
                break;
            std::size_t j = i;
            while (j < line.size() && !isBlank(line[j]))
                ++j;
            if (count < 4)
                fields[count] = line.substr(i, j - i);
            ++count;
            i = j;
        }
        if (count == 0)
            continue;
        const std::string where = path + ":" + std::to_string(lineNumber) + ": ";
        if (count != 4)
            throw world::InputError(where + "expected 4 fields (frame, pedestrian id, x, y), found " +
                                    std::to_string(count));

        double values[4];
        for (std::size_t k = 0; k < 4; ++k)
        {
            bool finite = false;
            if (!parseDouble(fields[k], &values[k], &finite))
                throw world::InputError(where + FIELD_NAMES[k] + " '" + std::string(fields[k]) + "' is not a number");
            if (!finite)
                throw world::InputError(where + FIELD_NAMES[k] + " '" + std::string(fields[k]) +
                                        "' is not a finite number");
            if (k != 1 && std::abs(values[k]) > FIELD_LIMITS[k])
                throw world::InputError(where + FIELD_NAMES[k] + " '" + std::string(fields[k]) +
                                        "' is out of range (|" + FIELD_NAMES[k] +
                                        "| <= " + formatNumber(FIELD_LIMITS[k]) + FIELD_UNITS[k] + ")");
        }
        if (values[1] != std::floor(values[1]))
            throw world::InputError(where + "pedestrian id '" + std::string(fields[1]) + "' is not a whole number");
        if (values[1] < static_cast<double>(INT_MIN) || values[1] > static_cast<double>(INT_MAX))
            throw world::InputError(where + "pedestrian id '" + std::string(fields[1]) + "' is out of range");

        Annotation annotation;
        annotation.frame = values[0];
        annotation.id = static_cast<int>(values[1]);
        annotation.position = Eigen::Vector2d(values[2], values[3]);
        annotation.line = lineNumber;
        annotations.push_back(annotation);
    }
    if (annotations.empty())
        throw world::InputError(path + ": no observations");
    return annotations;
}

double EthUcyReader::frameStep(const std::vector<Annotation> &annotations)
{
    std::vector<double> frames;
    frames.reserve(annotations.size());
    for (const Annotation &a : annotations)
        frames.push_back(a.frame);
    std::sort(frames.begin(), frames.end());
    frames.erase(std::unique(frames.begin(), frames.end()), frames.end());
    if (frames.size() < 2)
        return 1.0;

    std::vector<double> differences;
    differences.reserve(frames.size() - 1);
    for (std::size_t i = 1; i < frames.size(); ++i)
        differences.push_back(frames[i] - frames[i - 1]);
    std::sort(differences.begin(), differences.end());

    // Groups of (nearly) equal differences, in increasing order; the first largest group wins.
    double best = differences.front();
    std::size_t bestCount = 0;
    for (std::size_t i = 0; i < differences.size();)
    {
        const double value = differences[i];
        const double tolerance = 1e-9 * std::max(1.0, std::abs(value));
        std::size_t j = i;
        while (j < differences.size() && differences[j] - value <= tolerance)
            ++j;
        if (j - i > bestCount)
        {
            best = value;
            bestCount = j - i;
        }
        i = j;
    }
    return best;
}

world::MovingObstacles EthUcyReader::resample(const std::vector<Annotation> &annotations,
                                              const std::string &source) const
{
    if (annotations.empty())
        throw world::InputError(source + ": no observations");
    const double step = frameStep(annotations);
    double firstFrame = annotations.front().frame;
    for (const Annotation &a : annotations)
        firstFrame = std::min(firstFrame, a.frame);

    std::map<int, std::vector<const Annotation *>> byId;
    for (const Annotation &a : annotations)
        byId[a.id].push_back(&a);

    if (byId.size() > InputLimits::MAX_TRACKS)
        throw world::InputError(source + ": " + std::to_string(byId.size()) + " pedestrians, more than the limit of " +
                                std::to_string(InputLimits::MAX_TRACKS) + " tracks for one input");

    const double rate = options_.sampleRate;
    std::size_t totalSamples = 0;
    world::MovingObstacles obstacles;
    for (auto &[id, list] : byId)
    {
        std::stable_sort(list.begin(), list.end(),
                         [](const Annotation *a, const Annotation *b) { return a->frame < b->frame; });
        const TimedPositions timed = timedPositions(id, list, firstFrame, step, options_.period, source);
        const std::vector<double> &times = timed.times;
        const std::vector<Eigen::Vector2d> &positions = timed.positions;

        const double t0 = times.front();
        const double t1 = times.back();
        const double span = (t1 - t0) * rate + 2.0;
        if (span > static_cast<double>(InputLimits::MAX_SAMPLES - totalSamples))
            throw world::InputError(source + ": too long to resample at " + formatNumber(rate) + " Hz (pedestrian " +
                                    std::to_string(id) + " spans " + formatNumber(t1 - t0) +
                                    " s): more than the limit of " + std::to_string(InputLimits::MAX_SAMPLES) +
                                    " samples for one input");

        world::ObstacleTrack track(id, options_.radius);
        track.addSample(t0, positions.front());
        std::size_t segment = 0;  // times[segment] <= t <= times[segment + 1]
        for (long long k = static_cast<long long>(std::ceil(t0 * rate)); true; ++k)
        {
            const double t = static_cast<double>(k) / rate;
            if (t >= t1 - TIME_EPSILON)
                break;
            if (t <= t0 + TIME_EPSILON)
                continue;
            while (segment + 2 < times.size() && times[segment + 1] < t)
                ++segment;
            const double ta = times[segment];
            const double tb = times[segment + 1];
            const double s = std::clamp((t - ta) / (tb - ta), 0.0, 1.0);
            track.addSample(t, positions[segment] + s * (positions[segment + 1] - positions[segment]));
        }
        if (times.size() > 1)
            track.addSample(t1, positions.back());
        totalSamples += track.sampleCount();
        obstacles.add(std::move(track));
    }
    return obstacles;
}

world::MovingObstacles EthUcyReader::read(const std::string &path) const
{
    return resample(parse(path), path);
}
}  // namespace stplan::scenarios
