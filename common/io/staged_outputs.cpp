#include "io/staged_outputs.h"

#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "core/errors.h"
#include "core/files.h"

namespace bonnet {

namespace fs = std::filesystem;

namespace {

// Temporaries of the running stage, removed if SIGINT / SIGTERM / SIGHUP arrive (SIGKILL
// cannot be caught: the pipeline removes `<output>.tmp.*` before rerunning a stage).
constexpr int kMaxTemps = 64;
char g_temps[kMaxTemps][4096];
volatile sig_atomic_t g_ntemps = 0;

extern "C" void remove_temps_and_reraise(int sig) {
  for (int i = 0; i < g_ntemps; ++i)
    if (g_temps[i][0]) ::unlink(g_temps[i]);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

void track_temp(const std::string& path) {
  static bool installed = false;
  if (!installed) {
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) std::signal(sig, remove_temps_and_reraise);
    installed = true;
  }
  if (g_ntemps >= kMaxTemps || path.size() >= sizeof(g_temps[0])) return;
  std::strcpy(g_temps[g_ntemps], path.c_str());
  g_ntemps = g_ntemps + 1;
}

void untrack_temp(const std::string& path) {
  for (int i = 0; i < g_ntemps; ++i)
    if (path == g_temps[i]) g_temps[i][0] = '\0';
}

std::string temp_name(const std::string& final_path) {
  return final_path + ".tmp." + std::to_string(::getpid());
}
void make_parent(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty()) fs::create_directories(parent, ec);
  if (ec) throw IOError(file_message(parent.string(), "cannot create directory: " + ec.message()));
}
// Writes `text` to the temporary name of `path` and returns that name; nothing is left behind
// when the write fails.
std::string stage_text(const std::string& path, const std::string& text) {
  make_parent(path);
  const std::string tmp = temp_name(path);
  try {
    write_file(tmp, text);
  } catch (const IOError&) {
    std::remove(tmp.c_str());
    throw IOError(file_message(path, "cannot write (disk full or file size limit?)"));
  }
  return tmp;
}
void rename_or_throw(const std::string& from, const std::string& to) {
  if (std::rename(from.c_str(), to.c_str()) != 0)
    throw IOError(file_message(to, "cannot rename temporary into place"));
}
}  // namespace

StagedOutputs::~StagedOutputs() {
  for (const auto& t : temps_) {
    if (!committed_) std::remove(t.c_str());
    untrack_temp(t);
  }
}

std::string StagedOutputs::stage(const std::string& final_path) {
  make_parent(final_path);
  finals_.push_back(final_path);
  temps_.push_back(temp_name(final_path));
  track_temp(temps_.back());
  return temps_.back();
}

std::string StagedOutputs::manifest_path() const {
  return finals_.empty() ? std::string() : finals_.front() + ".manifest.json";
}

void StagedOutputs::commit(Manifest& manifest) {
  for (size_t i = 0; i < temps_.size(); ++i) {
    std::error_code ec;
    if (!fs::is_regular_file(temps_[i], ec) || fs::file_size(temps_[i], ec) == 0)
      throw IOError(file_message(finals_[i], "stage produced no output"));
  }
  manifest.outputs.clear();
  for (size_t i = 0; i < temps_.size(); ++i) {
    manifest.outputs.push_back(file_record(temps_[i]));
    manifest.outputs.back().path = finals_[i];
  }
  // The manifest reaches the disk before any output moves, so a full disk at this point
  // leaves the previous outputs and their manifest as they were.
  const std::string manifest_temp = stage_text(manifest_path(), manifest.to_json().dump(2) + "\n");
  temps_.push_back(manifest_temp);
  finals_.push_back(manifest_path());
  track_temp(manifest_temp);
  // A stale manifest from an earlier run must not vouch for the new outputs mid-rename.
  std::remove(manifest_path().c_str());
  for (size_t i = 0; i < temps_.size(); ++i) rename_or_throw(temps_[i], finals_[i]);
  committed_ = true;
}

void write_text_atomically(const std::string& path, const std::string& text) {
  rename_or_throw(stage_text(path, text), path);
}

}  // namespace bonnet
