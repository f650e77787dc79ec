#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <tuple>
#include <vector>

#include "common/InputErrors.h"
#include "stplan/scenarios/InputLimits.h"
#include "stplan/scenarios/YamlScenarioReader.h"
#include "stplan/world/Exception.h"
#include "stplan/world/StaticObstacles.h"

using stplan::scenarios::InputLimits;
using stplan::scenarios::Scenario;
using stplan::scenarios::YamlScenarioReader;
using stplan::world::ObstacleTrack;
using stplan::world::StaticObstacles;
using stplan::world::WorkspaceBoundary;

namespace
{
const std::string RESOURCES = STPLAN_TEST_RESOURCES_DIR;

std::string errorOf(const std::string &file)
{
    return stplan::test::inputErrorOf([&] { YamlScenarioReader().read(RESOURCES + "/" + file); });
}

/** Each (file, 1-based line, part of the reason): reading the file throws "RESOURCES/FILE:LINE: ...reason...". */
void expectErrorsAt(const std::vector<std::tuple<std::string, int, std::string>> &cases)
{
    for (const auto &[file, line, reason] : cases)
    {
        const std::string message = errorOf(file);
        const std::string where = RESOURCES + "/" + file + ":" + std::to_string(line) + ": ";
        EXPECT_EQ(message.rfind(where, 0), 0u) << "expected '" << where << "...', got '" << message << "'";
        EXPECT_NE(message.find(reason), std::string::npos) << message;
    }
}
}  // namespace

TEST(YamlScenarioReader, ReadsEveryKey)
{
    const Scenario s = YamlScenarioReader().read(RESOURCES + "/good_scenario.yaml");
    EXPECT_EQ(s.name, "gap_wall");
    const WorkspaceBoundary &b = s.world.boundary();
    EXPECT_EQ(b.shape(), WorkspaceBoundary::Shape::RECTANGLE);
    EXPECT_EQ(b.lowerCorner(), Eigen::Vector2d(0.0, 0.0));
    EXPECT_EQ(b.upperCorner(), Eigen::Vector2d(10.0, 10.0));
    EXPECT_EQ(s.start, Eigen::Vector2d(0.0, 5.0));
    EXPECT_EQ(s.goal, Eigen::Vector2d(10.0, 5.0));
    EXPECT_DOUBLE_EQ(s.limits.vMax, 1.2);
    EXPECT_DOUBLE_EQ(s.limits.safeDistance, 0.25);
    EXPECT_DOUBLE_EQ(s.trialTimeBegin, 0.0);
    EXPECT_DOUBLE_EQ(s.trialTimeEnd, 5.0);
    EXPECT_NE(s.description.find("good_scenario.yaml"), std::string::npos);

    const auto &tracks = s.world.groundTruth().tracks();
    ASSERT_EQ(tracks.size(), 3u);
    // - {start: [5, 0], velocity: [0, 1], radius: 0.5, appear: 0, disappear: 20}
    EXPECT_EQ(tracks[0].id(), 1);
    EXPECT_DOUBLE_EQ(tracks[0].radius(), 0.5);
    EXPECT_EQ(tracks[0].times(), (std::vector<double>{0.0, 20.0}));
    EXPECT_EQ(tracks[0].positions()[0], Eigen::Vector2d(5.0, 0.0));
    EXPECT_EQ(tracks[0].positions()[1], Eigen::Vector2d(5.0, 20.0));
    // - {start: [6, 10], velocity: [0, -0.5]}: radius safe_distance, alive for the whole duration (30 s)
    EXPECT_EQ(tracks[1].id(), 2);
    EXPECT_DOUBLE_EQ(tracks[1].radius(), 0.25);
    EXPECT_EQ(tracks[1].times(), (std::vector<double>{0.0, 30.0}));
    EXPECT_EQ(tracks[1].positions()[1], Eigen::Vector2d(6.0, -5.0));
    // - start [2, 2], velocity [0.1, 0.2], appear 3 (block style)
    EXPECT_EQ(tracks[2].id(), 3);
    EXPECT_EQ(tracks[2].times(), (std::vector<double>{3.0, 30.0}));
    EXPECT_LT((tracks[2].positions()[1] - Eigen::Vector2d(4.7, 7.4)).norm(), 1e-12);
    Eigen::Vector2d p;
    EXPECT_FALSE(tracks[2].positionAt(2.9, &p));
    ASSERT_TRUE(tracks[2].positionAt(13.0, &p));
    EXPECT_LT((p - Eigen::Vector2d(3.0, 4.0)).norm(), 1e-12);

    EXPECT_DOUBLE_EQ(s.world.timeBegin(), 0.0);
    EXPECT_DOUBLE_EQ(s.world.timeEnd(), 30.0);
}

