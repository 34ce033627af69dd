// slat-keyframe: the keyframe gate of slat-perception from outside the
// process.
//   slat-keyframe score --json FILE   one comparison (FILE, or - for stdin) -> every value as JSON
//   slat-keyframe score FILE          the same as text
// Exit status 2 for bad input or usage.
#include <CLI/CLI.hpp>

#include <fstream>
#include <iostream>

#include "score_input.hpp"
#include "slat/core/config.hpp"
#include "slat/perception/keyframe/params.hpp"

using namespace slat;
using nlohmann::json;

namespace {

constexpr int kBadInput = 2;

json read_json(const std::string& file) {
  if (file == "-") return json::parse(std::cin);
  std::ifstream in(file);
  if (!in) throw tools::keyframe::InputError("cannot read " + file);
  return json::parse(in);
}

void print_text(const perception::keyframe::GateScore& s) {
  std::cout << "e_t " << s.utility << " = (1 - " << s.lambda << ") * H_MO " << s.h_mo << " + " << s.lambda
            << " * H_SO " << s.h_so << "\n"
            << "threshold " << s.threshold << ": " << (s.keyframe ? "keyframe" : "not a keyframe") << "\n"
            << "moving objects: " << s.moving.matches.size() << " matched, |X'| = " << s.moving.outcomes
            << ", background p = " << s.moving.background << "\n";
  for (const auto& m : s.moving.matches) {
    std::cout << "  current " << m.current << " ~ keyframe " << m.keyframe << ": similarity " << m.similarity << "\n";
  }
  for (std::size_t i = 0; i < s.moving.candidate_probability.size(); ++i) {
    std::cout << "  candidate " << i << ": p = " << s.moving.candidate_probability[i]
              << (s.moving.merged[i] ? " (merged into the background)" : "") << "\n";
  }
  std::cout << "stationary objects: similarity " << s.stationary.similarity << ", ICP error ";
  if (s.stationary.icp_error_mm) {
    std::cout << *s.stationary.icp_error_mm << " mm\n";
  } else {
    std::cout << "none (no line points on a side)\n";
  }
}

int score(const std::string& file, bool as_json, const std::string& config_dir) {
  try {
    const auto defaults = perception::keyframe::load_gate_params(config_dir).entropy;
    const auto input = tools::keyframe::parse_score_input(read_json(file), defaults);
    const perception::keyframe::GateFrame current{input.current.moving, input.current.lines, input.current.odometry,
                                                  input.self_velocity, {}};
    const auto s = perception::keyframe::entropy_score(input.keyframe, current, input.params);
    if (as_json) {
      std::cout << tools::keyframe::score_json(s).dump(2) << "\n";
    } else {
      print_text(s);
    }
    return 0;
  } catch (const json::exception& e) {
    std::cerr << "slat-keyframe: " << file << ": not valid JSON: " << e.what() << "\n";
  } catch (const tools::keyframe::InputError& e) {
    std::cerr << "slat-keyframe: " << file << ": " << e.what() << "\n";
  } catch (const core::ConfigError& e) {
    std::cerr << "slat-keyframe: " << e.what() << "\n";
  }
  return kBadInput;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The keyframe gate of slat-perception, from outside the process"};
  app.require_subcommand(1);
  std::string config_dir = core::kDefaultConfigDir, ns;
  app.add_option("--config-dir", config_dir, "folder with keyframe.yaml (the defaults)")->capture_default_str();
  app.add_option("--ns", ns, "board namespace (score reads no board; accepted like every slat tool)");
  auto* score_cmd = app.add_subcommand("score", "score one comparison given as JSON");
  std::string json_file, text_file;
  score_cmd->add_option("--json", json_file, "the comparison (JSON file, - for stdin); prints JSON");
  score_cmd->add_option("file", text_file, "the comparison; prints text");
  try {
    app.parse(argc, argv);
    if (score_cmd->parsed() && json_file.empty() == text_file.empty()) {
      throw CLI::ValidationError("score", "give the comparison either as --json FILE or as FILE");
    }
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kBadInput;
  }
  return score(json_file.empty() ? text_file : json_file, !json_file.empty(), config_dir);
}
