// SPDX-License-Identifier: Apache-2.0
// The mission benchmark (issue "The closed loop", item 6): flies the real flyco-sim over every
// scene x method x seed, reads each run's report.json, and writes the paper-style table
// (average, std, max, min of flight time and completeness; success rate) per scene and method,
// the ratios against the better other method and the upper bound, every run as CSV, and a plot.
//
//   bench_missions [--setting quick|full] [--seeds N] [--scenes a,b] [--methods a,b] [--jobs N]
//                  [--max-scan S] [--lidar-mount upright|inverted] [--out DIR] [--manifest FILE] [--resume]
//                  [--flyco-sim BINARY] [--table-only] [--same-flights-as FNV1A[,FNV1A...]] [--sim-arg ARG]...
//
// Methods: ours, upper-bound (the true closed mesh as the prediction), two-stage (the Plan3D
// paradigm: lawnmower, ground-truth pick, one offline coverage plan), explore-z1 / explore-z2 (the
// Star-Searcher paradigm: frontier exploration of a tight or loose box), and the paper's planning
// ablations: no-consistency, synchronous (global and local planning serial), free-viewpoints. quick = 5 seeds, full = 20 (seeds 1..N).
//
// Runs go seed by seed (every scene and method of seed 1, then seed 2, ...) and the table is
// rewritten after each one, so a benchmark stopped part way leaves a table of whole seeds so far.
// --resume keeps a run already in --out when it was flown by the same flyco-sim binary (a hash of
// the file) with the same arguments: on a 2-core machine the quick setting takes several sittings.
// --flyco-sim flies another binary than this build's (a kept copy: one table, one build, while
// the tree moves on). --table-only flies nothing: it rewrites the table, runs.csv and the plot
// from the runs --resume would keep, for a table flown in pieces (one scene or method at a time
// rewrites them with that piece alone).
// --same-flights-as keeps, beside this build's runs, those the named builds flew with the same
// arguments: for a build whose change cannot reach some methods' flights (a fix in one
// baseline's code path), so that only the methods it touches are flown again. Check it first:
// fly one kept run of each carried method again and compare the reports (equal but for the
// timings). runs.csv names each run's build, and the table counts the runs of each.
// --sim-arg passes one more argument to every run's flyco-sim, after the method's own (repeat it
// for each): a trial of a flyco-sim option on the benchmark's scenes, seeds and methods, e.g.
// --sim-arg --min-new-targets --sim-arg 10. The runs' recorded arguments include them, so
// --resume never mixes a trial's runs with the default's.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "child_process.hpp"

namespace {

namespace fs = std::filesystem;

struct SceneEntry {
  std::string name;
  fs::path file, true_mesh;
};

struct Run {
  std::string scene, method;
  int seed = 0;
  fs::path out;
  std::vector<std::string> args;  // flyco-sim's arguments, without the binary
  bool ran = false, reused = false, success = false;
  double flight_s = NAN, completeness = NAN, wall_s = NAN;
  std::string result;
  std::string cpu;    // the processor it was flown on (bench_run.json)
  std::string build;  // the FNV-1a of the flyco-sim that flew it
};

struct Options {
  int seeds = 5;
  std::vector<std::string> scenes, methods{"ours", "upper-bound", "two-stage", "explore-z1", "explore-z2", "no-consistency", "synchronous", "free-viewpoints"};
  int jobs = 1;
  double max_scan = 900;
  std::string lidar_mount;  // empty: each scene's own
  fs::path out = "mission-benchmark";
  fs::path manifest = fs::path(FLYCO_SOURCE_DIR) / "tests/bench/missions/scenes.toml";
  bool resume = false;
  bool table_only = false;  // write the outputs from the kept runs, fly none
  std::string flyco_sim = FLYCO_SIM_BINARY;
  std::vector<std::string> same_flights_as;  // other builds whose kept runs count as this one's
  std::vector<std::string> sim_args;         // appended to every run's flyco-sim arguments
};

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

bool parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--resume") {
      o.resume = true;
      continue;
    }
    if (a == "--table-only") {
      o.resume = o.table_only = true;
      continue;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "bench_missions: %s needs a value\n", a.c_str());
      return false;
    }
    const std::string v = argv[++i];
    if (a == "--setting") {
      if (v != "quick" && v != "full") return std::fprintf(stderr, "bench_missions: --setting quick|full, got '%s'\n", v.c_str()), false;
      o.seeds = v == "quick" ? 5 : 20;
    } else if (a == "--seeds") {
      o.seeds = std::atoi(v.c_str());
    } else if (a == "--scenes") {
      o.scenes = split(v);
    } else if (a == "--methods") {
      o.methods = split(v);
    } else if (a == "--jobs") {
      o.jobs = std::max(1, std::atoi(v.c_str()));
    } else if (a == "--max-scan") {
      o.max_scan = std::atof(v.c_str());
    } else if (a == "--lidar-mount") {
      if (v != "upright" && v != "inverted") return std::fprintf(stderr, "bench_missions: --lidar-mount upright|inverted, got '%s'\n", v.c_str()), false;
      o.lidar_mount = v;
    } else if (a == "--out") {
      o.out = v;
    } else if (a == "--manifest") {
      o.manifest = v;
    } else if (a == "--sim-arg") {
      o.sim_args.push_back(v);
    } else if (a == "--same-flights-as") {
      o.same_flights_as = split(v);
    } else if (a == "--flyco-sim") {
      if (!fs::is_regular_file(v)) return std::fprintf(stderr, "bench_missions: --flyco-sim: no such file '%s'\n", v.c_str()), false;
      o.flyco_sim = v;
    } else {
      std::fprintf(stderr, "bench_missions: unknown option '%s'\n", a.c_str());
      return false;
    }
  }
  for (const std::string& m : o.methods)
    if (m != "ours" && m != "upper-bound" && m != "two-stage" && m != "explore-z1" && m != "explore-z2" && m != "no-consistency" &&
        m != "synchronous" && m != "free-viewpoints")
      return std::fprintf(stderr, "bench_missions: unknown method '%s'\n", m.c_str()), false;
  if (o.seeds < 1) return std::fprintf(stderr, "bench_missions: --seeds must be >= 1\n"), false;
  return true;
}

