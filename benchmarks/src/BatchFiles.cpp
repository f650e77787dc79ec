#include "stplan/benchmarks/BatchFiles.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <tuple>

#include "TextValues.h"
#include "stplan/benchmarks/EvalOptionTable.h"
#include "stplan/spaces/Exception.h"

namespace stplan::benchmarks
{
namespace
{
std::ofstream openForWriting(const std::string &directory, const std::string &file)
{
    std::error_code error;
    std::filesystem::create_directories(directory, error);
    const std::string path = (std::filesystem::path(directory) / file).string();
    std::ofstream stream(path);
    if (error || !stream)
        throw InputError("--out " + directory + ": cannot write " + path);
    return stream;
}

std::ifstream openForReading(const std::string &directory, const std::string &file)
{
    const std::string path = (std::filesystem::path(directory) / file).string();
    std::ifstream stream(path);
    if (!stream)
        throw InputError(path + ": cannot open (is " + directory + " a shard's output folder?)");
    return stream;
}

std::string format(double value)
{
    char buffer[32];
    std::snprintf(buffer, sizeof(buffer), "%.4f", value);
    return buffer;
}

/** A line of trajectories.csv or scenes.csv with the key it sorts by in a merge. */
struct KeyedLine
{
    std::size_t rank;
    std::size_t order;
    std::string text;
};

void writeSorted(std::ostream &out, std::vector<KeyedLine> lines)
{
    std::stable_sort(lines.begin(), lines.end(),
                     [](const KeyedLine &a, const KeyedLine &b)
                     { return std::tie(a.rank, a.order) < std::tie(b.rank, b.order); });
    for (const auto &line : lines)
        out << line.text << '\n';
}

const char *TRAJECTORY_HEADER = "sweep_value,planner,scenario,trial,t,x,y";
const char *SCENE_HEADER = "sweep_value,scenario,trial,id,t,x,y";
/** Trials per setting whose true obstacles scenes.csv records. */
constexpr int SCENE_TRIALS = 3;

/** The first `count` fields of a line of trajectories.csv (4: sweep value, planner, scenario, trial) or of
    scenes.csv (3: sweep value, scenario, trial), joined: the key that finds the trial a line belongs to. */
std::string joinFields(const std::vector<std::string> &fields, std::size_t count)
{
    std::string key = fields[0];
    for (std::size_t i = 1; i < count; ++i)
        key += "," + fields[i];
    return key;
}

void writeOutputs(const std::string &directory, const std::string &parameter, const std::string &information,
                  const std::vector<TrialResult> &results,
                  const std::vector<std::pair<std::size_t, std::size_t>> &positions,
                  const std::vector<SummaryRow> &rows)
{
    auto runs = openForWriting(directory, "runs.csv");
    EvalReport::writeRuns(runs, results, parameter);
    auto summary = openForWriting(directory, "summary.csv");
    EvalReport::writeSummary(summary, rows, parameter);
    auto full = openForWriting(directory, "summary_full.csv");
    EvalReport::writeSummaryFull(full, rows, parameter);
    auto detail = openForWriting(directory, "runs_detail.csv");
    EvalReport::writeRunsDetail(detail, results, positions);
    auto info = openForWriting(directory, "batch.info");
    info << "parameter=" << parameter << '\n' << information;
}

/** batch.info: the swept parameter's name, and the closed-loop settings that label a batch's results. */
struct BatchInformation
{
    std::string parameter;
    std::string settings;
};

BatchInformation readInformation(const std::string &shard)
{
    auto info = openForReading(shard, "batch.info");
    std::string line;
    std::getline(info, line);
    if (line.rfind("parameter=", 0) != 0)
        throw InputError(shard + "/batch.info:1: expected parameter=NAME");
    BatchInformation information{line.substr(10), ""};
    while (std::getline(info, line))
        information.settings += line + '\n';
    return information;
}

/** A trial read back from a shard, with its position in the batch. */
struct PlacedTrial
{
    std::size_t setting;
    std::size_t planner;
    TrialResult result;
};

/** Every shard's trials in canonical order (by setting, planner, trial); throws if a trial is in two shards. */
std::vector<PlacedTrial> readTrials(const std::vector<std::string> &shards)
{
    std::vector<PlacedTrial> all;
    for (const auto &shard : shards)
    {
        auto in = openForReading(shard, "runs_detail.csv");
        std::vector<std::pair<std::size_t, std::size_t>> positions;
        auto trials = EvalReport::readRunsDetail(in, shard + "/runs_detail.csv", &positions);
        for (std::size_t i = 0; i < trials.size(); ++i)
            all.push_back({positions[i].first, positions[i].second, std::move(trials[i])});
    }
    const auto key = [](const PlacedTrial &t) { return std::tie(t.setting, t.planner, t.result.trial); };
    std::sort(all.begin(), all.end(), [&key](const PlacedTrial &a, const PlacedTrial &b) { return key(a) < key(b); });
    for (std::size_t i = 1; i < all.size(); ++i)
        if (key(all[i]) == key(all[i - 1]))
            throw InputError("merge: trial " + std::to_string(all[i].result.trial) + " of " + all[i].result.planner +
                             " appears in two shards");
    return all;
}

/** Where the lines of trajectories.csv and scenes.csv go in a merge: the canonical rank of the trial they belong
    to, found by the key their first fields spell. */
struct LineRanks
{
    std::map<std::string, std::size_t> trajectory;
    std::map<std::string, std::size_t> scene;
};

/** The lines of one shard's trajectories.csv (or scenes.csv), each with the rank of its trial. */
void readKeyedLines(const std::string &shard, bool scenes, const LineRanks &ranks, std::size_t &order,
                    std::vector<KeyedLine> &lines)
{
    const std::string file = scenes ? "scenes.csv" : "trajectories.csv";
    auto in = openForReading(shard, file);
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line))
    {
        if (line.empty())
            continue;
        const auto fields = detail::splitFields(line, ',');
        if (fields.size() != 7)
            throw InputError(shard + "/" + file + ": malformed line");
        const auto &rank = scenes ? ranks.scene : ranks.trajectory;
        const auto it = rank.find(joinFields(fields, scenes ? 3 : 4));
        lines.push_back({it == rank.end() ? 0 : it->second, order++, line});
    }
}

