#include "report/npy.hpp"

#include <sstream>
#include <string>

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

}  // namespace rotbench
