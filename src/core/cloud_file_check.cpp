#include "trav_costmap/core/cloud_file_check.hpp"

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace trav_costmap {
namespace {

namespace fs = std::filesystem;

// A header longer than this is no header: a reader would scan a whole binary file for one.
constexpr std::size_t kMaxHeaderBytes = 1 << 20;

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::invalid_argument(path + ": " + what);
}

/// The header's lines, up to and including the line for which `last` is true, and the offset of the
/// first byte after it. Fails when no such line comes within kMaxHeaderBytes.
struct HeaderLines {
  std::vector<std::string> lines;
  std::size_t body_offset = 0;
};

template <typename IsLast>
HeaderLines readHeaderLines(const std::string& path, std::ifstream& in, IsLast last, const char* missing) {
  HeaderLines h;
  std::string line;
  while (h.body_offset < kMaxHeaderBytes && std::getline(in, line)) {
    h.body_offset += line.size() + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    h.lines.push_back(line);
    if (last(line)) return h;
  }
  fail(path, missing);
}

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> w;
  for (std::string s; in >> s;) w.push_back(s);
  return w;
}

/// A whole number ≥ 0 in decimal, or false.
bool count(const std::string& text, unsigned long long& value) {
  if (text.empty() || text.size() > 18 || text.find_first_not_of("0123456789") != std::string::npos) return false;
  value = std::stoull(text);
  return true;
}

std::string shown(const std::string& line) {
  std::string s;
  for (char c : line.substr(0, 40)) s += (c >= 32 && c < 127) ? c : '?';
  return "'" + s + (line.size() > 40 ? "...'" : "'");
}

CloudFileHeader checkPcd(const std::string& path, std::ifstream& in, std::uintmax_t file_size) {
  const HeaderLines h = readHeaderLines(
      path, in, [](const std::string& l) { return l.rfind("DATA", 0) == 0; },
      "not a PCD file: no DATA line in its header (a .pcd starts with lines such as 'VERSION 0.7', "
      "'FIELDS x y z', ..., 'DATA binary')");
  std::vector<std::string> fields, sizes, types, counts;
  unsigned long long width = 0, height = 1, points = 0;
  bool have_width = false, have_points = false;
  std::string data;
  for (const std::string& line : h.lines) {
    const std::vector<std::string> w = words(line);
    if (w.empty() || w[0][0] == '#') continue;
    const std::string& key = w[0];
    const std::vector<std::string> rest(w.begin() + 1, w.end());
    if (key == "VERSION" || key == "VIEWPOINT") continue;
    if (key == "FIELDS" || key == "COLUMNS") fields = rest;
    else if (key == "SIZE") sizes = rest;
    else if (key == "TYPE") types = rest;
    else if (key == "COUNT") counts = rest;
    else if (key == "WIDTH") {
      if (rest.size() != 1 || !count(rest[0], width)) fail(path, "WIDTH must be one whole number, got " + shown(line));
      have_width = true;
    } else if (key == "HEIGHT") {
      if (rest.size() != 1 || !count(rest[0], height)) fail(path, "HEIGHT must be one whole number, got " + shown(line));
    } else if (key == "POINTS") {
      if (rest.size() != 1 || !count(rest[0], points)) fail(path, "POINTS must be one whole number, got " + shown(line));
      have_points = true;
    } else if (key == "DATA") {
      data = rest.empty() ? "" : rest[0];
    } else {
      fail(path, "not a PCD file: its header has the line " + shown(line) +
                     " (expected VERSION, FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, VIEWPOINT, POINTS, DATA)");
    }
  }
  if (fields.empty()) fail(path, "the PCD header has no FIELDS");
  if (sizes.size() != fields.size() || types.size() != fields.size())
    fail(path, "the PCD header lists " + std::to_string(fields.size()) + " FIELDS but " + std::to_string(sizes.size()) +
                   " SIZE and " + std::to_string(types.size()) + " TYPE entries");
  if (counts.empty()) counts.assign(fields.size(), "1");
  if (counts.size() != fields.size())
    fail(path, "the PCD header lists " + std::to_string(fields.size()) + " FIELDS but " +
                   std::to_string(counts.size()) + " COUNT entries");
  unsigned long long point_bytes = 0, values = 0;
  for (std::size_t k = 0; k < fields.size(); ++k) {
    unsigned long long size = 0, n = 0;
    if (!count(sizes[k], size) || (size != 1 && size != 2 && size != 4 && size != 8))
      fail(path, "field '" + fields[k] + "' has SIZE " + sizes[k] + " (1, 2, 4 or 8)");
    if (types[k] != "I" && types[k] != "U" && types[k] != "F")
      fail(path, "field '" + fields[k] + "' has TYPE " + types[k] + " (I, U or F)");
    if (!count(counts[k], n) || n == 0 || n > 1000000)
      fail(path, "field '" + fields[k] + "' has COUNT " + counts[k] + " (a whole number from 1)");
    point_bytes += size * n;
    values += n;
  }
  if (!have_width) fail(path, "the PCD header has no WIDTH");
  if (height != 0 && width > ~0ull / height) fail(path, "WIDTH x HEIGHT is too large");
  if (!have_points) points = width * height;
  if (points != width * height)
    fail(path, "the PCD header's POINTS (" + std::to_string(points) + ") is not WIDTH x HEIGHT (" +
                   std::to_string(width) + " x " + std::to_string(height) + ")");
  const std::uintmax_t body = file_size > h.body_offset ? file_size - h.body_offset : 0;
  if (data == "binary") {
    if (points > body / point_bytes)  // point_bytes ≥ 1
      fail(path, "the header announces " + std::to_string(points) + " points of " + std::to_string(point_bytes) +
                     " bytes, but the binary data holds only " + std::to_string(body) + " bytes (a truncated file?)");
  } else if (data == "binary_compressed") {
    std::uint32_t sizes_field[2] = {0, 0};
    in.clear();
    in.seekg(static_cast<std::streamoff>(h.body_offset));
    if (points > 0) {
      if (body < 8 || !in.read(reinterpret_cast<char*>(sizes_field), 8))
        fail(path, "the compressed data is missing (no sizes after DATA binary_compressed)");
      if (sizes_field[0] > body - 8)
        fail(path, "the compressed data announces " + std::to_string(sizes_field[0]) + " bytes but the file holds " +
                       std::to_string(body - 8) + " (a truncated file?)");
      if (sizes_field[1] != points * point_bytes)
        fail(path, "the compressed data unpacks to " + std::to_string(sizes_field[1]) + " bytes, not the " +
                       std::to_string(points * point_bytes) + " of " + std::to_string(points) + " points");
    }
  } else if (data == "ascii") {
    // Each value takes at least one character and one separator.
    if (points > 0 && body + 1 < 2 * points * values)
      fail(path, "the header announces " + std::to_string(points) + " points of " + std::to_string(values) +
                     " values, but the ascii data has only " + std::to_string(body) + " bytes (a truncated file?)");
  } else {
    fail(path, "DATA must be ascii, binary or binary_compressed, got '" + data + "'");
  }
  return {static_cast<std::size_t>(points), data};
}

