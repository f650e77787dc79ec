#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "common/InputErrors.h"
#include "stplan/scenarios/ScenarioCatalog.h"
#include "stplan/world/Exception.h"

using stplan::scenarios::Scenario;
using stplan::scenarios::ScenarioCatalog;
using stplan::scenarios::ScenarioOptions;
using stplan::world::InputError;
using stplan::world::ObstacleTrack;
using stplan::world::WorkspaceBoundary;

namespace
{
const std::string RESOURCES = STPLAN_TEST_RESOURCES_DIR;
const std::string DATA = STPLAN_DATA_DIR;

ScenarioOptions withOverrides(std::map<std::string, std::string> overrides, std::uint64_t seed = 1)
{
    ScenarioOptions options;
    options.seed = seed;
    options.overrides = std::move(overrides);
    return options;
}

std::string errorOf(const std::string &name, const ScenarioOptions &options = ScenarioOptions())
{
    return stplan::test::inputErrorOf([&] { ScenarioCatalog(DATA).load(name, options); });
}

bool startsWith(const std::string &text, const std::string &prefix)
{
    return text.rfind(prefix, 0) == 0;
}

struct SequenceCircle
{
    std::string name;
    double x;
    double y;
    double radius;
    std::size_t pedestrians;
};

/** The table of docs/SEQUENCES.md (pedestrian counts from data/eth_ucy/README.md). */
const std::vector<SequenceCircle> SEQUENCES = {
    {"students001", 7.82, 6.88, 5.5, 415},   {"students003", 7.73, 7.05, 7.1, 434},
    {"crowds_zara01", 7.59, 5.36, 7.2, 148}, {"crowds_zara02", 7.50, 6.36, 7.3, 204},
    {"crowds_zara03", 7.53, 6.42, 7.4, 137}, {"biwi_eth", 4.69, 4.83, 8.5, 360},
    {"biwi_hotel", 1.06, -2.83, 2.2, 389},
};
}  // namespace

TEST(ScenarioCatalog, Names)
{
    EXPECT_EQ(ScenarioCatalog::names(),
              (std::vector<std::string>{"sim", "students001", "students003", "crowds_zara01", "crowds_zara02",
                                        "crowds_zara03", "biwi_eth", "biwi_hotel"}));
}

TEST(ScenarioCatalog, SimulationWithSeedAndOverrides)
{
    const ScenarioCatalog catalog(DATA);
    const Scenario a = catalog.load("sim");
    EXPECT_EQ(a.name, "sim");
    EXPECT_EQ(a.world.groundTruth().size(), 40u);
    EXPECT_EQ(a.description, "simulation 10x10 m, 40 obstacles at 1.2-1.8 m/s, seed 1, an obstacle process per trial");

    const Scenario b = catalog.load("sim", withOverrides({{"obstacles", "12"},
                                                          {"speed_min", "0.5"},
                                                          {"speed_max", " 0.75 "},
                                                          {"safe_distance", "0.2"},
                                                          {"v_max", "2.6"},
                                                          {"size", "12"},
                                                          {"duration", "120"}},
                                                         9));
    EXPECT_EQ(b.description, "simulation 12x12 m, 12 obstacles at 0.5-0.75 m/s, seed 9, an obstacle process per trial");
    EXPECT_EQ(b.world.groundTruth().size(), 12u);
    EXPECT_DOUBLE_EQ(b.limits.safeDistance, 0.2);
    EXPECT_DOUBLE_EQ(b.limits.vMax, 2.6);
    EXPECT_EQ(b.goal, Eigen::Vector2d(12.0, 6.0));
    EXPECT_DOUBLE_EQ(b.world.timeEnd(), 120.0);
    EXPECT_DOUBLE_EQ(b.trialTimeEnd, 80.0);
    EXPECT_DOUBLE_EQ(b.world.groundTruth().tracks()[0].radius(), 0.2);

    // The seed comes from the options.
    const Scenario c = catalog.load("sim", withOverrides({}, 9));
    const Scenario d = catalog.load("sim", withOverrides({}, 9));
    EXPECT_EQ(c.world.groundTruth().tracks()[3].positions(), d.world.groundTruth().tracks()[3].positions());
    EXPECT_NE(c.world.groundTruth().tracks()[3].positions()[0], a.world.groundTruth().tracks()[3].positions()[0]);
}

