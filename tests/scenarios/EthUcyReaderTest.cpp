#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "common/InputErrors.h"
#include "stplan/scenarios/EthUcyReader.h"
#include "stplan/scenarios/InputLimits.h"
#include "stplan/world/Exception.h"

using stplan::scenarios::EthUcyReader;
using stplan::scenarios::InputLimits;
using stplan::world::InputError;
using stplan::world::MovingObstacles;
using stplan::world::ObstacleTrack;

namespace
{
const std::string RESOURCES = STPLAN_TEST_RESOURCES_DIR;
const std::string DATA = std::string(STPLAN_DATA_DIR) + "/eth_ucy/";

EthUcyReader reader(double period = 0.4)
{
    EthUcyReader::Options options;
    options.period = period;
    return EthUcyReader(options);
}

const ObstacleTrack &trackOf(const MovingObstacles &obstacles, int id)
{
    for (const ObstacleTrack &track : obstacles.tracks())
        if (track.id() == id)
            return track;
    throw std::runtime_error("no track " + std::to_string(id));
}

Eigen::Vector2d at(const ObstacleTrack &track, double t)
{
    Eigen::Vector2d p(NAN, NAN);
    EXPECT_TRUE(track.positionAt(t, &p)) << "track " << track.id() << " absent at " << t;
    return p;
}

/** The sample of the track at time t (which must be one of its sample times). */
Eigen::Vector2d sampleAt(const ObstacleTrack &track, double t)
{
    for (std::size_t i = 0; i < track.sampleCount(); ++i)
        if (std::abs(track.times()[i] - t) < 1e-9)
            return track.positions()[i];
    ADD_FAILURE() << "track " << track.id() << " has no sample at " << t;
    return Eigen::Vector2d(NAN, NAN);
}

std::string errorOf(const std::string &path)
{
    return stplan::test::inputErrorOf([&] { reader().read(path); });
}
}  // namespace

/** Lines and pedestrians per sequence, from data/eth_ucy/README.md. */
TEST(EthUcyReader, EveryShippedSequenceLoadsWithTheReadmeCounts)
{
    const std::map<std::string, std::pair<std::size_t, std::size_t>> expected = {
        {"biwi_eth", {5492, 360}},      {"biwi_hotel", {6543, 389}},    {"crowds_zara01", {5153, 148}},
        {"crowds_zara02", {9722, 204}}, {"crowds_zara03", {5005, 137}}, {"students001", {21813, 415}},
        {"students003", {17953, 434}},
    };
    const EthUcyReader r = reader();
    for (const auto &[name, counts] : expected)
    {
        const auto annotations = r.parse(DATA + name + ".txt");
        EXPECT_EQ(annotations.size(), counts.first) << name;
        EXPECT_DOUBLE_EQ(EthUcyReader::frameStep(annotations), 10.0) << name;
        const MovingObstacles tracks = r.resample(annotations, name);
        EXPECT_EQ(tracks.size(), counts.second) << name;
        for (const ObstacleTrack &track : tracks.tracks())
        {
            ASSERT_FALSE(track.empty());
            EXPECT_DOUBLE_EQ(track.radius(), 0.4);
            EXPECT_FALSE(track.hasTail());
            // Inner samples are on the 10 Hz grid; times increase strictly (no jumps in pedestrian data).
            for (std::size_t i = 1; i < track.sampleCount(); ++i)
            {
                ASSERT_LT(track.times()[i - 1], track.times()[i]) << name << " pedestrian " << track.id();
                if (i + 1 < track.sampleCount())
                {
                    const double k = track.times()[i] * 10.0;
                    ASSERT_NEAR(k, std::round(k), 1e-9) << name << " pedestrian " << track.id();
                }
            }
        }
    }
}