TEST(YamlScenarioReader, DefaultsForOptionalKeys)
{
    const Scenario s = YamlScenarioReader().read(RESOURCES + "/good_circle.yaml");
    EXPECT_EQ(s.name, "good_circle");  // the file's stem
    EXPECT_EQ(s.world.boundary().shape(), WorkspaceBoundary::Shape::CIRCLE);
    EXPECT_EQ(s.world.boundary().center(), Eigen::Vector2d(5.0, 5.0));
    EXPECT_DOUBLE_EQ(s.world.boundary().radius(), 5.0);
    EXPECT_DOUBLE_EQ(s.limits.vMax, 1.8);
    EXPECT_DOUBLE_EQ(s.limits.safeDistance, 0.3);
    EXPECT_DOUBLE_EQ(s.trialTimeBegin, 0.0);
    EXPECT_DOUBLE_EQ(s.trialTimeEnd, 0.0);
    EXPECT_TRUE(s.world.groundTruth().empty());
}

TEST(YamlScenarioReader, OverridesReplaceLimitsAndDefaultRadii)
{
    YamlScenarioReader::Options options;
    options.safeDistance = 0.4;
    options.vMax = 2.0;
    const Scenario s = YamlScenarioReader(options).read(RESOURCES + "/good_scenario.yaml");
    EXPECT_DOUBLE_EQ(s.limits.vMax, 2.0);
    EXPECT_DOUBLE_EQ(s.limits.safeDistance, 0.4);
    const auto &tracks = s.world.groundTruth().tracks();
    EXPECT_DOUBLE_EQ(tracks[0].radius(), 0.5);  // given in the file
    EXPECT_DOUBLE_EQ(tracks[1].radius(), 0.4);
    EXPECT_DOUBLE_EQ(tracks[2].radius(), 0.4);

    YamlScenarioReader::Options badSpeed;
    badSpeed.vMax = 0.0;
    EXPECT_EQ(stplan::test::settingOf([&] { YamlScenarioReader{badSpeed}; }), "v_max");
    YamlScenarioReader::Options badDistance;
    badDistance.safeDistance = -1.0;
    EXPECT_EQ(stplan::test::settingOf([&] { YamlScenarioReader{badDistance}; }), "safe_distance");
}

TEST(YamlScenarioReader, ErrorsNameFileAndLine)
{
    // file, 1-based line, part of the reason
    const std::vector<std::tuple<std::string, int, std::string>> cases = {
        {"bad_syntax.yaml", 4, ""},
        {"bad_missing_goal.yaml", 2, "missing required key 'goal'"},
        {"bad_unknown_key.yaml", 8, "unknown key 'velocty'"},
        {"bad_type.yaml", 2, "start[1] must be a number, got 'five'"},
        {"bad_pair.yaml", 4, "goal must be a pair [x, y]"},
        {"bad_nonfinite.yaml", 4, "duration must be a finite number"},
        {"bad_negative_radius.yaml", 8, "obstacle 2 radius must be positive"},
        {"bad_start_outside.yaml", 2, "start (-1, 5) is outside the boundary"},
        {"bad_goal_outside.yaml", 3, "goal (10, 6) is outside the boundary"},
        {"bad_start_in_obstacle.yaml", 2, "start (0, 5) is inside obstacle 2 (line 7"},
        {"bad_goal_in_obstacle.yaml", 3, "goal (10, 5) is inside obstacle 1 (line 5"},
        {"bad_shape.yaml", 2, "unknown boundary shape 'hexagon'"},
        {"bad_duplicate_key.yaml", 4, "repeated key 'start'"},
        {"bad_trial_time.yaml", 4, "trial_time [5, 1] ends before it begins"},
        {"bad_limits.yaml", 6, "limits v_max must be positive"},
        {"bad_empty.yaml", 1, "expected a mapping"},
        {"bad_root.yaml", 1, "expected a mapping"},
        {"bad_rectangle.yaml", 1, "must exceed lower"},
        {"bad_life.yaml", 6, "disappear (30 s) is before appear (40 s)"},
        {"bad_circle_radius.yaml", 3, "missing required key 'radius'"},
    };
    expectErrorsAt(cases);
    EXPECT_EQ(errorOf("no_such_file.yaml"), RESOURCES + "/no_such_file.yaml: cannot open");
}

