#include "mpbench/db/ompl_export.hpp"

#include <map>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "mpbench/db/experiments.hpp"

namespace mpb::db {

namespace {

constexpr const char* kSchema = R"sql(
CREATE TABLE experiments (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512),
  totaltime REAL, timelimit REAL, memorylimit REAL, runcount INTEGER, version VARCHAR(128),
  hostname VARCHAR(1024), cpuinfo TEXT, date DATETIME, seed VARCHAR(24), setup TEXT);
CREATE TABLE plannerConfigs (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512) NOT NULL,
  settings TEXT);
CREATE TABLE enums (name VARCHAR(512), value INTEGER, description TEXT,
  PRIMARY KEY (name, value));
CREATE TABLE runs (id INTEGER PRIMARY KEY AUTOINCREMENT, experimentid INTEGER, plannerid INTEGER,
  time REAL, solved BOOLEAN, frontend_solved BOOLEAN, collision BOOLEAN,
  frontend_time REAL, corridor_time REAL, backend_time REAL, trajectory_duration REAL,
  jerk_integral REAL, tracking_error REAL, rpm3_mean REAL, rotor_cubed_integral REAL,
  max_tracking_error REAL, path_length REAL,
  frontend_expansions INTEGER, backend_iterations INTEGER, polytopes INTEGER,
  map_index INTEGER, problem_index INTEGER, seed INTEGER, failure_stage ENUM,
  FOREIGN KEY (experimentid) REFERENCES experiments(id) ON DELETE CASCADE,
  FOREIGN KEY (plannerid) REFERENCES plannerConfigs(id) ON DELETE CASCADE);
CREATE TABLE progress (runid INTEGER, time REAL, PRIMARY KEY (runid, time),
  FOREIGN KEY (runid) REFERENCES runs(id) ON DELETE CASCADE);
INSERT INTO enums VALUES ('failure_stage', 0, 'none'), ('failure_stage', 1, 'frontend'),
  ('failure_stage', 2, 'corridor'), ('failure_stage', 3, 'backend'),
  ('failure_stage', 4, 'simulation'), ('failure_stage', 5, 'other');
)sql";

int stage_enum(const std::string& s) {
  if (s.empty()) return 0;
  if (s == "frontend") return 1;
  if (s == "corridor") return 2;
  if (s == "backend") return 3;
  if (s == "simulation" || s == "sim" || s == "collision") return 4;
  return 5;
}

std::string pair_settings(const nlohmann::json& spec, const std::string& fe,
                          const std::string& be) {
  nlohmann::json s = {{"frontend", fe}, {"backend", be}};
  if (spec.contains("frontend_params") && spec["frontend_params"].contains(fe))
    s["frontend_params"] = spec["frontend_params"][fe];
  if (spec.contains("backend_params") && spec["backend_params"].contains(be))
    s["backend_params"] = spec["backend_params"][be];
  if (spec.contains("budget")) s["budget"] = spec["budget"];
  return s.dump();
}

}  // namespace

