#include "stplan/benchmarks/BatchFiles.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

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

std::string trajectoryKey(const std::string &value, const std::string &planner, const std::string &scenario, int trial)
{
    return value + "," + planner + "," + scenario + "," + std::to_string(trial);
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

/** batch.info's lines after the first: the closed-loop settings that label a batch's results. */
std::string describe(const EvalOptions &options)
{
    std::ostringstream out;
    out << "oracle=" << (options.oracle ? "true" : "false") << '\n'
        << "realtime=" << (options.realtime ? "true" : "false") << '\n'
        << "time_limit=" << options.timeLimit << '\n';
    return out.str();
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
    writeOutputs(directory, parameter, describe(batch.settings().front().options), results, positions, rows);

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
    std::string parameter;
    std::string information;
    {
        auto info = openForReading(shards.front(), "batch.info");
        std::string line;
        std::getline(info, line);
        if (line.rfind("parameter=", 0) != 0)
            throw InputError(shards.front() + "/batch.info:1: expected parameter=NAME");
        parameter = line.substr(10);
        while (std::getline(info, line))
            information += line + '\n';
    }
    // Trials in canonical order: by setting, planner, trial.
    std::vector<std::tuple<std::size_t, std::size_t, int, TrialResult>> all;
    for (const auto &shard : shards)
    {
        auto in = openForReading(shard, "runs_detail.csv");
        std::vector<std::pair<std::size_t, std::size_t>> positions;
        auto trials = EvalReport::readRunsDetail(in, shard + "/runs_detail.csv", &positions);
        for (std::size_t i = 0; i < trials.size(); ++i)
            all.emplace_back(positions[i].first, positions[i].second, trials[i].trial, std::move(trials[i]));
    }
    std::sort(all.begin(), all.end(),
              [](const auto &a, const auto &b)
              {
                  return std::tie(std::get<0>(a), std::get<1>(a), std::get<2>(a)) <
                         std::tie(std::get<0>(b), std::get<1>(b), std::get<2>(b));
              });
    std::vector<TrialResult> results;
    std::vector<std::pair<std::size_t, std::size_t>> positions;
    std::map<std::string, std::size_t> trajectoryRank;
    std::map<std::string, std::size_t> sceneRank;
    for (std::size_t i = 0; i < all.size(); ++i)
    {
        auto &r = std::get<3>(all[i]);
        if (i > 0 && std::tie(std::get<0>(all[i]), std::get<1>(all[i]), std::get<2>(all[i])) ==
                         std::tie(std::get<0>(all[i - 1]), std::get<1>(all[i - 1]), std::get<2>(all[i - 1])))
            throw InputError("merge: trial " + std::to_string(r.trial) + " of " + r.planner + " appears in two shards");
        trajectoryRank[trajectoryKey(r.sweepValue, r.planner, r.scenario, r.trial)] = i;
        sceneRank.emplace(r.sweepValue + "," + r.scenario + "," + std::to_string(r.trial), i);
        positions.emplace_back(std::get<0>(all[i]), std::get<1>(all[i]));
        results.push_back(std::move(r));
    }
    const auto rows = EvalReport::summarise(results);
    writeOutputs(directory, parameter, information, results, positions, rows);

    // Trajectories and scenes, re-ordered as the single run writes them.
    std::vector<KeyedLine> trajectoryLines;
    std::vector<KeyedLine> sceneLines;
    std::size_t order = 0;
    for (const auto &shard : shards)
    {
        for (const bool scenes : {false, true})
        {
            auto in = openForReading(shard, scenes ? "scenes.csv" : "trajectories.csv");
            std::string line;
            std::getline(in, line);
            while (std::getline(in, line))
            {
                if (line.empty())
                    continue;
                std::vector<std::string> fields;
                std::stringstream stream(line);
                std::string field;
                while (std::getline(stream, field, ','))
                    fields.push_back(field);
                if (fields.size() != 7)
                    throw InputError(shard + (scenes ? "/scenes.csv" : "/trajectories.csv") + ": malformed line");
                if (scenes)
                {
                    const auto it = sceneRank.find(fields[0] + "," + fields[1] + "," + fields[2]);
                    sceneLines.push_back({it == sceneRank.end() ? 0 : it->second, order++, line});
                }
                else
                {
                    const auto it =
                        trajectoryRank.find(fields[0] + "," + fields[1] + "," + fields[2] + "," + fields[3]);
                    trajectoryLines.push_back({it == trajectoryRank.end() ? 0 : it->second, order++, line});
                }
            }
        }
    }
    auto trajectories = openForWriting(directory, "trajectories.csv");
    trajectories << TRAJECTORY_HEADER << '\n';
    writeSorted(trajectories, std::move(trajectoryLines));
    auto scenes = openForWriting(directory, "scenes.csv");
    scenes << SCENE_HEADER << '\n';
    writeSorted(scenes, std::move(sceneLines));
    return rows;
}
}  // namespace stplan::benchmarks
