#include "declared/kernel_file.hpp"

#include <cmath>
#include <deque>
#include <fstream>
#include <iomanip>
#include <regex>
#include <sstream>

#include <openssl/evp.h>
#include <toml++/toml.h>

#include "catalogue/catalogue.hpp"
#include "common/error.hpp"
#include "kernels/glsl_compiler.hpp"
#include "kernels/spirv.hpp"
#include "vk/drivers.hpp"

namespace rotbench {
namespace {

// The declared kernels' text, which their PointKernel's string_views name: a deque, so that it
// never moves.
struct Declared {
  KernelFile file;
  std::string formula, glsl, shader, defines, why, declaration;
};
std::deque<Declared>& declared() {
  static std::deque<Declared> all;
  return all;
}
std::vector<KernelFile>& files() {
  static std::vector<KernelFile> all;
  return all;
}

std::string hex_sha256(const void* data, std::size_t size) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  if (EVP_Digest(data, size, digest, &length, EVP_sha256(), nullptr) != 1) {
    throw Error(ExitCode::failure, "OpenSSL could not compute a SHA-256");
  }
  std::ostringstream hex;
  for (unsigned int i = 0; i < length; ++i) {
    hex << std::hex << std::setw(2) << std::setfill('0') << static_cast<int>(digest[i]);
  }
  return hex.str();
}

std::string file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

constexpr std::array kFields{
    "name", "shader",          "dim",    "params", "flops_per_point", "error_bound_eps", "formula",
    "glsl", "error_bound_why", "defines"};

// The declaration's checks, each one line naming the file.
class Reader {
 public:
  Reader(const std::filesystem::path& path, const toml::table& table)
      : path_(path), table_(table) {}

  [[noreturn]] void refuse(const std::string& why) const {
    throw Error(ExitCode::usage, "kernel file '" + path_.string() + "': " + why);
  }

  void no_unknown_fields() const {
    for (const auto& [key, value] : table_) {
      if (std::ranges::find(kFields, key.str()) == kFields.end()) {
        std::string known;
        for (const char* f : kFields) known += std::string(known.empty() ? "" : ", ") + f;
        refuse("unknown field '" + std::string(key.str()) + "' (the fields are " + known + ")");
      }
    }
  }

  std::string text(const char* key, bool required) const {
    const toml::node* node = table_.get(key);
    if (node == nullptr) {
      if (required) refuse(std::string("no '") + key + "' field");
      return {};
    }
    const auto value = node->value<std::string>();
    if (!node->is_string() || !value) refuse(std::string("'") + key + "' must be a string");
    return *value;
  }

  std::int64_t integer(const char* key) const {
    const toml::node* node = table_.get(key);
    if (node == nullptr) refuse(std::string("no '") + key + "' field");
    if (!node->is_integer()) refuse(std::string("'") + key + "' must be an integer");
    return *node->value<std::int64_t>();
  }

  std::optional<double> number(const char* key) const {
    const toml::node* node = table_.get(key);
    if (node == nullptr) return std::nullopt;
    if (!node->is_number()) refuse(std::string("'") + key + "' must be a number");
    return *node->value<double>();
  }

 private:
  const std::filesystem::path& path_;
  const toml::table& table_;
};

toml::table parse(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw Error(ExitCode::usage, "kernel file '" + path.string() + "' " +
                                     (std::filesystem::exists(path, ec) ? "is not a regular file"
                                                                        : "does not exist"));
  }
  try {
    return toml::parse_file(path.string());
  } catch (const toml::parse_error& e) {
    throw Error(ExitCode::usage, "kernel file '" + path.string() +
                                     "' is not TOML: " + std::string(e.description()) + " (line " +
                                     std::to_string(e.source().begin.line) + ")");
  }
}

void check_name(const Reader& r, const std::string& name) {
  if (!std::regex_match(name, std::regex("[a-z][a-z0-9_]*"))) {
    r.refuse("name '" + name + "' must be lower case letters, digits and '_', a letter first");
  }
  for (const KernelFile& f : files()) {
    if (f.name == name)
      r.refuse("name '" + name + "' is also declared by '" + f.declaration.string() + "'");
  }
  if (find_kernel(name) != nullptr || find_record_kernel(name) != nullptr) {
    r.refuse("name '" + name + "' is a built-in kernel's");
  }
  for (const PointBuild& b : kPointBuilds) {
    if (const std::string build = spirv_name(name, b); is_embedded_spirv(build)) {
      r.refuse("name '" + name + "' would build '" + build + "', a built-in kernel's build");
    }
  }
}