OmplExportCounts export_ompl(Connection& src, int64_t experiment_id, const std::string& out_path) {
  auto experiment = get_experiment(src, experiment_id);
  if (!experiment) throw DbError("no experiment " + std::to_string(experiment_id));
  const nlohmann::json& spec = experiment->spec;
  double timelimit = 0;
  if (spec.contains("budget") && spec["budget"].is_object() &&
      spec["budget"].value("budget_ms", nlohmann::json()).is_number())
    timelimit = spec["budget"]["budget_ms"].get<double>() / 1000.0;

  Connection out(out_path);
  out.exec("PRAGMA journal_mode=DELETE");
  Transaction tx(out);
  out.exec(kSchema);

  OmplExportCounts counts;
  std::map<std::string, int64_t> experiment_of;  // map kind -> OMPL experiment id
  std::map<std::pair<std::string, std::string>, int64_t> planner_of;
  std::map<std::pair<int64_t, int64_t>, int64_t> runs_of;  // (experiment, planner) -> runs
  std::map<int64_t, double> totaltime;

  Statement insert_run(out,
                       "INSERT INTO runs (experimentid, plannerid, time, solved, frontend_solved, "
                       "collision, frontend_time, corridor_time, backend_time, "
                       "trajectory_duration, jerk_integral, tracking_error, rpm3_mean, "
                       "rotor_cubed_integral, max_tracking_error, "
                       "path_length, frontend_expansions, backend_iterations, polytopes, "
                       "map_index, problem_index, seed, failure_stage) "
                       "VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
  Statement trials(src,
                   "SELECT map_kind, frontend, backend, frontend_ms, corridor_ms, backend_ms, "
                   "success, frontend_success, collision, duration_s, jerk_integral, "
                   "tracking_error_m, rpm3_mean, rotor_cubed_integral, max_tracking_error_m, "
                   "frontend_length_m, frontend_expansions, "
                   "backend_iterations, polytopes, map_index, problem_index, seed, "
                   "COALESCE(failure_stage, '') FROM trials WHERE experiment_id = ? ORDER BY id");
  trials.bind(1, experiment_id);
  while (trials.step()) {
    const std::string kind = trials.text(0), fe = trials.text(1), be = trials.text(2);
    auto [eit, new_exp] = experiment_of.try_emplace(kind, 0);
    if (new_exp) {
      Statement st(out,
                   "INSERT INTO experiments (name, totaltime, timelimit, memorylimit, runcount, "
                   "version, hostname, cpuinfo, date, seed, setup) "
                   "VALUES (?, 0, ?, 0, 0, 'mpbench 0.1.0', '', '', ?, ?, ?)");
      st.bind_all(experiment->name + ": " + kind, timelimit, experiment->created,
                  spec.contains("seed") ? spec["seed"].dump() : std::string("0"), spec.dump())
          .run();
      eit->second = out.last_insert_id();
      ++counts.experiments;
    }
    auto [pit, new_planner] = planner_of.try_emplace({fe, be}, 0);
    if (new_planner) {
      Statement st(out, "INSERT INTO plannerConfigs (name, settings) VALUES (?, ?)");
      st.bind_all(fe + "+" + be, pair_settings(spec, fe, be)).run();
      pit->second = out.last_insert_id();
      ++counts.planner_configs;
    }
    const double ms = trials.opt_real(3).value_or(0) + trials.opt_real(4).value_or(0) +
                      trials.opt_real(5).value_or(0);
    insert_run.reset();
    insert_run.bind(1, eit->second).bind(2, pit->second).bind(3, ms / 1000.0);
    insert_run.bind(4, trials.opt_int64(6))
        .bind(5, trials.opt_int64(7))
        .bind(6, trials.opt_int64(8));
    auto seconds = [&](int col) -> std::optional<double> {
      auto v = trials.opt_real(col);
      if (v) *v /= 1000.0;
      return v;
    };
    insert_run.bind(7, seconds(3)).bind(8, seconds(4)).bind(9, seconds(5));
    for (int k = 0; k < 6; ++k) insert_run.bind(10 + k, trials.opt_real(9 + k));
    insert_run.bind(16, trials.opt_real(15));
    for (int k = 0; k < 6; ++k) insert_run.bind(17 + k, trials.opt_int64(16 + k));
    insert_run.bind(23, stage_enum(trials.text(22)));
    insert_run.run();
    ++counts.runs;
    ++runs_of[{eit->second, pit->second}];
    totaltime[eit->second] += ms / 1000.0;
  }
  // OMPL's runcount is runs per planner; pairs of one kind all run the same tasks.
  for (const auto& [key, n] : runs_of) {
    Statement st(out,
                 "UPDATE experiments SET runcount = MAX(runcount, ?), totaltime = ? WHERE id = ?");
    st.bind_all(n, totaltime[key.first], key.first).run();
  }
  tx.commit();
  return counts;
}

}  // namespace mpb::db
