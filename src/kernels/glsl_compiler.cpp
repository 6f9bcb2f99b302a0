#include "kernels/glsl_compiler.hpp"

#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>

#include <glslang/Public/ResourceLimits.h>
#include <glslang/Public/ShaderLang.h>
#include <glslang/SPIRV/GlslangToSpv.h>

#include "common/error.hpp"

namespace rotbench {
namespace {

// glslang's process-wide tables: made once, and freed at exit so that no leak checker sees them.
struct GlslangProcess {
  GlslangProcess() { glslang::InitializeProcess(); }
  ~GlslangProcess() { glslang::FinalizeProcess(); }
  GlslangProcess(const GlslangProcess&) = delete;
  GlslangProcess& operator=(const GlslangProcess&) = delete;
};

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// glslangValidator's DirStackFileIncluder for "" includes: beside the including file first, then
// each include folder in order. <> includes are refused, as there.
class Includer : public glslang::TShader::Includer {
 public:
  explicit Includer(const std::vector<std::filesystem::path>& dirs) : dirs_(dirs) {}

  IncludeResult* includeLocal(const char* header, const char* includer, size_t) override {
    std::vector<std::filesystem::path> candidates{std::filesystem::path(includer).parent_path() /
                                                  header};
    for (const auto& dir : dirs_) candidates.push_back(dir / header);
    for (const auto& path : candidates) {
      std::error_code ec;
      if (!std::filesystem::is_regular_file(path, ec)) continue;
      auto* text = new std::string(read_text(path));  // freed by releaseInclude
      return new IncludeResult(path.string(), text->data(), text->size(), text);
    }
    return nullptr;
  }

  IncludeResult* includeSystem(const char*, const char*, size_t) override { return nullptr; }

  void releaseInclude(IncludeResult* result) override {
    if (result == nullptr) return;
    delete static_cast<std::string*>(result->userData);
    delete result;
  }

 private:
  const std::vector<std::filesystem::path>& dirs_;
};

// glslangValidator's -D: "NAME=VALUE" becomes "#define NAME VALUE", "NAME" "#define NAME".
std::string preamble(const std::vector<std::string>& defines) {
  std::string text;
  for (std::string d : defines) {
    if (const auto equal = d.find('='); equal != std::string::npos) d[equal] = ' ';
    text += "#define " + d + "\n";
  }
  return text;
}

// The first "ERROR: " line of glslang's log, without that prefix, and the indented lines that
// go on with it (the linker's "No function definition (body) found:" names the function there).
std::string first_error(const std::string& log) {
  std::istringstream lines(log);
  std::string error;
  for (std::string line; std::getline(lines, line);) {
    while (!line.empty() && line.back() == ' ') line.pop_back();
    if (error.empty() && line.starts_with("ERROR: ")) {
      error = line.substr(7);
    } else if (!error.empty() && line.starts_with(" ")) {
      error.push_back(' ');
      error.append(line, line.find_first_not_of(' '));
    } else if (!error.empty()) {
      break;
    }
  }
  if (!error.empty()) return error;
  return log.empty() ? "glslang gave no message" : log.substr(0, log.find('\n'));
}

}  // namespace

std::vector<std::uint32_t> compile_compute_shader(const GlslSource& source) {
  static GlslangProcess process;
  static std::mutex glslang_mutex;  // glslang's pools are per thread, its tables global
  const std::lock_guard lock(glslang_mutex);

  const std::string text = read_text(source.file);
  const std::string name = source.file.string();
  const char* strings[] = {text.c_str()};
  const char* names[] = {name.c_str()};
  const int lengths[] = {static_cast<int>(text.size())};
  glslang::TShader shader(EShLangCompute);
  shader.setStringsWithLengthsAndNames(strings, lengths, names, 1);
  const std::string defines = preamble(source.defines);
  shader.setPreamble(defines.c_str());
  shader.setEnvInput(glslang::EShSourceGlsl, EShLangCompute, glslang::EShClientVulkan, 100);
  shader.setEnvClient(glslang::EShClientVulkan, glslang::EShTargetVulkan_1_2);
  shader.setEnvTarget(glslang::EShTargetSpv, glslang::EShTargetSpv_1_5);
  const auto messages = static_cast<EShMessages>(EShMsgSpvRules | EShMsgVulkanRules);
  Includer includer(source.include_dirs);
  if (!shader.parse(GetDefaultResources(), 100, false, messages, includer)) {
    throw Error(ExitCode::usage, first_error(shader.getInfoLog()));
  }
  glslang::TProgram program;
  program.addShader(&shader);
  if (!program.link(messages)) throw Error(ExitCode::usage, first_error(program.getInfoLog()));
  std::vector<unsigned int> words;
  spv::SpvBuildLogger logger;
  glslang::SpvOptions options;  // no debug information and no optimizer: glslangValidator's default
  glslang::GlslangToSpv(*program.getIntermediate(EShLangCompute), words, &logger, &options);
  if (const std::string said = logger.getAllMessages(); !said.empty() && words.empty()) {
    throw Error(ExitCode::usage, name + ": " + said.substr(0, said.find('\n')));
  }
  return {words.begin(), words.end()};
}

}  // namespace rotbench