bool load_manifest(const fs::path& path, std::vector<SceneEntry>& out) {
  toml::parse_result parsed = toml::parse_file(path.string());
  if (!parsed) {
    std::fprintf(stderr, "bench_missions: %s: %s\n", path.c_str(), std::string(parsed.error().description()).c_str());
    return false;
  }
  {
    const toml::table& t = parsed.table();
    const toml::array* scenes = t["scene"].as_array();
    if (scenes == nullptr) return std::fprintf(stderr, "bench_missions: %s: no [[scene]] entries\n", path.c_str()), false;
    for (const auto& node : *scenes) {
      const toml::table* s = node.as_table();
      SceneEntry e;
      e.name = s ? (*s)["name"].value_or(std::string()) : std::string();
      e.file = path.parent_path() / (s ? (*s)["file"].value_or(std::string()) : std::string());
      e.true_mesh = path.parent_path() / (s ? (*s)["true_mesh"].value_or(std::string()) : std::string());
      if (e.name.empty() || !fs::exists(e.file) || !fs::exists(e.true_mesh))
        return std::fprintf(stderr, "bench_missions: %s: scene '%s' needs a name, an existing file and true_mesh\n", path.c_str(),
                            e.name.c_str()),
               false;
      out.push_back(e);
    }
  }
  return true;
}

// flyco-sim's arguments for one run; passed as a vector, so no path is ever parsed by a shell.
std::vector<std::string> sim_arguments(const Run& r, const SceneEntry& scene, const Options& opt) {
  char scan[32];
  std::snprintf(scan, sizeof scan, "%g", opt.max_scan);
  std::vector<std::string> a{"--scene", scene.file.string(), "--seed", std::to_string(r.seed), "--max-scan", scan};
  if (r.method == "upper-bound") a.insert(a.end(), {"--true-mesh", scene.true_mesh.string()});
  if (r.method == "two-stage") a.push_back("--two-stage");
  if (r.method == "explore-z1") a.insert(a.end(), {"--explore", "z1"});
  if (r.method == "explore-z2") a.insert(a.end(), {"--explore", "z2"});
  if (r.method == "no-consistency") a.push_back("--no-consistency");
  if (r.method == "free-viewpoints") a.push_back("--free-viewpoints");
  if (r.method == "synchronous") a.push_back("--synchronous");
  if (!opt.lidar_mount.empty()) a.insert(a.end(), {"--lidar-mount", opt.lidar_mount});
  a.insert(a.end(), opt.sim_args.begin(), opt.sim_args.end());
  a.insert(a.end(), {"--out", r.out.string()});
  return a;
}

// Runs `binary args...` in `cwd` (empty: ours) with stdout and stderr into `log`; returns its exit
// status, or -1 when it could not be started or died of a signal. A process with an argument
// vector, not std::system: no shell ever parses a path.
int spawn_and_wait(const std::string& binary, const std::vector<std::string>& args, const fs::path& log, const fs::path& cwd = {}) {
  flyco::test::Child child(binary, args, log.string(), cwd.string());
  if (!child.spawned()) {
    std::fprintf(stderr, "bench_missions: cannot start %s\n", binary.c_str());
    return -1;
  }
  return child.wait(std::chrono::hours(6));  // longer than any mission's 1500 s of lockstep flight
}