TEST(ScenarioCatalog, SimulationRejectsBadOverrides)
{
    EXPECT_TRUE(startsWith(errorOf("sim", withOverrides({{"period", "0.4"}})), "period: not an option"));
    EXPECT_TRUE(
        startsWith(errorOf("sim", withOverrides({{"obstacles", "abc"}})), "obstacles: 'abc' is not a finite number"));
    EXPECT_TRUE(
        startsWith(errorOf("sim", withOverrides({{"obstacles", "2.5"}})), "obstacles: must be a whole number >= 0"));
    EXPECT_TRUE(
        startsWith(errorOf("sim", withOverrides({{"obstacles", "-3"}})), "obstacles: must be a whole number >= 0"));
    EXPECT_TRUE(startsWith(errorOf("sim", withOverrides({{"obstacles", "20000"}})), "obstacles:"));
    EXPECT_TRUE(startsWith(errorOf("sim", withOverrides({{"size", "inf"}})), "size: 'inf' is not a finite"));
    EXPECT_TRUE(startsWith(errorOf("sim", withOverrides({{"size", ""}})), "size: '' is not a finite"));
    EXPECT_TRUE(startsWith(errorOf("sim", withOverrides({{"v_max", "1.8m"}})), "v_max: '1.8m' is not"));
    EXPECT_TRUE(startsWith(errorOf("sim", withOverrides({{"speed_min", "2"}})), "speed_max:"));
    EXPECT_TRUE(startsWith(errorOf("sim", withOverrides({{"duration", "30"}})), "duration:"));
    EXPECT_TRUE(startsWith(errorOf("sim", withOverrides({{"safe_distance", "0"}})), "safe_distance:"));
    EXPECT_TRUE(startsWith(errorOf("sim", withOverrides({{"world_per_trial", "2"}})), "world_per_trial: must be 1"));
}

TEST(ScenarioCatalog, BadSettingsThrowSettingErrorsNamingTheSetting)
{
    const std::string sequenceFile = RESOURCES + "/small_sequence.txt";
    const std::string yamlFile = RESOURCES + "/good_scenario.yaml";
    // scenario, setting, value, the setting the error names
    const std::vector<std::tuple<std::string, std::string, std::string, std::string>> cases = {
        {"sim", "nonsense", "1", "nonsense"},
        {"sim", "obstacles", "-1", "obstacles"},
        {"sim", "obstacles", "abc", "obstacles"},
        {"sim", "obstacles", "20000", "obstacles"},
        {"sim", "speed_min", "2", "speed_max"},
        {"sim", "world_per_trial", "2", "world_per_trial"},
        {"sim", "v_max", "0", "v_max"},
        {"students003", "period", "0", "period"},
        {"students003", "safe_distance", "-1", "safe_distance"},
        {"students003", "v_max", "0", "v_max"},
        {sequenceFile, "size", "3", "size"},
        {sequenceFile, "v_max", "0", "v_max"},
        {yamlFile, "safe_distance", "0", "safe_distance"},
        {yamlFile, "period", "1", "period"},
        // The ranges of InputLimits.
        {"sim", "v_max", "1e-300", "v_max"},
        {"sim", "speed_max", "1e300", "speed_max"},
        {"students003", "period", "1e-300", "period"},
        {"students003", "v_max", "1e300", "v_max"},
        {sequenceFile, "safe_distance", "1e300", "safe_distance"},
        {yamlFile, "v_max", "1e-300", "v_max"},
        {yamlFile, "safe_distance", "1e300", "safe_distance"},
    };
    for (const auto &[scenario, key, value, named] : cases)
        EXPECT_EQ(stplan::test::settingOf(
                      [&] {
                          ScenarioCatalog(DATA).load(scenario, withOverrides({{key, value}}));
                      }),
                  named)
            << scenario << " with " << key << "=" << value;
    // Errors about a name or a file are not about a setting.
    EXPECT_EQ(stplan::test::settingOf([] { ScenarioCatalog(DATA).load("students002"); }), "(another error)");
    EXPECT_EQ(stplan::test::settingOf([] { ScenarioCatalog(DATA).load(RESOURCES + "/bad_number.txt"); }),
              "(another error)");

    try
    {
        ScenarioCatalog(DATA).load("sim", withOverrides({{"v_max", "0"}}));
        ADD_FAILURE() << "no error";
    }
    catch (const stplan::world::SettingError &e)
    {
        EXPECT_EQ(e.setting(), "v_max");
        EXPECT_EQ(e.problem(), "must be a positive number (m/s), got 0");
        EXPECT_EQ(std::string(e.what()), "v_max: must be a positive number (m/s), got 0");
    }
}

