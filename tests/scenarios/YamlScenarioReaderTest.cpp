#include <gtest/gtest.h>

#include <string>
#include <tuple>
#include <vector>

#include "common/InputErrors.h"
#include "stplan/ompl_ext/StaticObstacles.h"
#include "stplan/scenarios/YamlScenarioReader.h"
#include "stplan/spaces/Exception.h"

using stplan::ext::ObstacleTrack;
using stplan::ext::StaticObstacles;
using stplan::ext::WorkspaceBoundary;
using stplan::scenarios::Scenario;
using stplan::scenarios::YamlScenarioReader;

namespace
{
const std::string RESOURCES = STPLAN_TEST_RESOURCES_DIR;

std::string errorOf(const std::string &file)
{
    return stplan::test::inputErrorOf([&] { YamlScenarioReader().read(RESOURCES + "/" + file); });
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
    for (const auto &[file, line, reason] : cases)
    {
        const std::string message = errorOf(file);
        const std::string where = RESOURCES + "/" + file + ":" + std::to_string(line) + ": ";
        EXPECT_EQ(message.rfind(where, 0), 0u) << "expected '" << where << "...', got '" << message << "'";
        EXPECT_NE(message.find(reason), std::string::npos) << message;
    }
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
