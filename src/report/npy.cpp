#include "report/npy.hpp"

#include <bit>
#include <cstring>
#include <fstream>
#include <iterator>
#include <regex>
#include <sstream>
#include <string>

#include "common/error.hpp"
#include "report/output.hpp"

namespace rotbench {

void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write) {
  std::ostringstream text(std::ios::binary);
  write(text);
  write_output(path, text.view());
}

namespace {

template <typename T>
void write_npy_impl(const std::filesystem::path& path, std::span<const T> data,
                    const std::vector<std::size_t>& shape, const char* descr) {
  std::string dims;
  for (std::size_t d : shape) dims += std::to_string(d) + ",";
  if (shape.size() > 1) dims.pop_back();
  std::string header =
      "{'descr': '" + std::string(descr) + "', 'fortran_order': False, 'shape': (" + dims + "), }";
  // The magic, version and length take 10 bytes; pad the header so data starts 64-aligned.
  const std::size_t total = (10 + header.size() + 1 + 63) / 64 * 64;
  header.append(total - 10 - header.size() - 1, ' ');
  header += '\n';
  write_file_atomically(path, [&](std::ostream& out) {
    const auto len = static_cast<std::uint16_t>(header.size());
    out.write("\x93NUMPY\x01\x00", 8);
    const char le[2] = {static_cast<char>(len & 0xff), static_cast<char>(len >> 8)};
    out.write(le, 2);
    out << header;
    out.write(reinterpret_cast<const char*>(data.data()),
              static_cast<std::streamsize>(data.size_bytes()));
  });
}

}  // namespace

void write_npy(const std::filesystem::path& path, std::span<const float> data,
               const std::vector<std::size_t>& shape) {
  write_npy_impl(path, data, shape, "<f4");
}

void write_npy(const std::filesystem::path& path, std::span<const double> data,
               const std::vector<std::size_t>& shape) {
  write_npy_impl(path, data, shape, "<f8");
}

NpyArray read_npy(const std::filesystem::path& path) {
  const auto fail = [&](const std::string& why) {
    return Error(ExitCode::usage, "'" + path.string() + "': " + why);
  };
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw fail("no such file");
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() < 10 || bytes.compare(0, 6, "\x93NUMPY") != 0) throw fail("not a .npy file");
  const auto major = static_cast<unsigned char>(bytes[6]);
  const std::size_t length_bytes = major == 1 ? 2 : 4;
  if (major < 1 || major > 3 || bytes.size() < 8 + length_bytes) {
    throw fail("not a .npy file of version 1, 2 or 3");
  }
  std::size_t header_length = 0;
  for (std::size_t b = 0; b < length_bytes; ++b) {
    header_length |= std::size_t{static_cast<unsigned char>(bytes[8 + b])} << (8 * b);
  }
  const std::size_t data_start = 8 + length_bytes + header_length;
  if (bytes.size() < data_start) throw fail("its header is cut short");
  const std::string header = bytes.substr(8 + length_bytes, header_length);
  std::smatch m;
  if (!std::regex_search(header, m, std::regex(R"('descr':\s*'([^']*)')"))) {
    throw fail("its header names no dtype");
  }
  const std::string descr = m[1];
  if (descr != "<f4" && descr != "<f8") {
    throw fail("dtype " + descr + ", not float32 or float64 (<f4, <f8)");
  }
  if (std::regex_search(header, std::regex(R"('fortran_order':\s*True)"))) {
    throw fail("Fortran order, not C order");
  }
  if (!std::regex_search(header, m, std::regex(R"('shape':\s*\(([^)]*)\))"))) {
    throw fail("its header has no shape");
  }
  NpyArray a;
  std::size_t count = 1;
  const std::string dims = m[1];
  const std::regex number("[0-9]+");
  for (auto it = std::sregex_iterator(dims.begin(), dims.end(), number);
       it != std::sregex_iterator(); ++it) {
    a.shape.push_back(std::stoull(it->str()));
    count *= a.shape.back();
  }
  const std::size_t size = descr == "<f4" ? 4 : 8;
  if ((bytes.size() - data_start) / size < count) throw fail("shorter than its shape");
  a.values.resize(count);
  const char* data = bytes.data() + data_start;
  for (std::size_t i = 0; i < count; ++i) {
    if (size == 4) {
      float f = 0;
      std::memcpy(&f, data + 4 * i, 4);
      a.values[i] = f;
    } else {
      std::memcpy(&a.values[i], data + 8 * i, 8);
    }
  }
  return a;
}

}  // namespace rotbench
