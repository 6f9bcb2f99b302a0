#include "output/gb_json.hpp"

#include <sstream>

namespace rotbench {

std::string context_text(const benchmark::BenchmarkReporter::Context& context) {
  std::ostringstream out;
  benchmark::JSONReporter json;
  json.SetOutputStream(&out);
  json.SetErrorStream(&out);
  json.ReportContext(context);
  return out.str();
}

std::string with_context_entry(const std::string& head, const std::string& key,
                               const std::string& value) {
  const std::string close = "\n  },\n  \"benchmarks\": [";
  const std::size_t at = head.rfind(close);
  if (at == std::string::npos) return head;
  std::string out = head;
  out.insert(at, ",\n    " + nlohmann::json(key).dump() + ": " + nlohmann::json(value).dump());
  return out;
}

std::string runs_text(const std::vector<benchmark::BenchmarkReporter::Run>& runs) {
  std::ostringstream out;
  benchmark::JSONReporter json;  // a fresh one: no separator before its first entry
  json.SetOutputStream(&out);
  json.SetErrorStream(&out);
  json.ReportRuns(runs);
  return out.str();
}

nlohmann::json parse_lenient(std::string_view text) {
  std::string strict;
  strict.reserve(text.size());
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      strict += c;
      if (c == '\\' && i + 1 < text.size()) {
        strict += text[++i];
      } else if (c == '"') {
        in_string = false;
      }
      continue;
    }
    if (c == '"') in_string = true;
    bool bare = false;
    for (const std::string_view word : {"-Infinity", "Infinity", "-NaN", "NaN"}) {
      if (text.substr(i, word.size()) == word) {
        strict += "null";
        i += word.size() - 1;
        bare = true;
        break;
      }
    }
    if (!bare) strict += c;
  }
  return nlohmann::json::parse(strict);
}

std::string case_of(const nlohmann::json& run) {
  std::string name = run.value("run_name", run.value("name", ""));
  for (const std::string_view suffix : {"/manual_time", "/real_time"}) {
    if (name.ends_with(suffix)) name.resize(name.size() - suffix.size());
  }
  return name;
}

}  // namespace rotbench