TEST(EthUcyReader, Students003FirstPedestrianInterpolatedAt10Hz)
{
    // students003.txt, pedestrian 1: frames 0, 10, 20, ... 150 (0 to 6 s at 0.4 s per annotation).
    const MovingObstacles tracks = reader().read(DATA + "students003.txt");
    EXPECT_EQ(tracks.size(), 434u);
    const ObstacleTrack &p1 = trackOf(tracks, 1);
    EXPECT_DOUBLE_EQ(p1.beginTime(), 0.0);
    EXPECT_DOUBLE_EQ(p1.endTime(), 6.0);
    EXPECT_EQ(p1.sampleCount(), 61u);
    // Lines "0.0 1.0 9.0499997139 6.03809293275" and "10.0 1.0 9.42546946947 6.11541870786".
    const Eigen::Vector2d a(9.0499997139, 6.03809293275);
    const Eigen::Vector2d b(9.42546946947, 6.11541870786);
    const Eigen::Vector2d c(9.80093922504, 6.19298314276);  // frame 20
    EXPECT_LT((sampleAt(p1, 0.0) - a).norm(), 1e-12);
    EXPECT_LT((sampleAt(p1, 0.1) - (a + 0.25 * (b - a))).norm(), 1e-12);
    EXPECT_LT((sampleAt(p1, 0.2) - (a + 0.5 * (b - a))).norm(), 1e-12);
    EXPECT_LT((sampleAt(p1, 0.3) - (a + 0.75 * (b - a))).norm(), 1e-12);
    EXPECT_LT((sampleAt(p1, 0.4) - b).norm(), 1e-12);
    EXPECT_LT((sampleAt(p1, 0.7) - (b + 0.75 * (c - b))).norm(), 1e-12);
    EXPECT_LT((sampleAt(p1, 6.0) - Eigen::Vector2d(15.1987378916, 7.06433007152)).norm(), 1e-12);
    Eigen::Vector2d p;
    EXPECT_FALSE(p1.positionAt(6.05, &p));
}

TEST(EthUcyReader, BiwiEthPresenceIsExactAtBothPeriods)
{
    // biwi_eth.txt starts at frame 780; pedestrian 1 has frames 780..820, pedestrian 2 frames 800..1020.
    const std::string file = DATA + "biwi_eth.txt";
    {
        const MovingObstacles tracks = reader(0.4).read(file);
        const ObstacleTrack &p1 = trackOf(tracks, 1);
        const ObstacleTrack &p2 = trackOf(tracks, 2);
        EXPECT_DOUBLE_EQ(p1.beginTime(), 0.0);
        EXPECT_DOUBLE_EQ(p1.endTime(), 1.6);
        EXPECT_DOUBLE_EQ(p2.beginTime(), 0.8);
        EXPECT_DOUBLE_EQ(p2.endTime(), 9.6);
        // 780: (8.46, 3.59), 790: (9.57, 3.79), 800: (10.67, 3.99).
        EXPECT_LT((sampleAt(p1, 0.1) - Eigen::Vector2d(8.7375, 3.64)).norm(), 1e-12);
        EXPECT_LT((sampleAt(p1, 0.5) - Eigen::Vector2d(9.845, 3.84)).norm(), 1e-12);
        EXPECT_LT((sampleAt(p2, 0.8) - Eigen::Vector2d(13.64, 5.8)).norm(), 1e-12);
    }
    {
        const double period = 0.4 * 10.0 / 6.0;  // the rescaled reading, data/eth_ucy/README.md
        const MovingObstacles tracks = reader(period).read(file);
        const ObstacleTrack &p1 = trackOf(tracks, 1);
        const ObstacleTrack &p2 = trackOf(tracks, 2);
        EXPECT_DOUBLE_EQ(p1.beginTime(), 0.0);
        EXPECT_DOUBLE_EQ(p1.endTime(), 4.0 * period);
        EXPECT_DOUBLE_EQ(p2.beginTime(), 2.0 * period);  // 1.333 s: off the grid, still exact
        EXPECT_DOUBLE_EQ(p2.endTime(), 24.0 * period);
        EXPECT_LT((sampleAt(p1, 0.1) - Eigen::Vector2d(8.46 + 0.15 * 1.11, 3.59 + 0.15 * 0.2)).norm(), 1e-12);
        EXPECT_LT((sampleAt(p1, 0.7) - Eigen::Vector2d(9.57 + 0.05 * 1.10, 3.79 + 0.05 * 0.2)).norm(), 1e-12);
        EXPECT_DOUBLE_EQ(p2.times()[0], 2.0 * period);
        EXPECT_DOUBLE_EQ(p2.times()[1], 1.4);
        Eigen::Vector2d p;
        EXPECT_FALSE(p2.positionAt(1.3, &p));
        EXPECT_TRUE(p2.positionAt(2.0 * period, &p));
        EXPECT_LT((p - Eigen::Vector2d(13.64, 5.8)).norm(), 1e-12);
    }
}

