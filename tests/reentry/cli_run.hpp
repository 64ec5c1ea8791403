// Running the `reentry` executable from a test: its exit code, stdout and
// stderr (per process temporary files: ctest runs tests in parallel).
#pragma once

#include <unistd.h>

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace taylorc::reentry::testing {

struct CliResult {
  int rc = -1;
  std::string out, err;
};

inline std::string temp_path(const std::string& name) {
  return std::string(::testing::TempDir()) + "/reentry_mc_" + std::to_string(::getpid()) + "_" + name;
}

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// `prefix` goes before the executable (e.g. "timeout -s INT 1").
inline CliResult run_reentry(const std::string& args, const std::string& prefix = "") {
  const std::string out = temp_path("stdout.txt"), err = temp_path("stderr.txt");
  const std::string cmd = std::string("TAYLORC_MODELS_DIR=") + TAYLORC_MODELS_DIR + " " + prefix + " " + REENTRY_EXE +
                          " " + args + " > " + out + " 2> " + err;
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text(out);
  r.err = read_text(err);
  return r;
}

inline int count_lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

// Every line of a campaign CSV without its last field (cpu_us, the only timing).
inline std::string without_time_column(const std::string& csv) {
  std::string out, line;
  for (char c : csv) {
    if (c != '\n') {
      line += c;
      continue;
    }
    out += line.substr(0, line.rfind(',')) + "\n";
    line.clear();
  }
  return out;
}

}  // namespace taylorc::reentry::testing