/** Trajectories and scenes of all shards, re-ordered as the single run writes them. */
void writeMergedLines(const std::string &directory, const std::vector<std::string> &shards, const LineRanks &ranks)
{
    std::vector<KeyedLine> trajectoryLines;
    std::vector<KeyedLine> sceneLines;
    std::size_t order = 0;
    for (const auto &shard : shards)
    {
        readKeyedLines(shard, false, ranks, order, trajectoryLines);
        readKeyedLines(shard, true, ranks, order, sceneLines);
    }
    auto trajectories = openForWriting(directory, "trajectories.csv");
    trajectories << TRAJECTORY_HEADER << '\n';
    writeSorted(trajectories, std::move(trajectoryLines));
    auto scenes = openForWriting(directory, "scenes.csv");
    scenes << SCENE_HEADER << '\n';
    writeSorted(scenes, std::move(sceneLines));
}
}  // namespace

std::vector<SummaryRow> BatchFiles::write(const std::string &directory, const std::string &parameter,
                                          const TrialBatch &batch, const std::vector<TrialJob> &jobs,
                                          const std::vector<TrialResult> &results)
{
    std::vector<std::pair<std::size_t, std::size_t>> positions;
    for (const auto &job : jobs)
        positions.emplace_back(job.setting, job.planner);
    const auto rows = EvalReport::summarise(results);
    writeOutputs(directory, parameter, EvalOptionTable::record(batch.settings().front().options), results, positions,
                 rows);

    auto trajectories = openForWriting(directory, "trajectories.csv");
    trajectories << TRAJECTORY_HEADER << '\n';
    for (const auto &r : results)
        for (const auto &w : r.executed)
            trajectories << r.sweepValue << ',' << r.planner << ',' << r.scenario << ',' << r.trial << ','
                         << format(w.z()) << ',' << format(w.x()) << ',' << format(w.y()) << '\n';

    // The true obstacles of the first SCENE_TRIALS trials of every setting, written by the job of the setting's
    // first planner (so by exactly one shard).
    auto scenes = openForWriting(directory, "scenes.csv");
    scenes << SCENE_HEADER << '\n';
    for (std::size_t i = 0; i < jobs.size(); ++i)
    {
        if (jobs[i].trial >= SCENE_TRIALS || jobs[i].planner != 0)
            continue;
        const EvalSetting &setting = batch.settings()[jobs[i].setting];
        const ext::World world = setting.scenario.worldForTrial(results[i].seed);
        const auto &boundary = world.boundary();
        const Eigen::Vector2d margin = Eigen::Vector2d::Constant(1.0);
        const double t0 = results[i].startTime;
        for (const auto &track : world.groundTruth().tracks())
            for (int k = 0; k * 0.2 <= setting.options.maxTime + 1e-9; ++k)
            {
                Eigen::Vector2d p;
                const double t = t0 + 0.2 * k;
                if (!track.positionAt(t, &p))
                    continue;
                if ((p.array() < (boundary.lowerCorner() - margin).array()).any() ||
                    (p.array() > (boundary.upperCorner() + margin).array()).any())
                    continue;
                scenes << setting.value << ',' << setting.scenario.name << ',' << jobs[i].trial << ',' << track.id()
                       << ',' << format(t) << ',' << format(p.x()) << ',' << format(p.y()) << '\n';
            }
    }
    return rows;
}

std::vector<SummaryRow> BatchFiles::merge(const std::vector<std::string> &shards, const std::string &directory)
{
    if (shards.empty())
        throw InputError("merge: needs at least one shard folder");
    const BatchInformation information = readInformation(shards.front());
    std::vector<PlacedTrial> trials = readTrials(shards);
    std::vector<TrialResult> results;
    std::vector<std::pair<std::size_t, std::size_t>> positions;
    LineRanks ranks;
    for (std::size_t i = 0; i < trials.size(); ++i)
    {
        auto &r = trials[i].result;
        const std::string trial = std::to_string(r.trial);
        ranks.trajectory[joinFields({r.sweepValue, r.planner, r.scenario, trial}, 4)] = i;
        ranks.scene.emplace(joinFields({r.sweepValue, r.scenario, trial}, 3), i);
        positions.emplace_back(trials[i].setting, trials[i].planner);
        results.push_back(std::move(r));
    }
    const auto rows = EvalReport::summarise(results);
    writeOutputs(directory, information.parameter, information.settings, results, positions, rows);
    writeMergedLines(directory, shards, ranks);
    return rows;
}
}  // namespace stplan::benchmarks