TEST(EthUcyReader, SmallFileWithCrLfBlankLinesHolesAndDecimalFrames)
{
    // small_sequence.txt: frames 0, 10, 20, 40, 50 (so a step of 10); pedestrian 1 at frames 0, 10, 20, 40 (a
    // hole at 30), pedestrian 2 at 0 and 50, pedestrian 3 only at 40; a blank line; tabs and spaces.
    const std::string file = RESOURCES + "/small_sequence.txt";
    const auto annotations = reader().parse(file);
    ASSERT_EQ(annotations.size(), 7u);
    EXPECT_EQ(annotations[3].line, 5u);  // after the blank line 4
    EXPECT_EQ(annotations[3].id, 1);
    EXPECT_DOUBLE_EQ(annotations[3].frame, 20.0);
    EXPECT_DOUBLE_EQ(EthUcyReader::frameStep(annotations), 10.0);

    const MovingObstacles tracks = reader().read(file);
    ASSERT_EQ(tracks.size(), 3u);
    EXPECT_EQ(tracks.tracks()[0].id(), 1);
    EXPECT_EQ(tracks.tracks()[1].id(), 2);
    EXPECT_EQ(tracks.tracks()[2].id(), 3);

    const ObstacleTrack &p1 = tracks.tracks()[0];
    EXPECT_DOUBLE_EQ(p1.beginTime(), 0.0);
    EXPECT_DOUBLE_EQ(p1.endTime(), 1.6);
    EXPECT_EQ(p1.sampleCount(), 17u);
    EXPECT_LT((sampleAt(p1, 0.1) - Eigen::Vector2d(0.25, 0.0)).norm(), 1e-12);
    EXPECT_LT((sampleAt(p1, 0.6) - Eigen::Vector2d(1.5, 0.5)).norm(), 1e-12);
    EXPECT_LT((sampleAt(p1, 1.2) - Eigen::Vector2d(3.0, 1.0)).norm(), 1e-12);  // across the hole
    EXPECT_LT((sampleAt(p1, 1.5) - Eigen::Vector2d(3.75, 1.0)).norm(), 1e-12);

    const ObstacleTrack &p2 = tracks.tracks()[1];
    EXPECT_DOUBLE_EQ(p2.endTime(), 2.0);
    EXPECT_EQ(p2.sampleCount(), 21u);
    EXPECT_LT((at(p2, 1.0) - Eigen::Vector2d(5.0, 6.0)).norm(), 1e-12);

    const ObstacleTrack &p3 = tracks.tracks()[2];
    EXPECT_EQ(p3.sampleCount(), 1u);
    EXPECT_DOUBLE_EQ(p3.beginTime(), 1.6);
    EXPECT_DOUBLE_EQ(p3.endTime(), 1.6);
    Eigen::Vector2d p;
    EXPECT_TRUE(p3.positionAt(1.6, &p));
    EXPECT_EQ(p, Eigen::Vector2d(-1.0, 2.0));
    EXPECT_FALSE(p3.positionAt(1.5, &p));
    EXPECT_FALSE(p3.positionAt(1.7, &p));
}

TEST(EthUcyReader, LastAnnotationOffTheGridIsASample)
{
    // At 0.25 s per annotation pedestrian 2 ends at 1.25 s: samples 0, 0.1, ..., 1.2 and 1.25.
    EthUcyReader::Options options;
    options.period = 0.25;
    options.radius = 0.3;
    const MovingObstacles tracks = EthUcyReader(options).read(RESOURCES + "/small_sequence.txt");
    const ObstacleTrack &p2 = tracks.tracks()[1];
    EXPECT_DOUBLE_EQ(p2.radius(), 0.3);
    ASSERT_EQ(p2.sampleCount(), 14u);
    EXPECT_DOUBLE_EQ(p2.times()[12], 1.2);
    EXPECT_DOUBLE_EQ(p2.times()[13], 1.25);
    EXPECT_LT((p2.positions()[12] - Eigen::Vector2d(5.0, 5.0 + 2.0 * 1.2 / 1.25)).norm(), 1e-12);
    EXPECT_EQ(p2.positions()[13], Eigen::Vector2d(5.0, 7.0));
}

