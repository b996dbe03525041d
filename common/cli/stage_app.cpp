#include "cli/stage_app.h"

#include <Eigen/Core>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <CLI/CLI.hpp>

#include "cli/progress.h"
#include "core/errors.h"
#include "core/memory.h"
#include "core/version.h"
#include "linalg/blas_threads.h"

namespace bonnet {

void StageRun::add_input(const std::string& path) {
  manifest.inputs.push_back(file_record(path));
}

StageApp::StageApp(std::string stage, std::string description)
    : stage_(std::move(stage)),
      cli_(std::make_unique<CLI::App>(std::move(description), "bonnet-" + stage_)) {
  CLI::App& app = *cli_;
  app.set_version_flag("--version", std::string("bonnet-") + stage_ + " " + kVersion);
  app.add_option("-o,--output", run_.output, "output file")->required();
  app.add_option("--params", params_files_,
                 "JSON file of parameters; repeatable, later files win, flags win over all")
      ->allow_extra_args(false)
      ->take_all();
  app.add_flag("--print-params", print_params_,
               "print the parameters (defaults, --params, flags) as JSON and exit");
  param("--seed", run_.seed, "random seed (runs are deterministic given the seed)");
  app.add_option("--threads", run_.threads,
                 "worker threads (0 = the stage's default, docs/design.md#threads)");
  app.add_flag("--quiet", run_.quiet, "no progress or log lines on stderr");
}

StageApp::~StageApp() = default;

template <class T>
CLI::Option* StageApp::add_cli_option(const std::string& flag, T& value, const std::string& help) {
  return cli_->add_option(flag, value, help)->capture_default_str();
}
template CLI::Option* StageApp::add_cli_option(const std::string&, bool&, const std::string&);
template CLI::Option* StageApp::add_cli_option(const std::string&, int&, const std::string&);
template CLI::Option* StageApp::add_cli_option(const std::string&, int64_t&, const std::string&);
template CLI::Option* StageApp::add_cli_option(const std::string&, uint64_t&, const std::string&);
template CLI::Option* StageApp::add_cli_option(const std::string&, double&, const std::string&);
template CLI::Option* StageApp::add_cli_option(const std::string&, std::string&,
                                               const std::string&);
template CLI::Option* StageApp::add_cli_option(const std::string&, std::vector<double>&,
                                               const std::string&);
template CLI::Option* StageApp::add_cli_option(const std::string&, std::vector<std::string>&,
                                               const std::string&);

std::string StageApp::key_of(const CLI::Option* opt) {
  std::string key = opt->get_lnames().empty() ? opt->get_name() : opt->get_lnames().front();
  for (auto& c : key)
    if (c == '-') c = '_';
  return key;
}

void StageApp::input(const std::string& name, std::string& path, const std::string& help,
                     bool required) {
  cli_->add_option(name, path, help)->required(required);
}

void StageApp::inputs(const std::string& name, std::vector<std::string>& paths,
                      const std::string& help, bool required) {
  cli_->add_option(name, paths, help)->required(required);
}

void StageApp::flag(const std::string& flag, bool& value, const std::string& help) {
  cli_->add_flag(flag, value, help);
}

void StageApp::optional_output() {
  cli_->get_option("--output")->required(false);
}

namespace {

/// The parameters of one --params file; returns false (after a one-line message) on error.
bool read_params_file(const std::string& prog, const std::string& path, Json& j) {
  std::ifstream in(path);
  if (!in) {
    std::fprintf(stderr, "%s: error: %s: cannot open params file\n", prog.c_str(), path.c_str());
    return false;
  }
  try {
    in >> j;
  } catch (const std::exception&) {
    std::fprintf(stderr, "%s: error: %s: not valid JSON\n", prog.c_str(), path.c_str());
    return false;
  }
  if (!j.is_object()) {
    std::fprintf(stderr, "%s: error: %s: expected a JSON object\n", prog.c_str(), path.c_str());
    return false;
  }
  return true;
}

}  // namespace

int StageApp::resolve_params() {
  const std::string prog = "bonnet-" + stage_;
  for (const auto& path : params_files_) {
    Json j;
    if (!read_params_file(prog, path, j)) return kExitUsage;
    for (auto it = j.begin(); it != j.end(); ++it) {
      std::string key = it.key();
      for (auto& c : key)
        if (c == '-') c = '_';
      const Binding* b = nullptr;
      for (const auto& p : params_)
        if (p.key == key) b = &p;
      if (!b) {
        std::fprintf(stderr, "%s: error: %s: unknown parameter '%s'\n", prog.c_str(), path.c_str(),
                     it.key().c_str());
        return kExitUsage;
      }
      if (b->option->count() > 0) continue;  // the flag wins
      try {
        b->from_json(it.value());
      } catch (const InvalidInputError& e) {
        std::fprintf(stderr, "%s: error: %s: parameter '%s': %s\n", prog.c_str(), path.c_str(),
                     it.key().c_str(), e.what());
        return kExitUsage;
      } catch (const std::exception&) {
        std::fprintf(stderr, "%s: error: %s: parameter '%s' has the wrong type\n", prog.c_str(),
                     path.c_str(), it.key().c_str());
        return kExitUsage;
      }
    }
  }
  return kExitOk;
}

Json StageApp::params_json() const {
  Json j = Json::object();
  for (const auto& p : params_) j[p.key] = p.to_json();
  return j;
}

int StageApp::run(int argc, char** argv, const std::function<void(StageRun&)>& body) {
  const std::string prog = "bonnet-" + stage_;
  // --print-params needs no inputs: nothing is required then.
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--print-params")
      for (CLI::Option* o : cli_->get_options()) o->required(false);
  try {
    cli_->parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = cli_->exit(e);
    return code == 0 ? kExitOk : kExitUsage;
  }
  if (const int rc = resolve_params(); rc != kExitOk) return rc;
  Log::configure(prog, run_.quiet);
  if (run_.threads > 0) Eigen::setNbThreads(run_.threads);
  // OpenBLAS splits its reductions (dot products, the factorizations' updates) between its
  // threads, so the last bits of a result depend on its thread count; one thread keeps a
  // geometry stage's outputs byte-identical whatever the environment. The learning stages run
  // on LibTorch's threads, beside which OpenBLAS's waiting threads only spin
  // (docs/design.md#threads).
  set_blas_threads(1);
  keep_freed_memory();

  const auto start = std::chrono::steady_clock::now();
  Manifest& m = run_.manifest;
  m.stage = stage_;
  m.version = kVersion;
  for (int i = 0; i < argc; ++i) m.command_line.emplace_back(argv[i]);

  auto error = [&](int code, const std::string& what) {
    // One line: library exceptions (LibTorch's) may append a backtrace after a newline.
    const std::string line = what.substr(0, what.find('\n'));
    std::fprintf(stderr, "%s: error: %s\n", prog.c_str(), line.c_str());
    return code;
  };
  try {
    for (const auto& p : params_)
      if (p.finish) p.finish();
    m.params = params_json();
    if (print_params_) {
      std::printf("%s\n", m.params.dump(2).c_str());
      return kExitOk;
    }
    body(run_);
    m.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    m.peak_rss_mib = peak_rss_mib();
    char took[64];
    std::snprintf(took, sizeof(took), " (%.2f s, peak %.0f MiB)", m.wall_time_s, m.peak_rss_mib);
    if (!run_.output.empty()) {  // an optional output (evaluate) may be left out
      run_.outputs.commit(m);
      Log::info("wrote " + run_.outputs.manifest_path() + took);
    }
  } catch (const InvalidInputError& e) {
    return error(kExitInvalidInput, e.what());
  } catch (const SolverError& e) {
    return error(kExitNumerical, e.what());
  } catch (const IOError& e) {
    return error(kExitError, e.what());
  } catch (const std::exception& e) {
    return error(kExitError, std::string("internal error: ") + e.what());
  }
  return kExitOk;
}

}  // namespace bonnet