// FNV-1a over the binary's bytes: names the build a run was flown with, so --resume never mixes
// results of two builds in one table. The offset basis below is a digit short of FNV-1a's
// (14695981039346656037), so the figures differ from a standard FNV-1a tool's; kept as it is,
// since every kept run is stamped with it.
std::string file_fingerprint(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::uint64_t h = 1469598103934665603ull;
  std::vector<char> buf(1 << 20);
  while (in.read(buf.data(), std::streamsize(buf.size())) || in.gcount() > 0) {
    for (std::streamsize i = 0; i < in.gcount(); ++i) h = (h ^ std::uint8_t(buf[std::size_t(i)])) * 1099511628211ull;
    if (!in) break;
  }
  char hex[24];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

// The processor's model name and its widest vector instructions: the same build can fly
// differently on another CPU (Embree picks its ray kernels by instruction set), so each run
// records where it was flown and the table lists them.
std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string name = "unknown", isa;
  for (std::string line; std::getline(in, line);) {
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::string value = line.substr(colon + 1);
    value.erase(0, value.find_first_not_of(' '));
    if (line.rfind("model name", 0) == 0 && name == "unknown") name = value;
    if (line.rfind("flags", 0) == 0 && isa.empty()) {
      const std::string flags = " " + value + " ";
      isa = flags.find(" avx512f ") != std::string::npos ? "AVX-512"
            : flags.find(" avx2 ") != std::string::npos ? "AVX2"
            : flags.find(" sse4_2 ") != std::string::npos ? "SSE4.2" : "";
    }
  }
  if (!isa.empty()) name += " / " + isa;
  std::replace(name.begin(), name.end(), ',', ' ');  // it goes into runs.csv
  return name;
}

// What names a run: the binary and its arguments, less --out (the folder the stamp lives in, so
// a results folder can be moved or given as a relative path).
nlohmann::json run_stamp(const Run& r, const std::string& fingerprint) {
  std::vector<std::string> args;
  for (std::size_t i = 0; i < r.args.size(); ++i) {
    if (r.args[i] == "--out") {
      ++i;
      continue;
    }
    args.push_back(r.args[i]);
  }
  return {{"flyco_sim_fnv1a", fingerprint}, {"args", args}};
}

// True when `r.out` holds a finished run with these arguments by one of `builds` (this one,
// then those of --same-flights-as); `cpu` gets the processor it was flown on, `build` the build.
bool already_flown(const Run& r, const std::vector<std::string>& builds, std::string& cpu, std::string& build) {
  std::ifstream in(r.out / "bench_run.json");
  if (!in || !fs::exists(r.out / "report.json")) return false;
  try {
    nlohmann::json kept = nlohmann::json::parse(in);
    const std::string flown_on = kept.value("cpu", "unknown");
    kept.erase("cpu");  // where it was flown does not name the run, only the build and arguments do
    for (const std::string& b : builds) {
      if (kept != run_stamp(r, b)) continue;
      cpu = flown_on;
      build = b;
      return true;
    }
    return false;
  } catch (const nlohmann::json::exception&) {
    return false;
  }
}

void read_report(Run& r) {
  std::ifstream in(r.out / "report.json");
  if (!in) return;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    r.ran = true;
    r.result = j.value("result", "");
    r.success = j.value("success", false);
    r.flight_s = j.value("flight_time_s", NAN);
    r.completeness = j.value("completeness", NAN);
    r.wall_s = j.value("wall_s", NAN);
  } catch (const nlohmann::json::exception& e) {
    r.result = std::string("unreadable report: ") + e.what();
  }
}

struct Summary {
  double mean = NAN, std = NAN, min = NAN, max = NAN;
};
Summary summarise(const std::vector<double>& v) {
  Summary s;
  if (v.empty()) return s;
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / double(v.size());
  double sq = 0;
  for (double x : v) sq += (x - s.mean) * (x - s.mean);
  s.std = v.size() > 1 ? std::sqrt(sq / double(v.size() - 1)) : 0.0;
  s.min = *std::min_element(v.begin(), v.end());
  s.max = *std::max_element(v.begin(), v.end());
  return s;
}

std::string cell(const Summary& s, double scale, int digits) {
  if (std::isnan(s.mean)) return "-";
  char buf[128];
  std::snprintf(buf, sizeof buf, "%.*f ± %.*f [%.*f, %.*f]", digits, s.mean * scale, digits, s.std * scale, digits, s.min * scale, digits,
                s.max * scale);
  return buf;
}