TEST(EthUcyReader, FrameStepIsTheMostCommonDifference)
{
    auto make = [](std::vector<double> frames)
    {
        std::vector<EthUcyReader::Annotation> list;
        for (double f : frames)
        {
            EthUcyReader::Annotation a;
            a.frame = f;
            list.push_back(a);
        }
        return list;
    };
    EXPECT_DOUBLE_EQ(EthUcyReader::frameStep(make({0, 10, 20, 30, 100, 110})), 10.0);
    EXPECT_DOUBLE_EQ(EthUcyReader::frameStep(make({30, 0, 10, 10, 20})), 10.0);  // order and repeats do not matter
    EXPECT_DOUBLE_EQ(EthUcyReader::frameStep(make({0, 5, 15})), 5.0);            // a tie: the smaller
    EXPECT_DOUBLE_EQ(EthUcyReader::frameStep(make({0.0, 0.1, 0.2, 0.3})), 0.1);  // rounding in the differences
    EXPECT_DOUBLE_EQ(EthUcyReader::frameStep(make({7})), 1.0);
}

TEST(EthUcyReader, BadInputNamesFileAndLine)
{
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"bad_fields.txt:3: ", "expected 4 fields"},
        {"bad_extra_field.txt:2: ", "found 5"},
        {"bad_number.txt:2: ", "x 'abc' is not a number"},
        {"bad_nan.txt:4: ", "y 'nan' is not a finite number"},
        {"bad_overflow.txt:2: ", "not a finite number"},
        {"bad_id.txt:2: ", "pedestrian id '1.5' is not a whole number"},
        {"bad_duplicate.txt:4: ", "pedestrian 1 already has a line for frame 10 (line 2)"},
        {"bad_empty.txt: ", "no observations"},
    };
    for (const auto &[where, reason] : cases)
    {
        const std::string file = where.substr(0, where.find(':'));
        const std::string message = errorOf(RESOURCES + "/" + file);
        EXPECT_NE(message.find(RESOURCES + "/" + where), std::string::npos) << message;
        EXPECT_NE(message.find(reason), std::string::npos) << message;
    }
    EXPECT_EQ(errorOf(RESOURCES + "/no_such_file.txt"), RESOURCES + "/no_such_file.txt: cannot open");
    EXPECT_NE(errorOf(RESOURCES).find("cannot open"), std::string::npos);
}

TEST(EthUcyReader, BadOptions)
{
    EthUcyReader::Options badPeriod;
    badPeriod.period = 0.0;
    EXPECT_EQ(stplan::test::settingOf([&] { EthUcyReader{badPeriod}; }), "period");
    EthUcyReader::Options badRadius;
    badRadius.radius = -0.4;
    EXPECT_EQ(stplan::test::settingOf([&] { EthUcyReader{badRadius}; }), "safe_distance");
    EthUcyReader::Options badRate;
    badRate.sampleRate = std::nan("");
    EXPECT_THROW(EthUcyReader{badRate}, stplan::world::Exception);
    EthUcyReader::Options tinyPeriod;
    tinyPeriod.period = 1e-300;
    EXPECT_EQ(stplan::test::settingOf([&] { EthUcyReader{tinyPeriod}; }), "period");
    EthUcyReader::Options hugeRadius;
    hugeRadius.radius = 1e300;
    EXPECT_EQ(stplan::test::settingOf([&] { EthUcyReader{hugeRadius}; }), "safe_distance");
    EthUcyReader::Options hugeRate;
    hugeRate.sampleRate = 1e300;
    EXPECT_THROW(EthUcyReader{hugeRate}, stplan::world::Exception);
    EXPECT_THROW(reader().resample({}), InputError);
}

