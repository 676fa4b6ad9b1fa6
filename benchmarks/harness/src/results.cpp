/// @file results.cpp
#include "motomu/harness/results.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string_view>

#include "motomu/core/error.hpp"
#include "motomu/core/output_file.hpp"

namespace motomu::harness {

using nlohmann::json;

namespace {
json optNum(const std::optional<double>& v) {
  return v && std::isfinite(*v) ? json(*v) : json(nullptr);
}
std::optional<double> numOpt(const json& j) {
  if (j.is_null()) return std::nullopt;
  return j.get<double>();
}
/// A visited field as JSON (an unset or non-finite optional as null) and back.
json fieldJson(const std::optional<double>& v) { return optNum(v); }
template <class T>
json fieldJson(const T& v) {
  return json(v);
}
void readField(const json& j, std::optional<double>& field) { field = numOpt(j); }
template <class T>
void readField(const json& j, T& field) {
  field = j.get<T>();
}

json histogramJson(const LogHistogram& h) {
  json bins = json::array();
  for (const auto& [b, n] : h.bins()) bins.push_back({b, n});
  return {{"bins", bins}, {"min", h.min()}, {"max", h.max()}, {"sum", h.sum()}};
}

LogHistogram histogramFromJson(const json& j) {
  std::map<int, std::int64_t> bins;
  for (const auto& b : j.at("bins")) bins[b[0].get<int>()] = b[1].get<std::int64_t>();
  return LogHistogram::fromParts(bins, j.at("min").get<double>(), j.at("max").get<double>(),
                                 j.at("sum").get<double>());
}
}  // namespace

int ScenarioInfo::scoredSteps() const {
  const std::vector<bool> scored = scoredWindowFlags();
  return static_cast<int>(std::count(scored.begin() + 1, scored.end(), true));
}

int RunInfo::caseCount() const {
  return static_cast<int>(scenarios.size() * excitations.size()) * seeds *
         static_cast<int>(estimator_names.size());
}

json RunInfo::toJson() const {
  json j;
  j["suite_name"] = suite_name;
  j["suite_file"] = suite_file;
  j["estimator_names"] = estimator_names;
  j["estimator_types"] = estimator_types;
  j["estimator_real_time"] = estimator_real_time;
  j["estimator_costs"] = estimator_costs;
  json sc = json::array();
  for (const auto& s : scenarios) {
    sc.push_back({{"file", s.file},
                  {"name", s.name},
                  {"base_seed", s.base_seed},
                  {"duration_s", s.duration_s},
                  {"step_times", s.step_times},
                  {"step_lambda", s.step_lambda},
                  {"initial_lambda", s.initial_lambda}});
  }
  j["scenarios"] = sc;
  j["excitations"] = excitations;
  j["sweep_size"] = sweep_size;
  j["reference_index"] = reference_index;
  j["seeds"] = seeds;
  j["band"] = band;
  j["rmse_skip_s"] = rmse_skip_s;
  j["required_fraction"] = required_fraction;
  j["trace_rate_hz"] = trace_rate_hz;
  j["estimator_bike"] = estimator_bike;
  j["random_start_phase"] = random_start_phase;
  j["input_hashes"] = input_hashes;
  json tc = json::array();
  for (const auto& c : tyre_curves) {
    tc.push_back({{"tyre", c.tyre},
                  {"fz", c.fz},
                  {"lambda_mux", c.lambda_mux},
                  {"kappa", c.kappa},
                  {"mu", c.mu}});
  }
  j["tyre_curves"] = tc;
  return j;
}

RunInfo RunInfo::fromJson(const json& j) {
  RunInfo r;
  r.suite_name = j.at("suite_name").get<std::string>();
  r.suite_file = j.at("suite_file").get<std::string>();
  r.estimator_names = j.at("estimator_names").get<std::vector<std::string>>();
  r.estimator_types = j.at("estimator_types").get<std::vector<std::string>>();
  if (j.contains("estimator_real_time")) {
    r.estimator_real_time = j.at("estimator_real_time").get<std::vector<bool>>();
  }
  if (j.contains("estimator_costs")) {
    r.estimator_costs = j.at("estimator_costs").get<std::vector<double>>();
  }
  for (const auto& s : j.at("scenarios")) {
    ScenarioInfo si;
    si.file = s.at("file").get<std::string>();
    si.name = s.at("name").get<std::string>();
    si.base_seed = s.at("base_seed").get<long long>();
    si.duration_s = s.at("duration_s").get<double>();
    si.step_times = s.at("step_times").get<std::vector<double>>();
    si.step_lambda = s.at("step_lambda").get<std::vector<double>>();
    si.initial_lambda = s.at("initial_lambda").get<double>();
    r.scenarios.push_back(si);
  }
  r.excitations = j.at("excitations").get<std::vector<double>>();
  r.sweep_size = j.at("sweep_size").get<int>();
  r.reference_index = j.at("reference_index").get<int>();
  r.seeds = j.at("seeds").get<int>();
  r.band = j.at("band").get<double>();
  r.rmse_skip_s = j.at("rmse_skip_s").get<double>();
  r.required_fraction = j.at("required_fraction").get<double>();
  r.trace_rate_hz = j.at("trace_rate_hz").get<double>();
  // Shards written before the key existed modelled the estimator config's bike.
  r.estimator_bike = j.value("estimator_bike", std::string("estimator"));
  r.random_start_phase = j.value("random_start_phase", false);
  if (j.contains("input_hashes")) {
    r.input_hashes = j.at("input_hashes").get<std::map<std::string, std::string>>();
  }
  for (const auto& c : j.at("tyre_curves")) {
    TyreCurve t;
    t.tyre = c.at("tyre").get<std::string>();
    t.fz = c.at("fz").get<double>();
    t.lambda_mux = c.at("lambda_mux").get<double>();
    t.kappa = c.at("kappa").get<std::vector<double>>();
    t.mu = c.at("mu").get<std::vector<double>>();
    r.tyre_curves.push_back(t);
  }
  return r;
}

std::vector<CaseSpec> enumerateCases(const RunInfo& info) {
  std::vector<CaseSpec> out;
  const int m = static_cast<int>(info.estimator_names.size());
  int id = 0;
  for (int s = 0; s < static_cast<int>(info.scenarios.size()); ++s) {
    for (int e = 0; e < static_cast<int>(info.excitations.size()); ++e) {
      for (int k = 0; k < info.seeds; ++k) {
        for (int est = 0; est < m; ++est) {
          CaseSpec c;
          c.id = id++;
          c.scenario = s;
          c.excitation_index = e;
          c.seed_index = k;
          c.estimator = est;
          c.excitation = info.excitations[e];
          c.seed = info.scenarios[s].base_seed + k;
          c.trace = s == 0 && k == 0 && e == info.reference_index;
          c.group = c.id / m;
          out.push_back(c);
        }
      }
    }
  }
  return out;
}

bool inShard(const CaseSpec& c, int k, int n) { return c.group % n == k - 1; }

json toJson(const CaseResult& r) {
  json j;
  j["id"] = r.id;
  j["estimator"] = r.estimator;
  j["ok"] = r.ok;
  j["message"] = r.message;
  json w = json::array();
  for (const auto& x : r.metrics.windows) {
    json window = json::object();
    visitFields(
        x, [&window](const char* name, const auto& field) { window[name] = fieldJson(field); });
    w.push_back(std::move(window));
  }
  j["windows"] = w;
  visitFields(r.metrics, [&j](const char* name, const auto& field) { j[name] = fieldJson(field); });
  j["simulated_s"] = r.simulated_s;
  j["compute_s"] = r.compute_s;
  j["replay_s"] = r.replay_s;
  j["simulation_s"] = r.simulation_s;
  j["update_us"] = histogramJson(r.update_us);
  j["solve_us"] = histogramJson(r.solve_us);
  json it = json::array();
  for (const auto& [v, n] : r.iterations.bins()) it.push_back({v, n});
  j["iterations"] = it;
  j["statuses"] = r.statuses;
  j["achieved_excitation"] = r.achieved_excitation;
  if (r.stiffness.count > 0 || std::isfinite(r.stiffness.plant_lkx[0])) {
    const StiffnessResult& k = r.stiffness;
    const auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
    j["stiffness"] = {{"count", k.count},
                      {"k", {num(k.k[0]), num(k.k[1])}},
                      {"sigma", {num(k.sigma[0]), num(k.sigma[1])}},
                      {"learned", k.learned},
                      {"plant_lkx", {num(k.plant_lkx[0]), num(k.plant_lkx[1])}}};
  }
  if (!r.trace.empty()) {
    json t = json::array();
    for (const auto& x : r.trace) {
      json row = {x.t,   x.mu_true, x.mu_hat, x.mu_sigma,   x.mu1,
                  x.mu2, x.T1,      x.T2,     x.lambda_mux, x.excitation};
      if (std::isfinite(x.k1) || std::isfinite(x.lkx1)) {
        for (double v : {x.k1, x.k2, x.k1_sigma, x.k2_sigma, x.lkx1, x.lkx2}) {
          row.push_back(std::isfinite(v) ? json(v) : json(nullptr));
        }
      }
      t.push_back(row);
    }
    j["trace"] = t;
  }
  return j;
}

CaseResult caseResultFromJson(const json& j) {
  CaseResult r;
  r.id = j.at("id").get<int>();
  r.estimator = j.at("estimator").get<std::string>();
  r.ok = j.at("ok").get<bool>();
  r.message = j.at("message").get<std::string>();
  for (const auto& x : j.at("windows")) {
    WindowMetrics w;
    visitFields(w, [&x](const char* name, auto& field) {
      // Shards written before the unknown-tyre bound have none.
      if (std::string_view(name) == "info_delay_unknown_tyre_s" && !x.contains(name)) return;
      readField(x.at(name), field);
    });
    r.metrics.windows.push_back(w);
  }
  visitFields(r.metrics, [&j](const char* name, auto& field) { readField(j.at(name), field); });
  if (j.contains("stiffness")) {
    const json& k = j.at("stiffness");
    const auto num = [](const json& v) { return v.is_null() ? NAN : v.get<double>(); };
    r.stiffness.count = k.at("count").get<int>();
    r.stiffness.learned = k.at("learned").get<bool>();
    for (int i = 0; i < 2; ++i) {
      r.stiffness.k[i] = num(k.at("k")[i]);
      r.stiffness.sigma[i] = num(k.at("sigma")[i]);
      r.stiffness.plant_lkx[i] = num(k.at("plant_lkx")[i]);
    }
  }
  r.simulated_s = j.at("simulated_s").get<double>();
  r.compute_s = j.at("compute_s").get<double>();
  r.replay_s = j.at("replay_s").get<double>();
  r.simulation_s = j.at("simulation_s").get<double>();
  r.update_us = histogramFromJson(j.at("update_us"));
  r.solve_us = histogramFromJson(j.at("solve_us"));
  for (const auto& b : j.at("iterations"))
    r.iterations.bins()[b[0].get<int>()] = b[1].get<std::int64_t>();
  r.statuses = j.at("statuses").get<std::map<std::string, long>>();
  r.achieved_excitation = j.at("achieved_excitation").get<std::vector<double>>();
  if (j.contains("trace")) {
    for (const auto& x : j.at("trace")) {
      TraceRow t;
      t.t = x[0].get<double>();
      t.mu_true = x[1].get<double>();
      t.mu_hat = x[2].is_null() ? NAN : x[2].get<double>();
      t.mu_sigma = x[3].is_null() ? NAN : x[3].get<double>();
      t.mu1 = x[4].get<double>();
      t.mu2 = x[5].get<double>();
      t.T1 = x[6].get<double>();
      t.T2 = x[7].get<double>();
      t.lambda_mux = x[8].get<double>();
      t.excitation = x[9].get<double>();
      if (x.size() >= 16) {
        double* dst[6] = {&t.k1, &t.k2, &t.k1_sigma, &t.k2_sigma, &t.lkx1, &t.lkx2};
        for (int i = 0; i < 6; ++i) *dst[i] = x[10 + i].is_null() ? NAN : x[10 + i].get<double>();
      }
      r.trace.push_back(t);
    }
  }
  return r;
}

std::string shardFileName(int k, int n) {
  return "shard-" + std::to_string(k) + "-of-" + std::to_string(n) + ".jsonl";
}

void writeShardFile(const std::string& path, const RunInfo& info, int k, int n,
                    const std::vector<int>& case_ids, const std::vector<CaseResult>& results,
                    double wall_time_s) {
  OutputFile out(path);  // a temporary beside the path, renamed when complete
  json head = {{"format", "motomu-shard-1"},
               {"run", info.toJson()},
               {"shard", {k, n}},
               {"cases", case_ids},
               {"wall_time_s", wall_time_s}};
  out.write(head.dump() + "\n");
  for (const auto& r : results) out.write(toJson(r).dump() + "\n");
  out.commit();
}

ShardFile readShardFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "", "cannot open shard file");
  ShardFile f;
  std::string line;
  int lineno = 0;
  try {
    if (!std::getline(in, line)) throw InputError(path, 1, "", "empty shard file");
    ++lineno;
    const json head = json::parse(line);
    if (head.value("format", "") != "motomu-shard-1") {
      throw InputError(path, 1, "format", "not a motomu shard file");
    }
    f.info = RunInfo::fromJson(head.at("run"));
    f.k = head.at("shard")[0].get<int>();
    f.n = head.at("shard")[1].get<int>();
    f.case_ids = head.at("cases").get<std::vector<int>>();
    f.wall_time_s = head.value("wall_time_s", 0.0);
    while (std::getline(in, line)) {
      ++lineno;
      if (line.empty()) continue;
      f.results.push_back(caseResultFromJson(json::parse(line)));
    }
  } catch (const json::exception& e) {
    throw InputError(path, lineno, "", std::string("malformed shard file: ") + e.what());
  }
  return f;
}

}  // namespace motomu::harness