TEST(ScenarioCatalog, SimulationWorldPerTrialSwitch)
{
    const ScenarioCatalog catalog(DATA);
    EXPECT_TRUE(catalog.load("sim").trialWorld);
    EXPECT_TRUE(catalog.load("sim", withOverrides({{"world_per_trial", "1"}})).trialWorld);
    EXPECT_FALSE(catalog.load("sim", withOverrides({{"world_per_trial", "0"}})).trialWorld);
    EXPECT_FALSE(catalog.load("students003").trialWorld);
}

TEST(ScenarioCatalog, EverySequenceLoadsWithItsCircle)
{
    const ScenarioCatalog catalog(DATA);
    for (const SequenceCircle &expected : SEQUENCES)
    {
        SCOPED_TRACE(expected.name);
        const Scenario s = catalog.load(expected.name);
        EXPECT_EQ(s.name, expected.name);
        const WorkspaceBoundary &b = s.world.boundary();
        ASSERT_EQ(b.shape(), WorkspaceBoundary::Shape::CIRCLE);
        EXPECT_DOUBLE_EQ(b.center().x(), expected.x);
        EXPECT_DOUBLE_EQ(b.center().y(), expected.y);
        EXPECT_DOUBLE_EQ(b.radius(), expected.radius);
        EXPECT_LT((s.start - Eigen::Vector2d(expected.x - expected.radius, expected.y)).norm(), 1e-12);
        EXPECT_LT((s.goal - Eigen::Vector2d(expected.x + expected.radius, expected.y)).norm(), 1e-12);
        EXPECT_DOUBLE_EQ(s.limits.vMax, 1.5);
        EXPECT_DOUBLE_EQ(s.limits.safeDistance, 0.4);
        EXPECT_EQ(s.world.groundTruth().size(), expected.pedestrians);
        for (const ObstacleTrack &track : s.world.groundTruth().tracks())
            EXPECT_DOUBLE_EQ(track.radius(), 0.4);
        EXPECT_DOUBLE_EQ(s.trialTimeBegin, s.world.timeBegin());
        EXPECT_DOUBLE_EQ(s.trialTimeEnd, std::max(s.world.timeBegin(), s.world.timeEnd() - 30.0));
        EXPECT_GT(s.trialTimeEnd, s.trialTimeBegin + 60.0);
        EXPECT_TRUE(startsWith(s.description, expected.name + ", " + (expected.name == "biwi_eth" ? "0.667" : "0.4") +
                                                  " s per annotation"))
            << s.description;
    }
}

/** The rule the circles were chosen by (docs/SEQUENCES.md): start and goal are walked through (at least 10
    pedestrians pass within 0.5 m) and mostly free (a pedestrian within C_s at most 20% of the 10 Hz frames). */
TEST(ScenarioCatalog, StartAndGoalAreWalkableAndMostlyFree)
{
    const ScenarioCatalog catalog(DATA);
    for (const SequenceCircle &expected : SEQUENCES)
    {
        SCOPED_TRACE(expected.name);
        const Scenario s = catalog.load(expected.name);
        for (const Eigen::Vector2d &p : {s.start, s.goal})
        {
            std::set<int> passing;
            for (const ObstacleTrack &track : s.world.groundTruth().tracks())
                for (const Eigen::Vector2d &q : track.positions())
                    if ((q - p).norm() < 0.5)
                        passing.insert(track.id());
            EXPECT_GE(passing.size(), 10u);

            int frames = 0;
            int occupied = 0;
            for (long k = 0; k / 10.0 <= s.world.timeEnd(); ++k, ++frames)
                occupied += s.world.groundTruth().clearance(p, k / 10.0) < 0.0;
            EXPECT_LE(occupied, frames / 5) << occupied << " of " << frames << " frames";
        }
    }
}

TEST(ScenarioCatalog, BiwiEthPeriod)
{
    const ScenarioCatalog catalog(DATA);
    const Scenario rescaled = catalog.load("biwi_eth");
    EXPECT_EQ(rescaled.description.rfind("biwi_eth, 0.667 s per annotation (rescaled, see data/eth_ucy/README.md)", 0),
              0u)
        << rescaled.description;
    // Pedestrian 2 first appears two annotations after the first frame.
    const auto &tracks = rescaled.world.groundTruth().tracks();
    EXPECT_EQ(tracks[1].id(), 2);
    EXPECT_DOUBLE_EQ(tracks[1].beginTime(), 2.0 * 0.4 * 10.0 / 6.0);

    const Scenario raw = catalog.load("biwi_eth", withOverrides({{"period", "0.4"}}));
    EXPECT_DOUBLE_EQ(raw.world.groundTruth().tracks()[1].beginTime(), 0.8);
    EXPECT_NE(raw.description.find("0.4 s per annotation (period overridden;"), std::string::npos) << raw.description;
    EXPECT_NEAR(raw.world.timeEnd() / rescaled.world.timeEnd(), 0.6, 1e-12);
}