/** Values that would hang the resampling (a frame of 3e18 overflows the cast of ceil(t0 * rate)) or overflow the
    interpolation are out of range, with their file and line. */
TEST(EthUcyReader, ValuesOutOfRangeNameFileAndLine)
{
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"crash-11-frame-overflow-hang.txt:3: ", "frame '3e18' is out of range (|frame| <= 1e+09)"},
        {"crash-11-interpolation-overflow.txt:1: ", "y '1e308' is out of range (|y| <= 1e+06 m)"},
        {"crash-11-coordinate-overflow.txt:1: ", "y '1e308' is out of range (|y| <= 1e+06 m)"},
        {"crash-11-speed-overflow.txt:2: ",
         "pedestrian 1 moves 7.07107 m in 4e-302 s since line 1, faster than "
         "the limit of 10000 m/s"},
    };
    for (const auto &[where, reason] : cases)
    {
        const std::string file = where.substr(0, where.find(':'));
        const std::string message = errorOf(RESOURCES + "/" + file);
        EXPECT_EQ(message.rfind(RESOURCES + "/" + where, 0), 0u) << message;
        EXPECT_NE(message.find(reason), std::string::npos) << message;
    }
}

/** A line's time is limited too, not only its frame (a tiny frame step stretches the times). */
TEST(EthUcyReader, TimesBeyondTheLimitNameTheLine)
{
    std::vector<EthUcyReader::Annotation> annotations(3);
    annotations[1].frame = 1e-6;
    annotations[1].line = 2;
    annotations[2].frame = 100.0;
    annotations[2].id = 2;
    annotations[2].line = 3;
    const std::string message = stplan::test::inputErrorOf([&] { reader().resample(annotations, "tiny_step"); });
    EXPECT_EQ(message.rfind("tiny_step:3: frame 100 gives the time 4e+07 s, beyond the limit of 1e+07 s", 0), 0u)
        << message;
}

/** One input expands to at most 1 million samples, 10,000 tracks and 64 MiB (unbounded, a 30-byte file would need
    16 million samples, 0.93 GB), and reading /dev/zero ends. */
TEST(EthUcyReader, ExpansionIsLimited)
{
    EXPECT_EQ(errorOf(RESOURCES + "/crash-11-sample-expansion.txt"),
              RESOURCES +
                  "/crash-11-sample-expansion.txt: too long to resample at 10 Hz (pedestrian 1 spans 1.6e+06 "
                  "s): more than the limit of 1000000 samples for one input");
    EXPECT_EQ(errorOf("/dev/zero"), "/dev/zero: larger than the limit of 64 MiB for an input file");

    const std::string path = ::testing::TempDir() + "eth_ucy_tracks.txt";
    const auto writePedestrians = [&](std::size_t count)
    {
        std::ofstream out(path);
        for (std::size_t i = 0; i < count; ++i)
            out << "0 " << i << " 1 2\n";
    };
    writePedestrians(InputLimits::MAX_TRACKS);
    EXPECT_EQ(reader().read(path).size(), InputLimits::MAX_TRACKS);
    writePedestrians(InputLimits::MAX_TRACKS + 1);
    EXPECT_EQ(errorOf(path), path + ": 10001 pedestrians, more than the limit of 10000 tracks for one input");
    std::remove(path.c_str());
}

/** The limits leave room of at least 10x around every shipped sequence. */
TEST(EthUcyReader, ShippedSequencesAreFarInsideTheLimits)
{
    for (const char *name :
         {"students001", "students003", "crowds_zara01", "crowds_zara02", "crowds_zara03", "biwi_eth", "biwi_hotel"})
    {
        const MovingObstacles obstacles =
            reader(std::string(name) == "biwi_eth" ? 0.4 * 10.0 / 6.0 : 0.4).read(DATA + name + ".txt");
        std::size_t samples = 0;
        for (const ObstacleTrack &track : obstacles.tracks())
            samples += track.sampleCount();
        EXPECT_LE(10 * samples, InputLimits::MAX_SAMPLES) << name;
        EXPECT_LE(10 * obstacles.size(), InputLimits::MAX_TRACKS) << name;
    }
}