int plyScalarBytes(const std::string& type) {
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
  if (type == "int" || type == "uint" || type == "float" || type == "int32" || type == "uint32" || type == "float32")
    return 4;
  if (type == "double" || type == "float64") return 8;
  return 0;
}

CloudFileHeader checkPly(const std::string& path, std::ifstream& in, std::uintmax_t file_size) {
  std::string first;
  std::getline(in, first);
  const std::size_t first_bytes = first.size() + 1;
  if (!first.empty() && first.back() == '\r') first.pop_back();
  if (first != "ply") fail(path, "not a PLY file: its first line is " + shown(first) + ", not 'ply'");
  const HeaderLines h = readHeaderLines(
      path, in, [](const std::string& l) { return l.rfind("end_header", 0) == 0; },
      "not a PLY file: its header has no 'end_header' line");
  std::string format;
  bool in_vertex = false, vertex_first = false, vertex_has_list = false, seen_element = false;
  unsigned long long vertices = 0, vertex_bytes = 0;
  bool have_vertex = false;
  for (const std::string& line : h.lines) {
    const std::vector<std::string> w = words(line);
    if (w.empty()) continue;
    if (w[0] == "format") {
      if (w.size() < 2) fail(path, "the PLY header's format line is " + shown(line));
      format = w[1];
    } else if (w[0] == "element") {
      in_vertex = w.size() == 3 && w[1] == "vertex";
      if (in_vertex) {
        if (!count(w[2], vertices)) fail(path, "the PLY vertex count is " + shown(line));
        have_vertex = true;
        vertex_first = !seen_element;
      }
      seen_element = true;
    } else if (w[0] == "property" && in_vertex) {
      if (w.size() >= 2 && w[1] == "list") vertex_has_list = true;
      else if (w.size() == 3 && plyScalarBytes(w[1]) > 0) vertex_bytes += plyScalarBytes(w[1]);
      else fail(path, "the PLY vertex property " + shown(line) + " has an unknown type");
    }
  }
  if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
    fail(path, "the PLY format must be ascii, binary_little_endian or binary_big_endian, got '" + format + "'");
  if (!have_vertex) fail(path, "the PLY header has no vertex element (the points)");
  const std::uintmax_t header_bytes = first_bytes + h.body_offset;
  const std::uintmax_t body = file_size > header_bytes ? file_size - header_bytes : 0;
  if (format != "ascii" && vertex_first && !vertex_has_list && vertex_bytes > 0 && vertices > body / vertex_bytes)
    fail(path, "the header announces " + std::to_string(vertices) + " points of " + std::to_string(vertex_bytes) +
                   " bytes, but the binary data holds only " + std::to_string(body) + " bytes (a truncated file?)");
  return {static_cast<std::size_t>(vertices), format};
}

}  // namespace

CloudFileHeader checkCloudFileHeader(const std::string& path) {
  const fs::path p(path);
  const std::string ext = p.extension().string();
  if (ext != ".pcd" && ext != ".ply") fail(path, "not a .pcd or .ply file");
  std::error_code ec;
  if (!fs::exists(p, ec)) fail(path, "cannot read the point cloud file: it does not exist");
  if (!fs::is_regular_file(p, ec)) fail(path, "cannot read the point cloud file: not a regular file");
  const std::uintmax_t size = fs::file_size(p, ec);
  if (ec) fail(path, "cannot read the point cloud file: " + ec.message());
  if (size == 0) fail(path, "the file is empty (0 bytes)");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot read the point cloud file: " + std::string(std::strerror(errno)));
  return ext == ".pcd" ? checkPcd(path, in, size) : checkPly(path, in, size);
}

}  // namespace trav_costmap