TEST(ScenarioCatalog, SequenceOverrides)
{
    const Scenario s = ScenarioCatalog(DATA).load(
        "crowds_zara01", withOverrides({{"safe_distance", "0.5"}, {"v_max", "1.0"}, {"period", "0.5"}}));
    EXPECT_DOUBLE_EQ(s.limits.safeDistance, 0.5);
    EXPECT_DOUBLE_EQ(s.limits.vMax, 1.0);
    for (const ObstacleTrack &track : s.world.groundTruth().tracks())
        EXPECT_DOUBLE_EQ(track.radius(), 0.5);
    EXPECT_DOUBLE_EQ(s.world.timeEnd(), 9010.0 / 10.0 * 0.5);  // crowds_zara01's frames run from 0 to 9010

    EXPECT_TRUE(startsWith(errorOf("students003", withOverrides({{"obstacles", "3"}})),
                           "obstacles: not an option of scenario students003 (known: period, safe_distance, "
                           "v_max, circle)"));
    EXPECT_TRUE(startsWith(errorOf("students003", withOverrides({{"period", "-1"}})), "period:"));
    EXPECT_TRUE(startsWith(errorOf("students003", withOverrides({{"period", "nan"}})), "period: 'nan'"));
    EXPECT_TRUE(startsWith(errorOf("students003", withOverrides({{"v_max", "0"}})), "v_max:"));
    EXPECT_TRUE(startsWith(errorOf("students003", withOverrides({{"safe_distance", "x"}})), "safe_distance:"));
}

TEST(ScenarioCatalog, UnknownName)
{
    EXPECT_EQ(errorOf("students002"),
              "--scenario students002: unknown scenario (known: sim, students001, students003, "
              "crowds_zara01, crowds_zara02, crowds_zara03, biwi_eth, biwi_hotel) and no such "
              "file");
    const std::string message = ScenarioCatalog("/nonexistent").load("sim").name;  // sim needs no data
    EXPECT_EQ(message, "sim");
    try
    {
        ScenarioCatalog("/nonexistent").load("students003");
        ADD_FAILURE() << "no error";
    }
    catch (const InputError &e)
    {
        EXPECT_NE(std::string(e.what()).find("students003.txt: cannot open"), std::string::npos) << e.what();
    }
}

TEST(ScenarioCatalog, ADatasetFileGetsItsCircleByTheSequencesRule)
{
    // The rule that chose the shipped circles (docs/SEQUENCES.md), applied to the shipped files as plain paths, gives
    // back every tabled centre and radius.
    const ScenarioCatalog catalog(DATA);
    for (const SequenceCircle &expected : SEQUENCES)
    {
        SCOPED_TRACE(expected.name);
        const ScenarioOptions options =
            expected.name == "biwi_eth" ? withOverrides({{"period", "0.6666666666666666"}}) : ScenarioOptions();
        const Scenario s = catalog.load(DATA + "/eth_ucy/" + expected.name + ".txt", options);
        const WorkspaceBoundary &b = s.world.boundary();
        ASSERT_EQ(b.shape(), WorkspaceBoundary::Shape::CIRCLE);
        EXPECT_NEAR(b.center().x(), expected.x, 1e-9);
        EXPECT_NEAR(b.center().y(), expected.y, 1e-9);
        EXPECT_NEAR(b.radius(), expected.radius, 1e-9);
        EXPECT_LT((s.start - (b.center() - Eigen::Vector2d(b.radius(), 0.0))).norm(), 1e-12);
        // The description says which circle and why.
        EXPECT_NE(s.description.find("the shipped sequences' rule"), std::string::npos) << s.description;
        EXPECT_NE(s.description.find("pedestrians within 0.5 m"), std::string::npos) << s.description;
    }
}