std::filesystem::path shader_path(const Reader& r, const std::filesystem::path& declaration,
                                  const std::string& shader) {
  const std::filesystem::path path = declaration.parent_path() / shader;
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    r.refuse("shader '" + path.string() + "' is a folder");
  if (!std::filesystem::is_regular_file(path, ec)) {
    r.refuse("shader '" + path.string() + "' does not exist");
  }
  return path;
}

std::vector<std::string> words_of(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

}  // namespace

const PointKernel& load_kernel_file(const std::filesystem::path& path) {
  const toml::table table = parse(path);
  const Reader r(path, table);
  r.no_unknown_fields();
  Declared d;
  d.file.name = r.text("name", true);
  check_name(r, d.file.name);
  d.file.declaration = path;
  d.declaration = path.string();
  d.shader = r.text("shader", true);
  d.file.shader = shader_path(r, path, d.shader);

  const std::int64_t dim = r.integer("dim");
  if (dim != 2 && dim != 3) r.refuse("'dim' is " + std::to_string(dim) + ": a point is 2D or 3D");
  const std::string params = r.text("params", true);
  const ParamsEncoding* encoding = find_params_encoding(params);
  if (encoding == nullptr || encoding->name == "none") {
    std::string names;
    for (const ParamsEncoding* e : params_encodings()) {
      if (e->name != "none") names += (names.empty() ? "" : ", ") + std::string(e->name);
    }
    r.refuse("unknown params '" + params + "' (" + names + ")");
  }
  if (encoding->dim != dim) {
    r.refuse("params '" + params + "' encodes rotations of " + std::to_string(encoding->dim) +
             "D points, and 'dim' is " + std::to_string(dim));
  }
  const std::int64_t flops = r.integer("flops_per_point");
  if (flops < 1) {
    r.refuse("'flops_per_point' is " + std::to_string(flops) +
             ": a kernel of no arithmetic is a copy, which the copy kernels measure");
  }
  const std::optional<double> bound = r.number("error_bound_eps");
  if (bound && (!std::isfinite(*bound) || *bound < 0)) {
    r.refuse("'error_bound_eps' must be a finite number >= 0 (eps = 2^-23)");
  }
  d.formula = r.text("formula", false);
  d.glsl = r.text("glsl", false);
  d.why = r.text("error_bound_why", false);
  d.defines = r.text("defines", false);

  // Every build the built-ins have, each with their definitions: the declaration's, the dim
  // (POINT_DIM, which a shader in the built-ins' form may also define, to the same value) and
  // the build's own.
  for (const PointBuild& b : kPointBuilds) {
    GlslSource source{d.file.shader, words_of(d.defines), {vk::glsl_dir()}};
    source.defines.push_back("POINT_DIM=" + std::to_string(dim));
    if (const std::string define = build_define(b); !define.empty())
      source.defines.push_back(define);
    std::vector<std::uint32_t> words;
    try {
      words = compile_compute_shader(source);
    } catch (const Error& e) {
      r.refuse(e.what());
    }
    if (b.addressing == kPointBuilds[0].addressing && b.storage == kPointBuilds[0].storage) {
      d.file.spirv_sha256 = hex_sha256(words.data(), words.size() * sizeof(std::uint32_t));
    }
    add_spirv(spirv_name(d.file.name, b), std::move(words));
  }
  const std::string bytes = file_bytes(d.file.shader);
  d.file.shader_sha256 = hex_sha256(bytes.data(), bytes.size());

  Declared& kept = declared().emplace_back(std::move(d));
  files().push_back(kept.file);
  add_kernel(PointKernel{.name = kept.file.name,
                         .dim = static_cast<int>(dim),
                         .formula = kept.formula,
                         .glsl = kept.glsl,
                         .shader = kept.shader,
                         .defines = kept.defines,
                         .flops_per_point = static_cast<int>(flops),
                         .error_bound_eps = bound.value_or(0),
                         .error_bound_why = kept.why,
                         .params = encoding,
                         .declaration = kept.declaration,
                         .has_error_bound = bound.has_value()});
  return *find_kernel(kept.file.name);
}

std::span<const KernelFile> kernel_files() { return files(); }

}  // namespace rotbench