// runs.csv and table.md from the runs flown so far; called after every run, so that a benchmark
// stopped part way still leaves its table. A cell counts only the seeds that were flown.
void write_outputs(const std::vector<Run>& runs, const std::vector<SceneEntry>& scenes, const Options& opt, const std::string& fingerprint) {
  fs::create_directories(opt.out);
  std::size_t flown = 0;
  {
    std::ofstream csv(opt.out / "runs.csv.part");
    csv << "scene,method,seed,result,success,flight_time_s,completeness,wall_s,cpu,build\n";
    for (const Run& r : runs) {
      if (!r.ran) continue;
      ++flown;
      csv << r.scene << "," << r.method << "," << r.seed << "," << r.result << "," << (r.success ? 1 : 0) << "," << r.flight_s << ","
          << r.completeness << "," << r.wall_s << "," << r.cpu << "," << r.build << "\n";
    }
  }
  fs::rename(opt.out / "runs.csv.part", opt.out / "runs.csv");
  std::map<std::string, int> runs_on, runs_by;
  for (const Run& r : runs)
    if (r.ran) ++runs_on[r.cpu], ++runs_by[r.build];
  std::ofstream md(opt.out / "table.md.part");
  md << "# Mission benchmark (" << opt.seeds << " seeds, scan limit " << opt.max_scan << " s, LiDAR "
     << (opt.lidar_mount.empty() ? std::string("as each scene mounts it") : opt.lidar_mount) << ")\n\n"
     << flown << " of " << runs.size() << " runs flown (flyco-sim build " << fingerprint << ", FNV-1a of the binary).";
  for (const auto& [build, n] : runs_by)
    if (build != fingerprint)
      md << " " << n << (n == 1 ? " run was" : " runs were") << " flown by build " << build
         << ", whose flights this build does not change (--same-flights-as).";
  if (!runs_on.empty()) {
    md << " Flown on";
    const char* sep = " ";
    for (const auto& [cpu, n] : runs_on) {
      md << sep << cpu << " (" << n << (n == 1 ? " run" : " runs") << ")";
      sep = "; ";
    }
    md << ".";
  }
  md << "\n\n"
     << "Flight time (s) and information completeness (%): mean ± std [min, max] over the successful runs; success = landed, no "
        "contact within 0.55 m, within 1500 s, out of the seeds flown.\n\n"
     << "| scene | method | flight time (s) | completeness (%) | success | vs ours (time) |\n|---|---|---|---|---|---|\n";
  for (const SceneEntry& s : scenes) {
    std::map<std::string, Summary> time_of;
    for (const std::string& m : opt.methods) {
      std::vector<double> t, c;
      int ok = 0, n = 0;
      for (const Run& r : runs) {
        if (r.scene != s.name || r.method != m || !r.ran) continue;
        ++n;
        if (!r.success) continue;
        ++ok;
        t.push_back(r.flight_s);
        c.push_back(r.completeness);
      }
      time_of[m] = summarise(t);
      md << "| " << s.name << " | " << m << " | " << cell(time_of[m], 1, 1) << " | " << cell(summarise(c), 100, 1) << " | " << ok << "/" << n
         << " | ";
      const auto ours = time_of.find("ours");
      if (m != "ours" && ours != time_of.end() && !std::isnan(ours->second.mean) && !std::isnan(time_of[m].mean)) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.2fx", time_of[m].mean / ours->second.mean);
        md << buf;
      }
      md << " |\n";
    }
  }
  md << "\n'vs ours' is the method's mean flight time over ours (above 1: ours is faster; for the upper bound, ours is within "
        "1/x - 1 of it).\n";
  md.close();
  fs::rename(opt.out / "table.md.part", opt.out / "table.md");
}

