// SPDX-License-Identifier: GPL-2.0-or-later
// answer_compare ANSWER_FILE PROGRAM [ARGS...]
// Runs PROGRAM, then compares what it printed with ANSWER_FILE token by token (white space
// separated). Tokens that both parse fully as numbers must agree within 1e-6 relative or 1e-9
// absolute; every other token must match exactly. Exit 0 when they agree, 1 otherwise.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {

std::vector<std::string> tokens(std::istream& in) {
  std::vector<std::string> out;
  std::string t;
  while (in >> t) out.push_back(t);
  return out;
}

bool as_number(const std::string& s, double& v) {
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end != s.c_str() && *end == '\0';
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: answer_compare ANSWER_FILE PROGRAM [ARGS...]\n";
    return 2;
  }
  std::ifstream answer_file(argv[1]);
  if (!answer_file) {
    std::cerr << "answer_compare: cannot open " << argv[1] << "\n";
    return 2;
  }
  std::string cmd;
  for (int i = 2; i < argc; ++i) cmd += std::string(i > 2 ? " '" : "'") + argv[i] + "'";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) {
    std::cerr << "answer_compare: cannot run " << cmd << "\n";
    return 2;
  }
  std::string printed;
  char buf[4096];
  std::size_t got = 0;
  while ((got = std::fread(buf, 1, sizeof buf, pipe)) > 0) printed.append(buf, got);
  const int status = pclose(pipe);
  std::cout << printed;
  if (status != 0) {
    std::cerr << "answer_compare: program exited with status " << status << "\n";
    return 1;
  }
  std::istringstream printed_stream(printed);
  const auto want = tokens(answer_file);
  const auto have = tokens(printed_stream);
  if (want.size() != have.size()) {
    std::cerr << "answer_compare: " << have.size() << " tokens printed, " << want.size()
              << " in the answer file\n";
    return 1;
  }
  int bad = 0;
  for (std::size_t i = 0; i < want.size(); ++i) {
    double a = 0, b = 0;
    bool same = want[i] == have[i];
    if (!same && as_number(want[i], a) && as_number(have[i], b)) {
      same = std::abs(a - b) <= 1e-9 + 1e-6 * std::abs(a);
    }
    if (!same) {
      std::cerr << "answer_compare: token " << i << ": printed '" << have[i] << "', expected '"
                << want[i] << "'\n";
      ++bad;
    }
  }
  return bad == 0 ? 0 : 1;
}
