#pragma once
// What every fuzz harness shares: the input written to a file of a given name (the readers
// take paths, and the extension picks the format), and the rule that a rejected input is a
// typed Bonnet error whose message is one line naming the file (what a stage prints before
// exiting 3). Anything else — another exception, a crash, a sanitizer report — is a finding.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <string>

#include "core/errors.h"

namespace bonnet::fuzz {

/// A directory of this process's own for the harness's files (TMPDIR or /tmp).
inline const std::string& scratch_dir() {
  static const std::string dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/bonnet-fuzz-XXXXXX";
    if (!mkdtemp(pattern.data())) {
      std::perror("bonnet fuzz: mkdtemp");
      std::abort();
    }
    return pattern;
  }();
  return dir;
}

/// Writes the input to scratch_dir()/name and returns the path.
inline std::string write_input(const uint8_t* data, size_t size, const std::string& name) {
  const std::string path = scratch_dir() + "/" + name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) {
    std::fprintf(stderr, "bonnet fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
  return path;
}

[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "bonnet fuzz finding: %s\n", what.c_str());
  std::abort();
}

/// Runs `read` on `path`: returns normally when it succeeds or rejects the input with an
/// InvalidInputError (TopologyError included) whose message is one line starting with `path`;
/// aborts (a finding) on any other exception or message.
template <class F>
void expect_clean_rejection(const std::string& path, F&& read) {
  try {
    read();
  } catch (const InvalidInputError& e) {
    const std::string m = e.what();
    if (m.rfind(path, 0) != 0) finding("the message does not name the file: " + m);
    if (m.find('\n') != std::string::npos) finding("the message is not one line: " + m);
  } catch (const std::exception& e) {
    finding(std::string("an untyped exception escaped the reader: ") + e.what());
  }
}

}  // namespace bonnet::fuzz