// One plot: completeness against flight time, a point per run, per method. None before a run
// has a flight time (gnuplot refuses an empty range).
void plot_runs(const std::vector<Run>& runs, const Options& opt) {
  if (std::none_of(runs.begin(), runs.end(), [](const Run& r) { return r.ran && std::isfinite(r.flight_s); })) return;
  {
    std::ofstream gp(opt.out / "plot.gp");
    gp << "set datafile separator ','\nset terminal pngcairo size 900,600 font 'sans,10'\nset output 'runs.png'\nset grid\n"
          "set xlabel 'flight time (s)'\nset ylabel 'completeness (%)'\nset title 'Mission benchmark: every run'\nset key outside bottom center horizontal\nplot ";
    for (std::size_t i = 0; i < opt.methods.size(); ++i)
      gp << (i ? ", " : "") << "'runs.csv' using ($6):(strcol(2) eq '" << opt.methods[i] << "' ? 100*$7 : 1/0) with points pt " << (5 + 2 * i)
         << " ps 1.2 title '" << opt.methods[i] << "'";
    gp << "\n";
  }
  if (spawn_and_wait("gnuplot", {"plot.gp"}, opt.out / "gnuplot.log", opt.out) != 0)
    std::fprintf(stderr, "bench_missions: gnuplot failed (see %s/gnuplot.log)\n", opt.out.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  if (!parse(argc, argv, opt)) return 2;
  std::vector<SceneEntry> scenes;
  if (!load_manifest(opt.manifest, scenes)) return 2;
  if (!opt.scenes.empty()) {
    std::vector<SceneEntry> chosen;
    for (const std::string& n : opt.scenes) {
      const auto it = std::find_if(scenes.begin(), scenes.end(), [&](const SceneEntry& e) { return e.name == n; });
      if (it == scenes.end()) return std::fprintf(stderr, "bench_missions: no scene '%s' in %s\n", n.c_str(), opt.manifest.c_str()), 2;
      chosen.push_back(*it);
    }
    scenes = chosen;
  }
  const std::string fingerprint = file_fingerprint(opt.flyco_sim);
  const std::string cpu = cpu_model();
  std::vector<std::string> builds{fingerprint};
  builds.insert(builds.end(), opt.same_flights_as.begin(), opt.same_flights_as.end());
  std::vector<Run> runs;
  for (int seed = 1; seed <= opt.seeds; ++seed)
    for (const SceneEntry& s : scenes)
      for (const std::string& m : opt.methods) {
        Run r;
        r.scene = s.name;
        r.method = m;
        r.seed = seed;
        r.out = opt.out / s.name / m / ("seed-" + std::to_string(seed));
        r.args = sim_arguments(r, s, opt);
        if (opt.resume && already_flown(r, builds, r.cpu, r.build)) {
          read_report(r);
          r.reused = r.ran;
        }
        runs.push_back(r);
      }
  const std::size_t reused = std::size_t(std::count_if(runs.begin(), runs.end(), [](const Run& r) { return r.reused; }));
  std::printf("bench_missions: %zu runs (%zu scenes x %zu methods x %d seeds), %zu kept from an earlier sitting, %d at a time; flyco-sim %s\n",
              runs.size(), scenes.size(), opt.methods.size(), opt.seeds, reused, opt.jobs, fingerprint.c_str());

  if (opt.table_only && reused == 0) {
    // A wrong --flyco-sim (another hash) keeps nothing: an empty table must not replace a kept one.
    std::fprintf(stderr, "bench_missions: --table-only: no run in %s was flown by this flyco-sim (%s); nothing rewritten\n",
                 opt.out.c_str(), fingerprint.c_str());
    return 1;
  }
  std::atomic<std::size_t> next{0}, done{reused};
  std::mutex print;
  const auto worker = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < runs.size();) {
      Run& r = runs[i];
      if (r.reused) continue;
      fs::create_directories(r.out);
      fs::remove(r.out / "report.json");
      fs::remove(r.out / "bench_run.json");
      const int status = spawn_and_wait(opt.flyco_sim, r.args, r.out / "flyco-sim.log");
      Run flown = r;  // read outside the lock, published under it: write_outputs reads every run
      read_report(flown);
      flown.cpu = cpu;
      flown.build = fingerprint;
      if (flown.ran) {
        nlohmann::json stamp = run_stamp(flown, fingerprint);
        stamp["cpu"] = cpu;
        std::ofstream(r.out / "bench_run.json") << stamp.dump(1) << "\n";
      }
      std::lock_guard<std::mutex> lock(print);
      r = flown;
      std::printf("  [%zu/%zu] %-14s %-16s seed %2d: %s, %.1f s, completeness %.1f %% (exit %d)\n", done.fetch_add(1) + 1, runs.size(),
                  r.scene.c_str(), r.method.c_str(), r.seed, r.ran ? r.result.c_str() : "no report", r.flight_s, 100 * r.completeness,
                  status);
      std::fflush(stdout);
      write_outputs(runs, scenes, opt, fingerprint);
      plot_runs(runs, opt);  // the plot too, so a table stopped part way has its picture
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < (opt.table_only ? 0 : opt.jobs); ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();

  write_outputs(runs, scenes, opt, fingerprint);
  plot_runs(runs, opt);
  std::ifstream table(opt.out / "table.md");
  std::printf("\n%s", std::string(std::istreambuf_iterator<char>(table), {}).c_str());
  return 0;
}
