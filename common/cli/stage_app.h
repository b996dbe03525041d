#pragma once
// The command-line convention shared by every stage binary:
//   --help, --version, -o/--output, --params FILE.json (any parameter; may be given several
//   times, later files win; flags override them all), --print-params, --seed, --threads,
//   --quiet.
// A stage binds its Options struct with options(opt): the struct's for_each_option() (beside
// the struct in common/) is the one place each option's flag, default and help are written,
// and --help, --params, --print-params and the manifest's "params" all come from it.
// Exit codes: 0 ok, 1 file-system or internal error, 2 usage, 3 invalid input,
// 4 numerical failure. Errors are one line on stderr naming the file and the problem.
// The parser (CLI11) stays in stage_app.cpp: its header costs every stage main that includes
// it several seconds of compile time (about ten under the sanitizers).
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "core/enum_names.h"
#include "core/errors.h"
#include "io/manifest.h"
#include "io/staged_outputs.h"

namespace CLI {  // CLI11's own forward declarations; its header is left to stage_app.cpp
class App;
class Option;
}  // namespace CLI

namespace bonnet {

enum ExitCode : int {
  kExitOk = 0,
  kExitError = 1,
  kExitUsage = 2,
  kExitInvalidInput = 3,
  kExitNumerical = 4
};

/// What a stage body gets: resolved common options, the staged outputs and the manifest.
struct StageRun {
  std::string output;     ///< -o/--output
  uint64_t seed = 0;      ///< --seed
  int threads = 0;        ///< --threads (0 = the stage's default)
  bool quiet = false;     ///< --quiet
  StagedOutputs outputs;  ///< call outputs.stage(path) to get the temporary to write
  Manifest manifest;      ///< fill manifest.quality; inputs via add_input()

  /// Records an input file (hashed into the manifest).
  void add_input(const std::string& path);
};

/// A parameter's value from JSON: integers must be integers within T's range (a JSON
/// 1e300 for an int is refused, not converted), numbers numbers, strings strings. Throws
/// InvalidInputError naming what was expected.
template <class T>
T from_json_value(const Json& j) {
  if constexpr (std::is_same_v<T, bool>) {
    if (!j.is_boolean()) throw InvalidInputError("expected true or false");
  } else if constexpr (std::is_integral_v<T>) {
    const bool fits =
        j.is_number_unsigned()
            ? j.get<uint64_t>() <= static_cast<uint64_t>(std::numeric_limits<T>::max())
            : j.is_number_integer() &&
                  j.get<int64_t>() >= static_cast<int64_t>(std::numeric_limits<T>::min()) &&
                  (j.get<int64_t>() < 0 ||
                   static_cast<uint64_t>(j.get<int64_t>()) <=
                       static_cast<uint64_t>(std::numeric_limits<T>::max()));
    if (!fits)
      throw InvalidInputError("expected an integer in [" +
                              std::to_string(std::numeric_limits<T>::min()) + ", " +
                              std::to_string(std::numeric_limits<T>::max()) + "]");
  } else if constexpr (std::is_floating_point_v<T>) {
    if (!j.is_number()) throw InvalidInputError("expected a number");
  } else if constexpr (std::is_same_v<T, std::string>) {
    if (!j.is_string()) throw InvalidInputError("expected a string");
  }
  return j.get<T>();
}

class StageApp {
 public:
  StageApp(std::string stage, std::string description);
  ~StageApp();
  StageApp(const StageApp&) = delete;
  StageApp& operator=(const StageApp&) = delete;

  /// A parameter: a CLI option whose value may also come from the --params JSON file (key =
  /// flag name without leading dashes, '-' -> '_') and is recorded in the manifest. Enums
  /// take their names from their NLOHMANN_JSON_SERIALIZE_ENUM table; an unknown name is an
  /// invalid input (exit 3), like any other bad value. T: bool, int, int64_t, uint64_t,
  /// double, std::string, a vector of doubles or strings, or an enum.
  template <class T>
  void param(const std::string& flag, T& value, const std::string& help) {
    if constexpr (std::is_enum_v<T>) {
      auto name = std::make_shared<std::string>(enum_name(value));
      CLI::Option* opt = add_cli_option(flag, *name, help);
      params_.push_back({key_of(opt), opt,
                         [name](const Json& j) { *name = from_json_value<std::string>(j); },
                         [&value]() { return Json(value); },
                         [name, &value, flag]() { value = parse_enum<T>(*name, flag); }});
    } else {
      CLI::Option* opt = add_cli_option(flag, value, help);
      params_.push_back({key_of(opt), opt,
                         [&value](const Json& j) { value = from_json_value<T>(j); },
                         [&value]() { return Json(value); }, nullptr});
    }
  }

  /// Binds every option of an Options struct (its for_each_option(), found by ADL).
  template <class Options>
  void options(Options& o) {
    for_each_option(o, [this](const char* name, auto& value, const char* help) {
      this->param(std::string("--") + name, value, help);
    });
  }

  /// An input file, positional (a name without dashes) or an option (--name), required
  /// unless told otherwise. Inputs are not parameters (not in --params or the manifest's
  /// params).
  void input(const std::string& name, std::string& path, const std::string& help,
             bool required = true);
  /// Input files: positional or a repeatable option, optional unless told otherwise.
  void inputs(const std::string& name, std::vector<std::string>& paths, const std::string& help,
              bool required = false);
  /// An on/off flag that is not a parameter.
  void flag(const std::string& flag, bool& value, const std::string& help);
  /// -o/--output becomes optional (a stage that may only print, or checks it itself).
  void optional_output();

  /// Parses argv, resolves parameters, runs `body`, then commits outputs and the manifest.
  /// Returns the process exit code.
  int run(int argc, char** argv, const std::function<void(StageRun&)>& body);

 private:
  struct Binding {
    std::string key;
    CLI::Option* option;  ///< its CLI option (to ask whether the flag was given)
    std::function<void(const Json&)> from_json;
    std::function<Json()> to_json;
    std::function<void()> finish;  ///< converts what was given (enum names); may throw
  };
  // The CLI option bound to a parameter's value, its default shown in --help. Defined in
  // stage_app.cpp, for the value types param() lists.
  template <class T>
  CLI::Option* add_cli_option(const std::string& flag, T& value, const std::string& help);
  static std::string key_of(const CLI::Option* opt);
  int resolve_params();
  Json params_json() const;

  std::string stage_;
  std::unique_ptr<CLI::App> cli_;
  std::vector<Binding> params_;
  std::vector<std::string> params_files_;
  bool print_params_ = false;
  StageRun run_;
};

}  // namespace bonnet
