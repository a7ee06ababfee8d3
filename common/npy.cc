#include "common/npy.h"

#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace barn {
namespace {

[[noreturn]] void Fail(const std::string& source, const std::string& what) {
  throw std::runtime_error(source + ": not a valid .npy file: " + what);
}

// Returns the value text of `key` in the header dict, e.g. "'<i8'" or "(30, 30)".
std::string HeaderValue(const std::string& header, const std::string& key,
                        const std::string& source) {
  const std::string quoted = "'" + key + "'";
  size_t pos = header.find(quoted);
  if (pos == std::string::npos) Fail(source, "header has no " + quoted + " entry");
  pos = header.find(':', pos + quoted.size());
  if (pos == std::string::npos) Fail(source, "header entry " + quoted + " has no value");
  ++pos;
  while (pos < header.size() && header[pos] == ' ') ++pos;
  size_t end = pos;
  if (end < header.size() && header[end] == '(') {
    end = header.find(')', end);
    if (end == std::string::npos) Fail(source, "unterminated shape tuple");
    ++end;
  } else {
    while (end < header.size() && header[end] != ',' && header[end] != '}') ++end;
  }
  return header.substr(pos, end - pos);
}

std::vector<int64_t> ParseShape(const std::string& text, const std::string& source) {
  if (text.size() < 2 || text.front() != '(' || text.back() != ')') {
    Fail(source, "shape is not a tuple: " + text);
  }
  std::vector<int64_t> shape;
  std::string item;
  std::stringstream stream(text.substr(1, text.size() - 2));
  while (std::getline(stream, item, ',')) {
    size_t first = item.find_first_not_of(' ');
    if (first == std::string::npos) continue;  // trailing comma of a 1-tuple
    try {
      size_t used = 0;
      long long dim = std::stoll(item.substr(first), &used);
      if (dim < 0) Fail(source, "negative dimension in shape " + text);
      shape.push_back(dim);
    } catch (const std::logic_error&) {
      Fail(source, "bad dimension in shape " + text);
    }
  }
  return shape;
}

template <typename T>
T LoadLittleEndian(const char* p) {
  T value;
  std::memcpy(&value, p, sizeof(T));  // x86 and ARM Linux are little-endian
  return value;
}

void WriteNpy(const std::string& path, const std::vector<int64_t>& shape, const char* descr,
              const void* data, size_t bytes) {
  std::string dims;
  for (int64_t d : shape) dims += std::to_string(d) + ", ";
  if (shape.size() > 1) dims.resize(dims.size() - 2);
  if (shape.size() == 1) dims.resize(dims.size() - 1);
  std::string header =
      std::string("{'descr': '") + descr + "', 'fortran_order': False, 'shape': (" + dims + "), }";
  // The magic, version, length and header together are padded to a multiple of 64 bytes.
  const size_t unpadded = 10 + header.size() + 1;
  header.append((64 - unpadded % 64) % 64, ' ');
  header.push_back('\n');
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  const uint16_t header_len = static_cast<uint16_t>(header.size());
  out.write("\x93NUMPY\x01\x00", 8);
  out.write(reinterpret_cast<const char*>(&header_len), 2);
  out.write(header.data(), static_cast<std::streamsize>(header.size()));
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(bytes));
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace

int64_t NpyArray::size() const {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  return n;
}

std::string ReadFileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open for reading");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

NpyArray ParseNpy(const std::string& bytes, const std::string& source) {
  if (bytes.size() < 10 || bytes.compare(0, 6, "\x93NUMPY") != 0) {
    Fail(source, "missing the \\x93NUMPY magic");
  }
  const int major = static_cast<unsigned char>(bytes[6]);
  size_t header_len = 0;
  size_t header_start = 0;
  if (major == 1) {
    header_len = LoadLittleEndian<uint16_t>(bytes.data() + 8);
    header_start = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) Fail(source, "truncated header length");
    header_len = LoadLittleEndian<uint32_t>(bytes.data() + 8);
    header_start = 12;
  } else {
    Fail(source, "unsupported format version " + std::to_string(major));
  }
  if (bytes.size() < header_start + header_len) Fail(source, "truncated header");
  const std::string header = bytes.substr(header_start, header_len);
  std::string descr = HeaderValue(header, "descr", source);
  if (descr.size() >= 2 && (descr.front() == '\'' || descr.front() == '"')) {
    descr = descr.substr(1, descr.size() - 2);
  }
  if (HeaderValue(header, "fortran_order", source) != "False") {
    Fail(source, "Fortran-ordered arrays are not supported");
  }
  NpyArray array;
  array.shape = ParseShape(HeaderValue(header, "shape", source), source);
  // Bound the element count by the file size before multiplying, so a corrupt shape
  // cannot overflow the count or ask for a huge allocation.
  int64_t bounded_count = 1;
  for (int64_t dim : array.shape) {
    if (dim != 0 && bounded_count > static_cast<int64_t>(bytes.size()) / dim) {
      Fail(source, "shape is larger than the file's data");
    }
    bounded_count *= dim;
  }

  size_t item = 0;
  if (descr == "<i8" || descr == "<f8" || descr == "<u8")
    item = 8;
  else if (descr == "<i4" || descr == "<f4" || descr == "<u4")
    item = 4;
  else if (descr == "|u1" || descr == "|i1" || descr == "|b1")
    item = 1;
  else
    Fail(source, "unsupported dtype '" + descr + "' (expected int64, float64 or similar)");

  const size_t count = static_cast<size_t>(array.size());
  const size_t data_start = header_start + header_len;
  if (bytes.size() - data_start < count * item) {
    Fail(source, "data truncated: expected " + std::to_string(count * item) + " bytes, found " +
                     std::to_string(bytes.size() - data_start));
  }
  array.values.resize(count);
  const char* p = bytes.data() + data_start;
  for (size_t i = 0; i < count; ++i, p += item) {
    double v = 0;
    if (descr == "<i8")
      v = static_cast<double>(LoadLittleEndian<int64_t>(p));
    else if (descr == "<u8")
      v = static_cast<double>(LoadLittleEndian<uint64_t>(p));
    else if (descr == "<f8")
      v = LoadLittleEndian<double>(p);
    else if (descr == "<i4")
      v = LoadLittleEndian<int32_t>(p);
    else if (descr == "<u4")
      v = LoadLittleEndian<uint32_t>(p);
    else if (descr == "<f4")
      v = LoadLittleEndian<float>(p);
    else if (descr == "|i1")
      v = static_cast<signed char>(*p);
    else
      v = static_cast<unsigned char>(*p);
    array.values[i] = v;
  }
  return array;
}

NpyArray ReadNpyFile(const std::string& path) { return ParseNpy(ReadFileBytes(path), path); }

void WriteNpyInt64(const std::string& path, const std::vector<int64_t>& shape,
                   const std::vector<int64_t>& values) {
  WriteNpy(path, shape, "<i8", values.data(), values.size() * sizeof(int64_t));
}

void WriteNpyFloat64(const std::string& path, const std::vector<int64_t>& shape,
                     const std::vector<double>& values) {
  WriteNpy(path, shape, "<f8", values.data(), values.size() * sizeof(double));
}

}  // namespace barn
