#!/usr/bin/python3
"""Per-call planning times of `stplan eval` / `stplan sweep` runs.

    /usr/bin/python3 scripts/per_call_times.py RUN_DIR [RUN_DIR ...]

For each planner and scenario in each RUN_DIR's runs_detail.csv, prints the number of planning calls over all
trials and the mean, median, 99th percentile and maximum of the whole call, of its front end and of its back end
(ms; the back end is 0 for planners without one), and the trials that reached the goal. runs.csv only keeps each
trial's mean and 95th percentile; this pools every call of every trial, which is how the planning-time targets (mean and
p99 per call) are stated. Compare two binaries in one session, one after the other, on an otherwise idle
machine: the host's speed can change within minutes.
"""
import csv
import statistics
import sys


def percentile(sorted_values, fraction):
    return sorted_values[min(len(sorted_values) - 1, int(len(sorted_values) * fraction))]


def main(directories):
    if not directories:
        print(__doc__.strip().splitlines()[2].strip(), file=sys.stderr)
        return 2
    for directory in directories:
        path = directory.rstrip('/') + '/runs_detail.csv'
        try:
            rows = list(csv.DictReader(open(path)))
        except OSError as error:
            print(f"per_call_times: {path}: {error.strerror}", file=sys.stderr)
            return 1
        groups = {}
        for row in rows:
            group = groups.setdefault((row['planner'], row['scenario']), {'trials': 0, 'goals': 0})
            group['trials'] += 1
            group['goals'] += row['success'] == '1'
            for column in ('plan_ms', 'front_ms', 'back_ms'):
                group.setdefault(column, []).extend(float(x) for x in row[column].split())
        for (planner, scenario), group in groups.items():
            line = f"{directory}: {planner} on {scenario}: {len(group['plan_ms'])} calls"
            for column, name in (('plan_ms', 'call'), ('front_ms', 'front'), ('back_ms', 'back')):
                values = sorted(group[column])
                if not values:
                    continue
                line += (f" | {name} mean {statistics.mean(values):.3f} median {percentile(values, 0.5):.3f}"
                         f" p99 {percentile(values, 0.99):.3f} max {values[-1]:.3f}")
            print(line + f" | goal {group['goals']}/{group['trials']}")
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