TEST(YamlScenarioReader, StartAndGoalAreCheckedAtTheFirstTrialTime)
{
    // Both are covered at 0 s, neither at trial_time[0] = 2 s.
    const Scenario s = YamlScenarioReader().read(RESOURCES + "/good_late_start.yaml");
    EXPECT_EQ(s.world.groundTruth().size(), 2u);
    EXPECT_DOUBLE_EQ(s.trialTimeBegin, 2.0);
    EXPECT_DOUBLE_EQ(s.trialTimeEnd, 4.0);
    EXPECT_LT(s.world.groundTruth().clearance(s.start, 0.0), 0.0);
    EXPECT_GT(s.world.groundTruth().clearance(s.start, 2.0), 0.0);
    EXPECT_GT(s.world.groundTruth().clearance(s.goal, 2.0), 0.0);
}

TEST(YamlScenarioReader, ReadsStaticPolygons)
{
    const Scenario scenario = YamlScenarioReader().read(RESOURCES + "/static_polygon.yaml");
    const StaticObstacles &walls = scenario.world.staticObstacles();
    ASSERT_EQ(walls.size(), 2u);
    EXPECT_EQ(walls.polygons()[0].vertices().size(), 4u);
    EXPECT_EQ(walls.polygons()[0].margin(), 0.0);
    EXPECT_EQ(walls.polygons()[1].margin(), 0.2);
    EXPECT_NEAR(walls.clearance({5.0, 5.0}), 0.1, 1e-12);
    EXPECT_NE(scenario.description.find("2 static polygons"), std::string::npos);
}

TEST(YamlScenarioReader, RejectsBadStaticPolygonsWithTheirLine)
{
    const std::string bowTie = errorOf("bad_static_polygon.yaml");
    EXPECT_NE(bowTie.find("bad_static_polygon.yaml:6: static obstacle 1: the polygon intersects"), std::string::npos)
        << bowTie;
    const std::string startInside = errorOf("bad_static_start.yaml");
    EXPECT_NE(startInside.find("bad_static_start.yaml:3: start (1, 5) is inside static obstacle 1"), std::string::npos)
        << startInside;
}

TEST(YamlScenarioReader, RefusesDeepNestingWithItsOwnMessage)
{
    // 33 nested sequences on line 2 pass the limit of 32 levels with the top-level mapping; 600 nested mappings go
    // past yaml-cpp's own recursion limit too, and get the same message at the line where the limit is crossed.
    const std::vector<std::tuple<std::string, int, std::string>> cases = {
        {"bad_nesting.yaml", 2, "nested deeper than 32 levels"},
        {"bad_nesting_beyond_parser.yaml", 35, "nested deeper than 32 levels"},
    };
    expectErrorsAt(cases);
    // 32 levels are loaded and read by the schema, which finds the boundary of the wrong type.
    const std::string atLimit = errorOf("bad_nesting_at_limit.yaml");
    EXPECT_EQ(atLimit.find("nested deeper"), std::string::npos) << atLimit;
    EXPECT_NE(atLimit.find("bad_nesting_at_limit.yaml:2: boundary"), std::string::npos) << atLimit;
}

