// The boundary circle a dataset file gets by the shipped sequences' rule (docs/SEQUENCES.md): the search agrees with
// trying every radius, and the inputs whose coordinates once set its cost (wide boxes, many samples, few
// pedestrians) get their answer.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "common/InputErrors.h"
#include "stplan/scenarios/EthUcyReader.h"
#include "stplan/scenarios/ScenarioCatalog.h"
#include "stplan/world/Exception.h"

using stplan::world::MovingObstacles;
using stplan::scenarios::EthUcyReader;
using stplan::scenarios::ScenarioCatalog;

namespace
{
/** A dataset file of the test's own, removed at the end. */
class DatasetFile
{
public:
    DatasetFile(const std::string &name, const std::string &text)
      : path_((std::filesystem::temp_directory_path() / ("stplan_circle_" + name + ".txt")).string())
    {
        std::ofstream(path_) << text;
    }
    ~DatasetFile() { std::filesystem::remove(path_); }
    DatasetFile(const DatasetFile &) = delete;
    DatasetFile &operator=(const DatasetFile &) = delete;
    const std::string &path() const { return path_; }

private:
    std::string path_;
};

double percentile(std::vector<double> values, double q)
{
    std::sort(values.begin(), values.end());
    const double h = q * static_cast<double>(values.size() - 1);
    const auto lo = static_cast<std::size_t>(std::floor(h));
    const std::size_t hi = std::min(lo + 1, values.size() - 1);
    return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

/** Whether a point is walked by 10 pedestrians (within 0.5 m) and busy (within 0.4 m) in at most 20 % of the frames. */
bool acceptable(const MovingObstacles &tracks, const Eigen::Vector2d &p)
{
    std::set<int> passing;
    std::set<long long> busy;
    long long first = std::numeric_limits<long long>::max();
    long long last = std::numeric_limits<long long>::min();
    for (const auto &track : tracks.tracks())
        for (std::size_t i = 0; i < track.times().size(); ++i)
        {
            const long long frame = std::llround(track.times()[i] * 10.0);
            first = std::min(first, frame);
            last = std::max(last, frame);
            const double d = (track.positions()[i] - p).norm();
            if (d < 0.5)
                passing.insert(track.id());
            if (d < 0.4)
                busy.insert(frame);
        }
    return passing.size() >= 10 && static_cast<double>(busy.size()) / static_cast<double>(last - first + 1) <= 0.2;
}

/** The rule tried radius by radius, from half the percentile box's width down: the reference. */
std::optional<double> everyRadius(const std::string &path)
{
    const EthUcyReader reader;
    const auto annotations = reader.parse(path);
    const MovingObstacles tracks = reader.resample(annotations, path);
    std::vector<double> xs;
    std::vector<double> ys;
    for (const auto &a : annotations)
    {
        xs.push_back(a.position.x());
        ys.push_back(a.position.y());
    }
    const Eigen::Vector2d lower(percentile(xs, 0.02), percentile(ys, 0.02));
    const Eigen::Vector2d upper(percentile(xs, 0.98), percentile(ys, 0.98));
    const Eigen::Vector2d center = (0.5 * (lower + upper) * 100.0).array().round() / 100.0;
    for (int k = static_cast<int>(std::floor(0.5 * (upper.x() - lower.x()) / 0.1 + 1e-9)); k >= 1; --k)
    {
        const double radius = k * 0.1;
        if (acceptable(tracks, center - Eigen::Vector2d(radius, 0.0)) &&
            acceptable(tracks, center + Eigen::Vector2d(radius, 0.0)))
            return radius;
    }
    return std::nullopt;
}

/** The radius ScenarioCatalog chose for the file, or nothing when it refused it for want of a circle. */
std::optional<double> chosenRadius(const std::string &path)
{
    try
    {
        return ScenarioCatalog("/nonexistent").load(path).world.boundary().radius();
    }
    catch (const stplan::world::InputError &e)
    {
        EXPECT_NE(std::string(e.what()).find("no boundary circle by the sequences' rule"), std::string::npos)
            << e.what();
        return std::nullopt;
    }
}

/** Pedestrians at the shipped files' 10-frame step: most walk the length of a 16 m x 6 m area near its horizontal
    mid-line, either way, the rest cross it anywhere. */
std::string crowdText(std::mt19937_64 &rng, int pedestrians)
{
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::string text;
    for (int id = 1; id <= pedestrians; ++id)
    {
        const int begin = 10 * static_cast<int>(unit(rng) * 200);
        const bool alongTheLine = unit(rng) < 0.7;
        const double y = alongTheLine ? 3.0 + 0.8 * (unit(rng) - 0.5) : 6.0 * unit(rng);
        const double direction = unit(rng) < 0.5 ? 1.0 : -1.0;
        const double x0 = alongTheLine ? 8.0 - direction * (7.0 + 2.0 * unit(rng)) : 16.0 * unit(rng);
        const double vx = direction * (0.8 + 0.6 * unit(rng));
        const double vy = (unit(rng) - 0.5) * 0.2;
        const int steps = alongTheLine ? static_cast<int>(17.0 / std::abs(vx) / 0.4) : 5 + static_cast<int>(unit(rng) * 20);
        for (int s = 0; s <= steps; ++s)
        {
            char line[96];
            std::snprintf(line, sizeof line, "%d %d %.3f %.3f\n", begin + 10 * s, id, x0 + vx * 0.4 * s,
                          y + vy * 0.4 * s);
            text += line;
        }
    }
    return text;
}
}  // namespace

TEST(BoundaryCircleRule, AgreesWithTryingEveryRadius)
{
    std::mt19937_64 rng(20261225);
    int found = 0;
    int refused = 0;
    for (int i = 0; i < 40; ++i)
    {
        const DatasetFile file("crowd" + std::to_string(i), crowdText(rng, 8 + i % 30));
        const std::optional<double> expected = everyRadius(file.path());
        const std::optional<double> chosen = chosenRadius(file.path());
        ASSERT_EQ(expected.has_value(), chosen.has_value()) << "crowd " << i;
        if (expected)
        {
            EXPECT_DOUBLE_EQ(*chosen, *expected) << "crowd " << i;
        }
        (expected ? found : refused)++;
    }
    // Both answers occur, so the comparison covers both.
    EXPECT_GE(found, 10);
    EXPECT_GE(refused, 5);
}

TEST(BoundaryCircleRule, AWideBoxWithTwoPedestriansIsRefused)
{
    // The percentile box is 940 km wide; trying every radius took hours.
    const DatasetFile file("wide", "0 1 0 0\n1 1 0 0\n200000 1 0 0\n0 2 1e6 0\n");
    const std::string message = stplan::test::inputErrorOf([&] { ScenarioCatalog("/nonexistent").load(file.path()); });
    EXPECT_EQ(message.rfind(file.path() + ": no boundary circle by the sequences' rule", 0), 0u) << message;
}

TEST(BoundaryCircleRule, ManySamplesOnAWideLineGetTheirAnswer)
{
    // Pedestrians walking 200 km along the mid-line over 8,000 s: about 960,000 samples at 10 Hz, every radius up to
    // 100 km walked. Twelve pass the rule at its largest radius; nine are ten only where a tenth stands, at the centre.
    for (const int pedestrians : {12, 9})
    {
        SCOPED_TRACE(pedestrians);
        std::string text;
        for (int f = 0; f < 10; ++f)  // a one-frame step, so that the far frame is 8,000 s away
            text += std::to_string(f) + " 100 " + std::to_string(0.001 * f) + " 0\n";
        for (int id = 0; id < pedestrians; ++id)
            text += "0 " + std::to_string(id) + " -100000 0\n20000 " + std::to_string(id) + " 100000 " +
                    std::to_string(0.01 * id) + "\n";
        const DatasetFile file("line" + std::to_string(pedestrians), text);
        const std::optional<double> chosen = chosenRadius(file.path());
        if (pedestrians == 12)
        {
            ASSERT_TRUE(chosen.has_value());
            EXPECT_NEAR(*chosen, 100000.0, 1e-6);
        }
        else
        {
            ASSERT_TRUE(chosen.has_value());
            EXPECT_LE(*chosen, 0.5 + 1e-9);
        }
    }
}