TEST(ScenarioCatalog, ADatasetPathReadsItsSettingsAndACircleCanBeGiven)
{
    // small_sequence.txt has 3 pedestrians: no start and goal that 10 pedestrians pass, so it needs a given circle.
    const std::string file = RESOURCES + "/small_sequence.txt";
    const std::string message = errorOf(file);
    EXPECT_TRUE(startsWith(message, file + ": no boundary circle by the sequences' rule")) << message;
    EXPECT_NE(message.find("--set circle=cx,cy,r"), std::string::npos) << message;

    const Scenario s = ScenarioCatalog(DATA).load(file, withOverrides({{"circle", "2, 3.5,2.5"}}));
    EXPECT_EQ(s.name, "small_sequence");
    const WorkspaceBoundary &b = s.world.boundary();
    ASSERT_EQ(b.shape(), WorkspaceBoundary::Shape::CIRCLE);
    EXPECT_DOUBLE_EQ(b.center().x(), 2.0);
    EXPECT_DOUBLE_EQ(b.center().y(), 3.5);
    EXPECT_DOUBLE_EQ(b.radius(), 2.5);
    EXPECT_LT((s.start - Eigen::Vector2d(-0.5, 3.5)).norm(), 1e-12);
    EXPECT_LT((s.goal - Eigen::Vector2d(4.5, 3.5)).norm(), 1e-12);
    EXPECT_DOUBLE_EQ(s.limits.vMax, 1.5);
    EXPECT_DOUBLE_EQ(s.limits.safeDistance, 0.4);
    EXPECT_EQ(s.world.groundTruth().size(), 3u);
    EXPECT_DOUBLE_EQ(s.world.timeEnd(), 2.0);  // 0.4 s per annotation
    EXPECT_DOUBLE_EQ(s.trialTimeBegin, 0.0);
    EXPECT_DOUBLE_EQ(s.trialTimeEnd, 0.0);  // shorter than 30 s
    EXPECT_NE(s.description.find("given by --set circle"), std::string::npos) << s.description;

    const Scenario slow =
        ScenarioCatalog(DATA).load(file, withOverrides({{"period", "1"}, {"v_max", "0.8"}, {"circle", "2,3,2"}}));
    EXPECT_DOUBLE_EQ(slow.world.timeEnd(), 5.0);
    EXPECT_DOUBLE_EQ(slow.limits.vMax, 0.8);

    // A shipped sequence takes a given circle too.
    const Scenario given = ScenarioCatalog(DATA).load("students003", withOverrides({{"circle", "7,7,5"}}));
    EXPECT_DOUBLE_EQ(given.world.boundary().radius(), 5.0);

    // Bad circles name the setting; errors in the file keep naming it.
    for (const char *bad : {"1,2", "1,2,3,4", "1,x,3", "1,2,0", "1,2,-1", "", "1,2,inf"})
    {
        const std::string m = errorOf(file, withOverrides({{"circle", bad}}));
        EXPECT_TRUE(startsWith(m, "circle: ")) << bad << ": " << m;
    }
    const std::string badFile = errorOf(RESOURCES + "/bad_number.txt", withOverrides({{"circle", "0,0,1"}}));
    EXPECT_TRUE(startsWith(badFile, RESOURCES + "/bad_number.txt:2: ")) << badFile;
    EXPECT_TRUE(startsWith(errorOf(file, withOverrides({{"size", "3"}, {"circle", "0,0,1"}})), "size: not an option"));
}

TEST(ScenarioCatalog, YamlPathWithOverrides)
{
    const std::string file = RESOURCES + "/good_scenario.yaml";
    const Scenario s = ScenarioCatalog(DATA).load(file, withOverrides({{"safe_distance", "0.35"}, {"v_max", "1"}}));
    EXPECT_EQ(s.name, "gap_wall");
    EXPECT_DOUBLE_EQ(s.limits.safeDistance, 0.35);
    EXPECT_DOUBLE_EQ(s.limits.vMax, 1.0);
    EXPECT_DOUBLE_EQ(s.world.groundTruth().tracks()[1].radius(), 0.35);
    EXPECT_TRUE(startsWith(errorOf(file, withOverrides({{"period", "0.4"}})), "period: not an option"));
    const std::string message = errorOf(RESOURCES + "/bad_unknown_key.yaml");
    EXPECT_TRUE(startsWith(message, RESOURCES + "/bad_unknown_key.yaml:8: ")) << message;
}

/** Reading stops at the limit of an input file, so `--scenario /dev/zero` ends. */
TEST(ScenarioCatalog, ReadingStopsAtTheFileSizeLimit)
{
    EXPECT_EQ(errorOf("/dev/zero"), "/dev/zero: larger than the limit of 64 MiB for an input file");
}