/** Values whose products would overflow later ("internal error") are out of range, with their line. */
TEST(YamlScenarioReader, ValuesOutOfRangeNameFileAndLine)
{
    const std::vector<std::tuple<std::string, int, std::string>> cases = {
        {"crash-11-life-overflow.yaml", 5, "obstacle 1 appear must be at least -1e+07 s, got -1e+308"},
        {"crash-11-v-max-underflow.yaml", 4, "limits v_max must be at least 0.001 m/s, got 1e-300"},
        {"crash-11-coordinate-overflow.yaml", 1, "boundary upper[0] must be at most 1e+06 m, got 1e+308"},
        {"crash-11-velocity-overflow.yaml", 5, "obstacle 1 velocity[0] must be at most 10000 m/s, got 1e+300"},
    };
    expectErrorsAt(cases);
    YamlScenarioReader::Options slow;
    slow.vMax = 1e-300;
    EXPECT_EQ(stplan::test::settingOf([&] { YamlScenarioReader{slow}; }), "v_max");
    YamlScenarioReader::Options huge;
    huge.safeDistance = 1e300;
    EXPECT_EQ(stplan::test::settingOf([&] { YamlScenarioReader{huge}; }), "safe_distance");
}

/** The values at the ends of every range are accepted. */
TEST(YamlScenarioReader, ValuesAtTheEndsOfTheirRangesAreAccepted)
{
    const std::string path = ::testing::TempDir() + "yaml_range_ends.yaml";
    {
        std::ofstream out(path);
        out << "boundary: {shape: rectangle, lower: [-1e6, -1e6], upper: [1e6, 1e6]}\n"
               "start: [-1e6, 0]\ngoal: [1e6, 0]\nlimits: {v_max: 0.001, safe_distance: 1e-6}\n"
               "duration: 1e7\ntrial_time: [-1e7, 1e7]\nobstacles:\n"
               "  - {start: [0, 1e6], velocity: [1e4, -1e4], radius: 1e6, appear: -1e7, disappear: 1e7}\n"
               "static_obstacles:\n  - {polygon: [[0, 0], [1, 0], [1, 1]], margin: 1e6}\n";
    }
    const std::string message = stplan::test::inputErrorOf([&] { YamlScenarioReader().read(path); });
    // Only the geometric check of the start against the huge margin may fail, never a range.
    EXPECT_EQ(message.find("must be at"), std::string::npos) << message;
    std::remove(path.c_str());
}

/** One input may not expand without bound: obstacles and polygon vertices are counted. */
TEST(YamlScenarioReader, CountsAreLimited)
{
    const std::string path = ::testing::TempDir() + "yaml_counts.yaml";
    const auto write = [&](const std::string &list, std::size_t count, const std::string &item)
    {
        std::ofstream out(path);
        out << "boundary: {shape: rectangle, lower: [0, 0], upper: [10, 10]}\nstart: [0, 5]\ngoal: [10, 5]\n"
            << list << ":\n";
        for (std::size_t i = 0; i < count; ++i)
            out << item;
    };
    const auto errorOfCounts = [&] { return stplan::test::inputErrorOf([&] { YamlScenarioReader().read(path); }); };
    write("obstacles", InputLimits::MAX_TRACKS, "  - {start: [5, 9], velocity: [0, 0]}\n");
    EXPECT_EQ(errorOfCounts(), "(no error)");
    write("obstacles", InputLimits::MAX_TRACKS + 1, "  - {start: [5, 9], velocity: [0, 0]}\n");
    EXPECT_EQ(errorOfCounts(), path + ":10005: obstacle 10001: more than the limit of 10000 obstacles for one input");
    write("static_obstacles", 1, "  - polygon:\n");
    {
        std::ofstream out(path, std::ios::app);
        for (std::size_t i = 0; i <= InputLimits::MAX_POLYGON_VERTICES; ++i)
            out << "    - [" << 5 + std::cos(0.0001 * i) << ", " << 5 + std::sin(0.0001 * i) << "]\n";
    }
    EXPECT_NE(
        errorOfCounts().find("static obstacle 1: the static polygons have more than the limit of 100000 vertices"),
        std::string::npos)
        << errorOfCounts();
    std::remove(path.c_str());
}
